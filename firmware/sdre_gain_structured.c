/* Structured SDRE gain of the hydraulic model (docs/design.md section 4).
 *
 * With Q = q e2 e2^T and one input, det(sI - H) = a(s)a(-s) + (q/r) b(s)b(-s), even in s; in
 * w = s^2 it is the quintic p(w) below. Its roots give the closed-loop poles s_i = -sqrt(w_i), and
 * K follows from sum_i K_i n_i(s) = alpha(s) - a(s) with n(s) = adj(sI - A) B, which the
 * sparsity makes triangular except for one 2x2 block. */
#include "sdre_gain.h"
#include "sdre_sqrt.h"
#include "sdre_complex_ops.h"
#include "sdre_gain_internal.h"

#include <float.h>
#include <math.h>
#include <string.h>

#define KY_CHECK_TOL 1e-6          /* the s^0 equation must reproduce K_y = sqrt(q/r) */
#define GENERIC_KY_CHECK_TOL 0.1   /* the dense route is allowed its conditioning, not more */

void sdre_structured_ws_init(sdre_structured_ws *ws)
{
    if (ws != NULL) {
        (void)memset(ws, 0, sizeof *ws); /* warm = false: the next solve starts cold */
    }
}

void sdre_gain_ws_init(sdre_gain_ws *ws)
{
    if (ws != NULL) {
        (void)memset(ws, 0, sizeof *ws);
    }
}

void sdre_structured_quintic(const sdre_sdc *sdc, double q_over_r, double c[SDRE_MODEL_N + 1])
{
    /* (w - c1)^2 - a11^2 w = w^2 + p1 w + p0 and (w - a45)^2 - a44^2 w = w^2 + r1 w + r0 */
    const double c1 = sdc->a13 * sdc->a31;
    const double p1 = -(2.0 * c1 + sdc->a11 * sdc->a11), p0 = c1 * c1;
    const double r1 = -(2.0 * sdc->a45 + sdc->a44 * sdc->a44), r0 = sdc->a45 * sdc->a45;
    const double g = q_over_r * sdc->b4 * sdc->b4;
    const double d = sdc->a13 * sdc->a35;
    /* -p(w) = w (w^2 + p1 w + p0)(w^2 + r1 w + r0) + g a15^2 w - g d^2, monic */
    c[5] = 1.0;
    c[4] = p1 + r1;
    c[3] = p0 + r0 + p1 * r1;
    c[2] = p1 * r0 + p0 * r1;
    c[1] = p0 * r0 + g * sdc->a15 * sdc->a15;
    c[0] = -g * d * d;
}

/* Stable pole -sqrt(w), principal root, in *pole; false when it is not clearly left of the
 * axis (Re <= SDRE_STABLE_MARGIN |s|, compared squared: |s|^2 = |w|). Two square roots and no
 * hypot; hypot only where |w|^2 would overflow or lose digits to underflow. */
static bool stable_pole(sdre_complex w, sdre_complex *pole)
{
    const double m2 = w.re * w.re + w.im * w.im;
    const double m = (m2 < DBL_MAX && m2 > DBL_MIN) ? sdre_sqrt(m2) : hypot(w.re, w.im);
    double re, im;
    if (w.re >= 0.0) {
        re = sdre_sqrt(0.5 * (m + w.re));
        im = w.im / (2.0 * re);
    } else {
        const double t = sdre_sqrt(0.5 * (m - w.re));
        re = fabs(w.im) / (2.0 * t);
        im = w.im >= 0.0 ? t : -t;
    }
    pole->re = -re;
    pole->im = -im;
    return re > 0.0 && re * re > SDRE_STABLE_MARGIN * SDRE_STABLE_MARGIN * m;
}

/* The roots of the quintic, in place in ws->w_roots (a failed solve leaves a cold start
 * behind, so the previous roots need no copy): a complete solve (ws->sweep_budget == 0), or at
 * most ws->sweep_budget sweeps resumed from the iterates of the calls that ran out before. */
static sdre_status quintic_roots(const double c[SDRE_MODEL_N + 1], sdre_structured_ws *ws)
{
    sdre_complex *roots = ws->w_roots;
    unsigned sweeps = 0;
    sdre_status st;
    if (ws->sweep_budget > 0u) {
        st = sdre_poly_roots(SDRE_MODEL_N, c, ws->warm || ws->carries > 0u, ws->sweep_budget,
                             roots, &sweeps);
        ws->sweeps = sweeps;
        if (st == SDRE_NO_CONVERGENCE && ws->carries < SDRE_STRUCTURED_MAX_CARRIES) {
            ++ws->carries; /* the iterates stay in ws->w_roots */
            ws->warm = false;
        } else {
            ws->carries = 0u; /* solved, or long enough from this start to start cold again */
        }
        return st;
    }
    st = sdre_poly_roots(SDRE_MODEL_N, c, ws->warm, SDRE_STRUCTURED_MAX_SWEEPS, roots, &sweeps);
    if (st == SDRE_NO_CONVERGENCE && ws->warm) {
        unsigned cold = 0;
        st = sdre_poly_roots(SDRE_MODEL_N, c, false, SDRE_STRUCTURED_MAX_SWEEPS, roots, &cold);
        sweeps += cold;
    }
    ws->sweeps = sweeps;
    ws->carries = 0u;
    return st;
}

static bool sdc_finite(const sdre_sdc *s)
{
    return isfinite(s->a11) && isfinite(s->a13) && isfinite(s->a15) && isfinite(s->a31) &&
           isfinite(s->a35) && isfinite(s->a44) && isfinite(s->a45) && isfinite(s->b4);
}

sdre_status sdre_gain_structured(const sdre_sdc *sdc, double q, double r, sdre_structured_ws *ws,
                                 double K[SDRE_MODEL_N])
{
    double c[SDRE_MODEL_N + 1];
    sdre_complex alpha[SDRE_MODEL_N + 1]; /* monic, lowest first */
    double k[SDRE_MODEL_N];
    double e1, e0, f1, f0, a1, a2, a3, a4, d, m22, det, rhs1, rhs2, ky;
    double delta[SDRE_MODEL_N];
    sdre_status st;
    size_t i, j;

    if (sdc == NULL || ws == NULL || K == NULL || !sdc_finite(sdc) || !isfinite(q) ||
        !isfinite(r) || !(r > 0.0) || q < 0.0) {
        return SDRE_INVALID_INPUT;
    }
    /* Rule, not tolerance: without flow (dead band, |P_L| >= P_s) the position mode is
     * uncontrollable; with q = 0 it is undetectable. No stabilizing solution either way. */
    if (sdc->a35 == 0.0 || q == 0.0 || sdc->b4 == 0.0 || sdc->a13 == 0.0) {
        return SDRE_NOT_STABILIZABLE;
    }
    if (!isfinite(q / r)) {
        return SDRE_INVALID_INPUT;
    }
    sdre_structured_quintic(sdc, q / r, c);
    for (i = 0; i <= SDRE_MODEL_N; ++i) {
        if (!isfinite(c[i])) {
            return SDRE_NO_CONVERGENCE;
        }
    }
    st = quintic_roots(c, ws);
    if (st != SDRE_OK) {
        if (ws->carries == 0u) {
            ws->warm = false;
        }
        return st == SDRE_INVALID_INPUT ? SDRE_NO_CONVERGENCE : st;
    }

    /* Stable eigenvalues of H: s = -sqrt(w), principal root; clearly left of the axis. */
    for (i = 0; i < SDRE_MODEL_N; ++i) {
        if (!stable_pole(ws->w_roots[i], &ws->poles[i])) {
            ws->warm = false;
            return SDRE_NOT_STABILIZABLE;
        }
    }

    /* alpha(s) = prod (s - s_i); conjugate pairs make it real, the imaginary parts are rounding. */
    alpha[0] = cx(1.0, 0.0);
    for (i = 1; i <= SDRE_MODEL_N; ++i) {
        alpha[i] = cx(0.0, 0.0);
    }
    for (i = 0; i < SDRE_MODEL_N; ++i) {
        /* multiply by (s - s_i): new[j] = old[j-1] - s_i old[j] (lowest first, degree i+1) */
        for (j = i + 1u; j > 0u; --j) {
            alpha[j] = cx_sub(alpha[j - 1u], cx_mul(ws->poles[i], alpha[j]));
        }
        alpha[0] = cx_sub(cx(0.0, 0.0), cx_mul(ws->poles[i], alpha[0]));
    }

    /* a(s) = s (s^2 + e1 s + e0)(s^2 + f1 s + f0) */
    e1 = -sdc->a11;
    e0 = -sdc->a13 * sdc->a31;
    f1 = -sdc->a44;
    f0 = -sdc->a45;
    a4 = e1 + f1;
    a3 = e0 + f0 + e1 * f1;
    a2 = e1 * f0 + e0 * f1;
    a1 = e0 * f0;
    delta[0] = alpha[0].re;
    delta[1] = alpha[1].re - a1;
    delta[2] = alpha[2].re - a2;
    delta[3] = alpha[3].re - a3;
    delta[4] = alpha[4].re - a4;

    d = sdc->a13 * sdc->a35;
    ky = sdre_sqrt(q / r);
    /* s^0: b4 d K_y = alpha_0; a cheap consistency check of the roots. */
    if (!(fabs(delta[0] / (sdc->b4 * d) - ky) <= KY_CHECK_TOL * ky)) {
        ws->warm = false;
        return SDRE_NO_CONVERGENCE;
    }
    k[SDRE_X_Y] = ky;
    k[SDRE_X_VEDOT] = delta[4] / sdc->b4;                    /* s^4 */
    k[SDRE_X_VE] = delta[3] / sdc->b4 - e1 * k[SDRE_X_VEDOT]; /* s^3 */
    /* s^2 and s^1: [a15 a35; d m22] [K_ydot; K_PL] = [rhs2; rhs1] */
    m22 = sdc->a31 * sdc->a15 + sdc->a35 * e1;
    rhs2 = delta[2] / sdc->b4 - e0 * k[SDRE_X_VEDOT] - e1 * k[SDRE_X_VE];
    rhs1 = delta[1] / sdc->b4 - sdc->a15 * ky - e0 * k[SDRE_X_VE];
    det = sdc->a15 * m22 - sdc->a35 * d;
    k[SDRE_X_YDOT] = (rhs2 * m22 - sdc->a35 * rhs1) / det;
    k[SDRE_X_PL] = (sdc->a15 * rhs1 - d * rhs2) / det;

    for (i = 0; i < SDRE_MODEL_N; ++i) {
        if (!isfinite(k[i])) {
            ws->warm = false;
            return SDRE_NO_CONVERGENCE;
        }
    }
    /* element by element: GCC would turn a copy loop into a memcpy call, about 100
     * instructions on the 750 */
    K[SDRE_X_YDOT] = k[SDRE_X_YDOT];
    K[SDRE_X_Y] = k[SDRE_X_Y];
    K[SDRE_X_PL] = k[SDRE_X_PL];
    K[SDRE_X_VEDOT] = k[SDRE_X_VEDOT];
    K[SDRE_X_VE] = k[SDRE_X_VE];
    ws->warm = true;
    return SDRE_OK;
}

/* The generic route on the dense hydraulic matrices, behind the same rule as the structured one. */
static sdre_status generic_hydraulic(const sdre_sdc *sdc, double q, double r, sdre_gain_ws *ws,
                                     double K[SDRE_MODEL_N])
{
    double A[SDRE_MODEL_N * SDRE_MODEL_N], B[SDRE_MODEL_N];
    double Q[SDRE_MODEL_N * SDRE_MODEL_N];
    double Kg[SDRE_MODEL_N];
    sdre_status st;
    if (sdc->a35 == 0.0 || q == 0.0) {
        return SDRE_NOT_STABILIZABLE; /* same rule as the structured route */
    }
    sdre_sdc_to_dense(sdc, A, B);
    (void)memset(Q, 0, sizeof Q);
    Q[SDRE_X_Y * SDRE_MODEL_N + SDRE_X_Y] = q;
    /* Controllability is decided by the rule above; near the edge the pair is controllable
     * however small its subdiagonal, so no tolerance here. */
    st = sdre_gain_generic_tol(SDRE_MODEL_N, A, B, Q, r, 0.0, &ws->generic, Kg);
    if (st == SDRE_NOT_STABILIZABLE) {
        /* The rule above has decided that the pair is stabilizable; fewer than five clearly
         * stable eigenvalues of the dense H means rounding hid the position mode (within about
         * 1e-10 relative of a dead-band edge, docs/design.md section 5): not resolved. */
        return SDRE_NO_CONVERGENCE;
    }
    if (st != SDRE_OK) {
        return st;
    }
    /* Near a dead-band edge the dense route loses the near-uncontrollable position mode
     * (there H has an eigenvalue pair of 1e-8 next to entries of 1e10); the exact identity
     * K_y = sqrt(q/r) catches a gain that is wrong, not merely inaccurate. */
    if (!(fabs(Kg[SDRE_X_Y] - sdre_sqrt(q / r)) <= GENERIC_KY_CHECK_TOL * sdre_sqrt(q / r))) {
        return SDRE_NO_CONVERGENCE;
    }
    (void)memcpy(K, Kg, sizeof Kg);
    return SDRE_OK;
}

sdre_status sdre_gain_sdc(const sdre_sdc *sdc, double q, double r, sdre_gain_method method,
                          sdre_gain_ws *ws, double K[SDRE_MODEL_N])
{
    /* Both routes see the same non-finite SDC the same way (a denormal ve can overflow a45). */
    if (sdc == NULL || ws == NULL || K == NULL || !sdc_finite(sdc) || !isfinite(q) ||
        !isfinite(r) || !(r > 0.0) || q < 0.0 || !isfinite(q / r)) {
        return SDRE_INVALID_INPUT;
    }
    if (method == SDRE_METHOD_GENERIC) {
        return generic_hydraulic(sdc, q, r, ws, K);
    }
    if (method != SDRE_METHOD_STRUCTURED) {
        return SDRE_INVALID_INPUT;
    }
    return sdre_gain_structured(sdc, q, r, &ws->structured, K);
}

sdre_status sdre_gain_hydraulic(const sdre_model_params *p, const double x[SDRE_MODEL_N],
                                double q, double r, sdre_gain_method method, sdre_gain_ws *ws,
                                double K[SDRE_MODEL_N])
{
    sdre_sdc sdc;
    sdre_status st;
    if (sdre_model_params_check(p) != SDRE_OK) {
        return SDRE_INVALID_INPUT;
    }
    st = sdre_model_sdc(p, x, &sdc);
    if (st != SDRE_OK) {
        return st;
    }
    return sdre_gain_sdc(&sdc, q, r, method, ws, K);
}
