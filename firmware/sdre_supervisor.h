/* Supervisor of the controller tick (internal): time, E-stop, stroke limit and frozen-position
 * plausibility checks, and the choice between the law's command and the safe command. The
 * fault latch and the supervisor's memory (last time, run of implausible ticks) are fields of
 * sdre_controller, passed in here. */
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

/**
 * @brief The outputs of a tick. With @p faults_latched == 0 and a law output @p law: the law's
 *        command law->u_V with the valve enabled. Otherwise (a fault latched, or @p law NULL)
 *        the safe command cfg->valve_safe_V (spool centred, no flow), the valve enabled unless
 *        SDRE_FAULT_ESTOP is latched.
 * @return SDRE_TICK_CONTROL (law applied, law->gain_status SDRE_OK), SDRE_TICK_HELD_GAIN (law
 *         applied with the held gain), or SDRE_TICK_SAFE (safe command).
 */
sdre_tick_outcome sdre_supervisor_outputs(const sdre_controller_config *cfg,
                                          uint32_t faults_latched, const sdre_law_output *law,
                                          sdre_hal_outputs *out);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_SUPERVISOR_H */
