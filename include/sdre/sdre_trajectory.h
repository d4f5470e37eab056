/**
 * @file sdre_trajectory.h
 * @brief The desired position y_d(t) with its time derivatives of order 0..5, in real time: a sine
 *        with analytic derivatives, and a uniformly sampled table smoothed with preview.
 *
 * A tracking law needs y_d and enough derivatives to invert the fifth-order model (eq. 13):
 * sdre_inverse.h turns the six values into a consistent state and a feed-forward command.
 *
 * The table smoother. The table is known in advance, so the value at t may use samples after t.
 * Its output is one smooth function Y(t) = (w_h * L)(t), the convolution of L, the piecewise
 * linear interpolant of the samples (held constant before the first and after the last sample),
 * with a kernel w_h of compact support [-h, h]. Every derivative returned is the exact
 * derivative of that Y, so y[k+1] is the time derivative of y[k]. Written through the kinks of L
 * (slope change kappa_j = (y_{j+1} - 2 y_j + y_{j-1})/dt at t_j), only the samples within h of t
 * enter:
 *
 *     Y(t)      = l(t) + sum_j kappa_j S2(t - t_j)       l: the segment of L entering the window
 *     Y'(t)     = l'   + sum_j kappa_j S1(t - t_j)       S1 = integral of w_h, S2 = of S1
 *     Y^(k)(t)  = sum_j kappa_j w_h^(k-2)(t - t_j)       k = 2..5
 *
 * The kernel: w(s) = C (1 - s^2)^10 (1 - (25/3) s^2) on |s| <= 1, C = 6084351/2097152 (unit
 * mass), w_h(tau) = w(tau/h)/h. It is even, has vanishing second moment (a fourth-order kernel:
 * the gain at low frequency is 1 - (omega h)^4/5400) and is C^9, so y^(5) (which uses w''') is
 * smooth. Exactness: a ramp table gives Y = L exactly, every order; for a parabola L has the
 * interpolation error a (t - t_i)(t_{i+1} - t) of mean a dt^2/6, so Y is that much above the
 * parabola and every derivative of order >= 1 is exact; for a cubic term c3 t^3 it adds
 * c3 dt^2 t/2 on average, so orders >= 2 are exact and value and slope carry that known bias.
 * "Exact" is up to rounding and the aliasing of the sampled kernel (by Poisson summation, the
 * spectrum of w^(k-2) at the sampling frequency): for a parabola, y^(3), y^(4), y^(5) come within
 * 5e-9, 5e-7, 5e-5 of |y''| h^(2-k) at the minimum of SDRE_TRAJECTORY_MIN_HALF_SAMPLES samples
 * per half-width, and within 1e-11, 1e-10, 3e-9 at 58 (5 Hz on a 200 Hz table).
 *
 * Bandwidth B (Hz): the frequency where the kernel's gain is 1/2; h = SDRE_TRAJECTORY_KERNEL_HB/B.
 * The gain of a sine of frequency f is W(2 pi f) sinc^2(pi f dt) (kernel times linear
 * interpolation); the sine comes out scaled by it, with no phase lag. White noise of standard
 * deviation sigma per sample gives y^(k) of expected RMS at most
 * sigma sqrt(dt) h^-(k + 1/2) ||w^(k)||_2
 * (Parseval; ||w^(k)||_2 = 1.536, 7.558, 56.88, 512.4, 5170, 56578 for k = 0..5): it grows as
 * B^(k + 1/2) and is set by B, not by the sample period.
 *
 * Cost: one pass over the 2h/dt = 2.88/(B dt) samples of the window, about 110 flops each (some
 * 20 ns on a desktop x86 core: 2.5 us for a 200 Hz table at 5 Hz, 12 us for 1 kHz), no search.
 */
#ifndef SDRE_TRAJECTORY_H
#define SDRE_TRAJECTORY_H

#include <stddef.h>
#include <stdbool.h>
#include "sdre_status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SDRE_FLAT_ORDER 5 /**< highest derivative of the reference the model inverse needs */

/** The reference and its derivatives: y[k] = d^k y_d / dt^k in m/s^k (y[0] in m, y[1] in m/s,
 *  y[2] in m/s^2, y[3] in m/s^3, y[4] in m/s^4, y[5] in m/s^5). */
typedef struct sdre_flat_reference {
    double y[SDRE_FLAT_ORDER + 1];
} sdre_flat_reference;

/** Sine reference: y_d = offset + amplitude sin(2 pi f t). */
typedef struct sdre_trajectory_sine {
    double amplitude_m;  /**< (m), any finite value */
    double frequency_hz; /**< (Hz), >= 0 */
    double offset_m;     /**< (m) */
} sdre_trajectory_sine;

/**
 * @brief The sine and its derivatives of order 0..5 at @p time_s, from one sin and one cos.
 * @return SDRE_OK; SDRE_INVALID_INPUT for NULL, a non-finite field or time, a negative
 *         frequency, or a result that overflows; @p out is untouched then.
 */
sdre_status sdre_trajectory_sine_eval(const sdre_trajectory_sine *sine, double time_s,
                                      sdre_flat_reference *out);

/** A position table uniformly sampled in time: time_s[i] = time_s[0] + i sample_period_s. The
 *  arrays are the caller's and must outlive every smoother that refers to them. The smoother
 *  reads time_s[0] and the sample period only (sample i is at t_0 + i dt, no search), so the
 *  table must pass sdre_trajectory_table_check(). */
typedef struct sdre_trajectory_table {
    const double *time_s;     /**< sample times (s) */
    const double *position_m; /**< positions (m) */
    size_t count;             /**< number of samples, >= 2 */
    double sample_period_s;   /**< dt (s), > 0 */
} sdre_trajectory_table;

/** Largest deviation of time_s[i] from time_s[0] + i dt that the check accepts, as a fraction of
 *  dt (a table written from a rounded time column passes; a missing sample does not). */
#define SDRE_TRAJECTORY_UNIFORM_TOLERANCE 1e-6

/**
 * @brief Check a table: non-NULL arrays, count >= 2, dt finite and > 0, every time and position
 *        finite, times strictly increasing and uniform (|t_i - t_0 - i dt| <= tolerance dt).
 * @return SDRE_OK, or SDRE_INVALID_INPUT (also for NULL).
 */
sdre_status sdre_trajectory_table_check(const sdre_trajectory_table *table);

/** Kernel half-width times bandwidth: h = SDRE_TRAJECTORY_KERNEL_HB / B (s), where the gain of
 *  w_h is 1/2 at B Hz (computed from the kernel's cosine transform, W(9.05435) = 1/2). */
#define SDRE_TRAJECTORY_KERNEL_HB 1.441044288797980
/** Default bandwidth (Hz). It keeps 99.8 % of a 1 Hz sine and 93.8 % of 2.5 Hz, and halves 5 Hz:
 *  above that the loop cannot follow anyway (the slowest closed-loop pole of the design example
 *  in docs/design.md section 3 is -51.5 1/s, 8.2 Hz), and what a record holds there is mostly
 *  its noise floor, which y^(5) would amplify as f^5. */
#define SDRE_TRAJECTORY_DEFAULT_BANDWIDTH_HZ 5.0
/** Most samples one evaluation reads (2h/dt + 1); bounds the loop and the cost. */
#define SDRE_TRAJECTORY_MAX_TAPS 2048u
/** Fewest samples per kernel half-width (h/dt): below it the sampled kernel aliases visibly in
 *  y^(5). */
#define SDRE_TRAJECTORY_MIN_HALF_SAMPLES 16.0

/** A table smoother: the table and the kernel scale derived from the bandwidth. Caller-owned;
 *  filled by sdre_trajectory_smoother_init(). */
typedef struct sdre_trajectory_smoother {
    sdre_trajectory_table table; /**< the (checked) table */
    double bandwidth_hz;         /**< B (Hz) */
    double half_width_s;         /**< h = SDRE_TRAJECTORY_KERNEL_HB / B (s) */
    double half_width_samples;   /**< h / dt (-) */
    bool ready;                  /**< set by a successful init */
} sdre_trajectory_smoother;

/**
 * @brief Check @p table and set up a smoother of bandwidth @p bandwidth_hz (use
 *        SDRE_TRAJECTORY_DEFAULT_BANDWIDTH_HZ unless the record says otherwise).
 * @return SDRE_OK; SDRE_INVALID_INPUT for NULL, a table that fails sdre_trajectory_table_check(),
 *         a bandwidth not finite or <= 0, a kernel longer than SDRE_TRAJECTORY_MAX_TAPS samples
 *         (bandwidth below 2 SDRE_TRAJECTORY_KERNEL_HB / ((SDRE_TRAJECTORY_MAX_TAPS - 1) dt)) or
 *         shorter than SDRE_TRAJECTORY_MIN_HALF_SAMPLES samples per half-width (bandwidth above
 *         SDRE_TRAJECTORY_KERNEL_HB / (SDRE_TRAJECTORY_MIN_HALF_SAMPLES dt)); @p s is untouched
 *         then.
 */
sdre_status sdre_trajectory_smoother_init(sdre_trajectory_smoother *s,
                                          const sdre_trajectory_table *table,
                                          double bandwidth_hz);

/**
 * @brief The smoothed reference and its derivatives of order 0..5 at @p time_s. Before
 *        t_0 - h it is the first position with zero derivatives, after t_last + h the last one;
 *        in between it runs smoothly into and out of the table.
 * @return SDRE_OK; SDRE_INVALID_INPUT for NULL, a smoother not initialised, or a non-finite time;
 *         @p out is untouched then.
 */
sdre_status sdre_trajectory_smoother_eval(const sdre_trajectory_smoother *s, double time_s,
                                          sdre_flat_reference *out);

/** What sdre_trajectory_limit_speed() did to a table. */
typedef struct sdre_trajectory_speed_shaping {
    double largest_shift_m; /**< max |shaped - table| over the samples (m) */
    size_t shifted_samples; /**< samples whose position changed */
    /** The least max |y - table| that any motion within the limits can reach against the
     *  table's linear interpolation (m): half the largest amount by which the table rises more
     *  than rise_limit x T, or falls more than fall_limit x T, over an interval of length T. A
     *  motion within the limits falls that much behind the table inside the interval, so its
     *  errors at the interval's two ends add up to at least that much; the table's samples are
     *  the interpolation's corners, so the samples give it exactly. 0 when no such interval
     *  exists. Whatever the controller, a record's max error is at least this; a piston that
     *  needs time to reach its limit speed adds to it. */
    double least_error_m;
} sdre_trajectory_speed_shaping;

/** Passes of sdre_trajectory_limit_speed() over a table it changes. Smoothing the first pass's
 *  correction lets a narrow stretch overshoot the limit (by 0.018-0.022 m/s at 0.58 m/s on two
 *  test records); each further pass limits the shaped table's own smoothed reference again:
 *  four passes leave 0.006-0.013 m/s. */
#define SDRE_TRAJECTORY_SHAPING_PASSES 4u

/** The default share of a stretch's shortfall that the shaped motion takes as lead before the
 *  stretch (the rest is lag after it): the backward follower's weight in the mean of the two
 *  followers. More than half because the piston itself falls behind while the valve is at its
 *  limit (0.3-0.4 mm over a 0.1 s stretch of the test records, from the approach to the limit
 *  speed and the last per mil of capacity), so a shaped motion that leads more than it lags
 *  leaves equal errors on both sides. 0.6 on twenty-four records beyond the valve's capacity: the
 *  largest error 1.34 mm instead of 1.53 mm at 0.5 (docs/tracking.md, "Records"). */
#define SDRE_TRAJECTORY_SHAPING_LEAD_SHARE 0.6

/**
 * @brief Reshape a smoother's table so that the smoothed reference is nowhere faster than the
 *        actuator can move, spreading each shortfall before and after the stretch that
 *        asks for it (the table is known in advance, so the shaped motion may lead the table).
 *
 * A follower that runs at the speed limit through a stretch where the reference is faster falls
 * behind by that stretch's deficit D = integral of (|ydot| - v_limit) dt and catches up after it.
 * On the smoothed reference Y sampled at the table's times, the forward follower f
 * (f_i = f_{i-1} + clamp(Y_i - f_{i-1}, -fall dt, rise dt), from the first sample) lags by up to
 * D at a stretch's end; the backward follower b (the same rule run from the last sample to the
 * first) leads by up to D at its start. Their weighted mean m = s b + (1 - s) f, s the lead
 * share, is speed-limited (each step is a weighted mean of two limited steps); around one
 * stretch f and b err to opposite sides of Y, so m leads by up to s D before the stretch and lags
 * by up to (1 - s) D after it. At s = 1/2 that is D/2 either side, the least any speed-limited
 * motion can reach, with no phase lag; a larger s leaves room for the piston's own lag at the
 * valve's limit (SDRE_TRAJECTORY_SHAPING_LEAD_SHARE). The shaped table is the table plus m - Y:
 * the smoother of it gives Y's own smoothing plus that of the correction. The limiter works on Y
 * rather than on the samples so that a record's noise floor, fast from sample to sample, does not
 * take up the speed margin. Smoothing the correction lets a
 * narrow stretch overshoot the limit, so the pass is repeated on the shaped table's own smoothed
 * reference, SDRE_TRAJECTORY_SHAPING_PASSES times in all. Where Y stays inside the limits,
 * m = Y and the sample is copied bit for bit; a table inside the limits takes one pass and comes
 * out unchanged.
 *
 * The report also gives the least error any motion within the limits can reach against the
 * table (sdre_trajectory_speed_shaping::least_error_m), from one more pass over the samples.
 *
 * Cost: two smoother evaluations per sample and pass (sdre_trajectory_smoother_eval()), at most
 * 2 x SDRE_TRAJECTORY_SHAPING_PASSES per sample: about 1 s on a desktop core for 21 s of a 1 kHz
 * table at 8 Hz. An initialisation step (the table's load), never a tick's.
 *
 * @param smoother       an initialised smoother (sdre_trajectory_smoother_init()) of the table.
 * @param rise_limit_m_s largest rising speed (m/s), finite and > 0.
 * @param fall_limit_m_s largest falling speed (m/s), finite and > 0.
 * @param lead_share     the share s of each shortfall taken as lead before its stretch, in
 *                       [0, 1] (1/2: evenly; SDRE_TRAJECTORY_SHAPING_LEAD_SHARE, the default).
 * @param shaped_m       the shaped positions (m), smoother->table.count entries, the caller's;
 *                       must not overlap the table's positions (the backward pass reads them
 *                       after the forward pass wrote this array).
 * @param work_m         the caller's workspace of as many entries, overlapping neither array.
 * @param report         NULL, or what the shaping did.
 * @return SDRE_OK (@p shaped_m and @p report written, @p work_m clobbered); SDRE_INVALID_INPUT
 *         for NULL @p smoother, @p shaped_m or @p work_m, a smoother not initialised, a limit
 *         not finite or <= 0, a lead share outside [0, 1] or NaN, or two of the three arrays
 *         the same (@p shaped_m, @p work_m and @p report untouched).
 */
sdre_status sdre_trajectory_limit_speed(const sdre_trajectory_smoother *smoother,
                                        double rise_limit_m_s, double fall_limit_m_s,
                                        double lead_share, double *shaped_m, double *work_m,
                                        sdre_trajectory_speed_shaping *report);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_TRAJECTORY_H */
