/* Supervisor: the time check (equal stamps are a fault), the E-stop, the stroke limit, the
 * frozen-position plausibility run against the model's flow speed in closed form, the frozen
 * readings, the position residual, the limits, the faults' actions and names, the reference
 * sequence (start-up, approach, hold, controlled stop), the slew limit and the choice between the
 * law's command and the safe one. */
#include "test_util.h"
#include "sdre_supervisor.h"
#include "test_measurement.h"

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
    assert_int_equal(sdre_supervisor_outputs(&cfg, 0u, &law, NULL, &out), SDRE_TICK_CONTROL);
    assert_true(out.valve_V == 3.25 && out.valve_enable);
    law.gain_status = SDRE_NOT_STABILIZABLE;
    assert_int_equal(sdre_supervisor_outputs(&cfg, 0u, &law, NULL, &out), SDRE_TICK_HELD_GAIN);
    assert_true(out.valve_V == 3.25 && out.valve_enable);
    law.gain_status = SDRE_NO_CONVERGENCE;
    assert_int_equal(sdre_supervisor_outputs(&cfg, 0u, &law, NULL, &out), SDRE_TICK_HELD_GAIN);
    /* a sensor fault: the safe command -v_e0/k_e, spool centred, valve still enabled */
    assert_int_equal(sdre_supervisor_outputs(&cfg, SDRE_FAULT_PRESSURE_B, &law, NULL, &out),
                     SDRE_TICK_SAFE);
    ASSERT_CLOSE(out.valve_V, -0.01 / 0.49, 1e-15, 0.0);
    assert_true(out.valve_enable);
    /* E-stop: safe command and the valve disabled */
    assert_int_equal(
        sdre_supervisor_outputs(&cfg, SDRE_FAULT_ESTOP | SDRE_FAULT_TIME, &law, NULL, &out),
        SDRE_TICK_SAFE);
    assert_true(out.valve_V == cfg.valve_safe_V);
    assert_false(out.valve_enable);
    /* no law output: safe */
    assert_int_equal(sdre_supervisor_outputs(&cfg, 0u, NULL, NULL, &out), SDRE_TICK_SAFE);
    assert_true(out.valve_V == cfg.valve_safe_V && out.valve_enable);
    /* limit faults act as configured: INDICATE, HOLD and STOP keep the law's command */
    law.gain_status = SDRE_OK;
    cfg.following_error_action = SDRE_ACTION_INDICATE;
    cfg.command_limit_action = SDRE_ACTION_HOLD;
    cfg.stroke_limit_action = SDRE_ACTION_STOP;
    cfg.load_pressure_action = SDRE_ACTION_VALVE_OFF;
    assert_int_equal(sdre_supervisor_outputs(&cfg,
                                             SDRE_FAULT_FOLLOWING_ERROR | SDRE_FAULT_COMMAND_LIMIT |
                                                 SDRE_FAULT_STROKE_LIMIT,
                                             &law, NULL, &out),
                     SDRE_TICK_CONTROL);
    assert_true(out.valve_V == 3.25 && out.valve_enable);
    /* VALVE_OFF: safe command, enable off */
    assert_int_equal(sdre_supervisor_outputs(&cfg, SDRE_FAULT_LOAD_PRESSURE, &law, NULL, &out),
                     SDRE_TICK_SAFE);
    assert_true(out.valve_V == cfg.valve_safe_V && !out.valve_enable);
}

static void test_actions_and_names(void **state)
{
    sdre_controller_config cfg;
    uint32_t i;
    (void)state;
    sdre_controller_config_default(&cfg);
    /* measurement, HAL, time, setpoint and command faults: SAFE; the E-stop: VALVE_OFF */
    for (i = 0; i < SDRE_FAULT_COUNT; ++i) {
        const uint32_t bit = 1u << i;
        const sdre_fault_action a = sdre_fault_action_of(&cfg, bit);
        if (bit == SDRE_FAULT_ESTOP) {
            assert_int_equal(a, SDRE_ACTION_VALVE_OFF);
        } else if (bit == SDRE_FAULT_STROKE_LIMIT) {
            assert_int_equal(a, cfg.stroke_limit_action);
        } else if (bit == SDRE_FAULT_FOLLOWING_ERROR) {
            assert_int_equal(a, SDRE_ACTION_STOP);
        } else if (bit == SDRE_FAULT_LOAD_PRESSURE) {
            assert_int_equal(a, SDRE_ACTION_SAFE);
        } else if (bit == SDRE_FAULT_COMMAND_LIMIT) {
            assert_int_equal(a, SDRE_ACTION_INDICATE);
        } else {
            assert_int_equal(a, SDRE_ACTION_SAFE);
        }
        assert_string_not_equal(sdre_fault_name(bit), "unknown");
    }
    assert_string_equal(sdre_fault_name(SDRE_FAULT_POSITION_SENSOR), "position_sensor");
    assert_string_equal(sdre_fault_name(SDRE_FAULT_SPOOL_FROZEN), "spool_frozen");
    assert_string_equal(sdre_fault_name(SDRE_FAULT_COMMAND_LIMIT), "command_limit");
    assert_string_equal(sdre_fault_name(0u), "unknown");
    assert_string_equal(sdre_fault_name(3u), "unknown");
    assert_string_equal(sdre_fault_name(1u << SDRE_FAULT_COUNT), "unknown");
    assert_int_equal(sdre_fault_action_of(&cfg, 3u), SDRE_ACTION_SAFE);
    assert_int_equal(sdre_fault_action_of(NULL, SDRE_FAULT_COMMAND_LIMIT), SDRE_ACTION_SAFE);
    /* the worst of several */
    assert_int_equal(sdre_supervisor_action(&cfg, 0u), SDRE_ACTION_INDICATE);
    assert_int_equal(sdre_supervisor_action(&cfg, SDRE_FAULT_COMMAND_LIMIT), SDRE_ACTION_INDICATE);
    assert_int_equal(
        sdre_supervisor_action(&cfg, SDRE_FAULT_COMMAND_LIMIT | SDRE_FAULT_FOLLOWING_ERROR),
        SDRE_ACTION_STOP);
    assert_int_equal(sdre_supervisor_action(&cfg, SDRE_FAULT_FOLLOWING_ERROR |
                                                      SDRE_FAULT_SPOOL_FROZEN |
                                                      SDRE_FAULT_ESTOP),
                     SDRE_ACTION_VALVE_OFF);
}


static void test_frozen_readings(void **state)
{
    sdre_controller_config cfg;
    sdre_supervisor_state s;
    sdre_measurement m;
    /* half an LSB of a 16-bit +/-10 V ADC in each channel's unit */
    const double lsb_V = 20.0 / 65536.0;
    uint32_t k;
    (void)state;
    sdre_controller_config_default(&cfg);
    cfg.frozen_ticks = 10u;
    sdre_supervisor_restart(&cfg, &s);
    set_meas(&m, 0.01, 3e6, 2e6, 1.0);
    /* the priming tick and 9 more repeats: alive; the 10th repeat: all four frozen */
    for (k = 0; k < 10u; ++k) {
        assert_int_equal(sdre_supervisor_check_frozen(&cfg, &m, 0u, &s), 0u);
    }
    assert_int_equal(sdre_supervisor_check_frozen(&cfg, &m, 0u, &s),
                     SDRE_FAULT_POSITION_FROZEN | SDRE_FAULT_PRESSURE_A_FROZEN |
                         SDRE_FAULT_PRESSURE_B_FROZEN | SDRE_FAULT_SPOOL_FROZEN);
    /* one LSB of change brings a channel back at once; a quarter LSB does not */
    m.position_m += 0.02 * lsb_V;         /* 0.02 m/V */
    m.pressure_a_Pa += 4e6 * 0.25 * lsb_V; /* 4e6 Pa/V */
    assert_int_equal(sdre_supervisor_check_frozen(&cfg, &m, 0u, &s),
                     SDRE_FAULT_PRESSURE_A_FROZEN | SDRE_FAULT_PRESSURE_B_FROZEN |
                         SDRE_FAULT_SPOOL_FROZEN);
    assert_int_equal(s.frozen_run[SDRE_CHANNEL_POSITION], 0u);
    /* changes under half an LSB that add up: each is measured from the run's anchor */
    for (k = 0; k < 9u; ++k) {
        m.position_m += 0.02 * 0.12 * lsb_V;
        (void)sdre_supervisor_check_frozen(&cfg, &m, 0u, &s);
    }
    assert_int_equal(s.frozen_run[SDRE_CHANNEL_POSITION], 4u); /* re-anchored after 5 steps */
    /* an invalid reading restarts that channel's run (its own fault covers it) */
    assert_int_equal(sdre_supervisor_check_frozen(&cfg, &m, SDRE_FAULT_SPOOL_SENSOR, &s) &
                         SDRE_FAULT_SPOOL_FROZEN,
                     0u);
    assert_false(s.frozen_primed[SDRE_CHANNEL_SPOOL]);
    /* a failed read touches no run */
    assert_int_equal(sdre_supervisor_check_frozen(&cfg, &m, SDRE_FAULT_HAL_READ, &s), 0u);
    /* disabled */
    cfg.frozen_ticks = 0u;
    for (k = 0; k < 50u; ++k) {
        assert_int_equal(sdre_supervisor_check_frozen(&cfg, &m, 0u, &s), 0u);
    }
}

/* The residual's compressibility coefficient V_0 / (2 beta A_p) of the paper's model (m/Pa). */
#define SQUEEZE_M_PER_PA (0.004 / (2.0 * 1e9 * 0.01))

static void test_residual(void **state)
{
    sdre_controller_config cfg;
    sdre_supervisor_state s;
    sdre_measurement m;
    uint32_t k, fault_tick = 0u;
    double y;
    (void)state;
    sdre_controller_config_default(&cfg);
    /* at rest with the spool in the dead band: no flow, no residual, however long */
    sdre_supervisor_restart(&cfg, &s);
    set_meas(&m, 0.01, 3e6, 3e6, 0.2);
    for (k = 0; k < 3000u; ++k) {
        assert_int_equal(sdre_supervisor_check_residual(&cfg, &m, &s), 0u);
    }
    /* a jump of 1.2 mm at rest exceeds 1 mm + the noise allowance 0.17 mm: the block's end */
    m.position_m += 1.2e-3;
    for (k = 0; k < cfg.residual_block_ticks; ++k) {
        if (sdre_supervisor_check_residual(&cfg, &m, &s) != 0u) {
            break;
        }
    }
    assert_true(k < cfg.residual_block_ticks);
    ASSERT_CLOSE(s.residual_fast_m, 1.2e-3 - cfg.residual_noise_m, 1e-9, 0.0);
    /* ... a jump of 1.1 mm does not */
    sdre_supervisor_restart(&cfg, &s);
    set_meas(&m, 0.01, 3e6, 3e6, 0.2);
    for (k = 0; k < 100u; ++k) {
        (void)sdre_supervisor_check_residual(&cfg, &m, &s);
    }
    m.position_m += 1.1e-3;
    for (k = 0; k < 100u; ++k) {
        assert_int_equal(sdre_supervisor_check_residual(&cfg, &m, &s), 0u);
    }
    /* moving exactly at the model's flow speed k_q (ve - v_ep) sqrt(P_s - |P_L|) / A_p with the
     * spool at 2 V and P_L = 1 MPa: explained, for 3 s */
    sdre_supervisor_restart(&cfg, &s);
    y = -0.1;
    set_meas(&m, y, 3.5e6, 2.5e6, 2.0);
    for (k = 0; k < 3000u; ++k) {
        m.position_m = y + 1e-3 * k * 6.15e-7 * (2.0 - 0.43) * sqrt(5e6) / 0.01;
        assert_int_equal(sdre_supervisor_check_residual(&cfg, &m, &s), 0u);
    }
    /* a reading that does not move while the valve passes flow: 30 % below the least flow the
     * allowance explains, k_q (1 - 0.35) (ve - 1.35 v_ep), the residual grows 1 mm in
     * 1e-3 / (0.65 k_q (2 - 0.5805) sqrt(5e6) / 0.01) = 8.1 ms: the first block's end */
    sdre_supervisor_restart(&cfg, &s);
    set_meas(&m, 0.0, 3.5e6, 2.5e6, 2.0);
    for (k = 0; k < 100u; ++k) {
        if (sdre_supervisor_check_residual(&cfg, &m, &s) != 0u) {
            fault_tick = k;
            break;
        }
    }
    assert_int_equal(fault_tick, cfg.residual_block_ticks);
    /* a drift at rest: each 0.2 s block's residual is the drift's motion less the noise
     * allowance 0.17 mm, summed with forgetting lambda = exp(-0.2 / 1): 1 mm/s gives
     * 30 um per block, a sum that never passes 1 mm; 2 mm/s gives 0.23 mm per block, a sum
     * 0.23 (1 - lambda^n) / (1 - lambda) that passes 1 mm at the 8th block (n > 7.7) */
    sdre_supervisor_restart(&cfg, &s);
    set_meas(&m, 0.0, 3e6, 3e6, 0.2);
    for (k = 0; k < 4000u; ++k) {
        m.position_m = 0.001 * 1e-3 * k;
        assert_int_equal(sdre_supervisor_check_residual(&cfg, &m, &s), 0u);
    }
    sdre_supervisor_restart(&cfg, &s);
    fault_tick = 0u;
    for (k = 0; k < 4000u; ++k) {
        m.position_m = 0.002 * 1e-3 * k;
        if (sdre_supervisor_check_residual(&cfg, &m, &s) != 0u) {
            fault_tick = k;
            break;
        }
    }
    assert_int_equal(fault_tick, 8u * cfg.residual_drift_block_ticks);
    /* a load-pressure step the reading of position does not follow: V_0 / (2 beta A_p) dP_L of
     * squeeze, 2e-10 m/Pa x 1e6 Pa = 0.2 mm, inside the allowance; the sum is that much */
    sdre_supervisor_restart(&cfg, &s);
    set_meas(&m, 0.0, 3e6, 3e6, 0.2);
    for (k = 0; k < cfg.residual_block_ticks; ++k) {
        (void)sdre_supervisor_check_residual(&cfg, &m, &s);
    }
    m.pressure_a_Pa = 4e6;
    for (k = 0; k < cfg.residual_block_ticks; ++k) {
        assert_int_equal(sdre_supervisor_check_residual(&cfg, &m, &s), 0u);
    }
    ASSERT_CLOSE(s.residual_fast_m, SQUEEZE_M_PER_PA * 1e6 - cfg.residual_noise_m, 1e-9, 0.0);
    /* disabled */
    cfg.residual_abs_m = 0.0;
    m.position_m = 0.05;
    assert_int_equal(sdre_supervisor_check_residual(&cfg, &m, &s), 0u);
}

static void test_limits(void **state)
{
    sdre_controller_config cfg;
    sdre_supervisor_state s;
    sdre_measurement m;
    double x[SDRE_MODEL_N] = {0.0, 0.0, 0.0, 0.0, 1.0};
    uint32_t k;
    (void)state;
    sdre_controller_config_default(&cfg);
    sdre_supervisor_restart(&cfg, &s);
    /* following error beyond 25 mm for 100 ticks; the 100th tick latches */
    for (k = 1; k < cfg.following_error_ticks; ++k) {
        assert_int_equal(sdre_supervisor_check_limits(&cfg, x, -0.0251, &s), 0u);
    }
    assert_int_equal(sdre_supervisor_check_limits(&cfg, x, -0.0251, &s),
                     SDRE_FAULT_FOLLOWING_ERROR);
    /* the threshold itself is inside; the run restarts */
    assert_int_equal(sdre_supervisor_check_limits(&cfg, x, 0.025, &s), 0u);
    assert_int_equal(s.following_run, 0u);
    /* load pressure on the readings: |P_A - P_B| above 0.95 P_s for 20 ticks */
    set_meas(&m, 0.0, 5.8e6, 0.05e6, 1.0);
    for (k = 1; k < cfg.load_pressure_ticks; ++k) {
        assert_int_equal(sdre_supervisor_check_readings(&cfg, &m, 0u, &s), 0u);
    }
    assert_int_equal(sdre_supervisor_check_readings(&cfg, &m, 0u, &s), SDRE_FAULT_LOAD_PRESSURE);
    set_meas(&m, 0.0, 0.05e6, 5.8e6, 1.0); /* either sign */
    assert_int_equal(sdre_supervisor_check_readings(&cfg, &m, 0u, &s), SDRE_FAULT_LOAD_PRESSURE);
    /* an invalid pressure ends the run */
    assert_int_equal(sdre_supervisor_check_readings(&cfg, &m, SDRE_FAULT_PRESSURE_B, &s), 0u);
    assert_int_equal(s.pressure_run, 0u);
    /* the stroke on the raw position */
    set_meas(&m, nextafter(cfg.stroke_limit_m, 1.0), 3e6, 3e6, 1.0);
    assert_int_equal(sdre_supervisor_check_readings(&cfg, &m, 0u, &s), SDRE_FAULT_STROKE_LIMIT);
    m.position_m = -cfg.stroke_limit_m;
    assert_int_equal(sdre_supervisor_check_readings(&cfg, &m, 0u, &s), 0u);
    m.position_m = 0.195;
    assert_int_equal(sdre_supervisor_check_readings(&cfg, &m, SDRE_FAULT_POSITION_SENSOR, &s), 0u);
    /* command beyond 9.99 V for 500 ticks */
    for (k = 1; k < cfg.command_limit_ticks; ++k) {
        assert_int_equal(sdre_supervisor_check_command(&cfg, -12.0, &s), 0u);
    }
    assert_int_equal(sdre_supervisor_check_command(&cfg, -12.0, &s), SDRE_FAULT_COMMAND_LIMIT);
    assert_int_equal(sdre_supervisor_check_command(&cfg, 9.99, &s), 0u);
    /* disabled limits */
    cfg.following_error_m = 0.0;
    cfg.command_limit_V = 0.0;
    cfg.load_pressure_limit_Pa = 0.0;
    cfg.following_error_ticks = 1u;
    cfg.command_limit_ticks = 1u;
    cfg.load_pressure_ticks = 1u;
    set_meas(&m, 0.0, 5.8e6, 0.05e6, 1.0);
    assert_int_equal(sdre_supervisor_check_limits(&cfg, x, -1.0, &s), 0u);
    assert_int_equal(sdre_supervisor_check_command(&cfg, 50.0, &s), 0u);
    assert_int_equal(sdre_supervisor_check_readings(&cfg, &m, 0u, &s), 0u);
}

static void test_reference_sequence(void **state)
{
    sdre_controller_config cfg;
    sdre_supervisor_state s;
    sdre_setpoint sp, buf;
    const sdre_setpoint *r;
    double x[SDRE_MODEL_N] = {0.0, 0.01, 0.0, 0.0, 1.0};
    double last = 0.01;
    uint32_t k;
    (void)state;
    sdre_controller_config_default(&cfg);
    sdre_supervisor_restart(&cfg, &s);
    memset(&sp, 0, sizeof sp);
    sp.position_m = 0.03;
    /* start-up: hold the measured 10 mm for startup_hold_s (20 ticks) */
    for (k = 0; k < 20u; ++k) {
        r = sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, &sp, &s, &buf);
        assert_true(r == &buf && r->position_m == 0.01 && r->velocity_m_s == 0.0);
        x[SDRE_X_Y] = 0.011; /* the hold is taken once */
    }
    /* approach: the 20 mm offset closes at 0.05 m/s, 50 um per tick, 400 ticks, no jump */
    for (k = 0; k < 400u; ++k) {
        r = sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, &sp, &s, &buf);
        ASSERT_CLOSE(r->position_m, 0.01 + 5e-5 * k, 1e-9, 1e-3);
        ASSERT_CLOSE(r->velocity_m_s, 0.05, 1e-6, 0.0);
        assert_true(fabs(r->position_m - last) <= 5e-5 + 1e-12);
        last = r->position_m;
    }
    r = sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, &sp, &s, &buf);
    assert_int_equal(s.phase, SDRE_PHASE_FOLLOW);
    r = sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, &sp, &s, &buf);
    assert_true(r == &sp);
    /* HOLD: the estimated position when the action began */
    x[SDRE_X_Y] = 0.029;
    r = sdre_supervisor_reference(&cfg, SDRE_ACTION_HOLD, x, &sp, &s, &buf);
    x[SDRE_X_Y] = 0.05;
    r = sdre_supervisor_reference(&cfg, SDRE_ACTION_HOLD, x, &sp, &s, &buf);
    assert_true(r->position_m == 0.029 && r->velocity_m_s == 0.0 && s.phase == SDRE_PHASE_HOLD);
    /* STOP from 0.2 m/s at 2 m/s^2: 100 ticks to rest over v^2 / (2 a) = 10 mm, then a hold */
    sdre_supervisor_restart(&cfg, &s);
    sdre_supervisor_note_reference(&s, 0.0, 0.2);
    for (k = 1; k <= 100u; ++k) {
        r = sdre_supervisor_reference(&cfg, SDRE_ACTION_STOP, x, &sp, &s, &buf);
        ASSERT_CLOSE(r->velocity_m_s, 0.2 - 2e-3 * k, 1e-9, 1e-6);
        assert_true(k == 100u || r->acceleration_m_s2 == -2.0);
    }
    ASSERT_CLOSE(r->position_m, 0.01, 1e-9, 0.0);
    r = sdre_supervisor_reference(&cfg, SDRE_ACTION_STOP, x, &sp, &s, &buf);
    assert_true(r->velocity_m_s == 0.0 && r->acceleration_m_s2 == 0.0);
    ASSERT_CLOSE(r->position_m, 0.01, 1e-9, 0.0);
    /* the action clears: approach from the stop's position at once (no second hold) */
    sp.position_m = 0.0;
    r = sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, &sp, &s, &buf);
    assert_int_equal(s.phase, SDRE_PHASE_APPROACH);
    ASSERT_CLOSE(r->position_m, 0.01, 1e-9, 0.0);
    /* a setpoint beyond the stroke during the approach passes as it is (the demand rejects it,
     * the offset must not hide it) */
    sdre_supervisor_restart(&cfg, &s);
    cfg.startup_hold_s = 0.0;
    x[SDRE_X_Y] = 0.0;
    sp.position_m = 0.01;
    (void)sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, &sp, &s, &buf);
    assert_int_equal(s.phase, SDRE_PHASE_APPROACH);
    sp.position_m = 0.5;
    assert_true(sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, &sp, &s, &buf) == &sp);
    sp.position_m = 0.0;
    cfg.startup_hold_s = 0.02;
    /* a hold beyond the soft stroke holds at the limit */
    sdre_supervisor_restart(&cfg, &s);
    x[SDRE_X_Y] = 0.195;
    r = sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, &sp, &s, &buf);
    assert_true(r->position_m == cfg.stroke_limit_m);
    /* no approach configured: the setpoint as soon as the hold ends */
    cfg.startup_hold_s = 0.0;
    cfg.startup_speed_m_s = 0.0;
    sdre_supervisor_restart(&cfg, &s);
    assert_true(sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, &sp, &s, &buf) == &sp);
    /* SAFE: the setpoint passes (the law does not run) and the sequence waits */
    sdre_supervisor_restart(&cfg, &s);
    assert_true(sdre_supervisor_reference(&cfg, SDRE_ACTION_SAFE, x, &sp, &s, &buf) == &sp);
    assert_int_equal(s.phase, SDRE_PHASE_STARTUP_HOLD);
}

static void test_slew_limit(void **state)
{
    sdre_controller_config cfg;
    sdre_supervisor_state s;
    sdre_law_output law;
    sdre_hal_outputs out;
    (void)state;
    sdre_controller_config_default(&cfg);
    cfg.command_slew_V_per_s = 1000.0; /* 1 V per tick */
    sdre_supervisor_restart(&cfg, &s);
    memset(&law, 0, sizeof law);
    law.gain_status = SDRE_OK;
    law.u_V = 5.0;
    (void)sdre_supervisor_outputs(&cfg, 0u, &law, &s, &out);
    assert_true(out.valve_V == 5.0); /* the first command has no origin */
    law.u_V = -5.0;
    (void)sdre_supervisor_outputs(&cfg, 0u, &law, &s, &out);
    ASSERT_CLOSE(out.valve_V, 4.0, 1e-12, 0.0);
    (void)sdre_supervisor_outputs(&cfg, 0u, &law, &s, &out);
    ASSERT_CLOSE(out.valve_V, 3.0, 1e-12, 0.0);
    /* a safe tick; the law's command then ramps from the safe value */
    (void)sdre_supervisor_outputs(&cfg, SDRE_FAULT_TIME, &law, &s, &out);
    assert_true(out.valve_V == cfg.valve_safe_V);
    (void)sdre_supervisor_outputs(&cfg, 0u, &law, &s, &out);
    ASSERT_CLOSE(out.valve_V, cfg.valve_safe_V - 1.0, 1e-12, 0.0);
    /* off (0): the law's command as it is */
    cfg.command_slew_V_per_s = 0.0;
    law.u_V = 9.0;
    (void)sdre_supervisor_outputs(&cfg, 0u, &law, &s, &out);
    assert_true(out.valve_V == 9.0);
}

static void test_residual_forgetting(void **state)
{
    /* The long blocks' sum forgets by exp(-block / tau) per block (closed form, set once at
     * restart): a sum of 1 mm followed by one block at rest (spool in the dead band, no flow,
     * no motion: residual 0) is exp(-block / tau) mm after it. */
    sdre_controller_config cfg;
    sdre_supervisor_state s;
    sdre_measurement m;
    uint32_t k;
    double decay;
    (void)state;
    sdre_controller_config_default(&cfg);
    cfg.residual_slow_tau_s = 2.5;
    sdre_supervisor_restart(&cfg, &s);
    decay = exp(-(double)cfg.residual_drift_block_ticks * cfg.tick_s / 2.5);
    ASSERT_CLOSE(s.residual_slow_decay, decay, 1e-15, 0.0);
    assert_true(decay > 0.5 && decay < 0.99);
    set_meas(&m, 0.01, 3e6, 3e6, 0.2);
    (void)sdre_supervisor_check_residual(&cfg, &m, &s); /* primes */
    s.residual_slow_m = 1e-3;
    for (k = 0; k < cfg.residual_drift_block_ticks; ++k) {
        (void)sdre_supervisor_check_residual(&cfg, &m, &s);
    }
    ASSERT_CLOSE(s.residual_slow_m, 1e-3 * decay, 1e-12, 0.0);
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
        cmocka_unit_test(test_actions_and_names),
        cmocka_unit_test(test_frozen_readings),
        cmocka_unit_test(test_residual),
        cmocka_unit_test(test_residual_forgetting),
        cmocka_unit_test(test_limits),
        cmocka_unit_test(test_reference_sequence),
        cmocka_unit_test(test_slew_limit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
