/* Single-input pole placement through the controller-Hessenberg form.
 *
 * (A, B) is first balanced by a power-of-two diagonal D (the hydraulic A spans 14 decades), then
 * an orthogonal Q brings it to Q^T A' Q = Hs upper Hessenberg, Q^T B' = beta e1. In these
 * coordinates the controllability matrix is triangular and Ackermann's formula reduces to one
 * row recursion: k'' = e_n^T alpha(Hs) / (beta h21 h32 ... h_n,n-1). Dividing by each
 * subdiagonal as soon as the factor that introduces it is applied keeps the row of order one.
 * Finally K = k'' Q^T D^-1. */
#include "sdre_linalg.h"
#include "sdre_sqrt.h"

#include <float.h>
#include <math.h>
#include <string.h>

#define PLACE_CONJUGATE_TOL 1e-9        /* relative mismatch allowed between a pair's members */

/* Householder reflector I - tau v v^T mapping x (entries lo..n-1) onto -sign(x_lo)|x| e_lo.
 * Returns the new leading entry; v[lo..n-1] and *tau are set (tau = 0: nothing to do). */
static double householder(size_t n, size_t lo, const double *x, double *v, double *tau)
{
    double scale = 0.0, norm2 = 0.0, norm, vv = 0.0;
    size_t i;
    for (i = lo; i < n; ++i) {
        scale += fabs(x[i]);
    }
    *tau = 0.0;
    if (scale == 0.0) {
        for (i = lo; i < n; ++i) {
            v[i] = 0.0;
        }
        return 0.0;
    }
    for (i = lo; i < n; ++i) {
        v[i] = x[i] / scale;
        norm2 += v[i] * v[i];
    }
    norm = sdre_sqrt(norm2);
    if (v[lo] < 0.0) {
        norm = -norm;
    }
    v[lo] += norm;
    for (i = lo; i < n; ++i) {
        vv += v[i] * v[i];
    }
    *tau = 2.0 / vv;
    return -norm * scale;
}

/* a <- P a P with P = I - tau v v^T acting on indices lo..n-1; q <- q P (accumulated basis). */
static void apply_reflector(size_t n, size_t lo, const double *v, double tau, double *a, double *q)
{
    size_t i, j;
    if (tau == 0.0) {
        return;
    }
    for (j = 0; j < n; ++j) { /* rows: P a */
        double dot = 0.0;
        for (i = lo; i < n; ++i) {
            dot += v[i] * a[i * SDRE_MAX_N + j];
        }
        dot *= tau;
        for (i = lo; i < n; ++i) {
            a[i * SDRE_MAX_N + j] -= dot * v[i];
        }
    }
    for (i = 0; i < n; ++i) { /* columns: a P, and q P */
        double dot = 0.0, dq = 0.0;
        for (j = lo; j < n; ++j) {
            dot += a[i * SDRE_MAX_N + j] * v[j];
            dq += q[i * SDRE_MAX_N + j] * v[j];
        }
        dot *= tau;
        dq *= tau;
        for (j = lo; j < n; ++j) {
            a[i * SDRE_MAX_N + j] -= dot * v[j];
            q[i * SDRE_MAX_N + j] -= dq * v[j];
        }
    }
}

/* out = row (Hs - shift I) for the upper Hessenberg hs: column j only meets rows 0..j+1. */
static void row_times_shifted(size_t n, const double *hs, double shift, const double *row,
                              double *out)
{
    size_t i, j;
    for (j = 0; j < n; ++j) {
        double sum = -shift * row[j];
        size_t last = j + 1u < n ? j + 1u : n - 1u;
        for (i = 0; i <= last; ++i) {
            sum += row[i] * hs[i * SDRE_MAX_N + j];
        }
        out[j] = sum;
    }
}

sdre_status sdre_place_single_input(size_t n, const double *A, const double *B,
                                    const sdre_complex *poles, double controllability_tol,
                                    double *K)
{
    double a[SDRE_MAX_N * SDRE_MAX_N];
    double q[SDRE_MAX_N * SDRE_MAX_N];
    double d[SDRE_MAX_N];
    double b[SDRE_MAX_N];
    double v[SDRE_MAX_N], x[SDRE_MAX_N];
    double row[SDRE_MAX_N], t1[SDRE_MAX_N], t2[SDRE_MAX_N];
    double kk[SDRE_MAX_N];
    double tau, beta, norm = 0.0, floor_value;
    size_t i, j, k, degree;

    if (A == NULL || B == NULL || poles == NULL || K == NULL || n == 0u || n > SDRE_MAX_N ||
        !isfinite(controllability_tol) || controllability_tol < 0.0) {
        return SDRE_INVALID_INPUT;
    }
    for (i = 0; i < n * n; ++i) {
        if (!isfinite(A[i])) {
            return SDRE_INVALID_INPUT;
        }
    }
    for (i = 0; i < n; ++i) {
        if (!isfinite(B[i]) || !isfinite(poles[i].re) || !isfinite(poles[i].im)) {
            return SDRE_INVALID_INPUT;
        }
    }
    /* Poles must come as real values or adjacent conjugate pairs. */
    for (i = 0; i < n; ++i) {
        if (poles[i].im != 0.0) {
            double mag = hypot(poles[i].re, poles[i].im);
            if (i + 1u >= n || fabs(poles[i].re - poles[i + 1u].re) > PLACE_CONJUGATE_TOL * mag ||
                fabs(poles[i].im + poles[i + 1u].im) > PLACE_CONJUGATE_TOL * mag ||
                poles[i + 1u].im == 0.0) {
                return SDRE_INVALID_INPUT;
            }
            ++i;
        }
    }

    /* Balance A; B follows the same diagonal similarity. */
    (void)memset(a, 0, sizeof a);
    for (i = 0; i < n; ++i) {
        for (j = 0; j < n; ++j) {
            a[i * SDRE_MAX_N + j] = A[i * n + j];
        }
    }
    sdre_balance(n, SDRE_MAX_N, a, d);
    for (i = 0; i < n; ++i) {
        b[i] = B[i] / d[i];
    }

    (void)memset(q, 0, sizeof q);
    for (i = 0; i < n; ++i) {
        q[i * SDRE_MAX_N + i] = 1.0;
    }
    /* Reflector 0 turns b into beta e1; then Hessenberg reflectors on rows/cols 1.. keep e1. */
    beta = householder(n, 0, b, v, &tau);
    apply_reflector(n, 0, v, tau, a, q);
    for (k = 0; k + 2u < n; ++k) {
        for (i = 0; i < n; ++i) {
            x[i] = a[i * SDRE_MAX_N + k];
        }
        (void)householder(n, k + 1u, x, v, &tau);
        apply_reflector(n, k + 1u, v, tau, a, q);
        for (i = k + 2u; i < n; ++i) {
            a[i * SDRE_MAX_N + k] = 0.0;
        }
    }

    /* How close to uncontrollable is too close depends on the problem: the hydraulic pair one
     * part in 1e9 from a dead-band edge has a relative subdiagonal of 9e-16 and is controllable,
     * a random pair with an unreachable mode shows 4e-16. Callers choose. */
    for (i = 0; i < n; ++i) {
        norm += b[i] * b[i];
        for (j = 0; j < n; ++j) {
            norm += a[i * SDRE_MAX_N + j] * a[i * SDRE_MAX_N + j];
        }
    }
    floor_value = controllability_tol * sdre_sqrt(norm);
    if (!(fabs(beta) > floor_value)) {
        return SDRE_NOT_STABILIZABLE;
    }
    for (i = 0; i + 1u < n; ++i) {
        if (!(fabs(a[(i + 1u) * SDRE_MAX_N + i]) > floor_value)) {
            return SDRE_NOT_STABILIZABLE;
        }
    }

    /* row = e_n^T alpha(Hs), scaled: divide by each subdiagonal the recursion reaches. */
    for (j = 0; j < n; ++j) {
        row[j] = 0.0;
    }
    row[n - 1u] = 1.0;
    degree = 0; /* factors applied so far */
    for (i = 0; i < n; ++i) {
        if (poles[i].im == 0.0) {
            row_times_shifted(n, a, poles[i].re, row, t1);
            (void)memcpy(row, t1, sizeof(double) * n);
            ++degree;
            if (degree < n) {
                double sub = a[(n - degree) * SDRE_MAX_N + (n - degree - 1u)];
                for (j = 0; j < n; ++j) {
                    row[j] /= sub;
                }
            }
        } else {
            /* (Hs - l)(Hs - conj l) = Hs^2 - 2 Re(l) Hs + |l|^2 I: real arithmetic only. */
            double re = poles[i].re, mag2 = poles[i].re * poles[i].re + poles[i].im * poles[i].im;
            row_times_shifted(n, a, 0.0, row, t1);          /* row Hs */
            row_times_shifted(n, a, 2.0 * re, t1, t2);      /* row Hs^2 - 2 re row Hs */
            for (j = 0; j < n; ++j) {
                row[j] = t2[j] + mag2 * row[j];
            }
            degree += 2u;
            {
                size_t step;
                for (step = degree - 1u; step <= degree; ++step) {
                    if (step < n) {
                        double sub = a[(n - step) * SDRE_MAX_N + (n - step - 1u)];
                        for (j = 0; j < n; ++j) {
                            row[j] /= sub;
                        }
                    }
                }
            }
            ++i;
        }
    }
    /* K = row Q^T D^-1 / beta */
    for (j = 0; j < n; ++j) {
        double sum = 0.0;
        for (i = 0; i < n; ++i) {
            sum += row[i] * q[j * SDRE_MAX_N + i];
        }
        kk[j] = sum / beta / d[j];
        if (!isfinite(kk[j])) {
            return SDRE_NO_CONVERGENCE;
        }
    }
    (void)memcpy(K, kk, sizeof(double) * n);
    return SDRE_OK;
}
