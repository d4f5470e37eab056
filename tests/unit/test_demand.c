/* Reference stage: the demand x_d = [ydot_d, y_d, 0, 0, 0], u_ff = 0 of a setpoint, the hold of
 * a missing setpoint, the setpoint fault, and the sine generator. */
#include "test_util.h"
#include "sdre_demand.h"
#include "sdre_inverse.h"

/* One tick of the demand from a history at rest (a controller's first tick). */
static uint32_t demand_once(const sdre_controller_config *cfg, const sdre_setpoint *sp,
                            const double x[SDRE_MODEL_N], sdre_demand *d)
{
    sdre_demand_memory m;
    sdre_demand_init(cfg, &m);
    return sdre_demand_from_setpoint(cfg, &cfg->model, &m, sp, NULL, x, d);
}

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
    assert_int_equal(demand_once(&cfg, &sp, k_x, &d), 0u);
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
    assert_int_equal(demand_once(&cfg, NULL, k_x, &d), 0u);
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
    assert_int_equal(demand_once(&cfg, &sp, k_x, &d), 0u);
    sp.position_m = -0.125;
    assert_int_equal(demand_once(&cfg, &sp, k_x, &d), 0u);
    sp.position_m = nextafter(0.125, 1.0);
    assert_int_equal(demand_once(&cfg, &sp, k_x, &d), SDRE_FAULT_SETPOINT);
    assert_true(d.x_d[SDRE_X_Y] == sp.position_m); /* filled anyway, for the report */
    sp.position_m = -0.2;
    assert_int_equal(demand_once(&cfg, &sp, k_x, &d), SDRE_FAULT_SETPOINT);
    sp.position_m = (double)NAN;
    assert_int_equal(demand_once(&cfg, &sp, k_x, &d), SDRE_FAULT_SETPOINT);
    sp.position_m = 0.0;
    sp.velocity_m_s = (double)INFINITY;
    assert_int_equal(demand_once(&cfg, &sp, k_x, &d), SDRE_FAULT_SETPOINT);
    sp.velocity_m_s = (double)NAN;
    assert_int_equal(demand_once(&cfg, &sp, k_x, &d), SDRE_FAULT_SETPOINT);
    /* holding a position beyond the stroke limit is no valid demand either */
    memcpy(x, k_x, sizeof x);
    x[SDRE_X_Y] = 0.15;
    assert_int_equal(demand_once(&cfg, NULL, x, &d), SDRE_FAULT_SETPOINT);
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

/* The sine A sin(w t) and its five derivatives at t: the reference the demand is compared with,
 * at each estimate's own time. */
static void sine_reference(double a, double w, double t, sdre_flat_reference *ref)
{
    int k;
    double scale = a;
    for (k = 0; k <= SDRE_FLAT_ORDER; ++k) {
        ref->y[k] = scale * sin(w * t + 0.5 * PI * (double)k);
        scale *= w;
    }
}

static void test_tracking_demand_lags(void **state)
{
    /* Tracking mode along a 40 mm 1 Hz sine stepped at 1 kHz: u_ff is the inverse half a tick
     * ahead, y_d and ydot_d the sine at the position filter's lag, P_L_d at the pressure's,
     * ve_d and vedot_d at the spool's (the inverse evaluated directly at those times, with its
     * checks: sdre_inverse_compute()). The history reaches the lags after 4 ticks; before that
     * the first tick's entry stands in for the ticks before it. The lags: 2 / w for the filters, (1 - alpha) / alpha ticks for the
     * pressure recursion (closed forms, here rather than from the code). */
    const double a = 0.04, w = 2.0 * PI, tick = 1e-3;
    sdre_controller_config cfg;
    sdre_demand_memory m;
    sdre_demand d;
    sdre_setpoint sp;
    const sdre_sine gen = {0.04, 1.0, 0.0};
    double lag_y, lag_p, lag_v, worst_ve = 0.0, worst_vedot = 0.0, worst_pl = 0.0;
    int n;
    (void)state;
    sdre_controller_config_default(&cfg);
    cfg.mode = SDRE_MODE_TRACKING;
    assert_true(sdre_demand_history_fits(&cfg));
    sdre_demand_init(&cfg, &m);
    lag_y = 2.0 / (w * cfg.position_filter_hz);
    lag_v = 2.0 / (w * cfg.spool_filter_hz);
    {
        const double alpha = 1.0 - exp(-w * cfg.pressure_filter_hz * tick);
        lag_p = (1.0 - alpha) / alpha * tick;
    }
    ASSERT_CLOSE(m.lag_s[SDRE_DEMAND_LAG_POSITION], lag_y, 1e-15, 0.0);
    ASSERT_CLOSE(m.lag_s[SDRE_DEMAND_LAG_SPOOL], lag_v, 1e-15, 0.0);
    ASSERT_CLOSE(m.lag_s[SDRE_DEMAND_LAG_PRESSURE], lag_p, 1e-12, 0.0);
    for (n = 0; n < 400; ++n) {
        const double t = 0.1 + n * tick;
        sdre_flat_reference ref;
        sdre_inverse_output inv;
        sdre_sine_setpoint(&gen, t, &sp);
        assert_int_equal(sdre_demand_from_setpoint(&cfg, &cfg.model, &m, &sp, NULL, k_x, &d), 0u);
        if (n < 4) {
            continue; /* the lags reach back to the first tick's entry, which filled the rest */
        }
        sine_reference(a, w, t + cfg.feedforward_lead_s, &ref);
        assert_int_not_equal(sdre_inverse_compute(&cfg.model, &cfg.inverse, &ref, &inv),
                             SDRE_INVERSE_INVALID_INPUT);
        /* the series at the lead truncates y^(5) by y^(6) lead: 3e-3 of it */
        ASSERT_CLOSE(d.u_ff_V, inv.command_V, 1e-7, 1.0);
        sine_reference(a, w, t - lag_y, &ref);
        ASSERT_CLOSE(d.x_d[SDRE_X_Y], ref.y[0], 1e-12, 1e-3);
        ASSERT_CLOSE(d.x_d[SDRE_X_YDOT], ref.y[1], 1e-10, 1e-2); /* y^(6) lag^5/5!: 3e-12 */
        sine_reference(a, w, t - lag_p, &ref);
        (void)sdre_inverse_compute(&cfg.model, &cfg.inverse, &ref, &inv);
        worst_pl = fmax(worst_pl, fabs(d.x_d[SDRE_X_PL] - inv.state[SDRE_X_PL]));
        sine_reference(a, w, t - lag_v, &ref);
        (void)sdre_inverse_compute(&cfg.model, &cfg.inverse, &ref, &inv);
        worst_ve = fmax(worst_ve, fabs(d.x_d[SDRE_X_VE] - inv.state[SDRE_X_VE]));
        worst_vedot = fmax(worst_vedot, fabs(d.x_d[SDRE_X_VEDOT] - inv.state[SDRE_X_VEDOT]));
    }
    /* 400 ticks through the turn at 0.25 s, the dead-band crossing included; the cubic
     * Hermite interpolation's error is tick^4/384 times the fourth derivative. The worst is in
     * the crossing (vedot up to 122 V/s, the blend's width moving with the flow's rate):
     * measured 0.21 Pa, 1.0e-4 V and 0.37 V/s. A lag off by one tick would be about
     * vedot x 1 ms = 0.12 V in ve. */
    printf("# worst interpolation error: P_L %.3g Pa, ve %.3g V, vedot %.3g V/s\n", worst_pl,
           worst_ve, worst_vedot);
    assert_true(worst_pl < 1.0);
    assert_true(worst_ve < 2e-4);
    assert_true(worst_vedot < 1.0);
    /* a setpoint the inverse refuses: the hold, and the history starts afresh: the next tick's
     * entry fills it (at rate 0), so every entry of x_d is that tick's inverse at the lead */
    sp.crackle_m_s5 = (double)NAN;
    assert_int_equal(sdre_demand_from_setpoint(&cfg, &cfg.model, &m, &sp, NULL, k_x, &d),
                     SDRE_FAULT_SETPOINT);
    assert_true(d.x_d[SDRE_X_Y] == sp.position_m && d.u_ff_V == 0.0 && d.x_d[SDRE_X_VE] == 0.0);
    assert_false(m.primed);
    sdre_sine_setpoint(&gen, 0.6, &sp);
    assert_int_equal(sdre_demand_from_setpoint(&cfg, &cfg.model, &m, &sp, NULL, k_x, &d), 0u);
    {
        sdre_flat_reference ref;
        sdre_inverse_output inv;
        uint32_t k;
        sine_reference(a, w, 0.6 + cfg.feedforward_lead_s, &ref);
        (void)sdre_inverse_compute(&cfg.model, &cfg.inverse, &ref, &inv);
        ASSERT_CLOSE(d.x_d[SDRE_X_VE], inv.state[SDRE_X_VE], 1e-8, 1e-3);
        ASSERT_CLOSE(d.x_d[SDRE_X_PL], inv.state[SDRE_X_PL], 1e-8, 1e3);
        for (k = 0; k < SDRE_DEMAND_HISTORY; ++k) {
            assert_true(m.spool_V[k] == m.spool_V[m.newest]);
            assert_true(k == m.newest || m.spool_rate_V_s[k] == 0.0);
        }
    }
}

static void test_history_fits(void **state)
{
    /* the lead plus the slowest of the spool's and the pressure's lags below 15 ticks */
    sdre_controller_config cfg;
    sdre_controller c;
    (void)state;
    sdre_controller_config_default(&cfg);
    cfg.mode = SDRE_MODE_TRACKING;
    assert_int_equal(SDRE_DEMAND_HISTORY, 16u);
    cfg.spool_filter_hz = 2.0 / (2.0 * PI * (14.4e-3)); /* 14.9 ticks back */
    assert_true(sdre_demand_history_fits(&cfg));
    cfg.spool_filter_hz = 2.0 / (2.0 * PI * (14.6e-3)); /* 15.1 ticks back */
    assert_false(sdre_demand_history_fits(&cfg));
    assert_int_equal(sdre_controller_init(&c, &cfg), SDRE_INVALID_INPUT);
    cfg.mode = SDRE_MODE_PAPER; /* the paper's law has no history */
    assert_int_equal(sdre_controller_init(&c, &cfg), SDRE_OK);
    sdre_controller_config_default(&cfg);
    cfg.mode = SDRE_MODE_TRACKING;
    cfg.pressure_filter_hz = 9.0; /* (1 - alpha)/alpha = 17.2 ticks */
    assert_false(sdre_demand_history_fits(&cfg));
    cfg.pressure_filter_hz = 12.0; /* 12.8 ticks, 13.3 with the lead */
    assert_true(sdre_demand_history_fits(&cfg));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_setpoint_demand),
        cmocka_unit_test(test_missing_setpoint_holds_position),
        cmocka_unit_test(test_setpoint_fault),
        cmocka_unit_test(test_sine_generator),
        cmocka_unit_test(test_tracking_demand_lags),
        cmocka_unit_test(test_history_fits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
