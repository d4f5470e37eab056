/* Reference stage: the demand x_d = [ydot_d, y_d, 0, 0, 0], u_ff = 0 of a setpoint, the hold of
 * a missing setpoint, the setpoint fault, and the sine generator. */
#include "test_util.h"
#include "sdre_demand.h"

static const double k_lags[SDRE_DEMAND_LAGS] = {0.002, 0.001, 0.002};

#include <string.h>

#define PI 3.14159265358979323846

static const double k_x[SDRE_MODEL_N] = {0.125, -0.0375, 2.5e6, -4.0, 1.75};

static void test_setpoint_demand(void **state)
{
    sdre_controller_config cfg;
    sdre_demand d;
    const sdre_setpoint sp = {0.03, -0.2, 0.0, 0.0, 0.0, 0.0};
    (void)state;
    sdre_controller_config_default(&cfg);
    memset(&d, 0x5a, sizeof d); /* every field must be written */
    assert_int_equal(sdre_demand_from_setpoint(&cfg, &cfg.model, k_lags, &sp, k_x, &d), 0u);
    assert_true(d.x_d[SDRE_X_YDOT] == -0.2);
    assert_true(d.x_d[SDRE_X_Y] == 0.03);
    assert_true(d.x_d[SDRE_X_PL] == 0.0 && d.x_d[SDRE_X_VEDOT] == 0.0 && d.x_d[SDRE_X_VE] == 0.0);
    /* the paper's law has no feed-forward: exactly +0, so that adding it changes no bit */
    assert_true(d.u_ff_V == 0.0 && !signbit(d.u_ff_V));
}

static void test_missing_setpoint_holds_position(void **state)
{
    sdre_controller_config cfg;
    sdre_demand d;
    (void)state;
    sdre_controller_config_default(&cfg);
    memset(&d, 0x5a, sizeof d);
    assert_int_equal(sdre_demand_from_setpoint(&cfg, &cfg.model, k_lags, NULL, k_x, &d), 0u);
    assert_true(d.x_d[SDRE_X_Y] == k_x[SDRE_X_Y]);
    assert_true(d.x_d[SDRE_X_YDOT] == 0.0 && d.x_d[SDRE_X_PL] == 0.0 &&
                d.x_d[SDRE_X_VEDOT] == 0.0 && d.x_d[SDRE_X_VE] == 0.0);
    assert_true(d.u_ff_V == 0.0);
}

static void test_setpoint_fault(void **state)
{
    sdre_controller_config cfg;
    sdre_demand d;
    sdre_setpoint sp;
    double x[SDRE_MODEL_N];
    (void)state;
    sdre_controller_config_default(&cfg);
    cfg.stroke_limit_m = 0.125;
    /* the stroke limit is closed: |y_d| = limit is accepted, beyond it is a fault */
    sp.position_m = 0.125;
    sp.velocity_m_s = 0.0;
    assert_int_equal(sdre_demand_from_setpoint(&cfg, &cfg.model, k_lags, &sp, k_x, &d), 0u);
    sp.position_m = -0.125;
    assert_int_equal(sdre_demand_from_setpoint(&cfg, &cfg.model, k_lags, &sp, k_x, &d), 0u);
    sp.position_m = nextafter(0.125, 1.0);
    assert_int_equal(sdre_demand_from_setpoint(&cfg, &cfg.model, k_lags, &sp, k_x, &d), SDRE_FAULT_SETPOINT);
    assert_true(d.x_d[SDRE_X_Y] == sp.position_m); /* filled anyway, for the report */
    sp.position_m = -0.2;
    assert_int_equal(sdre_demand_from_setpoint(&cfg, &cfg.model, k_lags, &sp, k_x, &d), SDRE_FAULT_SETPOINT);
    sp.position_m = (double)NAN;
    assert_int_equal(sdre_demand_from_setpoint(&cfg, &cfg.model, k_lags, &sp, k_x, &d), SDRE_FAULT_SETPOINT);
    sp.position_m = 0.0;
    sp.velocity_m_s = (double)INFINITY;
    assert_int_equal(sdre_demand_from_setpoint(&cfg, &cfg.model, k_lags, &sp, k_x, &d), SDRE_FAULT_SETPOINT);
    sp.velocity_m_s = (double)NAN;
    assert_int_equal(sdre_demand_from_setpoint(&cfg, &cfg.model, k_lags, &sp, k_x, &d), SDRE_FAULT_SETPOINT);
    /* holding a position beyond the stroke limit is no valid demand either */
    memcpy(x, k_x, sizeof x);
    x[SDRE_X_Y] = 0.15;
    assert_int_equal(sdre_demand_from_setpoint(&cfg, &cfg.model, k_lags, NULL, x, &d), SDRE_FAULT_SETPOINT);
}

static void test_sine_generator(void **state)
{
    const sdre_sine gen = {0.04, 1.0, 0.0};
    const sdre_sine shifted = {0.02, 2.5, -0.01};
    sdre_setpoint sp;
    (void)state;
    sdre_sine_setpoint(&gen, 0.25, &sp);
    ASSERT_CLOSE(sp.position_m, 0.04, 1e-15, 0.0);
    ASSERT_CLOSE(sp.velocity_m_s, 0.0, 1.0, 1e-15);
    sdre_sine_setpoint(&gen, 0.0, &sp);
    ASSERT_CLOSE(sp.velocity_m_s, 0.04 * 2.0 * PI, 1e-15, 0.0);
    /* offset + A sin(2 pi f t), velocity A 2 pi f cos(2 pi f t) */
    sdre_sine_setpoint(&shifted, 0.3, &sp);
    ASSERT_CLOSE(sp.position_m, -0.01 + 0.02 * sin(2.0 * PI * 2.5 * 0.3), 1e-14, 0.01);
    ASSERT_CLOSE(sp.velocity_m_s, 0.02 * 2.0 * PI * 2.5 * cos(2.0 * PI * 2.5 * 0.3), 1e-14, 0.1);
    sdre_sine_setpoint(NULL, 0.0, &sp); /* ignored */
    sdre_sine_setpoint(&gen, 0.0, NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_setpoint_demand),
        cmocka_unit_test(test_missing_setpoint_holds_position),
        cmocka_unit_test(test_setpoint_fault),
        cmocka_unit_test(test_sine_generator),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
