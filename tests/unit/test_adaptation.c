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

/* An estimate takes over from the model's value along a ramp: its share grows by
 * tick / blend_in_s on every tick that updates it, so the value in use is
 * model + share (fit - model) and moves by at most (fit - model) tick / blend_in_s a tick,
 * where at once it stepped by the whole difference. With blend_in_s = 0 it is the fit at once. */
static void test_blend_in(void **state)
{
    sdre_model_params p;
    sdre_adaptation_config cfg;
    sdre_adaptation a, b;
    const double true_gain = 0.75 * 6.15e-7;
    const double true_ke = 0.8 * 0.49;
    uint32_t first = 0u, full = 0u;
    double largest[3] = {0.0, 0.0, 0.0}, previous[3];
    int i;
    (void)state;
    sdre_model_params_default(&p);
    sdre_adaptation_config_default(&cfg);
    assert_true(cfg.blend_in_s == 0.05);
    /* the swing of run(), one tick at a time, on a valve with other gains and edges, watching
     * the values in use: the positive side's flow gain and edge, and the valve gain */
    sdre_adaptation_init(&a, &cfg, &p, 1e6, TICK_S);
    g_edge_factor = 1.25;
    previous[0] = a.flow_gain[0];
    previous[1] = a.edge_V[0];
    previous[2] = a.valve_gain;
    for (i = 0; i < 3000; ++i) {
        const double phase = 2.0 * 3.14159265358979 * (double)i * TICK_S;
        const double sn = sin(phase);
        const double ve = sn >= 0.0 ? p.deadband_pos_V + 0.5 + 2.0 * sn
                                    : p.deadband_neg_V - 0.5 + 2.0 * sn;
        double x[SDRE_MODEL_N];
        int j;
        state_on_orifice(&p, sn >= 0.0 ? true_gain : p.flow_gain_neg, ve, 1e6 * sn, x);
        sdre_adaptation_update(&a, &cfg, &p, x, (ve - p.spool_bias_V) / true_ke, false, TICK_S);
        {
            const double in_use[3] = {a.flow_gain[0], a.edge_V[0], a.valve_gain};
            for (j = 0; j < 3; ++j) {
                largest[j] = fmax(largest[j], fabs(in_use[j] - previous[j]));
                previous[j] = in_use[j];
            }
        }
        if (first == 0u && a.share[0] > 0.0) {
            first = a.updates[0];
            /* the first step is one share step of the way */
            ASSERT_CLOSE(a.share[0], TICK_S / cfg.blend_in_s, 1e-12, 0.0);
        }
        if (full == 0u && a.share[0] == 1.0) {
            full = a.updates[0];
        }
    }
    g_edge_factor = 1.0;
    /* 50 update ticks from the first share to the whole estimate, and no step larger than about
     * one share step of the difference (the fits move little on exact data) */
    assert_true(first > 0u && full == first + 49u);
    assert_true(largest[0] <= 1.05 * (p.flow_gain_pos - true_gain) * TICK_S / cfg.blend_in_s);
    assert_true(largest[1] <= 1.05 * 0.25 * p.deadband_pos_V * TICK_S / cfg.blend_in_s);
    /* the valve gain's fit still settles while its share grows (0.011 a tick measured, of a
     * difference of 0.098 that it took in one step before) */
    assert_true(largest[2] <= 0.2 * (p.valve_input_gain - true_ke));
    ASSERT_CLOSE(a.flow_gain[0], true_gain, 1e-9, 0.0);
    ASSERT_CLOSE(a.edge_V[0], 1.25 * p.deadband_pos_V, 1e-9, 0.0);
    ASSERT_CLOSE(a.valve_gain, true_ke, 2e-3, 0.0);
    assert_true(a.valve_share == 1.0);
    /* at once: the same data, the whole fit on the first qualifying tick */
    cfg.blend_in_s = 0.0;
    sdre_adaptation_init(&b, &cfg, &p, 1e6, TICK_S);
    assert_true(b.share_step == 1.0);
    run(&b, &cfg, &p, true_gain, p.flow_gain_neg, p.valve_input_gain, 3000, false);
    assert_true(b.share[0] == 1.0);
    ASSERT_CLOSE(b.flow_gain[0], true_gain, 1e-9, 0.0);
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
        cmocka_unit_test(test_blend_in),
        cmocka_unit_test(test_guards),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
