/* The desktop plant: eq. (13) with stick-slip friction, dead-band valve and end stops. */
#include "sdre_sim_plant.h"

#include <math.h>
#include <string.h>

/* The integrated state: the controller's five and the specimen's hysteretic variable z. */
#define PLANT_N (SDRE_MODEL_N + 1u)
#define PLANT_Z SDRE_MODEL_N

/* Regula falsi iterations that locate one mode switch; each costs one RK4 step. */
#define EVENT_LOCATE_MAX_ITERATIONS 40u

void sdre_sim_plant_config_default(sdre_sim_plant_config *cfg)
{
    memset(cfg, 0, sizeof(*cfg));
    sdre_model_params_default(&cfg->model);
    cfg->flow_law = SDRE_SIM_FLOW_ORIFICE;
    cfg->stroke_limit_m = 0.2;
    sdre_sim_specimen_default(&cfg->specimen);
}

double sdre_sim_plant_friction_level(const sdre_sim_plant_config *cfg)
{
    return cfg->model.coulomb_friction_N +
           cfg->model.guide_friction_coeff * cfg->model.guide_normal_load_N;
}

/* Psi(ve) ve of eq. (11), written without the division by ve. */
static double valve_opening(const sdre_model_params *m, double ve_V)
{
    if (ve_V > m->deadband_pos_V) {
        return m->flow_gain_pos * (ve_V - m->deadband_pos_V);
    }
    if (ve_V < m->deadband_neg_V) {
        return m->flow_gain_neg * (ve_V - m->deadband_neg_V);
    }
    return 0.0;
}

double sdre_sim_plant_load_flow(const sdre_sim_plant_config *cfg, double ve_V, double pl_Pa)
{
    const double opening = valve_opening(&cfg->model, ve_V);
    double drop_Pa;
    if (opening == 0.0) {
        return 0.0;
    }
    if (cfg->flow_law == SDRE_SIM_FLOW_SYMMETRIC) {
        drop_Pa = cfg->model.supply_pressure_Pa - fabs(pl_Pa);
    } else {
        /* opening has the sign of ve: feeding A meters across P_s - P_L, feeding B P_s + P_L. */
        drop_Pa = cfg->model.supply_pressure_Pa - (opening > 0.0 ? pl_Pa : -pl_Pa);
    }
    if (!(drop_Pa > 0.0)) {
        return 0.0;
    }
    return opening * sqrt(drop_Pa);
}

bool sdre_sim_plant_finite(const sdre_sim_plant *p)
{
    size_t i;
    for (i = 0; i < SDRE_MODEL_N; ++i) {
        if (!isfinite(p->x[i])) {
            return false;
        }
    }
    return isfinite(p->specimen_z) != 0;
}

bool sdre_sim_plant_init(sdre_sim_plant *p, const sdre_sim_plant_config *cfg, double y0_m)
{
    if (p == NULL || cfg == NULL || sdre_model_params_check(&cfg->model) != SDRE_OK ||
        !isfinite(cfg->stroke_limit_m) || !(cfg->stroke_limit_m > 0.0) || !isfinite(y0_m) ||
        (cfg->flow_law != SDRE_SIM_FLOW_ORIFICE && cfg->flow_law != SDRE_SIM_FLOW_SYMMETRIC) ||
        !sdre_sim_specimen_check(&cfg->specimen)) {
        return false;
    }
    memset(p, 0, sizeof(*p));
    p->cfg = *cfg;
    p->x[SDRE_X_Y] = y0_m;
    /* An unpowered valve (u = 0) rests at its bias. */
    p->x[SDRE_X_VE] = cfg->model.spool_bias_V;
    p->motion = SDRE_SIM_STUCK;
    sdre_sim_plant_set_state(p, p->x);
    return true;
}

void sdre_sim_plant_set_state(sdre_sim_plant *p, const double x[SDRE_MODEL_N])
{
    const double limit = p->cfg.stroke_limit_m;
    memmove(p->x, x, sizeof(p->x));
    if (p->x[SDRE_X_Y] > limit) {
        p->x[SDRE_X_Y] = limit;
    } else if (p->x[SDRE_X_Y] < -limit) {
        p->x[SDRE_X_Y] = -limit;
    }
    if (p->x[SDRE_X_YDOT] > 0.0) {
        p->motion = SDRE_SIM_SLIDING_POS;
    } else if (p->x[SDRE_X_YDOT] < 0.0) {
        p->motion = SDRE_SIM_SLIDING_NEG;
    } else {
        p->motion = SDRE_SIM_STUCK;
    }
}

double sdre_sim_plant_specimen_force(const sdre_sim_plant *p)
{
    return sdre_sim_specimen_force(&p->cfg.specimen, p->x[SDRE_X_Y], p->x[SDRE_X_YDOT],
                                   p->specimen_z);
}

void sdre_sim_plant_chamber_pressures(const sdre_sim_plant *p, double *pa_Pa, double *pb_Pa)
{
    const double ps = p->cfg.model.supply_pressure_Pa;
    *pa_Pa = 0.5 * (ps + p->x[SDRE_X_PL]);
    *pb_Pa = 0.5 * (ps - p->x[SDRE_X_PL]);
}

/* Coefficients of the right-hand side, computed once per advance (no divisions in the loop). */
typedef struct rhs_coeffs {
    const sdre_sim_plant_config *cfg;
    double inv_mass;       /* 1/m (1/kg) */
    double area;           /* A_p (m^2) */
    double viscous;        /* sigma (N s/m) */
    double friction;       /* F_c + mu N (N) */
    double stiffness_rate; /* 2 beta / V_0 (Pa/m^3) */
    double wn2;            /* w^2 (1/s^2) */
    double two_zeta_wn;    /* 2 zeta w (1/s) */
    double spool_target;   /* k_e u + v_e0 (V) */
    bool has_specimen;     /* a specimen is mounted: F_s and z are computed */
    double z_bound;        /* |z| <= this (-) */
} rhs_coeffs;

static void rhs_coeffs_init(rhs_coeffs *c, const sdre_sim_plant_config *cfg, double u_V)
{
    const sdre_model_params *m = &cfg->model;
    c->cfg = cfg;
    c->inv_mass = 1.0 / m->mass_kg;
    c->area = m->piston_area_m2;
    c->viscous = m->viscous_friction_Ns_m;
    c->friction = sdre_sim_plant_friction_level(cfg);
    c->stiffness_rate = 2.0 * m->bulk_modulus_Pa / m->chamber_volume_m3;
    c->wn2 = m->valve_natural_freq_rad_s * m->valve_natural_freq_rad_s;
    c->two_zeta_wn = 2.0 * m->valve_damping * m->valve_natural_freq_rad_s;
    c->spool_target = m->valve_input_gain * u_V + m->spool_bias_V;
    c->has_specimen = cfg->specimen.kind != SDRE_SIM_SPECIMEN_NONE;
    c->z_bound = sdre_sim_specimen_z_bound(&cfg->specimen);
}

/* F_s at state x with velocity ydot (0 while stuck). */
static double specimen_force(const sdre_sim_plant_config *cfg, const double x[PLANT_N],
                             double ydot)
{
    return sdre_sim_specimen_force(&cfg->specimen, x[SDRE_X_Y], ydot, x[PLANT_Z]);
}

/* Right-hand side of eq. (13) with the friction mode held; smooth within a mode. */
static void plant_rhs(const rhs_coeffs *c, sdre_sim_motion motion, const double x[PLANT_N],
                      double dx[PLANT_N])
{
    const double ydot = (motion == SDRE_SIM_STUCK) ? 0.0 : x[SDRE_X_YDOT];
    double accel = 0.0;
    dx[PLANT_Z] = 0.0;
    if (motion != SDRE_SIM_STUCK) {
        const double friction_N = motion == SDRE_SIM_SLIDING_POS ? c->friction : -c->friction;
        const double specimen_N = c->has_specimen ? specimen_force(c->cfg, x, ydot) : 0.0;
        accel = (c->area * x[SDRE_X_PL] - c->viscous * ydot - friction_N - specimen_N) *
                c->inv_mass;
        if (c->has_specimen) {
            dx[PLANT_Z] = sdre_sim_specimen_z_rate(&c->cfg->specimen, ydot, x[PLANT_Z]);
        }
    }
    dx[SDRE_X_YDOT] = accel;
    dx[SDRE_X_Y] = ydot;
    dx[SDRE_X_PL] = c->stiffness_rate *
                    (sdre_sim_plant_load_flow(c->cfg, x[SDRE_X_VE], x[SDRE_X_PL]) -
                     c->area * ydot);
    dx[SDRE_X_VEDOT] = c->wn2 * (c->spool_target - x[SDRE_X_VE]) -
                       c->two_zeta_wn * x[SDRE_X_VEDOT];
    dx[SDRE_X_VE] = x[SDRE_X_VEDOT];
}

/* One classical RK4 step of length h in a fixed friction mode. */
static void rk4_step(const rhs_coeffs *c, sdre_sim_motion motion,
                     const double x[PLANT_N], double h, double out[PLANT_N])
{
    double k1[PLANT_N], k2[PLANT_N], k3[PLANT_N], k4[PLANT_N];
    double tmp[PLANT_N];
    size_t i;
    plant_rhs(c, motion, x, k1);
    for (i = 0; i < PLANT_N; ++i) {
        tmp[i] = x[i] + 0.5 * h * k1[i];
    }
    plant_rhs(c, motion, tmp, k2);
    for (i = 0; i < PLANT_N; ++i) {
        tmp[i] = x[i] + 0.5 * h * k2[i];
    }
    plant_rhs(c, motion, tmp, k3);
    for (i = 0; i < PLANT_N; ++i) {
        tmp[i] = x[i] + h * k3[i];
    }
    plant_rhs(c, motion, tmp, k4);
    for (i = 0; i < PLANT_N; ++i) {
        out[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    if (motion == SDRE_SIM_STUCK) {
        out[SDRE_X_YDOT] = 0.0;
    }
    /* the exact z never leaves its bound; a stiff step's overshoot must not either */
    if (out[PLANT_Z] > c->z_bound) {
        out[PLANT_Z] = c->z_bound;
    } else if (out[PLANT_Z] < -c->z_bound) {
        out[PLANT_Z] = -c->z_bound;
    }
}

/* Net force on a resting mass that could break it loose: A_p P_L - F_s, except the part that
 * pushes into an end stop it rests on (the stop takes that). */
static double unblocked_force(const sdre_sim_plant_config *cfg, const double x[PLANT_N])
{
    double z = cfg->model.piston_area_m2 * x[SDRE_X_PL] - specimen_force(cfg, x, 0.0);
    if (x[SDRE_X_Y] >= cfg->stroke_limit_m && z > 0.0) {
        z = 0.0;
    } else if (x[SDRE_X_Y] <= -cfg->stroke_limit_m && z < 0.0) {
        z = 0.0;
    }
    return z;
}

/* Switching function of a mode: crosses from >= 0 to < 0 at the mode's end. Stuck: margin of
 * static friction over the net force; sliding: velocity in the sliding direction. */
static double switching_function(const sdre_sim_plant_config *cfg, sdre_sim_motion motion,
                                 const double x[PLANT_N])
{
    if (motion == SDRE_SIM_STUCK) {
        return sdre_sim_plant_friction_level(cfg) - fabs(unblocked_force(cfg, x));
    }
    return (double)motion * x[SDRE_X_YDOT];
}

/* Locate the switch in (0, h]: returns the step length just past it (switching function < 0). */
static double locate_event(const rhs_coeffs *co, sdre_sim_motion motion,
                           const double x0[PLANT_N], double g0, double h, double g_end)
{
    double a = 0.0, ga = g0, b = h, gb = g_end;
    int side = 0;
    unsigned it;
    double trial[PLANT_N];
    for (it = 0; it < EVENT_LOCATE_MAX_ITERATIONS; ++it) {
        double c;
        double gc;
        if (b - a <= 1e-12 * h) {
            break;
        }
        c = (ga - gb != 0.0) ? b - gb * (b - a) / (gb - ga) : 0.5 * (a + b);
        if (!(c > a && c < b)) {
            c = 0.5 * (a + b);
        }
        rk4_step(co, motion, x0, c, trial);
        gc = switching_function(co->cfg, motion, trial);
        if (gc < 0.0) {
            b = c;
            gb = gc;
            if (side == -1) {
                ga *= 0.5; /* Illinois: keep the stale end from stalling convergence */
            }
            side = -1;
        } else {
            a = c;
            ga = gc;
            if (side == 1) {
                gb *= 0.5;
            }
            side = 1;
        }
    }
    return b;
}

/* Start of a stuck interval: break loose when the net force exceeds static friction. */
static void check_breakaway(sdre_sim_plant *p, double x[PLANT_N])
{
    if (p->motion == SDRE_SIM_STUCK && switching_function(&p->cfg, SDRE_SIM_STUCK, x) < 0.0) {
        p->motion = unblocked_force(&p->cfg, x) > 0.0 ? SDRE_SIM_SLIDING_POS
                                                      : SDRE_SIM_SLIDING_NEG;
        x[SDRE_X_YDOT] = 0.0;
        p->slip_events++;
    }
}

static void substep(sdre_sim_plant *p, const rhs_coeffs *co, double h)
{
    double remaining = h;
    unsigned events = 0;
    double x[PLANT_N];
    double end[PLANT_N];
    const double limit = p->cfg.stroke_limit_m;
    memcpy(x, p->x, sizeof(p->x));
    x[PLANT_Z] = p->specimen_z;
    while (remaining > 0.0) {
        double g0;
        double g_end;
        check_breakaway(p, x);
        g0 = switching_function(&p->cfg, p->motion, x);
        rk4_step(co, p->motion, x, remaining, end);
        g_end = switching_function(&p->cfg, p->motion, end);
        if (g_end < 0.0 && g0 >= 0.0) {
            if (events < SDRE_SIM_MAX_EVENTS_PER_SUBSTEP) {
                const double t_event = locate_event(co, p->motion, x, g0, remaining, g_end);
                ++events;
                rk4_step(co, p->motion, x, t_event, end);
                memcpy(x, end, sizeof(end));
                remaining -= t_event;
            } else {
                p->unlocated_events++;
                memcpy(x, end, sizeof(end));
                remaining = 0.0;
            }
            if (p->motion != SDRE_SIM_STUCK) {
                /* velocity reached zero: stick; check_breakaway decides on a reversal */
                x[SDRE_X_YDOT] = 0.0;
                p->motion = SDRE_SIM_STUCK;
                p->stick_events++;
            }
            continue;
        }
        memcpy(x, end, sizeof(end));
        remaining = 0.0;
    }
    /* Stiff inelastic end stops. */
    if (x[SDRE_X_Y] > limit || x[SDRE_X_Y] < -limit) {
        const double side = x[SDRE_X_Y] > limit ? 1.0 : -1.0;
        x[SDRE_X_Y] = side * limit;
        if (side * x[SDRE_X_YDOT] >= 0.0) {
            x[SDRE_X_YDOT] = 0.0;
            p->motion = SDRE_SIM_STUCK;
        }
        p->stop_contacts++;
    }
    memcpy(p->x, x, sizeof(p->x));
    p->specimen_z = x[PLANT_Z];
}

void sdre_sim_plant_advance(sdre_sim_plant *p, double u_V, double duration_s, unsigned substeps)
{
    unsigned i;
    double h;
    rhs_coeffs co;
    if (p == NULL || substeps == 0u || !isfinite(duration_s) || !(duration_s > 0.0)) {
        return;
    }
    if (!isfinite(u_V)) {
        u_V = 0.0;
    }
    h = duration_s / (double)substeps;
    rhs_coeffs_init(&co, &p->cfg, u_V);
    for (i = 0; i < substeps; ++i) {
        substep(p, &co, h);
    }
    p->time_s += duration_s;
}
