/* The tick stages' guards, one condition at a time: sensor calibrations with each field out of
 * range, readings that overflow, the adaptation's configuration ranges and the ticks it must
 * skip, tracking demands that the model inverse cannot represent and one without a setpoint,
 * the inverse's configuration fields and its rest output when the centring command overflows,
 * the law at a non-finite state, and the status names outside the enum. Each expectation is the contract in the stage's header
 * or a closed form worked out here. */
#include "test_util.h"
#include "sdre.h"
#include "sdre_acquisition.h"
#include "sdre_demand.h"
#include "sdre_law.h"

#include <float.h>
#include <string.h>

/* ---- acquisition ----------------------------------------------------------------------- */

static const sdre_sensor_cal k_cal = {0.01, 0.0, -10.0, 10.0, -0.1, 0.1};

static void test_calibration_fields(void **state)
{
    double *fields[6];
    sdre_sensor_cal cal;
    size_t f;
    (void)state;
    fields[0] = &cal.scale_SI_per_V;
    fields[1] = &cal.offset_SI;
    fields[2] = &cal.adc_min_V;
    fields[3] = &cal.adc_max_V;
    fields[4] = &cal.min_SI;
    fields[5] = &cal.max_SI;
    cal = k_cal;
    assert_true(sdre_sensor_cal_valid(&cal));
    for (f = 0; f < 6; ++f) {
        cal = k_cal;
        *fields[f] = (double)NAN;
        assert_false(sdre_sensor_cal_valid(&cal));
        cal = k_cal;
        *fields[f] = (double)INFINITY;
        assert_false(sdre_sensor_cal_valid(&cal));
    }
    cal = k_cal;
    cal.scale_SI_per_V = 0.0; /* every reading would be the offset */
    assert_false(sdre_sensor_cal_valid(&cal));
    cal = k_cal;
    cal.adc_min_V = cal.adc_max_V; /* empty reading window */
    assert_false(sdre_sensor_cal_valid(&cal));
    cal = k_cal;
    cal.min_SI = cal.max_SI; /* empty sensor range */
    assert_false(sdre_sensor_cal_valid(&cal));
    cal = k_cal;
    cal.scale_SI_per_V = -0.01; /* an inverted sensor is fine */
    assert_true(sdre_sensor_cal_valid(&cal));
}

static void test_calibration_overflow(void **state)
{
    sdre_sensor_cal cal = k_cal;
    double si = 42.0;
    (void)state;
    /* offset + scale * volts overflows to +inf inside the ADC window: not a reading */
    cal.scale_SI_per_V = DBL_MAX;
    cal.max_SI = DBL_MAX;
    assert_false(sdre_sensor_calibrate(&cal, 5.0, &si));
    assert_true(si == 42.0);
    /* in range: 0.01 * 5 */
    assert_true(sdre_sensor_calibrate(&k_cal, 5.0, &si));
    ASSERT_CLOSE(si, 0.05, 1e-15, 1e-300);
    assert_false(sdre_sensor_calibrate(&k_cal, 10.5, &si));
    assert_false(sdre_sensor_calibrate(&k_cal, (double)NAN, &si));
}

/* ---- adaptation ------------------------------------------------------------------------ */

static void test_adaptation_config_ranges(void **state)
{
    sdre_adaptation_config cfg;
    double *positive[4];
    size_t f;
    (void)state;
    positive[0] = &cfg.time_constant_s;
    positive[1] = &cfg.min_opening_V;
    positive[2] = &cfg.min_weight;
    positive[3] = &cfg.min_command_V;
    sdre_adaptation_config_default(&cfg);
    assert_int_equal(sdre_adaptation_config_check(&cfg), SDRE_OK);
    assert_int_equal(sdre_adaptation_config_check(NULL), SDRE_INVALID_INPUT);
    for (f = 0; f < 4; ++f) {
        sdre_adaptation_config_default(&cfg);
        *positive[f] = 0.0;
        assert_int_equal(sdre_adaptation_config_check(&cfg), SDRE_INVALID_INPUT);
        sdre_adaptation_config_default(&cfg);
        *positive[f] = (double)NAN;
        assert_int_equal(sdre_adaptation_config_check(&cfg), SDRE_INVALID_INPUT);
        sdre_adaptation_config_default(&cfg);
        *positive[f] = (double)INFINITY;
        assert_int_equal(sdre_adaptation_config_check(&cfg), SDRE_INVALID_INPUT);
    }
    sdre_adaptation_config_default(&cfg);
    cfg.start_after_s = 0.0; /* >= 0 */
    assert_int_equal(sdre_adaptation_config_check(&cfg), SDRE_OK);
    cfg.start_after_s = -1e-3;
    assert_int_equal(sdre_adaptation_config_check(&cfg), SDRE_INVALID_INPUT);
    cfg.start_after_s = (double)NAN;
    assert_int_equal(sdre_adaptation_config_check(&cfg), SDRE_INVALID_INPUT);
    sdre_adaptation_config_default(&cfg);
    cfg.blend_in_s = 0.0; /* >= 0: at once */
    assert_int_equal(sdre_adaptation_config_check(&cfg), SDRE_OK);
    cfg.blend_in_s = -1e-3;
    assert_int_equal(sdre_adaptation_config_check(&cfg), SDRE_INVALID_INPUT);
    cfg.blend_in_s = (double)NAN;
    assert_int_equal(sdre_adaptation_config_check(&cfg), SDRE_INVALID_INPUT);
    cfg.blend_in_s = (double)INFINITY;
    assert_int_equal(sdre_adaptation_config_check(&cfg), SDRE_INVALID_INPUT);
    sdre_adaptation_config_default(&cfg);
    cfg.bound_ratio = 1.0; /* r > 1 */
    assert_int_equal(sdre_adaptation_config_check(&cfg), SDRE_INVALID_INPUT);
    cfg.bound_ratio = (double)INFINITY;
    assert_int_equal(sdre_adaptation_config_check(&cfg), SDRE_INVALID_INPUT);
    cfg.bound_ratio = (double)NAN;
    assert_int_equal(sdre_adaptation_config_check(&cfg), SDRE_INVALID_INPUT);
}

#define TICK_S 1e-3
#define TICKS 4000

/* Ticks with the spool at ve(t) = 1.5 + 0.7 sin(2 pi t) V (clear of the upper edge), P_L = 0 and
 * the load flow of the orifice law Q_L = k (ve - edge) sqrt(P_s) with the given k and edge. */
static void run_positive_side(sdre_adaptation *a, const sdre_adaptation_config *cfg,
                              const sdre_model_params *m, double k, double edge_V)
{
    int i;
    for (i = 0; i < TICKS; ++i) {
        const double t = (double)i * TICK_S;
        const double ve = 1.5 + 0.7 * sin(6.283185307179586 * t);
        const double flow = k * (ve - edge_V) * sqrt(m->supply_pressure_Pa);
        double x[SDRE_MODEL_N] = {0.0, 0.0, 0.0, 0.0, 0.0};
        x[SDRE_X_YDOT] = flow / m->piston_area_m2;
        x[SDRE_X_VE] = ve;
        sdre_adaptation_update(a, cfg, m, x, 2.0, false, TICK_S);
    }
}

static void test_adaptation_recovers_then_rejects_wrong_sign(void **state)
{
    sdre_adaptation_config cfg;
    sdre_model_params m;
    sdre_adaptation a;
    const double k_true_factor = 1.3, edge_true_factor = 1.2;
    (void)state;
    sdre_adaptation_config_default(&cfg);
    sdre_model_params_default(&m);
    /* the flow of the orifice law with k and edge off the model's: both recovered (noise-free
     * data satisfy the regression exactly) */
    sdre_adaptation_init(&a, &cfg, &m, 30.0, TICK_S);
    run_positive_side(&a, &cfg, &m, k_true_factor * m.flow_gain_pos,
                      edge_true_factor * m.deadband_pos_V);
    assert_true(a.updates[0] > 0u && a.updates[1] == 0u);
    ASSERT_CLOSE(a.flow_gain[0], k_true_factor * m.flow_gain_pos, 1e-6, 1e-300);
    ASSERT_CLOSE(a.edge_V[0], edge_true_factor * m.deadband_pos_V, 1e-6, 1e-300);
    /* the same motion with the flow reversed fits k < 0: never used, the model's values stay */
    sdre_adaptation_init(&a, &cfg, &m, 30.0, TICK_S);
    run_positive_side(&a, &cfg, &m, -m.flow_gain_pos, m.deadband_pos_V);
    assert_true(a.updates[0] > 0u);
    assert_true(a.flow_gain[0] == m.flow_gain_pos);
    assert_true(a.edge_V[0] == m.deadband_pos_V);
}

static void test_adaptation_skips(void **state)
{
    sdre_adaptation_config cfg;
    sdre_model_params m;
    sdre_adaptation a, before;
    double x[SDRE_MODEL_N] = {0.0, 0.0, 0.0, 0.0, 1.0};
    int i;
    (void)state;
    sdre_adaptation_config_default(&cfg);
    cfg.start_after_s = 0.0;
    sdre_model_params_default(&m);
    sdre_adaptation_init(&a, &cfg, &m, 30.0, TICK_S);
    /* a non-finite command: the tick is not counted at all */
    before = a;
    sdre_adaptation_update(&a, &cfg, &m, x, (double)NAN, false, TICK_S);
    assert_memory_equal(&a, &before, sizeof a);
    /* |P_L| = P_s: no head across the orifice, nothing to fit */
    x[SDRE_X_PL] = -m.supply_pressure_Pa;
    for (i = 0; i < 10; ++i) {
        sdre_adaptation_update(&a, &cfg, &m, x, 2.0, false, TICK_S);
    }
    assert_true(a.updates[0] == 0u && a.updates[1] == 0u && a.valve_updates == 0u);
    ASSERT_CLOSE(a.valid_time_s, 10.0 * TICK_S, 1e-12, 1e-300);
    /* spool in the band [v_en - opening, v_ep + opening]: skipped */
    x[SDRE_X_PL] = 0.0;
    x[SDRE_X_VE] = 0.5 * (m.deadband_pos_V + cfg.min_opening_V);
    sdre_adaptation_update(&a, &cfg, &m, x, 2.0, false, TICK_S);
    assert_true(a.updates[0] == 0u && a.updates[1] == 0u);
    /* the valve's regressor overflows (2 zeta / w vedot): the valve fit skips the tick, the
     * flow fit (finite) takes it */
    m.valve_damping = 1e3;
    m.valve_natural_freq_rad_s = 1.0;
    x[SDRE_X_VE] = 1.0;
    x[SDRE_X_VEDOT] = DBL_MAX;
    sdre_adaptation_update(&a, &cfg, &m, x, 2.0, false, TICK_S);
    assert_true(a.valve_updates == 0u && a.updates[0] == 1u);
    /* the flow regressor ve sqrt(P_s) overflows: the flow fit skips it */
    sdre_model_params_default(&m);
    x[SDRE_X_VEDOT] = 0.0;
    x[SDRE_X_VE] = DBL_MAX;
    sdre_adaptation_update(&a, &cfg, &m, x, 2.0, false, TICK_S);
    assert_true(a.updates[0] == 1u);
}

/* ---- demand ---------------------------------------------------------------------------- */

/* One tick of the demand from a history at rest (a controller's first tick). */
static uint32_t demand_once(const sdre_controller_config *cfg, const sdre_setpoint *sp,
                            const double x[SDRE_MODEL_N], sdre_demand *d)
{
    sdre_demand_memory m;
    sdre_demand_init(cfg, &m);
    return sdre_demand_from_setpoint(cfg, &cfg->model, &m, sp, NULL, x, d);
}
static const double k_x[SDRE_MODEL_N] = {0.0, 0.01, 0.0, 0.0, 0.0};

static void assert_hold(const sdre_demand *d, double position_m)
{
    assert_true(d->x_d[SDRE_X_Y] == position_m);
    assert_true(d->x_d[SDRE_X_YDOT] == 0.0 && d->x_d[SDRE_X_PL] == 0.0 &&
                d->x_d[SDRE_X_VEDOT] == 0.0 && d->x_d[SDRE_X_VE] == 0.0);
    assert_true(d->u_ff_V == 0.0);
}

static void test_tracking_demand_not_representable(void **state)
{
    sdre_controller_config cfg;
    sdre_demand d;
    sdre_setpoint sp = {0.02, 0.0, 0.0, 0.0, 0.0, 0.0};
    (void)state;
    sdre_controller_config_default(&cfg);
    cfg.mode = SDRE_MODE_TRACKING;
    assert_true(cfg.feedforward_lead_s > 0.0);
    /* a sane reference: no fault */
    assert_int_equal(demand_once(&cfg, &sp, k_x, &d), 0u);
    /* each higher derivative non-finite */
    sp.acceleration_m_s2 = (double)NAN;
    assert_int_equal(demand_once(&cfg, &sp, k_x, &d),
                     SDRE_FAULT_SETPOINT);
    sp.acceleration_m_s2 = 0.0;
    sp.jerk_m_s3 = (double)INFINITY;
    assert_int_equal(demand_once(&cfg, &sp, k_x, &d),
                     SDRE_FAULT_SETPOINT);
    sp.jerk_m_s3 = 0.0;
    sp.snap_m_s4 = (double)NAN;
    assert_int_equal(demand_once(&cfg, &sp, k_x, &d),
                     SDRE_FAULT_SETPOINT);
    sp.snap_m_s4 = 0.0;
    sp.crackle_m_s5 = -(double)INFINITY;
    assert_int_equal(demand_once(&cfg, &sp, k_x, &d),
                     SDRE_FAULT_SETPOINT);
    /* finite, but shifted half a tick ahead y'''' = snap + crackle dt overflows */
    sp.snap_m_s4 = DBL_MAX;
    sp.crackle_m_s5 = DBL_MAX;
    memset(&d, 0x5a, sizeof d);
    assert_int_equal(demand_once(&cfg, &sp, k_x, &d),
                     SDRE_FAULT_SETPOINT);
    assert_hold(&d, sp.position_m);
    /* finite ahead (snap + crackle dt), but the series at the position filter's lag behind
     * leaves the stroke (snap lag^4/24 of -DBL_MAX): the demand's own check */
    sp.snap_m_s4 = -DBL_MAX;
    sp.crackle_m_s5 = DBL_MAX;
    memset(&d, 0x5a, sizeof d);
    assert_int_equal(demand_once(&cfg, &sp, k_x, &d),
                     SDRE_FAULT_SETPOINT);
    assert_hold(&d, sp.position_m);
}

static void test_tracking_demand_without_setpoint(void **state)
{
    /* No setpoint in the tracking mode: hold the estimated 10 mm at rest. The model at rest
     * needs no load pressure (tanh(0) = 0), no flow, so the centred spool (ve = 0, the blend's
     * middle) and the command that centres it, k_e u + v_e0 = 0. */
    sdre_controller_config cfg;
    sdre_demand d;
    (void)state;
    sdre_controller_config_default(&cfg);
    cfg.mode = SDRE_MODE_TRACKING;
    memset(&d, 0x5a, sizeof d);
    assert_int_equal(demand_once(&cfg, NULL, k_x, &d), 0u);
    assert_true(d.x_d[SDRE_X_Y] == k_x[SDRE_X_Y]);
    assert_true(d.x_d[SDRE_X_YDOT] == 0.0 && d.x_d[SDRE_X_VEDOT] == 0.0);
    ASSERT_CLOSE(d.x_d[SDRE_X_PL], 0.0, 0.0, 1e-9);
    ASSERT_CLOSE(d.x_d[SDRE_X_VE], 0.0, 0.0, 1e-12);
    ASSERT_CLOSE(d.u_ff_V, -cfg.model.spool_bias_V / cfg.model.valve_input_gain, 1e-12, 0.0);
}

/* ---- model inverse --------------------------------------------------------------------- */

static void test_inverse_config_fields(void **state)
{
    /* sdre_inverse.h: each field finite and > 0, the two fractions in (0, 1). */
    sdre_inverse_config c;
    double *positive[6];
    double *fraction[2];
    size_t f;
    (void)state;
    positive[0] = &c.friction_smoothing_speed_m_s;
    positive[1] = &c.deadband_blend_flow_m3_s;
    positive[2] = &c.deadband_crossing_time_s;
    positive[3] = &c.deadband_valve_time_constants;
    positive[4] = &c.friction_smoothing_acceleration_m_s2;
    positive[5] = &c.command_limit_V;
    fraction[0] = &c.pressure_limit_fraction;
    fraction[1] = &c.saturation_knee_fraction;
    for (f = 0; f < 6; ++f) {
        sdre_inverse_config_default(&c);
        *positive[f] = 0.0;
        assert_int_equal(sdre_inverse_config_check(&c), SDRE_INVALID_INPUT);
        *positive[f] = (double)NAN;
        assert_int_equal(sdre_inverse_config_check(&c), SDRE_INVALID_INPUT);
        *positive[f] = (double)INFINITY;
        assert_int_equal(sdre_inverse_config_check(&c), SDRE_INVALID_INPUT);
        *positive[f] = 1e-9;
        assert_int_equal(sdre_inverse_config_check(&c), SDRE_OK);
    }
    for (f = 0; f < 2; ++f) {
        sdre_inverse_config_default(&c);
        *fraction[f] = 0.0;
        assert_int_equal(sdre_inverse_config_check(&c), SDRE_INVALID_INPUT);
        *fraction[f] = 1.0;
        assert_int_equal(sdre_inverse_config_check(&c), SDRE_INVALID_INPUT);
        *fraction[f] = (double)NAN;
        assert_int_equal(sdre_inverse_config_check(&c), SDRE_INVALID_INPUT);
        *fraction[f] = 0.999;
        assert_int_equal(sdre_inverse_config_check(&c), SDRE_OK);
    }
}

static void test_inverse_rest_output_stays_finite(void **state)
{
    /* A rejected reference with parameters that pass their check but whose centring command
     * -v_e0 / k_e overflows: the output must still be finite (sdre_inverse.h), so the command
     * is 0 rather than -Inf. */
    sdre_model_params p;
    sdre_flat_reference r;
    sdre_inverse_output o;
    size_t k;
    (void)state;
    sdre_model_params_default(&p);
    p.spool_bias_V = 1e10;
    p.valve_input_gain = 1e-300;
    assert_int_equal(sdre_model_params_check(&p), SDRE_OK);
    memset(&r, 0, sizeof r);
    r.y[0] = 0.02;
    r.y[1] = (double)NAN;
    assert_int_equal(sdre_inverse_compute(&p, NULL, &r, &o), SDRE_INVERSE_INVALID_INPUT);
    assert_true(o.command_V == 0.0);
    assert_true(o.state[SDRE_X_Y] == 0.02);
    for (k = 0; k < SDRE_MODEL_N; ++k) {
        assert_true(isfinite(o.state[k]));
    }
}

/* ---- law ------------------------------------------------------------------------------- */

static void test_law_at_nonfinite_state(void **state)
{
    sdre_controller_config cfg;
    static sdre_gain_ws ws;
    sdre_demand d;
    sdre_law_output out;
    const double held[SDRE_MODEL_N] = {1.0, 2.0, 3.0, 4.0, 5.0};
    double x[SDRE_MODEL_N] = {0.0, 0.01, 1e6, 0.0, 1.0};
    (void)state;
    sdre_controller_config_default(&cfg);
    sdre_gain_ws_init(&ws);
    memset(&d, 0, sizeof d);
    x[SDRE_X_VE] = (double)NAN;
    assert_int_equal(sdre_law_compute(&cfg, x, &d, held, &ws, &out), SDRE_FAULT_COMMAND);
    /* the SDC rejects the state: the held gain, the safe command */
    assert_int_equal(out.gain_status, SDRE_INVALID_INPUT);
    assert_memory_equal(out.gain, held, sizeof held);
    assert_true(isnan(out.u_unlimited_V));
    assert_true(out.u_V == cfg.valve_safe_V);
    assert_false(out.saturated);
}

/* ---- status names ---------------------------------------------------------------------- */

static void test_status_names_outside_the_enum(void **state)
{
    (void)state;
    assert_string_equal(sdre_status_name(SDRE_STATUS_COUNT), "unknown");
    assert_string_equal(sdre_status_name((sdre_status)-1), "unknown");
    assert_string_equal(sdre_status_name(SDRE_INVALID_INPUT), "invalid_input");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_calibration_fields),
        cmocka_unit_test(test_calibration_overflow),
        cmocka_unit_test(test_adaptation_config_ranges),
        cmocka_unit_test(test_adaptation_recovers_then_rejects_wrong_sign),
        cmocka_unit_test(test_adaptation_skips),
        cmocka_unit_test(test_tracking_demand_not_representable),
        cmocka_unit_test(test_tracking_demand_without_setpoint),
        cmocka_unit_test(test_inverse_config_fields),
        cmocka_unit_test(test_inverse_rest_output_stays_finite),
        cmocka_unit_test(test_law_at_nonfinite_state),
        cmocka_unit_test(test_status_names_outside_the_enum),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
