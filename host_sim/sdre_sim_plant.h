/**
 * @file sdre_sim_plant.h
 * @brief The desktop plant: the paper's actuator, eq. (13), integrated with fixed steps.
 *
 * State x = [ydot (m/s), y (m), P_L (Pa), vedot (V/s), ve (V)], the controller's order.
 *
 *   m yddot + sigma ydot + F_f + F_s = A_p P_L                            (7)
 *   V_0/(2 beta) P_L' = -A_p ydot + Q_L                                    (9)
 *   Q_L = Psi(ve) ve sqrt(max(P_s - sgn(ve) P_L, 0))  (orifice form, default)
 *       = Psi(ve) ve sqrt(max(P_s - |P_L|, 0))        (eq. 10 as printed, on request)
 *   Psi(ve) ve = k_qp (ve - v_ep) above the dead band, k_qn (ve - v_en) below it, else 0 (11)
 *   vedd/w^2 + 2 zeta/w vedot + ve = k_e u + v_e0                          (12)
 *
 * Flow: the default is the sign-correct orifice law of a critical-centre four-way valve
 * (Merritt): the pressure drop across the metering edges is P_s - P_L when the spool feeds
 * chamber A and P_s + P_L when it feeds chamber B, so an aiding load raises the flow and an
 * opposing one lowers it. The printed eq. (10) uses |P_L| for both, which is the same while the
 * load opposes the motion and wrong when it aids (deceleration). Either way the radicand is
 * clamped at 0: the flow is real and stops (rather than reverses) when the load pressure reaches
 * the supply, the physical limit of a valve without a check against backflow.
 *
 * Friction (8), stick-slip, by event handling: the plant is in one of three modes, stuck
 * (ydot = 0 exactly, friction balances the net force Z = A_p P_L) or sliding in either direction
 * (F_f = (F_c + mu N) sgn). Within a mode the right-hand side is smooth and RK4 is used; the
 * switching instants (|Z| reaching the break-away force while stuck, ydot reaching 0 while
 * sliding) are located inside the sub-step by regula falsi (Illinois) and the step is split there.
 * Static and kinetic levels are the same, as in the paper (F_c = F_c0, mu = mu_0).
 *
 * End stops at +/- stroke: stiff and inelastic. A sub-step that ends beyond a stop clamps the
 * position to the stop, zeroes the velocity and sticks the mass there; it leaves the stop only
 * when the net force pulls it away by more than the break-away force.
 *
 * Specimen (sdre_sim_specimen.h): F_s, the force of a mounted isolator on the rod, enters (7)
 * (F_s = 0 without one). Its hysteretic variable z is a sixth state, integrated with the same
 * RK4 sub-steps and clamped to its bound; while stuck ydot = 0, so z and F_s hold and static
 * friction balances A_p P_L - F_s. With a small yield displacement z is stiff at high speed
 * (sdre_sim_specimen.h states the sub-steps verified and their accuracy).
 *
 * Chamber volumes are V_0 at every position, as in eq. (9); chamber pressures for the sensors
 * follow from P_L with equal areas and a symmetric valve: P_A = (P_s + P_L)/2, P_B = (P_s - P_L)/2.
 */
#ifndef SDRE_SIM_PLANT_H
#define SDRE_SIM_PLANT_H

#include <stdint.h>
#include <stdbool.h>
#include "sdre_model.h"
#include "sdre_sim_specimen.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Which load-flow law the plant uses. */
typedef enum sdre_sim_flow_law {
    SDRE_SIM_FLOW_ORIFICE = 0,  /**< sqrt(max(P_s - sgn(ve) P_L, 0)): sign-correct (default) */
    SDRE_SIM_FLOW_SYMMETRIC = 1 /**< sqrt(max(P_s - |P_L|, 0)): eq. (10) as printed */
} sdre_sim_flow_law;

/** Friction mode of the moving mass. */
typedef enum sdre_sim_motion {
    SDRE_SIM_SLIDING_NEG = -1, /**< sliding, ydot < 0 */
    SDRE_SIM_STUCK = 0,        /**< at rest, static friction holds */
    SDRE_SIM_SLIDING_POS = 1   /**< sliding, ydot > 0 */
} sdre_sim_motion;

/** Most mode switches located inside one sub-step (a fixed loop bound). */
#define SDRE_SIM_MAX_EVENTS_PER_SUBSTEP 4u

/** Plant configuration. */
typedef struct sdre_sim_plant_config {
    sdre_model_params model;     /**< the plant's own parameters (may differ from the
                                      controller's model); ve_zero_substitute_V is unused */
    sdre_sim_flow_law flow_law;  /**< load-flow law */
    double stroke_limit_m;       /**< end stops at +/- this (m), 0.2 on the rig */
    sdre_sim_specimen specimen;  /**< the mounted isolator (kind none by default) */
} sdre_sim_plant_config;

/** Plant state. Caller-owned. */
typedef struct sdre_sim_plant {
    sdre_sim_plant_config cfg;
    double x[SDRE_MODEL_N];      /**< true state [ydot, y, P_L, vedot, ve] */
    double specimen_z;           /**< the specimen's hysteretic variable z (-), 0 at init */
    sdre_sim_motion motion;      /**< friction mode */
    double time_s;               /**< plant time (s) */
    uint32_t stick_events;       /**< sliding -> stuck transitions */
    uint32_t slip_events;        /**< stuck -> sliding transitions (break-away, reversal) */
    uint32_t stop_contacts;      /**< sub-steps that ended on an end stop */
    uint32_t unlocated_events;   /**< switches beyond SDRE_SIM_MAX_EVENTS_PER_SUBSTEP in a
                                      sub-step (taken at the sub-step's end; should stay 0) */
} sdre_sim_plant;

/** @brief Paper parameters (sdre_model_params_default), orifice flow, +/-0.2 m stroke, no
 *         specimen (sdre_sim_specimen_default(): kind none). */
void sdre_sim_plant_config_default(sdre_sim_plant_config *cfg);

/**
 * @brief Initialise @p p at rest: y = @p y0_m, P_L = 0, spool at its unpowered rest v_e0,
 *        stuck, time 0.
 * @return false when the configuration is not usable (sdre_model_params_check fails, a
 *         stroke limit that is not finite and positive, or sdre_sim_specimen_check fails);
 *         @p p is then untouched.
 */
bool sdre_sim_plant_init(sdre_sim_plant *p, const sdre_sim_plant_config *cfg, double y0_m);

/** @brief Force a state (tests, initial conditions). The friction mode follows the velocity:
 *         stuck when ydot == 0, else sliding in its direction. Position is clamped to the stroke. */
void sdre_sim_plant_set_state(sdre_sim_plant *p, const double x[SDRE_MODEL_N]);

/** @brief Load flow Q_L (m^3/s) of the configured law at spool @p ve_V and load pressure @p pl_Pa. */
double sdre_sim_plant_load_flow(const sdre_sim_plant_config *cfg, double ve_V, double pl_Pa);

/** @brief Break-away (= sliding) friction level F_c + mu N (N). */
double sdre_sim_plant_friction_level(const sdre_sim_plant_config *cfg);

/**
 * @brief Integrate over @p duration_s with valve command @p u_V held (zero-order hold), in
 *        @p substeps equal RK4 sub-steps with event location. A non-finite @p u_V is treated as
 *        0 V (an amplifier does not pass NaN); the state stays finite for finite parameters.
 */
void sdre_sim_plant_advance(sdre_sim_plant *p, double u_V, double duration_s, unsigned substeps);

/** @brief The specimen force F_s (N) at the plant's state (0 without a specimen). */
double sdre_sim_plant_specimen_force(const sdre_sim_plant *p);

/** @brief Chamber pressures P_A = (P_s + P_L)/2, P_B = (P_s - P_L)/2 (Pa). */
void sdre_sim_plant_chamber_pressures(const sdre_sim_plant *p, double *pa_Pa, double *pb_Pa);

/** @brief true when every state component (the specimen's z included) is finite. */
bool sdre_sim_plant_finite(const sdre_sim_plant *p);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_SIM_PLANT_H */
