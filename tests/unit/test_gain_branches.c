/* The structured gain route's guards, one condition at a time: every non-finite SDC entry, the
 * rules that make the pair unstabilizable, overflowing data, a quintic that underflows, a warm
 * start that cannot converge, a lightly damped closed loop, and the generic route's input
 * checks around the double integrator's closed form. The contract is the header's
 * (sdre_gain.h); K must stay untouched on every status but SDRE_OK. */
#include "test_util.h"
#include "sdre.h"

#include <float.h>
#include <string.h>

#define K_SENTINEL 12345.0

/* SDC entries of the default model at a state well outside the dead band. */
static void open_valve_sdc(sdre_sdc *sdc)
{
    sdre_model_params p;
    const double x[SDRE_MODEL_N] = {0.05, 0.01, 2.0e6, 0.0, 1.5};
    sdre_model_params_default(&p);
    assert_int_equal(sdre_model_sdc(&p, x, sdc), SDRE_OK);
    assert_true(sdc->a35 != 0.0);
}

static void fill_sentinel(double K[SDRE_MODEL_N])
{
    size_t i;
    for (i = 0; i < SDRE_MODEL_N; ++i) {
        K[i] = K_SENTINEL;
    }
}

static void assert_untouched(const double K[SDRE_MODEL_N])
{
    size_t i;
    for (i = 0; i < SDRE_MODEL_N; ++i) {
        assert_true(K[i] == K_SENTINEL);
    }
}

static sdre_status structured(const sdre_sdc *sdc, double q, double r, double K[SDRE_MODEL_N])
{
    sdre_structured_ws ws;
    sdre_structured_ws_init(&ws);
    fill_sentinel(K);
    return sdre_gain_structured(sdc, q, r, &ws, K);
}

static void test_null_workspaces_are_ignored(void **state)
{
    (void)state;
    /* documented as resets; NULL must not be dereferenced */
    sdre_structured_ws_init(NULL);
    sdre_gain_ws_init(NULL);
}

static void test_each_nonfinite_entry_is_invalid(void **state)
{
    sdre_sdc base, sdc;
    double K[SDRE_MODEL_N];
    double *const fields[] = {&sdc.a11, &sdc.a13, &sdc.a15, &sdc.a31,
                              &sdc.a35, &sdc.a44, &sdc.a45, &sdc.b4};
    const double bad[] = {(double)NAN, (double)INFINITY, -(double)INFINITY};
    size_t f, b;
    (void)state;
    open_valve_sdc(&base);
    for (f = 0; f < sizeof fields / sizeof fields[0]; ++f) {
        for (b = 0; b < sizeof bad / sizeof bad[0]; ++b) {
            sdc = base;
            *fields[f] = bad[b];
            assert_int_equal(structured(&sdc, 1e6, 1.0, K), SDRE_INVALID_INPUT);
            assert_untouched(K);
        }
    }
}

static void test_weights_and_pointers(void **state)
{
    sdre_sdc sdc;
    sdre_structured_ws ws;
    double K[SDRE_MODEL_N];
    (void)state;
    open_valve_sdc(&sdc);
    sdre_structured_ws_init(&ws);
    fill_sentinel(K);
    assert_int_equal(sdre_gain_structured(NULL, 1e6, 1.0, &ws, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_gain_structured(&sdc, 1e6, 1.0, NULL, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_gain_structured(&sdc, 1e6, 1.0, &ws, NULL), SDRE_INVALID_INPUT);
    assert_int_equal(structured(&sdc, (double)NAN, 1.0, K), SDRE_INVALID_INPUT);
    assert_int_equal(structured(&sdc, (double)INFINITY, 1.0, K), SDRE_INVALID_INPUT);
    assert_int_equal(structured(&sdc, 1e6, (double)NAN, K), SDRE_INVALID_INPUT);
    assert_int_equal(structured(&sdc, 1e6, (double)INFINITY, K), SDRE_INVALID_INPUT);
    assert_int_equal(structured(&sdc, 1e6, 0.0, K), SDRE_INVALID_INPUT);
    assert_int_equal(structured(&sdc, 1e6, -1.0, K), SDRE_INVALID_INPUT);
    assert_int_equal(structured(&sdc, -1.0, 1.0, K), SDRE_INVALID_INPUT);
    /* q/r overflows: both finite, the ratio not representable */
    assert_int_equal(structured(&sdc, 1e300, 1e-300, K), SDRE_INVALID_INPUT);
    assert_untouched(K);
    /* the same through sdre_gain_sdc, and a method outside the enum */
    {
        sdre_gain_ws gws;
        sdre_gain_ws_init(&gws);
        assert_int_equal(sdre_gain_sdc(&sdc, 1e6, 1.0, SDRE_METHOD_STRUCTURED, NULL, K),
                         SDRE_INVALID_INPUT);
        assert_int_equal(sdre_gain_sdc(&sdc, 1e300, 1e-300, SDRE_METHOD_STRUCTURED, &gws, K),
                         SDRE_INVALID_INPUT);
        assert_int_equal(sdre_gain_sdc(&sdc, 1e6, 1.0, (sdre_gain_method)77, &gws, K),
                         SDRE_INVALID_INPUT);
        assert_untouched(K);
    }
}

static void test_unstabilizable_rules(void **state)
{
    sdre_sdc base, sdc;
    double K[SDRE_MODEL_N];
    (void)state;
    open_valve_sdc(&base);
    /* no flow (dead band): the position mode is unreachable */
    sdc = base;
    sdc.a35 = 0.0;
    assert_int_equal(structured(&sdc, 1e6, 1.0, K), SDRE_NOT_STABILIZABLE);
    /* nothing weighted: the position integrator is undetectable */
    sdc = base;
    assert_int_equal(structured(&sdc, 0.0, 1.0, K), SDRE_NOT_STABILIZABLE);
    /* no input gain: u reaches nothing */
    sdc = base;
    sdc.b4 = 0.0;
    assert_int_equal(structured(&sdc, 1e6, 1.0, K), SDRE_NOT_STABILIZABLE);
    /* no pressure force: the load pressure cannot move the piston */
    sdc = base;
    sdc.a13 = 0.0;
    assert_int_equal(structured(&sdc, 1e6, 1.0, K), SDRE_NOT_STABILIZABLE);
    assert_untouched(K);
}

static void test_overflowing_quintic_does_not_converge(void **state)
{
    sdre_sdc sdc;
    double K[SDRE_MODEL_N];
    (void)state;
    open_valve_sdc(&sdc);
    /* (a13 a31)^2 overflows: the quintic's coefficients are not finite */
    sdc.a13 = 1e160;
    sdc.a31 = -1e160;
    assert_int_equal(structured(&sdc, 1e6, 1.0, K), SDRE_NO_CONVERGENCE);
    assert_untouched(K);
}

static void test_underflowing_quintic_does_not_converge(void **state)
{
    sdre_sdc sdc;
    sdre_structured_ws ws;
    double K[SDRE_MODEL_N];
    (void)state;
    open_valve_sdc(&sdc);
    /* d = a13 a35 = 1e-200: d^2 underflows to 0, so the quintic's constant term is 0 and zero
     * is not a root of any stabilizable problem: not a solution */
    sdc.a13 = 1.0;
    sdc.a35 = 1e-200;
    sdre_structured_ws_init(&ws);
    ws.warm = true; /* a failed solve must leave a cold start behind */
    fill_sentinel(K);
    assert_int_equal(sdre_gain_structured(&sdc, 1e6, 1.0, &ws, K), SDRE_NO_CONVERGENCE);
    assert_false(ws.warm);
    assert_untouched(K);
}

static void test_warm_start_far_away_falls_back_to_cold(void **state)
{
    sdre_sdc sdc;
    sdre_structured_ws cold, warm;
    double K_cold[SDRE_MODEL_N], K_warm[SDRE_MODEL_N];
    size_t i;
    (void)state;
    open_valve_sdc(&sdc);
    sdre_structured_ws_init(&cold);
    assert_int_equal(sdre_gain_structured(&sdc, 1e6, 1.0, &cold, K_cold), SDRE_OK);
    /* Finite starting points twenty decades from the roots: Aberth closes in on them by a
     * constant factor a sweep, far more sweeps than the cap. The solve must still answer, with
     * the gain of a cold start. */
    sdre_structured_ws_init(&warm);
    warm.warm = true;
    for (i = 0; i < SDRE_MODEL_N; ++i) {
        warm.w_roots[i].re = 1e30 * (double)(i + 1u);
        warm.w_roots[i].im = 1e29 * (double)(i + 1u);
    }
    assert_int_equal(sdre_gain_structured(&sdc, 1e6, 1.0, &warm, K_warm), SDRE_OK);
    assert_true(warm.warm);
    assert_true(warm.sweeps > SDRE_STRUCTURED_MAX_SWEEPS); /* the warm attempt used its cap */
    for (i = 0; i < SDRE_MODEL_N; ++i) {
        assert_true(K_warm[i] == K_cold[i]);
    }
}

/* ---- the per-call sweep budget (the controller tick's cap) ------------------------------ */

/* The docs/design.md section 3 example, K as printed there (five digits). */
static void design_example_sdc(sdre_sdc *sdc)
{
    sdre_model_params p;
    const double x[SDRE_MODEL_N] = {0.1, 0.01, 1e6, 0.0, 2.0};
    sdre_model_params_default(&p);
    assert_int_equal(sdre_model_sdc(&p, x, sdc), SDRE_OK);
}

static void assert_design_gain(const double K[SDRE_MODEL_N])
{
    static const double want[SDRE_MODEL_N] = {-0.24375, 1000.0, 1.9307e-7, 4.4131e-3, 1.0516};
    size_t i;
    for (i = 0; i < SDRE_MODEL_N; ++i) {
        ASSERT_CLOSE(K[i], want[i], 1e-4, 0.0);
    }
}

static void test_budgeted_solve_resumes(void **state)
{
    sdre_sdc sdc;
    sdre_structured_ws ws, full;
    double K[SDRE_MODEL_N], K_full[SDRE_MODEL_N];
    unsigned calls = 0, total = 0;
    sdre_status st = SDRE_NO_CONVERGENCE;
    size_t i;
    (void)state;
    design_example_sdc(&sdc);
    sdre_structured_ws_init(&full);
    assert_int_equal(full.sweep_budget, 0u); /* the default: a complete solve */
    assert_int_equal(sdre_gain_structured(&sdc, 1e6, 1.0, &full, K_full), SDRE_OK);
    assert_design_gain(K_full);
    assert_true(full.sweeps > 2u); /* a cold start needs more than two sweeps */
    /* Two sweeps a call from a cold start: the first calls hold (K untouched), each resuming
     * from the iterates the one before left; then the same gain as the complete solve. */
    sdre_structured_ws_init(&ws);
    ws.sweep_budget = 2u;
    fill_sentinel(K);
    while (st == SDRE_NO_CONVERGENCE && calls < 10u) {
        st = sdre_gain_structured(&sdc, 1e6, 1.0, &ws, K);
        ++calls;
        assert_true(ws.sweeps <= 2u);
        total += ws.sweeps;
        if (st == SDRE_NO_CONVERGENCE) {
            assert_untouched(K);
            assert_false(ws.warm);
            assert_int_equal(ws.carries, calls);
        }
    }
    assert_int_equal(st, SDRE_OK);
    assert_true(calls >= 2u);
    assert_int_equal(ws.carries, 0u);
    assert_true(ws.warm);
    assert_int_equal(total, full.sweeps); /* resumed, not restarted: the same sweeps in all */
    for (i = 0; i < SDRE_MODEL_N; ++i) {
        ASSERT_CLOSE(K[i], K_full[i], 1e-13, 0.0);
    }
}

static void test_budgeted_solve_restarts_cold(void **state)
{
    sdre_sdc sdc;
    sdre_structured_ws ws;
    double K[SDRE_MODEL_N];
    unsigned calls;
    sdre_status st = SDRE_NO_CONVERGENCE;
    size_t i;
    (void)state;
    design_example_sdc(&sdc);
    /* A warm start twenty decades away closes in by a constant factor a sweep: one sweep a
     * call stays unfinished for SDRE_STRUCTURED_MAX_CARRIES calls, then the next call starts
     * over from the Newton polygon and the solve finishes within a cold start's sweeps. */
    sdre_structured_ws_init(&ws);
    ws.sweep_budget = 1u;
    ws.warm = true;
    for (i = 0; i < SDRE_MODEL_N; ++i) {
        ws.w_roots[i].re = 1e30 * (double)(i + 1u);
        ws.w_roots[i].im = 1e29 * (double)(i + 1u);
    }
    fill_sentinel(K);
    for (calls = 1; calls <= SDRE_STRUCTURED_MAX_CARRIES; ++calls) {
        assert_int_equal(sdre_gain_structured(&sdc, 1e6, 1.0, &ws, K), SDRE_NO_CONVERGENCE);
        assert_int_equal(ws.carries, calls);
    }
    assert_int_equal(sdre_gain_structured(&sdc, 1e6, 1.0, &ws, K), SDRE_NO_CONVERGENCE);
    assert_int_equal(ws.carries, 0u); /* given up: the next call starts cold */
    assert_false(ws.warm);
    assert_untouched(K);
    for (calls = 0; st == SDRE_NO_CONVERGENCE && calls < 10u; ++calls) {
        st = sdre_gain_structured(&sdc, 1e6, 1.0, &ws, K);
    }
    assert_int_equal(st, SDRE_OK);
    assert_true(calls <= 8u);
    assert_design_gain(K);
}

static void test_tiny_root_reaches_the_poles(void **state)
{
    sdre_sdc sdc;
    double K[SDRE_MODEL_N];
    sdre_structured_ws ws;
    (void)state;
    open_valve_sdc(&sdc);
    /* a35 = 1e-146, just off a dead-band edge: the quintic's smallest root is near 1e-294,
     * whose squared magnitude underflows (the poles take hypot there). The K_y check then
     * rejects the gain, which has lost its digits to the 1e147 spread of the poles. */
    sdc.a35 = 1e-146;
    sdre_structured_ws_init(&ws);
    fill_sentinel(K);
    assert_int_equal(sdre_gain_structured(&sdc, 1e6, 1.0, &ws, K), SDRE_NO_CONVERGENCE);
    assert_true(ws.sweeps > 0u && ws.sweeps < SDRE_STRUCTURED_MAX_SWEEPS); /* roots found */
    assert_false(ws.warm);
    assert_untouched(K);
}

/* ---- the generic route's input checks ------------------------------------------------ */

static void test_generic_invalid_input(void **state)
{
    /* The double integrator with Q = I, r = 1: K = [1, sqrt(3)] (the LQR closed form), then
     * each input the header rejects, K untouched. */
    static sdre_generic_ws ws;
    const double A[4] = {0.0, 1.0, 0.0, 0.0};
    const double B[2] = {0.0, 1.0};
    const double Q[4] = {1.0, 0.0, 0.0, 1.0};
    double a[4], b[2], q[4];
    double K[SDRE_MODEL_N];
    sdre_complex eig[4];
    size_t i;
    (void)state;
    assert_int_equal(sdre_gain_generic(2, A, B, Q, 1.0, &ws, K), SDRE_OK);
    ASSERT_CLOSE(K[0], 1.0, 1e-10, 0.0);
    ASSERT_CLOSE(K[1], sqrt(3.0), 1e-10, 0.0);
    fill_sentinel(K);
    assert_int_equal(sdre_gain_generic(2, NULL, B, Q, 1.0, &ws, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_gain_generic(2, A, NULL, Q, 1.0, &ws, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_gain_generic(2, A, B, NULL, 1.0, &ws, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_gain_generic(2, A, B, Q, 1.0, NULL, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_gain_generic(2, A, B, Q, 1.0, &ws, NULL), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_gain_generic(0, A, B, Q, 1.0, &ws, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_gain_generic(SDRE_MAX_N + 1u, A, B, Q, 1.0, &ws, K),
                     SDRE_INVALID_INPUT);
    assert_int_equal(sdre_gain_generic(2, A, B, Q, (double)NAN, &ws, K), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_gain_generic(2, A, B, Q, 0.0, &ws, K), SDRE_INVALID_INPUT);
    for (i = 0; i < 4; ++i) {
        memcpy(a, A, sizeof a);
        memcpy(q, Q, sizeof q);
        a[i] = (double)INFINITY;
        q[i] = (double)NAN;
        assert_int_equal(sdre_gain_generic(2, a, B, Q, 1.0, &ws, K), SDRE_INVALID_INPUT);
        assert_int_equal(sdre_gain_generic(2, A, B, q, 1.0, &ws, K), SDRE_INVALID_INPUT);
    }
    for (i = 0; i < 2; ++i) {
        memcpy(b, B, sizeof b);
        b[i] = (double)NAN;
        assert_int_equal(sdre_gain_generic(2, A, b, Q, 1.0, &ws, K), SDRE_INVALID_INPUT);
    }
    /* Q not symmetric, Q with a negative diagonal entry */
    memcpy(q, Q, sizeof q);
    q[1] = 0.5;
    assert_int_equal(sdre_gain_generic(2, A, B, q, 1.0, &ws, K), SDRE_INVALID_INPUT);
    memcpy(q, Q, sizeof q);
    q[3] = -1.0;
    assert_int_equal(sdre_gain_generic(2, A, B, q, 1.0, &ws, K), SDRE_INVALID_INPUT);
    assert_untouched(K);
    /* the eigenvalues alone: the same checks, and a NULL output; then H's closed form, the
     * roots of s^4 - s^2 + 1 = 0: s = +-(sqrt(3)/2 +- i/2) */
    assert_int_equal(sdre_hamiltonian_eigenvalues(2, A, B, Q, 1.0, &ws, NULL),
                     SDRE_INVALID_INPUT);
    assert_int_equal(sdre_hamiltonian_eigenvalues(2, A, B, Q, -1.0, &ws, eig),
                     SDRE_INVALID_INPUT);
    assert_int_equal(sdre_hamiltonian_eigenvalues(2, A, B, Q, 1.0, &ws, eig), SDRE_OK);
    for (i = 0; i < 4; ++i) {
        ASSERT_CLOSE(fabs(eig[i].re), 0.5 * sqrt(3.0), 1e-12, 0.0);
        ASSERT_CLOSE(fabs(eig[i].im), 0.5, 1e-12, 0.0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_null_workspaces_are_ignored),
        cmocka_unit_test(test_each_nonfinite_entry_is_invalid),
        cmocka_unit_test(test_weights_and_pointers),
        cmocka_unit_test(test_unstabilizable_rules),
        cmocka_unit_test(test_overflowing_quintic_does_not_converge),
        cmocka_unit_test(test_underflowing_quintic_does_not_converge),
        cmocka_unit_test(test_warm_start_far_away_falls_back_to_cold),
        cmocka_unit_test(test_budgeted_solve_resumes),
        cmocka_unit_test(test_budgeted_solve_restarts_cold),
        cmocka_unit_test(test_tiny_root_reaches_the_poles),
        cmocka_unit_test(test_generic_invalid_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
