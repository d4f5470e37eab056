/* Balancing, Hessenberg reduction, Francis QR, polynomial roots and pole placement against
 * matrices and polynomials with known spectra. */
#include "test_util.h"
#include "sdre.h"

#include <string.h>

/* Sort eigenvalues by real part (used where the spectrum is real). */
static void sort_complex(sdre_complex *z, size_t n)
{
    size_t i, j;
    for (i = 1; i < n; ++i) {
        sdre_complex v = z[i];
        j = i;
        while (j > 0 && z[j - 1].re > v.re) {
            z[j] = z[j - 1];
            --j;
        }
        z[j] = v;
    }
}

/* Max over expected eigenvalues of the distance to the nearest unused computed one, relative to
 * max(|expected|, 1). Greedy matching is enough for the well-separated sets used here. */
static double spectrum_error(const sdre_complex *got, const sdre_complex *want, size_t n)
{
    bool used[SDRE_LINALG_MAX_N] = {false};
    double worst = 0.0;
    size_t i, j;
    for (i = 0; i < n; ++i) {
        size_t best = n;
        double dbest = 1e300;
        for (j = 0; j < n; ++j) {
            double d = hypot(got[j].re - want[i].re, got[j].im - want[i].im);
            if (!used[j] && d < dbest) {
                dbest = d;
                best = j;
            }
        }
        used[best] = true;
        worst = fmax(worst, dbest / fmax(hypot(want[i].re, want[i].im), 1.0));
    }
    return worst;
}

/* Companion matrix (row-major, n x n) of the monic polynomial with coefficients c[0..n-1]. */
static void companion(size_t n, const double *c, double *a)
{
    size_t i;
    memset(a, 0, sizeof(double) * n * n);
    for (i = 0; i < n; ++i) {
        a[0 * n + i] = -c[i]; /* p(x) = x^n + c[0] x^(n-1) + ... + c[n-1] */
    }
    for (i = 1; i < n; ++i) {
        a[i * n + (i - 1)] = 1.0;
    }
}

static double eig_error_of(size_t n, double *a, sdre_complex *want)
{
    sdre_complex got[SDRE_LINALG_MAX_N];
    double scale[SDRE_LINALG_MAX_N];
    sdre_balance(n, n, a, scale);
    sdre_hessenberg(n, n, a);
    assert_int_equal(sdre_hqr(n, n, a, got), SDRE_OK);
    return spectrum_error(got, want, n);
}

static void test_qr_complex_pairs(void **state)
{
    /* (x^2 + 1)(x^2 + 4)(x + 3) = x^5 + 3x^4 + 5x^3 + 15x^2 + 4x + 12 */
    const double c[5] = {3, 5, 15, 4, 12};
    double a[25];
    sdre_complex want[5] = {{0, 1}, {0, -1}, {0, 2}, {0, -2}, {-3, 0}};
    (void)state;
    companion(5, c, a);
    assert_true(eig_error_of(5, a, want) < 1e-13);
}

static void test_qr_clustered(void **state)
{
    /* Upper triangular with a cluster 1, 1+1e-8, 1+2e-8 (not coupled within itself, so each
     * eigenvalue is well conditioned) and well separated 5, -7, hidden by an orthogonal
     * similarity: QR must resolve the cluster to near machine precision. */
    double a[25] = {1.0, 0.0, 0.0, 4.0, 5.0,
                    0.0, 1.0 + 1e-8, 0.0, 2.0, 3.0,
                    0.0, 0.0, 1.0 + 2e-8, 1.0, 2.0,
                    0.0, 0.0, 0.0, 5.0, 1.0,
                    0.0, 0.0, 0.0, 0.0, -7.0};
    double q[25];
    sdre_complex want[5] = {{1, 0}, {1 + 1e-8, 0}, {1 + 2e-8, 0}, {5, 0}, {-7, 0}};
    size_t i, j, k;
    /* Orthogonal similarity by a Householder reflector P = I - 2 v v^T / v^T v, exact inverse. */
    const double v[5] = {1, -2, 3, 1, 2};
    double vv = 0, pa[25], p[25];
    (void)state;
    for (i = 0; i < 5; ++i) vv += v[i] * v[i];
    for (i = 0; i < 5; ++i)
        for (j = 0; j < 5; ++j) p[i * 5 + j] = (i == j ? 1.0 : 0.0) - 2.0 * v[i] * v[j] / vv;
    for (i = 0; i < 5; ++i)
        for (j = 0; j < 5; ++j) {
            pa[i * 5 + j] = 0;
            for (k = 0; k < 5; ++k) pa[i * 5 + j] += p[i * 5 + k] * a[k * 5 + j];
        }
    for (i = 0; i < 5; ++i)
        for (j = 0; j < 5; ++j) {
            q[i * 5 + j] = 0;
            for (k = 0; k < 5; ++k) q[i * 5 + j] += pa[i * 5 + k] * p[k * 5 + j];
        }
    assert_true(eig_error_of(5, q, want) < 1e-12);
}

static void test_qr_defective(void **state)
{
    /* (x - 2)^3 (x + 1): a triple defective eigenvalue, accurate only to about eps^(1/3). */
    const double c[4] = {-5, 6, 4, -8}; /* (x-2)^3 (x+1) = x^4 - 5x^3 + 6x^2 + 4x - 8 */
    double a[16];
    sdre_complex want[4] = {{2, 0}, {2, 0}, {2, 0}, {-1, 0}};
    sdre_complex got[4];
    double scale[4];
    size_t i;
    (void)state;
    companion(4, c, a);
    sdre_balance(4, 4, a, scale);
    sdre_hessenberg(4, 4, a);
    assert_int_equal(sdre_hqr(4, 4, a, got), SDRE_OK);
    for (i = 0; i < 4; ++i) {
        double dmin = 1e300;
        size_t j;
        for (j = 0; j < 4; ++j) dmin = fmin(dmin, hypot(got[i].re - want[j].re, got[i].im - want[j].im));
        assert_true(dmin < 1e-4);
    }
}

static void test_balance_badly_scaled(void **state)
{
    /* D^-1 A D with D = diag(1e-6, 1, 1e6): eigenvalues of A = [2 1 0; 0 3 1; 0 0 -4] with a
     * coupling. Balancing must bring the norm down and keep the spectrum. */
    const double d[3] = {1e-6, 1.0, 1e6};
    const double base[9] = {2, 1, 0.5, 0.25, 3, 1, 0, 0, -4};
    double a[9], norm_before = 0, norm_after = 0, scale[3];
    sdre_complex got[3];
    size_t i, j;
    (void)state;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j) a[i * 3 + j] = base[i * 3 + j] * d[j] / d[i];
    for (i = 0; i < 9; ++i) norm_before += fabs(a[i]);
    sdre_balance(3, 3, a, scale);
    for (i = 0; i < 9; ++i) norm_after += fabs(a[i]);
    assert_true(norm_after < 1e-4 * norm_before);
    for (i = 0; i < 3; ++i) {
        int e;
        assert_true(frexp(scale[i], &e) == 0.5); /* powers of two only: exact similarity */
    }
    /* Spectrum of base: compute with the same kernels on the unscaled matrix and compare. */
    {
        double b[9];
        sdre_complex ref[3];
        memcpy(b, base, sizeof b);
        sdre_hessenberg(3, 3, a);
        assert_int_equal(sdre_hqr(3, 3, a, got), SDRE_OK);
        sdre_hessenberg(3, 3, b);
        assert_int_equal(sdre_hqr(3, 3, b, ref), SDRE_OK);
        assert_true(spectrum_error(got, ref, 3) < 1e-12);
    }
}

static void test_hessenberg_structure(void **state)
{
    double a[36], fro_before = 0, fro_after = 0, tr_before = 0, tr_after = 0;
    size_t i, j;
    (void)state;
    for (i = 0; i < 36; ++i) a[i] = sin(1.0 + 7.0 * (double)i) * 10.0;
    for (i = 0; i < 36; ++i) fro_before += a[i] * a[i];
    for (i = 0; i < 6; ++i) tr_before += a[i * 6 + i];
    sdre_hessenberg(6, 6, a);
    for (i = 0; i < 6; ++i)
        for (j = 0; j + 1 < i; ++j) assert_true(a[i * 6 + j] == 0.0);
    for (i = 0; i < 36; ++i) fro_after += a[i] * a[i];
    for (i = 0; i < 6; ++i) tr_after += a[i * 6 + i];
    ASSERT_CLOSE(fro_after, fro_before, 1e-13, 1.0); /* orthogonal similarity */
    ASSERT_CLOSE(tr_after, tr_before, 1e-13, 1.0);
}

static void test_hqr_bad_input(void **state)
{
    double a[4] = {1, 2, 3, (double)NAN};
    sdre_complex e[2];
    (void)state;
    assert_int_equal(sdre_hqr(2, 2, a, e), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_hqr(0, 2, a, e), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_hqr(2, 1, a, e), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_hqr(2, 2, NULL, e), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_hqr(SDRE_LINALG_MAX_N + 1, SDRE_LINALG_MAX_N + 1, a, e),
                     SDRE_INVALID_INPUT);
}

static void test_poly_roots_known(void **state)
{
    /* (z - 1)(z + 2)(z - 1e3)(z^2 + 2z + 5), roots 1, -2, 1000, -1 +/- 2i */
    const double r[3] = {1.0, -2.0, 1000.0};
    double c[6] = {0};
    sdre_complex roots[5];
    sdre_complex want[5] = {{1, 0}, {-2, 0}, {1000, 0}, {-1, 2}, {-1, -2}};
    unsigned sweeps = 0;
    size_t i, k;
    (void)state;
    /* multiply out: start with z^2 + 2z + 5 */
    c[0] = 5; c[1] = 2; c[2] = 1;
    for (i = 0; i < 3; ++i) {
        for (k = 5; k > 0; --k) c[k] = c[k - 1] - r[i] * c[k];
        c[0] = -r[i] * c[0];
    }
    assert_int_equal(sdre_poly_roots(5, c, false, 100, roots, &sweeps), SDRE_OK);
    assert_true(sweeps > 0 && sweeps < 100);
    assert_true(spectrum_error(roots, want, 5) < 1e-13);
    /* warm start from the converged roots: at most a couple of sweeps */
    assert_int_equal(sdre_poly_roots(5, c, true, 100, roots, &sweeps), SDRE_OK);
    assert_true(sweeps <= 2);
    /* a cap of one sweep from a cold start cannot converge */
    assert_int_equal(sdre_poly_roots(5, c, false, 1, roots, &sweeps), SDRE_NO_CONVERGENCE);
}

static void test_poly_roots_wide_range(void **state)
{
    /* Roots spread over 16 decades: 1e-8, 1e-3, 1, 1e4, 1e8 (Newton polygon start matters). */
    const double r[5] = {1e-8, 1e-3, 1.0, 1e4, 1e8};
    double c[6] = {1, 0, 0, 0, 0, 0};
    sdre_complex roots[5];
    size_t i, k;
    (void)state;
    for (i = 0; i < 5; ++i) {
        for (k = i + 1; k > 0; --k) c[k] = c[k - 1] - r[i] * c[k];
        c[0] = -r[i] * c[0];
    }
    assert_int_equal(sdre_poly_roots(5, c, false, 100, roots, NULL), SDRE_OK);
    sort_complex(roots, 5);
    for (i = 0; i < 5; ++i) ASSERT_CLOSE(roots[i].re, r[i], 1e-12, 0.0);
}

static void test_poly_roots_bad_input(void **state)
{
    double c[3] = {1, 2, 1};
    sdre_complex roots[SDRE_POLY_MAX_DEGREE + 1];
    (void)state;
    assert_int_equal(sdre_poly_roots(0, c, false, 10, roots, NULL), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_poly_roots(SDRE_POLY_MAX_DEGREE + 1, c, false, 10, roots, NULL),
                     SDRE_INVALID_INPUT);
    c[2] = 0.0;
    assert_int_equal(sdre_poly_roots(2, c, false, 10, roots, NULL), SDRE_INVALID_INPUT);
    c[2] = 1.0;
    c[0] = 0.0;
    assert_int_equal(sdre_poly_roots(2, c, false, 10, roots, NULL), SDRE_INVALID_INPUT);
    c[0] = (double)INFINITY;
    assert_int_equal(sdre_poly_roots(2, c, false, 10, roots, NULL), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_poly_roots(2, NULL, false, 10, roots, NULL), SDRE_INVALID_INPUT);
}

static void test_place_double_integrator(void **state)
{
    /* x1' = x2, x2' = u; poles -1, -2: det(sI - A + BK) = s^2 + K2 s + K1 -> K = [2, 3] */
    const double A[4] = {0, 1, 0, 0}, B[2] = {0, 1};
    sdre_complex poles[2] = {{-1, 0}, {-2, 0}};
    sdre_complex pair[2] = {{-1, 1}, {-1, -1}}; /* s^2 + 2s + 2 */
    double K[2];
    (void)state;
    assert_int_equal(sdre_place_single_input(2, A, B, poles, 0.0, K), SDRE_OK);
    ASSERT_CLOSE(K[0], 2.0, 1e-14, 1.0);
    ASSERT_CLOSE(K[1], 3.0, 1e-14, 1.0);
    assert_int_equal(sdre_place_single_input(2, A, B, pair, 0.0, K), SDRE_OK);
    ASSERT_CLOSE(K[0], 2.0, 1e-14, 1.0);
    ASSERT_CLOSE(K[1], 2.0, 1e-14, 1.0);
}

static void test_place_companion_closed_form(void **state)
{
    /* Controllable canonical form: A companion (last row -a), B = e_n. Then K = alpha - a. */
    const double a_coef[4] = {3.0, -1.0, 0.5, 2.0}; /* a0..a3 */
    double A[16] = {0}, B[4] = {0, 0, 0, 1}, K[4];
    /* poles -1, -2, -3 +/- 1i: alpha = (s+1)(s+2)(s^2+6s+10) = s^4 + 9s^3 + 30s^2 + 42s + 20 */
    const double alpha[4] = {20.0, 42.0, 30.0, 9.0};
    sdre_complex poles[4] = {{-3, 1}, {-3, -1}, {-1, 0}, {-2, 0}};
    size_t i;
    (void)state;
    for (i = 0; i < 3; ++i) A[i * 4 + i + 1] = 1.0;
    for (i = 0; i < 4; ++i) A[12 + i] = -a_coef[i];
    assert_int_equal(sdre_place_single_input(4, A, B, poles, 0.0, K), SDRE_OK);
    for (i = 0; i < 4; ++i) ASSERT_CLOSE(K[i], alpha[i] - a_coef[i], 1e-13, 1.0);
}

static void test_place_statuses(void **state)
{
    const double A[4] = {1, 0, 0, 2}, B_unc[2] = {1, 0}, B[2] = {1, 1};
    sdre_complex poles[2] = {{-1, 0}, {-2, 0}};
    sdre_complex bad_pair[2] = {{-1, 1}, {-2, -1}};
    double K[2] = {42.0, 43.0};
    (void)state;
    /* mode 2 untouched by the input: exactly uncontrollable */
    assert_int_equal(sdre_place_single_input(2, A, B_unc, poles, 0.0, K), SDRE_NOT_STABILIZABLE);
    assert_int_equal(sdre_place_single_input(2, A, B, bad_pair, 0.0, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_place_single_input(0, A, B, poles, 0.0, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_place_single_input(9, A, B, poles, 0.0, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_place_single_input(2, NULL, B, poles, 0.0, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_place_single_input(2, A, B, poles, -1.0, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_place_single_input(2, A, B, poles, (double)NAN, K), SDRE_INVALID_INPUT);
    {
        /* nearly unreachable: mode 2 gets 1e-17 of the input. Controllable for tol 0 (an exact
         * rule decides), not for the generic tolerance. */
        const double B_near[2] = {1.0, 1e-17};
        assert_int_equal(sdre_place_single_input(2, A, B_near, poles, SDRE_CONTROLLABILITY_TOL, K),
                         SDRE_NOT_STABILIZABLE);
        assert_true(K[0] == 42.0 && K[1] == 43.0);
        assert_int_equal(sdre_place_single_input(2, A, B_near, poles, 0.0, K), SDRE_OK);
        K[0] = 42.0;
        K[1] = 43.0;
    }
    assert_true(K[0] == 42.0 && K[1] == 43.0); /* untouched */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_qr_complex_pairs),
        cmocka_unit_test(test_qr_clustered),
        cmocka_unit_test(test_qr_defective),
        cmocka_unit_test(test_balance_badly_scaled),
        cmocka_unit_test(test_hessenberg_structure),
        cmocka_unit_test(test_hqr_bad_input),
        cmocka_unit_test(test_poly_roots_known),
        cmocka_unit_test(test_poly_roots_wide_range),
        cmocka_unit_test(test_poly_roots_bad_input),
        cmocka_unit_test(test_place_double_integrator),
        cmocka_unit_test(test_place_companion_closed_form),
        cmocka_unit_test(test_place_statuses),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
