/* Estimation stage against closed forms: priming, the P_L low-pass (alpha = 1 - e^{-2 pi f T}),
 * the state-variable filters' ramp response (exact for an input linear between samples), the
 * state order and the restart. */
#include "test_util.h"
#include "sdre_estimator.h"

#include <string.h>

#define PI 3.14159265358979323846
#define TICK 1e-3

static void init_default(sdre_estimator *est)
{
    /* the controller's defaults: 160 Hz position, 150 Hz spool, 100 Hz pressure, 1 kHz */
    sdre_estimator_init(est, 160.0, 150.0, 100.0, TICK);
}

static void test_priming(void **state)
{
    sdre_estimator est;
    double x[SDRE_MODEL_N];
    (void)state;
    init_default(&est);
    assert_false(est.primed);
    sdre_estimator_state(&est, x);
    assert_true(x[0] == 0.0 && x[1] == 0.0 && x[2] == 0.0 && x[3] == 0.0 && x[4] == 0.0);
    /* the first reading is taken as it is, at rest */
    sdre_estimator_update(&est, 0.0125, 4.5e6, 1.5e6, 2.25);
    assert_true(est.primed);
    sdre_estimator_state(&est, x);
    assert_true(x[SDRE_X_YDOT] == 0.0);
    assert_true(x[SDRE_X_Y] == 0.0125);
    assert_true(x[SDRE_X_PL] == 3e6); /* P_L = P_A - P_B */
    assert_true(x[SDRE_X_VEDOT] == 0.0);
    assert_true(x[SDRE_X_VE] == 2.25);
}

static void test_pressure_low_pass_step(void **state)
{
    /* A step of P_L from 0 to 1 MPa: after one tick the estimate is alpha * 1 MPa, after n
     * ticks (1 - (1 - alpha)^n) * 1 MPa, alpha = 1 - e^{-2 pi f T}. */
    const double f = 100.0;
    const double alpha = 1.0 - exp(-2.0 * PI * f * TICK);
    const double step = 1e6;
    sdre_estimator est;
    double x[SDRE_MODEL_N];
    int n;
    (void)state;
    init_default(&est);
    ASSERT_CLOSE(est.pressure_alpha, alpha, 1e-15, 0.0);
    sdre_estimator_update(&est, 0.0, 3e6, 3e6, 1.0); /* primes at P_L = 0 */
    sdre_estimator_update(&est, 0.0, 3.5e6, 2.5e6, 1.0);
    sdre_estimator_state(&est, x);
    ASSERT_CLOSE(x[SDRE_X_PL], alpha * step, 1e-14, 0.0);
    ASSERT_CLOSE(x[SDRE_X_PL], 0.466512 * step, 1e-6, 0.0); /* 1 - e^{-0.2 pi} */
    for (n = 2; n <= 10; ++n) {
        sdre_estimator_update(&est, 0.0, 3.5e6, 2.5e6, 1.0);
    }
    sdre_estimator_state(&est, x);
    ASSERT_CLOSE(x[SDRE_X_PL], (1.0 - pow(1.0 - alpha, 10.0)) * step, 1e-13, 0.0);
    /* the coefficient the demand's lag is computed from is the filter's own */
    ASSERT_CLOSE(sdre_estimator_pressure_alpha(f, TICK), est.pressure_alpha, 1e-15, 0.0);
    ASSERT_CLOSE(sdre_estimator_pressure_alpha(f, TICK), 0.466512, 1e-6, 0.0);
}

/* Continuous critically damped filter w^2 / (s + w)^2 primed at rest at u0, input
 * u(t) = u0 + s t: with e = x - (u - 2 s / w), e(0) = 2 s / w, e'(0) = -s, so
 *   x(t)  = u0 + s t - 2 s / w + (2 s / w + s t) e^{-w t}
 *   x'(t) = s - s (1 + w t) e^{-w t}.
 * The discretisation is exact for inputs linear between samples, so the samples match. */
static void ramp_response(double w, double u0, double s, double t, double *value, double *rate)
{
    const double decay = exp(-w * t);
    *value = u0 + s * t - 2.0 * s / w + (2.0 * s / w + s * t) * decay;
    *rate = s - s * (1.0 + w * t) * decay;
}

static void test_svf_ramp_closed_form(void **state)
{
    const double w_pos = 2.0 * PI * 160.0, w_spool = 2.0 * PI * 150.0;
    const double y0 = -0.01, y_slope = 0.05; /* m, m/s */
    const double v0 = 1.0, v_slope = -3.0;   /* V, V/s */
    sdre_estimator est;
    double x[SDRE_MODEL_N], value, rate;
    int k;
    (void)state;
    init_default(&est);
    for (k = 0; k <= 40; ++k) {
        const double t = TICK * k;
        sdre_estimator_update(&est, y0 + y_slope * t, 3e6, 3e6, v0 + v_slope * t);
        sdre_estimator_state(&est, x);
        ramp_response(w_pos, y0, y_slope, t, &value, &rate);
        ASSERT_CLOSE(x[SDRE_X_Y], value, 1e-12, 1e-2);
        ASSERT_CLOSE(x[SDRE_X_YDOT], rate, 1e-10, y_slope);
        ramp_response(w_spool, v0, v_slope, t, &value, &rate);
        ASSERT_CLOSE(x[SDRE_X_VE], value, 1e-12, 1.0);
        ASSERT_CLOSE(x[SDRE_X_VEDOT], rate, 1e-10, fabs(v_slope));
    }
    /* settled: the rate is the slope and the value lags by 2 / w */
    ASSERT_CLOSE(x[SDRE_X_YDOT], y_slope, 1e-6, 0.0);
    ASSERT_CLOSE(x[SDRE_X_Y], y0 + y_slope * (TICK * 40 - 2.0 / w_pos), 1e-6, 0.0);
}

static void test_restart_primes_again(void **state)
{
    sdre_estimator est;
    double x[SDRE_MODEL_N];
    int k;
    (void)state;
    init_default(&est);
    for (k = 0; k < 20; ++k) {
        sdre_estimator_update(&est, 0.001 * k, 3e6 + 1e4 * k, 3e6, 1.0 + 0.01 * k);
    }
    sdre_estimator_restart(&est);
    assert_false(est.primed);
    /* the filters keep their design; the next reading is taken as it is, at rest */
    sdre_estimator_update(&est, -0.05, 1e6, 2e6, -1.5);
    sdre_estimator_state(&est, x);
    assert_true(x[SDRE_X_Y] == -0.05 && x[SDRE_X_YDOT] == 0.0);
    assert_true(x[SDRE_X_PL] == -1e6);
    assert_true(x[SDRE_X_VE] == -1.5 && x[SDRE_X_VEDOT] == 0.0);
    ASSERT_CLOSE(est.pressure_alpha, 1.0 - exp(-2.0 * PI * 100.0 * TICK), 1e-15, 0.0);
}

static void test_null_arguments(void **state)
{
    sdre_estimator est;
    double x[SDRE_MODEL_N] = {7.0, 7.0, 7.0, 7.0, 7.0};
    (void)state;
    sdre_estimator_init(NULL, 160.0, 150.0, 100.0, TICK);
    sdre_estimator_update(NULL, 0.0, 0.0, 0.0, 0.0);
    sdre_estimator_restart(NULL);
    sdre_estimator_state(NULL, x);
    assert_true(x[0] == 7.0 && x[4] == 7.0);
    init_default(&est);
    sdre_estimator_state(&est, NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_priming),
        cmocka_unit_test(test_pressure_low_pass_step),
        cmocka_unit_test(test_svf_ramp_closed_form),
        cmocka_unit_test(test_restart_primes_again),
        cmocka_unit_test(test_null_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
