/* The flat-output inverse against the model's own equations (docs/design.md section 1, with
 * sdre_model_flow_coefficient() and sdre_model_sliding_friction()): x_d and u_ff, differentiated
 * numerically in time, satisfy the force balance (7), the pressure equation (9)-(11) and the
 * valve equation (12); rest, the dead-band crossing, the limiters and the statuses. */
#include "test_util.h"
#include "sdre_inverse.h"
#include "sdre_inverse_internal.h"

#include <string.h>

#define PI 3.14159265358979323846

/* The references of the tests, with closed-form derivatives: offset + A sin(w t), or (kind 1)
 * a motion of constant jerk through rest, y = a tau^2/2 + j tau^3/6 with tau = t - t_c. */
typedef struct test_ref {
    double amplitude_m, omega_rad_s, offset_m; /* sine */
    double accel_m_s2, jerk_m_s3, t_center_s;  /* constant jerk */
    int kind;                                  /* 0 sine, 1 constant jerk */
} test_ref;

static sdre_flat_reference reference_at(const test_ref *s, double t)
{
    sdre_flat_reference r;
    int k;
    if (s->kind == 1) {
        const double tau = t - s->t_center_s, a = s->accel_m_s2, j = s->jerk_m_s3;
        r.y[0] = a * tau * tau / 2.0 + j * tau * tau * tau / 6.0;
        r.y[1] = a * tau + j * tau * tau / 2.0;
        r.y[2] = a + j * tau;
        r.y[3] = j;
        r.y[4] = 0.0;
        r.y[5] = 0.0;
        return r;
    }
    for (k = 0; k <= SDRE_FLAT_ORDER; ++k) {
        r.y[k] = s->amplitude_m * pow(s->omega_rad_s, k) * sin(s->omega_rad_s * t + k * PI / 2.0);
    }
    r.y[0] += s->offset_m;
    return r;
}

static sdre_inverse_output inverse_at(const sdre_model_params *p, const sdre_inverse_config *c,
                                      const test_ref *s, double t, sdre_inverse_status *st)
{
    sdre_inverse_output o;
    const sdre_flat_reference r = reference_at(s, t);
    *st = sdre_inverse_compute(p, c, &r, &o);
    return o;
}

/* Five-point stencil of output component i (state index, or SDRE_MODEL_N for the command) at t:
 * error -d^4 f^(5)/30 + O(d^6). */
static double stencil(const sdre_model_params *p, const sdre_inverse_config *c, const test_ref *s,
                      double t, int i, double d)
{
    double v[4];
    const double offsets[4] = {-2.0, -1.0, 1.0, 2.0};
    int j;
    for (j = 0; j < 4; ++j) {
        sdre_inverse_status st;
        const sdre_inverse_output o = inverse_at(p, c, s, t + offsets[j] * d, &st);
        v[j] = i < SDRE_MODEL_N ? o.state[i] : o.command_V;
    }
    return (v[0] - 8.0 * v[1] + 8.0 * v[2] - v[3]) / (12.0 * d);
}

/* d/dt of output component i: the stencil at d and d/2 with Richardson's step removing the
 * d^4 term. */
static double output_rate(const sdre_model_params *p, const sdre_inverse_config *c,
                          const test_ref *s, double t, int i, double d)
{
    return (16.0 * stencil(p, c, s, t, i, 0.5 * d) - stencil(p, c, s, t, i, d)) / 15.0;
}

/* The documented friction smoothing speed: v_s0 sqrt(1 + (y''/a_s)^2). */
static double smoothing_speed(const sdre_inverse_config *c, double accel)
{
    const double s = accel / c->friction_smoothing_acceleration_m_s2;
    return c->friction_smoothing_speed_m_s * sqrt(1.0 + s * s);
}

static double load_flow_model(const sdre_model_params *p, double ve, double pl)
{
    /* eq. (10)-(11): Psi(ve) ve sqrt(P_s - |P_L|) */
    return sdre_model_flow_coefficient(p, sdre_model_ve_substitute(p, ve)) * ve *
           sqrt(p->supply_pressure_Pa - fabs(pl));
}

/* Residuals of (7), (9)-(11), (12) over one period of a sine, at every instant where the spool
 * is outside the dead-band blend and P_L keeps its sign over the stencil. The force balance is
 * held against the inverse's tanh friction everywhere and against the model's sgn friction where
 * the two agree to 1e-9 (|ydot| >= min_speed_multiple v_s). The rates come from Richardson-
 * extrapolated five-point stencils of the outputs (step 1.25e-5 of the period: truncation and rounding near
 * 1e-11, also at the turns, where the tanh moves on a time scale of v_s/|yddot|). near_turn
 * counts the instants slower than that, where the friction's derivatives shape P_L', ve'
 * and ve''. */
static int check_residuals(const sdre_model_params *p, const sdre_inverse_config *c,
                           const test_ref *s, double min_speed_multiple, int *near_turn)
{
    const double period = 2.0 * PI / s->omega_rad_s;
    const double d = 1.25e-5 * period;
    const double w = p->valve_natural_freq_rad_s;
    const double compliance = p->chamber_volume_m3 / (2.0 * p->bulk_modulus_Pa);
    const double fs = p->coulomb_friction_N + p->guide_friction_coeff * p->guide_normal_load_N;
    int j, checked = 0;
    *near_turn = 0;
    for (j = 0; j < 2000; ++j) {
        const double t = (j + 0.37) * period / 2000.0;
        const sdre_flat_reference r = reference_at(s, t);
        sdre_inverse_status st;
        const sdre_inverse_output o = inverse_at(p, c, s, t, &st);
        const double pl = o.state[SDRE_X_PL], ve = o.state[SDRE_X_VE];
        sdre_inverse_status st_lo, st_hi;
        const sdre_inverse_output lo = inverse_at(p, c, s, t - 2.0 * d, &st_lo);
        const sdre_inverse_output hi = inverse_at(p, c, s, t + 2.0 * d, &st_hi);
        double force, scale_force, pl_rate, flow_res, ve_rate, ve_acc, valve_res;

        /* the smooth friction: exact on every instant */
        force = p->mass_kg * r.y[2] + p->viscous_friction_Ns_m * r.y[1] +
                fs * tanh(r.y[1] / smoothing_speed(c, r.y[2])) -
                p->piston_area_m2 * pl;
        scale_force = p->mass_kg * fabs(r.y[2]) + p->viscous_friction_Ns_m * fabs(r.y[1]) + fs;
        assert_true(fabs(force) <= 1e-12 * scale_force);
        assert_true(o.state[SDRE_X_YDOT] == r.y[1] && o.state[SDRE_X_Y] == r.y[0]);

        if (o.in_deadband_blend || lo.in_deadband_blend || hi.in_deadband_blend ||
            pl * lo.state[SDRE_X_PL] <= 0.0 || pl * hi.state[SDRE_X_PL] <= 0.0) {
            continue;
        }
        assert_int_equal(st, SDRE_INVERSE_OK);
        ++checked;
        if (fabs(r.y[1]) >= min_speed_multiple * smoothing_speed(c, r.y[2])) {
            /* (7) with the model's own friction, sgn(ydot) */
            force = p->mass_kg * r.y[2] + p->viscous_friction_Ns_m * r.y[1] +
                    sdre_model_sliding_friction(p, r.y[1]) - p->piston_area_m2 * pl;
            assert_true(fabs(force) <= 1e-9 * scale_force);
        } else {
            ++*near_turn;
        }
        /* (9)-(11): V_0/(2 beta) dP_L/dt = -A_p ydot + Psi(ve) ve sqrt(P_s - |P_L|) */
        pl_rate = output_rate(p, c, s, t, SDRE_X_PL, d);
        flow_res = compliance * pl_rate + p->piston_area_m2 * r.y[1] - load_flow_model(p, ve, pl);
        assert_true(fabs(flow_res) <= 1e-9 * fabs(load_flow_model(p, ve, pl)));
        ASSERT_CLOSE(o.load_flow_m3_s, load_flow_model(p, ve, pl), 1e-12, 0.0);
        /* x_d[vedot] is the time derivative of x_d[ve] */
        ve_rate = output_rate(p, c, s, t, SDRE_X_VE, d);
        ASSERT_CLOSE(o.state[SDRE_X_VEDOT], ve_rate, 1e-9, fabs(ve) * s->omega_rad_s);
        /* (12): vedd/w^2 + (2 zeta/w) vedot + ve = k_e u + v_e0 */
        ve_acc = output_rate(p, c, s, t, SDRE_X_VEDOT, d);
        valve_res = ve_acc / (w * w) + 2.0 * p->valve_damping / w * o.state[SDRE_X_VEDOT] + ve -
                    p->valve_input_gain * o.command_V - p->spool_bias_V;
        assert_true(fabs(valve_res) <=
                    1e-9 * (p->valve_input_gain * fabs(o.command_V) + fabs(p->spool_bias_V) +
                            fabs(ve)));
    }
    return checked;
}

static void test_inverse_matches_model(void **state)
{
    sdre_model_params p;
    sdre_inverse_config c;
    /* the paper's 40 mm, 1 Hz */
    const test_ref paper = {0.04, 2.0 * PI * 1.0, 0.0, 0.0, 0.0, 0.0, 0};
    const test_ref faster = {0.01, 2.0 * PI * 2.5, 0.03, 0.0, 0.0, 0.0, 0};
    int near_turn;
    (void)state;
    sdre_model_params_default(&p);
    sdre_inverse_config_default(&c);
    /* Defaults: tanh = sgn to 1e-9 of the force once |ydot| >= 12 v_s (2 F_s e^-24). */
    assert_true(check_residuals(&p, &c, &paper, 12.0,
                                &near_turn) > 1800);
    assert_true(near_turn > 100);
    assert_true(check_residuals(&p, &c, &faster, 12.0,
                                &near_turn) > 1500);
    assert_true(near_turn > 100);
    /* A sharper friction sign, and other parameters: the inverse uses them, not the
     * defaults' values. */
    c.friction_smoothing_speed_m_s = 5e-3;
    p.valve_damping = 0.5;
    p.spool_bias_V = -0.05;
    p.deadband_pos_V = 0.2;
    p.deadband_neg_V = -0.6;
    p.flow_gain_neg = 4e-7;
    p.mass_kg = 800.0;
    p.supply_pressure_Pa = 1.2e7;
    assert_true(check_residuals(&p, &c, &paper, 12.0,
                                &near_turn) > 1800);
    assert_true(near_turn > 10);
}

static void test_inverse_at_rest(void **state)
{
    sdre_model_params p;
    sdre_inverse_output o;
    sdre_flat_reference r;
    (void)state;
    sdre_model_params_default(&p);
    memset(&r, 0, sizeof r);
    r.y[0] = 0.05;
    memset(&o, 0x5a, sizeof o);
    assert_int_equal(sdre_inverse_compute(&p, NULL, &r, &o), SDRE_INVERSE_OK);
    assert_true(o.state[SDRE_X_PL] == 0.0);
    assert_true(o.state[SDRE_X_YDOT] == 0.0 && o.state[SDRE_X_Y] == 0.05);
    assert_true(o.state[SDRE_X_VE] == 0.0 && o.state[SDRE_X_VEDOT] == 0.0);
    assert_true(o.load_flow_m3_s == 0.0);
    /* the command that centres the spool: k_e u + v_e0 = 0 */
    ASSERT_CLOSE(o.command_V, -0.01 / 0.49, 1e-15, 0.0);
    assert_true(o.in_deadband_blend);
    assert_false(o.pressure_limited || o.spool_limited || o.command_limited);
}

/* Constant velocity v: P_L' = 0, so Q_L = A_p v exactly and the spool sits still at ve(Q_L). */
static sdre_inverse_output at_speed(const sdre_model_params *p, double v, sdre_inverse_status *st)
{
    sdre_flat_reference r;
    sdre_inverse_output o;
    memset(&r, 0, sizeof r);
    r.y[0] = 0.01;
    r.y[1] = v;
    *st = sdre_inverse_compute(p, NULL, &r, &o);
    return o;
}

static void test_deadband_crossing_static(void **state)
{
    sdre_model_params p;
    sdre_inverse_config c;
    double v, prev_ve = -1e9, blend_lo = 1.0, blend_hi = -1.0, max_step[2] = {0.0, 0.0};
    const double steps[2] = {2e-6, 1e-6};
    int pass;
    (void)state;
    sdre_model_params_default(&p);
    sdre_inverse_config_default(&c);
    for (pass = 0; pass < 2; ++pass) {
        prev_ve = -1e9;
        for (v = -0.03; v <= 0.03; v += steps[pass]) {
            sdre_inverse_status st;
            const sdre_inverse_output o = at_speed(&p, v, &st);
            const double ve = o.state[SDRE_X_VE];
            assert_int_equal(st, SDRE_INVERSE_OK);
            /* standing spool: u_ff is the static command of the spool position */
            assert_true(o.state[SDRE_X_VEDOT] == 0.0);
            ASSERT_CLOSE(o.command_V, (ve - p.spool_bias_V) / p.valve_input_gain, 1e-14, 1e-3);
            /* monotone in the flow: no chatter, one crossing */
            assert_true(ve >= prev_ve);
            if (prev_ve > -1e9) {
                max_step[pass] = fmax(max_step[pass], ve - prev_ve);
            }
            prev_ve = ve;
            if (o.in_deadband_blend) {
                blend_lo = fmin(blend_lo, o.load_flow_m3_s);
                blend_hi = fmax(blend_hi, o.load_flow_m3_s);
            } else {
                /* outside the blend: the model passes exactly the flow asked for */
                ASSERT_CLOSE(load_flow_model(&p, ve, o.state[SDRE_X_PL]), p.piston_area_m2 * v,
                             1e-12, 0.0);
            }
        }
    }
    /* continuous: halving the step halves the largest change of ve (a jump would stay) */
    assert_true(max_step[1] <= 0.51 * max_step[0]);
    /* At constant speed (no flow rate) the blend is the narrowest: it spans
     * 2 SDRE_INVERSE_NARROWEST_BLEND Q_w of flow, scaled by sqrt((P_s - |P_L|)/P_s) at its
     * edges, where |P_L| <= (F_s + sigma 0.01 m/s)/A_p (the edges lie below 10 mm/s). */
    {
        const double fs = p.coulomb_friction_N + p.guide_friction_coeff * p.guide_normal_load_N;
        const double load = (fs + p.viscous_friction_Ns_m * 0.01) / p.piston_area_m2;
        const double width = 2.0 * SDRE_INVERSE_NARROWEST_BLEND * c.deadband_blend_flow_m3_s;
        assert_true(blend_hi - blend_lo <= width);
        /* the sampled span misses at most one speed step of flow at each end */
        assert_true(blend_hi - blend_lo >=
                    width * sqrt((p.supply_pressure_Pa - load) / p.supply_pressure_Pa) -
                        2.0 * steps[0] * p.piston_area_m2);
        assert_true(blend_lo < 0.0 && blend_hi > 0.0);
    }
    /* zero flow: the centred spool */
    {
        sdre_inverse_status st;
        const sdre_inverse_output o = at_speed(&p, 0.0, &st);
        assert_true(o.state[SDRE_X_VE] == 0.0);
        ASSERT_CLOSE(o.command_V, -p.spool_bias_V / p.valve_input_gain, 1e-15, 0.0);
    }
}

/* Through the turn of the paper's sine the spool crosses the band with ve, ve' and u_ff
 * continuous; the one step is where P_L changes sign, the kink of sqrt(P_s - |P_L|) in the
 * model, and it stays small. */
static void test_deadband_crossing_dynamic(void **state)
{
    sdre_model_params p;
    const test_ref paper = {0.04, 2.0 * PI, 0.0, 0.0, 0.0, 0.0, 0};
    const double steps[2] = {2e-6, 1e-6};
    double jump[2][3] = {{0}}, kink_step = 0.0;
    double ve_rate_max = 0.0;
    int pass, i, blend_samples = 0;
    (void)state;
    sdre_model_params_default(&p);
    for (pass = 0; pass < 2; ++pass) {
        sdre_inverse_status st;
        sdre_inverse_output prev = inverse_at(&p, NULL, &paper, 0.22, &st);
        double t;
        for (t = 0.22 + steps[pass]; t < 0.28; t += steps[pass]) {
            const sdre_inverse_output o = inverse_at(&p, NULL, &paper, t, &st);
            const double d_ve = fabs(o.state[SDRE_X_VE] - prev.state[SDRE_X_VE]);
            const double d_ved = fabs(o.state[SDRE_X_VEDOT] - prev.state[SDRE_X_VEDOT]);
            const double d_u = fabs(o.command_V - prev.command_V);
            assert_int_equal(st, SDRE_INVERSE_OK);
            ve_rate_max = fmax(ve_rate_max, fabs(o.state[SDRE_X_VEDOT]));
            blend_samples += o.in_deadband_blend ? 1 : 0;
            if (o.state[SDRE_X_PL] * prev.state[SDRE_X_PL] <= 0.0) {
                kink_step = fmax(kink_step, d_u);
                /* ve itself is continuous there */
                assert_true(d_ve <= 1.01 * ve_rate_max * steps[pass]);
            } else {
                jump[pass][0] = fmax(jump[pass][0], d_ve);
                jump[pass][1] = fmax(jump[pass][1], d_ved);
                jump[pass][2] = fmax(jump[pass][2], d_u);
            }
            prev = o;
        }
    }
    assert_true(blend_samples > 1000); /* the crossing happened in the window */
    for (i = 0; i < 3; ++i) {
        assert_true(jump[1][i] <= 0.51 * jump[0][i]);
    }
    assert_true(kink_step > 0.0 && kink_step <= 0.05);
}

/* A flow that comes to rest inside the blend, reversing a little or not at all. The width
 * shrinks with the flow's rate, and x_d[vedot] and the spool's acceleration must still be the
 * time derivatives of x_d[ve] and x_d[vedot], here against Richardson-extrapolated stencils of
 * the outputs (away from P_L's sign change, the kink of the orifice law). With the width held
 * constant in the derivatives the rate missed by up to 79 V/s where ve moved at 56 V/s at most,
 * and the valve equation (12) by 1.1-1.3 V of spool: the feed-forward threw the spool across
 * the band. The rate is exact. The acceleration leaves out the width's dw/dr T o^(3) term
 * (sdre_inverse.c). With friction, whose curvature a few mm/s before rest makes o^(3), it
 * misses by 1.8 % (at rest) and 0.7 % (reversing) of its largest value, checked at 5 %, and the
 * valve equation holds to 0.015 V, checked at 0.03 V. Without friction o^(3) is small: 2.5e-4
 * and 0.36 mV, checked at 1e-3 and 1 mV. */
static void test_deadband_rates_near_rest(void **state)
{
    sdre_model_params p;
    sdre_inverse_config c;
    /* ydot = a tau + j tau^2 / 2: at rest (a = 0) or at -a^2/(2 j) = -0.25 mm/s (a = 0.1); the
     * third case at rest without friction */
    const double accels[3] = {0.0, 0.1, 0.0};
    const double w_n = 152.3;
    int k;
    (void)state;
    sdre_model_params_default(&p);
    sdre_inverse_config_default(&c);
    for (k = 0; k < 3; ++k) {
        const test_ref dip = {0.0, 0.0, 0.0, accels[k], 20.0, 0.1, 1};
        if (k == 2) {
            p.coulomb_friction_N = 0.0;
            p.guide_friction_coeff = 0.0;
            p.viscous_friction_Ns_m = 0.0;
        }
        const double d = 1e-5;
        double t, rate_err = 0.0, rate_max = 0.0, acc_err = 0.0, acc_max = 0.0, valve_err = 0.0;
        int checked = 0;
        for (t = 0.07; t < 0.13; t += 1e-4) {
            sdre_inverse_status st, st_lo, st_hi;
            const sdre_inverse_output o = inverse_at(&p, &c, &dip, t, &st);
            const sdre_inverse_output lo = inverse_at(&p, &c, &dip, t - 2.0 * d, &st_lo);
            const sdre_inverse_output hi = inverse_at(&p, &c, &dip, t + 2.0 * d, &st_hi);
            double ve_rate, ve_acc, valve_res;
            assert_int_equal(st, SDRE_INVERSE_OK);
            if (!(o.in_deadband_blend && lo.in_deadband_blend && hi.in_deadband_blend) ||
                o.state[SDRE_X_PL] * lo.state[SDRE_X_PL] <= 0.0 ||
                o.state[SDRE_X_PL] * hi.state[SDRE_X_PL] <= 0.0) {
                continue;
            }
            ++checked;
            ve_rate = output_rate(&p, &c, &dip, t, SDRE_X_VE, d);
            ve_acc = output_rate(&p, &c, &dip, t, SDRE_X_VEDOT, d);
            rate_err = fmax(rate_err, fabs(o.state[SDRE_X_VEDOT] - ve_rate));
            rate_max = fmax(rate_max, fabs(ve_rate));
            acc_err = fmax(acc_err, fabs(o.spool_acceleration_V_s2 - ve_acc));
            acc_max = fmax(acc_max, fabs(ve_acc));
            valve_res = ve_acc / (w_n * w_n) + 2.0 * p.valve_damping / w_n * ve_rate +
                        o.state[SDRE_X_VE] - p.valve_input_gain * o.command_V - p.spool_bias_V;
            valve_err = fmax(valve_err, fabs(valve_res));
        }
        assert_true(checked > 400); /* about 50 ms of the 60 ms lie inside the blend */
        assert_true(rate_err <= 1e-7 * rate_max);
        /* in the spool's volts; with the width held constant it was 1.1-1.3 V */
        if (k < 2) {
            assert_true(acc_err <= 0.05 * acc_max);
            assert_true(valve_err <= 0.03);
        } else {
            assert_true(acc_err <= 1e-3 * acc_max);
            assert_true(valve_err <= 1e-3);
        }
    }
}

static void test_limiters(void **state)
{
    sdre_model_params p;
    sdre_inverse_config c;
    sdre_flat_reference r;
    sdre_inverse_output o;
    double v, prev_ve = -1e9;
    bool seen_ok = false, seen_limited = false;
    (void)state;
    sdre_model_params_default(&p);
    sdre_inverse_config_default(&c);
    /* 1 m/s needs ve = v_ep + A_p v / (k_qp sqrt(P_s - P_L)) ~ 7 V > v_e0 + 4.9 V */
    memset(&r, 0, sizeof r);
    r.y[1] = 1.0;
    assert_int_equal(sdre_inverse_compute(&p, &c, &r, &o), SDRE_INVERSE_BEYOND_CAPACITY);
    assert_true(o.spool_limited && !o.pressure_limited);
    assert_true(fabs(o.state[SDRE_X_VE] - p.spool_bias_V) < p.valve_input_gain * 10.0);
    assert_true(fabs(o.command_V) <= 10.0);
    /* 200 m/s^2 needs m a / A_p = 8.8 MPa > P_s */
    memset(&r, 0, sizeof r);
    r.y[2] = 200.0;
    assert_int_equal(sdre_inverse_compute(&p, &c, &r, &o), SDRE_INVERSE_BEYOND_CAPACITY);
    assert_true(o.pressure_limited);
    assert_true(fabs(o.state[SDRE_X_PL]) < 0.95 * p.supply_pressure_Pa);
    assert_true(o.state[SDRE_X_PL] > 0.9 * 0.95 * p.supply_pressure_Pa);
    /* a sharp jerk asks for more command than the DAC has */
    memset(&r, 0, sizeof r);
    r.y[1] = 0.1;
    r.y[2] = 100.0; /* the spool must move at ~670 V/s: (2 zeta/w) 670/k_e = 12.6 V */
    assert_int_equal(sdre_inverse_compute(&p, &c, &r, &o), SDRE_INVERSE_BEYOND_CAPACITY);
    assert_true(o.command_limited && fabs(o.command_V) < 10.0);
    /* Across the spool knee the spool stays continuous and monotone, and the status turns. */
    for (v = 0.4; v < 1.2; v += 1e-5) {
        sdre_inverse_status st;
        const sdre_inverse_output q = at_speed(&p, v, &st);
        assert_true(q.state[SDRE_X_VE] >= prev_ve);
        if (prev_ve > -1e9) {
            assert_true(q.state[SDRE_X_VE] - prev_ve <= 2e-4);
        }
        prev_ve = q.state[SDRE_X_VE];
        assert_true(q.state[SDRE_X_VE] < p.spool_bias_V + p.valve_input_gain * 10.0);
        if (st == SDRE_INVERSE_OK) {
            assert_false(seen_limited); /* limited only above the knee */
            assert_true(q.state[SDRE_X_VE] - p.spool_bias_V <= 0.9 * 4.9 + 1e-12);
            seen_ok = true;
        } else {
            assert_int_equal(st, SDRE_INVERSE_BEYOND_CAPACITY);
            seen_limited = true;
        }
    }
    assert_true(seen_ok && seen_limited);
}

/* With the pressure limiter acting, x_d and u_ff stay a trajectory of the pressure and valve
 * equations (the force balance is what gives way), so the limiter's derivatives in Q_L, ve' and
 * ve'' are right. A demanding pressure with a modest flow needs a small piston: A_p = 1e-3 m^2,
 * no friction, and a constant jerk that carries m yddot / A_p across the knee 0.9 x 0.95 P_s at
 * 6e7 Pa/s while the piston passes through rest. */
static void test_pressure_limiter_consistent(void **state)
{
    sdre_model_params p;
    sdre_inverse_config c;
    test_ref ramp = {0.0, 0.0, 0.0, 0.0, 0.0, 0.1, 1};
    double knee, t, w, compliance;
    int checked = 0, limited = 0;
    (void)state;
    sdre_model_params_default(&p);
    p.piston_area_m2 = 1e-3;
    p.coulomb_friction_N = 0.0;
    p.guide_friction_coeff = 0.0;
    p.viscous_friction_Ns_m = 0.0;
    sdre_inverse_config_default(&c);
    c.deadband_blend_flow_m3_s = 1e-5; /* the flow here is ~1e-4 m^3/s */
    knee = c.saturation_knee_fraction * c.pressure_limit_fraction * p.supply_pressure_Pa;
    ramp.accel_m_s2 = knee * p.piston_area_m2 / p.mass_kg; /* the knee at t_c */
    ramp.jerk_m_s3 = 6e7 * p.piston_area_m2 / p.mass_kg;
    w = p.valve_natural_freq_rad_s;
    compliance = p.chamber_volume_m3 / (2.0 * p.bulk_modulus_Pa);
    for (t = ramp.t_center_s - 2e-3; t < ramp.t_center_s + 8e-3; t += 1e-4) {
        const double d = 1e-5;
        sdre_inverse_status st;
        const sdre_inverse_output o = inverse_at(&p, &c, &ramp, t, &st);
        const double pl = o.state[SDRE_X_PL], ve = o.state[SDRE_X_VE];
        double flow_res, valve_res;
        assert_false(o.spool_limited || o.command_limited || o.in_deadband_blend);
        assert_int_equal(st, o.pressure_limited ? SDRE_INVERSE_BEYOND_CAPACITY : SDRE_INVERSE_OK);
        assert_true(o.pressure_limited == (t > ramp.t_center_s));
        assert_true(pl <= knee + (pl > knee ? 0.1 * knee : 0.0));
        limited += o.pressure_limited ? 1 : 0;
        flow_res = compliance * output_rate(&p, &c, &ramp, t, SDRE_X_PL, d) +
                   p.piston_area_m2 * o.state[SDRE_X_YDOT] - load_flow_model(&p, ve, pl);
        assert_true(fabs(flow_res) <= 1e-9 * fabs(load_flow_model(&p, ve, pl)));
        ASSERT_CLOSE(o.state[SDRE_X_VEDOT], output_rate(&p, &c, &ramp, t, SDRE_X_VE, d), 1e-9,
                     fabs(ve) * 100.0);
        valve_res = output_rate(&p, &c, &ramp, t, SDRE_X_VEDOT, d) / (w * w) +
                    2.0 * p.valve_damping / w * o.state[SDRE_X_VEDOT] + ve -
                    p.valve_input_gain * o.command_V - p.spool_bias_V;
        assert_true(fabs(valve_res) <=
                    1e-9 * (p.valve_input_gain * fabs(o.command_V) + fabs(p.spool_bias_V) +
                            fabs(ve)));
        ++checked;
    }
    assert_true(checked == 100 && limited > 70);
}

static bool output_finite(const sdre_inverse_output *o)
{
    int k;
    for (k = 0; k < SDRE_MODEL_N; ++k) {
        if (!isfinite(o->state[k])) {
            return false;
        }
    }
    return isfinite(o->command_V) && isfinite(o->load_flow_m3_s);
}

static void test_invalid_and_extreme_inputs(void **state)
{
    sdre_model_params p;
    sdre_inverse_config c;
    sdre_flat_reference r;
    sdre_inverse_output o;
    int k;
    (void)state;
    sdre_model_params_default(&p);
    sdre_inverse_config_default(&c);
    for (k = 0; k <= SDRE_FLAT_ORDER; ++k) {
        memset(&r, 0, sizeof r);
        r.y[0] = 0.02;
        r.y[k] = k % 2 ? (double)NAN : (double)INFINITY;
        memset(&o, 0x5a, sizeof o);
        assert_int_equal(sdre_inverse_compute(&p, &c, &r, &o), SDRE_INVERSE_INVALID_INPUT);
        assert_true(output_finite(&o));
        /* the rest state at y_d (0 when y_d itself is not finite), centred spool */
        assert_true(o.state[SDRE_X_Y] == (k == 0 ? 0.0 : 0.02));
        assert_true(o.state[SDRE_X_PL] == 0.0 && o.state[SDRE_X_VE] == 0.0);
        ASSERT_CLOSE(o.command_V, -0.01 / 0.49, 1e-15, 0.0);
        assert_false(o.pressure_limited || o.spool_limited || o.command_limited);
    }
    memset(&r, 0, sizeof r);
    assert_int_equal(sdre_inverse_compute(&p, &c, NULL, &o), SDRE_INVERSE_INVALID_INPUT);
    assert_true(output_finite(&o));
    assert_int_equal(sdre_inverse_compute(&p, &c, &r, NULL), SDRE_INVERSE_INVALID_INPUT);
    assert_int_equal(sdre_inverse_compute(NULL, &c, &r, &o), SDRE_INVERSE_INVALID_INPUT);
    assert_true(output_finite(&o) && o.command_V == 0.0);
    /* non-physical parameters: rest, and no centring command to trust */
    p.mass_kg = 0.0;
    assert_int_equal(sdre_inverse_compute(&p, &c, &r, &o), SDRE_INVERSE_INVALID_INPUT);
    assert_true(output_finite(&o) && o.command_V == 0.0);
    sdre_model_params_default(&p);
    p.deadband_neg_V = 0.1;
    assert_int_equal(sdre_inverse_compute(&p, &c, &r, &o), SDRE_INVERSE_INVALID_INPUT);
    sdre_model_params_default(&p);
    /* a configuration out of range */
    c.friction_smoothing_speed_m_s = 0.0;
    assert_int_equal(sdre_inverse_compute(&p, &c, &r, &o), SDRE_INVERSE_INVALID_INPUT);
    ASSERT_CLOSE(o.command_V, -0.01 / 0.49, 1e-15, 0.0);
    sdre_inverse_config_default(&c);
    c.pressure_limit_fraction = 1.0;
    assert_int_equal(sdre_inverse_compute(&p, &c, &r, &o), SDRE_INVERSE_INVALID_INPUT);
    sdre_inverse_config_default(&c);
    /* finite but absurd: an intermediate overflows, the output is still finite */
    r.y[5] = 1e308;
    assert_int_equal(sdre_inverse_compute(&p, &c, &r, &o), SDRE_INVERSE_BEYOND_CAPACITY);
    assert_true(output_finite(&o));
    memset(&r, 0, sizeof r);
    for (k = 1; k <= SDRE_FLAT_ORDER; ++k) {
        r.y[k] = (k % 2 ? 1.0 : -1.0) * 1e300;
    }
    assert_int_equal(sdre_inverse_compute(&p, &c, &r, &o), SDRE_INVERSE_BEYOND_CAPACITY);
    assert_true(output_finite(&o) && fabs(o.command_V) <= 10.0);
    assert_true(fabs(o.state[SDRE_X_PL]) < p.supply_pressure_Pa);
    /* NULL configuration means the defaults */
    {
        const test_ref paper = {0.04, 2.0 * PI, 0.0, 0.0, 0.0, 0.0, 0};
        sdre_inverse_output a, b;
        r = reference_at(&paper, 0.1234);
        assert_int_equal(sdre_inverse_compute(&p, NULL, &r, &a), SDRE_INVERSE_OK);
        assert_int_equal(sdre_inverse_compute(&p, &c, &r, &b), SDRE_INVERSE_OK);
        for (k = 0; k < SDRE_MODEL_N; ++k) {
            assert_true(a.state[k] == b.state[k]);
        }
        assert_true(a.command_V == b.command_V && a.load_flow_m3_s == b.load_flow_m3_s);
    }
}

static void test_config_and_names(void **state)
{
    sdre_inverse_config c;
    (void)state;
    sdre_inverse_config_default(&c);
    assert_int_equal(sdre_inverse_config_check(&c), SDRE_OK);
    assert_true(c.friction_smoothing_speed_m_s == 0.01 && c.deadband_blend_flow_m3_s == 1e-4);
    assert_true(c.deadband_valve_time_constants == 1.35 &&
                c.friction_smoothing_acceleration_m_s2 == 2.0);
    c.deadband_blend_flow_m3_s = -1.0;
    assert_int_equal(sdre_inverse_config_check(&c), SDRE_INVALID_INPUT);
    sdre_inverse_config_default(&c);
    c.deadband_valve_time_constants = 0.0;
    assert_int_equal(sdre_inverse_config_check(&c), SDRE_INVALID_INPUT);
    sdre_inverse_config_default(&c);
    c.friction_smoothing_acceleration_m_s2 = (double)NAN;
    assert_int_equal(sdre_inverse_config_check(&c), SDRE_INVALID_INPUT);
    sdre_inverse_config_default(&c);
    c.saturation_knee_fraction = 1.0;
    assert_int_equal(sdre_inverse_config_check(&c), SDRE_INVALID_INPUT);
    sdre_inverse_config_default(&c);
    c.command_limit_V = (double)NAN;
    assert_int_equal(sdre_inverse_config_check(&c), SDRE_INVALID_INPUT);
    sdre_inverse_config_default(&c);
    c.pressure_limit_fraction = 0.0;
    assert_int_equal(sdre_inverse_config_check(&c), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_inverse_config_check(NULL), SDRE_INVALID_INPUT);
    sdre_inverse_config_default(NULL); /* no crash */
    assert_string_equal(sdre_inverse_status_name(SDRE_INVERSE_OK), "ok");
    assert_string_equal(sdre_inverse_status_name(SDRE_INVERSE_BEYOND_CAPACITY),
                        "beyond_capacity");
    assert_string_equal(sdre_inverse_status_name(SDRE_INVERSE_INVALID_INPUT), "invalid_input");
    assert_string_equal(sdre_inverse_status_name(SDRE_INVERSE_STATUS_COUNT), "unknown");
}

static void test_plan(void **state)
{
    /* The plan's constants against their definitions, its refusals, and the trusted evaluation
     * with a plan the same to the bit as the checked one, also for a model whose adapted
     * fields (flow gains, edges, valve gain) differ from the plan's model. */
    sdre_model_params p, adapted;
    sdre_inverse_config cfg;
    sdre_inverse_plan plan, untouched;
    const sdre_flat_reference refs[3] = {{{0.01, 0.05, 0.3, -2.0, -10.0, 40.0}},
                                         {{-0.02, -0.2, 1.5, 8.0, -30.0, 100.0}},
                                         {{0.0, 1e-4, -0.5, 0.0, 2.0, 0.0}}};
    const double force[4] = {3000.0, -2e4, 0.0, 0.0};
    int i;
    (void)state;
    sdre_model_params_default(&p);
    sdre_inverse_config_default(&cfg);
    assert_int_equal(sdre_inverse_plan_init(&p, &cfg, &plan), SDRE_OK);
    ASSERT_CLOSE(plan.inv_piston_area_m2 * p.piston_area_m2, 1.0, 1e-15, 0.0);
    ASSERT_CLOSE(plan.inv_root_supply * sqrt(p.supply_pressure_Pa), 1.0, 1e-15, 0.0);
    ASSERT_CLOSE(plan.compliance_m3_Pa, p.chamber_volume_m3 / (2.0 * p.bulk_modulus_Pa), 1e-15,
                 0.0);
    ASSERT_CLOSE(plan.pressure_knee_Pa,
                 cfg.saturation_knee_fraction * cfg.pressure_limit_fraction * p.supply_pressure_Pa,
                 1e-15, 0.0);
    ASSERT_CLOSE(plan.valve_time_s * p.valve_damping * p.valve_natural_freq_rad_s,
                 cfg.deadband_valve_time_constants, 1e-15, 0.0);
    memset(&untouched, 0x5a, sizeof untouched);
    plan = untouched;
    assert_int_equal(sdre_inverse_plan_init(NULL, &cfg, &plan), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_inverse_plan_init(&p, &cfg, NULL), SDRE_INVALID_INPUT);
    cfg.command_limit_V = 0.0;
    assert_int_equal(sdre_inverse_plan_init(&p, &cfg, &plan), SDRE_INVALID_INPUT);
    sdre_inverse_config_default(&cfg);
    p.piston_area_m2 = -1.0;
    assert_int_equal(sdre_inverse_plan_init(&p, &cfg, &plan), SDRE_INVALID_INPUT);
    assert_memory_equal(&plan, &untouched, sizeof plan);
    sdre_model_params_default(&p);
    assert_int_equal(sdre_inverse_plan_init(&p, NULL, &plan), SDRE_OK); /* the defaults */
    adapted = p;
    adapted.flow_gain_pos *= 1.3;
    adapted.flow_gain_neg *= 0.8;
    adapted.deadband_pos_V *= 1.1;
    adapted.valve_input_gain *= 0.9;
    for (i = 0; i < 3; ++i) {
        sdre_inverse_output checked, trusted;
        memset(&checked, 0, sizeof checked);
        memset(&trusted, 0, sizeof trusted);
        assert_int_equal(sdre_inverse_compute_loaded(&adapted, &cfg, &refs[i], force, &checked),
                         sdre_inverse_compute_trusted(&adapted, &cfg, &plan, &refs[i], force,
                                                      &trusted));
        assert_memory_equal(&checked, &trusted, sizeof checked);
    }
}

/* The cruising speed against the flow balance it solves, written out here: A_p v equals the
 * orifice flow at the spool of the command across the steady load's pressure; without viscous
 * friction the closed form c sqrt(P_r) / A_p. */
static void test_speed_capacity(void **state)
{
    sdre_model_params p;
    double rise, fall, rise_9, fall_9, before = -1.0;
    const double commands[3] = {2.0, 9.0, 10.0};
    int k;
    (void)state;
    sdre_model_params_default(&p);
    for (k = 0; k < 3; ++k) {
        const double u = commands[k];
        const double ve_rise = p.spool_bias_V + p.valve_input_gain * u;
        const double ve_fall = p.spool_bias_V - p.valve_input_gain * u;
        const double friction =
            p.coulomb_friction_N + p.guide_friction_coeff * p.guide_normal_load_N;
        assert_int_equal(sdre_inverse_speed_capacity(&p, u, &rise, &fall), SDRE_OK);
        ASSERT_CLOSE(p.piston_area_m2 * rise,
                     p.flow_gain_pos * (ve_rise - p.deadband_pos_V) *
                         sqrt(p.supply_pressure_Pa -
                              (p.viscous_friction_Ns_m * rise + friction) / p.piston_area_m2),
                     1e-13, 0.0);
        ASSERT_CLOSE(p.piston_area_m2 * fall,
                     p.flow_gain_neg * (p.deadband_neg_V - ve_fall) *
                         sqrt(p.supply_pressure_Pa -
                              (p.viscous_friction_Ns_m * fall + friction) / p.piston_area_m2),
                     1e-13, 0.0);
        assert_true(rise > before);
        before = rise;
    }
    /* the default rig at the DAC's 10 V: 0.586 and 0.584 m/s (the plant's own figure in
     * docs/tracking.md: about 0.58 m/s at the viscous load) */
    assert_true(rise > 0.585 && rise < 0.587 && fall > 0.583 && fall < 0.585);
    {
        sdre_model_params q = p;
        double opening, friction;
        q.viscous_friction_Ns_m = 0.0;
        assert_int_equal(sdre_inverse_speed_capacity(&q, 9.0, &rise_9, &fall_9), SDRE_OK);
        opening =
            q.flow_gain_pos * (q.spool_bias_V + 9.0 * q.valve_input_gain - q.deadband_pos_V);
        friction =
            q.coulomb_friction_N + q.guide_friction_coeff * q.guide_normal_load_N;
        ASSERT_CLOSE(rise_9,
                     opening * sqrt(q.supply_pressure_Pa - friction / q.piston_area_m2) /
                         q.piston_area_m2,
                     1e-14, 0.0);
    }
    /* refusals, outputs untouched */
    rise = fall = 7.0;
    assert_int_equal(sdre_inverse_speed_capacity(NULL, 9.0, &rise, &fall), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_inverse_speed_capacity(&p, 9.0, NULL, &fall), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_inverse_speed_capacity(&p, 9.0, &rise, NULL), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_inverse_speed_capacity(&p, 0.0, &rise, &fall), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_inverse_speed_capacity(&p, -1.0, &rise, &fall), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_inverse_speed_capacity(&p, (double)NAN, &rise, &fall),
                     SDRE_INVALID_INPUT);
    assert_int_equal(sdre_inverse_speed_capacity(&p, (double)INFINITY, &rise, &fall),
                     SDRE_INVALID_INPUT);
    /* 0.8 V puts the rising spool at 0.402 V, inside the dead band's 0.43 V edge */
    assert_int_equal(sdre_inverse_speed_capacity(&p, 0.8, &rise, &fall), SDRE_INVALID_INPUT);
    {
        sdre_model_params q = p;
        q.coulomb_friction_N = q.supply_pressure_Pa * q.piston_area_m2; /* takes all of P_s */
        assert_int_equal(sdre_inverse_speed_capacity(&q, 9.0, &rise, &fall), SDRE_INVALID_INPUT);
        /* a wider lower edge (-0.6 V): at 1 V the falling spool (-0.48 V) stays inside */
        q = p;
        q.deadband_neg_V = -0.6;
        assert_int_equal(sdre_inverse_speed_capacity(&q, 1.0, &rise, &fall), SDRE_INVALID_INPUT);
        q = p;
        q.mass_kg = (double)NAN;
        assert_int_equal(sdre_inverse_speed_capacity(&q, 9.0, &rise, &fall), SDRE_INVALID_INPUT);
    }
    assert_true(rise == 7.0 && fall == 7.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_inverse_matches_model),
        cmocka_unit_test(test_inverse_at_rest),
        cmocka_unit_test(test_deadband_crossing_static),
        cmocka_unit_test(test_deadband_crossing_dynamic),
        cmocka_unit_test(test_deadband_rates_near_rest),
        cmocka_unit_test(test_limiters),
        cmocka_unit_test(test_pressure_limiter_consistent),
        cmocka_unit_test(test_invalid_and_extreme_inputs),
        cmocka_unit_test(test_config_and_names),
        cmocka_unit_test(test_plan),
        cmocka_unit_test(test_speed_capacity),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
