/* SDRE gain: closed forms, the docs/design.md section 3 example, structured vs generic, and every
 * status path with the caller's gain buffer left untouched. The 60-digit comparison is in tests/golden. */
#include "test_util.h"
#include "sdre.h"

#include <string.h>

static const double k_sentinel = 12345.0;

static void fill(double *k, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i) k[i] = k_sentinel;
}

static void assert_untouched(const double *k, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i) assert_true(k[i] == k_sentinel);
}

static void test_scalar_closed_form(void **state)
{
    /* x' = a x + b u, Q = q, R = r: K = (a + sqrt(a^2 + b^2 q / r)) / b */
    static sdre_generic_ws ws;
    const double a = 3.0, b = 2.0, q = 5.0, r = 0.5;
    double K;
    (void)state;
    assert_int_equal(sdre_gain_generic(1, &a, &b, &q, r, &ws, &K), SDRE_OK);
    ASSERT_CLOSE(K, (a + sqrt(a * a + b * b * q / r)) / b, 1e-14, 0.0);
}

static void test_double_integrator_closed_form(void **state)
{
    /* x1' = x2, x2' = u, Q = diag(q, 0), R = r: K = [sqrt(q/r), sqrt(2 sqrt(q/r))] */
    static sdre_generic_ws ws;
    const double A[4] = {0, 1, 0, 0}, B[2] = {0, 1}, Q[4] = {100.0, 0, 0, 0};
    double K[2];
    (void)state;
    assert_int_equal(sdre_gain_generic(2, A, B, Q, 4.0, &ws, K), SDRE_OK);
    ASSERT_CLOSE(K[0], 5.0, 1e-13, 0.0);
    ASSERT_CLOSE(K[1], sqrt(10.0), 1e-13, 0.0);
}

static void test_design_example(void **state)
{
    /* docs/design.md section 3: x = (0.1, 0.01, 1e6, 0, 2.0), q = 1e6, r = 1:
     * K = [-0.24375, 1000, 1.9307e-7, 4.4131e-3, 1.0516] (digits as printed there), poles
     * -27.15 +/- 335.9j, -105.5 +/- 112.4j, -51.5. */
    static sdre_gain_ws ws;
    sdre_model_params p;
    const double x[5] = {0.1, 0.01, 1e6, 0.0, 2.0};
    const double want[5] = {-0.24375, 1000.0, 1.9307e-7, 4.4131e-3, 1.0516};
    const double pole_re[5] = {-27.15, -27.15, -105.5, -105.5, -51.5};
    const double pole_im[5] = {335.9, -335.9, 112.4, -112.4, 0.0};
    double K[5], Kg[5];
    size_t i, j;
    (void)state;
    sdre_model_params_default(&p);
    sdre_gain_ws_init(&ws);
    assert_int_equal(sdre_gain_hydraulic(&p, x, 1e6, 1.0, SDRE_METHOD_STRUCTURED, &ws, K), SDRE_OK);
    for (i = 0; i < 5; ++i) ASSERT_CLOSE(K[i], want[i], 5e-4, 0.0);
    assert_true(K[1] == 1000.0); /* sqrt(q/r), the integrator's entry */
    for (i = 0; i < 5; ++i) {
        double best = 1e300;
        for (j = 0; j < 5; ++j)
            best = fmin(best, hypot(ws.structured.poles[j].re - pole_re[i],
                                    ws.structured.poles[j].im - pole_im[i]));
        assert_true(best < 0.06); /* printed to 0.05 */
    }
    /* generic route agrees with the structured one */
    assert_int_equal(sdre_gain_hydraulic(&p, x, 1e6, 1.0, SDRE_METHOD_GENERIC, &ws, Kg), SDRE_OK);
    for (i = 0; i < 5; ++i) ASSERT_CLOSE(Kg[i], K[i], 1e-10, 0.0);
}

static void test_warm_equals_cold(void **state)
{
    static sdre_gain_ws warm, cold;
    sdre_model_params p;
    double x[5] = {0.3, 0.05, 2e6, 100.0, 3.0}, Kw[5], Kc[5];
    int step;
    (void)state;
    sdre_model_params_default(&p);
    sdre_gain_ws_init(&warm);
    for (step = 0; step < 50; ++step) {
        x[0] = 0.3 * cos(0.1 * step);
        x[2] = 2e6 * sin(0.07 * step);
        x[4] = 3.0 + sin(0.05 * step);
        sdre_gain_ws_init(&cold);
        assert_int_equal(sdre_gain_hydraulic(&p, x, 1e6, 1.0, SDRE_METHOD_STRUCTURED, &warm, Kw), SDRE_OK);
        assert_int_equal(sdre_gain_hydraulic(&p, x, 1e6, 1.0, SDRE_METHOD_STRUCTURED, &cold, Kc), SDRE_OK);
        assert_true(sdre_reference_error(Kw, Kc) <= 1e-13);
        if (step > 0) assert_true(warm.structured.sweeps <= cold.structured.sweeps);
    }
}

static void test_generic_near_dead_band_edge(void **state)
{
    /* ve = vep (1 + 1e-9): H has an eigenvalue pair of 1e-7 beside entries of 1e10. QR alone
     * gets that pair to about 1 % (so does the placed gain); the Newton (Kleinman) steps must
     * bring the generic gain to the structured one (accurate to 1e-13 there, see the golden
     * test). Measured 5e-15. */
    static sdre_gain_ws ws;
    sdre_model_params p;
    const double x[5] = {0.1, 0.0, 0.0, 0.0, 0.43000000043000003};
    double Ks[5], Kg[5];
    (void)state;
    sdre_model_params_default(&p);
    sdre_gain_ws_init(&ws);
    assert_int_equal(sdre_gain_hydraulic(&p, x, 1e6, 1.0, SDRE_METHOD_STRUCTURED, &ws, Ks), SDRE_OK);
    assert_int_equal(sdre_gain_hydraulic(&p, x, 1e6, 1.0, SDRE_METHOD_GENERIC, &ws, Kg), SDRE_OK);
    assert_true(sdre_reference_error(Kg, Ks) <= 1e-10);
}

static void test_structured_statuses(void **state)
{
    static sdre_gain_ws ws;
    sdre_model_params p;
    double x[5] = {0.1, 0.0, 0.0, 0.0, 0.3}; /* dead band */
    double K[5];
    int m;
    (void)state;
    sdre_model_params_default(&p);
    for (m = 0; m < 2; ++m) {
        const sdre_gain_method method = m == 0 ? SDRE_METHOD_STRUCTURED : SDRE_METHOD_GENERIC;
        sdre_gain_ws_init(&ws);
        fill(K, 5);
        x[4] = 0.3;
        assert_int_equal(sdre_gain_hydraulic(&p, x, 1e6, 1.0, method, &ws, K), SDRE_NOT_STABILIZABLE);
        x[4] = 0.0; /* centred spool: inside the dead band too */
        assert_int_equal(sdre_gain_hydraulic(&p, x, 1e6, 1.0, method, &ws, K), SDRE_NOT_STABILIZABLE);
        x[4] = 2.0;
        x[2] = 6e6; /* |P_L| = P_s */
        assert_int_equal(sdre_gain_hydraulic(&p, x, 1e6, 1.0, method, &ws, K), SDRE_NOT_STABILIZABLE);
        x[2] = 0.0;
        assert_int_equal(sdre_gain_hydraulic(&p, x, 0.0, 1.0, method, &ws, K), SDRE_NOT_STABILIZABLE);
        assert_int_equal(sdre_gain_hydraulic(&p, x, 1e6, 0.0, method, &ws, K), SDRE_INVALID_INPUT);
        assert_int_equal(sdre_gain_hydraulic(&p, x, 1e6, -1.0, method, &ws, K), SDRE_INVALID_INPUT);
        assert_int_equal(sdre_gain_hydraulic(&p, x, -1.0, 1.0, method, &ws, K), SDRE_INVALID_INPUT);
        assert_int_equal(sdre_gain_hydraulic(&p, x, (double)NAN, 1.0, method, &ws, K), SDRE_INVALID_INPUT);
        assert_int_equal(sdre_gain_hydraulic(&p, x, 1e6, (double)INFINITY, method, &ws, K), SDRE_INVALID_INPUT);
        assert_int_equal(sdre_gain_hydraulic(&p, x, 1e300, 1e-300, method, &ws, K), SDRE_INVALID_INPUT);
        x[3] = (double)NAN;
        assert_int_equal(sdre_gain_hydraulic(&p, x, 1e6, 1.0, method, &ws, K), SDRE_INVALID_INPUT);
        x[3] = -(double)INFINITY;
        assert_int_equal(sdre_gain_hydraulic(&p, x, 1e6, 1.0, method, &ws, K), SDRE_INVALID_INPUT);
        x[3] = 0.0;
        assert_int_equal(sdre_gain_hydraulic(NULL, x, 1e6, 1.0, method, &ws, K), SDRE_INVALID_INPUT);
        assert_int_equal(sdre_gain_hydraulic(&p, NULL, 1e6, 1.0, method, &ws, K), SDRE_INVALID_INPUT);
        assert_int_equal(sdre_gain_hydraulic(&p, x, 1e6, 1.0, method, NULL, K), SDRE_INVALID_INPUT);
        assert_int_equal(sdre_gain_hydraulic(&p, x, 1e6, 1.0, method, &ws, NULL), SDRE_INVALID_INPUT);
        assert_untouched(K, 5);
    }
    assert_int_equal(sdre_gain_hydraulic(&p, x, 1e6, 1.0, (sdre_gain_method)7, &ws, K), SDRE_INVALID_INPUT);
    assert_untouched(K, 5);
}

/* Every component at its extremes and far beyond: a defined status, and finite K when ok. */
static void test_extremes(void **state)
{
    static sdre_gain_ws ws;
    sdre_model_params p;
    static const double values[5][9] = {
        {0.0, 2.2, -2.2, 1e-300, -1e-300, 1e3, -1e3, 1e300, -1e300},
        {0.0, 0.2, -0.2, 1e-300, -1e-300, 1e3, -1e3, 1e300, -1e300},
        {0.0, 5.88e6, -5.88e6, 5.999999999e6, -6e6, 1e-300, 6.1e6, 1e300, -1e300},
        {0.0, 5000.0, -5000.0, 1e-300, -1e-300, 1e9, -1e9, 1e300, -1e300},
        {10.0, -10.0, 0.45, -0.45, 1e-300, 0.43000000000000005, -0.21000000000000002, 1e300, -1e300}};
    static const double qr[4][2] = {{1e2, 1.0}, {1e10, 1.0}, {1.0, 1e-10}, {1e-10, 1e10}};
    size_t c, v, k, i;
    int m;
    (void)state;
    sdre_model_params_default(&p);
    for (m = 0; m < 2; ++m) {
        for (c = 0; c < 5; ++c) {
            for (v = 0; v < 9; ++v) {
                for (k = 0; k < 4; ++k) {
                    double x[5] = {0.5, 0.0, 1e6, 0.0, 2.0}, K[5];
                    sdre_status st;
                    x[c] = values[c][v];
                    fill(K, 5);
                    sdre_gain_ws_init(&ws);
                    st = sdre_gain_hydraulic(&p, x, qr[k][0], qr[k][1],
                                             m ? SDRE_METHOD_GENERIC : SDRE_METHOD_STRUCTURED, &ws, K);
                    assert_true(st == SDRE_OK || st == SDRE_NOT_STABILIZABLE ||
                                st == SDRE_NO_CONVERGENCE || st == SDRE_INVALID_INPUT);
                    if (st == SDRE_OK) {
                        for (i = 0; i < 5; ++i) assert_true(isfinite(K[i]));
                        /* the generic route is only held to this inside q/r 1e2..1e10 */
                        if (m == 0 || k < 3) {
                            ASSERT_CLOSE(K[1], sqrt(qr[k][0] / qr[k][1]), 1e-6, 0.0);
                        }
                    } else {
                        assert_untouched(K, 5);
                    }
                }
            }
        }
    }
}

static void test_generic_statuses(void **state)
{
    static sdre_generic_ws ws;
    /* unstable mode 2 that the input cannot reach: no stabilizing solution */
    const double A[4] = {-1.0, 0.0, 0.0, 2.0}, B[2] = {1.0, 0.0}, Q[4] = {1, 0, 0, 1};
    const double Qasym[4] = {1, 0.5, 0.0, 1}, Qneg[4] = {-1, 0, 0, 1};
    const double Anan[4] = {-1.0, (double)NAN, 0.0, 2.0};
    double K[2];
    sdre_complex eig[4];
    (void)state;
    fill(K, 2);
    assert_int_equal(sdre_gain_generic(2, A, B, Q, 1.0, &ws, K), SDRE_NOT_STABILIZABLE);
    assert_int_equal(sdre_gain_generic(2, A, B, Qasym, 1.0, &ws, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_gain_generic(2, A, B, Qneg, 1.0, &ws, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_gain_generic(2, Anan, B, Q, 1.0, &ws, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_gain_generic(2, A, B, Q, 0.0, &ws, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_gain_generic(2, A, B, Q, -2.0, &ws, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_gain_generic(0, A, B, Q, 1.0, &ws, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_gain_generic(SDRE_MAX_N + 1, A, B, Q, 1.0, &ws, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_gain_generic(2, A, B, Q, 1.0, NULL, K), SDRE_INVALID_INPUT);
    assert_untouched(K, 2);
    /* H keeps n stable eigenvalues (-2 mirrors the unreachable +2), so only the
     * controllability test can tell: eigenvalues -sqrt(2), +sqrt(2) (reachable mode) and +/-2 */
    assert_int_equal(sdre_hamiltonian_eigenvalues(2, A, B, Q, 1.0, &ws, eig), SDRE_OK);
    {
        int stable = 0, i;
        for (i = 0; i < 4; ++i) stable += eig[i].re < 0.0;
        assert_int_equal(stable, 2);
    }
    {
        /* the same hidden by a rotation: A2 = T^T [-1 0.3; 0 2] T, B2 = T^T [1; 0]. In floating
         * point the unstable mode is reachable at rounding level only. */
        const double c = cos(0.7), sn = sin(0.7);
        const double T[4] = {c, -sn, sn, c}, A0[4] = {-1.0, 0.3, 0.0, 2.0};
        double A2[4], B2[2], TA[4];
        int i, j, k;
        for (i = 0; i < 2; ++i)
            for (j = 0; j < 2; ++j) {
                TA[i * 2 + j] = 0.0;
                for (k = 0; k < 2; ++k) TA[i * 2 + j] += T[k * 2 + i] * A0[k * 2 + j];
            }
        for (i = 0; i < 2; ++i)
            for (j = 0; j < 2; ++j) {
                A2[i * 2 + j] = 0.0;
                for (k = 0; k < 2; ++k) A2[i * 2 + j] += TA[i * 2 + k] * T[k * 2 + j];
            }
        B2[0] = T[0];
        B2[1] = T[1];
        assert_int_equal(sdre_gain_generic(2, A2, B2, Q, 1.0, &ws, K), SDRE_NOT_STABILIZABLE);
        assert_untouched(K, 2);
    }
}

static void test_status_names(void **state)
{
    (void)state;
    assert_string_equal(sdre_status_name(SDRE_OK), "ok");
    assert_string_equal(sdre_status_name(SDRE_NOT_STABILIZABLE), "not_stabilizable");
    assert_string_equal(sdre_status_name(SDRE_NO_CONVERGENCE), "no_convergence");
    assert_string_equal(sdre_status_name(SDRE_INVALID_INPUT), "invalid_input");
    assert_string_equal(sdre_status_name((sdre_status)99), "unknown");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scalar_closed_form),  cmocka_unit_test(test_double_integrator_closed_form),
        cmocka_unit_test(test_design_example),      cmocka_unit_test(test_warm_equals_cold),
        cmocka_unit_test(test_generic_near_dead_band_edge),
        cmocka_unit_test(test_structured_statuses), cmocka_unit_test(test_extremes),
        cmocka_unit_test(test_generic_statuses),    cmocka_unit_test(test_status_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
