/* The controller against a HAL test double: the stages in sequence (the control law, gain hold
 * in the dead band, estimation, limits and the saturation count), the report, every fault path
 * (safe valve command, nothing non-finite written), the start-up sequence, the limit detectors'
 * actions and the operator reset. The stages on their own: test_acquisition, test_estimator,
 * test_demand, test_law, test_supervisor. The double's readings are constant, as no converter's
 * are: the fixture turns the frozen-reading and residual detectors and the start-up sequence
 * off, and the tests of those turn them on. */
#include "test_util.h"
#include "sdre.h"

#include <string.h>

typedef struct {
    sdre_hal_inputs in;
    sdre_hal_status read_status;
    sdre_hal_status write_status;
    sdre_hal_outputs last_out;
    int reads, writes;
} hal_double;

static sdre_hal_status double_read(void *ctx, sdre_hal_inputs *in)
{
    hal_double *d = (hal_double *)ctx;
    ++d->reads;
    *in = d->in;
    return d->read_status;
}

static sdre_hal_status double_write(void *ctx, const sdre_hal_outputs *out)
{
    hal_double *d = (hal_double *)ctx;
    ++d->writes;
    d->last_out = *out;
    return d->write_status;
}

static const sdre_hal_ops k_double_ops = {double_read, double_write};

typedef struct {
    hal_double dbl;
    sdre_hal hal;
    sdre_controller ctl;
    sdre_controller_config cfg;
} fixture;

/* Readings of a state: y (m), P_L (Pa) split around P_s / 2, ve (V). */
static void set_readings(hal_double *d, double y, double pl, double ve)
{
    d->in.position_V = y / 0.02;
    d->in.pressure_a_V = (3e6 + 0.5 * pl) / 4e6;
    d->in.pressure_b_V = (3e6 - 0.5 * pl) / 4e6;
    d->in.spool_V = ve;
    d->in.estop_pressed = false;
}

static int setup(void **state)
{
    static fixture f;
    memset(&f, 0, sizeof f);
    f.hal.ops = &k_double_ops;
    f.hal.ctx = &f.dbl;
    sdre_controller_config_default(&f.cfg);
    f.cfg.frozen_ticks = 0u;
    f.cfg.residual_abs_m = 0.0;
    f.cfg.startup_hold_s = 0.0;
    f.cfg.startup_speed_m_s = 0.0;
    if (sdre_controller_init(&f.ctl, &f.cfg) != SDRE_OK) {
        return -1;
    }
    set_readings(&f.dbl, 0.01, 1e6, 2.0);
    *state = &f;
    return 0;
}

/* Re-initialise the fixture's controller with its (changed) configuration. */
static void reinit(fixture *f)
{
    assert_int_equal(sdre_controller_init(&f->ctl, &f->cfg), SDRE_OK);
}

static void test_control_law(void **state)
{
    fixture *f = (fixture *)*state;
    sdre_tick_report rep;
    sdre_setpoint sp = {0.02, 0.0, 0.0, 0.0, 0.0, 0.0};
    static sdre_gain_ws ws;
    double x[5], K[5], u = 0.0;
    size_t i;
    /* first tick primes the filters with the reading: x = (0, y, P_L, 0, ve) */
    assert_int_equal(sdre_controller_step(&f->ctl, &f->hal, 0.0, &sp, &rep), SDRE_TICK_CONTROL);
    x[0] = 0.0; x[1] = 0.01; x[2] = 1e6; x[3] = 0.0; x[4] = 2.0;
    for (i = 0; i < 5; ++i) ASSERT_CLOSE(rep.state[i], x[i], 1e-12, 1e-9);
    sdre_gain_ws_init(&ws);
    assert_int_equal(sdre_gain_hydraulic(&f->cfg.model, rep.state, f->cfg.q, f->cfg.r, SDRE_METHOD_STRUCTURED, &ws, K), SDRE_OK);
    for (i = 0; i < 5; ++i) ASSERT_CLOSE(rep.gain[i], K[i], 1e-12, 0.0);
    for (i = 0; i < 5; ++i) u -= K[i] * (rep.state[i] - rep.reference[i]);
    ASSERT_CLOSE(rep.u_V, u, 1e-12, 1e-12);
    ASSERT_CLOSE(f->dbl.last_out.valve_V, u, 1e-12, 1e-12);
    assert_true(f->dbl.last_out.valve_enable);
    assert_true(rep.reference[1] == 0.02 && rep.reference[2] == 0.0);
    assert_int_equal(f->dbl.reads, 1);
    assert_int_equal(f->dbl.writes, 1);
}

static void test_saturation(void **state)
{
    fixture *f = (fixture *)*state;
    sdre_tick_report rep;
    /* 0.16 m error x sqrt(q/r) = 707 V/m: far beyond the DAC */
    sdre_setpoint sp = {-0.15, 0.0, 0.0, 0.0, 0.0, 0.0};
    assert_int_equal(f->ctl.saturated_ticks, 0);
    sdre_controller_step(&f->ctl, &f->hal, 0.0, &sp, &rep);
    assert_true(rep.u_unlimited_V < -10.0);
    assert_true(rep.u_V == -10.0 && f->dbl.last_out.valve_V == -10.0);
    assert_true(rep.saturated);
    assert_int_equal(f->ctl.saturated_ticks, 1); /* counted at the lower limit */
    sp.position_m = 0.18;
    sdre_controller_step(&f->ctl, &f->hal, 0.001, &sp, &rep);
    assert_true(rep.u_unlimited_V > 10.0 && rep.u_V == 10.0);
    assert_true(rep.saturated);
    assert_int_equal(f->ctl.saturated_ticks, 2); /* and at the upper one */
    /* inside the range: not counted */
    sp.position_m = rep.state[SDRE_X_Y];
    sp.velocity_m_s = rep.state[SDRE_X_YDOT];
    sdre_controller_step(&f->ctl, &f->hal, 0.002, &sp, &rep);
    assert_true(fabs(rep.u_V) < 10.0);
    assert_false(rep.saturated);
    assert_int_equal(f->ctl.saturated_ticks, 2);
    /* a safe tick writes the safe command, which is no saturation */
    sp.position_m = -0.15;
    f->dbl.in.estop_pressed = true;
    assert_int_equal(sdre_controller_step(&f->ctl, &f->hal, 0.003, &sp, &rep), SDRE_TICK_SAFE);
    assert_false(rep.saturated);
    assert_int_equal(f->ctl.saturated_ticks, 2);
    assert_int_equal(f->ctl.ticks, 4);
    assert_int_equal(f->ctl.fault_ticks, 1);
}

static void test_gain_hold_in_dead_band(void **state)
{
    fixture *f = (fixture *)*state;
    sdre_tick_report rep;
    sdre_setpoint sp = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    double initial[5];
    memcpy(initial, f->ctl.gain, sizeof initial);
    set_readings(&f->dbl, 0.0, 0.0, 0.2); /* spool inside the dead band from the start */
    assert_int_equal(sdre_controller_step(&f->ctl, &f->hal, 0.0, &sp, &rep), SDRE_TICK_HELD_GAIN);
    assert_int_equal(rep.gain_status, SDRE_NOT_STABILIZABLE);
    assert_memory_equal(rep.gain, initial, sizeof initial); /* the nominal-state gain */
    assert_int_equal(f->ctl.gain_holds, 1);
    assert_int_equal(f->ctl.gain_failures, 0);
    /* leave the dead band: a fresh gain; then back in: that last gain is held */
    set_readings(&f->dbl, 0.0, 0.0, 1.5);
    sdre_estimator_restart(&f->ctl.estimator); /* take the new reading as it is */
    assert_int_equal(sdre_controller_step(&f->ctl, &f->hal, 0.001, &sp, &rep), SDRE_TICK_CONTROL);
    memcpy(initial, rep.gain, sizeof initial);
    set_readings(&f->dbl, 0.0, 0.0, 0.1);
    sdre_estimator_restart(&f->ctl.estimator);
    assert_int_equal(sdre_controller_step(&f->ctl, &f->hal, 0.002, &sp, &rep), SDRE_TICK_HELD_GAIN);
    assert_memory_equal(rep.gain, initial, sizeof initial);
    assert_int_equal(f->ctl.gain_holds, 2);
}

static void run_ticks(fixture *f, int n, double t0, const sdre_setpoint *sp)
{
    int k;
    for (k = 0; k < n; ++k) sdre_controller_step(&f->ctl, &f->hal, t0 + 1e-3 * k, sp, NULL);
}

static void test_velocity_estimate_of_a_ramp(void **state)
{
    /* The SVF discretises w^2 / (s^2 + 2 w s + w^2) exactly for inputs linear between samples,
     * so a sampled ramp is a ramp to it: its rate settles to the slope exactly (closed form of the
     * continuous filter's ramp response), and its value lags by 2 / w. */
    fixture *f = (fixture *)*state;
    sdre_tick_report rep;
    sdre_setpoint sp = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    const double slope = 0.05; /* m/s */
    const double w = 2.0 * 3.14159265358979323846 * f->cfg.position_filter_hz;
    int k;
    for (k = 0; k < 400; ++k) {
        set_readings(&f->dbl, -0.01 + slope * 1e-3 * k, 1e6, 2.0);
        sdre_controller_step(&f->ctl, &f->hal, 1e-3 * k, &sp, &rep);
    }
    ASSERT_CLOSE(rep.state[0], slope, 1e-9, 0.0);
    ASSERT_CLOSE(rep.state[1], -0.01 + slope * (1e-3 * 399 - 2.0 / w), 1e-9, 0.0);
    ASSERT_CLOSE(rep.state[3], 0.0, 1.0, 1e-12); /* constant spool: zero rate */
}

static void expect_safe(fixture *f, uint32_t bit, double t)
{
    sdre_tick_report rep;
    sdre_setpoint sp = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    assert_int_equal(sdre_controller_step(&f->ctl, &f->hal, t, &sp, &rep), SDRE_TICK_SAFE);
    assert_true((rep.faults & bit) != 0u);
    ASSERT_CLOSE(f->dbl.last_out.valve_V, -0.01 / 0.49, 1e-15, 0.0); /* spool centred */
    assert_true(isfinite(f->dbl.last_out.valve_V));
}

static void test_sensor_faults(void **state)
{
    fixture *f = (fixture *)*state;
    double last_state[5];
    static const struct {
        int channel;
        double volts;
        uint32_t bit;
    } cases[] = {
        {0, (double)NAN, SDRE_FAULT_POSITION_SENSOR}, {0, 9.999, SDRE_FAULT_POSITION_SENSOR},
        {0, -(double)INFINITY, SDRE_FAULT_POSITION_SENSOR}, {1, (double)NAN, SDRE_FAULT_PRESSURE_A},
        {1, -1.0, SDRE_FAULT_PRESSURE_A}, {2, 12.0, SDRE_FAULT_PRESSURE_B},
        {3, (double)NAN, SDRE_FAULT_SPOOL_SENSOR}, {3, -10.0, SDRE_FAULT_SPOOL_SENSOR},
    };
    size_t i;
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        assert_int_equal(setup(state), 0);
        f = (fixture *)*state;
        run_ticks(f, 5, 0.0, NULL);
        memcpy(last_state, f->ctl.state, sizeof last_state);
        if (cases[i].channel == 0) f->dbl.in.position_V = cases[i].volts;
        if (cases[i].channel == 1) f->dbl.in.pressure_a_V = cases[i].volts;
        if (cases[i].channel == 2) f->dbl.in.pressure_b_V = cases[i].volts;
        if (cases[i].channel == 3) f->dbl.in.spool_V = cases[i].volts;
        expect_safe(f, cases[i].bit, 0.01);
        assert_memory_equal(f->ctl.state, last_state, sizeof last_state); /* last good state kept */
        /* latched: a good reading does not resume by itself */
        set_readings(&f->dbl, 0.01, 1e6, 2.0);
        expect_safe(f, cases[i].bit, 0.011);
        assert_true(sdre_controller_clear_faults(&f->ctl));
        assert_int_equal(sdre_controller_step(&f->ctl, &f->hal, 0.012, NULL, NULL), SDRE_TICK_CONTROL);
    }
}

static void test_system_faults(void **state)
{
    fixture *f = (fixture *)*state;
    sdre_setpoint bad = {(double)NAN, 0.0, 0.0, 0.0, 0.0, 0.0};
    /* E-stop: safe command and valve disabled */
    f->dbl.in.estop_pressed = true;
    expect_safe(f, SDRE_FAULT_ESTOP, 0.0);
    assert_false(f->dbl.last_out.valve_enable);
    /* overrun and read error */
    assert_int_equal(setup(state), 0);
    f = (fixture *)*state;
    f->dbl.read_status = SDRE_HAL_OVERRUN;
    expect_safe(f, SDRE_FAULT_OVERRUN, 0.0);
    assert_true(f->dbl.last_out.valve_enable);
    assert_int_equal(setup(state), 0);
    f = (fixture *)*state;
    f->dbl.read_status = SDRE_HAL_IO_ERROR;
    expect_safe(f, SDRE_FAULT_HAL_READ, 0.0);
    /* time going backwards, standing still, or NaN */
    assert_int_equal(setup(state), 0);
    f = (fixture *)*state;
    run_ticks(f, 3, 0.0, NULL);
    expect_safe(f, SDRE_FAULT_TIME, 0.001);
    assert_int_equal(setup(state), 0);
    f = (fixture *)*state;
    run_ticks(f, 3, 0.0, NULL);
    expect_safe(f, SDRE_FAULT_TIME, 0.002); /* the same time stamp twice */
    assert_int_equal(setup(state), 0);
    f = (fixture *)*state;
    expect_safe(f, SDRE_FAULT_TIME, (double)NAN);
    /* non-finite or out-of-stroke setpoint */
    assert_int_equal(setup(state), 0);
    f = (fixture *)*state;
    assert_int_equal(sdre_controller_step(&f->ctl, &f->hal, 0.0, &bad, NULL), SDRE_TICK_SAFE);
    assert_true((f->ctl.faults_latched & SDRE_FAULT_SETPOINT) != 0u);
    assert_int_equal(setup(state), 0);
    f = (fixture *)*state;
    bad.position_m = 0.195;
    assert_int_equal(sdre_controller_step(&f->ctl, &f->hal, 0.0, &bad, NULL), SDRE_TICK_SAFE);
    /* stroke limit on the measured position */
    assert_int_equal(setup(state), 0);
    f = (fixture *)*state;
    set_readings(&f->dbl, 0.195, 1e6, 2.0);
    expect_safe(f, SDRE_FAULT_STROKE_LIMIT, 0.0);
    /* a failing DAC write latches, the next tick is safe */
    assert_int_equal(setup(state), 0);
    f = (fixture *)*state;
    f->dbl.write_status = SDRE_HAL_IO_ERROR;
    sdre_controller_step(&f->ctl, &f->hal, 0.0, NULL, NULL);
    expect_safe(f, SDRE_FAULT_HAL_WRITE, 0.001);
    /* NULL arguments write nothing */
    assert_int_equal(setup(state), 0);
    f = (fixture *)*state;
    assert_int_equal(sdre_controller_step(NULL, &f->hal, 0.0, NULL, NULL), SDRE_TICK_SAFE);
    assert_int_equal(sdre_controller_step(&f->ctl, NULL, 0.0, NULL, NULL), SDRE_TICK_SAFE);
    assert_int_equal(f->dbl.writes, 0);
}

static void test_frozen_position_sensor(void **state)
{
    /* Spool held at 2 V (flow speed Psi ve sqrt(Ps - |PL|)/Ap = 0.3 m/s at P_L = 1 MPa) with a
     * position reading that never changes: the fault must latch after exactly
     * plausibility_ticks ticks of evidence, not before. */
    fixture *f = (fixture *)*state;
    const uint32_t n = f->cfg.plausibility_ticks;
    uint32_t k;
    for (k = 0; k + 1 < n; ++k) { /* the priming tick (rate 0) is evidence too */
        assert_int_not_equal(sdre_controller_step(&f->ctl, &f->hal, 1e-3 * k, NULL, NULL),
                             SDRE_TICK_SAFE);
    }
    expect_safe(f, SDRE_FAULT_POSITION_PLAUSIBILITY, 1e-3 * (n - 1));
    /* an operator reset with the sensor still frozen: the fault re-latches after exactly
     * plausibility_ticks ticks of new evidence (the filters prime again, rate 0) */
    assert_true(sdre_controller_clear_faults(&f->ctl));
    assert_int_equal(f->ctl.implausible_ticks, 0);
    for (k = 0; k + 1 < n; ++k) {
        assert_int_not_equal(sdre_controller_step(&f->ctl, &f->hal, 1e-3 * (n + k), NULL, NULL),
                             SDRE_TICK_SAFE);
    }
    expect_safe(f, SDRE_FAULT_POSITION_PLAUSIBILITY, 1e-3 * (2 * n - 1));
    /* the same reading with the spool in the dead band is plausible (no flow) */
    assert_int_equal(setup(state), 0);
    f = (fixture *)*state;
    set_readings(&f->dbl, 0.01, 1e6, 0.3);
    for (k = 0; k < 3 * n; ++k) {
        assert_int_not_equal(sdre_controller_step(&f->ctl, &f->hal, 1e-3 * k, NULL, NULL),
                             SDRE_TICK_SAFE);
    }
    /* and a position that moves at the flow speed is plausible */
    assert_int_equal(setup(state), 0);
    f = (fixture *)*state;
    for (k = 0; k < 3 * n; ++k) {
        set_readings(&f->dbl, -0.15 + 0.3 * 1e-3 * k, 1e6, 2.0);
        assert_int_not_equal(sdre_controller_step(&f->ctl, &f->hal, 1e-3 * k, NULL, NULL),
                             SDRE_TICK_SAFE);
    }
}

static void test_deadband_compensation(void **state)
{
    /* With compensation c the command is the law's u plus c (v_edge - v_e0)/k_e in the direction
     * of u, faded in over |u| < blend; c = 0 (the default) is the paper's law. */
    fixture *f = (fixture *)*state;
    sdre_tick_report law, comp;
    /* 0.5 mm beyond the reading: u of about +0.4 V */
    sdre_setpoint sp = {0.0105, 0.0, 0.0, 0.0, 0.0, 0.0};
    sdre_controller ctl2;
    sdre_controller_config cfg = f->cfg;
    assert_true(f->cfg.deadband_compensation == 0.0);
    set_readings(&f->dbl, 0.01, 0.0, 0.5); /* spool just open: small spool and pressure terms */
    sdre_controller_step(&f->ctl, &f->hal, 0.0, &sp, &law);
    cfg.deadband_compensation = 0.8;
    assert_int_equal(sdre_controller_init(&ctl2, &cfg), SDRE_OK);
    sdre_controller_step(&ctl2, &f->hal, 0.0, &sp, &comp);
    assert_true(law.u_unlimited_V > cfg.deadband_blend_V);
    ASSERT_CLOSE(comp.u_unlimited_V, law.u_unlimited_V + 0.8 * (0.43 - 0.01) / 0.49, 1e-12, 0.0);
    /* the other direction uses the lower edge */
    sp.position_m = 0.0095;
    sdre_controller_step(&f->ctl, &f->hal, 0.001, &sp, &law);
    sdre_controller_step(&ctl2, &f->hal, 0.001, &sp, &comp);
    assert_true(law.u_unlimited_V < -cfg.deadband_blend_V);
    ASSERT_CLOSE(comp.u_unlimited_V, law.u_unlimited_V + 0.8 * (-0.21 - 0.01) / 0.49, 1e-12, 0.0);
    cfg.deadband_compensation = 1.5;
    assert_int_equal(sdre_controller_init(&ctl2, &cfg), SDRE_INVALID_INPUT);
    cfg.deadband_compensation = 0.5;
    cfg.deadband_blend_V = 0.0;
    assert_int_equal(sdre_controller_init(&ctl2, &cfg), SDRE_INVALID_INPUT);
}

static void test_config_validation(void **state)
{
    sdre_controller ctl;
    sdre_controller_config cfg;
    (void)state;
    sdre_controller_config_default(&cfg);
    cfg.r = 0.0;
    assert_int_equal(sdre_controller_init(&ctl, &cfg), SDRE_INVALID_INPUT);
    sdre_controller_config_default(&cfg);
    cfg.spool_filter_hz = 600.0; /* above Nyquist of 1 kHz */
    assert_int_equal(sdre_controller_init(&ctl, &cfg), SDRE_INVALID_INPUT);
    sdre_controller_config_default(&cfg);
    cfg.valve_safe_V = 11.0;
    assert_int_equal(sdre_controller_init(&ctl, &cfg), SDRE_INVALID_INPUT);
    sdre_controller_config_default(&cfg);
    cfg.position.adc_max_V = cfg.position.adc_min_V;
    assert_int_equal(sdre_controller_init(&ctl, &cfg), SDRE_INVALID_INPUT);
    sdre_controller_config_default(&cfg);
    cfg.nominal_state[SDRE_X_VE] = 0.1; /* dead band: no initial gain */
    assert_int_equal(sdre_controller_init(&ctl, &cfg), SDRE_NOT_STABILIZABLE);
    assert_int_equal(sdre_controller_init(NULL, &cfg), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_controller_init(&ctl, NULL), SDRE_INVALID_INPUT);
    /* the supervisor's fields */
    sdre_controller_config_default(&cfg);
    cfg.following_error_action = (sdre_fault_action)5;
    assert_int_equal(sdre_controller_init(&ctl, &cfg), SDRE_INVALID_INPUT);
    sdre_controller_config_default(&cfg);
    cfg.residual_rel = 1.0;
    assert_int_equal(sdre_controller_init(&ctl, &cfg), SDRE_INVALID_INPUT);
    sdre_controller_config_default(&cfg);
    cfg.residual_block_ticks = 0u;
    assert_int_equal(sdre_controller_init(&ctl, &cfg), SDRE_INVALID_INPUT);
    sdre_controller_config_default(&cfg);
    cfg.load_pressure_limit_Pa = -1.0;
    assert_int_equal(sdre_controller_init(&ctl, &cfg), SDRE_INVALID_INPUT);
    sdre_controller_config_default(&cfg);
    cfg.stop_deceleration_m_s2 = 0.0;
    assert_int_equal(sdre_controller_init(&ctl, &cfg), SDRE_INVALID_INPUT);
    sdre_controller_config_default(&cfg);
    cfg.command_slew_V_per_s = (double)NAN;
    assert_int_equal(sdre_controller_init(&ctl, &cfg), SDRE_INVALID_INPUT);
    sdre_controller_config_default(&cfg);
    cfg.startup_speed_m_s = -0.1;
    assert_int_equal(sdre_controller_init(&ctl, &cfg), SDRE_INVALID_INPUT);
}

static void test_report_of_a_safe_tick(void **state)
{
    /* A tick that ends safe reports the readings it got, the demand, and the state and gain it
     * started from; the command in the report is the safe one. */
    fixture *f = (fixture *)*state;
    sdre_tick_report rep;
    sdre_setpoint sp = {0.015, 0.0, 0.0, 0.0, 0.0, 0.0};
    double last_state[5], last_gain[5];
    run_ticks(f, 5, 0.0, &sp);
    memcpy(last_state, f->ctl.state, sizeof last_state);
    memcpy(last_gain, f->ctl.gain, sizeof last_gain);
    f->dbl.in.pressure_b_V = (double)NAN;
    assert_int_equal(sdre_controller_step(&f->ctl, &f->hal, 0.005, &sp, &rep), SDRE_TICK_SAFE);
    assert_true(rep.time_s == 0.005);
    ASSERT_CLOSE(rep.position_m, 0.01, 1e-15, 0.0);
    ASSERT_CLOSE(rep.pressure_a_Pa, 3.5e6, 1e-15, 0.0);
    assert_true(rep.pressure_b_Pa == 0.0); /* the invalid reading */
    assert_true(rep.spool_V == 2.0);
    assert_memory_equal(rep.state, last_state, sizeof last_state);
    assert_memory_equal(rep.gain, last_gain, sizeof last_gain);
    assert_true(rep.reference[SDRE_X_Y] == 0.015 && rep.reference[SDRE_X_YDOT] == 0.0);
    assert_true(rep.u_V == f->cfg.valve_safe_V && rep.u_unlimited_V == f->cfg.valve_safe_V);
    assert_int_equal(rep.gain_status, SDRE_NOT_STABILIZABLE);
    assert_int_equal(rep.faults, SDRE_FAULT_PRESSURE_B);
    assert_int_equal(rep.outcome, SDRE_TICK_SAFE);
    assert_false(rep.saturated);
}

/* The field of the report still holds the fill pattern: not written by the tick. */
#define ASSERT_WRITTEN(rep, field)                                                                 \
    do {                                                                                           \
        unsigned char pattern_[sizeof((rep).field)];                                               \
        memset(pattern_, 0x5a, sizeof pattern_);                                                   \
        if (memcmp(&(rep).field, pattern_, sizeof pattern_) == 0) {                                \
            fail_msg("report field %s not written", #field);                                       \
        }                                                                                          \
    } while (0)

static void assert_report_written(const sdre_tick_report *r)
{
    int i;
    ASSERT_WRITTEN(*r, time_s);
    ASSERT_WRITTEN(*r, position_m);
    ASSERT_WRITTEN(*r, pressure_a_Pa);
    ASSERT_WRITTEN(*r, pressure_b_Pa);
    ASSERT_WRITTEN(*r, spool_V);
    for (i = 0; i < SDRE_MODEL_N; ++i) {
        ASSERT_WRITTEN(*r, state[i]);
        ASSERT_WRITTEN(*r, reference[i]);
        ASSERT_WRITTEN(*r, gain[i]);
    }
    ASSERT_WRITTEN(*r, u_unlimited_V);
    ASSERT_WRITTEN(*r, u_V);
    ASSERT_WRITTEN(*r, gain_status);
    ASSERT_WRITTEN(*r, faults);
    ASSERT_WRITTEN(*r, outcome);
    ASSERT_WRITTEN(*r, saturated);
    ASSERT_WRITTEN(*r, action);
    ASSERT_WRITTEN(*r, phase);
    ASSERT_WRITTEN(*r, position_residual_m[0]);
    ASSERT_WRITTEN(*r, position_residual_m[1]);
    ASSERT_WRITTEN(*r, specimen_force_estimate_N);
}

static void test_report_fully_written(void **state)
{
    /* The tick writes every field of the report, on a closed-loop tick and on a safe one: the
     * caller's buffer, filled with a pattern, keeps none of it (the report has no memset). */
    fixture *f = (fixture *)*state;
    sdre_tick_report rep;
    sdre_setpoint sp = {0.015, 0.0, 0.0, 0.0, 0.0, 0.0};
    memset(&rep, 0x5a, sizeof rep);
    assert_int_not_equal(sdre_controller_step(&f->ctl, &f->hal, 0.0, &sp, &rep), SDRE_TICK_SAFE);
    assert_report_written(&rep);
    f->dbl.in.pressure_b_V = (double)NAN;
    memset(&rep, 0x5a, sizeof rep);
    assert_int_equal(sdre_controller_step(&f->ctl, &f->hal, 0.001, &sp, &rep), SDRE_TICK_SAFE);
    assert_report_written(&rep);
}

static void test_non_finite_command(void **state)
{
    /* A held gain that overflows the command (injected: no valid configuration produces one)
     * latches SDRE_FAULT_COMMAND and the safe command goes out instead. */
    fixture *f = (fixture *)*state;
    sdre_tick_report rep;
    set_readings(&f->dbl, 0.0, 1e6, 0.2); /* dead band: the gain is held */
    f->ctl.gain[SDRE_X_PL] = 1e308;
    assert_int_equal(sdre_controller_step(&f->ctl, &f->hal, 0.0, NULL, &rep), SDRE_TICK_SAFE);
    assert_int_equal(rep.faults, SDRE_FAULT_COMMAND);
    assert_true(f->dbl.last_out.valve_V == f->cfg.valve_safe_V && f->dbl.last_out.valve_enable);
    assert_true(rep.u_V == f->cfg.valve_safe_V);
    assert_int_equal(f->ctl.gain_holds, 1);
    assert_int_equal(f->ctl.fault_ticks, 1);
}

static void test_startup_sequence(void **state)
{
    /* Default start-up: hold the measured 10 mm for 20 ms, then close the 10 mm to the setpoint
     * at 0.05 m/s (200 ticks of 50 um), then follow; the reference never jumps. */
    fixture *f = (fixture *)*state;
    sdre_tick_report rep;
    const sdre_setpoint sp = {0.02, 0.0, 0.0, 0.0, 0.0, 0.0};
    double last = 0.01;
    int k;
    sdre_controller_config_default(&f->cfg);
    f->cfg.frozen_ticks = 0u; /* constant readings */
    reinit(f);
    set_readings(&f->dbl, 0.01, 1e6, 0.3); /* spool in the dead band: no flow, no residual */
    for (k = 0; k < 20; ++k) {
        assert_int_not_equal(sdre_controller_step(&f->ctl, &f->hal, 1e-3 * k, &sp, &rep),
                             SDRE_TICK_SAFE);
        ASSERT_CLOSE(rep.reference[SDRE_X_Y], 0.01, 1e-12, 0.0);
        assert_true(rep.reference[SDRE_X_YDOT] == 0.0);
        assert_true(f->dbl.last_out.valve_enable);
    }
    for (k = 20; k < 221; ++k) {
        sdre_controller_step(&f->ctl, &f->hal, 1e-3 * k, &sp, &rep);
        ASSERT_CLOSE(rep.reference[SDRE_X_Y], 0.01 + 5e-5 * (k - 20), 1e-9, 1e-3);
        assert_true(fabs(rep.reference[SDRE_X_Y] - last) <= 5e-5 + 1e-12);
        last = rep.reference[SDRE_X_Y];
    }
    sdre_controller_step(&f->ctl, &f->hal, 0.221, &sp, &rep);
    assert_int_equal(rep.phase, SDRE_PHASE_FOLLOW);
    assert_true(rep.reference[SDRE_X_Y] == 0.02 && rep.reference[SDRE_X_YDOT] == 0.0);
    assert_int_equal(rep.faults, 0u);
}

static void test_reset_keeps_present_causes(void **state)
{
    fixture *f = (fixture *)*state;
    sdre_tick_report rep;
    uint32_t remaining = 0u;
    const uint32_t all_frozen = SDRE_FAULT_POSITION_FROZEN | SDRE_FAULT_PRESSURE_A_FROZEN |
                                SDRE_FAULT_PRESSURE_B_FROZEN | SDRE_FAULT_SPOOL_FROZEN;
    int k;
    f->cfg.frozen_ticks = 10u;
    reinit(f);
    set_readings(&f->dbl, 0.01, 1e6, 0.3);
    for (k = 0; k < 10; ++k) {
        assert_int_not_equal(sdre_controller_step(&f->ctl, &f->hal, 1e-3 * k, NULL, &rep),
                             SDRE_TICK_SAFE);
    }
    /* the 11th identical reading: every channel frozen, safe */
    assert_int_equal(sdre_controller_step(&f->ctl, &f->hal, 0.010, NULL, &rep), SDRE_TICK_SAFE);
    assert_int_equal(rep.faults, all_frozen);
    /* still frozen: the reset keeps all four */
    assert_false(sdre_controller_reset(&f->ctl, &remaining));
    assert_int_equal(remaining, all_frozen);
    /* the position comes alive (one LSB = 6.1 um): only its bit clears */
    set_readings(&f->dbl, 0.01 + 6.2e-6, 1e6, 0.3);
    assert_int_equal(sdre_controller_step(&f->ctl, &f->hal, 0.011, NULL, &rep), SDRE_TICK_SAFE);
    assert_false(sdre_controller_reset(&f->ctl, &remaining));
    assert_int_equal(remaining, all_frozen & ~(uint32_t)SDRE_FAULT_POSITION_FROZEN);
    assert_int_equal(f->ctl.faults_latched, remaining);
    /* all alive: cleared, and the start-up sequence begins again (hold the measured position) */
    set_readings(&f->dbl, 0.01, 1.01e6, 0.31);
    assert_int_equal(sdre_controller_step(&f->ctl, &f->hal, 0.012, NULL, &rep), SDRE_TICK_SAFE);
    assert_true(sdre_controller_reset(&f->ctl, &remaining));
    assert_int_equal(remaining, 0u);
    assert_int_equal(f->ctl.sup.phase, SDRE_PHASE_STARTUP_HOLD);
    assert_int_not_equal(sdre_controller_step(&f->ctl, &f->hal, 0.013, NULL, &rep),
                         SDRE_TICK_SAFE);
    /* the E-stop: kept while pressed, cleared once released */
    f->dbl.in.estop_pressed = true;
    assert_int_equal(sdre_controller_step(&f->ctl, &f->hal, 0.014, NULL, &rep), SDRE_TICK_SAFE);
    assert_false(f->dbl.last_out.valve_enable);
    assert_false(sdre_controller_reset(&f->ctl, &remaining));
    assert_true((remaining & SDRE_FAULT_ESTOP) != 0u);
    f->dbl.in.estop_pressed = false;
    set_readings(&f->dbl, 0.01 + 6.2e-6, 1e6, 0.3);
    sdre_controller_step(&f->ctl, &f->hal, 0.015, NULL, &rep);
    assert_true(sdre_controller_reset(&f->ctl, &remaining));
    assert_true(sdre_controller_reset(&f->ctl, NULL)); /* nothing latched: true */
    assert_false(sdre_controller_reset(NULL, &remaining));
    assert_int_equal(remaining, 0xFFFFFFFFu);
}

/* Run the fixture with a following-error detector of 5 mm over 3 ticks and action @p action
 * against a setpoint 40 mm away; returns the report of the 5th tick. */
static sdre_tick_outcome following_error_run(fixture *f, sdre_fault_action action,
                                             const sdre_setpoint *sp, sdre_tick_report *rep)
{
    sdre_tick_outcome out = SDRE_TICK_SAFE;
    int k;
    f->cfg.following_error_m = 0.005;
    f->cfg.following_error_ticks = 3u;
    f->cfg.following_error_action = action;
    reinit(f);
    set_readings(&f->dbl, 0.01, 1e6, 0.3);
    for (k = 0; k < 5; ++k) {
        out = sdre_controller_step(&f->ctl, &f->hal, 1e-3 * k, sp, rep);
        assert_int_equal(rep->faults != 0u, k >= 2); /* the 3rd tick latches */
    }
    return out;
}

static void test_limit_actions(void **state)
{
    fixture *f = (fixture *)*state;
    sdre_tick_report rep;
    sdre_setpoint sp = {0.05, 0.0, 0.0, 0.0, 0.0, 0.0};
    int k;
    /* INDICATE: latched and reported, the loop follows the setpoint */
    assert_int_not_equal(following_error_run(f, SDRE_ACTION_INDICATE, &sp, &rep), SDRE_TICK_SAFE);
    assert_int_equal(rep.faults, SDRE_FAULT_FOLLOWING_ERROR);
    assert_int_equal(rep.action, SDRE_ACTION_INDICATE);
    assert_true(rep.reference[SDRE_X_Y] == 0.05);
    /* HOLD: the loop holds the position estimated when it latched (the constant 10 mm) */
    assert_int_not_equal(following_error_run(f, SDRE_ACTION_HOLD, &sp, &rep), SDRE_TICK_SAFE);
    assert_int_equal(rep.action, SDRE_ACTION_HOLD);
    assert_int_equal(rep.phase, SDRE_PHASE_HOLD);
    ASSERT_CLOSE(rep.reference[SDRE_X_Y], 0.01, 1e-12, 0.0);
    assert_true(f->dbl.last_out.valve_enable);
    /* VALVE_OFF: the safe command, the enable dropped */
    assert_int_equal(following_error_run(f, SDRE_ACTION_VALVE_OFF, &sp, &rep), SDRE_TICK_SAFE);
    assert_false(f->dbl.last_out.valve_enable);
    assert_true(f->dbl.last_out.valve_V == f->cfg.valve_safe_V);
    /* STOP on a ramp at 0.1 m/s: the reference decelerates at 2 m/s^2 from where it was */
    sp.velocity_m_s = 0.1;
    assert_int_not_equal(following_error_run(f, SDRE_ACTION_STOP, &sp, &rep), SDRE_TICK_SAFE);
    assert_int_equal(rep.phase, SDRE_PHASE_STOP);
    ASSERT_CLOSE(rep.reference[SDRE_X_YDOT], 0.1 - 2 * 2e-3, 1e-9, 0.0); /* 2nd stop tick */
    for (k = 5; k < 60; ++k) {
        sdre_controller_step(&f->ctl, &f->hal, 1e-3 * k, &sp, &rep);
    }
    assert_true(rep.reference[SDRE_X_YDOT] == 0.0);
    /* v^2 / (2 a) = 2.5 mm beyond the setpoint's 50 mm */
    ASSERT_CLOSE(rep.reference[SDRE_X_Y], 0.05 + 0.0025, 1e-6, 0.0);
    /* a reset once the error has gone: the error is the held reference's, 42.5 mm, so it stays */
    assert_false(sdre_controller_reset(&f->ctl, NULL));
    /* the command-limit detector (INDICATE by default) on a saturating command */
    assert_int_equal(setup(state), 0);
    f = (fixture *)*state;
    f->cfg.command_limit_V = 5.0;
    f->cfg.command_limit_ticks = 3u;
    reinit(f);
    sp.position_m = 0.15;
    sp.velocity_m_s = 0.0;
    for (k = 0; k < 3; ++k) {
        assert_int_not_equal(sdre_controller_step(&f->ctl, &f->hal, 1e-3 * k, &sp, &rep),
                             SDRE_TICK_SAFE);
    }
    assert_int_equal(rep.faults, SDRE_FAULT_COMMAND_LIMIT);
    assert_true(rep.u_V == 10.0); /* the loop goes on */
}

static void test_slew_limited_command(void **state)
{
    /* 1000 V/s: a setpoint step moves the command by at most 1 V per tick */
    fixture *f = (fixture *)*state;
    sdre_tick_report rep;
    sdre_setpoint sp = {0.01, 0.0, 0.0, 0.0, 0.0, 0.0};
    double last;
    int k;
    f->cfg.command_slew_V_per_s = 1000.0;
    reinit(f);
    set_readings(&f->dbl, 0.01, 0.0, 0.3);
    sdre_controller_step(&f->ctl, &f->hal, 0.0, &sp, &rep);
    last = rep.u_V;
    sp.position_m = 0.02; /* 10 mm x 1000 V/m */
    for (k = 1; k < 5; ++k) {
        sdre_controller_step(&f->ctl, &f->hal, 1e-3 * k, &sp, &rep);
        ASSERT_CLOSE(rep.u_V, last + 1.0, 1e-12, 0.0);
        assert_true(f->dbl.last_out.valve_V == rep.u_V);
        last = rep.u_V;
    }
    assert_true(rep.u_unlimited_V > last + 1.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_control_law, setup),
        cmocka_unit_test_setup(test_saturation, setup),
        cmocka_unit_test_setup(test_gain_hold_in_dead_band, setup),
        cmocka_unit_test_setup(test_velocity_estimate_of_a_ramp, setup),
        cmocka_unit_test_setup(test_sensor_faults, setup),
        cmocka_unit_test_setup(test_system_faults, setup),
        cmocka_unit_test_setup(test_frozen_position_sensor, setup),
        cmocka_unit_test_setup(test_deadband_compensation, setup),
        cmocka_unit_test_setup(test_report_of_a_safe_tick, setup),
        cmocka_unit_test_setup(test_report_fully_written, setup),
        cmocka_unit_test_setup(test_non_finite_command, setup),
        cmocka_unit_test(test_config_validation),
        cmocka_unit_test_setup(test_startup_sequence, setup),
        cmocka_unit_test_setup(test_reset_keeps_present_causes, setup),
        cmocka_unit_test_setup(test_limit_actions, setup),
        cmocka_unit_test_setup(test_slew_limited_command, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
