/**
 * @file sdre_estimator.h
 * @brief Estimation stage of the controller tick: the state x = [ydot, y, P_L, vedot, ve] from
 *        one tick's calibrated readings.
 *
 * Position and spool LVDT each pass a critically damped second-order state-variable filter (SVF)
 * x'' + 2 w x' + w^2 x = w^2 u, discretised exactly for the tick with a first-order hold (an input
 * linear between samples). Its two states are the filtered signal and its derivative, so ydot and
 * vedot come out band-limited (noise gain bounded by the bandwidth) instead of from a raw
 * difference quotient; a sampled ramp's rate is exact and its value lags by 2 / w.
 * P_L = P_A - P_B passes a first-order low-pass, alpha = 1 - e^{-2 pi f T}.
 * The first reading after sdre_estimator_init() or sdre_estimator_restart() primes the filters
 * (value = reading, rate 0, P_L estimate = reading).
 *
 * The controller (sdre_controller.h) passes only fully valid readings, so an invalid one never
 * reaches the estimate.
 */
#ifndef SDRE_ESTIMATOR_H
#define SDRE_ESTIMATOR_H

#include <stdbool.h>
#include "sdre_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Second-order state-variable filter: critically damped low-pass, discretised exactly for an
 *  input linear between samples (first-order hold). */
typedef struct sdre_svf {
    double phi[4];    /**< transition matrix, row-major */
    double gamma[2];  /**< input vector of the sample value */
    double gamma1[2]; /**< input vector of the slope between samples */
    double inv_tick;  /**< 1 / tick (1/s) */
    double value;     /**< filtered signal */
    double rate;      /**< its derivative (per s) */
    double last_input; /**< previous sample */
} sdre_svf;

/** @brief Design @p f: critically damped, bandwidth @p bandwidth_hz (Hz), period @p tick_s (s);
 *         value, rate and last input are set to 0. */
void sdre_svf_design(sdre_svf *f, double bandwidth_hz, double tick_s);
/** @brief Start @p f at rest on @p input (value = input, rate = 0). */
void sdre_svf_prime(sdre_svf *f, double input);
/** @brief One tick: the input ramps linearly from the previous sample to @p input. */
void sdre_svf_update(sdre_svf *f, double input);

/** Estimator state. Caller-owned (the controller embeds one); treat the fields as read-only. */
typedef struct sdre_estimator {
    sdre_svf position_filter;    /**< value y (m), rate ydot (m/s) */
    sdre_svf spool_filter;       /**< value ve (V), rate vedot (V/s) */
    double pressure_alpha;       /**< P_L low-pass coefficient 1 - e^{-2 pi f T} (-) */
    double pressure_filtered_Pa; /**< P_L estimate (Pa) */
    bool primed;                 /**< the filters hold a valid reading */
} sdre_estimator;

/**
 * @brief Design the filters for the tick @p tick_s (s) and the bandwidths (Hz) of the position
 *        SVF, the spool SVF and the P_L low-pass; all estimates 0, not primed.
 *
 * The bandwidths must lie in (0, 0.5 / tick_s) and tick_s must be finite and positive (the
 * controller's configuration check guarantees both); other values give meaningless filters.
 * Returns nothing; a NULL @p est is ignored.
 */
void sdre_estimator_init(sdre_estimator *est, double position_filter_hz, double spool_filter_hz,
                         double pressure_filter_hz, double tick_s);

/**
 * @brief One tick of valid readings: position (m), chamber pressures (Pa), spool (V).
 *
 * Not primed: the filters take the readings (value = reading, rate 0, P_L estimate = P_A - P_B)
 * and the estimator is primed. Primed: one SVF step each and one low-pass step
 * P_L += alpha (P_A - P_B - P_L). Returns nothing; a NULL @p est is ignored.
 */
void sdre_estimator_update(sdre_estimator *est, double position_m, double pressure_a_Pa,
                           double pressure_b_Pa, double spool_V);

/**
 * @brief The estimated state x = [ydot (m/s), y (m), P_L (Pa), vedot (V/s), ve (V)]
 *        (SDRE_X_* order). Returns nothing; with a NULL argument nothing is written.
 */
void sdre_estimator_state(const sdre_estimator *est, double x[SDRE_MODEL_N]);

/**
 * @brief Restart: the next sdre_estimator_update() primes the filters again (after an operator
 *        reset, whose readings may have jumped). The filter design is kept. Returns nothing; a
 *        NULL @p est is ignored.
 */
void sdre_estimator_restart(sdre_estimator *est);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_ESTIMATOR_H */
