/* The DS1103 program's commissioning excitation and its identification log, against the
 * RTLib1103 double with the stand-in controller (fake_controller.c). The reference each tick
 * is an independent sdre_excitation instance started at the same relative time. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "fake_controller.h"
#include "rtlib_double.h"
#include "sdre_ds1103_program.h"

static int setup_started(void **state)
{
    (void)state;
    rtlib_double_reset();
    fake_controller_reset();
    rtlib_double_set_digital_input(8u, 1); /* E-stop chain healthy */
    init();
    sdre_ds1103_program_start();
    return sdre_ds1103_app.state == SDRE_DS1103_RUNNING ? 0 : -1;
}

/* One command chirp from the start tick: a non-zero offset within a few ticks. */
static void command_chirp_config(sdre_excitation_config *cfg)
{
    sdre_excitation_segment *s = &cfg->segment[0];
    memset(cfg, 0, sizeof *cfg);
    cfg->start_s = 0.0;
    cfg->taper_s = 0.01;
    cfg->segment_count = 1u;
    s->kind = SDRE_EXCITATION_COMMAND_CHIRP;
    s->duration_s = 2.0;
    s->amplitude = 1.0;
    s->f_start_hz = 5.0;
    s->f_end_hz = 10.0;
    s->max_excursion_m = 0.05;
    s->max_speed_m_s = 0.5;
    s->max_load_pressure_Pa = 1e7;
}

/* Run ticks until the offset handed to the controller is clearly non-zero. */
static void run_until_offset(void)
{
    unsigned long n;
    for (n = 0u; n < 1000u && !(fabs(fake_controller.offset_at_step_V) > 0.05); ++n) {
        assert_int_equal(rtlib_double_fire(1u), 1);
    }
    assert_true(fabs(fake_controller.offset_at_step_V) > 0.05);
    assert_true(sdre_ds1103_app.controller.command_offset_V == fake_controller.offset_at_step_V);
}

static void test_ds1103_excitation_defaults_off(void **state)
{
    sdre_excitation_config d;
    (void)state;
    sdre_excitation_config_default(&d);
    assert_memory_equal(&sdre_ds1103_app.excitation_cfg, &d, sizeof d);
    assert_int_equal(sdre_ds1103_app.excitation_on, 0);
    assert_int_equal(rtlib_double_fire(20u), 20);
    assert_int_equal(sdre_ds1103_app.excitation_state, SDRE_DS1103_EXCITATION_IDLE);
    /* Off: hold the measured position, every tick with a zero offset. */
    assert_int_equal(fake_controller.setpoints_given, 0);
    assert_int_equal(fake_controller.offset_calls, 20);
    assert_true(fake_controller.last_offset_V == 0.0);
    assert_int_equal(sdre_ds1103_app.holding_measured, 1);
}

/* The whole default profile, tick by tick, against an independent instance whose start_s is
 * shifted to the start tick's time. */
static void test_ds1103_excitation_whole_profile_from_start_tick(void **state)
{
    const unsigned long idle_ticks = 1234u;
    sdre_excitation ref;
    sdre_excitation_config cfg;
    unsigned long k, ticks, offset_ticks = 0u, phase_mismatch = 0u, sp_mismatch = 0u;
    unsigned long offset_mismatch = 0u;
    double max_abs_y = 0.0;
    (void)state;
    assert_int_equal(rtlib_double_fire(idle_ticks), idle_ticks);
    sdre_excitation_config_default(&cfg);
    cfg.start_s += (double)idle_ticks * 1e-3;
    assert_int_equal(sdre_excitation_init(&ref, &cfg), SDRE_OK);
    ticks = (unsigned long)(sdre_excitation_end_s(&sdre_ds1103_app.excitation_cfg) * 1e3) + 50u;
    assert_true(ticks > 100000u); /* the default profile lasts about two minutes */

    sdre_ds1103_app.excitation_on = 1;
    for (k = 0u; k < ticks; ++k) {
        const double t = (double)(idle_ticks + k) * 1e-3;
        double ref_offset = -1.0;
        const sdre_setpoint *ref_sp = sdre_excitation_reference(&ref, t, &ref_offset);
        assert_non_null(ref_sp);
        assert_int_equal(rtlib_double_fire(1u), 1);
        (void)sdre_excitation_check(&ref, &sdre_ds1103_app.report);
        /* counted, not asserted per tick: one report at the end keeps the run quick */
        sp_mismatch += !fake_controller.last_step_had_setpoint ||
                       fake_controller.last_setpoint.position_m != ref_sp->position_m ||
                       fake_controller.last_setpoint.velocity_m_s != ref_sp->velocity_m_s ||
                       fake_controller.last_setpoint.acceleration_m_s2 !=
                           ref_sp->acceleration_m_s2;
        offset_mismatch += fake_controller.offset_at_step_V != ref_offset ||
                           sdre_ds1103_app.command_offset_V != ref_offset;
        phase_mismatch += sdre_ds1103_app.excitation_phase != ref.phase ||
                          sdre_ds1103_app.excitation_segment != ref.segment;
        offset_ticks += ref_offset != 0.0;
        if (fabs(ref_sp->position_m) > max_abs_y) {
            max_abs_y = fabs(ref_sp->position_m);
        }
    }
    assert_int_equal(sp_mismatch, 0);
    assert_int_equal(offset_mismatch, 0);
    assert_int_equal(phase_mismatch, 0);
    /* The comparison saw the profile move and the command chirps run. */
    assert_true(max_abs_y > 0.01);
    assert_true(offset_ticks > 10000u);
    assert_int_equal(ref.phase, SDRE_EXCITATION_DONE);
    assert_int_equal(sdre_ds1103_app.excitation_phase, SDRE_EXCITATION_DONE);
    assert_int_equal(sdre_ds1103_app.excitation_abort_reason, 0u);
    /* Done: y0 held with no offset until the operator clears the request. */
    assert_int_equal(rtlib_double_fire(100u), 100);
    assert_int_equal(sdre_ds1103_app.excitation_state, SDRE_DS1103_EXCITATION_ACTIVE);
    assert_int_equal(fake_controller.last_step_had_setpoint, 1);
    assert_true(fake_controller.last_setpoint.position_m == cfg.working_point_m);
    assert_true(fake_controller.last_setpoint.velocity_m_s == 0.0);
    assert_true(fake_controller.offset_at_step_V == 0.0);
    sdre_ds1103_app.excitation_on = 0;
    assert_int_equal(rtlib_double_fire(1u), 1);
    assert_int_equal(sdre_ds1103_app.excitation_state, SDRE_DS1103_EXCITATION_IDLE);
    assert_int_equal(fake_controller.last_step_had_setpoint, 0);
    /* The data capture ran once in every tick. */
    assert_int_equal(rtlib_double_count(RTLIB_CALL_HOST_SERVICE), idle_ticks + ticks + 101u);
}

/* The operator's config is read when the profile starts; edits during it change nothing. */
static void test_ds1103_excitation_config_read_at_start(void **state)
{
    (void)state;
    command_chirp_config(&sdre_ds1103_app.excitation_cfg);
    sdre_ds1103_app.excitation_on = 1;
    assert_int_equal(rtlib_double_fire(10u), 10);
    sdre_ds1103_app.excitation_cfg.segment_count = 0u;
    assert_int_equal(rtlib_double_fire(10u), 10);
    assert_int_equal(sdre_ds1103_app.excitation_state, SDRE_DS1103_EXCITATION_ACTIVE);
    assert_int_equal(sdre_ds1103_app.excitation.cfg.segment_count, 1u);
    assert_true(sdre_ds1103_app.excitation.cfg.start_s == 0.0);
}

static void test_ds1103_excitation_refused_while_generator_on(void **state)
{
    (void)state;
    sdre_ds1103_app.generator_on = 1;
    assert_int_equal(rtlib_double_fire(10u), 10);
    sdre_ds1103_app.excitation_on = 1;
    assert_int_equal(rtlib_double_fire(5u), 5);
    assert_int_equal(sdre_ds1103_app.excitation_state, SDRE_DS1103_EXCITATION_GENERATOR_ON);
    /* The generator goes on (started at tick 0, the 15th tick is at 14 ms), no offset. */
    assert_int_equal(fake_controller.setpoints_given, 15);
    assert_true(fabs(fake_controller.last_setpoint.position_m -
                     0.04 * sin(2.0 * 3.14159265358979323846 * 14e-3)) <= 1e-15);
    assert_true(fake_controller.offset_at_step_V == 0.0);
    assert_int_equal(sdre_ds1103_app.generator_on, 1);
    /* The generator switched off does not start the refused profile: hold. */
    sdre_ds1103_app.generator_on = 0;
    assert_int_equal(rtlib_double_fire(5u), 5);
    assert_int_equal(sdre_ds1103_app.excitation_state, SDRE_DS1103_EXCITATION_GENERATOR_ON);
    assert_int_equal(fake_controller.last_step_had_setpoint, 0);
    /* A new request starts it. */
    sdre_ds1103_app.excitation_on = 0;
    assert_int_equal(rtlib_double_fire(1u), 1);
    sdre_ds1103_app.excitation_on = 1;
    assert_int_equal(rtlib_double_fire(1u), 1);
    assert_int_equal(sdre_ds1103_app.excitation_state, SDRE_DS1103_EXCITATION_ACTIVE);
    /* started at tick 21: start_s counts from 21 x 1e-3 s */
    assert_true(sdre_ds1103_app.excitation.cfg.start_s == 1.0 + 21.0 * 1e-3);
}

static void test_ds1103_excitation_both_requested_generator_wins(void **state)
{
    (void)state;
    sdre_ds1103_app.generator_on = 1;
    sdre_ds1103_app.excitation_on = 1;
    assert_int_equal(rtlib_double_fire(3u), 3);
    assert_int_equal(sdre_ds1103_app.excitation_state, SDRE_DS1103_EXCITATION_GENERATOR_ON);
    assert_int_equal(sdre_ds1103_app.generator_running, 1);
    assert_int_equal(fake_controller.setpoints_given, 3);
}

static void test_ds1103_generator_ignored_while_excitation_runs(void **state)
{
    (void)state;
    command_chirp_config(&sdre_ds1103_app.excitation_cfg);
    sdre_ds1103_app.excitation_on = 1;
    assert_int_equal(rtlib_double_fire(5u), 5);
    sdre_ds1103_app.generator_on = 1;
    assert_int_equal(rtlib_double_fire(1u), 1);
    /* The request is dropped; the setpoint is the profile's y0, not the sine's phase 0 + ... */
    assert_int_equal(sdre_ds1103_app.generator_on, 0);
    assert_int_equal(sdre_ds1103_app.generator_running, 0);
    assert_true(fake_controller.last_setpoint.position_m == 0.0);
    assert_true(fake_controller.last_setpoint.velocity_m_s == 0.0);
    assert_true(fake_controller.offset_at_step_V != 0.0);
    /* ... and stopping the profile holds the measured position: no generator. */
    sdre_ds1103_app.excitation_on = 0;
    assert_int_equal(rtlib_double_fire(5u), 5);
    assert_int_equal(fake_controller.last_step_had_setpoint, 0);
    assert_int_equal(sdre_ds1103_app.generator_running, 0);
}

static void test_ds1103_excitation_cleared_mid_profile(void **state)
{
    unsigned long given;
    (void)state;
    command_chirp_config(&sdre_ds1103_app.excitation_cfg);
    sdre_ds1103_app.excitation_on = 1;
    run_until_offset();
    assert_int_equal(sdre_ds1103_app.excitation_phase, SDRE_EXCITATION_RUNNING);
    given = fake_controller.setpoints_given;
    sdre_ds1103_app.excitation_on = 0;
    assert_int_equal(rtlib_double_fire(1u), 1);
    /* That very tick: no offset at the step, no setpoint. */
    assert_true(fake_controller.offset_at_step_V == 0.0);
    assert_true(sdre_ds1103_app.controller.command_offset_V == 0.0);
    assert_true(sdre_ds1103_app.command_offset_V == 0.0);
    assert_int_equal(fake_controller.setpoints_given, given);
    assert_int_equal(sdre_ds1103_app.holding_measured, 1);
    assert_int_equal(sdre_ds1103_app.excitation_state, SDRE_DS1103_EXCITATION_IDLE);
    assert_int_equal(rtlib_double_fire(100u), 100);
    assert_true(fake_controller.offset_at_step_V == 0.0);
    assert_int_equal(fake_controller.setpoints_given, given);
}

static void test_ds1103_excitation_fault_aborts_offset_zero(void **state)
{
    unsigned long given;
    (void)state;
    command_chirp_config(&sdre_ds1103_app.excitation_cfg);
    sdre_ds1103_app.excitation_on = 1;
    run_until_offset();
    fake_controller.inject_faults = SDRE_FAULT_PRESSURE_B;
    assert_int_equal(rtlib_double_fire(1u), 1);
    /* The step ran with the profile's offset; the check then aborted and took it away. */
    assert_true(fake_controller.offset_at_step_V != 0.0);
    assert_int_equal(sdre_ds1103_app.excitation_phase, SDRE_EXCITATION_ABORTED);
    assert_int_equal(sdre_ds1103_app.excitation_abort_reason, SDRE_EXCITATION_CONTROLLER_FAULT);
    assert_true(sdre_ds1103_app.controller.command_offset_V == 0.0);
    assert_true(sdre_ds1103_app.command_offset_V == 0.0);
    assert_true(fake_controller.last_offset_V == 0.0);
    /* Aborted: hold the measured position with no offset, also once the faults are cleared. */
    given = fake_controller.setpoints_given;
    sdre_ds1103_app.clear_faults_request = 1;
    assert_int_equal(rtlib_double_fire(50u), 50);
    assert_int_equal(sdre_ds1103_app.report.faults, 0u);
    assert_int_equal(fake_controller.setpoints_given, given);
    assert_true(fake_controller.offset_at_step_V == 0.0);
    assert_int_equal(sdre_ds1103_app.holding_measured, 1);
    assert_int_equal(sdre_ds1103_app.excitation_state, SDRE_DS1103_EXCITATION_ACTIVE);
    assert_int_equal(sdre_ds1103_app.excitation_phase, SDRE_EXCITATION_ABORTED);
}

static void test_ds1103_excitation_limit_aborts(void **state)
{
    unsigned long given;
    (void)state;
    sdre_ds1103_app.excitation_on = 1;
    /* The default profile: a 1 s hold, then the first position chirp (limits checked). */
    assert_int_equal(rtlib_double_fire(1100u), 1100);
    assert_int_equal(sdre_ds1103_app.excitation_phase, SDRE_EXCITATION_RUNNING);
    assert_int_equal(fake_controller.last_step_had_setpoint, 1);
    fake_controller.report_state[SDRE_X_Y] = 0.5; /* far beyond the segment's excursion */
    assert_int_equal(rtlib_double_fire(1u), 1);
    assert_int_equal(sdre_ds1103_app.excitation_phase, SDRE_EXCITATION_ABORTED);
    assert_int_equal(sdre_ds1103_app.excitation_abort_reason, SDRE_EXCITATION_LIMIT_EXCURSION);
    assert_int_equal(sdre_ds1103_app.excitation_segment, 0u);
    given = fake_controller.setpoints_given;
    assert_int_equal(rtlib_double_fire(10u), 10);
    assert_int_equal(fake_controller.setpoints_given, given);
    assert_int_equal(fake_controller.last_step_had_setpoint, 0);
    assert_true(fake_controller.offset_at_step_V == 0.0);
}

static void test_ds1103_excitation_bad_config_refused(void **state)
{
    (void)state;
    sdre_ds1103_app.excitation_cfg.segment_count = 0u;
    sdre_ds1103_app.excitation_on = 1;
    assert_int_equal(rtlib_double_fire(100u), 100);
    assert_int_equal(sdre_ds1103_app.excitation_state, SDRE_DS1103_EXCITATION_BAD_CONFIG);
    assert_int_equal(sdre_ds1103_app.excitation_init_status, SDRE_INVALID_INPUT);
    assert_int_equal(fake_controller.setpoints_given, 0);
    assert_true(fake_controller.offset_at_step_V == 0.0);
    /* A negative start_s would pass once shifted to tick time: refused as well. */
    sdre_excitation_config_default(&sdre_ds1103_app.excitation_cfg);
    sdre_ds1103_app.excitation_cfg.start_s = -0.05;
    sdre_ds1103_app.excitation_on = 0;
    assert_int_equal(rtlib_double_fire(1u), 1);
    assert_int_equal(sdre_ds1103_app.excitation_state, SDRE_DS1103_EXCITATION_IDLE);
    sdre_ds1103_app.excitation_init_status = SDRE_OK;
    sdre_ds1103_app.excitation_on = 1;
    assert_int_equal(rtlib_double_fire(10u), 10);
    assert_int_equal(sdre_ds1103_app.excitation_state, SDRE_DS1103_EXCITATION_BAD_CONFIG);
    assert_int_equal(sdre_ds1103_app.excitation_init_status, SDRE_INVALID_INPUT);
    assert_int_equal(fake_controller.setpoints_given, 0);
    /* start_s 0 is fine: the profile starts at once. */
    sdre_ds1103_app.excitation_cfg.start_s = 0.0;
    sdre_ds1103_app.excitation_on = 0;
    assert_int_equal(rtlib_double_fire(1u), 1);
    sdre_ds1103_app.excitation_on = 1;
    assert_int_equal(rtlib_double_fire(2u), 2);
    assert_int_equal(sdre_ds1103_app.excitation_state, SDRE_DS1103_EXCITATION_ACTIVE);
    assert_int_equal(sdre_ds1103_app.excitation_init_status, SDRE_OK);
    assert_int_equal(sdre_ds1103_app.excitation_phase, SDRE_EXCITATION_RUNNING);
}

static void test_ds1103_log_record_is_the_report(void **state)
{
    (void)state;
    fake_controller.command_V = -3.5;
    rtlib_double_set_adc(1u, 0.125);   /* 1.25 V: 0.025 m */
    rtlib_double_set_adc(5u, 0.5);     /* 5 V: 2e7 Pa */
    rtlib_double_set_adc(9u, 0.25);    /* 2.5 V: 1e7 Pa */
    rtlib_double_set_adc(13u, -0.0625); /* -0.625 V */
    assert_int_equal(rtlib_double_fire(7u), 7);
    assert_true(sdre_ds1103_app.log.time_s == 6e-3);
    assert_true(sdre_ds1103_app.log.y_meas_m == 0.02 * 1.25);
    assert_true(sdre_ds1103_app.log.pa_meas_Pa == 4e6 * 5.0);
    assert_true(sdre_ds1103_app.log.pb_meas_Pa == 4e6 * 2.5);
    assert_true(sdre_ds1103_app.log.ve_meas_V == -0.625);
    assert_true(sdre_ds1103_app.log.u_V == -3.5);
    assert_true(sdre_ds1103_app.log.time_s == sdre_ds1103_app.report.time_s);
    assert_true(sdre_ds1103_app.log.y_meas_m == sdre_ds1103_app.report.position_m);
    assert_true(sdre_ds1103_app.log.pa_meas_Pa == sdre_ds1103_app.report.pressure_a_Pa);
    assert_true(sdre_ds1103_app.log.pb_meas_Pa == sdre_ds1103_app.report.pressure_b_Pa);
    assert_true(sdre_ds1103_app.log.ve_meas_V == sdre_ds1103_app.report.spool_V);
    assert_true(sdre_ds1103_app.log.u_V == sdre_ds1103_app.report.u_V);
    /* The next tick's row replaces it. */
    rtlib_double_set_adc(1u, -0.25);
    assert_int_equal(rtlib_double_fire(1u), 1);
    assert_true(sdre_ds1103_app.log.time_s == 7e-3);
    assert_true(sdre_ds1103_app.log.y_meas_m == 0.02 * -2.5);
}

static void test_ds1103_data_capture_once_per_tick(void **state)
{
    unsigned long k;
    (void)state;
    rtlib_double_log_clear();
    for (k = 0u; k < 200u; ++k) {
        long begin, stamp, strobe, service, end;
        rtlib_double_log_clear();
        assert_int_equal(rtlib_double_fire(1u), 1);
        assert_int_equal(rtlib_double_count(RTLIB_CALL_HOST_SERVICE), 1);
        begin = rtlib_double_find(RTLIB_CALL_ISR_BEGIN, 0u);
        stamp = rtlib_double_find(RTLIB_CALL_TIMESTAMP_READ, 0u);
        strobe = rtlib_double_find_last(RTLIB_CALL_DAC_STROBE);
        service = rtlib_double_find(RTLIB_CALL_HOST_SERVICE, 0u);
        end = rtlib_double_find(RTLIB_CALL_ISR_END, 0u);
        /* stamp at the start of the tick, the service after its write, before its end */
        assert_true(begin >= 0 && stamp > begin && strobe > stamp);
        assert_true(service > strobe && end > service);
        assert_int_equal(rtlib_double_log_at((size_t)service)->arg, 1);
        /* with the stamp of this tick (the double's clock: k ms, to 2^-32 s) */
        assert_true(fabs(rtlib_double_log_at((size_t)service)->value - (double)k * 1e-3) <=
                    1e-9);
        assert_true(fabs(rtlib_double_log_at((size_t)service)->value -
                         rtlib_double_log_at((size_t)stamp)->value) <= 2.5e-10);
    }
    /* An interrupt turned away by the overrun check captures nothing. */
    rtlib_double_log_clear();
    rtlib_double_preempt_at(RTLIB_CALL_ADC_READ_CH, 1u);
    assert_int_equal(rtlib_double_fire(1u), 1);
    assert_int_equal(rtlib_double_count(RTLIB_CALL_ISR_OVERRUN), 1);
    assert_int_equal(rtlib_double_count(RTLIB_CALL_HOST_SERVICE), 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_ds1103_excitation_defaults_off, setup_started),
        cmocka_unit_test_setup(test_ds1103_excitation_whole_profile_from_start_tick,
                               setup_started),
        cmocka_unit_test_setup(test_ds1103_excitation_config_read_at_start, setup_started),
        cmocka_unit_test_setup(test_ds1103_excitation_refused_while_generator_on,
                               setup_started),
        cmocka_unit_test_setup(test_ds1103_excitation_both_requested_generator_wins,
                               setup_started),
        cmocka_unit_test_setup(test_ds1103_generator_ignored_while_excitation_runs,
                               setup_started),
        cmocka_unit_test_setup(test_ds1103_excitation_cleared_mid_profile, setup_started),
        cmocka_unit_test_setup(test_ds1103_excitation_fault_aborts_offset_zero, setup_started),
        cmocka_unit_test_setup(test_ds1103_excitation_limit_aborts, setup_started),
        cmocka_unit_test_setup(test_ds1103_excitation_bad_config_refused, setup_started),
        cmocka_unit_test_setup(test_ds1103_log_record_is_the_report, setup_started),
        cmocka_unit_test_setup(test_ds1103_data_capture_once_per_tick, setup_started),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
