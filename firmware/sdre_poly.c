/* Roots of a real polynomial by Aberth-Ehrlich iteration, started from the Newton polygon. */
#include "sdre_linalg.h"
#include "sdre_sqrt.h"
#include "sdre_complex_ops.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#define POLY_LOOSE_TOL 1e-4 /* relative correction after which one Newton step finishes a root */


/* An upper bound of |z| within 6 % without a square root: sqrt(a^2 + b^2) <= a + b/2 for
 * a >= b >= 0, since (a + b/2)^2 - a^2 - b^2 = b (a - 3b/4) >= 0. */
static double abs_upper(sdre_complex z)
{
    const double a = fabs(z.re), b = fabs(z.im);
    return a >= b ? a + 0.5 * b : b + 0.5 * a;
}

/* p(z) and p'(z) by Horner, plus the running-error bound sum |c_k| |z|^k for the stop rule
 * (with the upper bound of |z|: the rule accepts at most 1.06^deg times the rounding bound). */
static void poly_eval(size_t deg, const double *c, sdre_complex z, sdre_complex *p,
                      sdre_complex *dp, double *bound)
{
    sdre_complex v = cx(c[deg], 0.0);
    sdre_complex d = cx(0.0, 0.0);
    const double az = abs_upper(z);
    double b = fabs(c[deg]);
    size_t k;
    k = deg;
    while (k > 0u) {
        --k;
        d = cx_add(cx_mul(d, z), v);
        v = cx_add(cx_mul(v, z), cx(c[k], 0.0));
        b = b * az + fabs(c[k]);
    }
    *p = v;
    *dp = d;
    *bound = b;
}

/* 1 / z for the distances between iterates: one division, no hypot. Their magnitudes are those
 * of the roots, far from overflow when squared for any polynomial the core builds. */
static sdre_complex reciprocal(sdre_complex z)
{
    const double inv = 1.0 / (z.re * z.re + z.im * z.im);
    return cx(z.re * inv, -z.im * inv);
}

#define DOUBLE_EXPONENT_MASK 0x7FFu
#define DOUBLE_EXPONENT_BIAS 1023
#define DOUBLE_MANTISSA_MASK UINT64_C(0x000FFFFFFFFFFFFF)
#define DOUBLE_HALF_BITS UINT64_C(0x3FE0000000000000) /* 0.5: the exponent of [0.5, 1) */

/* log2 |x| to about 0.1 from the exponent and a linear mantissa: plenty for a start heuristic,
 * and an order of magnitude cheaper than log(). Normal x from its bit pattern (frexp's m and e
 * exactly, without the library call); subnormal x through frexp. */
static double rough_log2(double x)
{
    uint64_t bits, field;
    double m;
    int e;
    (void)memcpy(&bits, &x, sizeof bits);
    field = (bits >> 52) & DOUBLE_EXPONENT_MASK;
    e = (int)field;
    if (e == 0) {
        m = frexp(fabs(x), &e);
    } else {
        bits = (bits & DOUBLE_MANTISSA_MASK) | DOUBLE_HALF_BITS;
        (void)memcpy(&m, &bits, sizeof m); /* m in [0.5, 1) */
        e -= DOUBLE_EXPONENT_BIAS - 1;
    }
    return (double)e - 2.0 + 2.0 * m;
}

/* 2^y to about 0.2 %: a quadratic in the fraction times 2^floor(y), the power built from its
 * bit pattern where it is normal (ldexp's result exactly, without the library calls). */
static double rough_exp2(double y)
{
    /* |y| stays below 2^11 (differences of the exponents of finite coefficients) */
    const int n = (int)y - (((double)(int)y > y) ? 1 : 0); /* floor(y) */
    const double f = y - (double)n;
    const double v = 1.0 + f * (0.6565 + 0.344 * f);
    uint64_t bits;
    double power;
    int biased;
    if (n < 1 - DOUBLE_EXPONENT_BIAS || n > DOUBLE_EXPONENT_BIAS) {
        return ldexp(v, n);
    }
    biased = n + DOUBLE_EXPONENT_BIAS;
    bits = (uint64_t)(unsigned)biased << 52;
    (void)memcpy(&power, &bits, sizeof power);
    return v * power;
}

/* e^{i(0.7 + 2 pi k / 9)} and e^{2 pi i / count}: the start circles' phases, as constants so the
 * start needs no trigonometry (Bini's offset 0.7 breaks the symmetry). */
static const sdre_complex k_start_phase[SDRE_POLY_MAX_DEGREE + 1] = {
    {0.7648421872844885, 0.64421768723769102},   {0.17180796013494121, 0.98513046081941369},
    {-0.50161712099453137, 0.86508974327820909}, {-0.94032997635734261, 0.3402639204555773},
    {-0.93905198517895361, -0.34377517236046345}, {-0.49838113373502191, -0.86695804139358112},
    {0.17548778907285412, -0.98448160769326787}, {0.76724402504401223, -0.64135528845895007},
    {0.99999825472955306, 0.0018682981153721094}};
static const sdre_complex k_root_of_unity[SDRE_POLY_MAX_DEGREE] = {
    {1.0, 0.0},
    {-1.0, 0.0},
    {-0.5, 0.86602540378443865},
    {0.0, 1.0},
    {0.30901699437494745, 0.95105651629515353},
    {0.5, 0.86602540378443865},
    {0.62348980185873359, 0.7818314824680298},
    {0.70710678118654757, 0.70710678118654746}};

/* Starting points on circles whose radii come from the upper convex hull of (k, log|c_k|). */
static void newton_polygon_start(size_t deg, const double *c, sdre_complex *roots)
{
    double logc[SDRE_POLY_MAX_DEGREE + 1];
    size_t hull[SDRE_POLY_MAX_DEGREE + 1];
    size_t hull_len = 0;
    size_t k, h, placed = 0;

    for (k = 0; k <= deg; ++k) {
        logc[k] = c[k] != 0.0 ? rough_log2(c[k]) : -DBL_MAX;
    }
    for (k = 0; k <= deg; ++k) {
        if (c[k] == 0.0) {
            continue;
        }
        /* Monotone chain: drop the last point while it lies on or under the new edge. */
        while (hull_len >= 2u) {
            /* cppcheck-suppress uninitvar ; earlier passes wrote hull[0 .. hull_len - 1] */
            size_t a = hull[hull_len - 2u], b = hull[hull_len - 1u];
            double cross = ((double)b - (double)a) * (logc[k] - logc[a]) -
                           ((double)k - (double)a) * (logc[b] - logc[a]);
            if (cross >= 0.0) {
                --hull_len;
            } else {
                break;
            }
        }
        hull[hull_len] = k;
        ++hull_len;
    }
    for (h = 0; h + 1u < hull_len; ++h) {
        const size_t i = hull[h], j = hull[h + 1u];
        const size_t count = j - i;
        const double radius = rough_exp2((logc[i] - logc[j]) / (double)count);
        sdre_complex z = cx_scale(k_start_phase[i], radius);
        size_t m;
        for (m = 0; m < count && placed < deg; ++m) {
            roots[placed] = z;
            ++placed;
            z = cx_mul(z, k_root_of_unity[count - 1u]);
        }
    }
}

sdre_status sdre_poly_roots(size_t deg, const double *c, bool warm, unsigned max_sweeps,
                            sdre_complex *roots, unsigned *iterations)
{
    /* bit i: root i finished, and finished by the loose test (one Newton step to go); bit sets
     * rather than arrays, which GCC would clear with memset calls */
    unsigned done = 0u, polish = 0u;
    unsigned sweep;
    size_t k;
    bool start_warm = warm; /* cleared when a given root is not finite */

    if (iterations != NULL) {
        *iterations = 0;
    }
    if (c == NULL || roots == NULL || deg == 0u || deg > SDRE_POLY_MAX_DEGREE) {
        return SDRE_INVALID_INPUT;
    }
    for (k = 0; k <= deg; ++k) {
        if (!isfinite(c[k])) {
            return SDRE_INVALID_INPUT;
        }
    }
    if (c[deg] == 0.0 || c[0] == 0.0) {
        return SDRE_INVALID_INPUT;
    }
    if (start_warm) {
        for (k = 0; k < deg; ++k) {
            if (!isfinite(roots[k].re) || !isfinite(roots[k].im)) {
                start_warm = false;
            }
        }
    }
    if (!start_warm) {
        newton_polygon_start(deg, c, roots);
    }
    for (sweep = 1; sweep <= max_sweeps; ++sweep) {
        size_t pending = 0;
        size_t i;
        for (i = 0; i < deg; ++i) {
            sdre_complex p, dp, sum, corr;
            double bound, limit, size2, mag2;
            size_t j;
            const unsigned bit = 1u << (unsigned)i;
            if ((done & bit) != 0u) {
                continue;
            }
            poly_eval(deg, c, roots[i], &p, &dp, &bound);
            /* Backward-stable already: |p(z)| within the rounding error of its evaluation. */
            limit = 4.0 * DBL_EPSILON * bound;
            if (p.re * p.re + p.im * p.im <= limit * limit) {
                done |= bit;
                continue;
            }
            sum = cx(0.0, 0.0);
            for (j = 0; j < deg; ++j) {
                if (j != i) {
                    sum = cx_add(sum, reciprocal(cx_sub(roots[i], roots[j])));
                }
            }
            /* Aberth: N / (1 - N sum) with N = p / p', folded into one division. */
            corr = cx_div(p, cx_sub(dp, cx_mul(p, sum)));
            if (!isfinite(corr.re) || !isfinite(corr.im)) {
                /* p' vanished or two iterates met: nudge and let the next sweep retry. */
                const double nudge = 1e-3 * (fabs(roots[i].re) + fabs(roots[i].im) + 1e-300);
                roots[i] = cx_add(roots[i], cx(nudge, nudge));
                ++pending;
                continue;
            }
            roots[i] = cx_sub(roots[i], corr);
            size2 = corr.re * corr.re + corr.im * corr.im;
            mag2 = roots[i].re * roots[i].re + roots[i].im * roots[i].im;
            /* Aberth converges cubically: after a correction below 1e-4 the error is near
             * 1e-12, and one Newton step at the end takes it to rounding level. */
            if (size2 <= POLY_LOOSE_TOL * POLY_LOOSE_TOL * mag2) {
                done |= bit;
                polish |= bit;
            } else {
                ++pending;
            }
        }
        if (iterations != NULL) {
            *iterations = sweep;
        }
        if (pending == 0u) {
            for (i = 0; i < deg; ++i) {
                sdre_complex p, dp, step;
                double bound;
                if ((polish & (1u << (unsigned)i)) == 0u) {
                    continue;
                }
                poly_eval(deg, c, roots[i], &p, &dp, &bound);
                step = cx_div(p, dp);
                if (isfinite(step.re) && isfinite(step.im)) {
                    roots[i] = cx_sub(roots[i], step);
                }
            }
            return SDRE_OK;
        }
    }
    return SDRE_NO_CONVERGENCE;
}
