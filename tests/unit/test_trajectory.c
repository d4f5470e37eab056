/* Reference trajectories: the sine against its closed forms; the table smoother against
 * polynomials (exact), a sampled sine (the kernel's gain, computed here by quadrature of an
 * independent monomial expansion of the kernel), white noise (the Parseval bound on derivative
 * noise), steps and the ends of the table; table and smoother statuses. */
#include "test_util.h"
#include "least_error_brute.h"
#include "sdre_trajectory.h"

#include <string.h>

#define PI 3.14159265358979323846

/* ---- the kernel, expanded here in monomials of s (independent of the factored form in the
 * module): w(s) = c (1 - s^2)^10 (1 - (25/3) s^2), c from a quadrature of unit mass. ---- */
#define KDEG 22
typedef struct kernel_ref {
    double coeff[6][KDEG + 1]; /* coefficients of s^i of w^(k), k = 0..5 */
} kernel_ref;

static double poly_eval(const double *c, int deg, double s)
{
    double r = c[deg];
    int i;
    for (i = deg - 1; i >= 0; --i) {
        r = r * s + c[i];
    }
    return r;
}

/* Composite Simpson over [-1, 1] of f(s) g(s) with n (even) intervals. */
static double simpson(double (*f)(const kernel_ref *, int, double, double), const kernel_ref *k,
                      int order, double omega, int n)
{
    const double step = 2.0 / n;
    double sum = 0.0;
    int i;
    for (i = 0; i <= n; ++i) {
        const double weight = (i == 0 || i == n) ? 1.0 : ((i % 2) ? 4.0 : 2.0);
        sum += weight * f(k, order, omega, -1.0 + i * step);
    }
    return sum * step / 3.0;
}

static double kernel_value(const kernel_ref *k, int order, double omega, double s)
{
    (void)omega;
    return poly_eval(k->coeff[order], KDEG - order, s);
}
static double kernel_cos(const kernel_ref *k, int order, double omega, double s)
{
    return poly_eval(k->coeff[order], KDEG - order, s) * cos(omega * s);
}
static double kernel_square(const kernel_ref *k, int order, double omega, double s)
{
    const double v = poly_eval(k->coeff[order], KDEG - order, s);
    (void)omega;
    return v * v;
}
static double kernel_abs_s6(const kernel_ref *k, int order, double omega, double s)
{
    (void)omega;
    return fabs(poly_eval(k->coeff[order], KDEG - order, s)) * pow(s, 6.0);
}

static void kernel_ref_build(kernel_ref *k)
{
    double binom = 1.0, mass;
    int j, i, order;
    memset(k, 0, sizeof(*k));
    /* (1 - u)^10 = sum_j C(10, j) (-u)^j, times (1 - (25/3) u), u = s^2 */
    for (j = 0; j <= 10; ++j) {
        const double term = ((j % 2) ? -1.0 : 1.0) * binom;
        k->coeff[0][2 * j] += term;
        k->coeff[0][2 * j + 2] -= (25.0 / 3.0) * term;
        binom = binom * (10 - j) / (j + 1);
    }
    mass = simpson(kernel_value, k, 0, 0.0, 20000);
    for (i = 0; i <= KDEG; ++i) {
        k->coeff[0][i] /= mass;
    }
    for (order = 1; order < 6; ++order) {
        for (i = 0; i + order <= KDEG; ++i) {
            k->coeff[order][i] = (i + 1) * k->coeff[order - 1][i + 1];
        }
    }
}

/* Deterministic white noise, uniform in [-1, 1) (xorshift64*). */
static double noise_next(uint64_t *state)
{
    uint64_t x = *state;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    *state = x;
    return (double)((x * 2685821657736338717ull) >> 11) / 4503599627370496.0 - 1.0;
}

/* ---- sine ---- */

static void test_sine_closed_forms(void **state)
{
    const sdre_trajectory_sine sine = {0.04, 1.3, 0.01};
    const double w = 2.0 * PI * 1.3;
    double t;
    int k;
    (void)state;
    for (t = -0.7; t < 3.0; t += 0.0917) {
        sdre_flat_reference r;
        assert_int_equal(sdre_trajectory_sine_eval(&sine, t, &r), SDRE_OK);
        for (k = 0; k <= SDRE_FLAT_ORDER; ++k) {
            /* d^k/dt^k A sin(wt) = A w^k sin(wt + k pi/2) */
            const double want =
                (k == 0 ? 0.01 : 0.0) + 0.04 * pow(w, k) * sin(w * t + k * PI / 2.0);
            ASSERT_CLOSE(r.y[k], want, 1e-12, 0.04 * pow(w, k));
        }
    }
    {
        const sdre_trajectory_sine still = {0.04, 0.0, -0.02};
        sdre_flat_reference r;
        assert_int_equal(sdre_trajectory_sine_eval(&still, 5.0, &r), SDRE_OK);
        assert_true(r.y[0] == -0.02);
        for (k = 1; k <= SDRE_FLAT_ORDER; ++k) {
            assert_true(r.y[k] == 0.0);
        }
    }
}

static void test_sine_statuses(void **state)
{
    sdre_trajectory_sine sine = {0.04, 1.0, 0.0};
    sdre_flat_reference r, pattern;
    (void)state;
    memset(&pattern, 0x5a, sizeof pattern);
    r = pattern;
    assert_int_equal(sdre_trajectory_sine_eval(&sine, (double)NAN, &r), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_trajectory_sine_eval(&sine, (double)INFINITY, &r), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_trajectory_sine_eval(NULL, 0.0, &r), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_trajectory_sine_eval(&sine, 0.0, NULL), SDRE_INVALID_INPUT);
    sine.frequency_hz = -1.0;
    assert_int_equal(sdre_trajectory_sine_eval(&sine, 0.0, &r), SDRE_INVALID_INPUT);
    sine.frequency_hz = (double)NAN;
    assert_int_equal(sdre_trajectory_sine_eval(&sine, 0.0, &r), SDRE_INVALID_INPUT);
    sine.frequency_hz = 1.0;
    sine.amplitude_m = (double)INFINITY;
    assert_int_equal(sdre_trajectory_sine_eval(&sine, 0.0, &r), SDRE_INVALID_INPUT);
    sine.amplitude_m = 0.04;
    sine.offset_m = (double)NAN;
    assert_int_equal(sdre_trajectory_sine_eval(&sine, 0.0, &r), SDRE_INVALID_INPUT);
    /* finite fields whose fifth derivative overflows: (2 pi 1e70)^5 A > DBL_MAX */
    sine.offset_m = 0.0;
    sine.frequency_hz = 1e70;
    assert_int_equal(sdre_trajectory_sine_eval(&sine, 0.0, &r), SDRE_INVALID_INPUT);
    assert_memory_equal(&r, &pattern, sizeof r);
}

/* ---- tables ---- */

#define SMALL_N 64
static void fill_uniform(double *t, double *y, size_t n, double t0, double dt)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        t[i] = t0 + (double)i * dt;
        y[i] = 0.01 * (double)i;
    }
}

static void test_table_check(void **state)
{
    double t[SMALL_N], y[SMALL_N];
    sdre_trajectory_table tb = {t, y, SMALL_N, 0.01};
    (void)state;
    fill_uniform(t, y, SMALL_N, 12.5, 0.01);
    assert_int_equal(sdre_trajectory_table_check(&tb), SDRE_OK);
    /* a time column written with rounding (here 1e-9 s of jitter, 1e-7 dt) passes */
    t[10] += 1e-9;
    assert_int_equal(sdre_trajectory_table_check(&tb), SDRE_OK);
    /* a deviation of 2e-6 dt (beyond the documented 1e-6) does not */
    t[10] = 12.5 + 10.0 * 0.01 + 2e-8;
    assert_int_equal(sdre_trajectory_table_check(&tb), SDRE_INVALID_INPUT);
    fill_uniform(t, y, SMALL_N, 12.5, 0.01);
    /* not monotonic */
    t[20] = t[18];
    assert_int_equal(sdre_trajectory_table_check(&tb), SDRE_INVALID_INPUT);
    fill_uniform(t, y, SMALL_N, 12.5, 0.01);
    /* a missing sample: monotonic but not uniform */
    t[SMALL_N - 1] += 0.01;
    assert_int_equal(sdre_trajectory_table_check(&tb), SDRE_INVALID_INPUT);
    fill_uniform(t, y, SMALL_N, 12.5, 0.01);
    /* sample period that does not match the column */
    tb.sample_period_s = 0.0100001;
    assert_int_equal(sdre_trajectory_table_check(&tb), SDRE_INVALID_INPUT);
    tb.sample_period_s = 0.01;
    y[5] = (double)NAN;
    assert_int_equal(sdre_trajectory_table_check(&tb), SDRE_INVALID_INPUT);
    y[5] = 0.0;
    t[0] = (double)INFINITY;
    assert_int_equal(sdre_trajectory_table_check(&tb), SDRE_INVALID_INPUT);
    fill_uniform(t, y, SMALL_N, 12.5, 0.01);
    tb.count = 1;
    assert_int_equal(sdre_trajectory_table_check(&tb), SDRE_INVALID_INPUT);
    tb.count = SMALL_N;
    tb.sample_period_s = 0.0;
    assert_int_equal(sdre_trajectory_table_check(&tb), SDRE_INVALID_INPUT);
    tb.sample_period_s = (double)NAN;
    assert_int_equal(sdre_trajectory_table_check(&tb), SDRE_INVALID_INPUT);
    tb.sample_period_s = 0.01;
    tb.position_m = NULL;
    assert_int_equal(sdre_trajectory_table_check(&tb), SDRE_INVALID_INPUT);
    tb.position_m = y;
    tb.time_s = NULL;
    assert_int_equal(sdre_trajectory_table_check(&tb), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_trajectory_table_check(NULL), SDRE_INVALID_INPUT);
}

static void test_smoother_statuses(void **state)
{
    double t[SMALL_N], y[SMALL_N];
    const double dt = 0.001;
    sdre_trajectory_table tb = {t, y, SMALL_N, dt};
    sdre_trajectory_smoother s, pattern;
    sdre_flat_reference r, r_pattern;
    /* limits of the bandwidth at this dt (sdre_trajectory.h) */
    const double b_min = 2.0 * SDRE_TRAJECTORY_KERNEL_HB /
                         (((double)SDRE_TRAJECTORY_MAX_TAPS - 1.0) * dt);
    const double b_max = SDRE_TRAJECTORY_KERNEL_HB / (SDRE_TRAJECTORY_MIN_HALF_SAMPLES * dt);
    (void)state;
    fill_uniform(t, y, SMALL_N, 0.0, dt);
    memset(&pattern, 0x5a, sizeof pattern);
    s = pattern;
    assert_int_equal(sdre_trajectory_smoother_init(&s, &tb, (double)NAN), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_trajectory_smoother_init(&s, &tb, 0.0), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_trajectory_smoother_init(&s, &tb, -5.0), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_trajectory_smoother_init(&s, &tb, b_min * 0.999), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_trajectory_smoother_init(&s, &tb, b_max * 1.001), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_trajectory_smoother_init(NULL, &tb, 5.0), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_trajectory_smoother_init(&s, NULL, 5.0), SDRE_INVALID_INPUT);
    t[3] = t[2]; /* a table that fails the check */
    assert_int_equal(sdre_trajectory_smoother_init(&s, &tb, 5.0), SDRE_INVALID_INPUT);
    assert_memory_equal(&s, &pattern, sizeof s);
    fill_uniform(t, y, SMALL_N, 0.0, dt);
    assert_int_equal(sdre_trajectory_smoother_init(&s, &tb, b_min * 1.001), SDRE_OK);
    assert_true(2.0 * s.half_width_samples + 1.0 <= (double)SDRE_TRAJECTORY_MAX_TAPS);
    assert_int_equal(sdre_trajectory_smoother_init(&s, &tb, b_max * 0.999), SDRE_OK);
    assert_true(s.half_width_samples >= SDRE_TRAJECTORY_MIN_HALF_SAMPLES);
    ASSERT_CLOSE(s.half_width_s, SDRE_TRAJECTORY_KERNEL_HB / (b_max * 0.999), 1e-15, 0.0);

    memset(&r_pattern, 0x5a, sizeof r_pattern);
    r = r_pattern;
    assert_int_equal(sdre_trajectory_smoother_eval(&s, (double)NAN, &r), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_trajectory_smoother_eval(&s, (double)-INFINITY, &r),
                     SDRE_INVALID_INPUT);
    assert_int_equal(sdre_trajectory_smoother_eval(NULL, 0.0, &r), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_trajectory_smoother_eval(&s, 0.0, NULL), SDRE_INVALID_INPUT);
    s.ready = false; /* as a zeroed, never initialised smoother */
    assert_int_equal(sdre_trajectory_smoother_eval(&s, 0.0, &r), SDRE_INVALID_INPUT);
    assert_memory_equal(&r, &r_pattern, sizeof r);
}

/* ---- the smoother on polynomials: exact ---- */

#define POLY_N 2000
static double g_t[POLY_N], g_y[POLY_N];

typedef struct poly3 {
    double c[4]; /* c0 + c1 t + c2 t^2 + c3 t^3 */
} poly3;

static double poly3_deriv(const poly3 *p, int k, double t)
{
    double c[4];
    int i, j;
    memcpy(c, p->c, sizeof c);
    for (j = 0; j < k; ++j) {
        for (i = 0; i < 3; ++i) {
            c[i] = (i + 1) * c[i + 1];
        }
        c[3] = 0.0;
    }
    return c[0] + t * (c[1] + t * (c[2] + t * c[3]));
}

/* Max over interior times of |y^(k) - want^(k)| / (max|y| / h^k), for k = 0..5; want^(k) is the
 * polynomial's derivative plus that of the mean error of linear interpolation (w_h * L is the
 * kernel applied to L, not to the polynomial; sdre_trajectory.h). */
static void poly_errors(const poly3 *p, double dt, double err[6])
{
    sdre_trajectory_table tb = {g_t, g_y, POLY_N, dt};
    sdre_trajectory_smoother s;
    double ymax = 0.0;
    size_t i;
    int j, k;
    for (i = 0; i < POLY_N; ++i) {
        g_t[i] = -2.0 + (double)i * dt;
        g_y[i] = poly3_deriv(p, 0, g_t[i]);
        ymax = fmax(ymax, fabs(g_y[i]));
    }
    assert_int_equal(sdre_trajectory_smoother_init(&s, &tb, SDRE_TRAJECTORY_DEFAULT_BANDWIDTH_HZ),
                     SDRE_OK);
    memset(err, 0, 6 * sizeof(double));
    for (j = 0; j < 997; ++j) {
        /* more than h from either end, at phases that are not multiples of dt */
        const double t = g_t[0] + s.half_width_s + 0.01 +
                         (double)j * ((POLY_N - 1) * dt - 2.0 * s.half_width_s - 0.02) / 997.0;
        sdre_flat_reference r;
        assert_int_equal(sdre_trajectory_smoother_eval(&s, t, &r), SDRE_OK);
        for (k = 0; k < 6; ++k) {
            double want = poly3_deriv(p, k, t);
            if (k == 0) {
                /* linear interpolation of c2 t^2 lies c2 dt^2/6 above it on average, of c3 t^3
                 * by c3 (dt^2/2) t: the kernel reproduces those exactly */
                want += p->c[2] * dt * dt / 6.0 + p->c[3] * dt * dt * t / 2.0;
            } else if (k == 1) {
                want += p->c[3] * dt * dt / 2.0;
            }
            err[k] = fmax(err[k], fabs(r.y[k] - want) / (ymax / pow(s.half_width_s, k)));
        }
    }
}

static void test_smoother_polynomials_exact(void **state)
{
    const double dt = 0.005; /* h/dt = 57.6 at the default 5 Hz */
    const poly3 ramp = {{0.02, 0.3, 0.0, 0.0}};
    const poly3 parabola = {{0.05, -0.1, 0.7, 0.0}};
    const poly3 cubic = {{0.0, -0.1, 0.7, 0.2}};
    double err[6];
    int k;
    (void)state;
    /* Ramp: L is the ramp itself, so every order is exact up to rounding. The bound, 1e-10 of
     * max|y|/h^k, is rounding in the slope changes (eps |y| / dt each) summed over the 2h/dt
     * samples of the window. */
    poly_errors(&ramp, dt, err);
    for (k = 0; k < 6; ++k) {
        assert_true(err[k] <= 1e-10);
    }
    /* Parabola: every derivative is exact, and the value is the parabola plus a dt^2/6. */
    poly_errors(&parabola, dt, err);
    for (k = 0; k < 6; ++k) {
        assert_true(err[k] <= 1e-10);
    }
    /* Cubic: orders >= 2 exact; value and first derivative as the interpolation's mean error
     * says (c3 dt^2 t/2 and c3 dt^2/2), which the fourth-order kernel passes unchanged. */
    poly_errors(&cubic, dt, err);
    for (k = 0; k < 6; ++k) {
        assert_true(err[k] <= 1e-10);
    }
}

/* ---- the smoother on a sampled sine: gain of the kernel ---- */

#define SINE_N 5001
static double g_st[SINE_N], g_sy[SINE_N];

static double sine_gain(const kernel_ref *kr, double omega, double h, double dt)
{
    const double x = omega * dt / 2.0;
    const double sinc = sin(x) / x;
    return simpson(kernel_cos, kr, 0, omega * h, 20000) * sinc * sinc;
}

static void test_smoother_sine_gain(void **state)
{
    static kernel_ref kr;
    const double dt = 0.002, amp = 0.04;
    const double freqs[3] = {1.0, 2.5, SDRE_TRAJECTORY_DEFAULT_BANDWIDTH_HZ};
    double m6;
    int fi, j, k;
    size_t i;
    (void)state;
    kernel_ref_build(&kr);
    m6 = simpson(kernel_abs_s6, &kr, 0, 0.0, 20000);
    for (fi = 0; fi < 3; ++fi) {
        const double w = 2.0 * PI * freqs[fi];
        sdre_trajectory_table tb = {g_st, g_sy, SINE_N, dt};
        sdre_trajectory_smoother s;
        double gain, h;
        for (i = 0; i < SINE_N; ++i) {
            g_st[i] = (double)i * dt;
            g_sy[i] = amp * sin(w * g_st[i]);
        }
        assert_int_equal(
            sdre_trajectory_smoother_init(&s, &tb, SDRE_TRAJECTORY_DEFAULT_BANDWIDTH_HZ), SDRE_OK);
        h = s.half_width_s;
        gain = sine_gain(&kr, w, h, dt);
        if (fi == 2) {
            /* the bandwidth's definition: the kernel halves a sine at B */
            ASSERT_CLOSE(gain / pow(sin(w * dt / 2.0) / (w * dt / 2.0), 2.0), 0.5, 1e-9, 0.0);
        } else {
            /* Derived bound of the attenuation: W = 1 - (wh)^4/5400 + R with
             * |R| <= (wh)^6 int |w| s^6 / 720 (mu_2 = 0, mu_4 = -1/225), and linear
             * interpolation's sinc^2 >= 1 - (w dt)^2/12. */
            const double wh = w * h;
            const double bound = pow(wh, 4.0) / 5400.0 + pow(wh, 6.0) * m6 / 720.0 +
                                 w * w * dt * dt / 12.0;
            assert_true(1.0 - gain >= 0.0 && 1.0 - gain <= bound);
            if (fi == 0) {
                /* 1 Hz through the default 5 Hz: less than 0.2 % lost */
                assert_true(1.0 - gain < 2e-3);
            }
        }
        for (j = 0; j < 211; ++j) {
            const double t = 2.0 + (double)j * 0.02843;
            sdre_flat_reference r;
            assert_int_equal(sdre_trajectory_smoother_eval(&s, t, &r), SDRE_OK);
            for (k = 0; k <= SDRE_FLAT_ORDER; ++k) {
                const double exact = amp * pow(w, k) * sin(w * t + k * PI / 2.0);
                /* the sine comes out scaled by the gain, with no phase; the rest (images of
                 * the sampled sine at 2 pi/dt -/+ w, rounding) is below 1e-9 */
                ASSERT_CLOSE(r.y[k], gain * exact, 1e-9, amp * pow(w, k));
            }
        }
    }
}

/* ---- white noise: derivative amplitude set by the bandwidth ---- */

#define NOISE_N 100000
static double g_nt[NOISE_N], g_ny[NOISE_N];

static void test_smoother_white_noise(void **state)
{
    static kernel_ref kr;
    const double dt = 0.001, sigma = 1e-4; /* 1 kHz record, 0.1 mm RMS floor */
    const double bandwidths[2] = {SDRE_TRAJECTORY_DEFAULT_BANDWIDTH_HZ, 10.0};
    uint64_t seed = 0x9e3779b97f4a7c15ull;
    int bi, k;
    size_t i;
    (void)state;
    kernel_ref_build(&kr);
    for (i = 0; i < NOISE_N; ++i) {
        g_nt[i] = (double)i * dt;
        g_ny[i] = sigma * sqrt(3.0) * noise_next(&seed); /* uniform, standard deviation sigma */
    }
    for (bi = 0; bi < 2; ++bi) {
        const sdre_trajectory_table tb = {g_nt, g_ny, NOISE_N, dt};
        sdre_trajectory_smoother s;
        double sum2[6] = {0}, peak[6] = {0}, bound[6], h;
        int n = 0;
        double t;
        assert_int_equal(sdre_trajectory_smoother_init(&s, &tb, bandwidths[bi]), SDRE_OK);
        h = s.half_width_s;
        for (k = 0; k < 6; ++k) {
            /* RMS of y^(k) <= sigma sqrt(dt) ||w_h^(k)||_2 = sigma sqrt(dt) h^-(k+1/2) ||w^(k)||_2
             * (Parseval; linear interpolation's sinc^4 <= 1 only lowers it) */
            bound[k] = sigma * sqrt(dt) * pow(h, -(k + 0.5)) *
                       sqrt(simpson(kernel_square, &kr, k, 0.0, 20000));
        }
        for (t = 1.0; t < (NOISE_N - 1) * dt - 1.0; t += 0.0373) {
            sdre_flat_reference r;
            assert_int_equal(sdre_trajectory_smoother_eval(&s, t, &r), SDRE_OK);
            for (k = 0; k < 6; ++k) {
                sum2[k] += r.y[k] * r.y[k];
                peak[k] = fmax(peak[k], fabs(r.y[k]));
            }
            ++n;
        }
        for (k = 0; k < 6; ++k) {
            const double rms = sqrt(sum2[k] / n);
            /* close to the bound (the sinc^4 factor is ~1 at this dt), within the spread of an
             * RMS over ~170 independent windows; no spikes beyond 5 standard deviations */
            assert_true(rms <= 1.15 * bound[k]);
            assert_true(rms >= 0.85 * bound[k]);
            assert_true(peak[k] <= 5.0 * bound[k]);
        }
        if (bi == 0) {
            /* the norms sdre_trajectory.h states, and what they mean at 5 Hz: 0.1 mm of floor
             * leaves 0.16 mm/s of velocity noise (the paper's sine peaks at 251 mm/s) */
            static const double documented[6] = {1.536, 7.558, 56.88, 512.4, 5170.0, 56578.0};
            for (k = 0; k < 6; ++k) {
                ASSERT_CLOSE(sqrt(simpson(kernel_square, &kr, k, 0.0, 20000)), documented[k],
                             1e-3, 0.0);
            }
            assert_true(bound[1] < 1.6e-4);
        }
    }
}

/* y[k+1] is the time derivative of y[k]: central differences with Richardson extrapolation of
 * the smoother's own outputs, on the noise record (the roughest input). */
static void test_smoother_derivatives_consistent(void **state)
{
    static kernel_ref kr;
    const double dt = 0.001;
    const sdre_trajectory_table tb = {g_nt, g_ny, 20000, dt};
    sdre_trajectory_smoother s;
    uint64_t seed = 12345u;
    size_t i;
    int j, k;
    (void)state;
    for (i = 0; i < 20000; ++i) {
        g_nt[i] = (double)i * dt;
        g_ny[i] = 1e-4 * noise_next(&seed);
    }
    assert_int_equal(sdre_trajectory_smoother_init(&s, &tb, 5.0), SDRE_OK);
    kernel_ref_build(&kr);
    for (j = 0; j < 50; ++j) {
        const double t = 1.0 + 0.3711 * j;
        const double d = 1e-3;
        sdre_flat_reference c, p1, m1, p2, m2;
        double scale[6];
        assert_int_equal(sdre_trajectory_smoother_eval(&s, t, &c), SDRE_OK);
        assert_int_equal(sdre_trajectory_smoother_eval(&s, t + d, &p1), SDRE_OK);
        assert_int_equal(sdre_trajectory_smoother_eval(&s, t - d, &m1), SDRE_OK);
        assert_int_equal(sdre_trajectory_smoother_eval(&s, t + 2.0 * d, &p2), SDRE_OK);
        assert_int_equal(sdre_trajectory_smoother_eval(&s, t - 2.0 * d, &m2), SDRE_OK);
        for (k = 0; k < 6; ++k) {
            /* the RMS of y^(k) for this noise (test_smoother_white_noise) */
            scale[k] = 1e-4 / sqrt(3.0) * sqrt(dt) * pow(s.half_width_s, -(k + 0.5)) *
                       sqrt(simpson(kernel_square, &kr, k, 0.0, 2000));
        }
        for (k = 0; k < 5; ++k) {
            /* five-point stencil, error d^4 y^(k+5)/30 */
            const double fd =
                (8.0 * (p1.y[k] - m1.y[k]) - (p2.y[k] - m2.y[k])) / (12.0 * d);
            ASSERT_CLOSE(fd, c.y[k + 1], 1e-6, scale[k + 1]);
        }
    }
}

/* ---- ends of the table and steps ---- */

static void test_smoother_ends_and_steps(void **state)
{
    static kernel_ref kr;
    double t[400], y[400];
    const double dt = 0.005;
    const sdre_trajectory_table tb = {t, y, 400, dt};
    sdre_trajectory_smoother s;
    sdre_flat_reference r;
    double h, tt;
    size_t i;
    int k;
    (void)state;
    kernel_ref_build(&kr);
    /* rest at 0.01 m, a 20 mm step between two samples, rest at 0.03 m */
    for (i = 0; i < 400; ++i) {
        t[i] = 3.0 + (double)i * dt;
        y[i] = i < 200 ? 0.01 : 0.03;
    }
    assert_int_equal(sdre_trajectory_smoother_init(&s, &tb, 5.0), SDRE_OK);
    h = s.half_width_s;
    /* beyond the kernel's reach: the end values, exactly, and no motion */
    assert_int_equal(sdre_trajectory_smoother_eval(&s, 3.0 - h, &r), SDRE_OK);
    assert_true(r.y[0] == 0.01);
    for (k = 1; k < 6; ++k) {
        assert_true(r.y[k] == 0.0);
    }
    assert_int_equal(sdre_trajectory_smoother_eval(&s, -1e9, &r), SDRE_OK);
    assert_true(r.y[0] == 0.01 && r.y[5] == 0.0);
    assert_int_equal(sdre_trajectory_smoother_eval(&s, t[399] + h, &r), SDRE_OK);
    assert_true(r.y[0] == 0.03);
    for (k = 1; k < 6; ++k) {
        assert_true(r.y[k] == 0.0);
    }
    assert_int_equal(sdre_trajectory_smoother_eval(&s, 1e9, &r), SDRE_OK);
    assert_true(r.y[0] == 0.03 && r.y[5] == 0.0);
    /* Through the step: L' is a box of height D/dt over one sample, so
     * |y^(k)| <= D max|w_h^(k-1)| = D max|w^(k-1)| h^-k: set by the bandwidth, not by dt. The
     * value stays between the end values up to the kernel's negative lobes,
     * D int max(-w, 0) <= D (int |w| - 1)/2. */
    {
        double wmax[5] = {0}, l1 = 0.0, peak[6] = {0};
        double lo = 1.0, hi = -1.0;
        for (i = 0; i <= 4000; ++i) {
            const double sv = -1.0 + (double)i / 2000.0;
            for (k = 0; k < 5; ++k) {
                wmax[k] = fmax(wmax[k], fabs(poly_eval(kr.coeff[k], KDEG - k, sv)));
            }
            l1 += fabs(poly_eval(kr.coeff[0], KDEG, sv)) / 2000.0;
        }
        for (tt = t[199] - 1.5 * h; tt < t[200] + 1.5 * h; tt += 1e-4) {
            assert_int_equal(sdre_trajectory_smoother_eval(&s, tt, &r), SDRE_OK);
            for (k = 1; k < 6; ++k) {
                peak[k] = fmax(peak[k], fabs(r.y[k]));
            }
            lo = fmin(lo, r.y[0]);
            hi = fmax(hi, r.y[0]);
        }
        for (k = 1; k < 6; ++k) {
            assert_true(peak[k] <= 0.02 * wmax[k - 1] * pow(h, -k) * (1.0 + 1e-9));
            /* and it is not a loose bound: the step reaches a good part of it */
            assert_true(peak[k] >= 0.3 * 0.02 * wmax[k - 1] * pow(h, -k));
        }
        assert_true(lo >= 0.01 - 0.02 * (l1 - 1.0) / 2.0 - 1e-12);
        assert_true(hi <= 0.03 + 0.02 * (l1 - 1.0) / 2.0 + 1e-12);
    }
    /* Entering the table's reach is smooth: just inside t_0 - h the reference has barely
     * moved (the kernel is C^9 at its ends), and each order is continuous across it. */
    {
        sdre_flat_reference a, b;
        for (i = 0; i < 400; ++i) {
            y[i] = 0.01 + 0.02 * sin(0.5 * (double)i * dt);
        }
        assert_int_equal(sdre_trajectory_smoother_eval(&s, 3.0 - h - 1e-9, &a), SDRE_OK);
        assert_int_equal(sdre_trajectory_smoother_eval(&s, 3.0 - h + 1e-3, &b), SDRE_OK);
        for (k = 0; k < 6; ++k) {
            assert_true(fabs(b.y[k] - a.y[k]) <= 1e-12 * pow(h, -k));
        }
    }
}

/* ---- speed shaping (sdre_trajectory_limit_speed) ---- */
#define SHAPE_N 2001 /* 10 s at 200 Hz */
static double sh_t[SHAPE_N], sh_y[SHAPE_N], sh_out[SHAPE_N], sh_work[SHAPE_N];

/* A rest, a ramp of @p speed (m/s) from 3 s to 3.5 s, a rest: 200 Hz, smoothed at 8 Hz. */
static void ramp_table(double speed, sdre_trajectory_table *tb, sdre_trajectory_smoother *s)
{
    const double dt = 0.005;
    size_t i;
    for (i = 0; i < SHAPE_N; ++i) {
        const double t = (double)i * dt;
        sh_t[i] = t;
        sh_y[i] = speed * fmin(fmax(t - 3.0, 0.0), 0.5);
    }
    tb->time_s = sh_t;
    tb->position_m = sh_y;
    tb->count = SHAPE_N;
    tb->sample_period_s = dt;
    assert_int_equal(sdre_trajectory_smoother_init(s, tb, 8.0), SDRE_OK);
}

/* Extremes of the smoothed speed of @p s, and of its position minus that of @p ref, every
 * 0.1 ms over the table. */
static void smoothed_extremes(const sdre_trajectory_smoother *s,
                              const sdre_trajectory_smoother *ref, double *min_speed, double *max_speed, double *min_diff,
                              double *max_diff)
{
    double t;
    *min_speed = *max_speed = *min_diff = *max_diff = 0.0;
    for (t = 0.0; t <= 10.0; t += 1e-4) {
        sdre_flat_reference a, b;
        assert_int_equal(sdre_trajectory_smoother_eval(s, t, &a), SDRE_OK);
        assert_int_equal(sdre_trajectory_smoother_eval(ref, t, &b), SDRE_OK);
        *min_speed = fmin(*min_speed, a.y[1]);
        *max_speed = fmax(*max_speed, a.y[1]);
        *min_diff = fmin(*min_diff, a.y[0] - b.y[0]);
        *max_diff = fmax(*max_diff, a.y[0] - b.y[0]);
    }
}

/* The deficit of a motion in the direction @p sign (+1 rising, -1 falling) beyond @p limit:
 * integral of (sign Y' - limit)+ dt, by the midpoint rule at 0.1 ms from the smoother's own
 * speed (not from the shaping's followers). */
static double deficit_beyond(const sdre_trajectory_smoother *s, double sign, double limit)
{
    double t, d = 0.0;
    for (t = 0.5e-4; t < 10.0; t += 1e-4) {
        sdre_flat_reference r;
        assert_int_equal(sdre_trajectory_smoother_eval(s, t, &r), SDRE_OK);
        d += fmax(sign * r.y[1] - limit, 0.0) * 1e-4;
    }
    return d;
}

/* Shape the table of @p s (sdre_trajectory_limit_speed() into sh_out) and return the extremes
 * of the shaped table's smoothed speed and of its distance from @p s (smoothed_extremes()). */
static void shape_and_measure(const sdre_trajectory_table *tb, const sdre_trajectory_smoother *s,
                              double rise, double fall, double share,
                              sdre_trajectory_speed_shaping *rep, double *lo_v, double *hi_v,
                              double *lo_d, double *hi_d)
{
    sdre_trajectory_table shaped_tb = *tb;
    sdre_trajectory_smoother shaped_s;
    assert_int_equal(sdre_trajectory_limit_speed(s, rise, fall, share, sh_out, sh_work, rep),
                     SDRE_OK);
    shaped_tb.position_m = sh_out;
    assert_int_equal(sdre_trajectory_smoother_init(&shaped_s, &shaped_tb, 8.0), SDRE_OK);
    smoothed_extremes(&shaped_s, s, lo_v, hi_v, lo_d, hi_d);
}

static void test_speed_limit_ramp(void **state)
{
    static const double shares[3] = {0.6, 1.0, 0.0};
    static const double overshoot[3] = {0.04, 0.06, 0.06};
    sdre_trajectory_table tb;
    sdre_trajectory_smoother s;
    sdre_trajectory_speed_shaping rep;
    const double limit = 0.8;
    double deficit, lo_v, hi_v, lo_d, hi_d;
    size_t i;
    int k;
    (void)state;
    ramp_table(1.0, &tb, &s);
    deficit = deficit_beyond(&s, 1.0, limit);
    /* the rise is 0.5 m in 0.5 s at 1 m/s; at 0.8 m/s it takes 0.625 s: D about 0.1 m less the
     * smoothing of the corners */
    assert_true(deficit > 0.09 && deficit < 0.1);
    shape_and_measure(&tb, &s, limit, limit, 0.5, &rep, &lo_v, &hi_v, &lo_d, &hi_d);
    /* speed-limited to what the passes leave of the kernel's overshoot at the ramp's sharp
     * corners (2.6 % measured), and running at the limit; the dip below 0 (2 % measured) is the
     * fourth-order kernel's own at a corner of the table */
    assert_true(hi_v <= limit * 1.04 && hi_v >= limit);
    assert_true(lo_v >= -0.03 * limit);
    /* the shortfall spread evenly: D/2 ahead before the stretch, D/2 behind after it (the
     * least any speed-limited motion reaches), to 3 % */
    ASSERT_CLOSE(hi_d, 0.5 * deficit, 0.03, 0.0);
    ASSERT_CLOSE(-lo_d, 0.5 * deficit, 0.03, 0.0);
    /* the samples move a little more than the smoothed reference (the passes' correction of
     * the overshoot: 3.8 % measured) */
    ASSERT_CLOSE(rep.largest_shift_m, 0.5 * deficit, 0.06, 0.0);
    /* far from the stretch (the followers rejoin within D/limit plus the kernel and the
     * passes' reach) the samples are the table's, bit for bit */
    for (i = 0; i < SHAPE_N; ++i) {
        if (sh_t[i] < 1.5 || sh_t[i] > 6.0) {
            assert_true(sh_out[i] == sh_y[i]);
        }
    }
    assert_true(rep.shifted_samples > 100u && rep.shifted_samples < SHAPE_N);
    /* another lead share s: the motion leads by s D before the stretch and lags by (1 - s) D
     * after it (the followers' weighted mean), still speed-limited; s = 1 is the backward
     * follower alone (no lag after), s = 0 the forward one (no lead before); to 3 % of D, as
     * the even spread above. A lone follower turns more sharply than the mean of two: the
     * kernel's overshoot of the limit and dip below 0 are 2.6 % and 4.6 % measured. */
    for (k = 0; k < 3; ++k) {
        shape_and_measure(&tb, &s, limit, limit, shares[k], &rep, &lo_v, &hi_v, &lo_d, &hi_d);
        assert_true(hi_v <= limit * (1.0 + overshoot[k]) && hi_v >= limit);
        assert_true(lo_v >= -overshoot[k] * limit);
        assert_true(fabs(hi_d - shares[k] * deficit) <= 0.03 * deficit);
        assert_true(fabs(-lo_d - (1.0 - shares[k]) * deficit) <= 0.03 * deficit);
    }
}

static void test_speed_limit_directions(void **state)
{
    sdre_trajectory_table tb;
    sdre_trajectory_smoother s;
    sdre_trajectory_speed_shaping rep;
    double lo_v, hi_v, lo_d, hi_d;
    size_t i;
    (void)state;
    /* a falling ramp: the fall limit acts, the rise limit does not */
    ramp_table(-1.0, &tb, &s);
    shape_and_measure(&tb, &s, 0.5, 0.8, 0.5, &rep, &lo_v, &hi_v, &lo_d, &hi_d);
    assert_true(lo_v >= -0.8 * 1.04 && lo_v <= -0.8);
    assert_true(hi_v <= 0.03 * 0.8);
    ASSERT_CLOSE(rep.largest_shift_m, 0.5 * deficit_beyond(&s, -1.0, 0.8), 0.06, 0.0);
    /* the same table with the limits swapped is shaped harder (0.5 m/s falling) */
    {
        sdre_trajectory_speed_shaping harder;
        assert_int_equal(
            sdre_trajectory_limit_speed(&s, 0.8, 0.5, 0.5, sh_out, sh_work, &harder), SDRE_OK);
        assert_true(harder.largest_shift_m > 2.0 * rep.largest_shift_m);
    }
    /* a sine inside the limits (0.05 m at 1 Hz: 0.314 m/s) comes out bit for bit in one pass */
    for (i = 0; i < SHAPE_N; ++i) {
        sh_y[i] = 0.05 * sin(2.0 * PI * sh_t[i]);
    }
    assert_int_equal(sdre_trajectory_smoother_init(&s, &tb, 8.0), SDRE_OK);
    memset(sh_out, 0xA5, sizeof sh_out);
    assert_int_equal(sdre_trajectory_limit_speed(&s, 0.5, 0.5, 0.5, sh_out, sh_work, &rep), SDRE_OK);
    assert_memory_equal(sh_out, sh_y, sizeof sh_y);
    assert_true(rep.largest_shift_m == 0.0);
    assert_int_equal(rep.shifted_samples, 0u);
    /* NULL report */
    assert_int_equal(sdre_trajectory_limit_speed(&s, 0.5, 0.5, 0.5, sh_out, sh_work, NULL), SDRE_OK);
}

static void test_speed_limit_least_error(void **state)
{
    sdre_trajectory_table tb;
    sdre_trajectory_smoother s;
    sdre_trajectory_speed_shaping rep;
    uint32_t lcg = 12345u;
    size_t i;
    (void)state;
    /* a ramp of 1 m/s for 0.5 s against 0.8 m/s: it rises 0.1 m more than the limit allows,
     * so the closest motion is 0.05 m behind at its end or ahead at its start */
    ramp_table(1.0, &tb, &s);
    assert_int_equal(sdre_trajectory_limit_speed(&s, 0.8, 0.8, 0.6, sh_out, sh_work, &rep),
                     SDRE_OK);
    ASSERT_CLOSE(rep.least_error_m, 0.05, 1e-12, 0.0);
    /* the shaped table is a motion near the limit, so it cannot beat the bound (at the lead
     * share 0.6 it shifts by about 0.6 of the 0.1 m shortfall) */
    assert_true(rep.largest_shift_m >= rep.least_error_m);
    /* the rise limit alone acts on a rise, the fall limit alone on a fall */
    assert_int_equal(sdre_trajectory_limit_speed(&s, 0.8, 0.1, 0.6, sh_out, sh_work, &rep),
                     SDRE_OK);
    ASSERT_CLOSE(rep.least_error_m, 0.05, 1e-12, 0.0);
    ramp_table(-1.0, &tb, &s);
    assert_int_equal(sdre_trajectory_limit_speed(&s, 0.8, 0.5, 0.6, sh_out, sh_work, &rep),
                     SDRE_OK);
    ASSERT_CLOSE(rep.least_error_m, 0.125, 1e-12, 0.0);
    /* a table inside the limits: no interval asks too much */
    for (i = 0; i < SHAPE_N; ++i) {
        sh_y[i] = 0.05 * sin(2.0 * PI * sh_t[i]);
    }
    assert_int_equal(sdre_trajectory_smoother_init(&s, &tb, 8.0), SDRE_OK);
    assert_int_equal(sdre_trajectory_limit_speed(&s, 0.5, 0.5, 0.6, sh_out, sh_work, &rep),
                     SDRE_OK);
    assert_true(rep.least_error_m == 0.0);
    /* a random walk (steps of up to +-5 mm at 200 Hz, up to 1 m/s), against the brute force */
    sh_y[0] = 0.0;
    for (i = 1; i < 600; ++i) {
        lcg = lcg * 1664525u + 1013904223u;
        sh_y[i] = sh_y[i - 1] + 0.005 * ((double)(lcg >> 8) / 8388608.0 - 1.0);
    }
    tb.count = 600;
    assert_int_equal(sdre_trajectory_smoother_init(&s, &tb, 8.0), SDRE_OK);
    assert_int_equal(sdre_trajectory_limit_speed(&s, 0.3, 0.45, 0.6, sh_out, sh_work, &rep),
                     SDRE_OK);
    assert_true(rep.least_error_m > 0.002); /* 4.9 mm: some runs of steps outpace the limits */
    ASSERT_CLOSE(rep.least_error_m, least_error_brute(sh_t, sh_y, 600, 0.3, 0.45), 1e-12, 0.0);
}

static void test_speed_limit_statuses(void **state)
{
    sdre_trajectory_table tb;
    sdre_trajectory_smoother s, cold;
    sdre_trajectory_speed_shaping rep, before;
    const double bad[4] = {0.0, -1.0, (double)NAN, (double)INFINITY};
    int k;
    (void)state;
    ramp_table(1.0, &tb, &s);
    memset(&cold, 0, sizeof cold);
    memset(&rep, 0x5A, sizeof rep);
    before = rep;
    memset(sh_out, 0xA5, sizeof sh_out);
    sh_work[0] = 0.0;
    {
        /* NULL arguments, a cold smoother, and the three arrays not distinct */
        const struct {
            const sdre_trajectory_smoother *smoother;
            double *shaped, *work;
        } cases[7] = {{NULL, sh_out, sh_work}, {&s, NULL, sh_work}, {&s, sh_out, NULL},
                      {&cold, sh_out, sh_work}, {&s, sh_y, sh_work}, {&s, sh_out, sh_y},
                      {&s, sh_out, sh_out}};
        for (k = 0; k < 7; ++k) {
            assert_int_equal(sdre_trajectory_limit_speed(cases[k].smoother, 1.0, 1.0, 0.5,
                                                         cases[k].shaped, cases[k].work, &rep),
                             SDRE_INVALID_INPUT);
        }
    }
    {
        /* a lead share outside [0, 1], or not a number */
        const double bad_share[5] = {-0.01, 1.01, (double)NAN, (double)INFINITY,
                                     -(double)INFINITY};
        for (k = 0; k < 5; ++k) {
            assert_int_equal(sdre_trajectory_limit_speed(&s, 1.0, 1.0, bad_share[k], sh_out,
                                                         sh_work, &rep),
                             SDRE_INVALID_INPUT);
        }
    }
    for (k = 0; k < 4; ++k) {
        assert_int_equal(sdre_trajectory_limit_speed(&s, bad[k], 1.0, 0.5, sh_out, sh_work, &rep),
                         SDRE_INVALID_INPUT);
        assert_int_equal(sdre_trajectory_limit_speed(&s, 1.0, bad[k], 0.5, sh_out, sh_work, &rep),
                         SDRE_INVALID_INPUT);
    }
    /* nothing written on a refusal */
    {
        size_t i;
        uint64_t pattern;
        memset(&pattern, 0xA5, sizeof pattern);
        for (i = 0; i < SHAPE_N; ++i) {
            uint64_t bits;
            memcpy(&bits, &sh_out[i], sizeof bits);
            assert_true(bits == pattern);
        }
    }
    assert_memory_equal(&rep, &before, sizeof rep);
    assert_true(sh_work[0] == 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sine_closed_forms),
        cmocka_unit_test(test_sine_statuses),
        cmocka_unit_test(test_table_check),
        cmocka_unit_test(test_smoother_statuses),
        cmocka_unit_test(test_smoother_polynomials_exact),
        cmocka_unit_test(test_smoother_sine_gain),
        cmocka_unit_test(test_smoother_white_noise),
        cmocka_unit_test(test_smoother_derivatives_consistent),
        cmocka_unit_test(test_smoother_ends_and_steps),
        cmocka_unit_test(test_speed_limit_ramp),
        cmocka_unit_test(test_speed_limit_directions),
        cmocka_unit_test(test_speed_limit_least_error),
        cmocka_unit_test(test_speed_limit_statuses),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
