/* The DS1103 program with the real sdre_controller on the RTLib1103 double: a rig at rest
 * with plausible readings, then an overrun, the E-stop, a sensor on its rail and the
 * commissioning excitation (aborted by a sensor fault). What is
 * checked is the contract between port and controller, read off the double's outputs. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "rtlib_double.h"
#include "sdre_ds1103_program.h"

static double safe_unit(void)
{
    /* The controller's safe command centres the spool: -v_e0 / k_e = -0.01 / 0.49 V. */
    return (-0.01 / 0.49) / 10.0;
}

/* Rig at rest: y = 0 (0 V), P_A = P_B = 3 MPa (0.75 V), spool slightly open (0.5 V). */
static int setup_running(void **state)
{
    (void)state;
    rtlib_double_reset();
    rtlib_double_set_digital_input(8u, 1);
    rtlib_double_set_adc(1u, 0.0);
    rtlib_double_set_adc(5u, 0.075);
    rtlib_double_set_adc(9u, 0.075);
    rtlib_double_set_adc(13u, 0.05);
    init();
    sdre_ds1103_program_start();
    /* The double's converter has no noise: a live channel would toggle, these do not. */
    sdre_ds1103_app.controller.cfg.frozen_ticks = 0u;
    return sdre_ds1103_app.state == SDRE_DS1103_RUNNING ? 0 : -1;
}

static void run_clean_ticks(unsigned long n)
{
    rtlib_double_log_clear();
    assert_int_equal(rtlib_double_fire(n), n);
    assert_int_equal(rtlib_double_count(RTLIB_CALL_DAC_STROBE), n);
    assert_int_equal(rtlib_double_count(RTLIB_CALL_ADC_START), n);
    assert_int_equal(sdre_ds1103_app.report.faults, 0u);
    assert_true(sdre_ds1103_app.outcome == SDRE_TICK_CONTROL ||
                sdre_ds1103_app.outcome == SDRE_TICK_HELD_GAIN);
    assert_true(isfinite(rtlib_double_dac_output(1u)));
    assert_int_equal(rtlib_double_digital_pin(0u), 1);
}

static void test_ds1103_real_start_and_ticks(void **state)
{
    double u;
    (void)state;
    assert_int_equal(sdre_ds1103_app.controller_init_status, SDRE_OK);
    run_clean_ticks(2000u);
    assert_int_equal(sdre_ds1103_app.controller.ticks, 2000u);
    assert_true(sdre_ds1103_app.controller.last_time_s == 1999.0 * 1e-3);
    assert_true(sdre_ds1103_app.report.time_s == 1999.0 * 1e-3);
    /* What reached the DAC is the controller's command, in units of 10 V. */
    u = sdre_ds1103_app.report.u_V;
    assert_true(rtlib_double_dac_output(1u) == u / 10.0);
    assert_true(u >= -10.0 && u <= 9.99969);
    assert_int_equal(rtlib_double_stale_reads(), 0);
}

static void test_ds1103_real_overrun(void **state)
{
    (void)state;
    run_clean_ticks(100u);
    rtlib_double_preempt_at(RTLIB_CALL_ADC_READ_CH, 3u);
    assert_int_equal(rtlib_double_fire(1u), 1);
    assert_true((sdre_ds1103_app.report.faults & SDRE_FAULT_OVERRUN) != 0u);
    assert_int_equal(sdre_ds1103_app.outcome, SDRE_TICK_SAFE);
    assert_true(fabs(rtlib_double_dac_output(1u) - safe_unit()) <= 1e-16);
    /* The controller keeps the valve powered on a fault; after an overrun the port drops it:
     * no further tick will come to control it. */
    assert_int_equal(rtlib_double_digital_pin(0u), 0);
    assert_int_equal(sdre_ds1103_app.state, SDRE_DS1103_OVERRUN);
    assert_int_equal(rtlib_double_fire(5u), 0);
}

static void test_ds1103_real_overrun_timer_continues(void **state)
{
    (void)state;
    rtlib_double_set_overrun_stops(0);
    run_clean_ticks(100u);
    rtlib_double_preempt_at(RTLIB_CALL_DAC_WRITE, 1u);
    assert_int_equal(rtlib_double_fire(1u), 1);
    assert_int_equal(rtlib_double_fire(50u), 50);
    assert_true((sdre_ds1103_app.controller.faults_latched & SDRE_FAULT_OVERRUN) != 0u);
    assert_int_equal(sdre_ds1103_app.outcome, SDRE_TICK_SAFE);
    sdre_ds1103_app.clear_faults_request = 1;
    assert_int_equal(rtlib_double_fire(5u), 5);
    assert_true((sdre_ds1103_app.controller.faults_latched & SDRE_FAULT_OVERRUN) != 0u);
    assert_true(fabs(rtlib_double_dac_output(1u) - safe_unit()) <= 1e-16);
    assert_int_equal(rtlib_double_digital_pin(0u), 0);
}

static void test_ds1103_real_estop(void **state)
{
    (void)state;
    run_clean_ticks(100u);
    rtlib_double_set_digital_input(8u, 0);
    assert_int_equal(rtlib_double_fire(1u), 1);
    assert_true((sdre_ds1103_app.report.faults & SDRE_FAULT_ESTOP) != 0u);
    assert_true(fabs(rtlib_double_dac_output(1u) - safe_unit()) <= 1e-16);
    assert_int_equal(rtlib_double_digital_pin(0u), 0);
    /* Released, the fault stays latched until the operator clears it. */
    rtlib_double_set_digital_input(8u, 1);
    assert_int_equal(rtlib_double_fire(10u), 10);
    assert_int_equal(sdre_ds1103_app.outcome, SDRE_TICK_SAFE);
    assert_int_equal(rtlib_double_digital_pin(0u), 0);
    sdre_ds1103_app.clear_faults_request = 1;
    run_clean_ticks(10u);
}

static void test_ds1103_real_sensor_on_rail(void **state)
{
    (void)state;
    run_clean_ticks(100u);
    rtlib_double_set_adc(1u, -1.0); /* -10 V: open wire or rail */
    assert_int_equal(rtlib_double_fire(1u), 1);
    assert_true((sdre_ds1103_app.report.faults & SDRE_FAULT_POSITION_SENSOR) != 0u);
    assert_true(fabs(rtlib_double_dac_output(1u) - safe_unit()) <= 1e-16);
    assert_int_equal(rtlib_double_digital_pin(0u), 1);
}

/* A commissioning excitation on the rig at rest, aborted by a sensor on its rail: the
 * controller latches the fault, the profile ends, the offset is gone and the controller
 * holds the measured position with the valve safe. */
static void test_ds1103_real_excitation_aborted_by_sensor_fault(void **state)
{
    sdre_excitation_segment *s = &sdre_ds1103_app.excitation_cfg.segment[0];
    unsigned long n;
    double max_offset = 0.0;
    (void)state;
    run_clean_ticks(100u);
    /* one command chirp after a 0.1 s hold */
    memset(&sdre_ds1103_app.excitation_cfg, 0, sizeof sdre_ds1103_app.excitation_cfg);
    sdre_ds1103_app.excitation_cfg.start_s = 0.1;
    sdre_ds1103_app.excitation_cfg.taper_s = 0.05;
    sdre_ds1103_app.excitation_cfg.segment_count = 1u;
    s->kind = SDRE_EXCITATION_COMMAND_CHIRP;
    s->duration_s = 5.0;
    s->amplitude = 0.5;
    s->f_start_hz = 2.0;
    s->f_end_hz = 20.0;
    s->max_excursion_m = 0.05;
    s->max_speed_m_s = 0.5;
    s->max_load_pressure_Pa = 2e7;
    sdre_ds1103_app.excitation_on = 1;
    for (n = 0u; n < 400u; ++n) {
        assert_int_equal(rtlib_double_fire(1u), 1);
        if (fabs(sdre_ds1103_app.controller.command_offset_V) > max_offset) {
            max_offset = fabs(sdre_ds1103_app.controller.command_offset_V);
        }
    }
    assert_int_equal(sdre_ds1103_app.excitation_state, SDRE_DS1103_EXCITATION_ACTIVE);
    assert_int_equal(sdre_ds1103_app.excitation_phase, SDRE_EXCITATION_RUNNING);
    assert_true(sdre_ds1103_app.excitation.cfg.start_s == 0.1 + 100.0 * 1e-3);
    assert_true(max_offset > 0.1);
    assert_true(sdre_ds1103_app.controller.command_offset_V != 0.0);
    assert_int_equal(sdre_ds1103_app.report.faults, 0u);

    rtlib_double_set_adc(1u, -1.0); /* -10 V: open wire or rail */
    assert_int_equal(rtlib_double_fire(1u), 1);
    assert_true((sdre_ds1103_app.report.faults & SDRE_FAULT_POSITION_SENSOR) != 0u);
    assert_int_equal(sdre_ds1103_app.excitation_phase, SDRE_EXCITATION_ABORTED);
    assert_true((sdre_ds1103_app.excitation_abort_reason & SDRE_EXCITATION_CONTROLLER_FAULT) !=
                0u);
    assert_true(sdre_ds1103_app.controller.command_offset_V == 0.0);
    assert_true(sdre_ds1103_app.command_offset_V == 0.0);
    assert_true(fabs(rtlib_double_dac_output(1u) - safe_unit()) <= 1e-16);
    /* The sensor back and the faults cleared: still no offset, no setpoint. */
    rtlib_double_set_adc(1u, 0.0);
    sdre_ds1103_app.clear_faults_request = 1;
    assert_int_equal(rtlib_double_fire(20u), 20);
    assert_int_equal(sdre_ds1103_app.holding_measured, 1);
    assert_true(sdre_ds1103_app.controller.command_offset_V == 0.0);
    assert_int_equal(sdre_ds1103_app.excitation_phase, SDRE_EXCITATION_ABORTED);
}

/* The default profile starts on the real controller and its first segment runs. */
static void test_ds1103_real_excitation_default_profile_starts(void **state)
{
    (void)state;
    sdre_ds1103_app.excitation_on = 1;
    assert_int_equal(rtlib_double_fire(1500u), 1500);
    assert_int_equal(sdre_ds1103_app.excitation_state, SDRE_DS1103_EXCITATION_ACTIVE);
    assert_int_equal(sdre_ds1103_app.excitation_init_status, SDRE_OK);
    assert_int_equal(sdre_ds1103_app.excitation_phase, SDRE_EXCITATION_RUNNING);
    assert_int_equal(sdre_ds1103_app.excitation_segment, 0u);
    assert_int_equal(sdre_ds1103_app.holding_measured, 0);
    assert_true(sdre_ds1103_app.setpoint.position_m != 0.0);
    /* the log row is the report's readings */
    assert_true(sdre_ds1103_app.log.time_s == 1499.0 * 1e-3);
    assert_true(sdre_ds1103_app.log.pa_meas_Pa == sdre_ds1103_app.report.pressure_a_Pa);
    assert_true(sdre_ds1103_app.log.u_V == sdre_ds1103_app.report.u_V);
    assert_int_equal(rtlib_double_count(RTLIB_CALL_HOST_SERVICE), 1500u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_ds1103_real_start_and_ticks, setup_running),
        cmocka_unit_test_setup(test_ds1103_real_overrun, setup_running),
        cmocka_unit_test_setup(test_ds1103_real_overrun_timer_continues, setup_running),
        cmocka_unit_test_setup(test_ds1103_real_estop, setup_running),
        cmocka_unit_test_setup(test_ds1103_real_sensor_on_rail, setup_running),
        cmocka_unit_test_setup(test_ds1103_real_excitation_aborted_by_sensor_fault,
                               setup_running),
        cmocka_unit_test_setup(test_ds1103_real_excitation_default_profile_starts,
                               setup_running),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
