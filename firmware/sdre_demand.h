/* Reference stage of the controller tick (internal): what the law tracks in this tick, the
 * demand, from the tick's setpoint. */
#ifndef SDRE_DEMAND_H
#define SDRE_DEMAND_H

#include <stdbool.h>
#include <stdint.h>
#include "sdre_controller.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Lags of the estimates, indices of sdre_demand_memory::lag_s. */
enum { SDRE_DEMAND_LAG_POSITION = 0, SDRE_DEMAND_LAG_PRESSURE = 1, SDRE_DEMAND_LAG_SPOOL = 2,
       SDRE_DEMAND_LAGS = 3 };

/** The demand of one tick: desired state and feed-forward command. The law applies
 *  u = u_ff_V - K (x - x_d) (sdre_law.h). */
typedef struct sdre_demand {
    double x_d[SDRE_MODEL_N]; /**< desired state, SDRE_X_* order (m/s, m, Pa, V/s, V) */
    double u_ff_V;            /**< feed-forward command (V); 0 for a setpoint (the paper's law) */
} sdre_demand;

/** @brief Whether the tracking demand's history holds the lags of @p cfg (valid filter
 *         bandwidths, tick and lead): the lead plus the spool's and the pressure's lag below
 *         SDRE_DEMAND_HISTORY - 1 ticks. */
bool sdre_demand_history_fits(const sdre_controller_config *cfg);

/** @brief @p m for the configuration @p cfg (checked by the caller; @p m fully written): the
 *         inverse's plan for cfg->model (the model handed to sdre_demand_from_setpoint() may
 *         differ from it only in the fields the adaptation changes), the
 *         estimators' lags (the position and spool filters' 2 / w, the pressure recursion's
 *         (1 - alpha) / alpha ticks), the Taylor powers at the lead and at the position's lag,
 *         the interpolation of the pressure's and the spool's lags, and an empty history (the
 *         first tracking tick fills it with its own entry, as if the reference had been at rest
 *         there). */
void sdre_demand_init(const sdre_controller_config *cfg, sdre_demand_memory *m);

/**
 * @brief The demand of the tick for the setpoint @p sp; called once a tick (the tracking mode's
 *        history advances one entry a call).
 *
 * Paper mode: x_d = [ydot_d, y_d, 0, 0, 0], u_ff_V = 0; @p m, @p inverse_model and
 * @p specimen_force are not used. A NULL @p sp holds the estimated position @p x [SDRE_X_Y] at
 * zero velocity.
 *
 * Tracking mode: u_ff_V is the model inverse (@p inverse_model) of @p sp carried half a tick
 * ahead (cfg->feedforward_lead_s); each entry of x_d is the reference at the time its estimate
 * describes, the tick less that estimate's lag: y_d and ydot_d from @p sp's Taylor series,
 * P_L_d, vedot_d and ve_d interpolated (cubic Hermite, with their rates) between the two
 * entries of the history that bracket the lag. @p specimen_force = [F_s (N), dF_s/dt (N/s)]
 * (the force observer's estimate) enters the inverse's load pressure, carried as a ramp to the
 * lead; NULL: no specimen term.
 *
 * @p d is filled in every case; on a fault with the hold x_d = [0, y_d, 0, 0, 0], u_ff_V = 0,
 * and the tracking history starts afresh at the next accepted tick.
 * @return 0; SDRE_FAULT_SETPOINT when y_d or ydot_d is not finite or |y_d| >
 *         cfg->stroke_limit_m, and in the tracking mode also for a non-finite higher derivative,
 *         specimen force or feed-forward, or a reference the inverse refuses.
 */
uint32_t sdre_demand_from_setpoint(const sdre_controller_config *cfg,
                                   const sdre_model_params *inverse_model,
                                   sdre_demand_memory *m, const sdre_setpoint *sp,
                                   const double specimen_force[2],
                                   const double x[SDRE_MODEL_N], sdre_demand *d);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_DEMAND_H */
