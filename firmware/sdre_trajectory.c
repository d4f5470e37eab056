/* Reference trajectories with derivatives of order 0..5: a sine, and a table smoothed with
 * preview by a compact fourth-order kernel (sdre_trajectory.h for the construction). */
#include "sdre_trajectory.h"
#include "sdre_checks_internal.h"

#include <math.h>
#include <string.h>

#define TRAJ_PI 3.14159265358979323846

/* Kernel w(s) = KERNEL_C (1 - s^2)^KERNEL_POWER (1 - KERNEL_GAMMA s^2): gamma = (2K + 5)/3 makes
 * the second moment vanish, C the mass 1. The power is fixed by the closed-form derivatives and
 * the two antiderivative tables below. */
#define KERNEL_POWER 10.0
#define KERNEL_GAMMA (25.0 / 3.0)
#define KERNEL_C (6084351.0 / 2097152.0)

/* S1(s) = 1/2 + s B(s^2) = integral of w from -1 to s; coefficients of u^0.. (exact rationals
 * with denominator 2^21 times small odd numbers, rounded to double). */
static const double k_s1_odd[12] = {
    2.901244640350342,   -17.729828357696533, 74.46527910232544,  -205.15944242477417,
    390.05622386932373,  -528.0265245437622,  515.5288553237915,  -361.6884984970093,
    178.34121465682983,  -58.78837823867798,  11.65103006362915,  -1.051175594329834,
};

/* S2(s) = (s + 1)/2 - (1 - s^2) D(s^2) = integral of S1 from -1 to s; the factor (1 - s^2) is
 * taken out so that S2 keeps its accuracy where it approaches 0 and 1 at the support's ends. */
static const double k_s2_even[12] = {
    0.4597049355506897, -0.9909173846244812, 3.441539704799652,    -8.969340145587921,
    16.67559015750885,  -22.330032229423523, 21.672178149223328,   -15.15131151676178,
    7.4542196393013,    -2.4536256194114685, 0.4857932925224304,   -0.043798983097076416,
};

static double horner12(const double c[12], double u)
{
    double r = c[11];
    int i;
    for (i = 10; i >= 0; --i) {
        r = r * u + c[i];
    }
    return r;
}

/* The kernel at s (|s| < 1) in the units of s: S2, S1, w, w', w'', w''' in out[0..5]. */
static void kernel_eval(double s, double out[6])
{
    const double K = KERNEL_POWER;
    const double u = s * s;
    const double v = (1.0 - s) * (1.0 + s); /* 1 - s^2 without cancellation near |s| = 1 */
    const double v2 = v * v;
    const double v7 = v2 * v2 * v2 * v; /* v^(K-3) */
    const double v8 = v7 * v;
    const double v9 = v8 * v;
    const double v10 = v9 * v;
    /* P = v^K and its derivatives in s */
    const double p0 = v10;
    const double p1 = -2.0 * K * s * v9;
    const double p2 = -2.0 * K * v9 + 4.0 * K * (K - 1.0) * u * v8;
    const double p3 = 12.0 * K * (K - 1.0) * s * v8 - 8.0 * K * (K - 1.0) * (K - 2.0) * s * u * v7;
    /* q = 1 - gamma s^2 */
    const double q0 = 1.0 - KERNEL_GAMMA * u;
    const double q1 = -2.0 * KERNEL_GAMMA * s;
    const double q2 = -2.0 * KERNEL_GAMMA;

    out[0] = 0.5 * (s + 1.0) - v * horner12(k_s2_even, u);
    out[1] = 0.5 + s * horner12(k_s1_odd, u);
    out[2] = KERNEL_C * (p0 * q0);
    out[3] = KERNEL_C * (p1 * q0 + p0 * q1);
    out[4] = KERNEL_C * (p2 * q0 + 2.0 * p1 * q1 + p0 * q2);
    out[5] = KERNEL_C * (p3 * q0 + 3.0 * p2 * q1 + 3.0 * p1 * q2);
}

sdre_status sdre_trajectory_sine_eval(const sdre_trajectory_sine *sine, double time_s,
                                      sdre_flat_reference *out)
{
    double w, a, sn, cs, y[SDRE_FLAT_ORDER + 1];
    int k;
    if (sine == NULL || out == NULL || !isfinite(time_s) || !isfinite(sine->amplitude_m) ||
        !isfinite(sine->frequency_hz) || !isfinite(sine->offset_m) ||
        !(sine->frequency_hz >= 0.0)) {
        return SDRE_INVALID_INPUT;
    }
    w = 2.0 * TRAJ_PI * sine->frequency_hz;
    sn = sin(w * time_s);
    cs = cos(w * time_s);
    a = sine->amplitude_m;
    /* d^k/dt^k sin(wt) cycles sin, cos, -sin, -cos with a factor w per order */
    y[0] = sine->offset_m + a * sn;
    y[1] = a * w * cs;
    y[2] = -a * w * w * sn;
    y[3] = -a * w * w * w * cs;
    y[4] = a * w * w * w * w * sn;
    y[5] = a * w * w * w * w * w * cs;
    for (k = 0; k <= SDRE_FLAT_ORDER; ++k) {
        if (!isfinite(y[k])) {
            return SDRE_INVALID_INPUT;
        }
    }
    (void)memcpy(out->y, y, sizeof(y));
    return SDRE_OK;
}

sdre_status sdre_trajectory_table_check(const sdre_trajectory_table *table)
{
    size_t i;
    double t0, dt;
    if (table == NULL || table->time_s == NULL || table->position_m == NULL ||
        table->count < 2u || !isfinite(table->sample_period_s) ||
        !(table->sample_period_s > 0.0)) {
        return SDRE_INVALID_INPUT;
    }
    t0 = table->time_s[0];
    dt = table->sample_period_s;
    for (i = 0; i < table->count; ++i) {
        const double t = table->time_s[i];
        if (!isfinite(t) || !isfinite(table->position_m[i])) {
            return SDRE_INVALID_INPUT;
        }
        if (i > 0u && !(t > table->time_s[i - 1u])) {
            return SDRE_INVALID_INPUT;
        }
        if (!(fabs(t - (t0 + (double)i * dt)) <= SDRE_TRAJECTORY_UNIFORM_TOLERANCE * dt)) {
            return SDRE_INVALID_INPUT;
        }
    }
    return SDRE_OK;
}

sdre_status sdre_trajectory_smoother_init(sdre_trajectory_smoother *s,
                                          const sdre_trajectory_table *table,
                                          double bandwidth_hz)
{
    double h, n_half;
    if (s == NULL || sdre_trajectory_table_check(table) != SDRE_OK || !isfinite(bandwidth_hz) ||
        !(bandwidth_hz > 0.0)) {
        return SDRE_INVALID_INPUT;
    }
    h = SDRE_TRAJECTORY_KERNEL_HB / bandwidth_hz;
    n_half = h / table->sample_period_s;
    /* The window holds at most 2 ceil(h/dt) - 1 knots strictly inside (-h, h), plus slack. */
    if (!(n_half >= SDRE_TRAJECTORY_MIN_HALF_SAMPLES) ||
        !(2.0 * n_half + 1.0 <= (double)SDRE_TRAJECTORY_MAX_TAPS)) {
        return SDRE_INVALID_INPUT;
    }
    s->table = *table;
    s->bandwidth_hz = bandwidth_hz;
    s->half_width_s = h;
    s->half_width_samples = n_half;
    s->ready = true;
    return SDRE_OK;
}

/* Sample j with the constant extension outside the table. */
static double sample_at(const sdre_trajectory_table *tb, ptrdiff_t j)
{
    if (j <= 0) {
        return tb->position_m[0];
    }
    if ((size_t)j >= tb->count) {
        return tb->position_m[tb->count - 1u];
    }
    return tb->position_m[j];
}

static void constant_reference(double y0, sdre_flat_reference *out)
{
    (void)memset(out, 0, sizeof(*out));
    out->y[0] = y0;
}

sdre_status sdre_trajectory_smoother_eval(const sdre_trajectory_smoother *s, double time_s,
                                          sdre_flat_reference *out)
{
    const sdre_trajectory_table *tb;
    double x, n_half, dt, h, slope, line, acc[6], k_vals[6];
    ptrdiff_t j_lo, j_hi, j_first, j_last, j, last_index;
    unsigned taps = 0u;
    int k;

    if (s == NULL || out == NULL || !s->ready || !isfinite(time_s)) {
        return SDRE_INVALID_INPUT;
    }
    tb = &s->table;
    dt = tb->sample_period_s;
    h = s->half_width_s;
    n_half = s->half_width_samples;
    last_index = (ptrdiff_t)tb->count - 1;
    x = (time_s - tb->time_s[0]) / dt; /* time in samples from t_0 */

    /* Outside the reach of the kernel the extension is exactly constant. */
    if (!(x > -n_half)) {
        constant_reference(tb->position_m[0], out);
        return SDRE_OK;
    }
    if (!(x < (double)last_index + n_half)) {
        constant_reference(tb->position_m[tb->count - 1u], out);
        return SDRE_OK;
    }

    /* Knots strictly inside (x - n_half, x + n_half) */
    j_lo = (ptrdiff_t)floor(x - n_half) + 1;
    j_hi = (ptrdiff_t)ceil(x + n_half) - 1;
    /* The segment [j_lo - 1, j_lo] of L continued as a line: every kink before j_lo lies
     * beyond the kernel's reach, where S2 and S1 are exactly linear and 1. */
    slope = (sample_at(tb, j_lo) - sample_at(tb, j_lo - 1)) / dt;
    line = sample_at(tb, j_lo) + slope * ((x - (double)j_lo) * dt);

    (void)memset(acc, 0, sizeof(acc));
    /* Knots outside the table carry no kink (constant extension). */
    j_first = j_lo > 0 ? j_lo : 0;
    j_last = j_hi < last_index ? j_hi : last_index;
    for (j = j_first; j <= j_last && taps < SDRE_TRAJECTORY_MAX_TAPS; ++j, ++taps) {
        const double kappa =
            (sample_at(tb, j + 1) - 2.0 * tb->position_m[j] + sample_at(tb, j - 1)) / dt;
        if (kappa == 0.0) {
            continue; /* straight stretch: nothing to add (and no work) */
        }
        kernel_eval((x - (double)j) / n_half, k_vals);
        for (k = 0; k < 6; ++k) {
            acc[k] += kappa * k_vals[k];
        }
    }

    out->y[0] = line + h * acc[0];
    out->y[1] = slope + acc[1];
    out->y[2] = acc[2] / h;
    out->y[3] = acc[3] / (h * h);
    out->y[4] = acc[4] / (h * h * h);
    out->y[5] = acc[5] / (h * h * h * h);
    return SDRE_OK;
}

/* Position y moved toward target by at most -down or +up. */
static double step_toward(double from, double target, double down, double up)
{
    const double change = target - from;
    if (change > up) {
        return from + up;
    }
    if (change < -down) {
        return from - down;
    }
    return target;
}

/* The smoothed reference at sample i: value only (the smoother refuses no time of an
 * initialised smoother; a finite table gives a finite value). */
static double smoothed_at(const sdre_trajectory_smoother *s, size_t i)
{
    sdre_flat_reference r;
    const double time_s = s->table.time_s[0] + (double)i * s->table.sample_period_s;
    r.y[0] = s->table.position_m[i]; /* what a refusal, which cannot happen, would leave */
    (void)sdre_trajectory_smoother_eval(s, time_s, &r);
    return r.y[0];
}

/* One pass over the table of @p s into out (out[i] = table[i] + m_i - Y_i, the header's rule,
 * m the followers' mean weighted by @p lead); out must not be the table. Returns the samples
 * whose correction is not zero. */
static size_t shaping_pass(const sdre_trajectory_smoother *s, double rise, double fall,
                           double lead, double *out)
{
    const size_t n = s->table.count;
    double backward = 0.0;
    size_t i, k, changed = 0u;
    /* forward follower of Y into out */
    out[0] = smoothed_at(s, 0u);
    for (i = 1u; i < n; ++i) {
        out[i] = step_toward(out[i - 1u], smoothed_at(s, i), fall, rise);
    }
    /* backward follower (in reverse time a rise is a fall; it leads), weighted in, the
     * correction added to the table */
    for (k = 0u; k < n; ++k) {
        const size_t i_back = n - 1u - k;
        const double y = smoothed_at(s, i_back);
        double correction;
        backward = k > 0u ? step_toward(backward, y, rise, fall) : y;
        /* equal followers (Y inside the limits) leave the sample exactly as it is */
        correction = out[i_back] == backward
                         ? 0.0
                         : out[i_back] + lead * (backward - out[i_back]) - y;
        out[i_back] = s->table.position_m[i_back] + correction;
        if (correction != 0.0) {
            ++changed;
        }
    }
    return changed;
}

/* Half the largest excess of the table's travel over the limits' on one interval (the report's
 * least_error_m): with g = y - rise t, the rise beyond the limit from sample j to sample i is
 * g_i - g_j, largest against the running minimum of g; the same for a fall with -y. */
static double least_error(const sdre_trajectory_table *tb, double rise, double fall)
{
    double lowest_rise = tb->position_m[0], lowest_fall = -tb->position_m[0], largest = 0.0;
    size_t i;
    for (i = 1u; i < tb->count; ++i) {
        const double g_rise = tb->position_m[i] - rise * (double)i;
        const double g_fall = -tb->position_m[i] - fall * (double)i;
        largest = fmax(largest, fmax(g_rise - lowest_rise, g_fall - lowest_fall));
        lowest_rise = fmin(lowest_rise, g_rise);
        lowest_fall = fmin(lowest_fall, g_fall);
    }
    return 0.5 * largest;
}

sdre_status sdre_trajectory_limit_speed(const sdre_trajectory_smoother *smoother,
                                        double rise_limit_m_s, double fall_limit_m_s,
                                        double lead_share, double *shaped_m, double *work_m,
                                        sdre_trajectory_speed_shaping *report)
{
    double rise, fall, largest = 0.0;
    size_t i, n, shifted = 0u;

    if (smoother == NULL || shaped_m == NULL || work_m == NULL || !smoother->ready ||
        !sdre_finite_positive(rise_limit_m_s) || !sdre_finite_positive(fall_limit_m_s) ||
        !(lead_share >= 0.0 && lead_share <= 1.0) ||
        shaped_m == smoother->table.position_m || work_m == smoother->table.position_m ||
        work_m == shaped_m) {
        return SDRE_INVALID_INPUT;
    }
    n = smoother->table.count;
    rise = rise_limit_m_s * smoother->table.sample_period_s;
    fall = fall_limit_m_s * smoother->table.sample_period_s;

    if (shaping_pass(smoother, rise, fall, lead_share, shaped_m) != 0u) {
        /* the smoothing of the correction lets narrow stretches overshoot the limit: limit the
         * shaped table's own smoothed reference again (a pass that finds nothing to change
         * copies the table exactly, so the fixed count needs no early exit) */
        sdre_trajectory_smoother current = *smoother;
        size_t pass;
        current.table.position_m = shaped_m;
        for (pass = 1u; pass < SDRE_TRAJECTORY_SHAPING_PASSES; ++pass) {
            (void)shaping_pass(&current, rise, fall, lead_share, work_m);
            (void)memcpy(shaped_m, work_m, n * sizeof(double));
        }
    }
    for (i = 0u; i < n; ++i) {
        const double shift = fabs(shaped_m[i] - smoother->table.position_m[i]);
        if (shaped_m[i] != smoother->table.position_m[i]) {
            ++shifted;
            if (shift > largest) {
                largest = shift;
            }
        }
    }
    if (report != NULL) {
        report->largest_shift_m = largest;
        report->shifted_samples = shifted;
        report->least_error_m = least_error(&smoother->table, rise, fall);
    }
    return SDRE_OK;
}
