/* Software in the loop: the controller against the simulated rig, end to end. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "sdre_sim_sil.h"
#include "sim_test_util.h"

static sdre_sim_sil work; /* large: kept off the stack */

static sdre_sim_sil_outcome run(const sdre_sim_sil_config *cfg, sdre_sim_metrics *m)
{
    return sdre_sim_sil_run(cfg, &work, NULL, NULL, m);
}

static void print_metrics(const char *what, const sdre_sim_metrics *m)
{
    printf("# %s: max err %.6g m, rms %.6g m, p2p %.6g m, lag %.6g s, max |u| %.4g V, "
           "max |y| %.4g m, holds %u, faults 0x%x\n",
           what, m->max_abs_error_m, m->rms_error_m, m->p2p_error_m, m->phase_lag_s,
           m->max_abs_u_V, m->max_abs_position_run_m, (unsigned)m->gain_holds,
           (unsigned)m->faults);
}

/* The rig's transducers and converters are the inverse of the controller's default
 * calibration (y = 0.02 m/V, P = 4e6 Pa/V, ve = 1 V/V, +/-10 V DAC). */
static void test_calibration_matches_controller(void **state)
{
    sdre_controller_config c;
    sdre_sim_rig_config r;
    (void)state;
    sdre_controller_config_default(&c);
    sdre_sim_rig_config_default(&r);
    assert_near(c.position.scale_SI_per_V * r.sensor[SDRE_SIM_CH_POSITION].scale_V_per_SI, 1.0,
                1e-15);
    assert_near(c.pressure_a.scale_SI_per_V * r.sensor[SDRE_SIM_CH_PRESSURE_A].scale_V_per_SI,
                1.0, 1e-15);
    assert_near(c.pressure_b.scale_SI_per_V * r.sensor[SDRE_SIM_CH_PRESSURE_B].scale_V_per_SI,
                1.0, 1e-15);
    assert_near(c.spool.scale_SI_per_V * r.sensor[SDRE_SIM_CH_SPOOL].scale_V_per_SI, 1.0, 1e-15);
    assert_near(c.position.offset_SI, -r.sensor[SDRE_SIM_CH_POSITION].offset_V *
                                          c.position.scale_SI_per_V, 1e-15);
    assert_true(c.dac_min_V == r.dac_min_V && c.dac_max_V == r.dac_max_V);
    assert_true(c.tick_s == r.tick_s);
}

/* Paper mode (0.04 m, 1 Hz, noise and estimation on, controller defaults) reproduces the
 * paper's results within the project's target ranges. */
static void test_paper_metrics(void **state)
{
    sdre_sim_sil_config cfg;
    sdre_sim_metrics m;
    (void)state;
    sdre_sim_sil_config_paper(&cfg);
    assert_int_equal(run(&cfg, &m), SDRE_SIM_SIL_COMPLETED);
    print_metrics("paper", &m);
    assert_int_equal(m.ticks, 5000);
    assert_int_equal(m.faults, 0);
    assert_true(m.has_sine_fit);
    assert_in_range_d(m.max_abs_error_m, 0.006, 0.010);
    assert_in_range_d(fabs(m.p2p_error_m), 0.00025, 0.0025);
    assert_in_range_d(m.phase_lag_s, 0.020, 0.040);
    assert_true(m.max_abs_position_run_m < 0.2);
}

/* Halving the plant's integration step changes no metric by 1 % or more. */
static void test_step_halving(void **state)
{
    sdre_sim_sil_config cfg;
    sdre_sim_metrics a, b;
    (void)state;
    sdre_sim_sil_config_paper(&cfg);
    assert_int_equal(run(&cfg, &a), SDRE_SIM_SIL_COMPLETED);
    cfg.rig.substeps *= 2u;
    assert_int_equal(run(&cfg, &b), SDRE_SIM_SIL_COMPLETED);
    print_metrics("10 sub-steps", &a);
    print_metrics("20 sub-steps", &b);
    assert_near(b.max_abs_error_m, a.max_abs_error_m, 0.01 * a.max_abs_error_m);
    assert_near(b.rms_error_m, a.rms_error_m, 0.01 * a.rms_error_m);
    assert_near(b.p2p_error_m, a.p2p_error_m, 0.01 * fabs(a.p2p_error_m));
    assert_near(b.phase_lag_s, a.phase_lag_s, 0.01 * a.phase_lag_s);
    assert_near(b.amplitude_error_m, a.amplitude_error_m, 0.01 * fabs(a.amplitude_error_m));
    assert_near(b.max_abs_u_V, a.max_abs_u_V, 0.01 * a.max_abs_u_V);
}

/* The same seed reproduces a run exactly; another seed gives other noise but close metrics. */
static void test_seed_reproducible(void **state)
{
    sdre_sim_sil_config cfg;
    sdre_sim_metrics a, b, c;
    (void)state;
    sdre_sim_sil_config_paper(&cfg);
    cfg.duration_s = 2.0;
    assert_int_equal(run(&cfg, &a), SDRE_SIM_SIL_COMPLETED);
    assert_int_equal(run(&cfg, &b), SDRE_SIM_SIL_COMPLETED);
    assert_true(a.max_abs_error_m == b.max_abs_error_m && a.rms_error_m == b.rms_error_m &&
                a.max_abs_u_V == b.max_abs_u_V);
    cfg.rig.seed = 99u;
    assert_int_equal(run(&cfg, &c), SDRE_SIM_SIL_COMPLETED);
    assert_true(c.max_abs_u_V != a.max_abs_u_V);
    assert_near(c.max_abs_error_m, a.max_abs_error_m, 0.05 * a.max_abs_error_m);
}

static void set_param(sdre_model_params *p, const char *name, double factor)
{
    const size_t idx = sdre_model_param_find(name);
    assert_true(idx < sdre_model_param_count());
    *sdre_model_param_field(p, idx) *= factor;
}

/* Model mismatch: the plant 20-30 % off the controller's model. Finite, inside the stroke,
 * max error <= peak reference speed x 45 ms + 1 mm. */
static void test_robust_to_mismatch(void **state)
{
    static const struct {
        const char *name[4];
        double factor[4];
    } cases[] = {
        {{"m", "beta", "sigma", "kqp"}, {1.30, 0.75, 1.20, 0.80}},
        {{"m", "beta", "sigma", "kqn"}, {0.70, 1.25, 0.80, 0.80}},
        {{"Fc", "wn", "kqp", "kqn"}, {1.30, 0.80, 1.20, 1.20}},
        {{"vep", "ven", "V0", "zeta"}, {1.30, 1.30, 1.25, 0.75}},
    };
    size_t i, j;
    (void)state;
    for (i = 0; i < sizeof(cases) / sizeof(cases[0]); ++i) {
        sdre_sim_sil_config cfg;
        sdre_sim_metrics m;
        sdre_sim_sil_config_paper(&cfg);
        for (j = 0; j < 4; ++j) {
            set_param(&cfg.rig.plant.model, cases[i].name[j], cases[i].factor[j]);
        }
        assert_int_equal(run(&cfg, &m), SDRE_SIM_SIL_COMPLETED);
        print_metrics("mismatch", &m);
        assert_int_equal(m.faults, 0);
        assert_true(sdre_sim_metrics_within_bound(&m, 0.2));
    }
}

/* Other amplitudes and frequencies inside the valve's capacity (about 0.6 m/s against the
 * viscous load with the paper's flow gain at 60 bar): completes within the bound. The slowest
 * smallest sine (0.005 m, 0.1 Hz, 3.1 mm/s) is where the valve dead band's static error floor
 * (vep - ve0)(1 + ke K_ve) / (ke K_y), 0.88 mm at q = 1e6, meets the 1 mm constant of the bound. */
static void test_amplitude_frequency_grid(void **state)
{
    static const double cases[][2] = {
        {0.005, 0.1}, {0.01, 0.2}, {0.01, 3.0}, {0.04, 0.2}, {0.04, 2.0},
        {0.1, 0.2},   {0.1, 0.8},  {0.15, 0.5},
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof(cases) / sizeof(cases[0]); ++i) {
        sdre_sim_sil_config cfg;
        sdre_sim_metrics m;
        sdre_sim_sil_config_paper(&cfg);
        cfg.reference.sine.amplitude_m = cases[i][0];
        cfg.reference.sine.frequency_hz = cases[i][1];
        cfg.metrics_start_s = 1.0 / cases[i][1];
        cfg.duration_s = cfg.metrics_start_s + 3.0 / cases[i][1] > 5.0
                             ? cfg.metrics_start_s + 3.0 / cases[i][1]
                             : 5.0;
        assert_int_equal(run(&cfg, &m), SDRE_SIM_SIL_COMPLETED);
        print_metrics("grid", &m);
        assert_int_equal(m.faults, 0);
        assert_true(sdre_sim_metrics_within_bound(&m, 0.2));
    }
}

/* The position estimate of the critically damped state-variable filter w^2 / (s + w)^2 lags the
 * motion by its low-frequency group delay 2 / w (w = 2 pi bandwidth), and the first-order hold
 * adds no sampling delay: rms(y_est - y) = (2 / w) rms(ydot) for the 1 Hz motion (noise off). */
typedef struct lag_sums {
    double err_sq;
    double speed_sq;
} lag_sums;

static void lag_tick(void *user, const sdre_sim_tick *tk)
{
    lag_sums *s = (lag_sums *)user;
    if (tk->time_s >= 1.0) {
        const double e = tk->report->state[SDRE_X_Y] - tk->true_state[SDRE_X_Y];
        s->err_sq += e * e;
        s->speed_sq += tk->true_state[SDRE_X_YDOT] * tk->true_state[SDRE_X_YDOT];
    }
}

static void test_position_filter_delay(void **state)
{
    static const double bandwidths_hz[] = {80.0, 160.0};
    size_t i;
    (void)state;
    for (i = 0; i < 2u; ++i) {
        sdre_sim_sil_config cfg;
        sdre_sim_metrics m;
        lag_sums s = {0.0, 0.0};
        const double delay_s = 2.0 / (2.0 * 3.14159265358979323846 * bandwidths_hz[i]);
        sdre_sim_sil_config_paper(&cfg);
        cfg.rig.noise = false;
        cfg.controller.position_filter_hz = bandwidths_hz[i];
        assert_int_equal(sdre_sim_sil_run(&cfg, &work, lag_tick, &s, &m),
                         SDRE_SIM_SIL_COMPLETED);
        printf("# position filter %g Hz: rms(y_est - y) / rms(ydot) = %.4g ms, 2/w = %.4g ms\n",
               bandwidths_hz[i], 1e3 * sqrt(s.err_sq / s.speed_sq), 1e3 * delay_s);
        assert_near(sqrt(s.err_sq / s.speed_sq), delay_s, 0.05 * delay_s);
    }
}

/* Trajectory table: linear interpolation, velocity from the slope, held outside the table. */
static void test_trajectory_reference(void **state)
{
    static const double t[] = {0.0, 1.0, 2.0, 4.0};
    static const double y[] = {0.0, 0.05, 0.05, -0.05};
    sdre_sim_reference ref;
    sdre_setpoint sp;
    size_t cursor = 0;
    (void)state;
    memset(&ref, 0, sizeof(ref));
    ref.use_trajectory = true;
    ref.trajectory.time_s = t;
    ref.trajectory.position_m = y;
    ref.trajectory.count = 4u;
    sdre_sim_reference_eval(&ref, -1.0, &cursor, &sp);
    assert_true(sp.position_m == 0.0 && sp.velocity_m_s == 0.0);
    sdre_sim_reference_eval(&ref, 0.5, &cursor, &sp);
    assert_near(sp.position_m, 0.025, 1e-15);
    assert_near(sp.velocity_m_s, 0.05, 1e-15);
    sdre_sim_reference_eval(&ref, 3.0, &cursor, &sp);
    assert_near(sp.position_m, 0.0, 1e-15);
    assert_near(sp.velocity_m_s, -0.05, 1e-15);
    sdre_sim_reference_eval(&ref, 1.5, &cursor, &sp); /* backwards in time */
    assert_near(sp.position_m, 0.05, 1e-15);
    assert_near(sp.velocity_m_s, 0.0, 1e-15);
    sdre_sim_reference_eval(&ref, 9.0, &cursor, &sp);
    assert_true(sp.position_m == -0.05 && sp.velocity_m_s == 0.0);
}

static void test_trajectory_run(void **state)
{
    static const double t[] = {0.0, 0.5, 1.5, 2.5, 3.3, 4.0, 5.0};
    static const double y[] = {0.0, 0.0, 0.05, 0.05, -0.03, 0.0, 0.0};
    sdre_sim_sil_config cfg;
    sdre_sim_metrics m;
    (void)state;
    sdre_sim_sil_config_paper(&cfg);
    cfg.reference.use_trajectory = true;
    cfg.reference.trajectory.time_s = t;
    cfg.reference.trajectory.position_m = y;
    cfg.reference.trajectory.count = 7u;
    cfg.metrics_start_s = 1.0;
    assert_int_equal(run(&cfg, &m), SDRE_SIM_SIL_COMPLETED);
    print_metrics("trajectory", &m);
    assert_false(m.has_sine_fit);
    assert_near(m.peak_reference_speed_m_s, 0.1, 1e-12);
    assert_true(sdre_sim_metrics_within_bound(&m, 0.2));
}

/* Fault injection: a NaN position reading latches the position fault; the valve goes to its
 * safe command and the mass comes to rest, inside the stroke. */
typedef struct fault_watch {
    double fault_time_s;
    double last_moving_s;
    uint32_t first_faults;
} fault_watch;

static void watch_tick(void *user, const sdre_sim_tick *tk)
{
    fault_watch *w = (fault_watch *)user;
    if (tk->report->faults != 0u && w->first_faults == 0u) {
        w->first_faults = tk->report->faults;
        w->fault_time_s = tk->time_s;
    }
    if (tk->true_state[SDRE_X_YDOT] != 0.0) {
        w->last_moving_s = tk->time_s;
    }
}

static void check_fault_stops(sdre_sim_sil_config *cfg, uint32_t expected_bit)
{
    sdre_sim_metrics m;
    fault_watch w = {-1.0, -1.0, 0u};
    assert_int_equal(sdre_sim_sil_run(cfg, &work, watch_tick, &w, &m), SDRE_SIM_SIL_COMPLETED);
    assert_true((w.first_faults & expected_bit) != 0u);
    assert_near(w.fault_time_s, 2.0, 1.5e-3);
    assert_true((m.faults & expected_bit) != 0u);
    assert_true(m.fault_ticks >= 2999u);
    /* spool centred: the mass stops within 0.2 s of the fault and stays */
    assert_true(w.last_moving_s < 2.2);
    assert_true(m.max_abs_position_run_m < 0.2);
}

static void test_fault_nan_position(void **state)
{
    sdre_sim_sil_config cfg;
    (void)state;
    sdre_sim_sil_config_paper(&cfg);
    cfg.rig.fault[SDRE_SIM_CH_POSITION].kind = SDRE_SIM_FAULT_NAN;
    cfg.rig.fault[SDRE_SIM_CH_POSITION].start_s = 2.0;
    cfg.rig.fault[SDRE_SIM_CH_POSITION].end_s = INFINITY;
    check_fault_stops(&cfg, SDRE_FAULT_POSITION_SENSOR);
}

static void test_fault_dropout(void **state)
{
    sdre_sim_sil_config cfg;
    (void)state;
    sdre_sim_sil_config_paper(&cfg);
    cfg.rig.fault[SDRE_SIM_CH_PRESSURE_A].kind = SDRE_SIM_FAULT_DROPOUT;
    cfg.rig.fault[SDRE_SIM_CH_PRESSURE_A].start_s = 2.0;
    cfg.rig.fault[SDRE_SIM_CH_PRESSURE_A].end_s = INFINITY;
    check_fault_stops(&cfg, SDRE_FAULT_HAL_READ);
}

static void test_fault_open_wire(void **state)
{
    sdre_sim_sil_config cfg;
    (void)state;
    sdre_sim_sil_config_paper(&cfg);
    cfg.rig.fault[SDRE_SIM_CH_SPOOL].kind = SDRE_SIM_FAULT_FIXED;
    cfg.rig.fault[SDRE_SIM_CH_SPOOL].start_s = 2.0;
    cfg.rig.fault[SDRE_SIM_CH_SPOOL].end_s = INFINITY;
    cfg.rig.fault[SDRE_SIM_CH_SPOOL].value_V = 12.0; /* rail */
    check_fault_stops(&cfg, SDRE_FAULT_SPOOL_SENSOR);
}

static void test_estop(void **state)
{
    sdre_sim_sil_config cfg;
    (void)state;
    sdre_sim_sil_config_paper(&cfg);
    cfg.rig.estop.kind = SDRE_SIM_FAULT_FIXED;
    cfg.rig.estop.start_s = 2.0;
    cfg.rig.estop.end_s = INFINITY;
    check_fault_stops(&cfg, SDRE_FAULT_ESTOP);
    assert_false(work.rig.valve_enable);
}

/* A frozen position reading: the valve keeps passing flow (the frozen error drives the command
 * to the rail) while the reading stands still. The residual detector sees the flow the reading
 * does not show at the end of the first 20 ms block; the frozen-reading detector latches as well
 * once the reading has not changed for 100 ticks (it watches the readings also while the loop is
 * stopped). Bounds from the physics, not from a run: while the valve drives the mass the load
 * pressure opposes the motion, so the speed stays below the valve's no-load speed
 * k_qp (10 k_e + v_e0 - v_ep) sqrt(P_s) / A_p = 0.67 m/s; within 40 ms it travels at most 27 mm
 * from the 0.04 m reference amplitude; then it stops (spool centred, inside the dead band). */
static void test_fault_stuck_position_detected(void **state)
{
    sdre_sim_sil_config cfg;
    sdre_sim_metrics m;
    fault_watch w = {-1.0, -1.0, 0u};
    (void)state;
    sdre_sim_sil_config_paper(&cfg);
    cfg.rig.fault[SDRE_SIM_CH_POSITION].kind = SDRE_SIM_FAULT_STUCK;
    cfg.rig.fault[SDRE_SIM_CH_POSITION].start_s = 2.0;
    cfg.rig.fault[SDRE_SIM_CH_POSITION].end_s = INFINITY;
    assert_int_equal(sdre_sim_sil_run(&cfg, &work, watch_tick, &w, &m), SDRE_SIM_SIL_COMPLETED);
    print_metrics("stuck position", &m);
    printf("# stuck position: latched 0x%x at %.4f s, last moving %.4f s\n",
           (unsigned)w.first_faults, w.fault_time_s, w.last_moving_s);
    assert_int_equal(w.first_faults, SDRE_FAULT_POSITION_RESIDUAL);
    assert_int_equal(m.faults, SDRE_FAULT_POSITION_RESIDUAL | SDRE_FAULT_POSITION_FROZEN);
    assert_true(w.fault_time_s >= 2.0 && w.fault_time_s <= 2.0 + 0.04);
    assert_near(m.first_fault_s, w.fault_time_s, 1e-12);
    assert_true(w.last_moving_s < 2.3);
    assert_true(m.max_abs_position_run_m < 0.04 + 0.67 * 0.04);
    assert_true(sdre_sim_plant_finite(&work.rig.plant));
}

static void test_bad_config(void **state)
{
    sdre_sim_sil_config cfg;
    sdre_sim_metrics m;
    (void)state;
    sdre_sim_sil_config_paper(&cfg);
    cfg.controller.r = 0.0;
    assert_int_equal(run(&cfg, &m), SDRE_SIM_SIL_BAD_CONFIG);
    sdre_sim_sil_config_paper(&cfg);
    cfg.rig.substeps = 0u;
    assert_int_equal(run(&cfg, &m), SDRE_SIM_SIL_BAD_CONFIG);
    sdre_sim_sil_config_paper(&cfg);
    cfg.duration_s = NAN;
    assert_int_equal(run(&cfg, &m), SDRE_SIM_SIL_BAD_CONFIG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_calibration_matches_controller),
        cmocka_unit_test(test_paper_metrics),
        cmocka_unit_test(test_step_halving),
        cmocka_unit_test(test_seed_reproducible),
        cmocka_unit_test(test_robust_to_mismatch),
        cmocka_unit_test(test_amplitude_frequency_grid),
        cmocka_unit_test(test_position_filter_delay),
        cmocka_unit_test(test_trajectory_reference),
        cmocka_unit_test(test_trajectory_run),
        cmocka_unit_test(test_fault_nan_position),
        cmocka_unit_test(test_fault_dropout),
        cmocka_unit_test(test_fault_open_wire),
        cmocka_unit_test(test_estop),
        cmocka_unit_test(test_fault_stuck_position_detected),
        cmocka_unit_test(test_bad_config),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
