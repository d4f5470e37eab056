/* Generic single-input SDRE gain: eigenvalues of the Hamiltonian (eq. 19) by balancing,
 * Hessenberg reduction and Francis QR, pole placement to the n stable ones, and Newton
 * (Kleinman) steps on the Riccati equation from the placed gain (kept only when verified
 * better; see newton_refine()).
 *
 * Why the Riccati steps: near a dead-band edge the hydraulic H has an eigenvalue pair of 1e-8
 * beside entries of 1e10; any dense 2n x 2n method (LAPACK's included) gets it to about 1 %,
 * which puts the same error on the placed K. That K still stabilizes (every placed pole is
 * stable), and from a stabilizing gain the Newton steps converge to the Riccati solution, whose
 * accuracy does not depend on how well QR resolved the pair: 1.5e-2 -> 1e-13 on that row. */
#include "sdre_gain.h"
#include "sdre_gain_internal.h"

#include <float.h>
#include <math.h>
#include <string.h>

#define Q_SYMMETRY_TOL 1e-12    /* |Q_ij - Q_ji| relative to max |Q| */

static bool all_finite(const double *v, size_t count)
{
    size_t i;
    for (i = 0; i < count; ++i) {
        if (!isfinite(v[i])) {
            return false;
        }
    }
    return true;
}

static sdre_status check_problem(size_t n, const double *A, const double *B, const double *Q,
                                 double r, const sdre_generic_ws *ws)
{
    double qmax = 0.0;
    size_t i, j;
    if (A == NULL || B == NULL || Q == NULL || ws == NULL || n == 0 || n > SDRE_MAX_N) {
        return SDRE_INVALID_INPUT;
    }
    if (!isfinite(r) || !(r > 0.0) || !all_finite(A, n * n) || !all_finite(B, n) ||
        !all_finite(Q, n * n)) {
        return SDRE_INVALID_INPUT;
    }
    for (i = 0; i < n * n; ++i) {
        qmax = fmax(qmax, fabs(Q[i]));
    }
    for (i = 0; i < n; ++i) {
        if (Q[i * n + i] < 0.0) {
            return SDRE_INVALID_INPUT;
        }
        for (j = i + 1; j < n; ++j) {
            if (fabs(Q[i * n + j] - Q[j * n + i]) > Q_SYMMETRY_TOL * qmax) {
                return SDRE_INVALID_INPUT;
            }
        }
    }
    return SDRE_OK;
}

/* Eigenvalues of H into ws->eig (problem already checked). */
static sdre_status hamiltonian_eigenvalues(size_t n, const double *A, const double *B,
                                           const double *Q, double r, sdre_generic_ws *ws)
{
    const size_t m = 2 * n;
    size_t i, j;
    for (i = 0; i < n; ++i) {
        for (j = 0; j < n; ++j) {
            ws->h[i * m + j] = A[i * n + j];               /*  A          */
            ws->h[i * m + n + j] = -B[i] * B[j] / r;       /* -B R^-1 B^T */
            ws->h[(n + i) * m + j] = -Q[i * n + j];        /* -Q          */
            ws->h[(n + i) * m + n + j] = -A[j * n + i];    /* -A^T        */
        }
    }
    sdre_balance(m, m, ws->h, ws->scale);
    sdre_hessenberg(m, m, ws->h);
    return sdre_hqr(m, m, ws->h, ws->eig);
}

/* Checks, then the eigenvalues of H into ws->eig; @p out is the caller's output (non-NULL). */
static sdre_status checked_eigenvalues(size_t n, const double *A, const double *B,
                                       const double *Q, double r, sdre_generic_ws *ws,
                                       const void *out)
{
    const sdre_status st = check_problem(n, A, B, Q, r, ws);
    if (st != SDRE_OK) {
        return st;
    }
    if (out == NULL) {
        return SDRE_INVALID_INPUT;
    }
    return hamiltonian_eigenvalues(n, A, B, Q, r, ws);
}

sdre_status sdre_hamiltonian_eigenvalues(size_t n, const double *A, const double *B,
                                         const double *Q, double r, sdre_generic_ws *ws,
                                         sdre_complex *eig)
{
    const sdre_status st = checked_eigenvalues(n, A, B, Q, r, ws, eig);
    if (st != SDRE_OK) {
        return st;
    }
    (void)memcpy(eig, ws->eig, sizeof(sdre_complex) * 2 * n);
    return SDRE_OK;
}

/* ---- Newton (Kleinman) refinement of the placed gain --------------------------------------
 *
 * Why: K from poles is ill-conditioned when a mode is nearly uncontrollable. Its share of K is
 * (its closed-loop pole - its open-loop eigenvalue) / (its controllability), a difference far
 * below the poles' rounding divided by a small number: a stiff pair with B nearly orthogonal to
 * a left eigenvector loses up to all digits that way. The Riccati equation itself is not that
 * sensitive there, and a Newton step on it (Kleinman: the cost matrix P of the current gain,
 * A_cl^T P + P A_cl + Q + r K^T K = 0, then K = B^T P / r) starts from the placed gain, converges
 * quadratically and ends at the backward error of a Lyapunov solve. After the first step P is
 * corrected through the Riccati residual instead (P + X, X from the same Lyapunov operator),
 * which ends lower: the correction is small, so are its rounding errors. */

/* Lyapunov solves of the refinement, at most (quadratic convergence: 1e-3 -> 1e-6 -> 1e-12 ->
 * floor). Cost of one solve, m = n(n+1)/2 unknowns: dense elimination 2/3 m^3 flops, back
 * substitution m^2, operator and Riccati residual about 4 n^3: 3.0e3 flops at n = 5 (m = 15),
 * 3.4e4 at n = SDRE_MAX_N = 8 (m = 36); so at most 1.2e4 / 1.4e5 flops per gain. Memory: the
 * m x m elimination and the n x n matrices live in sdre_generic_ws.newton (13.5 KiB), not on the
 * stack. */
#define NEWTON_SOLVES 4u
#define NEWTON_RESOLVED (16.0 * DBL_EPSILON) /* a step this small (relative): stop early */
#define NEWTON_TRUST 1e-3       /* a refined iterate's own step must be below this (relative) */

/* Position of X_ij (i <= j or not) among the upper-triangle unknowns, row by row. */
static size_t sym_index(size_t n, size_t i, size_t j)
{
    const size_t lo = i < j ? i : j, hi = i < j ? j : i;
    return lo * (2u * n - lo + 1u) / 2u + (hi - lo);
}

/* w->x symmetric with acl^T X + X acl + c = 0 (w->acl, w->c; c symmetric), by Gaussian
 * elimination with partial pivoting on the m = n(n+1)/2 unknowns in w->lu (m x m, leading
 * dimension m) and w->y. Returns false when the operator is singular to working precision (acl
 * has eigenvalues lambda_i + lambda_j = 0) or the solution is not finite. */
static bool lyapunov_solve(sdre_newton_ws *w)
{
    const size_t n = w->n, m = n * (n + 1u) / 2u;
    const double *acl = w->acl, *c = w->c;
    double *lu = w->lu, *y = w->y, *x = w->x;
    size_t i, j, k, row;
    (void)memset(lu, 0, sizeof(double) * m * m);
    for (i = 0; i < n; ++i) {
        for (j = i; j < n; ++j) {
            row = sym_index(n, i, j);
            y[row] = -c[i * SDRE_MAX_N + j];
            for (k = 0; k < n; ++k) { /* sum_k acl_ki X_kj + X_ik acl_kj */
                lu[row * m + sym_index(n, k, j)] += acl[k * SDRE_MAX_N + i];
                lu[row * m + sym_index(n, i, k)] += acl[k * SDRE_MAX_N + j];
            }
        }
    }
    for (k = 0; k < m; ++k) {
        size_t p = k;
        for (i = k + 1; i < m; ++i) {
            if (fabs(lu[i * m + k]) > fabs(lu[p * m + k])) {
                p = i;
            }
        }
        if (lu[p * m + k] == 0.0) {
            return false;
        }
        if (p != k) {
            double t = y[k];
            y[k] = y[p];
            y[p] = t;
            for (j = k; j < m; ++j) {
                t = lu[k * m + j];
                lu[k * m + j] = lu[p * m + j];
                lu[p * m + j] = t;
            }
        }
        for (i = k + 1; i < m; ++i) {
            const double f = lu[i * m + k] / lu[k * m + k];
            for (j = k + 1; j < m; ++j) {
                lu[i * m + j] -= f * lu[k * m + j];
            }
            y[i] -= f * y[k];
        }
    }
    i = m;
    while (i > 0u) {
        double v;
        --i;
        v = y[i];
        for (j = i + 1; j < m; ++j) {
            v -= lu[i * m + j] * y[j];
        }
        y[i] = v / lu[i * m + i];
    }
    for (i = 0; i < n; ++i) {
        for (j = 0; j < n; ++j) {
            x[i * SDRE_MAX_N + j] = y[sym_index(n, i, j)];
        }
    }
    return all_finite(y, m);
}

/* The problem lives in sdre_newton_ws in the balanced coordinates x = D x' of A:
 * A' = D^-1 A D, B' = D^-1 B, Q' = D Q D; there K' = K D and P' = D P D. */

/* |k1 - k0|^2 / |k1|^2 in the caller's coordinates (k0, k1 balanced). */
static double relative_step2(const sdre_newton_ws *pr, const double *k0, const double *k1)
{
    double num = 0.0, den = 0.0;
    size_t i;
    for (i = 0; i < pr->n; ++i) {
        const double diff = (k1[i] - k0[i]) / pr->d[i], v = k1[i] / pr->d[i];
        num += diff * diff;
        den += v * v;
    }
    return num / den;
}

/* One Newton step from the gain k (balanced): acl = A' - B' k, then either the Kleinman form
 * (p_has = false: P from acl^T P + P acl + Q' + r k^T k = 0) or the correction of the current p
 * by the solution X of acl^T X + X acl + res(p) = 0, res the Riccati residual (smaller rounding
 * once p is close). New p in pr->p, the new gain in k_next. Returns false on a singular or
 * non-finite solve or a P with a negative diagonal (the cost of a stabilizing gain is PSD). */
static bool newton_step(sdre_newton_ws *pr, bool p_has, const double *k, double *k_next)
{
    double *acl = pr->acl, *c = pr->c, *p = pr->p;
    const double *x = pr->x;
    const size_t n = pr->n;
    size_t i, j, l;
    for (i = 0; i < n; ++i) {
        for (j = 0; j < n; ++j) {
            acl[i * SDRE_MAX_N + j] = pr->a[i * SDRE_MAX_N + j] - pr->b[i] * k[j];
        }
    }
    for (i = 0; i < n; ++i) {
        for (j = 0; j < n; ++j) {
            double v = pr->q[i * SDRE_MAX_N + j] + pr->r * k[i] * k[j];
            if (p_has) { /* res = A'^T P + P A' - r k^T k + Q' with k = B'^T P / r */
                v -= 2.0 * pr->r * k[i] * k[j];
                for (l = 0; l < n; ++l) {
                    v += pr->a[l * SDRE_MAX_N + i] * p[l * SDRE_MAX_N + j] +
                         p[i * SDRE_MAX_N + l] * pr->a[l * SDRE_MAX_N + j];
                }
            }
            c[i * SDRE_MAX_N + j] = v;
        }
    }
    if (!lyapunov_solve(pr)) {
        return false;
    }
    for (i = 0; i < n; ++i) {
        for (j = 0; j < n; ++j) {
            p[i * SDRE_MAX_N + j] = p_has ? p[i * SDRE_MAX_N + j] + x[i * SDRE_MAX_N + j]
                                          : x[i * SDRE_MAX_N + j];
        }
    }
    for (j = 0; j < n; ++j) {
        double v = 0.0;
        if (!(p[j * SDRE_MAX_N + j] >= 0.0)) {
            return false;
        }
        for (i = 0; i < n; ++i) {
            v += pr->b[i] * p[i * SDRE_MAX_N + j];
        }
        k_next[j] = v / pr->r;
    }
    return all_finite(k_next, n);
}

/* K (placed) refined in place by at most NEWTON_SOLVES Newton steps. The step that leaves an
 * iterate, |K_next - K| / |K_next|, estimates that iterate's error when Newton converges (the
 * next iterate is far better, or both are at the rounding floor). A later iterate replaces the
 * placed gain only when its step is below NEWTON_TRUST and below half the step before it (the
 * iteration does converge there: from a gain that is not stabilizing it wanders) and smaller
 * than that of every iterate before. */
static void newton_refine(size_t n, const double *A, const double *B, const double *Q, double r,
                          sdre_newton_ws *pr, double *K)
{
    double best[SDRE_MAX_N], current[SDRE_MAX_N], next[SDRE_MAX_N];
    double prev_step2 = HUGE_VAL, best_step2 = HUGE_VAL;
    unsigned solve;
    size_t i, j;
    if (n == 0u) {
        return; /* nothing to refine (the callers check 1 <= n <= SDRE_MAX_N) */
    }
    /* every entry defined, also those past n that the solves never read */
    (void)memset(best, 0, sizeof best);
    (void)memset(current, 0, sizeof current);
    (void)memset(next, 0, sizeof next);
    pr->n = n;
    pr->r = r;
    (void)memset(pr->a, 0, sizeof pr->a);
    for (i = 0; i < n; ++i) {
        for (j = 0; j < n; ++j) {
            pr->a[i * SDRE_MAX_N + j] = A[i * n + j];
        }
    }
    sdre_balance(n, SDRE_MAX_N, pr->a, pr->d);
    for (i = 0; i < n; ++i) {
        pr->b[i] = B[i] / pr->d[i];
        current[i] = K[i] * pr->d[i];
        best[i] = current[i];
        for (j = 0; j < n; ++j) {
            pr->q[i * SDRE_MAX_N + j] = pr->d[i] * Q[i * n + j] * pr->d[j];
        }
    }
    for (solve = 0; solve < NEWTON_SOLVES; ++solve) {
        double step2;
        if (!newton_step(pr, solve > 0u, current, next)) {
            break;
        }
        step2 = relative_step2(pr, current, next);
        if (!isfinite(step2)) {
            break;
        }
        if (step2 < best_step2 &&
            (solve == 0u || (step2 < 0.25 * prev_step2 && step2 < NEWTON_TRUST * NEWTON_TRUST))) {
            best_step2 = step2;
            (void)memcpy(best, current, sizeof(double) * n);
        }
        if (step2 <= NEWTON_RESOLVED * NEWTON_RESOLVED ||
            (solve > 0u && !(step2 < 0.25 * prev_step2))) {
            break; /* current as accurate as a double gain gets, or the steps stopped contracting:
                      at the rounding floor (or not converging), further steps cannot help */
        }
        prev_step2 = step2;
        (void)memcpy(current, next, sizeof(double) * n);
    }
    for (i = 0; i < n; ++i) {
        K[i] = best[i] / pr->d[i];
    }
}

sdre_status sdre_gain_generic(size_t n, const double *A, const double *B, const double *Q,
                              double r, sdre_generic_ws *ws, double *K)
{
    return sdre_gain_generic_tol(n, A, B, Q, r, SDRE_CONTROLLABILITY_TOL, ws, K);
}

sdre_status sdre_gain_generic_tol(size_t n, const double *A, const double *B, const double *Q,
                                  double r, double controllability_tol, sdre_generic_ws *ws,
                                  double *K)
{
    size_t i, count = 0;
    const sdre_status st = checked_eigenvalues(n, A, B, Q, r, ws, K);
    if (st != SDRE_OK) {
        return st;
    }
    /* QR returns conjugate pairs adjacent; both members share the real part, so selecting by
     * real part keeps pairs together. */
    for (i = 0; i < 2 * n; ++i) {
        const sdre_complex e = ws->eig[i];
        if (e.re < -SDRE_STABLE_MARGIN * hypot(e.re, e.im)) {
            if (count == n) {
                return SDRE_NOT_STABILIZABLE; /* more than n: cannot happen for a true H */
            }
            ws->poles[count] = e;
            ++count;
        }
    }
    if (count != n) {
        return SDRE_NOT_STABILIZABLE;
    }
    {
        const sdre_status placed =
            sdre_place_single_input(n, A, B, ws->poles, controllability_tol, K);
        if (placed == SDRE_OK) {
            newton_refine(n, A, B, Q, r, &ws->newton, K);
        }
        return placed;
    }
}
