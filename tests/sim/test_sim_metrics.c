/* The SIL run's metrics recomputed from its own per-tick record (sdre_sim_tick): the window,
 * every metric's sign and magnitude, against the reference the metrics name (not the demand),
 * and the pass bound of sdre_sim_metrics_within_bound(). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "sdre_sim_sil.h"
#include "sim_test_util.h"

#define MAX_TICKS 5000u

static const double k_two_pi = 6.283185307179586476925286766559;

/* What the callback sees of each tick. */
typedef struct record {
    size_t count;
    double time_s[MAX_TICKS];
    double y_m[MAX_TICKS];
    double y_ref_m[MAX_TICKS];
    double y_demand_m[MAX_TICKS];
    double u_V[MAX_TICKS];
} record;

static sdre_sim_sil work; /* large: kept off the stack */
static record rec;

static void on_tick(void *user, const sdre_sim_tick *tick)
{
    record *r = (record *)user;
    if (r->count < MAX_TICKS) {
        r->time_s[r->count] = tick->time_s;
        r->y_m[r->count] = tick->true_state[SDRE_X_Y];
        r->y_ref_m[r->count] = tick->setpoint.position_m;
        r->y_demand_m[r->count] = tick->demand.position_m;
        r->u_V[r->count] = tick->report->u_V;
        ++r->count;
    }
}

/* The metrics of the window t >= start from the record, by their definitions in
 * sdre_sim_sil.h; the sine's amplitude and phase by projection on sin and cos, exact over
 * the window's whole periods (1 kHz samples of 1 Hz). */
typedef struct expected {
    uint32_t window_ticks;
    double max_abs_error_m, rms_error_m, p2p_error_m, max_abs_u_V, max_abs_position_m;
    double amplitude_error_m, phase_lag_s;
} expected;

static void expect_from_record(const record *r, double start_s, double frequency_hz,
                               expected *e)
{
    double sum_sq = 0.0, y_hi = -1e300, y_lo = 1e300, d_hi = -1e300, d_lo = 1e300;
    double sy = 0.0, cy = 0.0, sd = 0.0, cd = 0.0, dphi;
    const double w = k_two_pi * frequency_hz;
    size_t i;
    memset(e, 0, sizeof *e);
    for (i = 0; i < r->count; ++i) {
        const double t = r->time_s[i], y = r->y_m[i], d = r->y_ref_m[i];
        const double err = y - d;
        if (t < start_s - 1e-6) {
            continue;
        }
        e->window_ticks++;
        e->max_abs_error_m = fmax(e->max_abs_error_m, fabs(err));
        sum_sq += err * err;
        y_hi = fmax(y_hi, y);
        y_lo = fmin(y_lo, y);
        d_hi = fmax(d_hi, d);
        d_lo = fmin(d_lo, d);
        e->max_abs_u_V = fmax(e->max_abs_u_V, fabs(r->u_V[i]));
        e->max_abs_position_m = fmax(e->max_abs_position_m, fabs(y));
        sy += y * sin(w * t);
        cy += y * cos(w * t);
        sd += d * sin(w * t);
        cd += d * cos(w * t);
    }
    e->rms_error_m = sqrt(sum_sq / (double)e->window_ticks);
    e->p2p_error_m = (y_hi - y_lo) - (d_hi - d_lo);
    e->amplitude_error_m = 2.0 * (hypot(sy, cy) - hypot(sd, cd)) / (double)e->window_ticks;
    /* y = A sin(wt + phi): the reference's phase minus the plant's, over w, is the lag */
    dphi = atan2(cd, sd) - atan2(cy, sy);
    e->phase_lag_s = dphi / w;
}

static void check_metrics(const sdre_sim_sil_config *cfg, const sdre_sim_metrics *m)
{
    expected e;
    expect_from_record(&rec, cfg->metrics_start_s, cfg->reference.sine.frequency_hz, &e);
    assert_int_equal(m->window_ticks, e.window_ticks);
    assert_near(m->max_abs_error_m, e.max_abs_error_m, 1e-15);
    assert_near(m->rms_error_m, e.rms_error_m, 1e-12 * e.rms_error_m);
    assert_near(m->p2p_error_m, e.p2p_error_m, 1e-15);
    assert_near(m->max_abs_u_V, e.max_abs_u_V, 0.0);
    assert_near(m->max_abs_position_m, e.max_abs_position_m, 0.0);
    assert_true(m->has_sine_fit);
    assert_near(m->amplitude_error_m, e.amplitude_error_m, 1e-8);
    assert_near(m->phase_lag_s, e.phase_lag_s, 1e-6);
}

/* The paper's scenario: 5 s, metrics from 1 s, so exactly 4000 ticks in the window. */
static void test_paper_window_and_signs(void **state)
{
    sdre_sim_sil_config cfg;
    sdre_sim_metrics m;
    (void)state;
    sdre_sim_sil_config_paper(&cfg);
    memset(&rec, 0, sizeof rec);
    assert_int_equal(sdre_sim_sil_run(&cfg, &work, on_tick, &rec, &m), SDRE_SIM_SIL_COMPLETED);
    assert_int_equal(rec.count, 5000);
    assert_int_equal(m.window_ticks, 4000);
    check_metrics(&cfg, &m);
    /* the plant lags the reference */
    assert_true(m.phase_lag_s > 0.0);
}

/* A sine about -0.05 m (every position negative) and a 2 mm step of the demand over [2, 3) s
 * (the rig's setpoint fault): the metrics compare with the reference, not the demand. */
static void test_offset_sine_against_reference(void **state)
{
    sdre_sim_sil_config cfg;
    sdre_sim_metrics m;
    size_t i, stepped = 0;
    (void)state;
    sdre_sim_sil_config_paper(&cfg);
    cfg.reference.sine.offset_m = -0.05;
    cfg.reference.sine.amplitude_m = 0.02;
    cfg.rig.initial_position_m = -0.05;
    cfg.rig.setpoint_fault.kind = SDRE_SIM_FAULT_OFFSET;
    cfg.rig.setpoint_fault.start_s = 2.0;
    cfg.rig.setpoint_fault.end_s = 3.0;
    cfg.rig.setpoint_fault.value_V = 0.002; /* metres */
    memset(&rec, 0, sizeof rec);
    assert_int_equal(sdre_sim_sil_run(&cfg, &work, on_tick, &rec, &m), SDRE_SIM_SIL_COMPLETED);
    for (i = 0; i < rec.count; ++i) {
        assert_true(rec.time_s[i] < 1.0 || rec.y_m[i] < 0.0);
        if (rec.y_demand_m[i] != rec.y_ref_m[i]) {
            ++stepped;
        }
    }
    assert_int_equal(stepped, 1000);
    check_metrics(&cfg, &m);
    /* the plant followed the 2 mm step: against the reference that is an error of about 2 mm */
    assert_true(m.max_abs_error_m > 0.0015);
}

/* The pass bound: max |error| <= 0.045 s x peak reference speed + 1 mm, inside the stroke. */
static void test_within_bound(void **state)
{
    sdre_sim_metrics m;
    (void)state;
    memset(&m, 0, sizeof m);
    m.peak_reference_speed_m_s = 0.25; /* bound 0.01225 m */
    m.max_abs_position_run_m = 0.1;
    m.max_abs_error_m = 0.0122;
    assert_true(sdre_sim_metrics_within_bound(&m, 0.2));
    m.max_abs_error_m = 0.0123;
    assert_false(sdre_sim_metrics_within_bound(&m, 0.2));
    m.peak_reference_speed_m_s = 0.0; /* bound 1 mm */
    m.max_abs_error_m = 0.00099;
    assert_true(sdre_sim_metrics_within_bound(&m, 0.2));
    m.max_abs_error_m = 0.00101;
    assert_false(sdre_sim_metrics_within_bound(&m, 0.2));
    m.max_abs_error_m = 0.0;
    m.max_abs_position_run_m = 0.21;
    assert_false(sdre_sim_metrics_within_bound(&m, 0.2));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_paper_window_and_signs),
        cmocka_unit_test(test_offset_sine_against_reference),
        cmocka_unit_test(test_within_bound),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
