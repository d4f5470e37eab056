/* Supervisor: the time check (equal stamps are a fault), the E-stop, the stroke limit, the
 * frozen-position plausibility run against the model's flow speed in closed form, and the
 * choice between the law's command and the safe one. */
#include "test_util.h"
#include "sdre_supervisor.h"

#include <string.h>

static void test_time_must_increase(void **state)
{
    bool has_time = false;
    double last = -1.0;
    (void)state;
    /* not finite: a fault even as the first time, and nothing is remembered */
    assert_int_equal(sdre_supervisor_check_time((double)NAN, &has_time, &last), SDRE_FAULT_TIME);
    assert_int_equal(sdre_supervisor_check_time((double)INFINITY, &has_time, &last),
                     SDRE_FAULT_TIME);
    assert_false(has_time);
    assert_true(last == -1.0);
    /* any finite first time is accepted, also one before the memory's old content */
    assert_int_equal(sdre_supervisor_check_time(-5.0, &has_time, &last), 0u);
    assert_true(has_time && last == -5.0);
    assert_int_equal(sdre_supervisor_check_time(0.001, &has_time, &last), 0u);
    assert_true(last == 0.001);
    /* equal time stamps latch the time fault; the memory keeps the last accepted time */
    assert_int_equal(sdre_supervisor_check_time(0.001, &has_time, &last), SDRE_FAULT_TIME);
    assert_true(last == 0.001);
    assert_int_equal(sdre_supervisor_check_time(0.0005, &has_time, &last), SDRE_FAULT_TIME);
    assert_int_equal(sdre_supervisor_check_time(-(double)INFINITY, &has_time, &last),
                     SDRE_FAULT_TIME);
    /* the smallest step forward is enough */
    assert_int_equal(sdre_supervisor_check_time(nextafter(0.001, 1.0), &has_time, &last), 0u);
    assert_true(last == nextafter(0.001, 1.0));
}

static void test_estop(void **state)
{
    sdre_measurement m;
    (void)state;
    memset(&m, 0, sizeof m);
    assert_int_equal(sdre_supervisor_check_estop(&m), 0u);
    m.estop_pressed = true;
    assert_int_equal(sdre_supervisor_check_estop(&m), SDRE_FAULT_ESTOP);
}

static void test_stroke_limit(void **state)
{
    sdre_controller_config cfg;
    double x[SDRE_MODEL_N] = {0.0, 0.0, 0.0, 0.0, 0.2}; /* spool in the dead band: no flow */
    uint32_t run = 0u;
    (void)state;
    sdre_controller_config_default(&cfg);
    cfg.stroke_limit_m = 0.125;
    x[SDRE_X_Y] = 0.125; /* the limit itself is inside */
    assert_int_equal(sdre_supervisor_check_state(&cfg, x, &run), 0u);
    x[SDRE_X_Y] = -0.125;
    assert_int_equal(sdre_supervisor_check_state(&cfg, x, &run), 0u);
    x[SDRE_X_Y] = nextafter(0.125, 1.0);
    assert_int_equal(sdre_supervisor_check_state(&cfg, x, &run), SDRE_FAULT_STROKE_LIMIT);
    x[SDRE_X_Y] = -0.13;
    assert_int_equal(sdre_supervisor_check_state(&cfg, x, &run), SDRE_FAULT_STROKE_LIMIT);
}

/* The model's flow speed Q_L / A_p = k_q (ve - v_ep) sqrt(P_s - |P_L|) / A_p for ve > v_ep. */
static double flow_speed(const sdre_model_params *m, double ve, double pl)
{
    return m->flow_gain_pos * (ve - m->deadband_pos_V) * sqrt(m->supply_pressure_Pa - fabs(pl)) /
           m->piston_area_m2;
}

static void test_frozen_position_run(void **state)
{
    sdre_controller_config cfg;
    const sdre_model_params *m;
    double x[SDRE_MODEL_N] = {0.0, 0.01, 1e6, 0.0, 2.0};
    double speed;
    uint32_t run = 0u, k;
    (void)state;
    sdre_controller_config_default(&cfg);
    m = &cfg.model;
    cfg.plausibility_ticks = 7u;
    speed = flow_speed(m, x[SDRE_X_VE], x[SDRE_X_PL]);
    ASSERT_CLOSE(speed, 6.15e-7 * 1.57 * sqrt(5e6) / 0.01, 1e-12, 0.0); /* 0.216 m/s */
    assert_true(speed > cfg.plausibility_speed_m_s);
    /* |ydot| just below ratio x speed is evidence: the fault after exactly 7 ticks */
    x[SDRE_X_YDOT] = -0.999 * cfg.plausibility_ratio * speed;
    for (k = 1; k < 7u; ++k) {
        assert_int_equal(sdre_supervisor_check_state(&cfg, x, &run), 0u);
        assert_int_equal(run, k);
    }
    assert_int_equal(sdre_supervisor_check_state(&cfg, x, &run), SDRE_FAULT_POSITION_PLAUSIBILITY);
    assert_int_equal(run, 7u);
    assert_int_equal(sdre_supervisor_check_state(&cfg, x, &run), SDRE_FAULT_POSITION_PLAUSIBILITY);
    assert_int_equal(run, 7u); /* capped */
    /* a cleared fault (the controller resets the run) re-latches only after 7 ticks again */
    run = 0u;
    for (k = 1; k < 7u; ++k) {
        assert_int_equal(sdre_supervisor_check_state(&cfg, x, &run), 0u);
    }
    assert_int_equal(sdre_supervisor_check_state(&cfg, x, &run), SDRE_FAULT_POSITION_PLAUSIBILITY);
    /* one tick that moves just above ratio x speed ends the run */
    x[SDRE_X_YDOT] = 1.001 * cfg.plausibility_ratio * speed;
    assert_int_equal(sdre_supervisor_check_state(&cfg, x, &run), 0u);
    assert_int_equal(run, 0u);
    /* negative flow (ve < v_en) is seen as well */
    x[SDRE_X_VE] = -2.0;
    x[SDRE_X_YDOT] = 0.0;
    assert_int_equal(sdre_supervisor_check_state(&cfg, x, &run), 0u);
    assert_int_equal(run, 1u);
    /* inside the dead band there is no flow: plausible */
    x[SDRE_X_VE] = 0.3;
    assert_int_equal(sdre_supervisor_check_state(&cfg, x, &run), 0u);
    assert_int_equal(run, 0u);
    /* at P_L = +/-P_s there is no flow either */
    x[SDRE_X_VE] = 2.0;
    x[SDRE_X_PL] = m->supply_pressure_Pa;
    assert_int_equal(sdre_supervisor_check_state(&cfg, x, &run), 0u);
    assert_int_equal(run, 0u);
}

static void test_plausibility_disabled(void **state)
{
    sdre_controller_config cfg;
    const double x[SDRE_MODEL_N] = {0.0, 0.01, 1e6, 0.0, 2.0};
    uint32_t run = 3u, k;
    (void)state;
    sdre_controller_config_default(&cfg);
    cfg.plausibility_ticks = 0u;
    for (k = 0; k < 200u; ++k) {
        assert_int_equal(sdre_supervisor_check_state(&cfg, x, &run), 0u);
    }
    assert_int_equal(run, 3u); /* left as it is */
    sdre_controller_config_default(&cfg);
    cfg.plausibility_speed_m_s = 0.0;
    for (k = 0; k < 200u; ++k) {
        assert_int_equal(sdre_supervisor_check_state(&cfg, x, &run), 0u);
    }
}

static void test_outputs(void **state)
{
    sdre_controller_config cfg;
    sdre_law_output law;
    sdre_hal_outputs out;
    (void)state;
    sdre_controller_config_default(&cfg);
    memset(&law, 0, sizeof law);
    law.u_V = 3.25;
    law.gain_status = SDRE_OK;
    assert_int_equal(sdre_supervisor_outputs(&cfg, 0u, &law, &out), SDRE_TICK_CONTROL);
    assert_true(out.valve_V == 3.25 && out.valve_enable);
    law.gain_status = SDRE_NOT_STABILIZABLE;
    assert_int_equal(sdre_supervisor_outputs(&cfg, 0u, &law, &out), SDRE_TICK_HELD_GAIN);
    assert_true(out.valve_V == 3.25 && out.valve_enable);
    law.gain_status = SDRE_NO_CONVERGENCE;
    assert_int_equal(sdre_supervisor_outputs(&cfg, 0u, &law, &out), SDRE_TICK_HELD_GAIN);
    /* any latched fault: the safe command -v_e0/k_e, spool centred, valve still enabled */
    assert_int_equal(sdre_supervisor_outputs(&cfg, SDRE_FAULT_PRESSURE_B, &law, &out),
                     SDRE_TICK_SAFE);
    ASSERT_CLOSE(out.valve_V, -0.01 / 0.49, 1e-15, 0.0);
    assert_true(out.valve_enable);
    /* E-stop: safe command and the valve disabled */
    assert_int_equal(sdre_supervisor_outputs(&cfg, SDRE_FAULT_ESTOP | SDRE_FAULT_TIME, &law, &out),
                     SDRE_TICK_SAFE);
    assert_true(out.valve_V == cfg.valve_safe_V);
    assert_false(out.valve_enable);
    /* no law output: safe */
    assert_int_equal(sdre_supervisor_outputs(&cfg, 0u, NULL, &out), SDRE_TICK_SAFE);
    assert_true(out.valve_V == cfg.valve_safe_V && out.valve_enable);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_time_must_increase),
        cmocka_unit_test(test_estop),
        cmocka_unit_test(test_stroke_limit),
        cmocka_unit_test(test_frozen_position_run),
        cmocka_unit_test(test_plausibility_disabled),
        cmocka_unit_test(test_outputs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
