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

/** Specimen-force observer: the force the specimen exerts on the rod, from the position reading
 *  and the measured load pressure through the model's force balance (7),
 *  m yddot + sigma ydot + F_f + F = A_p P_L, with F modelled as a ramp (F, dF/dt as states).
 *  States [y, ydot, F, dF/dt], the innovation y_reading - y; the four error poles all at
 *  -2 pi bandwidth, so a constant or ramp force is estimated without steady error. Friction:
 *  (F_c + mu N) sgn(ydot) while |ydot| >= stick_speed; below it the friction takes whatever of the
 *  net force it can hold (at most F_c + mu N): the stuck mass of the rig, so that at a turn of
 *  the motion, where the rig's friction reverses, the reversal is not read as specimen force. */
typedef struct sdre_force_observer {
    double gain[4];        /**< innovation gains of y, ydot, F, dF/dt */
    double mass_kg;        /**< model m (kg) */
    double viscous_Ns_m;   /**< model sigma (N s/m) */
    double area_m2;        /**< model A_p (m^2) */
    double friction_N;     /**< model F_c + mu N (N) */
    double stick_speed_m_s; /**< below this estimated speed the friction may stick (m/s) */
    double tick_s;         /**< period (s) */
    double position_m;     /**< estimated y (m) */
    double velocity_m_s;   /**< estimated ydot (m/s) */
    double force_N;        /**< estimated specimen force F (N); 0 before the first reading */
    double force_rate_N_s; /**< estimated dF/dt (N/s); 0 before the first reading */
    bool primed;           /**< the observer holds a valid reading */
} sdre_force_observer;

/**
 * @brief Design @p obs for the model @p p, the bandwidth @p bandwidth_hz (Hz, the error poles),
 *        the stick speed @p stick_speed_m_s (m/s) and the tick @p tick_s (s); estimates 0, not
 *        primed. The caller checks the arguments (finite, positive; 2 pi bandwidth tick < 1 for
 *        a stable discrete observer). Returns nothing; a NULL argument is ignored.
 */
void sdre_force_observer_init(sdre_force_observer *obs, const sdre_model_params *p,
                              double bandwidth_hz, double stick_speed_m_s, double tick_s);

/**
 * @brief One tick of valid readings: position (m) and load pressure P_A - P_B (Pa). The first
 *        after init or sdre_force_observer_restart() primes it: y = reading, ydot = 0,
 *        dF/dt = 0 and F = A_p P_L (at rest, the friction taken as 0). Returns nothing; a NULL
 *        @p obs is ignored.
 */
void sdre_force_observer_update(sdre_force_observer *obs, double position_m,
                                double load_pressure_Pa);

/** @brief The next update primes again; the estimates keep their last values until then.
 *         Returns nothing; a NULL @p obs is ignored. */
void sdre_force_observer_restart(sdre_force_observer *obs);

/** Estimator state. Caller-owned (the controller embeds one); treat the fields as read-only. */
typedef struct sdre_estimator {
    sdre_svf position_filter;    /**< value y (m), rate ydot (m/s) */
    sdre_svf spool_filter;       /**< value ve (V), rate vedot (V/s) */
    double pressure_alpha;       /**< P_L low-pass coefficient 1 - e^{-2 pi f T} (-) */
    double pressure_filtered_Pa; /**< P_L estimate (Pa) */
    bool primed;                 /**< the filters hold a valid reading */
} sdre_estimator;

/**
 * @brief The P_L low-pass coefficient alpha = 1 - e^{-2 pi f T} of the bandwidth @p
 *        pressure_filter_hz (Hz) at the tick @p tick_s (s): the recursion y += alpha (u - y)
 *        lags a slow input by (1 - alpha) / alpha ticks (the tracking demand compensates that).
 * @return alpha, in (0, 1) for a bandwidth and a tick that are finite and positive (the
 *         controller's configuration check guarantees both; others are not checked).
 */
double sdre_estimator_pressure_alpha(double pressure_filter_hz, double tick_s);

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
