/* The specimen-force observer against closed forms (its error poles, a constant force under a
 * known motion, a linear spring along a sine, the stuck rod whose friction takes the pressure's
 * swing), and the specimen force in the inverse, the demand and the controller. */
#include "test_util.h"
#include "sdre_estimator.h"
#include "sdre_inverse.h"
#include "sdre_demand.h"
#include "sdre_controller.h"

#include <string.h>

#define PI 3.14159265358979323846
#define TICK 1e-3

/* The load pressure the model's force balance (7) needs for the motion y(t) with the specimen
 * force F: A_p P_L = m a + sigma v + (F_c + mu N) sgn(v) + F. */
static double load_pressure(const sdre_model_params *p, double v, double a, double force_N)
{
    const double fs = p->coulomb_friction_N + p->guide_friction_coeff * p->guide_normal_load_N;
    const double friction = v > 0.0 ? fs : (v < 0.0 ? -fs : 0.0);
    return (p->mass_kg * a + p->viscous_friction_Ns_m * v + friction + force_N) /
           p->piston_area_m2;
}

static void test_error_poles(void **state)
{
    /* the gains put the four error poles at -w: s^4 + (a + l0) s^3 + (a l0 + l1) s^2
     * - (l2/m) s - l3/m = (s + w)^4, a = sigma/m */
    sdre_model_params p;
    sdre_force_observer obs;
    const double w = 2.0 * PI * 12.0;
    double a;
    (void)state;
    sdre_model_params_default(&p);
    sdre_force_observer_init(&obs, &p, 12.0, 0.005, TICK);
    a = p.viscous_friction_Ns_m / p.mass_kg;
    ASSERT_CLOSE(a + obs.gain[0], 4.0 * w, 1e-14, 0.0);
    ASSERT_CLOSE(a * obs.gain[0] + obs.gain[1], 6.0 * w * w, 1e-14, 0.0);
    ASSERT_CLOSE(-obs.gain[2] / p.mass_kg, 4.0 * w * w * w, 1e-14, 0.0);
    ASSERT_CLOSE(-obs.gain[3] / p.mass_kg, w * w * w * w, 1e-14, 0.0);
    ASSERT_CLOSE(obs.friction_N, 950.0 + 0.01 * 4326.0, 1e-15, 0.0);
    assert_false(obs.primed);
    assert_true(obs.force_N == 0.0 && obs.force_rate_N_s == 0.0);
}

static void test_priming_restart_null(void **state)
{
    sdre_model_params p;
    sdre_force_observer obs;
    (void)state;
    sdre_model_params_default(&p);
    sdre_force_observer_init(&obs, &p, 12.0, 0.005, TICK);
    /* the first reading: at rest, the whole A_p P_L taken as specimen force */
    sdre_force_observer_update(&obs, 0.0125, 2e6);
    assert_true(obs.primed);
    assert_true(obs.position_m == 0.0125 && obs.velocity_m_s == 0.0);
    ASSERT_CLOSE(obs.force_N, 2e4, 1e-15, 0.0);
    assert_true(obs.force_rate_N_s == 0.0);
    /* restart keeps the last estimate until the next reading primes again */
    sdre_force_observer_restart(&obs);
    assert_false(obs.primed);
    ASSERT_CLOSE(obs.force_N, 2e4, 1e-15, 0.0);
    sdre_force_observer_update(&obs, -0.03, -1e6);
    assert_true(obs.primed && obs.position_m == -0.03);
    ASSERT_CLOSE(obs.force_N, -1e4, 1e-15, 0.0);
    /* NULL arguments are ignored */
    sdre_force_observer_init(NULL, &p, 12.0, 0.005, TICK);
    sdre_force_observer_init(&obs, NULL, 12.0, 0.005, TICK);
    ASSERT_CLOSE(obs.force_N, -1e4, 1e-15, 0.0);
    sdre_force_observer_update(NULL, 0.0, 0.0);
    sdre_force_observer_restart(NULL);
}

static void test_constant_force_under_motion(void **state)
{
    /* The rod moves at 0.1 m/s, then at -0.05 m/s with a constant deceleration between, against
     * a constant 5 kN; the observer starts primed at rest on the first reading and must settle
     * on 5 kN (the ramp model holds a constant exactly) with dF/dt -> 0, in both directions. */
    sdre_model_params p;
    sdre_force_observer obs;
    const double force = 5000.0;
    double y = 0.0, v = 0.1;
    int k;
    (void)state;
    sdre_model_params_default(&p);
    sdre_force_observer_init(&obs, &p, 12.0, 0.005, TICK);
    for (k = 0; k < 3000; ++k) {
        double a = 0.0;
        if (k >= 1500 && k < 1800) {
            a = -0.5; /* 0.1 m/s to -0.05 m/s in 0.3 s */
        }
        sdre_force_observer_update(&obs, y, load_pressure(&p, v, a, force));
        if (k == 1499) {
            ASSERT_CLOSE(obs.force_N, force, 1e-6, 0.0);
            ASSERT_CLOSE(obs.velocity_m_s, 0.1, 1e-6, 0.0);
        }
        /* exact motion to the next sample (constant acceleration over the tick) */
        y += TICK * (v + 0.5 * TICK * a);
        v += TICK * a;
    }
    ASSERT_CLOSE(obs.force_N, force, 1e-6, 0.0);
    ASSERT_CLOSE(obs.velocity_m_s, -0.05, 1e-6, 0.0);
    assert_true(fabs(obs.force_rate_N_s) < 1e-3);
}

static void test_spring_along_sine(void **state)
{
    /* A 300 kN/m spring, F = k y, on a 0.05 m, 0.5 Hz sine. The ramp model's steady error for a
     * force much slower than the poles is 6 F''/w_o^2 (the s^2 coefficient of (s + w_o)^4 over
     * its constant): 6 k A w^2 / w_o^2 = 156 N at 12 Hz, 1 % of k A; a lag of only 10 ms would
     * add k A w 10 ms = 236 N. Away from the turns the estimate stays within that bound. */
    sdre_model_params p;
    sdre_force_observer obs;
    const double k_spring = 3e5, amp = 0.05, w = 2.0 * PI * 0.5, w_o = 2.0 * PI * 12.0;
    const double bound = 6.0 * k_spring * amp * w * w / (w_o * w_o);
    double worst = 0.0;
    int k;
    (void)state;
    sdre_model_params_default(&p);
    sdre_force_observer_init(&obs, &p, 12.0, 0.005, TICK);
    for (k = 0; k < 6000; ++k) {
        const double t = k * TICK;
        const double y = amp * sin(w * t), v = amp * w * cos(w * t), a = -w * w * y;
        sdre_force_observer_update(&obs, y, load_pressure(&p, v, a, k_spring * y));
        if (t > 2.0 && fabs(v) > 0.05) {
            const double err = fabs(obs.force_N - k_spring * y);
            worst = err > worst ? err : worst;
        }
    }
    assert_true(worst < 1.05 * bound);
    assert_true(worst > 0.8 * bound);
}

static void test_stuck_rod_keeps_force(void **state)
{
    /* The rod stands still against 8 kN while the load pressure swings by +/- 0.9 (F_c + mu N):
     * the friction holds the difference, the specimen's force stays 8 kN. A friction model of
     * the speed alone (0 at rest) would read the swing, +/- 894 N, as specimen force. */
    sdre_model_params p;
    sdre_force_observer obs;
    const double force = 8000.0;
    double fs, worst = 0.0;
    int k;
    (void)state;
    sdre_model_params_default(&p);
    fs = p.coulomb_friction_N + p.guide_friction_coeff * p.guide_normal_load_N;
    sdre_force_observer_init(&obs, &p, 12.0, 0.005, TICK);
    for (k = 0; k < 2000; ++k) {
        const double swing = 0.9 * fs * sin(2.0 * PI * 2.0 * k * TICK);
        sdre_force_observer_update(&obs, 0.02, (force + swing) / p.piston_area_m2);
        if (k > 0) {
            const double err = fabs(obs.force_N - force);
            worst = err > worst ? err : worst;
        }
    }
    assert_true(worst < 1e-6);
    /* beyond the friction the rod breaks away: the net force moves it, the estimate follows */
    for (k = 0; k < 3; ++k) {
        sdre_force_observer_update(&obs, 0.02, (force + 3.0 * fs) / p.piston_area_m2);
    }
    assert_true(obs.velocity_m_s > 0.0);
}

static void test_inverse_with_specimen(void **state)
{
    /* A specimen adds F/A_p to the load pressure and its rate dF/dt/A_p to the pressure's rate;
     * the rest of (7) is unchanged. */
    sdre_model_params p;
    sdre_inverse_output plain, loaded;
    const sdre_flat_reference ref = {{0.01, 0.05, 0.3, -2.0, -10.0, 40.0}};
    const double jet[4] = {3000.0, 2e4, 0.0, 0.0};
    double bad[4] = {0.0, 0.0, 0.0, 0.0};
    (void)state;
    sdre_model_params_default(&p);
    assert_int_equal(sdre_inverse_compute(&p, NULL, &ref, &plain), SDRE_INVERSE_OK);
    assert_int_equal(sdre_inverse_compute_loaded(&p, NULL, &ref, NULL, &loaded), SDRE_INVERSE_OK);
    assert_true(memcmp(plain.state, loaded.state, sizeof plain.state) == 0 &&
                plain.command_V == loaded.command_V);
    assert_int_equal(sdre_inverse_compute_loaded(&p, NULL, &ref, jet, &loaded), SDRE_INVERSE_OK);
    ASSERT_CLOSE(loaded.state[SDRE_X_PL] - plain.state[SDRE_X_PL], 3000.0 / p.piston_area_m2,
                 1e-9, 0.0);
    ASSERT_CLOSE(loaded.load_pressure_rate[0] - plain.load_pressure_rate[0],
                 2e4 / p.piston_area_m2, 1e-9, 0.0);
    ASSERT_CLOSE(loaded.load_pressure_rate[1], plain.load_pressure_rate[1], 1e-12, 1.0);
    /* the pressure drop across the valve is smaller: more opening for the same flow */
    assert_true(loaded.state[SDRE_X_VE] > plain.state[SDRE_X_VE]);
    bad[3] = (double)NAN;
    assert_int_equal(sdre_inverse_compute_loaded(&p, NULL, &ref, bad, &loaded),
                     SDRE_INVERSE_INVALID_INPUT);
    assert_true(loaded.state[SDRE_X_PL] == 0.0 && loaded.state[SDRE_X_Y] == 0.01);
}

static void test_demand_with_specimen(void **state)
{
    /* Tracking along a sine stepped at 1 kHz, with the force ramp F(t) = F0 + F1 t the observer
     * would report at each tick: P_L_d grows by F/A_p at the pressure estimate's time, the tick
     * less its lag (the history's entries are taken at tick + lead with F carried there as a
     * ramp, and the cubic interpolation of a ramp is exact); y_d is the specimen's no concern;
     * u_ff grows; a non-finite force is a setpoint fault; the paper's law ignores the specimen. */
    sdre_controller_config cfg;
    sdre_demand_memory plain_memory, loaded_memory;
    const sdre_sine gen = {0.01, 0.5, 0.0};
    const double x[SDRE_MODEL_N] = {0.05, 0.01, 1e5, 0.0, 1.0};
    const double f0 = 4000.0, f1 = 1e5;
    const double bad[2] = {(double)NAN, 0.0};
    sdre_setpoint sp;
    sdre_demand plain, loaded;
    double t = 0.0, lag_p;
    int n;
    (void)state;
    sdre_controller_config_default(&cfg);
    cfg.mode = SDRE_MODE_TRACKING;
    sdre_demand_init(&cfg, &plain_memory);
    sdre_demand_init(&cfg, &loaded_memory);
    {
        const double alpha = 1.0 - exp(-2.0 * PI * cfg.pressure_filter_hz * TICK);
        lag_p = (1.0 - alpha) / alpha * TICK;
    }
    for (n = 0; n < 20; ++n) {
        t = 0.2 + n * TICK;
        sdre_sine_setpoint(&gen, t, &sp);
        assert_int_equal(sdre_demand_from_setpoint(&cfg, &cfg.model, &plain_memory, &sp, NULL, x,
                                                   &plain),
                         0u);
        {
            const double now[2] = {f0 + f1 * t, f1};
            assert_int_equal(sdre_demand_from_setpoint(&cfg, &cfg.model, &loaded_memory, &sp,
                                                       now, x, &loaded),
                             0u);
        }
    }
    ASSERT_CLOSE(loaded.x_d[SDRE_X_PL] - plain.x_d[SDRE_X_PL],
                 (f0 + f1 * (t - lag_p)) / cfg.model.piston_area_m2, 1e-9, 0.0);
    assert_true(loaded.x_d[SDRE_X_Y] == plain.x_d[SDRE_X_Y]);
    assert_true(loaded.u_ff_V > plain.u_ff_V);
    assert_int_equal(
        sdre_demand_from_setpoint(&cfg, &cfg.model, &loaded_memory, &sp, bad, x, &loaded),
        SDRE_FAULT_SETPOINT);
    cfg.mode = SDRE_MODE_PAPER;
    {
        const double now[2] = {f0, f1};
        assert_int_equal(sdre_demand_from_setpoint(&cfg, &cfg.model, &loaded_memory, &sp, now, x,
                                                   &loaded),
                         0u);
    }
    assert_true(loaded.x_d[SDRE_X_PL] == 0.0 && loaded.u_ff_V == 0.0);
}

static void test_controller_config(void **state)
{
    sdre_controller_config cfg;
    sdre_controller c;
    (void)state;
    sdre_controller_config_default(&cfg);
    assert_true(cfg.force_observer);
    assert_true(cfg.force_observer_hz == 12.0 && cfg.force_observer_stick_m_s == 0.002);
    assert_int_equal(sdre_controller_init(&c, &cfg), SDRE_OK);
    assert_true(c.force_observer.gain[3] < 0.0 && !c.force_observer.primed);
    cfg.force_observer_hz = 0.0;
    assert_int_equal(sdre_controller_init(&c, &cfg), SDRE_INVALID_INPUT);
    cfg.force_observer_hz = 1.001 / (2.0 * PI * cfg.tick_s); /* w T > 1: not a stable observer */
    assert_int_equal(sdre_controller_init(&c, &cfg), SDRE_INVALID_INPUT);
    cfg.force_observer_hz = 150.0;
    assert_int_equal(sdre_controller_init(&c, &cfg), SDRE_OK);
    cfg.force_observer_stick_m_s = (double)NAN;
    assert_int_equal(sdre_controller_init(&c, &cfg), SDRE_INVALID_INPUT);
}

/* A rig at rest whose chambers hold 1 MPa of load pressure against a specimen. */
static sdre_hal_status read_loaded(void *ctx, sdre_hal_inputs *in)
{
    (void)ctx;
    memset(in, 0, sizeof *in);
    in->pressure_a_V = 3.5e6 / 4e6; /* the default 4 MPa/V transducers */
    in->pressure_b_V = 2.5e6 / 4e6;
    return SDRE_HAL_OK;
}

static sdre_hal_status write_nothing(void *ctx, const sdre_hal_outputs *out)
{
    (void)ctx;
    (void)out;
    return SDRE_HAL_OK;
}

static void test_controller_uses_estimate(void **state)
{
    /* Tracking, holding at rest: with the observer the pressure reference is the specimen's
     * A_p P_L = 10 kN (the first reading primes the estimate), without it the bare actuator's 0;
     * the estimate is reported either way. */
    static const sdre_hal_ops ops = {read_loaded, write_nothing};
    const sdre_hal hal = {&ops, NULL};
    sdre_controller_config cfg;
    sdre_controller c;
    sdre_tick_report on, off;
    (void)state;
    sdre_controller_config_default(&cfg);
    cfg.mode = SDRE_MODE_TRACKING;
    assert_int_equal(sdre_controller_init(&c, &cfg), SDRE_OK);
    (void)sdre_controller_step(&c, &hal, 0.0, NULL, &on);
    cfg.force_observer = false;
    assert_int_equal(sdre_controller_init(&c, &cfg), SDRE_OK);
    (void)sdre_controller_step(&c, &hal, 0.0, NULL, &off);
    ASSERT_CLOSE(on.specimen_force_estimate_N, 1e4, 1e-12, 0.0);
    ASSERT_CLOSE(off.specimen_force_estimate_N, 1e4, 1e-12, 0.0);
    ASSERT_CLOSE(on.reference[SDRE_X_PL], 1e6, 1e-9, 0.0);
    assert_true(fabs(off.reference[SDRE_X_PL]) < 1.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_error_poles),
        cmocka_unit_test(test_priming_restart_null),
        cmocka_unit_test(test_constant_force_under_motion),
        cmocka_unit_test(test_spring_along_sine),
        cmocka_unit_test(test_stuck_rod_keeps_force),
        cmocka_unit_test(test_inverse_with_specimen),
        cmocka_unit_test(test_demand_with_specimen),
        cmocka_unit_test(test_controller_config),
        cmocka_unit_test(test_controller_uses_estimate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
