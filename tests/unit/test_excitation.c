/* The commissioning profile (sdre_excitation.h): segment sequencing, the setpoint and its rate
 * against a central difference of the position, the triangle's corners, the speed cap, the
 * command chirp, the limits and the abort, the configuration checks, and the controller's
 * command offset that carries the command chirp. */
#include "test_util.h"
#include "sdre.h"
#include "sdre_excitation.h"

#include <string.h>

static void one_segment(sdre_excitation_config *cfg, sdre_excitation_kind kind)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->working_point_m = 0.01;
    cfg->start_s = 1.0;
    cfg->taper_s = 0.5;
    cfg->segment_count = 1u;
    cfg->segment[0].kind = kind;
    cfg->segment[0].duration_s = 10.0;
    cfg->segment[0].amplitude = kind == SDRE_EXCITATION_COMMAND_CHIRP ? 0.5 : 0.02;
    cfg->segment[0].speed_m_s = kind == SDRE_EXCITATION_COMMAND_CHIRP ? 0.0 : 0.05;
    cfg->segment[0].f_start_hz = kind == SDRE_EXCITATION_POSITION_RAMP ? 0.0 : 0.5;
    cfg->segment[0].f_end_hz = kind == SDRE_EXCITATION_POSITION_RAMP ? 0.0 : 8.0;
    cfg->segment[0].max_excursion_m = 0.05;
    cfg->segment[0].max_speed_m_s = 0.3;
    cfg->segment[0].max_load_pressure_Pa = 5e6;
}

static double position_at(sdre_excitation *e, double t, double *offset)
{
    const sdre_setpoint *sp = sdre_excitation_reference(e, t, offset);
    assert_non_null(sp);
    return sp->position_m;
}

/* The default profile is valid, and its end is the sum of its durations. */
static void test_default_profile(void **state)
{
    sdre_excitation_config cfg;
    sdre_excitation e;
    double sum = 0.0;
    uint32_t i;
    (void)state;
    sdre_excitation_config_default(&cfg);
    sdre_excitation_config_default(NULL);
    assert_int_equal(sdre_excitation_init(&e, &cfg), SDRE_OK);
    for (i = 0; i < cfg.segment_count; ++i) {
        sum += cfg.segment[i].duration_s;
    }
    ASSERT_CLOSE(sdre_excitation_end_s(&cfg), 1.0 + sum, 1e-12, 1.0);
    ASSERT_CLOSE(sdre_excitation_end_s(&cfg), 119.25, 1e-12, 1.0);
    assert_true(isnan(sdre_excitation_end_s(NULL)));
}

/* Position chirp: waits at y0, the rate is the derivative of the position, the tapers bring it
 * back to y0, the setpoint speed stays below the cap, and the profile ends at y0. */
static void test_position_chirp(void **state)
{
    sdre_excitation_config cfg;
    sdre_excitation e;
    double off, t, peak = 0.0;
    const double h = 1e-6;
    (void)state;
    one_segment(&cfg, SDRE_EXCITATION_POSITION_CHIRP);
    assert_int_equal(sdre_excitation_init(&e, &cfg), SDRE_OK);
    ASSERT_CLOSE(position_at(&e, 0.5, &off), 0.01, 0.0, 1.0);
    assert_int_equal(e.phase, SDRE_EXCITATION_WAITING);
    ASSERT_CLOSE(position_at(&e, 1.0, &off), 0.01, 1e-12, 1.0); /* sin(0), no jump */
    assert_int_equal(e.phase, SDRE_EXCITATION_RUNNING);
    for (t = 1.003; t < 10.99; t += 0.0137) {
        double yp, ym;
        const sdre_setpoint *sp;
        yp = position_at(&e, t + h, &off);
        ym = position_at(&e, t - h, &off);
        sp = sdre_excitation_reference(&e, t, &off);
        assert_non_null(sp);
        ASSERT_CLOSE(sp->velocity_m_s, (yp - ym) / (2.0 * h), 1e-4, 1e-3);
        assert_true(fabs(sp->position_m - 0.01) <= 0.02 + 1e-12);
        ASSERT_CLOSE(off, 0.0, 0.0, 1.0);
        if (fabs(sp->velocity_m_s) > peak) {
            peak = fabs(sp->velocity_m_s);
        }
    }
    /* 0.05 m/s cap plus the taper's slope times the amplitude (0.02 m / 0.5 s) at most */
    assert_true(peak <= 0.05 + 0.04 + 1e-9);
    assert_true(peak > 0.045);
    ASSERT_CLOSE(position_at(&e, 10.999999, &off), 0.01, 1e-6, 1.0);
    ASSERT_CLOSE(position_at(&e, 11.0, &off), 0.01, 0.0, 1.0);
    assert_int_equal(e.phase, SDRE_EXCITATION_DONE);
    ASSERT_CLOSE(e.sp.velocity_m_s, 0.0, 0.0, 1.0);
}

/* A sweep from f to f is a plain sine of f: its zero crossings are half periods apart. */
static void test_constant_frequency_chirp(void **state)
{
    sdre_excitation_config cfg;
    sdre_excitation e;
    double off;
    (void)state;
    one_segment(&cfg, SDRE_EXCITATION_POSITION_CHIRP);
    cfg.segment[0].f_start_hz = 2.0;
    cfg.segment[0].f_end_hz = 2.0;
    cfg.segment[0].speed_m_s = 0.0; /* no cap */
    assert_int_equal(sdre_excitation_init(&e, &cfg), SDRE_OK);
    /* past the taper: y0 + A sin(2 pi 2 tau) */
    ASSERT_CLOSE(position_at(&e, 1.0 + 1.125, &off) - 0.01, 0.02, 1e-9, 1e-3);
    ASSERT_CLOSE(position_at(&e, 1.0 + 1.25, &off) - 0.01, 0.0, 1e-9, 1e-3);
    ASSERT_CLOSE(position_at(&e, 1.0 + 1.375, &off) - 0.01, -0.02, 1e-9, 1e-3);
}

/* Triangle: A/2 at an eighth of the period 4A/v, A at a quarter, back through y0 at half,
 * -A at three quarters, with rates +v, -v, +v. */
static void test_ramp(void **state)
{
    sdre_excitation_config cfg;
    sdre_excitation e;
    double off;
    const double period = 4.0 * 0.02 / 0.05; /* 1.6 s */
    (void)state;
    one_segment(&cfg, SDRE_EXCITATION_POSITION_RAMP);
    assert_int_equal(sdre_excitation_init(&e, &cfg), SDRE_OK);
    ASSERT_CLOSE(position_at(&e, 1.0 + period / 8.0, &off), 0.01 + 0.01, 1e-12, 1e-3);
    ASSERT_CLOSE(e.sp.velocity_m_s, 0.05, 1e-12, 1e-3);
    ASSERT_CLOSE(position_at(&e, 1.0 + period / 2.0, &off), 0.01, 1e-9, 1e-3);
    ASSERT_CLOSE(e.sp.velocity_m_s, -0.05, 1e-12, 1e-3);
    ASSERT_CLOSE(position_at(&e, 1.0 + 0.75 * period + 1e-9, &off), 0.01 - 0.02, 1e-6, 1e-3);
    ASSERT_CLOSE(e.sp.velocity_m_s, 0.05, 1e-12, 1e-3);
    ASSERT_CLOSE(position_at(&e, 1.0 + 2.0 * period + period / 8.0, &off), 0.02, 1e-9, 1e-3);
    ASSERT_CLOSE(off, 0.0, 0.0, 1.0);
}

/* A ramp with a command sweep: the triangle stays the position's, the sweep goes to the
 * command offset, bounded by its amplitude. */
static void test_ramp_with_sweep(void **state)
{
    sdre_excitation_config cfg;
    sdre_excitation e;
    double off, t, peak = 0.0;
    (void)state;
    one_segment(&cfg, SDRE_EXCITATION_POSITION_RAMP);
    cfg.segment[0].f_start_hz = 3.0;
    cfg.segment[0].f_end_hz = 30.0;
    cfg.segment[0].sweep_amplitude_V = 0.4;
    assert_int_equal(sdre_excitation_init(&e, &cfg), SDRE_OK);
    ASSERT_CLOSE(position_at(&e, 1.2, &off), 0.01 + 0.05 * 0.2, 1e-12, 1e-3);
    for (t = 1.5; t < 10.5; t += 0.0071) {
        (void)position_at(&e, t, &off);
        assert_true(fabs(off) <= 0.4 + 1e-12);
        if (fabs(off) > peak) {
            peak = fabs(off);
        }
    }
    assert_true(peak > 0.39);
}

/* Command chirp: the position is held at y0, the offset sweeps within its amplitude. */
static void test_command_chirp(void **state)
{
    sdre_excitation_config cfg;
    sdre_excitation e;
    double off, t, peak = 0.0;
    (void)state;
    one_segment(&cfg, SDRE_EXCITATION_COMMAND_CHIRP);
    assert_int_equal(sdre_excitation_init(&e, &cfg), SDRE_OK);
    for (t = 1.0; t < 11.0; t += 0.0013) {
        ASSERT_CLOSE(position_at(&e, t, &off), 0.01, 0.0, 1.0);
        ASSERT_CLOSE(e.sp.velocity_m_s, 0.0, 0.0, 1.0);
        assert_true(fabs(off) <= 0.5 + 1e-12);
        if (fabs(off) > peak) {
            peak = fabs(off);
        }
    }
    assert_true(peak > 0.49);
}

/* Segments follow each other; a late tick skips a segment that ended meanwhile. */
static void test_sequencing(void **state)
{
    sdre_excitation_config cfg;
    sdre_excitation e;
    double off;
    (void)state;
    one_segment(&cfg, SDRE_EXCITATION_POSITION_RAMP);
    cfg.segment[1] = cfg.segment[0];
    cfg.segment[1].duration_s = 2.0;
    cfg.segment[2] = cfg.segment[0];
    cfg.segment[2].kind = SDRE_EXCITATION_COMMAND_CHIRP;
    cfg.segment[2].f_start_hz = 1.0;
    cfg.segment[2].f_end_hz = 10.0;
    cfg.segment[2].amplitude = 0.3;
    cfg.segment_count = 3u;
    assert_int_equal(sdre_excitation_init(&e, &cfg), SDRE_OK);
    (void)position_at(&e, 5.0, &off);
    assert_int_equal(e.segment, 0u);
    (void)position_at(&e, 13.5, &off); /* past segment 1 (11 .. 13) */
    assert_int_equal(e.segment, 2u);
    ASSERT_CLOSE(e.segment_start_s, 13.0, 1e-12, 1.0);
    (void)position_at(&e, 23.0, &off);
    assert_int_equal(e.phase, SDRE_EXCITATION_DONE);
    assert_int_equal(e.segment, 3u);
    ASSERT_CLOSE(off, 0.0, 0.0, 1.0);
    /* a done profile is not supervised */
    {
        sdre_tick_report r;
        memset(&r, 0, sizeof r);
        r.faults = 1u;
        assert_int_equal(sdre_excitation_check(&e, &r), SDRE_EXCITATION_DONE);
    }
}

static void limit_case(double dy, double ydot, double pl, uint32_t faults, uint32_t want)
{
    sdre_excitation_config cfg;
    sdre_excitation e;
    sdre_tick_report r;
    double off = 1.0;
    one_segment(&cfg, SDRE_EXCITATION_POSITION_CHIRP);
    assert_int_equal(sdre_excitation_init(&e, &cfg), SDRE_OK);
    memset(&r, 0, sizeof r);
    /* waiting: not supervised */
    r.faults = 1u;
    assert_int_equal(sdre_excitation_check(&e, &r), SDRE_EXCITATION_WAITING);
    (void)position_at(&e, 2.0, &off);
    r.faults = faults;
    r.state[SDRE_X_Y] = 0.01 + dy;
    r.state[SDRE_X_YDOT] = ydot;
    r.state[SDRE_X_PL] = pl;
    if (want == 0u) {
        assert_int_equal(sdre_excitation_check(&e, &r), SDRE_EXCITATION_RUNNING);
        assert_int_equal(e.abort_reason, 0u);
        return;
    }
    assert_int_equal(sdre_excitation_check(&e, &r), SDRE_EXCITATION_ABORTED);
    assert_int_equal(e.abort_reason, want);
    assert_int_equal(e.segment, 0u);
    off = 1.0;
    assert_null(sdre_excitation_reference(&e, 3.0, &off));
    ASSERT_CLOSE(off, 0.0, 0.0, 1.0);
}

/* Each limit, at and beyond its value, NaN estimates and a controller fault. */
static void test_limits(void **state)
{
    (void)state;
    limit_case(0.05, -0.3, 5e6, 0u, 0u); /* on the limits: allowed */
    limit_case(-0.05, 0.3, -5e6, 0u, 0u);
    limit_case(0.0501, 0.0, 0.0, 0u, SDRE_EXCITATION_LIMIT_EXCURSION);
    limit_case(-0.0501, 0.0, 0.0, 0u, SDRE_EXCITATION_LIMIT_EXCURSION);
    limit_case(0.0, 0.301, 0.0, 0u, SDRE_EXCITATION_LIMIT_SPEED);
    limit_case(0.0, -0.301, 0.0, 0u, SDRE_EXCITATION_LIMIT_SPEED);
    limit_case(0.0, 0.0, 5.01e6, 0u, SDRE_EXCITATION_LIMIT_PRESSURE);
    limit_case(0.0, 0.0, -5.01e6, 0u, SDRE_EXCITATION_LIMIT_PRESSURE);
    limit_case(0.0, 0.0, 0.0, SDRE_FAULT_ESTOP, SDRE_EXCITATION_CONTROLLER_FAULT);
    limit_case((double)NAN, (double)NAN, (double)NAN, 0u,
               SDRE_EXCITATION_LIMIT_EXCURSION | SDRE_EXCITATION_LIMIT_SPEED |
                   SDRE_EXCITATION_LIMIT_PRESSURE);
}

static void test_null_arguments(void **state)
{
    sdre_excitation_config cfg;
    sdre_excitation e;
    sdre_tick_report r;
    double off;
    (void)state;
    one_segment(&cfg, SDRE_EXCITATION_POSITION_RAMP);
    assert_int_equal(sdre_excitation_init(&e, &cfg), SDRE_OK);
    memset(&r, 0, sizeof r);
    assert_null(sdre_excitation_reference(NULL, 1.0, &off));
    assert_null(sdre_excitation_reference(&e, 1.0, NULL));
    assert_int_equal(sdre_excitation_check(NULL, &r), SDRE_EXCITATION_ABORTED);
    assert_int_equal(sdre_excitation_check(&e, NULL), SDRE_EXCITATION_ABORTED);
    assert_int_equal(sdre_excitation_init(NULL, &cfg), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_excitation_init(&e, NULL), SDRE_INVALID_INPUT);
}

/* Every refused configuration leaves the profile untouched. */
static void refused(const sdre_excitation_config *cfg)
{
    sdre_excitation e;
    memset(&e, 0x5a, sizeof e);
    assert_int_equal(sdre_excitation_init(&e, cfg), SDRE_INVALID_INPUT);
    assert_int_equal((int)e.segment, 0x5a5a5a5a);
}

static void test_invalid_configurations(void **state)
{
    sdre_excitation_config base, c;
    (void)state;
    one_segment(&base, SDRE_EXCITATION_POSITION_CHIRP);
    c = base; c.segment_count = 0u; refused(&c);
    c = base; c.segment_count = SDRE_EXCITATION_MAX_SEGMENTS + 1u; refused(&c);
    c = base; c.working_point_m = (double)INFINITY; refused(&c);
    c = base; c.start_s = -1.0; refused(&c);
    c = base; c.start_s = (double)NAN; refused(&c);
    c = base; c.taper_s = -0.1; refused(&c);
    c = base; c.taper_s = (double)NAN; refused(&c);
    c = base; c.taper_s = 5.01; refused(&c); /* longer than half the chirp */
    c = base; c.segment[0].kind = (sdre_excitation_kind)3; refused(&c);
    c = base; c.segment[0].duration_s = 0.0; refused(&c);
    c = base; c.segment[0].amplitude = -0.01; refused(&c);
    c = base; c.segment[0].max_excursion_m = 0.0; refused(&c);
    c = base; c.segment[0].max_speed_m_s = (double)NAN; refused(&c);
    c = base; c.segment[0].max_load_pressure_Pa = 0.0; refused(&c);
    c = base; c.segment[0].speed_m_s = (double)INFINITY; refused(&c);
    c = base; c.segment[0].speed_m_s = -0.01; refused(&c);
    c = base; c.segment[0].f_start_hz = 0.0; refused(&c);
    c = base; c.segment[0].f_end_hz = 0.4; refused(&c);
    c = base; c.segment[0].f_end_hz = (double)NAN; refused(&c);
    one_segment(&base, SDRE_EXCITATION_POSITION_RAMP);
    c = base; c.segment[0].speed_m_s = 0.0; refused(&c);
    c = base; c.segment[0].f_start_hz = 1.0; c.segment[0].f_end_hz = 2.0; refused(&c);
    c.segment[0].sweep_amplitude_V = 0.2;
    {
        sdre_excitation e;
        assert_int_equal(sdre_excitation_init(&e, &c), SDRE_OK);
    }
    c.segment[0].speed_m_s = 0.0; refused(&c);
    /* a second segment is checked as well */
    c = base; c.segment_count = 2u; c.segment[1] = base.segment[0];
    c.segment[1].duration_s = -1.0; refused(&c);
}

/* ------------------------------------------------------------------------------------------ */
/* The controller's command offset. */

typedef struct {
    sdre_hal_inputs in;
    sdre_hal_outputs last_out;
} hal_double;

static sdre_hal_status double_read(void *ctx, sdre_hal_inputs *in)
{
    *in = ((hal_double *)ctx)->in;
    return SDRE_HAL_OK;
}

static sdre_hal_status double_write(void *ctx, const sdre_hal_outputs *out)
{
    ((hal_double *)ctx)->last_out = *out;
    return SDRE_HAL_OK;
}

static const sdre_hal_ops k_ops = {double_read, double_write};

/* The command of one tick at a fixed reading, with the offset given. */
static double command_with_offset(double offset_V, bool estop, sdre_tick_report *r)
{
    static sdre_controller ctl;
    sdre_controller_config cfg;
    hal_double d;
    sdre_hal hal;
    sdre_setpoint sp;
    memset(&d, 0, sizeof d);
    memset(&sp, 0, sizeof sp);
    hal.ops = &k_ops;
    hal.ctx = &d;
    sdre_controller_config_default(&cfg);
    cfg.frozen_ticks = 0u;
    cfg.residual_abs_m = 0.0;
    cfg.startup_hold_s = 0.0;
    cfg.startup_speed_m_s = 0.0;
    assert_int_equal(sdre_controller_init(&ctl, &cfg), SDRE_OK);
    ASSERT_CLOSE(ctl.command_offset_V, 0.0, 0.0, 1.0);
    d.in.position_V = 0.001 / 0.02;
    d.in.pressure_a_V = 3e6 / 4e6;
    d.in.pressure_b_V = 3e6 / 4e6;
    d.in.spool_V = 0.0;
    d.in.estop_pressed = estop;
    assert_true(sdre_controller_set_command_offset(&ctl, offset_V));
    (void)sdre_controller_step(&ctl, &hal, 0.0, &sp, r);
    return d.last_out.valve_V;
}

static void test_controller_command_offset(void **state)
{
    sdre_tick_report r0, r1;
    sdre_controller ctl;
    double u0, u1;
    (void)state;
    u0 = command_with_offset(0.0, false, &r0);
    u1 = command_with_offset(0.3, false, &r1);
    assert_true(fabs(u0) < 5.0); /* unsaturated */
    ASSERT_CLOSE(u1 - u0, 0.3, 1e-12, 1.0);
    ASSERT_CLOSE(r1.u_unlimited_V - r0.u_unlimited_V, 0.3, 1e-12, 1.0);
    /* a safe tick sends the safe command whatever the offset */
    u1 = command_with_offset(0.3, true, &r1);
    ASSERT_CLOSE(u1, -0.01 / 0.49, 1e-12, 1.0);
    memset(&ctl, 0, sizeof ctl);
    assert_false(sdre_controller_set_command_offset(NULL, 0.1));
    assert_false(sdre_controller_set_command_offset(&ctl, (double)NAN));
    assert_false(sdre_controller_set_command_offset(&ctl, (double)INFINITY));
    ASSERT_CLOSE(ctl.command_offset_V, 0.0, 0.0, 1.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_profile),
        cmocka_unit_test(test_position_chirp),
        cmocka_unit_test(test_constant_frequency_chirp),
        cmocka_unit_test(test_ramp),
        cmocka_unit_test(test_ramp_with_sweep),
        cmocka_unit_test(test_command_chirp),
        cmocka_unit_test(test_sequencing),
        cmocka_unit_test(test_limits),
        cmocka_unit_test(test_null_arguments),
        cmocka_unit_test(test_invalid_configurations),
        cmocka_unit_test(test_controller_command_offset),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
