/**
 * @file sdre_model.h
 * @brief The paper's hydraulic actuator model (Liccardo, Strano, Terzo, eqs. 7-18): parameters,
 *        flow coefficient and the state-dependent coefficient (SDC) matrices A(x), B.
 *
 * State x = [ydot (m/s), y (m), P_L (Pa), vedot (V/s), ve (V)], input u (V, valve command).
 */
#ifndef SDRE_MODEL_H
#define SDRE_MODEL_H

#include <stddef.h>
#include <stdbool.h>
#include "sdre_status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SDRE_MODEL_N 5 /**< state dimension of the hydraulic model */

/** State indices. */
enum { SDRE_X_YDOT = 0, SDRE_X_Y = 1, SDRE_X_PL = 2, SDRE_X_VEDOT = 3, SDRE_X_VE = 4 };

/** Physical parameters of the actuator (docs/design.md section 1). Short names in brackets are the
 *  names used by the tools (`--model-param NAME=VALUE`). */
typedef struct sdre_model_params {
    double mass_kg;                  /**< [m] moving mass (kg) */
    double viscous_friction_Ns_m;    /**< [sigma] viscous friction (N s/m) */
    double coulomb_friction_N;       /**< [Fc] actuator Coulomb friction (N) */
    double guide_friction_coeff;     /**< [mu] guide friction coefficient (-) */
    double guide_normal_load_N;      /**< [N] normal load on the guides, m g (N) */
    double piston_area_m2;           /**< [Ap] piston area (m^2) */
    double chamber_volume_m3;        /**< [V0] chamber volume, piston centred (m^3) */
    double bulk_modulus_Pa;          /**< [beta] effective bulk modulus (Pa) */
    double flow_gain_pos;            /**< [kqp] flow gain, ve > v_ep (m^3/(s V Pa^0.5)) */
    double flow_gain_neg;            /**< [kqn] flow gain, ve < v_en (m^3/(s V Pa^0.5)) */
    double deadband_pos_V;           /**< [vep] upper dead-band edge (V), > 0 */
    double deadband_neg_V;           /**< [ven] lower dead-band edge (V), < 0 */
    double spool_bias_V;             /**< [ve0] spool bias (V) */
    double valve_input_gain;         /**< [ke] valve input gain (V/V) */
    double valve_natural_freq_rad_s; /**< [wn] valve natural frequency (rad/s) */
    double valve_damping;            /**< [zeta] valve damping (-), assumption 0.7 */
    double supply_pressure_Pa;       /**< [Ps] supply pressure (Pa) */
    double ve_zero_substitute_V;     /**< [dve] replaces ve = 0 in divisions, eq. (15) (V) */
} sdre_model_params;

/** The nonzero entries of A(x) and B (eqs. 17-18); a21 = a54 = 1 are implied. */
typedef struct sdre_sdc {
    double a11; /**< -sigma/m (1/s) */
    double a13; /**< A_p/m (m^2/kg) */
    double a15; /**< -F_f(ydot)/(m vt) (m/(s^2 V)) */
    double a31; /**< -2 beta A_p / V_0 (Pa/m) */
    double a35; /**< 2 beta Psi(vt) sqrt(P_s - |P_L|) / V_0 (Pa/(s V)); 0 in the dead band */
    double a44; /**< -2 zeta w (1/s) */
    double a45; /**< -(1 - v_e0/vt) w^2 (1/s^2) */
    double b4;  /**< w^2 k_e (1/s^2) */
} sdre_sdc;

/** @brief Fill @p p with the paper's identified parameters (docs/design.md section 1). */
void sdre_model_params_default(sdre_model_params *p);

/**
 * @brief Check that every parameter is finite and physically meaningful (masses, areas, volumes,
 *        moduli, gains, frequencies, damping, supply pressure, dve > 0; frictions >= 0;
 *        v_en < 0 < v_ep).
 * @return SDRE_OK, or SDRE_INVALID_INPUT (also for NULL).
 */
sdre_status sdre_model_params_check(const sdre_model_params *p);

/** @brief Number of named parameters (18). */
size_t sdre_model_param_count(void);
/** @return the tool name of parameter @p index ("m", "sigma", ...), NULL when out of range. */
const char *sdre_model_param_name(size_t index);
/** @return a pointer to parameter @p index inside @p p, NULL when out of range or @p p is NULL. */
double *sdre_model_param_field(sdre_model_params *p, size_t index);
/**
 * @brief Find a parameter by tool name (exact, case-sensitive).
 * @return its index, or sdre_model_param_count() when no parameter has that name.
 */
size_t sdre_model_param_find(const char *name);

/** @brief ve with the substitute of eq. (15): dve when ve == 0, else ve (V). */
double sdre_model_ve_substitute(const sdre_model_params *p, double ve_V);

/**
 * @brief Flow coefficient Psi(ve) of eq. (11), computed as k (ve - v_e*)/ve (no cancellation
 *        near the dead-band edges); 0 inside the dead band [v_en, v_ep].
 * @param ve_V spool position with eq. (15) already applied (never 0).
 * @return Psi in m^3/(s V Pa^0.5).
 */
double sdre_model_flow_coefficient(const sdre_model_params *p, double ve_V);

/** @brief Coulomb plus guide friction while sliding, (F_c + mu N) sgn(ydot), sgn(0) = 0 (N). */
double sdre_model_sliding_friction(const sdre_model_params *p, double ydot_m_s);

/**
 * @brief SDC entries of eqs. (17)-(18) at state @p x.
 * @return SDRE_OK (also in the dead band, where a35 == 0 exactly), or SDRE_INVALID_INPUT when
 *         a pointer is NULL or a state component is not finite; @p sdc is untouched then.
 */
sdre_status sdre_model_sdc(const sdre_model_params *p, const double x[SDRE_MODEL_N], sdre_sdc *sdc);

/** @brief Expand the SDC entries into dense A (5x5, row-major) and B (5). */
void sdre_sdc_to_dense(const sdre_sdc *sdc, double A[SDRE_MODEL_N * SDRE_MODEL_N],
                       double B[SDRE_MODEL_N]);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_MODEL_H */
