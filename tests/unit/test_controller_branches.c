/* The controller's guards, one condition at a time: every field of the configuration that
 * sdre_controller_init() must reject (and the edges it must accept), the NULL arguments of the
 * tick, of the reset and of the forced clear, a held gain whose computation failed for another
 * reason than the dead band (sdre_controller::gain_failures), and a reset that clears a
 * load-pressure fault whose run has started again (the run must restart). The contracts are
 * those of sdre_controller.h. */
#include "test_util.h"
#include "sdre.h"

#include <string.h>

/* ---- configuration ------------------------------------------------------------------- */

static sdre_controller g_ctl; /* large (the gain workspace): not on the stack */

/* Apply @p change to the defaults and expect init to reject the result. */
#define EXPECT_REJECTED(change)                                                                \
    do {                                                                                       \
        sdre_controller_config_default(&cfg);                                                  \
        change;                                                                                \
        if (sdre_controller_init(&g_ctl, &cfg) != SDRE_INVALID_INPUT) {                        \
            fail_msg("accepted: %s", #change);                                                 \
        }                                                                                      \
    } while (0)

/* ... and expect init to accept it. */
#define EXPECT_ACCEPTED(change)                                                                \
    do {                                                                                       \
        sdre_controller_config_default(&cfg);                                                  \
        change;                                                                                \
        if (sdre_controller_init(&g_ctl, &cfg) != SDRE_OK) {                                   \
            fail_msg("rejected: %s", #change);                                                 \
        }                                                                                      \
    } while (0)

static void test_config_rejects_each_field(void **state)
{
    sdre_controller_config cfg;
    const double nan = (double)NAN;
    (void)state;
    /* the model, the weights, the tick and the route */
    EXPECT_REJECTED(cfg.model.mass_kg = nan);
    EXPECT_REJECTED(cfg.q = nan);
    EXPECT_REJECTED(cfg.q = -1.0);
    EXPECT_REJECTED(cfg.r = nan);
    EXPECT_REJECTED(cfg.tick_s = 0.0);
    EXPECT_REJECTED(cfg.tick_s = nan);
    EXPECT_REJECTED(cfg.method = (sdre_gain_method)7);
    /* each sensor calibration */
    EXPECT_REJECTED(cfg.position.scale_SI_per_V = 0.0);
    EXPECT_REJECTED(cfg.pressure_a.min_SI = cfg.pressure_a.max_SI);
    EXPECT_REJECTED(cfg.pressure_b.adc_min_V = nan);
    EXPECT_REJECTED(cfg.spool.offset_SI = nan);
    /* the filters: positive, finite, below Nyquist (500 Hz at 1 kHz) */
    EXPECT_REJECTED(cfg.position_filter_hz = 0.0);
    EXPECT_REJECTED(cfg.position_filter_hz = 500.0);
    EXPECT_REJECTED(cfg.spool_filter_hz = nan);
    EXPECT_REJECTED(cfg.pressure_filter_hz = -1.0);
    EXPECT_REJECTED(cfg.pressure_filter_hz = 500.0);
    /* the DAC range and the safe value inside it */
    EXPECT_REJECTED(cfg.dac_min_V = nan);
    EXPECT_REJECTED(cfg.dac_max_V = nan);
    EXPECT_REJECTED(cfg.dac_max_V = cfg.dac_min_V);
    EXPECT_REJECTED(cfg.valve_safe_V = nan);
    EXPECT_REJECTED(cfg.valve_safe_V = cfg.dac_min_V - 0.5);
    /* stroke and plausibility */
    EXPECT_REJECTED(cfg.stroke_limit_m = 0.0);
    EXPECT_REJECTED(cfg.plausibility_speed_m_s = nan);
    EXPECT_REJECTED(cfg.plausibility_speed_m_s = -0.01);
    EXPECT_REJECTED(cfg.plausibility_ratio = nan);
    EXPECT_REJECTED(cfg.plausibility_ratio = -0.1);
    EXPECT_REJECTED(cfg.plausibility_ratio = 1.0);
    /* the dead-band compensation in [0, 1], its blend > 0 */
    EXPECT_REJECTED(cfg.deadband_compensation = nan);
    EXPECT_REJECTED(cfg.deadband_compensation = -0.1);
    EXPECT_REJECTED(cfg.deadband_compensation = 1.1);
    EXPECT_REJECTED(cfg.deadband_blend_V = 0.0);
    /* the mode, the inverse's and the adaptation's configurations, the feed-forward lead */
    EXPECT_REJECTED(cfg.mode = (sdre_control_mode)2);
    EXPECT_REJECTED(cfg.inverse.pressure_limit_fraction = 1.0);
    EXPECT_REJECTED(cfg.adaptation.bound_ratio = 1.0);
    EXPECT_REJECTED(cfg.feedforward_lead_s = nan);
    EXPECT_REJECTED(cfg.feedforward_lead_s = -1e-4);
    EXPECT_REJECTED(cfg.feedforward_lead_s = 10.5 * cfg.tick_s);
    /* the supervisor's thresholds: finite and >= 0, blocks of >= 1 tick */
    EXPECT_REJECTED(cfg.frozen_change_V = nan);
    EXPECT_REJECTED(cfg.frozen_change_V = -1e-4);
    EXPECT_REJECTED(cfg.residual_drift_block_ticks = 0u);
    EXPECT_REJECTED(cfg.residual_noise_m = nan);
    EXPECT_REJECTED(cfg.residual_noise_m = -1e-6);
    EXPECT_REJECTED(cfg.residual_slow_tau_s = 0.0);
    EXPECT_REJECTED(cfg.residual_abs_m = nan);
    EXPECT_REJECTED(cfg.residual_abs_m = -1e-3);
    EXPECT_REJECTED(cfg.residual_rel = nan);
    EXPECT_REJECTED(cfg.residual_rel = -0.1);
    EXPECT_REJECTED(cfg.following_error_m = nan);
    EXPECT_REJECTED(cfg.following_error_m = -0.01);
    EXPECT_REJECTED(cfg.load_pressure_limit_Pa = nan);
    EXPECT_REJECTED(cfg.command_limit_V = nan);
    EXPECT_REJECTED(cfg.command_limit_V = -1.0);
    /* every action outside sdre_fault_action */
    EXPECT_REJECTED(cfg.load_pressure_action = (sdre_fault_action)5);
    EXPECT_REJECTED(cfg.command_limit_action = (sdre_fault_action)5);
    EXPECT_REJECTED(cfg.stroke_limit_action = (sdre_fault_action)5);
    EXPECT_REJECTED(cfg.following_error_action = (sdre_fault_action)-1);
    /* slew, stop, start-up */
    EXPECT_REJECTED(cfg.command_slew_V_per_s = -1.0);
    EXPECT_REJECTED(cfg.stop_deceleration_m_s2 = nan);
    EXPECT_REJECTED(cfg.startup_hold_s = nan);
    EXPECT_REJECTED(cfg.startup_hold_s = -1e-3);
    EXPECT_REJECTED(cfg.startup_speed_m_s = nan);
    /* each entry of the nominal state */
    EXPECT_REJECTED(cfg.nominal_state[SDRE_X_YDOT] = nan);
    EXPECT_REJECTED(cfg.nominal_state[SDRE_X_Y] = (double)INFINITY);
    EXPECT_REJECTED(cfg.nominal_state[SDRE_X_PL] = nan);
    EXPECT_REJECTED(cfg.nominal_state[SDRE_X_VEDOT] = nan);
    EXPECT_REJECTED(cfg.nominal_state[SDRE_X_VE] = nan);
}

static void test_config_accepts_the_edges(void **state)
{
    sdre_controller_config cfg;
    (void)state;
    EXPECT_ACCEPTED((void)0);
    EXPECT_ACCEPTED(cfg.q = 1e3);
    EXPECT_ACCEPTED(cfg.method = SDRE_METHOD_GENERIC);
    EXPECT_ACCEPTED(cfg.mode = SDRE_MODE_TRACKING);
    EXPECT_ACCEPTED(cfg.valve_safe_V = cfg.dac_max_V);
    EXPECT_ACCEPTED(cfg.valve_safe_V = cfg.dac_min_V);
    EXPECT_ACCEPTED(cfg.plausibility_speed_m_s = 0.0); /* 0 disables */
    EXPECT_ACCEPTED(cfg.plausibility_ratio = 0.0);
    EXPECT_ACCEPTED(cfg.deadband_compensation = 1.0);
    EXPECT_ACCEPTED(cfg.feedforward_lead_s = 0.0);
    EXPECT_ACCEPTED(cfg.feedforward_lead_s = 10.0 * cfg.tick_s);
    EXPECT_ACCEPTED(cfg.frozen_change_V = 0.0);
    EXPECT_ACCEPTED(cfg.residual_block_ticks = 1u);
    EXPECT_ACCEPTED(cfg.residual_noise_m = 0.0);
    EXPECT_ACCEPTED(cfg.residual_abs_m = 0.0); /* 0 disables */
    EXPECT_ACCEPTED(cfg.residual_rel = 0.0);
    EXPECT_ACCEPTED(cfg.following_error_m = 0.0);
    EXPECT_ACCEPTED(cfg.load_pressure_limit_Pa = 0.0);
    EXPECT_ACCEPTED(cfg.command_limit_V = 0.0);
    EXPECT_ACCEPTED(cfg.stroke_limit_action = SDRE_ACTION_VALVE_OFF);
    EXPECT_ACCEPTED(cfg.following_error_action = SDRE_ACTION_INDICATE);
    EXPECT_ACCEPTED(cfg.command_slew_V_per_s = 0.0); /* 0: no limit */
    EXPECT_ACCEPTED(cfg.startup_hold_s = 0.0);
    EXPECT_ACCEPTED(cfg.startup_speed_m_s = 0.0);
}

/* ---- NULL arguments ------------------------------------------------------------------- */

typedef struct {
    sdre_hal_inputs in;
    sdre_hal_status write_status;
    sdre_hal_outputs last_out;
    int reads, writes;
} hal_double;

static sdre_hal_status double_read(void *ctx, sdre_hal_inputs *in)
{
    hal_double *d = (hal_double *)ctx;
    ++d->reads;
    *in = d->in;
    return SDRE_HAL_OK;
}

static sdre_hal_status double_write(void *ctx, const sdre_hal_outputs *out)
{
    hal_double *d = (hal_double *)ctx;
    ++d->writes;
    d->last_out = *out;
    return d->write_status;
}

static const sdre_hal_ops k_double_ops = {double_read, double_write};

/* Readings of y (m), P_A and P_B (Pa), ve (V) in the default calibration. */
static void set_readings(hal_double *d, double y, double pa, double pb, double ve)
{
    d->in.position_V = y / 0.02;
    d->in.pressure_a_V = pa / 4e6;
    d->in.pressure_b_V = pb / 4e6;
    d->in.spool_V = ve;
    d->in.estop_pressed = false;
}

/* The defaults with the detectors that need a live converter, and the start-up, off: the
 * double's readings are constant. */
static void quiet_config(sdre_controller_config *cfg)
{
    sdre_controller_config_default(cfg);
    cfg->frozen_ticks = 0u;
    cfg->residual_abs_m = 0.0;
    cfg->startup_hold_s = 0.0;
    cfg->startup_speed_m_s = 0.0;
}

static void test_null_arguments(void **state)
{
    sdre_controller_config cfg;
    hal_double dbl;
    sdre_hal hal;
    sdre_hal_ops ops;
    sdre_tick_report rep;
    sdre_tick_report untouched;
    (void)state;
    sdre_controller_config_default(NULL); /* nothing to fill: returns */
    quiet_config(&cfg);
    assert_int_equal(sdre_controller_init(&g_ctl, &cfg), SDRE_OK);
    memset(&dbl, 0, sizeof dbl);
    set_readings(&dbl, 0.01, 3e6, 3e6, 2.0);
    hal.ctx = &dbl;
    memset(&rep, 0x5A, sizeof rep);
    untouched = rep;
    /* NULL controller, HAL, operations or either operation: SAFE, nothing read or written,
     * the report untouched, no tick counted */
    assert_int_equal(sdre_controller_step(NULL, &hal, 0.0, NULL, &rep), SDRE_TICK_SAFE);
    assert_int_equal(sdre_controller_step(&g_ctl, NULL, 0.0, NULL, &rep), SDRE_TICK_SAFE);
    hal.ops = NULL;
    assert_int_equal(sdre_controller_step(&g_ctl, &hal, 0.0, NULL, &rep), SDRE_TICK_SAFE);
    ops.read_inputs = NULL;
    ops.write_outputs = double_write;
    hal.ops = &ops;
    assert_int_equal(sdre_controller_step(&g_ctl, &hal, 0.0, NULL, &rep), SDRE_TICK_SAFE);
    ops.read_inputs = double_read;
    ops.write_outputs = NULL;
    assert_int_equal(sdre_controller_step(&g_ctl, &hal, 0.0, NULL, &rep), SDRE_TICK_SAFE);
    assert_int_equal(dbl.reads + dbl.writes, 0);
    assert_memory_equal(&rep, &untouched, sizeof rep);
    assert_int_equal(g_ctl.ticks, 0u);
    /* the same HAL with both operations steps */
    hal.ops = &k_double_ops;
    assert_int_equal(sdre_controller_step(&g_ctl, &hal, 0.0, NULL, &rep), SDRE_TICK_CONTROL);
    assert_int_equal(dbl.reads, 1);
    assert_int_equal(dbl.writes, 1);
    assert_int_equal(g_ctl.ticks, 1u);
    /* the reset (without a place for the remaining bits) and the forced clear of NULL */
    assert_false(sdre_controller_reset(NULL, NULL));
    assert_false(sdre_controller_clear_faults(NULL));
    assert_true(sdre_controller_clear_faults(&g_ctl));
}

/* ---- a gain that fails for another reason than the dead band --------------------------- */

static void test_gain_failure_is_counted(void **state)
{
    /* q = 1e154: at the nominal state's P_L = 0.99 P_s the structured quintic's coefficients
     * are finite and the initial gain exists; at P_L = 0 the flow coefficient's sqrt(P_s) is
     * ten times larger and the quintic overflows (sdre_gain.h: SDRE_NO_CONVERGENCE, no gain).
     * The controller holds the initial gain and counts a hold and a failure. */
    sdre_controller_config cfg;
    hal_double dbl;
    sdre_hal hal;
    sdre_tick_report rep;
    static sdre_gain_ws ws;
    double held[SDRE_MODEL_N], K[SDRE_MODEL_N];
    const double x_tick[SDRE_MODEL_N] = {0.0, 0.01, 0.0, 0.0, 2.0};
    sdre_status tick_status;
    (void)state;
    quiet_config(&cfg);
    cfg.q = 1e154;
    cfg.nominal_state[SDRE_X_PL] = 0.99 * cfg.model.supply_pressure_Pa;
    assert_int_equal(sdre_controller_init(&g_ctl, &cfg), SDRE_OK);
    memcpy(held, g_ctl.gain, sizeof held);
    /* the gain module's verdict at the first tick's state (x = the readings after priming) */
    sdre_gain_ws_init(&ws);
    tick_status = sdre_gain_hydraulic(&cfg.model, x_tick, cfg.q, cfg.r, cfg.method, &ws, K);
    assert_int_not_equal(tick_status, SDRE_OK);
    assert_int_not_equal(tick_status, SDRE_NOT_STABILIZABLE);
    memset(&dbl, 0, sizeof dbl);
    set_readings(&dbl, 0.01, 3e6, 3e6, 2.0);
    hal.ops = &k_double_ops;
    hal.ctx = &dbl;
    assert_int_equal(sdre_controller_step(&g_ctl, &hal, 0.0, NULL, &rep), SDRE_TICK_HELD_GAIN);
    assert_int_equal(rep.gain_status, tick_status);
    assert_memory_equal(rep.gain, held, sizeof held);
    assert_int_equal(g_ctl.gain_holds, 1u);
    assert_int_equal(g_ctl.gain_failures, 1u);
    /* in the dead band (0.2 V, inside -0.21..0.43 V) the gain is held too: no failure */
    assert_int_equal(sdre_controller_init(&g_ctl, &cfg), SDRE_OK);
    set_readings(&dbl, 0.01, 3e6, 3e6, 0.2);
    assert_int_equal(sdre_controller_step(&g_ctl, &hal, 0.0, NULL, &rep), SDRE_TICK_HELD_GAIN);
    assert_int_equal(rep.gain_status, SDRE_NOT_STABILIZABLE);
    assert_int_equal(g_ctl.gain_holds, 1u);
    assert_int_equal(g_ctl.gain_failures, 0u);
}

/* ---- reset of a load-pressure fault ---------------------------------------------------- */

static void test_reset_restarts_the_load_pressure_run(void **state)
{
    /* Load-pressure limit 1 MPa for 3 ticks, action INDICATE (the loop keeps running). */
    sdre_controller_config cfg;
    hal_double dbl;
    sdre_hal hal;
    sdre_tick_report rep;
    uint32_t remaining = 0u;
    double t = 0.0;
    int k;
    (void)state;
    quiet_config(&cfg);
    cfg.load_pressure_limit_Pa = 1e6;
    cfg.load_pressure_ticks = 3u;
    cfg.load_pressure_action = SDRE_ACTION_INDICATE;
    assert_int_equal(sdre_controller_init(&g_ctl, &cfg), SDRE_OK);
    memset(&dbl, 0, sizeof dbl);
    hal.ops = &k_double_ops;
    hal.ctx = &dbl;
    /* 2 MPa: latched on the 3rd tick */
    set_readings(&dbl, 0.01, 4e6, 2e6, 2.0);
    for (k = 0; k < 3; ++k, t += 1e-3) {
        sdre_controller_step(&g_ctl, &hal, t, NULL, &rep);
        assert_int_equal(rep.faults, k == 2 ? (uint32_t)SDRE_FAULT_LOAD_PRESSURE : 0u);
    }
    /* one tick below the limit, then one above: the run is 1 of 3, so the cause is gone */
    set_readings(&dbl, 0.01, 3e6, 3e6, 2.0);
    sdre_controller_step(&g_ctl, &hal, t, NULL, &rep);
    t += 1e-3;
    set_readings(&dbl, 0.01, 4e6, 2e6, 2.0);
    assert_int_not_equal(sdre_controller_step(&g_ctl, &hal, t, NULL, &rep), SDRE_TICK_SAFE);
    t += 1e-3;
    assert_true(sdre_controller_reset(&g_ctl, &remaining));
    assert_int_equal(remaining, 0u);
    /* fresh evidence: three more ticks above the limit before it latches again (without the
     * run's restart the second would) */
    for (k = 0; k < 3; ++k, t += 1e-3) {
        sdre_controller_step(&g_ctl, &hal, t, NULL, &rep);
        assert_int_equal(rep.faults, k == 2 ? (uint32_t)SDRE_FAULT_LOAD_PRESSURE : 0u);
    }
}

/* ---- reset of a following-error fault ------------------------------------------------- */

static void test_reset_restarts_the_following_run(void **state)
{
    /* Following-error limit 25 mm for 3 ticks, action INDICATE; the reading rests at 10 mm,
     * a setpoint at 50 mm is 40 mm off, one at 10 mm none. */
    sdre_controller_config cfg;
    hal_double dbl;
    sdre_hal hal;
    sdre_tick_report rep;
    sdre_setpoint far, near;
    uint32_t remaining = 0u;
    double t = 0.0;
    int k;
    (void)state;
    quiet_config(&cfg);
    cfg.following_error_m = 0.025;
    cfg.following_error_ticks = 3u;
    cfg.following_error_action = SDRE_ACTION_INDICATE;
    assert_int_equal(sdre_controller_init(&g_ctl, &cfg), SDRE_OK);
    memset(&dbl, 0, sizeof dbl);
    memset(&far, 0, sizeof far);
    memset(&near, 0, sizeof near);
    far.position_m = 0.05;
    near.position_m = 0.01;
    hal.ops = &k_double_ops;
    hal.ctx = &dbl;
    set_readings(&dbl, 0.01, 3e6, 3e6, 2.0);
    for (k = 0; k < 3; ++k, t += 1e-3) {
        sdre_controller_step(&g_ctl, &hal, t, &far, &rep);
        assert_int_equal(rep.faults, k == 2 ? (uint32_t)SDRE_FAULT_FOLLOWING_ERROR : 0u);
    }
    /* one tick on the setpoint, one off: the run is 1 of 3, the cause is gone */
    sdre_controller_step(&g_ctl, &hal, t, &near, &rep);
    t += 1e-3;
    assert_int_not_equal(sdre_controller_step(&g_ctl, &hal, t, &far, &rep), SDRE_TICK_SAFE);
    t += 1e-3;
    assert_true(sdre_controller_reset(&g_ctl, &remaining));
    assert_int_equal(remaining, 0u);
    /* fresh evidence: three more ticks off the setpoint before it latches again */
    for (k = 0; k < 3; ++k, t += 1e-3) {
        sdre_controller_step(&g_ctl, &hal, t, &far, &rep);
        assert_int_equal(rep.faults, k == 2 ? (uint32_t)SDRE_FAULT_FOLLOWING_ERROR : 0u);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config_rejects_each_field),
        cmocka_unit_test(test_config_accepts_the_edges),
        cmocka_unit_test(test_null_arguments),
        cmocka_unit_test(test_gain_failure_is_counted),
        cmocka_unit_test(test_reset_restarts_the_load_pressure_run),
        cmocka_unit_test(test_reset_restarts_the_following_run),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
