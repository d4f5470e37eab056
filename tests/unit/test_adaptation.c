/* Flow- and valve-gain adaptation (sdre_adaptation.h): the least squares recover gains of a
 * synthetic valve that obeys the model's laws exactly, and every guard holds: start-up time,
 * freeze while saturated, the dead band, the bounds, disabled. */
#include "test_util.h"

#include "sdre_adaptation.h"

#define TICK_S 1e-3

/* The true dead-band edges of the synthetic valve, as factors of the model's. */
static double g_edge_factor = 1.0;

/* A state on the orifice law with flow gain k: ydot = k (ve - edge) sqrt(Ps - |PL|) / Ap. */
static void state_on_orifice(const sdre_model_params *p, double k, double ve, double PL,
                             double x[SDRE_MODEL_N])
{
    const double edge = g_edge_factor * (ve > 0.0 ? p->deadband_pos_V : p->deadband_neg_V);
    x[SDRE_X_VE] = ve;
    x[SDRE_X_VEDOT] = 0.0;
    x[SDRE_X_PL] = PL;
    x[SDRE_X_Y] = 0.0;
    x[SDRE_X_YDOT] = k * (ve - edge) * sqrt(p->supply_pressure_Pa - fabs(PL)) / p->piston_area_m2;
}

/* Runs n ticks of a spool swinging between +/-(edge + 0.5 .. 2.5 V) on the true gains. */
static void run(sdre_adaptation *a, const sdre_adaptation_config *cfg, const sdre_model_params *p,
                double kqp, double kqn, double ke, int n, bool saturated)
{
    int i;
    for (i = 0; i < n; ++i) {
        const double phase = 2.0 * 3.14159265358979 * (double)i * TICK_S;
        const double s = sin(phase);
        const double ve = s >= 0.0 ? p->deadband_pos_V + 0.5 + 2.0 * s
                                   : p->deadband_neg_V - 0.5 + 2.0 * s;
        double x[SDRE_MODEL_N];
        /* static valve: ve = ke u + ve0, so the command that holds this ve */
        const double u = (ve - p->spool_bias_V) / ke;
        state_on_orifice(p, s >= 0.0 ? kqp : kqn, ve, 1e6 * s, x);
        sdre_adaptation_update(a, cfg, p, x, u, saturated, TICK_S);
    }
}

static void test_recovers_gains(void **state)
{
    sdre_model_params p, out;
    sdre_adaptation_config cfg;
    sdre_adaptation a;
    (void)state;
    sdre_model_params_default(&p);
    sdre_adaptation_config_default(&cfg);
    assert_int_equal(sdre_adaptation_config_check(&cfg), SDRE_OK);
    sdre_adaptation_init(&a, &cfg, &p, 1e6 /* a filter far faster than the swing */, TICK_S);
    assert_true(a.flow_gain[0] == p.flow_gain_pos && a.valve_gain == p.valve_input_gain);
    run(&a, &cfg, &p, 0.75 * p.flow_gain_pos, 1.3 * p.flow_gain_neg, 0.8 * p.valve_input_gain,
        3000, false);
    /* exact laws: the least squares give the true gains to rounding (the valve's to the
     * one-tick lag of its command at a 1 Hz swing) */
    ASSERT_CLOSE(a.flow_gain[0], 0.75 * p.flow_gain_pos, 1e-9, 0.0);
    ASSERT_CLOSE(a.flow_gain[1], 1.3 * p.flow_gain_neg, 1e-9, 0.0);
    ASSERT_CLOSE(a.valve_gain, 0.8 * p.valve_input_gain, 2e-3, 0.0);
    sdre_adaptation_apply(&a, &p, &out);
    assert_true(out.flow_gain_pos == a.flow_gain[0] && out.flow_gain_neg == a.flow_gain[1]);
    assert_true(out.valve_input_gain == a.valve_gain && out.piston_area_m2 == p.piston_area_m2);
}

static void test_recovers_edges(void **state)
{
    sdre_model_params p;
    sdre_adaptation_config cfg;
    sdre_adaptation a;
    (void)state;
    sdre_model_params_default(&p);
    sdre_adaptation_config_default(&cfg);
    sdre_adaptation_init(&a, &cfg, &p, 1e6, TICK_S);
    g_edge_factor = 1.25;
    run(&a, &cfg, &p, 0.9 * p.flow_gain_pos, 1.1 * p.flow_gain_neg, p.valve_input_gain, 3000,
        false);
    g_edge_factor = 1.0;
    /* two parameters a side, exact data: both recovered */
    ASSERT_CLOSE(a.edge_V[0], 1.25 * p.deadband_pos_V, 1e-9, 0.0);
    ASSERT_CLOSE(a.edge_V[1], 1.25 * p.deadband_neg_V, 1e-9, 0.0);
    ASSERT_CLOSE(a.flow_gain[0], 0.9 * p.flow_gain_pos, 1e-9, 0.0);
    ASSERT_CLOSE(a.flow_gain[1], 1.1 * p.flow_gain_neg, 1e-9, 0.0);
}

static void test_guards(void **state)
{
    sdre_model_params p;
    sdre_adaptation_config cfg;
    sdre_adaptation a;
    double x[SDRE_MODEL_N];
    (void)state;
    sdre_model_params_default(&p);
    sdre_adaptation_config_default(&cfg);
    /* start-up: nothing moves during the first start_after_s */
    sdre_adaptation_init(&a, &cfg, &p, 1e6, TICK_S);
    run(&a, &cfg, &p, 0.5 * p.flow_gain_pos, 0.5 * p.flow_gain_neg, p.valve_input_gain,
        (int)(cfg.start_after_s / TICK_S) - 1, false);
    assert_true(a.flow_gain[0] == p.flow_gain_pos && a.updates[0] == 0u);
    /* saturated: frozen */
    sdre_adaptation_init(&a, &cfg, &p, 1e6, TICK_S);
    run(&a, &cfg, &p, 0.5 * p.flow_gain_pos, 0.5 * p.flow_gain_neg, p.valve_input_gain, 3000,
        true);
    assert_true(a.flow_gain[0] == p.flow_gain_pos && a.flow_gain[1] == p.flow_gain_neg);
    assert_true(a.valve_gain == p.valve_input_gain);
    /* inside the dead band (or within min_opening_V of its edge): no update */
    sdre_adaptation_init(&a, &cfg, &p, 1e6, TICK_S);
    a.valid_time_s = 10.0;
    state_on_orifice(&p, 0.5 * p.flow_gain_pos, p.deadband_pos_V + 0.5 * cfg.min_opening_V, 0.0, x);
    sdre_adaptation_update(&a, &cfg, &p, x, 1.0, false, TICK_S);
    assert_int_equal(a.updates[0], 0);
    /* bounds: a valve four times stronger is held at bound_ratio */
    sdre_adaptation_init(&a, &cfg, &p, 1e6, TICK_S);
    run(&a, &cfg, &p, 4.0 * p.flow_gain_pos, 0.2 * p.flow_gain_neg, p.valve_input_gain, 3000,
        false);
    ASSERT_CLOSE(a.flow_gain[0], cfg.bound_ratio * p.flow_gain_pos, 1e-15, 0.0);
    ASSERT_CLOSE(a.flow_gain[1], p.flow_gain_neg / cfg.bound_ratio, 1e-15, 0.0);
    /* disabled: nothing at all */
    cfg.enabled = false;
    sdre_adaptation_init(&a, &cfg, &p, 1e6, TICK_S);
    run(&a, &cfg, &p, 0.5 * p.flow_gain_pos, 0.5 * p.flow_gain_neg, p.valve_input_gain, 3000,
        false);
    assert_true(a.flow_gain[0] == p.flow_gain_pos && a.valid_time_s == 0.0);
    /* a non-finite state is skipped, the estimates stay finite */
    cfg.enabled = true;
    x[SDRE_X_YDOT] = (double)NAN;
    x[SDRE_X_VE] = 3.0;
    a.valid_time_s = 10.0;
    sdre_adaptation_update(&a, &cfg, &p, x, 1.0, false, TICK_S);
    assert_true(isfinite(a.flow_gain[0]) && a.updates[0] == 0u);
    /* configuration checks */
    sdre_adaptation_config_default(&cfg);
    cfg.bound_ratio = 1.0;
    assert_int_equal(sdre_adaptation_config_check(&cfg), SDRE_INVALID_INPUT);
    sdre_adaptation_config_default(&cfg);
    cfg.time_constant_s = (double)NAN;
    assert_int_equal(sdre_adaptation_config_check(&cfg), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_adaptation_config_check(NULL), SDRE_INVALID_INPUT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_recovers_gains),
        cmocka_unit_test(test_recovers_edges),
        cmocka_unit_test(test_guards),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
