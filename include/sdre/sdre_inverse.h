/**
 * @file sdre_inverse.h
 * @brief Flat-output inverse of the controller's model (eq. 13): from the reference y_d and its
 *        derivatives of order 1..5, the state x_d the model passes through while it follows y_d
 *        exactly and the valve command u_ff that drives it there.
 *
 * The position y is a flat output of (7), (9)-(12): every state and the input are functions of y
 * and its derivatives (docs/design.md section 1 for the equations and the parameter names):
 *
 *     P_L  = (m y'' + sigma y' + F_s tanh(y'/v_s)) / A_p        (7), F_s = F_c + mu N
 *     Q_L  = A_p y' + V_0/(2 beta) P_L'                          (9)
 *     o    = Q_L / sqrt(P_s - |P_L|)                             (10), the opening Psi(ve) ve
 *     ve   = v_ep + o/k_qp (o > 0),  v_en + o/k_qn (o < 0)      (11) inverted
 *     u    = (ve''/w^2 + (2 zeta/w) ve' + ve - v_e0) / k_e      (12) inverted
 *
 * Each quantity is carried with its first three time derivatives (a truncated Taylor "jet"): the
 * chain needs P_L to order 3 and ve to order 2, which uses y^(5); ve' and ve'' are the exact
 * derivatives of ve, so x_d = [y', y, P_L, ve', ve] is a trajectory of the model.
 *
 * Where the exact inverse does not exist or is not smooth, and what is done there:
 * - Friction: the model's (F_c + mu N) sgn(ydot) has no derivative at ydot = 0; tanh(ydot/v_s)
 *   replaces sgn (equal to it within 1e-9 once |ydot| > 10.7 v_s), with v_s growing with the
 *   acceleration so that a fast turn's reversal does not ask for more oil than the valve has.
 * - Dead band: at zero flow any ve in [v_en, v_ep] fits and the exact inverse jumps between the
 *   edges. Over a band of openings around zero flow, 2 Q_w/sqrt(P_s) wide (Q_w, a flow, is the
 *   blend width: 2 Q_w of flow at zero load), ve runs from the negative branch through ve = 0
 *   (the centred spool, at zero flow) to the positive branch, steepest at zero flow, with its
 *   slope falling along a smoothstep to each branch's and value, slope, curvature and third
 *   derivative matched at the joints: ve, ve' and ve'' are continuous, and ve is monotone in the
 *   flow, so a flow that dithers around 0 moves the spool a little, never from edge to edge. The
 *   crossing takes about 2 Q_w / |dQ_L/dt|, and at least deadband_valve_time_constants
 *   valve time constants (Q_w grows with A_p |y''| for turns faster than the paper sine's). Inside the blend the model passes less flow than
 *   Q_L (none in the band).
 * - |P_L| >= P_s admits no flow. Above a knee the pressure is compressed smoothly (C^4) toward
 *   pressure_limit_fraction P_s, which it never reaches.
 * - The spool is likewise compressed toward v_e0 +/- k_e command_limit_V (the spool's steady
 *   range over the command range) and the command toward +/- command_limit_V.
 * - At P_L = 0 the model's sqrt(P_s - |P_L|) has a kink; ve stays continuous there, ve' and so
 *   u_ff step (27 mV on the paper's 40 mm 1 Hz sine, where P_L changes sign inside the dead-band
 *   blend); the inverse of a model with a kink cannot be smoother.
 *
 * With the defaults, the paper's sine needs |u_ff| up to 4.5 V while cruising and 6.0 V at the
 * turns, and spends 24 ms of each cycle in the dead-band blend. Cost: one tanh, four sqrt (two
 * more per limiter above its knee) and about 180 flops per call; no loops but the fixed ones over the jet orders.
 */
#ifndef SDRE_INVERSE_H
#define SDRE_INVERSE_H

#include <stdbool.h>
#include "sdre_status.h"
#include "sdre_model.h"
#include "sdre_trajectory.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Outcome of sdre_inverse_compute(). */
typedef enum sdre_inverse_status {
    SDRE_INVERSE_OK = 0,              /**< no limiter acted: x_d, u_ff follow y_d exactly
                                           (within the friction smoothing and the dead-band
                                           blend) */
    SDRE_INVERSE_BEYOND_CAPACITY = 1, /**< the motion needs more pressure, spool travel or
                                           command than the limits allow (flags in the output);
                                           x_d and u_ff are the limited, finite values */
    SDRE_INVERSE_INVALID_INPUT = 2,   /**< NULL, NaN/Inf in the reference, parameters that fail
                                           sdre_model_params_check() or a configuration that
                                           fails sdre_inverse_config_check(); the output (when
                                           not NULL) is the rest state, finite */
    SDRE_INVERSE_STATUS_COUNT = 3     /**< number of codes (sentinel, not a status) */
} sdre_inverse_status;

/** @return "ok", "beyond_capacity", "invalid_input"; "unknown" outside the enum. */
const char *sdre_inverse_status_name(sdre_inverse_status status);

/** Choices of the inverse; sdre_inverse_config_default() gives the values below, the reasons are
 *  in its source. */
typedef struct sdre_inverse_config {
    double friction_smoothing_speed_m_s; /**< v_s0 of tanh(ydot/v_s), v_s = v_s0 sqrt(1 +
                                              (y''/a_s)^2) (m/s), > 0; default 0.01 */
    double deadband_blend_flow_m3_s;     /**< Q_w, the widest flow over which the dead band is
                                              crossed at a turn slower than the valve's limit
                                              (deadband_valve_time_constants) (m^3/s), > 0;
                                              default 1e-4 */
    double deadband_crossing_time_s;     /**< the blend's width follows the flow's rate,
                                              |dQ_L/dt| times this (s), between
                                              SDRE_INVERSE_NARROWEST_BLEND Q_w and Q_w: a slow
                                              motion crosses the dead band as
                                              quickly as a fast one; > 0; default 0.01 */
    double deadband_valve_time_constants; /**< the crossing lasts at least this many valve time
                                              constants 1/(zeta w): the widest blend grows to
                                              A_p |y''| times half that time, > 0; default 1.35 */
    double friction_smoothing_acceleration_m_s2; /**< a_s: the friction smoothing speed is
                                              v_s0 sqrt(1 + (y''/a_s)^2), so a faster turn
                                              reverses the friction over a comparable time
                                              (m/s^2), > 0; default 2 */
    double pressure_limit_fraction;      /**< |P_L| stays below this fraction of P_s, in (0, 1);
                                              default 0.95 */
    double command_limit_V;              /**< |u_ff| limit, the DAC range (V), > 0; default 10 */
    double saturation_knee_fraction;     /**< each limiter is the identity up to this fraction of
                                              its limit, in (0, 1); default 0.9 */
} sdre_inverse_config;

/** The narrowest dead-band blend, as a fraction of deadband_blend_flow_m3_s: the width of a
 *  motion at constant flow (no flow rate to tie the width to). 5 % of the default Q_w is the
 *  flow of 0.5 mm/s of piston speed, about six times the rms speed that a table's 1 um/sqrt(Hz)
 *  white floor keeps through the 8 Hz smoother: a record's quiet stretch does not throw the
 *  spool across the dead band on the floor's noise (at 0.1 % it did, with 3.5-6 V spikes). */
#define SDRE_INVERSE_NARROWEST_BLEND 5e-2

/** @brief Fill @p cfg with the defaults (documented on each field). */
void sdre_inverse_config_default(sdre_inverse_config *cfg);

/**
 * @brief Check a configuration: every field finite and in its range (see the fields).
 * @return SDRE_OK, or SDRE_INVALID_INPUT (also for NULL).
 */
sdre_status sdre_inverse_config_check(const sdre_inverse_config *cfg);

/** What the model needs to follow the reference. */
typedef struct sdre_inverse_output {
    double state[SDRE_MODEL_N]; /**< x_d = [ydot_d (m/s), y_d (m), P_L_d (Pa), vedot_d (V/s),
                                     ve_d (V)], indices SDRE_X_YDOT .. SDRE_X_VE */
    double command_V;           /**< u_ff (V) */
    double load_pressure_rate[2]; /**< dP_L_d/dt (Pa/s) and d2P_L_d/dt2 (Pa/s^2): P_L_d a
                                       short time h away is P_L + h (P' + h P''/2) */
    double spool_acceleration_V_s2; /**< d2ve_d/dt2 (V/s^2) */
    double load_flow_m3_s;      /**< Q_L the motion asks of the valve (m^3/s) */
    bool in_deadband_blend;     /**< the opening is inside the dead-band blend */
    bool pressure_limited;      /**< |P_L| was compressed (the motion needs more than the knee) */
    bool spool_limited;         /**< ve was compressed toward the spool range */
    bool command_limited;       /**< u_ff was compressed toward command_limit_V */
} sdre_inverse_output;

/**
 * @brief The flat-output inverse of the model with parameters @p p at reference @p ref.
 * @param p   the controller's model parameters (the same the gain uses).
 * @param cfg choices of the inverse; NULL means sdre_inverse_config_default().
 * @param ref y_d and its derivatives of order 0..5 (sdre_trajectory.h).
 * @param out written on every status when not NULL, always finite (unlike the gain functions,
 *            which leave their output untouched on failure: here the caller gets a defined
 *            command it may send, never a stale or non-finite one).
 * @return SDRE_INVERSE_OK; SDRE_INVERSE_BEYOND_CAPACITY when a limiter acted or an
 *         intermediate overflowed (then out is the rest state at y_d, all flags set);
 *         SDRE_INVERSE_INVALID_INPUT for NULL @p p, @p ref or @p out, a non-finite reference,
 *         parameters or configuration that fail their checks (out: the rest state: ydot_d,
 *         P_L_d, vedot_d, ve_d = 0, y_d = y[0] when finite else 0, u_ff = -v_e0/k_e when the
 *         parameters pass their check else 0; flags clear).
 */
sdre_inverse_status sdre_inverse_compute(const sdre_model_params *p,
                                         const sdre_inverse_config *cfg,
                                         const sdre_flat_reference *ref,
                                         sdre_inverse_output *out);

/**
 * @brief The inverse with a specimen on the rod: (7) becomes
 *        A_p P_L = m y'' + sigma y' + F_f + F_s, with F_s the force the specimen exerts on the rod
 *        along the reference, given with its first three time derivatives.
 * @param specimen_force F_s (N), dF_s/dt (N/s), d2F_s/dt2 (N/s^2), d3F_s/dt3 (N/s^3); NULL: no
 *        specimen (sdre_inverse_compute()).
 * @return as sdre_inverse_compute(); SDRE_INVERSE_INVALID_INPUT also for a non-finite entry of
 *         @p specimen_force (out: the rest state described there).
 */
sdre_inverse_status sdre_inverse_compute_loaded(const sdre_model_params *p,
                                                const sdre_inverse_config *cfg,
                                                const sdre_flat_reference *ref,
                                                const double specimen_force[4],
                                                sdre_inverse_output *out);

/** The constants of an evaluation that depend on the configuration and on the model's fields
 *  the adaptation leaves alone (friction, piston, oil, supply, valve dynamics): its divisions
 *  and a square root, computed once by sdre_inverse_plan_init() instead of every tick. */
typedef struct sdre_inverse_plan {
    double inv_smoothing_speed_s_m;      /**< 1 / friction_smoothing_speed_m_s (s/m) */
    double inv_smoothing_accel_s2_m;     /**< 1 / friction_smoothing_acceleration_m_s2 (s^2/m) */
    double friction_N;                   /**< F_c + mu N (N) */
    double inv_piston_area_m2;           /**< 1 / A_p (1/m^2) */
    double compliance_m3_Pa;             /**< V_0 / (2 beta) (m^3/Pa) */
    double pressure_limit_Pa;            /**< pressure_limit_fraction P_s (Pa) */
    double pressure_knee_Pa;             /**< saturation_knee_fraction of that (Pa) */
    double inv_root_supply;              /**< 1 / sqrt(P_s) (Pa^-0.5) */
    double valve_time_s;                 /**< deadband_valve_time_constants / (zeta w) (s) */
    double inv_natural_freq_s;           /**< 1 / w (s) */
} sdre_inverse_plan;

/**
 * @brief The plan of the inverse for the model @p p and the configuration @p cfg (NULL: the
 *        defaults); @p plan is fully written on SDRE_OK.
 * @return SDRE_OK; SDRE_INVALID_INPUT for NULL @p p or @p plan, or parameters or a
 *         configuration that fail their checks (@p plan untouched).
 */
sdre_status sdre_inverse_plan_init(const sdre_model_params *p, const sdre_inverse_config *cfg,
                                   sdre_inverse_plan *plan);

/**
 * @brief The steady speed the model's valve holds at a constant command of magnitude
 *        @p command_V, in each direction: the speed v > 0 at which the orifice flow at the spool
 *        v_e0 + k_e u (u = +command_V rising, -command_V falling) across the pressure the steady
 *        load needs, P_L = (sigma v + F_c + mu N)/A_p, equals A_p v. With
 *        c = k (|v_e - v_edge|), A_p v = c sqrt(P_s - P_L) is a quadratic in v, solved in closed
 *        form: v = 2 c^2 P_r / (b + sqrt(b^2 + 4 A_p^2 c^2 P_r)), b = c^2 sigma / A_p,
 *        P_r = P_s - (F_c + mu N)/A_p. An acceleration or a specimen force needs more pressure
 *        and lowers the speed; this is the bound of cruising, the table's peak-speed stretches.
 * @param p         the model parameters (the controller's).
 * @param command_V the command's magnitude (V), finite and > 0.
 * @param rise_m_s  the rising capacity (m/s), written on SDRE_OK.
 * @param fall_m_s  the falling capacity (m/s, a magnitude), written on SDRE_OK.
 * @return SDRE_OK; SDRE_INVALID_INPUT for a NULL pointer, parameters that fail
 *         sdre_model_params_check(), a command not finite or <= 0, a command whose spool stays
 *         inside the dead band in either direction, or a friction that needs the whole supply
 *         pressure (no speed in either direction); outputs untouched then.
 */
sdre_status sdre_inverse_speed_capacity(const sdre_model_params *p, double command_V,
                                        double *rise_m_s, double *fall_m_s);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_INVERSE_H */
