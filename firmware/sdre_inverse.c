/* Flat-output inverse of the model (eqs. 7, 9-12) with truncated-Taylor jets; sdre_inverse.h. */
#include "sdre_inverse.h"
#include "sdre_sqrt.h"
#include "sdre_inverse_internal.h"
#include "sdre_checks_internal.h"

#include <math.h>
#include <string.h>

/* Above this scaled excess the soft limiter is 1 to double precision (1 - z^-4/4). */
#define LIMITER_FLAT_BEYOND 1e8

/* A quantity and its first three time derivatives. Every operation computes order k from
 * orders <= k only, so a jet whose top order is unknown (set to 0) still carries exact lower
 * orders: from Q_L on only orders 0..2 are meaningful (Q_L uses P_L', and P_L''' is the
 * highest the reference's y^(5) provides). */
typedef struct jet {
    double d[4];
} jet;

static jet jet_scaled_sum(double a, jet x, double b, jet y)
{
    jet r;
    int k;
    for (k = 0; k < 4; ++k) {
        r.d[k] = a * x.d[k] + b * y.d[k];
    }
    return r;
}

static jet jet_mul(jet a, jet b)
{
    jet r;
    r.d[0] = a.d[0] * b.d[0];
    r.d[1] = a.d[1] * b.d[0] + a.d[0] * b.d[1];
    r.d[2] = a.d[2] * b.d[0] + 2.0 * a.d[1] * b.d[1] + a.d[0] * b.d[2];
    r.d[3] = a.d[3] * b.d[0] + 3.0 * a.d[2] * b.d[1] + 3.0 * a.d[1] * b.d[2] + a.d[0] * b.d[3];
    return r;
}

/* f(g(t)) from f and its first three derivatives at g(t) (Faa di Bruno to order 3). */
static jet jet_compose(const double f[4], jet g)
{
    jet r;
    const double g1 = g.d[1];
    r.d[0] = f[0];
    r.d[1] = f[1] * g1;
    r.d[2] = f[2] * g1 * g1 + f[1] * g.d[2];
    r.d[3] = f[3] * g1 * g1 * g1 + 3.0 * f[2] * g1 * g.d[2] + f[1] * g.d[3];
    return r;
}

const char *sdre_inverse_status_name(sdre_inverse_status status)
{
    switch (status) {
    case SDRE_INVERSE_OK:
        return "ok";
    case SDRE_INVERSE_BEYOND_CAPACITY:
        return "beyond_capacity";
    case SDRE_INVERSE_INVALID_INPUT:
        return "invalid_input";
    case SDRE_INVERSE_STATUS_COUNT:
    default:
        return "unknown";
    }
}

void sdre_inverse_config_default(sdre_inverse_config *cfg)
{
    if (cfg == NULL) {
        return;
    }
    /* Both smoothings act below a piston speed of 10 mm/s (4 % of the paper's 40 mm 1 Hz sine's
     * 0.25 m/s peak). Friction: reversing F_s changes P_L by 2 F_s/A_p, which draws oil; that
     * flow keeps Q_L monotone through a turn at acceleration a when
     * v_s > sqrt(0.77 V_0/(2 beta) F_s a)/A_p (0.77 = max |d sech^2/dz|), 4.9 mm/s at the sine's
     * 1.58 m/s^2: 10 mm/s leaves a factor 4 in acceleration, and the spool crosses the dead band
     * once per turn. */
    cfg->friction_smoothing_speed_m_s = 0.01;
    /* Dead band: the flow of A_p x 10 mm/s at the default A_p = 0.01 m^2. The crossing takes
     * 2 Q_w/|dQ_L/dt| = 2 Q_w/(A_p a) = 12.7 ms at that turn, 1.35 valve time constants
     * 1/(zeta w) = 9.4 ms: the valve can make it without the command reaching its limit. */
    cfg->deadband_blend_flow_m3_s = 1e-4;
    /* A fixed width would keep a slow motion (a few mm/s) inside the blend for its whole
     * stroke, with the spool short of the edge: the dead band's error floor again. Tied to the
     * flow's rate the crossing lasts about 2 x 10 ms whatever the speed, and the widest width
     * above is what the paper sine's turn (and faster ones) get. */
    cfg->deadband_crossing_time_s = 0.01;
    /* A faster turn than the paper sine's would cross in less than those 1.35 valve time
     * constants (2.8 ms at 20 mm, 3 Hz) and saturate the command: the widest blend grows with
     * A_p |y''| to keep the crossing at 1.35 time constants. */
    cfg->deadband_valve_time_constants = 1.35;
    /* The friction criterion above, v_s > sqrt(0.77 V_0/(2 beta) F_s a)/A_p, grows with the
     * turn's acceleration a; v_s sqrt(1 + (a/a_s)^2) with a_s = 2 m/s^2 meets it with a factor
     * of at least 2.5 at every a (closest near a = 2 m/s^2), and is the paper sine's 10 mm/s
     * within 27 % at its turn (20 mm at 3 Hz: 37 mm/s). */
    cfg->friction_smoothing_acceleration_m_s2 = 2.0;
    cfg->pressure_limit_fraction = 0.95;
    cfg->command_limit_V = 10.0;
    cfg->saturation_knee_fraction = 0.9;
}

static bool in_open_unit_interval(double v) { return isfinite(v) && v > 0.0 && v < 1.0; }

sdre_status sdre_inverse_config_check(const sdre_inverse_config *cfg)
{
    if (cfg == NULL || !sdre_finite_positive(cfg->friction_smoothing_speed_m_s) ||
        !sdre_finite_positive(cfg->deadband_blend_flow_m3_s) || !sdre_finite_positive(cfg->deadband_crossing_time_s) ||
        !sdre_finite_positive(cfg->deadband_valve_time_constants) ||
        !sdre_finite_positive(cfg->friction_smoothing_acceleration_m_s2) ||
        !in_open_unit_interval(cfg->pressure_limit_fraction) || !sdre_finite_positive(cfg->command_limit_V) ||
        !in_open_unit_interval(cfg->saturation_knee_fraction)) {
        return SDRE_INVALID_INPUT;
    }
    return SDRE_OK;
}

/* Odd soft limiter: the identity for |x| <= knee, above it knee + L g((|x| - knee)/L) with
 * g(z) = z/(1 + z^4)^(1/4) and L = limit - knee, so |f| < limit. g = z - z^5/4 + ..., so the
 * joint is C^4: value and three derivatives match the identity. f[0..3]: f and f', f'', f'''. */
static bool soft_limit(double x, double knee, double limit, double f[4])
{
    const double ax = fabs(x);
    const double span = limit - knee;
    double z, g0, g1, g2, g3;
    if (!(ax > knee)) {
        f[0] = x;
        f[1] = 1.0;
        f[2] = 0.0;
        f[3] = 0.0;
        return false;
    }
    z = (ax - knee) / span;
    if (z > LIMITER_FLAT_BEYOND) {
        g0 = 1.0;
        g1 = 0.0;
        g2 = 0.0;
        g3 = 0.0;
    } else {
        const double z2 = z * z;
        const double q = 1.0 / sdre_sqrt(sdre_sqrt(1.0 + z2 * z2)); /* (1 + z^4)^(-1/4) */
        const double q4 = q * q * q * q;
        const double q5 = q4 * q;
        const double q9 = q5 * q4;
        g0 = z * q;
        g1 = q5;
        g2 = -5.0 * z2 * z * q9;
        g3 = (30.0 * z2 * z2 * z2 - 15.0 * z2) * q9 * q4;
    }
    f[0] = knee + span * g0;
    f[1] = g1;
    f[2] = g2 / span;
    f[3] = g3 / (span * span);
    if (x < 0.0) {
        f[0] = -f[0];
        f[2] = -f[2];
    }
    return true;
}

/* The blend's shape on t in [0, 1]: phi(t) = t - int_0^t H, H = 10 t^3 - 15 t^4 + 6 t^5 (a
 * smoothstep), so phi' = 1 - H falls from 1 to 0 and phi(1) = 1/2, its second and third
 * derivatives zero at both ends. f[0..2]: phi and its first two derivatives; f[3] = 0 (ve is
 * carried to order 2 only). */
static void blend_shape(double t, double f[4])
{
    const double t2 = t * t;
    const double t3 = t2 * t;
    f[0] = t - t3 * t * (2.5 - 3.0 * t + t2);
    f[1] = 1.0 - t3 * (10.0 - 15.0 * t + 6.0 * t2);
    f[2] = -30.0 * t2 * (1.0 - 2.0 * t + t2);
    f[3] = 0.0;
}

/* The spool position for the opening jet o (o = Q_L / sqrt(P_s - |P_L|), m^3/(s Pa^0.5)):
 * eq. (11) inverted outside the blend [-o_n, o_p], two halves inside that meet at ve = 0 (zero
 * flow, the centred spool) with a common slope s0 and zero curvature. On the positive side
 * ve = g_p o + 2 v_ep phi(o/o_p), g_p = 1/k_qp: its slope in o falls from s0 to g_p, so ve is
 * monotone in o, steepest at zero flow, and joins the branch with its value and three
 * derivatives (C^3). Likewise the negative side with |v_en|, g_n and o_n. The half's end must
 * reach the branch value, (s0 + g_p) o_p / 2 = v_ep + g_p o_p, so o_p = 2 v_ep / (s0 - g_p);
 * s0 is the root of o_p + o_n = 2 o_w, a quadratic.
 *
 * The half-width o_w moves with the flow's rate (width[1], width[2]: its first two time
 * derivatives), so inside the blend t = o / o_p(o_w) is differentiated as a quotient. Without
 * that, where the flow comes to rest without reversing (the width shrinking with the rate),
 * ve's rate missed ve's own rate by more than that rate, and the feed-forward sent the spool
 * across the band. Differentiating o_p + o_n = 2 o_w through s0, with a = o_p/(s0 - g_p) and
 * b = o_n/(s0 - g_n): do_p/do_w = 2 a/(a + b), do_n/do_w = 2 b/(a + b). Their curvature in o_w,
 * 8 a b/(a + b)^3 (1/(s0 - g_p) - 1/(s0 - g_n)), times o_w'^2 is left out: in ve'' it is below
 * 1e-4 of the peak (unit.test_inverse), under the term the caller leaves out.
 * ve: orders 0..2, ve->d[3] = 0. Returns whether o lies inside the blend. */
static bool deadband_blend_inside(const sdre_model_params *p, const double width[3], jet o,
                                  jet *ve)
{
    const double e_p = p->deadband_pos_V;
    const double e_n = -p->deadband_neg_V;
    const double g_p = 1.0 / p->flow_gain_pos;
    const double g_n = 1.0 / p->flow_gain_neg;
    const double o_w = width[0];
    /* e_p/(s - g_p) + e_n/(s - g_n) = o_w: its larger root, s0 > max(g_p, g_n) */
    const double qb = o_w * (g_p + g_n) + e_p + e_n;
    const double qc = o_w * g_p * g_n + e_p * g_n + e_n * g_p;
    const double s0 = (qb + sdre_sqrt(fmax(qb * qb - 4.0 * o_w * qc, 0.0))) / (2.0 * o_w);
    /* 1/(s0 - g_p) and 1/(s0 - g_n) from one division */
    const double inv_both = 1.0 / ((s0 - g_p) * (s0 - g_n));
    const double inv_dp = (s0 - g_n) * inv_both;
    const double inv_dn = (s0 - g_p) * inv_both;
    const double o_p = 2.0 * e_p * inv_dp;
    const double o_n = 2.0 * e_n * inv_dn;
    const bool positive = o.d[0] >= 0.0;
    const double g = positive ? g_p : g_n;
    double f[4], inv_len, r;
    jet len, t;
    ve->d[3] = 0.0;
    if (o.d[0] >= o_p || o.d[0] <= -o_n) {
        ve->d[0] = (positive ? p->deadband_pos_V : p->deadband_neg_V) + o.d[0] * g;
        ve->d[1] = o.d[1] * g;
        ve->d[2] = o.d[2] * g;
        return false;
    }
    {
        /* this side's half-width and its time derivatives through o_w's; 1/(a + b) and 1/len
         * from one division */
        const double a = o_p * inv_dp;
        const double b = o_n * inv_dn;
        const double this_len = positive ? o_p : o_n;
        const double inv_prod = 1.0 / ((a + b) * this_len);
        const double h = this_len * inv_prod;
        const double slope = 2.0 * (positive ? a : b) * h;
        inv_len = (a + b) * inv_prod;
        len.d[0] = this_len;
        len.d[1] = slope * width[1];
        len.d[2] = slope * width[2];
    }
    /* t = o / len, mirrored on the negative side (ve(o) = g_n o - 2 |v_en| phi(-o/o_n)):
     * t len = +-o, differentiated twice */
    r = positive ? inv_len : -inv_len;
    t.d[0] = o.d[0] * r;
    t.d[1] = o.d[1] * r - t.d[0] * len.d[1] * inv_len;
    t.d[2] = o.d[2] * r - (2.0 * t.d[1] * len.d[1] + t.d[0] * len.d[2]) * inv_len;
    t.d[3] = 0.0;
    blend_shape(t.d[0], f);
    t = jet_compose(f, t);
    {
        const double two_e = positive ? 2.0 * e_p : -2.0 * e_n;
        int k;
        for (k = 0; k < 3; ++k) {
            ve->d[k] = g * o.d[k] + two_e * t.d[k];
        }
    }
    return true;
}

/* deadband_blend_inside() where o may lie inside the blend; the branch directly where it cannot. */
static bool deadband_blend(const sdre_model_params *p, const double width[3], jet o, jet *ve)
{
    if (fabs(o.d[0]) >= 2.0 * width[0]) {
        /* beyond both halves (o_p + o_n = 2 o_w): the branch, without the blend's root */
        const bool up = o.d[0] > 0.0;
        const double g_side = 1.0 / (up ? p->flow_gain_pos : p->flow_gain_neg);
        ve->d[0] = (up ? p->deadband_pos_V : p->deadband_neg_V) + o.d[0] * g_side;
        ve->d[1] = o.d[1] * g_side;
        ve->d[2] = o.d[2] * g_side;
        ve->d[3] = 0.0;
        return false;
    }
    return deadband_blend_inside(p, width, o, ve);
}

/* Sign of the first nonzero order of a jet: the side |P_L| is on (or about to be on). */
static double jet_sign(jet a)
{
    int k;
    for (k = 0; k < 4; ++k) {
        if (a.d[k] > 0.0) {
            return 1.0;
        }
        if (a.d[k] < 0.0) {
            return -1.0;
        }
    }
    return 0.0;
}

/* The plan of checked parameters and configuration. */
static void plan_fill(const sdre_model_params *p, const sdre_inverse_config *cfg,
                      sdre_inverse_plan *plan)
{
    plan->inv_smoothing_speed_s_m = 1.0 / cfg->friction_smoothing_speed_m_s;
    plan->inv_smoothing_accel_s2_m = 1.0 / cfg->friction_smoothing_acceleration_m_s2;
    plan->friction_N = p->coulomb_friction_N + p->guide_friction_coeff * p->guide_normal_load_N;
    plan->inv_piston_area_m2 = 1.0 / p->piston_area_m2;
    plan->compliance_m3_Pa = p->chamber_volume_m3 / (2.0 * p->bulk_modulus_Pa);
    plan->pressure_limit_Pa = cfg->pressure_limit_fraction * p->supply_pressure_Pa;
    plan->pressure_knee_Pa = cfg->saturation_knee_fraction * plan->pressure_limit_Pa;
    plan->inv_root_supply = 1.0 / sdre_sqrt(p->supply_pressure_Pa);
    plan->valve_time_s = cfg->deadband_valve_time_constants /
                         (p->valve_damping * p->valve_natural_freq_rad_s);
    plan->inv_natural_freq_s = 1.0 / p->valve_natural_freq_rad_s;
}

sdre_status sdre_inverse_plan_init(const sdre_model_params *p, const sdre_inverse_config *cfg,
                                   sdre_inverse_plan *plan)
{
    sdre_inverse_config defaults;
    const sdre_inverse_config *use = cfg;
    if (use == NULL) {
        sdre_inverse_config_default(&defaults);
        use = &defaults;
    }
    if (p == NULL || plan == NULL || sdre_model_params_check(p) != SDRE_OK ||
        sdre_inverse_config_check(use) != SDRE_OK) {
        return SDRE_INVALID_INPUT;
    }
    plan_fill(p, use, plan);
    return SDRE_OK;
}

static void rest_output(const sdre_model_params *p, bool params_ok, double y0,
                        sdre_inverse_output *out)
{
    (void)memset(out, 0, sizeof(*out));
    out->state[SDRE_X_Y] = isfinite(y0) ? y0 : 0.0;
    if (params_ok) {
        const double centre = -p->spool_bias_V / p->valve_input_gain;
        out->command_V = isfinite(centre) ? centre : 0.0;
    }
}

/* The inverse; with check false the model and the configuration are taken as valid (the
 * controller checked both once, at init: sdre_inverse_internal.h). */
static sdre_inverse_status inverse(const sdre_model_params *p, const sdre_inverse_config *cfg,
                                   const sdre_inverse_plan *plan,
                                   const sdre_flat_reference *ref, const double *specimen_N,
                                   sdre_inverse_output *out, bool check)
{
    sdre_inverse_config defaults;
    sdre_inverse_plan checked_plan;
    const sdre_inverse_plan *constants;
    const double *y;
    double f[4], fs, spool_limit, ve0, u_raw, u;
    const jet unit = {{1.0, 0.0, 0.0, 0.0}}; /* the constant 1 */
    jet z, fric, pl_raw, pl, q, abs_pl, inv_root, open, ve_raw, ve_dev, ve;
    bool params_ok, limited_p, limited_ve, limited_u, blend;
    int k;

    if (out == NULL) {
        return SDRE_INVERSE_INVALID_INPUT;
    }
    params_ok = !check || sdre_model_params_check(p) == SDRE_OK;
    if (cfg == NULL) {
        sdre_inverse_config_default(&defaults);
        cfg = &defaults;
    }
    if (ref == NULL) {
        rest_output(p, params_ok, 0.0, out);
        return SDRE_INVERSE_INVALID_INPUT;
    }
    y = ref->y;
    for (k = 0; k <= SDRE_FLAT_ORDER; ++k) {
        if (!isfinite(y[k])) {
            rest_output(p, params_ok, y[0], out);
            return SDRE_INVERSE_INVALID_INPUT;
        }
    }
    for (k = 0; specimen_N != NULL && k < 4; ++k) {
        if (!isfinite(specimen_N[k])) {
            rest_output(p, params_ok, y[0], out);
            return SDRE_INVERSE_INVALID_INPUT;
        }
    }
    if (!params_ok || (check && sdre_inverse_config_check(cfg) != SDRE_OK)) {
        rest_output(p, params_ok, y[0], out);
        return SDRE_INVERSE_INVALID_INPUT;
    }
    if (check) {
        plan_fill(p, cfg, &checked_plan);
    }
    constants = check ? &checked_plan : plan;

    /* (7): A_p P_L = m y'' + sigma y' + F_s tanh(y'/v_s) + F, to order 3 (uses y^(5)); F the
     * specimen's force jet, when given. */
    fs = constants->friction_N;
    {
        /* z = y'/v_s with v_s = v_s0 sqrt(1 + (y''/a_s)^2): 1/v_s as a jet in y'' (uses y^(5)),
         * h(s) = (1 + s^2)^(-1/2) and its derivatives at s = y''/a_s. */
        const double inv_a_s = constants->inv_smoothing_accel_s2_m;
        const double inv_v0 = constants->inv_smoothing_speed_s_m;
        const double sc = y[2] * inv_a_s;
        const double inv_u = 1.0 / (1.0 + sc * sc);
        const double h = sdre_sqrt(inv_u);
        jet speed, accel;
        f[0] = inv_v0 * h;
        f[1] = -inv_v0 * sc * h * inv_u;
        f[2] = inv_v0 * (2.0 * sc * sc - 1.0) * h * inv_u * inv_u;
        f[3] = inv_v0 * 3.0 * sc * (3.0 - 2.0 * sc * sc) * h * inv_u * inv_u * inv_u;
        for (k = 0; k < 4; ++k) {
            speed.d[k] = y[k + 1];
            accel.d[k] = y[k + 2] * inv_a_s;
        }
        z = jet_mul(speed, jet_compose(f, accel));
    }
    {
        const double t = tanh(z.d[0]);
        const double sech2 = 1.0 - t * t;
        f[0] = t;
        f[1] = sech2;
        f[2] = -2.0 * t * sech2;
        f[3] = (6.0 * t * t - 2.0) * sech2;
    }
    fric = jet_compose(f, z);
    {
        const double inv_area = constants->inv_piston_area_m2;
        for (k = 0; k < 4; ++k) {
            const double load = specimen_N != NULL ? specimen_N[k] : 0.0;
            pl_raw.d[k] = (p->mass_kg * y[k + 2] + p->viscous_friction_Ns_m * y[k + 1] +
                           fs * fric.d[k] + load) *
                          inv_area;
        }
    }
    limited_p = soft_limit(pl_raw.d[0], constants->pressure_knee_Pa, constants->pressure_limit_Pa, f);
    pl = jet_compose(f, pl_raw);

    /* (9): Q_L = A_p y' + V_0/(2 beta) P_L', orders 0..2. */
    {
        const double compliance = constants->compliance_m3_Pa;
        for (k = 0; k < 3; ++k) {
            q.d[k] = p->piston_area_m2 * y[k + 1] + compliance * pl.d[k + 1];
        }
        q.d[3] = 0.0;
    }

    /* (10): opening = Q_L / sqrt(P_s - |P_L|); the limiter keeps the radicand >= 5 % of P_s
     * (default), so the root is real and bounded away from 0. */
    {
        const double s = jet_sign(pl);
        for (k = 0; k < 4; ++k) {
            abs_pl.d[k] = s * pl.d[k];
        }
        abs_pl.d[3] = 0.0;
    }
    {
        /* radicand P_s - |P_L| with its derivatives, then its square root */
        /* cppcheck-suppress misra-c2012-9.3 ; a struct from a call, not a partial array list */
        const jet radicand = jet_scaled_sum(-1.0, abs_pl, p->supply_pressure_Pa, unit);
        const double r = sdre_sqrt(radicand.d[0]);
        const double ir = 1.0 / r; /* the radicand is r^2 */
        jet root;
        f[0] = r;
        f[1] = 0.5 * ir;
        f[2] = -0.25 * ir * ir * ir;
        f[3] = 0.0; /* order 3 is not carried past Q_L */
        root = jet_compose(f, radicand);
        /* 1/root: x -> 1/x at x = r, the same reciprocal */
        f[0] = ir;
        f[1] = -ir * ir;
        f[2] = 2.0 * ir * ir * ir;
        f[3] = 0.0;
        inv_root = jet_compose(f, root);
    }
    open = jet_mul(q, inv_root);

    /* (11) inverted, with the dead-band blend at zero load, its width tied to the opening's
     * rate (sdre_inverse.h, docs/tracking.md section 1). */
    {
        /* The widest blend grows with the rigid-body flow rate A_p |y''| so that the crossing
         * lasts at least deadband_valve_time_constants valve time constants 1/(zeta w): a
         * faster turn gets a wider blend instead of a spool step the valve cannot make. */
        const double valve_time_s = constants->valve_time_s;
        const double inv_root_ps = constants->inv_root_supply;
        const double rigid = 0.5 * valve_time_s * p->piston_area_m2 * fabs(y[2]) * inv_root_ps;
        double widest = cfg->deadband_blend_flow_m3_s * inv_root_ps;
        const double narrowest = SDRE_INVERSE_NARROWEST_BLEND * widest;
        /* width = n + r^2/(n + |r|) with r = T o' (T the crossing time, n the narrowest
         * width): a smooth floor, T|o'| + n^2/(n + |r|) above it, so the width and its two
         * rates stay continuous where the flow's rate passes zero (no square root: the tick's
         * budget). Its second rate leaves out the term dw/dr T o^(3), since o^(3) needs y^(6);
         * dw/dr is 0 at r = 0, so the term is small where the rates matter, a flow coming to
         * rest. At the widest width, a plain bound, the width is taken as constant. */
        const double rate = cfg->deadband_crossing_time_s * open.d[1];
        const double inv_floor = 1.0 / (narrowest + fabs(rate));
        double width[3];
        widest = rigid > widest ? rigid : widest;
        width[0] = narrowest + rate * rate * inv_floor;
        width[1] = 0.0;
        width[2] = 0.0;
        if (width[0] >= widest) {
            width[0] = widest;
        } else if (fabs(open.d[0]) < 2.0 * width[0]) {
            /* the rates act only inside the blend: o_p + o_n = 2 width, each side below it */
            const double rate_rate = cfg->deadband_crossing_time_s * open.d[2];
            const double ratio = narrowest * inv_floor;
            const double slope = (1.0 - ratio * ratio) * (rate < 0.0 ? -1.0 : 1.0);
            width[1] = slope * rate_rate;
            width[2] = 2.0 * ratio * ratio * inv_floor * rate_rate * rate_rate;
        } else {
            /* beyond twice the width: the branch, which does not use the width's rates */
        }
        blend = deadband_blend(p, width, open, &ve_raw);
    }

    /* The spool's range about its bias: v_e0 +/- k_e u_max. */
    ve0 = p->spool_bias_V;
    spool_limit = p->valve_input_gain * cfg->command_limit_V;
    ve_dev = ve_raw;
    ve_dev.d[0] -= ve0;
    limited_ve = soft_limit(ve_dev.d[0], cfg->saturation_knee_fraction * spool_limit,
                            spool_limit, f);
    ve = jet_compose(f, ve_dev);
    ve.d[0] += ve0;

    /* (12) inverted: k_e u = ve''/w^2 + (2 zeta/w) ve' + ve - v_e0. */
    {
        const double inv_w = constants->inv_natural_freq_s;
        u_raw = ((ve.d[2] * inv_w + 2.0 * p->valve_damping * ve.d[1]) * inv_w + ve.d[0] - ve0) /
                p->valve_input_gain;
    }
    limited_u = soft_limit(u_raw, cfg->saturation_knee_fraction * cfg->command_limit_V,
                           cfg->command_limit_V, f);
    u = f[0];

    out->state[SDRE_X_YDOT] = y[1];
    out->state[SDRE_X_Y] = y[0];
    out->state[SDRE_X_PL] = pl.d[0];
    out->load_pressure_rate[0] = pl.d[1];
    out->load_pressure_rate[1] = pl.d[2];
    out->state[SDRE_X_VEDOT] = ve.d[1];
    out->state[SDRE_X_VE] = ve.d[0];
    out->spool_acceleration_V_s2 = ve.d[2];
    out->command_V = u;
    out->load_flow_m3_s = q.d[0];
    out->in_deadband_blend = blend;
    out->pressure_limited = limited_p;
    out->spool_limited = limited_ve;
    out->command_limited = limited_u;

    /* A finite reference can still overflow an intermediate (y^(5) near DBL_MAX). */
    {
        bool finite = isfinite(out->command_V) && isfinite(out->load_flow_m3_s);
        for (k = 0; k < SDRE_MODEL_N; ++k) {
            finite = finite && isfinite(out->state[k]);
        }
        if (!finite) {
            rest_output(p, true, y[0], out);
            out->pressure_limited = true;
            out->spool_limited = true;
            out->command_limited = true;
            return SDRE_INVERSE_BEYOND_CAPACITY;
        }
    }
    return (limited_p || limited_ve || limited_u) ? SDRE_INVERSE_BEYOND_CAPACITY
                                                  : SDRE_INVERSE_OK;
}

sdre_inverse_status sdre_inverse_compute(const sdre_model_params *p,
                                         const sdre_inverse_config *cfg,
                                         const sdre_flat_reference *ref,
                                         sdre_inverse_output *out)
{
    return inverse(p, cfg, NULL, ref, NULL, out, true);
}

sdre_inverse_status sdre_inverse_compute_loaded(const sdre_model_params *p,
                                                const sdre_inverse_config *cfg,
                                                const sdre_flat_reference *ref,
                                                const double specimen_force[4],
                                                sdre_inverse_output *out)
{
    return inverse(p, cfg, NULL, ref, specimen_force, out, true);
}

sdre_inverse_status sdre_inverse_compute_trusted(const sdre_model_params *p,
                                                 const sdre_inverse_config *cfg,
                                                 const sdre_inverse_plan *plan,
                                                 const sdre_flat_reference *ref,
                                                 const double specimen_force[4],
                                                 sdre_inverse_output *out)
{
    return inverse(p, cfg, plan, ref, specimen_force, out, false);
}

/* A_p v = c sqrt(P_r - sigma v / A_p), the positive root in the form that does not cancel. */
static double cruising_speed(const sdre_model_params *p, double opening, double free_pressure_Pa)
{
    const double area = p->piston_area_m2;
    const double c2 = opening * opening;
    const double b = c2 * p->viscous_friction_Ns_m / area;
    const double c0 = c2 * free_pressure_Pa;
    return 2.0 * c0 / (b + sdre_sqrt(b * b + 4.0 * area * area * c0));
}

sdre_status sdre_inverse_speed_capacity(const sdre_model_params *p, double command_V,
                                        double *rise_m_s, double *fall_m_s)
{
    double spool_rise_V, spool_fall_V, free_pressure_Pa;
    if (p == NULL || rise_m_s == NULL || fall_m_s == NULL ||
        sdre_model_params_check(p) != SDRE_OK || !sdre_finite_positive(command_V)) {
        return SDRE_INVALID_INPUT;
    }
    spool_rise_V = p->spool_bias_V + p->valve_input_gain * command_V;
    spool_fall_V = p->spool_bias_V - p->valve_input_gain * command_V;
    free_pressure_Pa = p->supply_pressure_Pa -
                       (p->coulomb_friction_N + p->guide_friction_coeff * p->guide_normal_load_N) /
                           p->piston_area_m2;
    if (!(spool_rise_V > p->deadband_pos_V) || !(spool_fall_V < p->deadband_neg_V) ||
        !(free_pressure_Pa > 0.0)) {
        return SDRE_INVALID_INPUT;
    }
    *rise_m_s = cruising_speed(p, p->flow_gain_pos * (spool_rise_V - p->deadband_pos_V),
                               free_pressure_Pa);
    *fall_m_s = cruising_speed(p, p->flow_gain_neg * (p->deadband_neg_V - spool_fall_V),
                               free_pressure_Pa);
    return SDRE_OK;
}
