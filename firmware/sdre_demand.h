/* Reference stage of the controller tick (internal): what the law tracks in this tick, the
 * demand, from the tick's setpoint. */
#ifndef SDRE_DEMAND_H
#define SDRE_DEMAND_H

#include <stdint.h>
#include "sdre_controller.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Lags of the estimates, indices of sdre_demand_lags(). */
enum { SDRE_DEMAND_LAG_POSITION = 0, SDRE_DEMAND_LAG_PRESSURE = 1, SDRE_DEMAND_LAG_SPOOL = 2,
       SDRE_DEMAND_LAGS = 3 };

/** The demand of one tick: desired state and feed-forward command. The law applies
 *  u = u_ff_V - K (x - x_d) (sdre_law.h). */
typedef struct sdre_demand {
    double x_d[SDRE_MODEL_N]; /**< desired state, SDRE_X_* order (m/s, m, Pa, V/s, V) */
    double u_ff_V;            /**< feed-forward command (V); 0 for a setpoint (the paper's law) */
} sdre_demand;

/**
 * @brief Demand of the setpoint @p sp: x_d = [ydot_d, y_d, 0, 0, 0], u_ff_V = 0. A NULL @p sp
 *        holds the estimated position @p x [SDRE_X_Y] at zero velocity.
 * @p d is filled in every case.
 * @return 0; SDRE_FAULT_SETPOINT when y_d or ydot_d is not finite or |y_d| > cfg->stroke_limit_m.
 */
uint32_t sdre_demand_from_setpoint(const sdre_controller_config *cfg,
                                   const sdre_model_params *inverse_model,
                                   const double lag_s[SDRE_DEMAND_LAGS], const sdre_setpoint *sp,
                                   const double x[SDRE_MODEL_N], sdre_demand *d);

/**
 * @brief sdre_demand_from_setpoint() with a specimen on the rod: in the tracking mode the
 *        inverse's load pressure includes the specimen force @p specimen_force = [F_s (N),
 *        dF_s/dt (N/s)] (the force observer's estimate at the tick), carried as a ramp to the
 *        time each entry of x_d is taken at. NULL, or the paper mode: no specimen term.
 * @return as sdre_demand_from_setpoint(); SDRE_FAULT_SETPOINT also for a non-finite
 *         @p specimen_force in the tracking mode.
 */
uint32_t sdre_demand_from_setpoint_loaded(const sdre_controller_config *cfg,
                                          const sdre_model_params *inverse_model,
                                          const double lag_s[SDRE_DEMAND_LAGS],
                                          const sdre_setpoint *sp,
                                          const double specimen_force[2],
                                          const double x[SDRE_MODEL_N], sdre_demand *d);

/** @brief The estimators' lags (s) the tracking demand compares with, once per configuration:
 *         the position and spool filters' 2 / w, the pressure recursion's (1 - alpha) / alpha
 *         ticks. */
void sdre_demand_lags(const sdre_controller_config *cfg, double lag_s[SDRE_DEMAND_LAGS]);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_DEMAND_H */
