/* Supervisor of the controller tick (internal): time, E-stop, stroke limit, frozen-position
 * plausibility, frozen readings, position residual and limit checks, the action of the latched
 * faults, the reference sequence (start-up, hold, controlled stop) and the choice between the
 * law's command and the safe command. The fault latch and the supervisor's memory are fields of
 * sdre_controller, passed in here (docs/faults.md). */
#ifndef SDRE_SUPERVISOR_H
#define SDRE_SUPERVISOR_H

#include <stdbool.h>
#include <stdint.h>
#include "sdre_controller.h"
#include "sdre_acquisition.h"
#include "sdre_law.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * @brief Time must move forward: the filters and the reference depend on it.
 * @return 0 when @p time_s is finite and either the first accepted time (*has_time false) or
 *         strictly later than *last_time_s: then *last_time_s = time_s and *has_time = true.
 *         SDRE_FAULT_TIME otherwise (NaN, infinite, equal or earlier): the memory is untouched.
 */
uint32_t sdre_supervisor_check_time(double time_s, bool *has_time, double *last_time_s);

/** @return SDRE_FAULT_ESTOP when the E-stop chain of @p m is open, 0 otherwise. */
uint32_t sdre_supervisor_check_estop(const sdre_measurement *m);

/**
 * @brief Checks of a freshly estimated state @p x (call once per estimator update).
 *
 * Stroke: |y| > cfg->stroke_limit_m. Plausibility (frozen position transducer): the model's flow
 * speed Psi(ve) ve sqrt(P_s - |P_L|) / A_p above cfg->plausibility_speed_m_s while
 * |ydot| < cfg->plausibility_ratio of it counts one tick of evidence in *implausible_ticks (capped
 * at cfg->plausibility_ticks); any other tick resets the run to 0. A speed or tick count of 0
 * disables the check (the run is left as it is).
 * @return the OR of SDRE_FAULT_STROKE_LIMIT and of SDRE_FAULT_POSITION_PLAUSIBILITY (once the
 *         run has reached cfg->plausibility_ticks); 0 when neither holds.
 */
uint32_t sdre_supervisor_check_state(const sdre_controller_config *cfg,
                                     const double x[SDRE_MODEL_N], uint32_t *implausible_ticks);

/** @return the most severe action of the bits in @p faults under @p cfg (sdre_fault_action_of()
 *          per bit); SDRE_ACTION_INDICATE for 0. */
sdre_fault_action sdre_supervisor_action(const sdre_controller_config *cfg, uint32_t faults);

/** @return the model's flow speed Q_L / A_p = Psi(ve) ve sqrt(P_s - |P_L|) / A_p (m/s) at spool
 *          @p ve_V (V) and load pressure @p pl_Pa (Pa); 0 where the headroom is not positive. */
double sdre_supervisor_flow_speed(const sdre_model_params *m, double ve_V, double pl_Pa);

/**
 * @brief Frozen readings. For each channel whose reading is valid (its bit not in @p invalid):
 *        a change of at least cfg->frozen_change_V x |scale| (SI) from the run's anchor starts a
 *        new run; otherwise the run grows by one tick (capped at cfg->frozen_ticks). An invalid
 *        channel's run restarts from its next valid reading.
 * @return the OR of SDRE_FAULT_POSITION_FROZEN, _PRESSURE_A_FROZEN, _PRESSURE_B_FROZEN,
 *         _SPOOL_FROZEN for the channels whose run has reached cfg->frozen_ticks; 0 when none
 *         has or cfg->frozen_ticks is 0.
 */
uint32_t sdre_supervisor_check_frozen(const sdre_controller_config *cfg,
                                      const sdre_measurement *m, uint32_t invalid,
                                      sdre_supervisor_state *s);

/**
 * @brief Position residual, from the raw readings of fully valid ticks. The flow implies the
 *        motion dt (v_k + v_k-1) / 2 - V_0 / (2 beta A_p) (P_L,k - P_L,k-1) per tick, v the flow
 *        speed at the spool and P_L readings; a plant whose flow gains and dead-band edges are
 *        within cfg->residual_rel of the model's gives v in an interval [v_lo, v_hi], so the
 *        motion over a block of ticks lies in an interval too. At each block's end, the part of
 *        the position reading's motion over the block outside that interval widened by
 *        cfg->residual_noise_m is the block's residual. Short blocks
 *        (cfg->residual_block_ticks) are judged alone; long ones
 *        (cfg->residual_drift_block_ticks) are summed with forgetting
 *        exp(-block / cfg->residual_slow_tau_s).
 * @return SDRE_FAULT_POSITION_RESIDUAL while the last short block's |residual| or the |sum|
 *         exceeds cfg->residual_abs_m; 0 otherwise, before the first block ends, or when
 *         cfg->residual_abs_m is 0.
 */
uint32_t sdre_supervisor_check_residual(const sdre_controller_config *cfg,
                                        const sdre_measurement *m, sdre_supervisor_state *s);

/**
 * @brief Limits on the raw readings of this tick, judged also while the loop is stopped (so a
 *        reset knows whether the cause has gone): |position| > cfg->stroke_limit_m when the
 *        position is valid, and |P_A - P_B| > cfg->load_pressure_limit_Pa for
 *        cfg->load_pressure_ticks consecutive ticks when both pressures are valid (run in @p s;
 *        a limit of 0 disables it; a tick without valid pressures ends the run).
 * @param invalid this tick's acquisition fault bits.
 * @return the OR of SDRE_FAULT_STROKE_LIMIT and SDRE_FAULT_LOAD_PRESSURE; 0 when neither.
 */
uint32_t sdre_supervisor_check_readings(const sdre_controller_config *cfg,
                                        const sdre_measurement *m, uint32_t invalid,
                                        sdre_supervisor_state *s);

/**
 * @brief Following error |x[SDRE_X_Y] - @p y_d_m| beyond cfg->following_error_m for
 *        cfg->following_error_ticks consecutive ticks (run in @p s; 0 disables the check).
 * @return SDRE_FAULT_FOLLOWING_ERROR, or 0.
 */
uint32_t sdre_supervisor_check_limits(const sdre_controller_config *cfg,
                                      const double x[SDRE_MODEL_N], double y_d_m,
                                      sdre_supervisor_state *s);

/** @return SDRE_FAULT_COMMAND_LIMIT when |@p u_unlimited_V| > cfg->command_limit_V has held
 *          for cfg->command_limit_ticks consecutive ticks (run in @p s), 0 otherwise or when
 *          cfg->command_limit_V is 0. */
uint32_t sdre_supervisor_check_command(const sdre_controller_config *cfg, double u_unlimited_V,
                                       sdre_supervisor_state *s);

/**
 * @brief The reference sequence: the setpoint the demand gets this tick, for the acting
 *        @p action, the estimated state @p x and the caller's setpoint @p sp (NULL: hold).
 *        INDICATE: STARTUP_HOLD (hold the position, taken from @p x when pending, for
 *        cfg->startup_hold_s), then APPROACH (setpoint + an offset closing at
 *        cfg->startup_speed_m_s), then FOLLOW (@p sp as it is). HOLD: the position of @p x when
 *        the action began. STOP: from the last reference's position and speed, decelerate at
 *        cfg->stop_deceleration_m_s2 to rest, then hold. SAFE and VALVE_OFF: no reference (the
 *        law does not run); the sequence waits for a reset.
 * @param[out] buf storage for the setpoint this function makes.
 * @return the setpoint to use: @p sp itself in FOLLOW (also NULL), else @p buf.
 */
const sdre_setpoint *sdre_supervisor_reference(const sdre_controller_config *cfg,
                                               sdre_fault_action action,
                                               const double x[SDRE_MODEL_N],
                                               const sdre_setpoint *sp, sdre_supervisor_state *s,
                                               sdre_setpoint *buf);

/** @brief Note the reference position @p position_m (m) and velocity @p velocity_m_s (m/s) the
 *         law got this tick (where a controlled stop starts from). */
void sdre_supervisor_note_reference(sdre_supervisor_state *s, double position_m,
                                    double velocity_m_s);

/**
 * @brief The outputs of a tick. When the action of @p faults_latched is below SDRE_ACTION_SAFE
 *        and a law output @p law is given: the law's command law->u_V with the valve enabled,
 *        its change since the last command limited to cfg->command_slew_V_per_s x tick (when
 *        that is > 0 and @p s is not NULL). Otherwise the safe command cfg->valve_safe_V (spool
 *        centred, no flow), the valve enabled unless the action is SDRE_ACTION_VALVE_OFF.
 *        @p s (may be NULL) remembers the command written.
 * @return SDRE_TICK_CONTROL (law applied, law->gain_status SDRE_OK), SDRE_TICK_HELD_GAIN (law
 *         applied with the held gain), or SDRE_TICK_SAFE (safe command).
 */
sdre_tick_outcome sdre_supervisor_outputs(const sdre_controller_config *cfg,
                                          uint32_t faults_latched, const sdre_law_output *law,
                                          sdre_supervisor_state *s, sdre_hal_outputs *out);

/** @brief Restart the detectors' runs and windows and the start-up sequence (init, reset), and
 *         set what @p cfg fixes for them (the drift residual's forgetting). */
void sdre_supervisor_restart(const sdre_controller_config *cfg, sdre_supervisor_state *s);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_SUPERVISOR_H */
