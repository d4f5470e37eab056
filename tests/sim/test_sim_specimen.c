/* Isolator specimens (sdre_sim_specimen.h) in the plant and in SIL runs, against closed forms. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "sdre_sim_sil.h"
#include "sdre_sim_specimen.h"
#include "sim_test_util.h"

static const double pi = 3.14159265358979323846;

/* The paper's rig, written out here: A_p = 0.01 m^2, P_s = 6 MPa, friction F_c + mu N. */
static const double area_m2 = 0.01;
static const double supply_Pa = 6e6;
static const double friction_level_N = 950.0 + 0.01 * 4326.0;

/* ------------------------------------------------------------------------------------------ */
/* Closed forms of the Bouc-Wen loop for A = 1, beta = gamma = 1/2 (derived in the comments). */

/* Loading (z ydot > 0): dz/dy = (1 - |z|^eta) / u_y; unloading (z ydot < 0): dz/dy = 1 / u_y,
 * a straight line back to z = 0. A steady cycle between -d and +d: from the reversal at -d with
 * z = -zm the line reaches z = 0 at y0 = -d + zm u_y, then the loading branch runs to +d with
 * z(d) = zm. Per unit of (1 - alpha) F_y the loop's area is 2 I, with I = integral of z dy over
 * the rising half:
 *   eta = 1: z = 1 - exp(-(y - y0)/u_y): zm = 1 - exp(-s), I = u_y (s - zm) - u_y zm^2 / 2
 *   eta = 2: z = tanh((y - y0)/u_y):     zm = tanh(s),      I = u_y ln cosh(s) - u_y zm^2 / 2
 * with s = (d - y0)/u_y = 2 d / u_y - zm (solved for zm by fixed-point iteration, a contraction:
 * the slope of either map at the solution is below exp(-s) << 1).
 * Sharp limit (eta -> infinity): zm = 1, I = 2 (d - u_y). */
typedef struct bw_loop {
    double zm;       /* z at the peaks (-) */
    double area_m;   /* 2 I: the loop area per unit (1 - alpha) F_y (m) */
} bw_loop;

static bw_loop bw_closed_form(int eta, double d, double uy)
{
    bw_loop r;
    double zm = 1.0, s = 0.0;
    int i;
    for (i = 0; i < 200; ++i) {
        s = 2.0 * d / uy - zm;
        zm = eta == 1 ? 1.0 - exp(-s) : tanh(s);
    }
    s = 2.0 * d / uy - zm;
    r.zm = zm;
    if (eta == 1) {
        r.area_m = 2.0 * (uy * (s - zm) - uy * zm * zm / 2.0);
    } else {
        /* ln cosh(s) = s - ln 2 + ln(1 + exp(-2 s)), safe for large s */
        r.area_m = 2.0 * (uy * (s - log(2.0) + log1p(exp(-2.0 * s))) - uy * zm * zm / 2.0);
    }
    return r;
}

/* ------------------------------------------------------------------------------------------ */
/* Records of a run. */

#define MAX_SAMPLES 20001u

typedef struct record {
    size_t n;
    double t[MAX_SAMPLES];
    double y[MAX_SAMPLES];
    double v[MAX_SAMPLES];
    double f[MAX_SAMPLES];
    double pl[MAX_SAMPLES];
    uint32_t faults;
    bool finite;
} record;

static record rec;
static sdre_sim_sil work; /* large: kept off the stack */

static void record_tick(void *user, const sdre_sim_tick *tk)
{
    record *r = (record *)user;
    if (!isfinite(tk->specimen_force_N)) {
        r->finite = false;
    }
    r->faults |= tk->report->faults;
    if (r->n < MAX_SAMPLES) {
        r->t[r->n] = tk->time_s;
        r->y[r->n] = tk->true_state[SDRE_X_Y];
        r->v[r->n] = tk->true_state[SDRE_X_YDOT];
        r->f[r->n] = tk->specimen_force_N;
        r->pl[r->n] = tk->true_state[SDRE_X_PL];
        r->n++;
    }
}

/* The tracking controller on a sine of amplitude_m and frequency_hz with @p specimen, noise off
 * (the true motion is then monotone between its peaks, as the closed forms assume). */
static void run_sil(const sdre_sim_specimen *specimen, double amplitude_m, double frequency_hz,
                    double duration_s, bool noise)
{
    sdre_sim_sil_config cfg;
    sdre_sim_metrics m;
    sdre_sim_sil_config_paper(&cfg);
    cfg.controller.mode = SDRE_MODE_TRACKING;
    cfg.controller.frozen_ticks = 0u; /* noise off: readings at rest do not change */
    cfg.rig.noise = noise;
    cfg.rig.plant.specimen = *specimen;
    cfg.reference.sine.amplitude_m = amplitude_m;
    cfg.reference.sine.frequency_hz = frequency_hz;
    cfg.duration_s = duration_s;
    memset(&rec, 0, sizeof rec);
    rec.finite = true;
    assert_int_equal(sdre_sim_sil_run(&cfg, &work, record_tick, &rec, &m), SDRE_SIM_SIL_COMPLETED);
    assert_int_equal(m.faults, 0);
    assert_int_equal(rec.faults, 0);
    assert_true(rec.finite);
}

/* The loop over samples [i0, i1]: area of F dy (trapezoids), extremes, k_eff, reversals. */
typedef struct loop {
    double area_J;
    double y_max, y_min, f_at_max, f_at_min;
    double k_eff_N_m; /* (F(y_max) - F(y_min)) / (y_max - y_min) */
    unsigned reversals;
} loop;

static loop measure_loop(const record *r, size_t i0, size_t i1)
{
    loop l;
    size_t i;
    double last_sign = 0.0;
    memset(&l, 0, sizeof l);
    l.y_max = -INFINITY;
    l.y_min = INFINITY;
    for (i = i0; i <= i1; ++i) {
        if (i > i0) {
            l.area_J += 0.5 * (r->f[i] + r->f[i - 1u]) * (r->y[i] - r->y[i - 1u]);
        }
        if (r->y[i] > l.y_max) {
            l.y_max = r->y[i];
            l.f_at_max = r->f[i];
        }
        if (r->y[i] < l.y_min) {
            l.y_min = r->y[i];
            l.f_at_min = r->f[i];
        }
        if (r->v[i] != 0.0) {
            const double sign = r->v[i] > 0.0 ? 1.0 : -1.0;
            if (last_sign != 0.0 && sign != last_sign) {
                l.reversals++;
            }
            last_sign = sign;
        }
    }
    l.k_eff_N_m = (l.f_at_max - l.f_at_min) / (l.y_max - l.y_min);
    return l;
}

static sdre_sim_specimen lrb(double eta)
{
    sdre_sim_specimen s;
    sdre_sim_specimen_default(&s);
    s.kind = SDRE_SIM_SPECIMEN_LRB;
    s.yield_force_N = 12e3;
    s.post_yield_ratio = 0.038;
    s.yield_displacement_m = 0.007;
    s.bw_a = 1.0;
    s.bw_beta = 0.5;
    s.bw_gamma = 0.5;
    s.bw_eta = eta;
    return s;
}

/* ------------------------------------------------------------------------------------------ */

static void test_parameters(void **state)
{
    sdre_sim_specimen s;
    sdre_sim_specimen_kind kind = SDRE_SIM_SPECIMEN_FPS;
    size_t i, lrb_names = 0;
    (void)state;
    sdre_sim_specimen_default(&s);
    assert_int_equal(s.kind, SDRE_SIM_SPECIMEN_NONE);
    assert_true(sdre_sim_specimen_check(&s));
    assert_true(sdre_sim_specimen_kind_parse("lrb", &kind));
    assert_int_equal(kind, SDRE_SIM_SPECIMEN_LRB);
    assert_false(sdre_sim_specimen_kind_parse("rubber", &kind));
    assert_int_equal(kind, SDRE_SIM_SPECIMEN_LRB);
    assert_string_equal(sdre_sim_specimen_kind_name(SDRE_SIM_SPECIMEN_FPS), "fps");
    assert_string_equal(sdre_sim_specimen_kind_name((sdre_sim_specimen_kind)7), "?");
    for (i = 0; i < sdre_sim_specimen_param_count(); ++i) {
        lrb_names += sdre_sim_specimen_param_kind(i) == SDRE_SIM_SPECIMEN_LRB ? 1u : 0u;
    }
    assert_int_equal(lrb_names, 8); /* F_y alpha u_y k0 A beta gamma eta */
    assert_null(sdre_sim_specimen_param_name(sdre_sim_specimen_param_count()));
    assert_int_equal(sdre_sim_specimen_param_kind(sdre_sim_specimen_param_count()),
                     SDRE_SIM_SPECIMEN_NONE);

    /* a parameter belongs to its kind: none takes none */
    assert_int_equal(sdre_sim_specimen_set_param(&s, "F_y=1000"),
                     SDRE_SIM_SPECIMEN_PARAM_WRONG_KIND);
    s.kind = SDRE_SIM_SPECIMEN_LRB;
    assert_int_equal(sdre_sim_specimen_set_param(&s, "F_y=1000"), SDRE_SIM_SPECIMEN_PARAM_SET);
    assert_near(s.yield_force_N, 1000.0, 0.0);
    assert_int_equal(sdre_sim_specimen_set_param(&s, "k=1000"),
                     SDRE_SIM_SPECIMEN_PARAM_WRONG_KIND);
    assert_int_equal(sdre_sim_specimen_set_param(&s, "F=1"), SDRE_SIM_SPECIMEN_PARAM_UNKNOWN_NAME);
    assert_int_equal(sdre_sim_specimen_set_param(&s, "F_y"), SDRE_SIM_SPECIMEN_PARAM_UNKNOWN_NAME);
    assert_int_equal(sdre_sim_specimen_set_param(&s, "F_y="), SDRE_SIM_SPECIMEN_PARAM_BAD_VALUE);
    assert_int_equal(sdre_sim_specimen_set_param(&s, "F_y=abc"),
                     SDRE_SIM_SPECIMEN_PARAM_BAD_VALUE);
    assert_int_equal(sdre_sim_specimen_set_param(&s, "F_y=0"), SDRE_SIM_SPECIMEN_PARAM_BAD_VALUE);
    assert_int_equal(sdre_sim_specimen_set_param(&s, "F_y=nan"),
                     SDRE_SIM_SPECIMEN_PARAM_BAD_VALUE);
    assert_int_equal(sdre_sim_specimen_set_param(&s, "alpha=1.5"),
                     SDRE_SIM_SPECIMEN_PARAM_BAD_VALUE);
    assert_int_equal(sdre_sim_specimen_set_param(&s, "eta=0.25"),
                     SDRE_SIM_SPECIMEN_PARAM_BAD_VALUE);
    assert_near(s.yield_force_N, 1000.0, 0.0); /* untouched by the refusals */
    /* k0 = F_y / u_y sets u_y */
    assert_int_equal(sdre_sim_specimen_set_param(&s, "k0=2e5"), SDRE_SIM_SPECIMEN_PARAM_SET);
    assert_near(s.yield_displacement_m, 1000.0 / 2e5, 1e-18);
    assert_int_equal(sdre_sim_specimen_set_param(&s, "k0=1"), SDRE_SIM_SPECIMEN_PARAM_BAD_VALUE);
    assert_true(sdre_sim_specimen_check(&s));
    /* a loop that creates energy (gamma > beta) and a bound-less z (beta + gamma <= 0) */
    s.bw_gamma = 0.6;
    assert_false(sdre_sim_specimen_check(&s));
    s.bw_gamma = -0.5;
    s.bw_beta = -0.5;
    assert_false(sdre_sim_specimen_check(&s));
    s = lrb(1.0);
    s.yield_displacement_m = -1.0;
    assert_false(sdre_sim_specimen_check(&s));
    s.kind = SDRE_SIM_SPECIMEN_FPS;
    assert_true(sdre_sim_specimen_check(&s));
    s.friction_slow = 0.2; /* above mu_fast */
    assert_false(sdre_sim_specimen_check(&s));
    s.kind = (sdre_sim_specimen_kind)9;
    assert_false(sdre_sim_specimen_check(&s));
}

/* The force laws at single points: F_s, mu(v) and the z rate against their formulas. */
static void test_force_laws(void **state)
{
    sdre_sim_specimen s;
    const double w = 120e3, mu_s = 0.05, mu_f = 0.10, a = 50.0;
    (void)state;
    sdre_sim_specimen_default(&s);
    assert_near(sdre_sim_specimen_force(&s, 0.1, 1.0, 1.0), 0.0, 0.0);
    assert_near(sdre_sim_specimen_z_rate(&s, 1.0, 0.0), 0.0, 0.0);
    assert_near(sdre_sim_specimen_z_bound(&s), 0.0, 0.0);
    s.kind = SDRE_SIM_SPECIMEN_LINEAR;
    assert_near(sdre_sim_specimen_force(&s, 0.02, -0.3, 0.7), 1e5 * 0.02 - 1e4 * 0.3, 1e-9);
    assert_near(sdre_sim_specimen_z_rate(&s, 1.0, 0.5), 0.0, 0.0);

    s.kind = SDRE_SIM_SPECIMEN_FPS;
    /* mu(0) = mu_slow, mu(1/a) = mu_fast - (mu_fast - mu_slow)/e, mu(inf) -> mu_fast */
    assert_near(sdre_sim_specimen_force(&s, 0.0, 0.0, 1.0), mu_s * w, 1e-9);
    assert_near(sdre_sim_specimen_force(&s, 0.0, -1.0 / a, -1.0),
                -(mu_f - (mu_f - mu_s) / exp(1.0)) * w, 1e-9);
    /* the sliding speed: ydot z^2 while loading, 0 on the line after a reversal */
    assert_near(sdre_sim_specimen_force(&s, 0.0, 2.0 / a, 0.5),
                0.5 * (mu_f - (mu_f - mu_s) * exp(-2.0 * 0.25)) * w, 1e-9);
    assert_near(sdre_sim_specimen_force(&s, 0.0, -1.0, 0.5), 0.5 * mu_s * w, 1e-9);
    assert_near(sdre_sim_specimen_force(&s, 0.1, 10.0, 1.0), w / 2.0 * 0.1 + mu_f * w, 1e-6);
    /* loading 1 - z^2, unloading slope 1 (per u_slide = 1 mm) */
    assert_near(sdre_sim_specimen_z_rate(&s, 0.2, 0.5), 0.2 / 1e-3 * 0.75, 1e-9);
    assert_near(sdre_sim_specimen_z_rate(&s, -0.2, 0.5), -0.2 / 1e-3, 1e-9);
    assert_near(sdre_sim_specimen_z_bound(&s), 1.0, 0.0);

    s = lrb(3.0);
    s.bw_beta = 0.7;
    s.bw_gamma = 0.3;
    s.bw_a = 1.2;
    /* z ydot > 0: A - |z|^eta (gamma + beta); < 0: A - |z|^eta (gamma - beta); z = 0: A */
    assert_near(sdre_sim_specimen_z_rate(&s, 0.1, -0.5), 0.1 / 0.007 * (1.2 - 0.125 * (0.3 - 0.7)),
                1e-9);
    assert_near(sdre_sim_specimen_z_rate(&s, -0.1, -0.5),
                -0.1 / 0.007 * (1.2 - 0.125 * (0.3 + 0.7)), 1e-9);
    assert_near(sdre_sim_specimen_z_rate(&s, 0.1, 0.0), 0.1 / 0.007 * 1.2, 1e-9);
    assert_near(sdre_sim_specimen_z_bound(&s), pow(1.2, 1.0 / 3.0), 1e-12);
    assert_near(sdre_sim_specimen_force(&s, 0.05, 0.3, 0.9),
                0.038 * 12e3 / 0.007 * 0.05 + 0.962 * 12e3 * 0.9, 1e-6);
}

/* A configuration the specimen refuses is refused by the plant (and the rig). */
static void test_plant_refuses_bad_specimen(void **state)
{
    sdre_sim_plant_config cfg;
    sdre_sim_plant p;
    (void)state;
    sdre_sim_plant_config_default(&cfg);
    cfg.specimen = lrb(1.0);
    assert_true(sdre_sim_plant_init(&p, &cfg, 0.0));
    assert_near(p.specimen_z, 0.0, 0.0);
    cfg.specimen.bw_eta = (double)NAN;
    assert_false(sdre_sim_plant_init(&p, &cfg, 0.0));
}

/* eq. (7) with a spring on the plant alone: the valve wide open drives the rod against
 * F_s = k y until the load pressure reaches the supply and the flow stops; the rod then rests
 * where A_p P_s - k y is inside the friction band: y = (A_p P_s - F_f)/k when it arrives
 * from below (moving up it sticks on the band's lower edge). */
static void test_spring_stalls_at_supply_force(void **state)
{
    sdre_sim_plant_config cfg;
    sdre_sim_plant p;
    const double k = 3e5;
    unsigned i;
    (void)state;
    sdre_sim_plant_config_default(&cfg);
    cfg.specimen.kind = SDRE_SIM_SPECIMEN_LINEAR;
    cfg.specimen.stiffness_N_m = k;
    cfg.specimen.damping_Ns_m = 0.0;
    assert_true(sdre_sim_plant_init(&p, &cfg, 0.0));
    for (i = 0; i < 4000u; ++i) {
        sdre_sim_plant_advance(&p, 10.0, 1e-3, 10u);
    }
    printf("# spring stall: y = %.9g m, expected %.9g m, F_s = %.6g N\n", p.x[SDRE_X_Y],
           (area_m2 * supply_Pa - friction_level_N) / k, sdre_sim_plant_specimen_force(&p));
    assert_near(p.x[SDRE_X_Y], (area_m2 * supply_Pa - friction_level_N) / k, 1e-5);
    assert_near(p.x[SDRE_X_YDOT], 0.0, 0.0);
    assert_near(sdre_sim_plant_specimen_force(&p), k * p.x[SDRE_X_Y], 1e-6);
}

/* While stuck, ydot = 0: z and F_s hold, and static friction takes A_p P_L - F_s. */
static void test_stuck_holds_z(void **state)
{
    sdre_sim_plant_config cfg;
    sdre_sim_plant p;
    unsigned i;
    double z0, f0;
    (void)state;
    sdre_sim_plant_config_default(&cfg);
    cfg.specimen = lrb(1.0);
    assert_true(sdre_sim_plant_init(&p, &cfg, 0.0));
    for (i = 0; i < 100u; ++i) { /* 0.1 s open: about 30 mm */
        sdre_sim_plant_advance(&p, 3.0, 1e-3, 10u);
    }
    assert_true(p.x[SDRE_X_Y] > 0.01);
    for (i = 0; i < 500u; ++i) { /* valve closed (dead band): the rod comes to rest */
        sdre_sim_plant_advance(&p, 0.0, 1e-3, 10u);
    }
    assert_int_equal(p.motion, SDRE_SIM_STUCK);
    z0 = p.specimen_z;
    f0 = sdre_sim_plant_specimen_force(&p);
    assert_true(z0 > 0.5);
    for (i = 0; i < 200u; ++i) {
        sdre_sim_plant_advance(&p, 0.0, 1e-3, 10u);
        assert_int_equal(p.motion, SDRE_SIM_STUCK);
        assert_near(p.specimen_z, z0, 0.0);
        assert_near(sdre_sim_plant_specimen_force(&p), f0, 0.0);
        assert_true(fabs(area_m2 * p.x[SDRE_X_PL] - f0) <= friction_level_N);
    }
}

/* The virgin curve of z in the plant's RK4 (valve wide open, 0.3-0.6 m/s) against its closed
 * form: eta = 2 gives z = tanh(y/u_y), eta = 1 gives z = 1 - exp(-y/u_y). u_y = 0.2 mm makes
 * the z equation stiff: its rate |ydot|/u_y reaches 3000/s (0.3 per 0.1 ms sub-step). */
static double virgin_error(double eta, double uy, unsigned substeps)
{
    sdre_sim_plant_config cfg;
    sdre_sim_plant p;
    unsigned i;
    double worst = 0.0;
    sdre_sim_plant_config_default(&cfg);
    cfg.specimen = lrb(eta);
    cfg.specimen.yield_force_N = 1e3; /* soft beside the oil column: the rod never reverses */
    cfg.specimen.post_yield_ratio = 0.0;
    cfg.specimen.yield_displacement_m = uy;
    assert_true(sdre_sim_plant_init(&p, &cfg, -0.19));
    for (i = 0; i < 1000u && p.x[SDRE_X_Y] < 0.15; ++i) {
        double s, exact;
        sdre_sim_plant_advance(&p, 10.0, 1e-3, substeps);
        assert_true(p.x[SDRE_X_YDOT] >= 0.0); /* monotone: the virgin curve applies */
        s = (p.x[SDRE_X_Y] + 0.19) / uy;
        exact = eta == 2.0 ? tanh(s) : 1.0 - exp(-s);
        worst = fmax(worst, fabs(p.specimen_z - exact));
    }
    assert_true(p.x[SDRE_X_Y] >= 0.15);
    return worst;
}

static void test_virgin_curve_closed_form(void **state)
{
    const double e2 = virgin_error(2.0, 0.007, 10u);
    const double e1 = virgin_error(1.0, 0.007, 10u);
    const double e2_stiff = virgin_error(2.0, 2e-4, 10u);
    const double e1_stiff = virgin_error(1.0, 2e-4, 10u);
    const double e2_stiff_fine = virgin_error(2.0, 2e-4, 100u);
    (void)state;
    printf("# virgin z error, 10 sub-steps: eta 2 %.3g, eta 1 %.3g (u_y 7 mm); %.3g, %.3g "
           "(u_y 0.2 mm); 100 sub-steps %.3g\n",
           e2, e1, e2_stiff, e1_stiff, e2_stiff_fine);
    assert_true(e2 <= 1e-6);
    assert_true(e1 <= 1e-6);
    assert_true(e2_stiff <= 1e-3);
    assert_true(e1_stiff <= 1e-3);
    assert_true(e2_stiff_fine <= 1e-5);
}

/* The stiff corner: a reversal at speed. The rod moves up at 0.6 m/s (the valve wide open)
 * with z = -1, as just after a reversal: z runs down the unloading line z = -1 + (y - y_r)/u_y
 * to 0, then up the loading branch, tanh((y - y_r)/u_y - 1) for eta = 2. The rate |ydot|/u_y
 * is 600/s at u_y = 1 mm, 3000/s at 0.2 mm and 12000/s at 50 um (h = 0.1 ms at 10 sub-steps a
 * tick). Returns the largest |z - exact| over 10 ms. */
static double reversal_error(double uy, unsigned substeps_per_tick)
{
    sdre_sim_plant_config cfg;
    sdre_sim_plant p;
    double x[SDRE_MODEL_N];
    const double y_r = -0.1, v = 0.6;
    double worst = 0.0;
    unsigned i;
    sdre_sim_plant_config_default(&cfg);
    cfg.specimen = lrb(2.0);
    cfg.specimen.yield_force_N = 1e3;
    cfg.specimen.post_yield_ratio = 0.0;
    cfg.specimen.yield_displacement_m = uy;
    assert_true(sdre_sim_plant_init(&p, &cfg, y_r));
    /* sliding at v with P_L balancing viscous and Coulomb friction and the specimen's -F_y */
    x[SDRE_X_YDOT] = v;
    x[SDRE_X_Y] = y_r;
    x[SDRE_X_PL] = (23555.0 * v + friction_level_N - 1e3) / area_m2;
    x[SDRE_X_VEDOT] = 0.0;
    x[SDRE_X_VE] = 0.49 * 10.0 + 0.01;
    sdre_sim_plant_set_state(&p, x);
    p.specimen_z = -1.0;
    for (i = 0; i < 100u; ++i) { /* 0.1 ms at a time: the sub-step of the rig's tick */
        const unsigned n = substeps_per_tick / 10u;
        double s, exact;
        sdre_sim_plant_advance(&p, 10.0, 1e-4, n);
        assert_true(p.x[SDRE_X_YDOT] > 0.3);
        assert_true(fabs(p.specimen_z) <= 1.0); /* the bound holds however stiff the step */
        s = (p.x[SDRE_X_Y] - y_r) / uy;
        exact = s < 1.0 ? -1.0 + s : tanh(s - 1.0);
        worst = fmax(worst, fabs(p.specimen_z - exact));
    }
    return worst;
}

static void test_reversal_at_speed(void **state)
{
    const double e_1mm = reversal_error(1e-3, 10u);
    const double e_02mm = reversal_error(2e-4, 10u);
    const double e_50um = reversal_error(5e-5, 10u);
    const double e_50um_fine = reversal_error(5e-5, 100u);
    const double e_20um = reversal_error(2e-5, 10u); /* h x rate = 3: beyond RK4's stability */
    (void)state;
    printf("# reversal at 0.6 m/s, z error: u_y 1 mm %.3g, 0.2 mm %.3g, 50 um %.3g "
           "(10 sub-steps), 50 um %.3g (100 sub-steps), 20 um %.3g (10)\n",
           e_1mm, e_02mm, e_50um, e_50um_fine, e_20um);
    assert_true(e_1mm <= 1e-5);
    assert_true(e_02mm <= 5e-4);
    assert_true(e_50um > 1e-2); /* beyond the default sub-step: documented */
    assert_true(e_50um_fine <= 5e-5);
    assert_true(isfinite(e_20um));
}

/* Sine fit y ~ a sin(wt) + b cos(wt) + c over whole periods (normal equations, Cramer). */
static void fit_sine(const record *r, size_t i0, size_t i1, double w, const double *x,
                     double *amp, double *phase)
{
    double n[3][3] = {{0}}, rhs[3] = {0}, sol[3];
    size_t i, j, k, col;
    for (i = i0; i < i1; ++i) {
        const double phi[3] = {sin(w * r->t[i]), cos(w * r->t[i]), 1.0};
        for (j = 0; j < 3; ++j) {
            for (k = 0; k < 3; ++k) {
                n[j][k] += phi[j] * phi[k];
            }
            rhs[j] += phi[j] * x[i];
        }
    }
    for (col = 0; col < 3; ++col) {
        double m[3][3];
        double det, detc;
        memcpy(m, n, sizeof m);
        det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
              m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
              m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
        for (j = 0; j < 3; ++j) {
            m[j][col] = rhs[j];
        }
        detc = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
               m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
               m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
        sol[col] = detc / det;
    }
    *amp = hypot(sol[0], sol[1]);
    *phase = atan2(sol[1], sol[0]);
}

/* Spring-damper in a SIL run of the paper's sine (0.04 m, 1 Hz): in steady state the force's
 * fundamental is (k + i c w) times the displacement's, amplitude sqrt(k^2 + (c w)^2) |Y| and a
 * lead of atan(c w / k) = 32.1 degrees for k = 1e5 N/m, c = 1e4 N s/m. */
static void test_linear_amplitude_phase(void **state)
{
    sdre_sim_specimen s;
    const double k = 1e5, c = 1e4, w = 2.0 * pi;
    double amp_y, ph_y, amp_f, ph_f, lead;
    (void)state;
    sdre_sim_specimen_default(&s);
    s.kind = SDRE_SIM_SPECIMEN_LINEAR;
    run_sil(&s, 0.04, 1.0, 5.0, true);
    fit_sine(&rec, 1000u, 5000u, w, rec.y, &amp_y, &ph_y);
    fit_sine(&rec, 1000u, 5000u, w, rec.f, &amp_f, &ph_f);
    lead = ph_f - ph_y;
    printf("# linear: |F|/|Y| = %.9g N/m (closed form %.9g), lead %.9g rad (%.9g)\n",
           amp_f / amp_y, hypot(k, c * w), lead, atan2(c * w, k));
    assert_near(amp_f / amp_y, hypot(k, c * w), 1e-3 * hypot(k, c * w));
    assert_near(lead, atan2(c * w, k), 1e-3);
    assert_near(amp_y, 0.04, 2e-4);
}

/* A slow cycle of a sine of amplitude d: the steady loop [T, 2T] after the first period. */
static loop slow_cycle(const sdre_sim_specimen *s, double d, double period_s)
{
    const size_t ticks = (size_t)(period_s * 1000.0 + 0.5);
    loop l;
    run_sil(s, d, 1.0 / period_s, 2.0 * period_s + 0.002, false);
    l = measure_loop(&rec, ticks, 2u * ticks);
    assert_int_equal(l.reversals, 2); /* monotone branches */
    return l;
}

/* Bouc-Wen, eta = 25 (near the sharp bilinear limit), A = 1, beta = gamma = 1/2: the loop of a
 * slow 0.05 m cycle against the bilinear one: area 4 (1 - alpha) F_y (d - u_y), k_eff =
 * alpha k0 + (1 - alpha) F_y / d. */
static void test_lrb_bilinear_limit(void **state)
{
    const sdre_sim_specimen s = lrb(25.0);
    const double fy = 12e3, alpha = 0.038, uy = 0.007, k0 = fy / uy;
    loop l;
    double d, area, keff;
    (void)state;
    l = slow_cycle(&s, 0.05, 4.0);
    d = 0.5 * (l.y_max - l.y_min);
    area = 4.0 * (1.0 - alpha) * fy * (d - uy);
    keff = alpha * k0 + (1.0 - alpha) * fy / d;
    printf("# lrb eta 25: d = %.6g m, area %.6g J (bilinear %.6g, %+.3g %%), k_eff %.6g N/m "
           "(bilinear %.6g, %+.3g %%)\n",
           d, l.area_J, area, 100.0 * (l.area_J / area - 1.0), l.k_eff_N_m, keff,
           100.0 * (l.k_eff_N_m / keff - 1.0));
    assert_near(l.area_J, area, 0.01 * area);
    assert_near(l.k_eff_N_m, keff, 0.002 * keff);
}

/* Bouc-Wen, eta = 1 and 2: the loop against the exact solution (bw_closed_form). */
static void check_exact_loop(double eta)
{
    const sdre_sim_specimen s = lrb(eta);
    const double fy = 12e3, alpha = 0.038, uy = 0.007, k0 = fy / uy;
    loop l;
    bw_loop exact;
    double d, area, keff;
    l = slow_cycle(&s, 0.05, 4.0);
    d = 0.5 * (l.y_max - l.y_min);
    exact = bw_closed_form((int)eta, d, uy);
    area = (1.0 - alpha) * fy * exact.area_m;
    keff = alpha * k0 + (1.0 - alpha) * fy * exact.zm / d;
    printf("# lrb eta %g: d = %.6g m, area %.9g J (exact %.9g, %+.2g %%), k_eff %.9g N/m "
           "(exact %.9g, %+.2g %%)\n",
           eta, d, l.area_J, area, 100.0 * (l.area_J / area - 1.0), l.k_eff_N_m, keff,
           100.0 * (l.k_eff_N_m / keff - 1.0));
    assert_near(l.area_J, area, 2e-4 * area);
    assert_near(l.k_eff_N_m, keff, 2e-4 * keff);
}

static void test_lrb_eta1_exact(void **state)
{
    (void)state;
    check_exact_loop(1.0);
}

static void test_lrb_eta2_exact(void **state)
{
    (void)state;
    check_exact_loop(2.0);
}

/* Friction pendulum with constant friction (mu_slow = mu_fast): a slow cycle against the
 * rigid-plastic loop (k = W/R, strength mu W, area 4 mu W d) to the sliding onset's share
 * (u_slide/d = 2 %), and against the exact onset (its z is the eta = 2 Bouc-Wen) tightly. */
static void test_fps_rigid_plastic(void **state)
{
    sdre_sim_specimen s;
    const double w = 120e3, r = 2.0, mu = 0.08, us = 1e-3;
    loop l;
    bw_loop exact;
    double d, area_rp, keff_rp;
    (void)state;
    sdre_sim_specimen_default(&s);
    s.kind = SDRE_SIM_SPECIMEN_FPS;
    s.friction_slow = mu;
    s.friction_fast = mu;
    l = slow_cycle(&s, 0.05, 4.0);
    d = 0.5 * (l.y_max - l.y_min);
    area_rp = 4.0 * mu * w * d;
    keff_rp = w / r + mu * w / d;
    exact = bw_closed_form(2, d, us);
    printf("# fps: d = %.6g m, area %.6g J (rigid-plastic %.6g, %+.3g %%; exact %.6g), k_eff "
           "%.6g N/m (rigid-plastic %.6g, %+.3g %%)\n",
           d, l.area_J, area_rp, 100.0 * (l.area_J / area_rp - 1.0), mu * w * exact.area_m,
           l.k_eff_N_m, keff_rp, 100.0 * (l.k_eff_N_m / keff_rp - 1.0));
    assert_near(l.area_J, area_rp, 0.03 * area_rp);
    assert_near(l.k_eff_N_m, keff_rp, 0.005 * keff_rp);
    assert_near(l.area_J, mu * w * exact.area_m, 2e-4 * mu * w * exact.area_m);
}

/* Friction pendulum, mu(v): where the rod passes y = 0 (speed near its peak) the force is
 * mu(|v|) W z with z = +-1 to 1e-9 (tanh of d/u_slide): mu(v) = mu_fast - (mu_fast - mu_slow)
 * exp(-a v) at the logged speed. A 0.01 m 0.5 Hz sine passes at 0.031 m/s, where mu is 0.089. */
static void test_fps_velocity_friction(void **state)
{
    sdre_sim_specimen s;
    const double w = 120e3, r = 2.0, mu_s = 0.05, mu_f = 0.10, a = 50.0;
    size_t i, crossings = 0;
    (void)state;
    sdre_sim_specimen_default(&s);
    s.kind = SDRE_SIM_SPECIMEN_FPS;
    run_sil(&s, 0.01, 0.5, 6.0, false);
    for (i = 2500u; i < rec.n; ++i) { /* the crossings at 3, 4 and 5 s */
        if ((rec.y[i - 1u] < 0.0) != (rec.y[i] < 0.0)) {
            const double v = fabs(rec.v[i]);
            const double mu = mu_f - (mu_f - mu_s) * exp(-a * v);
            const double dir = rec.v[i] > 0.0 ? 1.0 : -1.0;
            assert_near(rec.f[i], w / r * rec.y[i] + dir * mu * w, 1e-4 * mu * w);
            assert_in_range_d(mu, 0.085, 0.095);
            ++crossings;
        }
    }
    assert_int_equal(crossings, 3);
}

/* The defaults of lrb and fps on the qualification amplitude (D = 0.1 m, T_M = 2 s), noise on:
 * no fault, the peak specimen force 25-35 % of A_p P_s (the scaling of sdre_sim_specimen.h). */
static void check_default_peak(sdre_sim_specimen_kind kind)
{
    sdre_sim_specimen s;
    size_t i;
    double peak = 0.0;
    sdre_sim_specimen_default(&s);
    s.kind = kind;
    run_sil(&s, 0.1, 0.5, 6.0, true);
    for (i = 0; i < rec.n; ++i) {
        peak = fmax(peak, fabs(rec.f[i]));
    }
    printf("# %s defaults at D = 0.1 m, T = 2 s: peak F_s %.6g N = %.3g %% of A_p P_s\n",
           sdre_sim_specimen_kind_name(kind), peak, 100.0 * peak / (area_m2 * supply_Pa));
    assert_in_range_d(peak / (area_m2 * supply_Pa), 0.25, 0.35);
}

static void test_defaults_peak_force(void **state)
{
    (void)state;
    check_default_peak(SDRE_SIM_SPECIMEN_LRB);
    check_default_peak(SDRE_SIM_SPECIMEN_FPS);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parameters),
        cmocka_unit_test(test_force_laws),
        cmocka_unit_test(test_plant_refuses_bad_specimen),
        cmocka_unit_test(test_spring_stalls_at_supply_force),
        cmocka_unit_test(test_stuck_holds_z),
        cmocka_unit_test(test_virgin_curve_closed_form),
        cmocka_unit_test(test_reversal_at_speed),
        cmocka_unit_test(test_linear_amplitude_phase),
        cmocka_unit_test(test_lrb_bilinear_limit),
        cmocka_unit_test(test_lrb_eta1_exact),
        cmocka_unit_test(test_lrb_eta2_exact),
        cmocka_unit_test(test_fps_rigid_plastic),
        cmocka_unit_test(test_fps_velocity_friction),
        cmocka_unit_test(test_defaults_peak_force),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
