/* The reference of a SIL run from a trajectory table: linear interpolation for the paper mode and
 * the metrics, the firmware's smoother for the tracking mode's controller. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "sdre_sim_sil.h"
#include "sdre_trajectory.h"
#include "sim_test_util.h"

#define PI 3.14159265358979323846
#define RATE_HZ 1000.0
#define COUNT 5001u /* 5 s at 1 kHz */

static double table_t[COUNT], table_y[COUNT];
static sdre_sim_sil work; /* large: kept off the stack */

/* A smooth motion that starts and ends at rest: 30 mm at 0.8 Hz under a sin^2 envelope. */
static double motion_m(double t)
{
    const double e = sin(PI * t / 5.0);
    return 0.03 * e * e * sin(2.0 * PI * 0.8 * t);
}

static void fill_table(void)
{
    size_t i;
    for (i = 0; i < COUNT; ++i) {
        table_t[i] = (double)i / RATE_HZ;
        table_y[i] = motion_m(table_t[i]);
    }
}

static void table_reference(sdre_sim_reference *ref)
{
    memset(ref, 0, sizeof *ref);
    ref->use_trajectory = true;
    ref->trajectory.time_s = table_t;
    ref->trajectory.position_m = table_y;
    ref->trajectory.count = COUNT;
}

/* The table's linear interpolation at t, from the samples directly (t inside the table). */
static void interpolate(double t, double *y, double *slope)
{
    size_t i = (size_t)floor(t * RATE_HZ);
    if (i >= COUNT - 1u) {
        i = COUNT - 2u;
    }
    *slope = (table_y[i + 1u] - table_y[i]) * RATE_HZ;
    *y = table_y[i] + (table_y[i + 1u] - table_y[i]) * (t - table_t[i]) * RATE_HZ;
}

/* A smoother set up on its own from the same table. */
static void own_smoother(sdre_trajectory_smoother *s, double bandwidth_hz)
{
    sdre_trajectory_table tb;
    tb.time_s = table_t;
    tb.position_m = table_y;
    tb.count = COUNT;
    tb.sample_period_s = 1.0 / RATE_HZ;
    assert_int_equal(sdre_trajectory_smoother_init(s, &tb, bandwidth_hz), SDRE_OK);
}

/* Smoothed: the controller gets the firmware smoother's six values; the target stays the linear
 * interpolation with its slope and nothing above. */
static void test_smoothed_reference(void **state)
{
    static const double times[] = {-1.0, 0.0, 0.3337, 1.25, 2.5004, 4.9, 5.6, 9.0};
    sdre_sim_reference ref;
    sdre_trajectory_smoother s;
    size_t k, cursor = 0;
    (void)state;
    fill_table();
    table_reference(&ref);
    assert_near(sdre_sim_trajectory_sample_period(&ref.trajectory), 1e-3, 1e-18);
    assert_int_equal(sdre_sim_reference_smooth(&ref, 8.0), SDRE_OK);
    assert_true(ref.smooth_trajectory);
    own_smoother(&s, 8.0);
    for (k = 0; k < sizeof times / sizeof times[0]; ++k) {
        sdre_setpoint sp, target;
        sdre_flat_reference r;
        const double t = times[k];
        sdre_sim_reference_eval(&ref, t, &cursor, &sp);
        assert_int_equal(sdre_trajectory_smoother_eval(&s, t, &r), SDRE_OK);
        assert_near(sp.position_m, r.y[0], 1e-15);
        assert_near(sp.velocity_m_s, r.y[1], 1e-13 * (1.0 + fabs(r.y[1])));
        assert_near(sp.acceleration_m_s2, r.y[2], 1e-12 * (1.0 + fabs(r.y[2])));
        assert_near(sp.jerk_m_s3, r.y[3], 1e-11 * (1.0 + fabs(r.y[3])));
        assert_near(sp.snap_m_s4, r.y[4], 1e-10 * (1.0 + fabs(r.y[4])));
        assert_near(sp.crackle_m_s5, r.y[5], 1e-9 * (1.0 + fabs(r.y[5])));
        sdre_sim_reference_target(&ref, t, &cursor, &target);
        if (t > 0.0 && t < table_t[COUNT - 1u]) {
            double y, slope;
            interpolate(t, &y, &slope);
            assert_near(target.position_m, y, 1e-15);
            assert_near(target.velocity_m_s, slope, 1e-12);
        } else {
            assert_true(target.position_m == (t <= 0.0 ? table_y[0] : table_y[COUNT - 1u]));
            assert_true(target.velocity_m_s == 0.0);
        }
        assert_true(target.acceleration_m_s2 == 0.0 && target.jerk_m_s3 == 0.0 &&
                    target.snap_m_s4 == 0.0 && target.crackle_m_s5 == 0.0);
    }
    /* inside the table the smoothed motion is close to the smooth motion the table samples
     * (the kernel keeps 1 - 1.25 (0.8/8)^4 of 0.8 Hz) and its rate is the motion's rate */
    {
        sdre_setpoint sp;
        const double t = 2.2, h = 1e-6;
        sdre_sim_reference_eval(&ref, t, &cursor, &sp);
        assert_near(sp.position_m, motion_m(t), 1e-5);
        assert_near(sp.velocity_m_s, (motion_m(t + h) - motion_m(t - h)) / (2.0 * h), 1e-4);
    }
}

/* Without smoothing (the paper mode) the controller's setpoint is the target itself. */
static void test_unsmoothed_reference(void **state)
{
    sdre_sim_reference ref;
    size_t cursor_a = 0, cursor_b = 0;
    double t;
    (void)state;
    fill_table();
    table_reference(&ref);
    for (t = -0.5; t < 6.0; t += 0.0371) {
        sdre_setpoint sp, target;
        sdre_sim_reference_eval(&ref, t, &cursor_a, &sp);
        sdre_sim_reference_target(&ref, t, &cursor_b, &target);
        assert_memory_equal(&sp, &target, sizeof sp);
    }
}

/* The smoother's conditions: a uniform table, a bandwidth its sample period supports, a
 * trajectory at all. Refused set-ups leave the reference as it was. */
static void test_smooth_refused(void **state)
{
    sdre_sim_reference ref, before;
    (void)state;
    fill_table();
    table_reference(&ref);
    before = ref;
    /* h/dt >= 16 samples: at most 1.441/(16 x 1 ms) = 90 Hz; the window at most 2048 taps */
    assert_int_equal(sdre_sim_reference_smooth(&ref, 95.0), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_sim_reference_smooth(&ref, 1.0), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_sim_reference_smooth(&ref, 0.0), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_sim_reference_smooth(&ref, NAN), SDRE_INVALID_INPUT);
    assert_memory_equal(&ref, &before, sizeof ref);
    /* one sample off the grid by 1 % of a step */
    table_t[1234] += 1e-5;
    assert_int_equal(sdre_sim_reference_smooth(&ref, 8.0), SDRE_INVALID_INPUT);
    assert_memory_equal(&ref, &before, sizeof ref);
    table_t[1234] -= 1e-5;
    assert_int_equal(sdre_sim_reference_smooth(&ref, 90.0), SDRE_OK);
    assert_int_equal(sdre_sim_reference_smooth(NULL, 8.0), SDRE_INVALID_INPUT);
    ref.use_trajectory = false;
    ref.smooth_trajectory = false;
    assert_int_equal(sdre_sim_reference_smooth(&ref, 8.0), SDRE_INVALID_INPUT);
    assert_false(ref.smooth_trajectory);
    assert_true(isnan(sdre_sim_trajectory_sample_period(NULL)));
}

/* What the run's observer and metrics see in the tracking mode with a smoothed table. */
typedef struct run_check {
    sdre_trajectory_smoother smoother;
    double window_start_s;
    double max_error_table_m;    /* max |y - table(t)| in the window, from the samples */
    double max_error_smoothed_m; /* max |y - smoothed(t)| in the window */
    double worst_setpoint_m;     /* largest |setpoint - table(t)| seen */
    double worst_demand_m;       /* largest |demand - smoother(t)| seen */
    size_t ticks;
} run_check;

static void check_tick(void *user, const sdre_sim_tick *tick)
{
    run_check *c = (run_check *)user;
    const double t = tick->time_s;
    const double y = tick->true_state[SDRE_X_Y];
    double yt, slope;
    sdre_flat_reference r;
    c->ticks++;
    if (t <= 0.0 || t >= table_t[COUNT - 1u]) {
        return;
    }
    interpolate(t, &yt, &slope);
    assert_int_equal(sdre_trajectory_smoother_eval(&c->smoother, t, &r), SDRE_OK);
    c->worst_setpoint_m = fmax(c->worst_setpoint_m, fabs(tick->setpoint.position_m - yt));
    c->worst_demand_m = fmax(c->worst_demand_m, fabs(tick->demand.position_m - r.y[0]) +
                                                    fabs(tick->demand.crackle_m_s5 - r.y[5]) /
                                                        (1.0 + fabs(r.y[5])));
    if (t >= c->window_start_s) {
        c->max_error_table_m = fmax(c->max_error_table_m, fabs(y - yt));
        c->max_error_smoothed_m = fmax(c->max_error_smoothed_m, fabs(y - r.y[0]));
    }
}

static void test_smoothed_run(void **state)
{
    static run_check c;
    sdre_sim_sil_config cfg;
    sdre_sim_metrics m;
    (void)state;
    fill_table();
    memset(&c, 0, sizeof c);
    sdre_sim_sil_config_paper(&cfg);
    cfg.controller.mode = SDRE_MODE_TRACKING;
    table_reference(&cfg.reference);
    assert_int_equal(sdre_sim_reference_smooth(&cfg.reference, 8.0), SDRE_OK);
    cfg.duration_s = 5.0;
    cfg.metrics_start_s = 1.0;
    own_smoother(&c.smoother, 8.0);
    c.window_start_s = 1.0;
    assert_int_equal(sdre_sim_sil_run(&cfg, &work, check_tick, &c, &m), SDRE_SIM_SIL_COMPLETED);
    printf("# smoothed table, tracking: max |y - table| %.4g m, max |y - smoothed| %.4g m, "
           "faults 0x%x\n",
           m.max_abs_error_m, c.max_error_smoothed_m, (unsigned)m.faults);
    assert_int_equal(c.ticks, 5000u);
    assert_true(c.worst_setpoint_m <= 1e-15);
    assert_true(c.worst_demand_m <= 1e-9);
    /* the metrics measure against the table, not against what the controller was given */
    assert_near(m.max_abs_error_m, c.max_error_table_m, 1e-15);
    assert_true(m.max_abs_error_m != c.max_error_smoothed_m);
    assert_int_equal(m.faults, 0u);
    /* a 30 mm, 0.8 Hz motion well inside the valve's capacity */
    assert_true(m.max_abs_error_m < 5e-4);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_smoothed_reference),
        cmocka_unit_test(test_unsmoothed_reference),
        cmocka_unit_test(test_smooth_refused),
        cmocka_unit_test(test_smoothed_run),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
