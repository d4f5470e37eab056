/* Pole placement and QR's guards and rare paths against closed forms: the double integrator's
 * gain, every non-finite input, poles not closed under conjugation, a zero input vector, a gain
 * that overflows; QR on a defective 2x2 block (equal eigenvalues, w = 0) and on a block whose
 * eigenvalues overflow; polynomial roots with each invalid input, zero coefficients, and warm
 * starts that are not finite or coincide. */
#include "test_util.h"
#include "sdre.h"

#include <float.h>
#include <string.h>

/* x1' = x2, x2' = u: char. polynomial of A - B K is s^2 + k2 s + k1. */
static const double k_A[4] = {0.0, 1.0, 0.0, 0.0};
static const double k_B[2] = {0.0, 1.0};

static sdre_status place2(const double *A, const double *B, sdre_complex p0, sdre_complex p1,
                          double K[2])
{
    sdre_complex poles[2];
    poles[0] = p0;
    poles[1] = p1;
    K[0] = K[1] = 99.0;
    return sdre_place_single_input(2, A, B, poles, 0.0, K);
}

static sdre_complex c(double re, double im)
{
    sdre_complex z;
    z.re = re;
    z.im = im;
    return z;
}

static void test_double_integrator(void **state)
{
    double K[2];
    (void)state;
    /* (s + 1)(s + 2) = s^2 + 3 s + 2 */
    assert_int_equal(place2(k_A, k_B, c(-1.0, 0.0), c(-2.0, 0.0), K), SDRE_OK);
    ASSERT_CLOSE(K[0], 2.0, 1e-13, 1e-300);
    ASSERT_CLOSE(K[1], 3.0, 1e-13, 1e-300);
    /* (s + 1)^2 + 4 = s^2 + 2 s + 5, the pair in either order */
    assert_int_equal(place2(k_A, k_B, c(-1.0, -2.0), c(-1.0, 2.0), K), SDRE_OK);
    ASSERT_CLOSE(K[0], 5.0, 1e-13, 1e-300);
    ASSERT_CLOSE(K[1], 2.0, 1e-13, 1e-300);
}

static void test_place_invalid_input(void **state)
{
    double A[4], B[2], K[2];
    const sdre_complex ok[2] = {{-1.0, 0.0}, {-2.0, 0.0}};
    size_t i;
    (void)state;
    K[0] = K[1] = 99.0;
    assert_int_equal(sdre_place_single_input(2, NULL, k_B, ok, 0.0, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_place_single_input(2, k_A, NULL, ok, 0.0, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_place_single_input(2, k_A, k_B, NULL, 0.0, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_place_single_input(2, k_A, k_B, ok, 0.0, NULL), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_place_single_input(0, k_A, k_B, ok, 0.0, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_place_single_input(SDRE_MAX_N + 1u, k_A, k_B, ok, 0.0, K),
                     SDRE_INVALID_INPUT);
    assert_int_equal(sdre_place_single_input(2, k_A, k_B, ok, -1.0, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_place_single_input(2, k_A, k_B, ok, (double)NAN, K), SDRE_INVALID_INPUT);
    for (i = 0; i < 4; ++i) {
        memcpy(A, k_A, sizeof A);
        A[i] = (double)NAN;
        assert_int_equal(place2(A, k_B, ok[0], ok[1], K), SDRE_INVALID_INPUT);
    }
    for (i = 0; i < 2; ++i) {
        memcpy(B, k_B, sizeof B);
        B[i] = (double)INFINITY;
        assert_int_equal(place2(k_A, B, ok[0], ok[1], K), SDRE_INVALID_INPUT);
    }
    assert_int_equal(place2(k_A, k_B, c((double)NAN, 0.0), ok[1], K), SDRE_INVALID_INPUT);
    assert_int_equal(place2(k_A, k_B, ok[0], c(-1.0, (double)NAN), K), SDRE_INVALID_INPUT);
    /* not closed under conjugation: a lone complex pole last, real parts apart, imaginary parts
     * not opposite, a complex pole next to a real one */
    assert_int_equal(place2(k_A, k_B, ok[0], c(-1.0, 1.0), K), SDRE_INVALID_INPUT);
    assert_int_equal(place2(k_A, k_B, c(-1.0, 1.0), c(-2.0, -1.0), K), SDRE_INVALID_INPUT);
    assert_int_equal(place2(k_A, k_B, c(-1.0, 1.0), c(-1.0, 2.0), K), SDRE_INVALID_INPUT);
    assert_int_equal(place2(k_A, k_B, c(-1.0, 1e-20), c(-1.0, 0.0), K), SDRE_INVALID_INPUT);
    assert_true(K[0] == 99.0 && K[1] == 99.0);
}

static void test_place_unreachable_and_overflow(void **state)
{
    const double zero_B[2] = {0.0, 0.0};
    double K[2];
    (void)state;
    /* u reaches nothing: not controllable even with tolerance 0 */
    assert_int_equal(place2(k_A, zero_B, c(-1.0, 0.0), c(-2.0, 0.0), K), SDRE_NOT_STABILIZABLE);
    /* k1 = p0 p1 = 1e400 is not a double */
    assert_int_equal(place2(k_A, k_B, c(-1e200, 0.0), c(-1e200, 0.0), K), SDRE_NO_CONVERGENCE);
    assert_true(K[0] == 99.0 && K[1] == 99.0);
}

static void test_hqr_guards(void **state)
{
    double h[4] = {1.0, 2.0, 3.0, 4.0};
    sdre_complex eig[2];
    (void)state;
    assert_int_equal(sdre_hqr(2, 2, NULL, eig), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_hqr(2, 2, h, NULL), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_hqr(0, 2, h, eig), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_hqr(SDRE_LINALG_MAX_N + 1u, SDRE_LINALG_MAX_N + 1u, h, eig),
                     SDRE_INVALID_INPUT);
    assert_int_equal(sdre_hqr(2, 1, h, eig), SDRE_INVALID_INPUT);
    h[2] = (double)INFINITY;
    assert_int_equal(sdre_hqr(2, 2, h, eig), SDRE_INVALID_INPUT);
}

static void test_hqr_defective_block(void **state)
{
    /* [[2, 0], [1, 2]]: one eigenvalue 2 twice (a Jordan block), found as a 2x2 block whose
     * discriminant and off-diagonal product are both exactly 0 */
    double h[4] = {2.0, 0.0, 1.0, 2.0};
    sdre_complex eig[2];
    (void)state;
    assert_int_equal(sdre_hqr(2, 2, h, eig), SDRE_OK);
    assert_true(eig[0].re == 2.0 && eig[0].im == 0.0);
    assert_true(eig[1].re == 2.0 && eig[1].im == 0.0);
}

static void test_hqr_overflowing_eigenvalues(void **state)
{
    /* [[M, M], [-M, M]] has eigenvalues M (1 +/- i); the block's discriminant -M^2 overflows */
    const double M = 1e200;
    double h[4];
    sdre_complex eig[2];
    (void)state;
    h[0] = M;
    h[1] = M;
    h[2] = -M;
    h[3] = M;
    assert_int_equal(sdre_hqr(2, 2, h, eig), SDRE_NO_CONVERGENCE);
    /* a tenth of the size is representable: M (1 +/- i) */
    h[0] = 1e100;
    h[1] = 1e100;
    h[2] = -1e100;
    h[3] = 1e100;
    assert_int_equal(sdre_hqr(2, 2, h, eig), SDRE_OK);
    ASSERT_CLOSE(eig[0].re, 1e100, 1e-15, 1e-300);
    ASSERT_CLOSE(fabs(eig[0].im), 1e100, 1e-15, 1e-300);
    assert_true(eig[1].im == -eig[0].im);
}

/* ---- polynomial roots ------------------------------------------------------------------ */

/* Every root in @p want (n of them) has one of @p got within @p tol (absolute). */
static void assert_roots(const sdre_complex *got, const sdre_complex *want, size_t n, double tol)
{
    size_t i, j;
    for (i = 0; i < n; ++i) {
        double best = (double)INFINITY;
        for (j = 0; j < n; ++j) {
            const double d = hypot(got[j].re - want[i].re, got[j].im - want[i].im);
            best = d < best ? d : best;
        }
        if (!(best <= tol)) {
            fail_msg("root %g%+gi not found (nearest %.3g away)", want[i].re, want[i].im, best);
        }
    }
}

static void test_poly_roots_guards(void **state)
{
    const double ok[3] = {2.0, -3.0, 1.0};
    double coef[3];
    sdre_complex roots[SDRE_POLY_MAX_DEGREE];
    unsigned sweeps = 77u;
    (void)state;
    assert_int_equal(sdre_poly_roots(0, ok, false, 50, roots, &sweeps), SDRE_INVALID_INPUT);
    assert_int_equal(sweeps, 0u);
    assert_int_equal(sdre_poly_roots(SDRE_POLY_MAX_DEGREE + 1u, ok, false, 50, roots, NULL),
                     SDRE_INVALID_INPUT);
    assert_int_equal(sdre_poly_roots(2, NULL, false, 50, roots, NULL), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_poly_roots(2, ok, false, 50, NULL, NULL), SDRE_INVALID_INPUT);
    memcpy(coef, ok, sizeof coef);
    coef[1] = (double)NAN;
    assert_int_equal(sdre_poly_roots(2, coef, false, 50, roots, NULL), SDRE_INVALID_INPUT);
    memcpy(coef, ok, sizeof coef);
    coef[0] = 0.0; /* a root at 0: the caller divides it out */
    assert_int_equal(sdre_poly_roots(2, coef, false, 50, roots, NULL), SDRE_INVALID_INPUT);
    memcpy(coef, ok, sizeof coef);
    coef[2] = 0.0; /* not of degree 2 */
    assert_int_equal(sdre_poly_roots(2, coef, false, 50, roots, NULL), SDRE_INVALID_INPUT);
    /* no sweep allowed: no convergence */
    assert_int_equal(sdre_poly_roots(2, ok, false, 0, roots, &sweeps), SDRE_NO_CONVERGENCE);
}

static void test_poly_roots_subnormal_start(void **state)
{
    /* 1e-310 + z: a subnormal coefficient (its log2 from frexp) and a start radius of about
     * 2^-1030, below the normal range (built by ldexp). A root that small is not resolved (the
     * squared residual of the stop rule underflows); the start must stay finite and that small. */
    const double c1[2] = {1e-310, 1.0};
    /* z^2 + 1e-310 z - 1: a subnormal middle coefficient, roots (-e +- sqrt(e^2 + 4)) / 2 */
    const double c2[3] = {-1.0, 1e-310, 1.0};
    sdre_complex roots[SDRE_POLY_MAX_DEGREE];
    unsigned sweeps = 0;
    double hi, lo;
    (void)state;
    assert_int_equal(sdre_poly_roots(1, c1, false, 50, roots, &sweeps), SDRE_OK);
    assert_true(isfinite(roots[0].re) && isfinite(roots[0].im));
    assert_true(fabs(roots[0].re) + fabs(roots[0].im) < 1e-308);
    assert_true(fabs(roots[0].re) + fabs(roots[0].im) > 1e-312);
    assert_int_equal(sdre_poly_roots(2, c2, false, 50, roots, &sweeps), SDRE_OK);
    hi = roots[0].re > roots[1].re ? roots[0].re : roots[1].re;
    lo = roots[0].re > roots[1].re ? roots[1].re : roots[0].re;
    ASSERT_CLOSE(hi, 1.0, 1e-15, 0.0);
    ASSERT_CLOSE(lo, -1.0, 1e-15, 0.0);
    assert_true(fabs(roots[0].im) <= 1e-15 && fabs(roots[1].im) <= 1e-15);
}

static void test_poly_roots_huge_derivative(void **state)
{
    /* 1e160 (z^2 - 1): roots +-1, with |p'(z)|^2 = 4e320 |z|^2 beyond the double range: the
     * corrections must not square p' (Smith's division) */
    const double c[3] = {-1e160, 0.0, 1e160};
    sdre_complex roots[SDRE_POLY_MAX_DEGREE];
    unsigned sweeps = 0;
    double hi, lo;
    (void)state;
    assert_int_equal(sdre_poly_roots(2, c, false, 50, roots, &sweeps), SDRE_OK);
    hi = roots[0].re > roots[1].re ? roots[0].re : roots[1].re;
    lo = roots[0].re > roots[1].re ? roots[1].re : roots[0].re;
    ASSERT_CLOSE(hi, 1.0, 1e-15, 0.0);
    ASSERT_CLOSE(lo, -1.0, 1e-15, 0.0);
    assert_true(fabs(roots[0].im) <= 1e-15 && fabs(roots[1].im) <= 1e-15);
}

static void test_poly_roots_zero_coefficients(void **state)
{
    /* z^2 - 1 (roots +-1) and z^4 - 16 (roots +-2, +-2i): the Newton polygon skips the zero
     * coefficients */
    const double c2[3] = {-1.0, 0.0, 1.0};
    const double c4[5] = {-16.0, 0.0, 0.0, 0.0, 1.0};
    const sdre_complex want2[2] = {{1.0, 0.0}, {-1.0, 0.0}};
    const sdre_complex want4[4] = {{2.0, 0.0}, {-2.0, 0.0}, {0.0, 2.0}, {0.0, -2.0}};
    sdre_complex roots[SDRE_POLY_MAX_DEGREE];
    (void)state;
    assert_int_equal(sdre_poly_roots(2, c2, false, 50, roots, NULL), SDRE_OK);
    assert_roots(roots, want2, 2, 1e-14);
    assert_int_equal(sdre_poly_roots(4, c4, false, 50, roots, NULL), SDRE_OK);
    assert_roots(roots, want4, 4, 1e-13);
}

static void test_poly_roots_bad_warm_starts(void **state)
{
    /* (z - 1)(z - 2)(z - 3) = z^3 - 6 z^2 + 11 z - 6 */
    const double coef[4] = {-6.0, 11.0, -6.0, 1.0};
    const sdre_complex want[3] = {{1.0, 0.0}, {2.0, 0.0}, {3.0, 0.0}};
    sdre_complex roots[SDRE_POLY_MAX_DEGREE];
    (void)state;
    /* a start that is not finite: the Newton polygon's instead */
    roots[0] = c(1.5, 0.0);
    roots[1] = c((double)NAN, 0.0);
    roots[2] = c(2.5, 0.0);
    assert_int_equal(sdre_poly_roots(3, coef, true, 50, roots, NULL), SDRE_OK);
    assert_roots(roots, want, 3, 1e-13);
    roots[1] = c(0.0, (double)INFINITY);
    assert_int_equal(sdre_poly_roots(3, coef, true, 50, roots, NULL), SDRE_OK);
    assert_roots(roots, want, 3, 1e-13);
    /* three equal starts: the iterates' distances are 0, the correction is not finite; the
     * iterates are nudged apart and still converge */
    roots[0] = roots[1] = roots[2] = c(0.5, 0.5);
    assert_int_equal(sdre_poly_roots(3, coef, true, 100, roots, NULL), SDRE_OK);
    assert_roots(roots, want, 3, 1e-12);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_double_integrator),
        cmocka_unit_test(test_place_invalid_input),
        cmocka_unit_test(test_place_unreachable_and_overflow),
        cmocka_unit_test(test_hqr_guards),
        cmocka_unit_test(test_hqr_defective_block),
        cmocka_unit_test(test_hqr_overflowing_eigenvalues),
        cmocka_unit_test(test_poly_roots_guards),
        cmocka_unit_test(test_poly_roots_zero_coefficients),
        cmocka_unit_test(test_poly_roots_subnormal_start),
        cmocka_unit_test(test_poly_roots_huge_derivative),
        cmocka_unit_test(test_poly_roots_bad_warm_starts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
