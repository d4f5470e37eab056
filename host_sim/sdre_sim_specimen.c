/* Isolator specimens: spring-damper, lead-rubber bearing (Bouc-Wen), friction pendulum. */
#include "sdre_sim_specimen.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void sdre_sim_specimen_default(sdre_sim_specimen *s)
{
    memset(s, 0, sizeof(*s));
    s->kind = SDRE_SIM_SPECIMEN_NONE;
    s->stiffness_N_m = 1e5;
    s->damping_Ns_m = 1e4;
    /* the published bearing, forces x 12/207, displacements kept (header) */
    s->yield_force_N = 12e3;
    s->post_yield_ratio = 0.038;
    s->yield_displacement_m = 0.007;
    s->bw_a = 1.0;
    s->bw_beta = 0.5;
    s->bw_gamma = 0.5;
    s->bw_eta = 1.0;
    s->weight_N = 120e3;
    s->radius_m = 2.0;
    s->friction_slow = 0.05;
    s->friction_fast = 0.10;
    s->friction_rate_s_m = 50.0;
    s->slide_displacement_m = 0.001;
}

static const char *const kind_names[] = {"none", "linear", "lrb", "fps"};
#define KIND_COUNT (sizeof(kind_names) / sizeof(kind_names[0]))

const char *sdre_sim_specimen_kind_name(sdre_sim_specimen_kind kind)
{
    return (unsigned)kind < KIND_COUNT ? kind_names[kind] : "?";
}

bool sdre_sim_specimen_kind_parse(const char *name, sdre_sim_specimen_kind *kind)
{
    size_t i;
    for (i = 0; i < KIND_COUNT; ++i) {
        if (strcmp(name, kind_names[i]) == 0) {
            *kind = (sdre_sim_specimen_kind)i;
            return true;
        }
    }
    return false;
}

/* One parameter: its field, its kind and its range (lo < v, or lo <= v when lo_closed). */
typedef struct param_row {
    const char *name;
    sdre_sim_specimen_kind kind;
    size_t offset;
    double lo;
    bool lo_closed;
    double hi;
} param_row;

#define ROW(name, kind, field, lo, closed, hi) \
    {name, kind, offsetof(sdre_sim_specimen, field), lo, closed, hi}

/* k0 has no field of its own: it sets u_y (see set_param). */
#define K0_OFFSET ((size_t)-1)

static const param_row params[] = {
    ROW("k", SDRE_SIM_SPECIMEN_LINEAR, stiffness_N_m, 0.0, true, 1e12),
    ROW("c", SDRE_SIM_SPECIMEN_LINEAR, damping_Ns_m, 0.0, true, 1e12),
    ROW("F_y", SDRE_SIM_SPECIMEN_LRB, yield_force_N, 0.0, false, 1e12),
    ROW("alpha", SDRE_SIM_SPECIMEN_LRB, post_yield_ratio, 0.0, true, 1.0),
    ROW("u_y", SDRE_SIM_SPECIMEN_LRB, yield_displacement_m, 0.0, false, 1.0),
    {"k0", SDRE_SIM_SPECIMEN_LRB, K0_OFFSET, 0.0, false, 1e15},
    ROW("A", SDRE_SIM_SPECIMEN_LRB, bw_a, 0.0, false, 1e3),
    ROW("beta", SDRE_SIM_SPECIMEN_LRB, bw_beta, -1e3, true, 1e3),
    ROW("gamma", SDRE_SIM_SPECIMEN_LRB, bw_gamma, -1e3, true, 1e3),
    ROW("eta", SDRE_SIM_SPECIMEN_LRB, bw_eta, 0.5, true, 100.0),
    ROW("W", SDRE_SIM_SPECIMEN_FPS, weight_N, 0.0, false, 1e12),
    ROW("R", SDRE_SIM_SPECIMEN_FPS, radius_m, 0.0, false, 1e6),
    ROW("mu_slow", SDRE_SIM_SPECIMEN_FPS, friction_slow, 0.0, true, 1.0),
    ROW("mu_fast", SDRE_SIM_SPECIMEN_FPS, friction_fast, 0.0, true, 1.0),
    ROW("a", SDRE_SIM_SPECIMEN_FPS, friction_rate_s_m, 0.0, true, 1e6),
    ROW("u_slide", SDRE_SIM_SPECIMEN_FPS, slide_displacement_m, 0.0, false, 1.0),
};
#define PARAM_COUNT (sizeof(params) / sizeof(params[0]))

size_t sdre_sim_specimen_param_count(void)
{
    return PARAM_COUNT;
}

const char *sdre_sim_specimen_param_name(size_t index)
{
    return index < PARAM_COUNT ? params[index].name : NULL;
}

sdre_sim_specimen_kind sdre_sim_specimen_param_kind(size_t index)
{
    return index < PARAM_COUNT ? params[index].kind : SDRE_SIM_SPECIMEN_NONE;
}

static bool in_range(const param_row *r, double v)
{
    return isfinite(v) && (r->lo_closed ? v >= r->lo : v > r->lo) && v <= r->hi;
}

/* Fields by their offset, through memcpy (no pointer casts between types). */
static double field_get(const sdre_sim_specimen *s, size_t offset)
{
    double v;
    memcpy(&v, (const char *)s + offset, sizeof v);
    return v;
}

sdre_sim_specimen_param_status sdre_sim_specimen_set_param(sdre_sim_specimen *s,
                                                           const char *name_eq_value)
{
    const char *eq = strchr(name_eq_value, '=');
    const param_row *row = NULL;
    size_t i, len;
    char *end = NULL;
    double v;
    if (eq == NULL) {
        return SDRE_SIM_SPECIMEN_PARAM_UNKNOWN_NAME;
    }
    len = (size_t)(eq - name_eq_value);
    for (i = 0; i < PARAM_COUNT; ++i) {
        if (strlen(params[i].name) == len && strncmp(params[i].name, name_eq_value, len) == 0) {
            row = &params[i];
        }
    }
    if (row == NULL) {
        return SDRE_SIM_SPECIMEN_PARAM_UNKNOWN_NAME;
    }
    if (row->kind != s->kind) {
        return SDRE_SIM_SPECIMEN_PARAM_WRONG_KIND;
    }
    errno = 0;
    v = strtod(eq + 1, &end);
    if (eq[1] == '\0' || errno != 0 || *end != '\0' || !in_range(row, v)) {
        return SDRE_SIM_SPECIMEN_PARAM_BAD_VALUE;
    }
    if (row->offset == K0_OFFSET) {
        const double uy = s->yield_force_N / v;
        if (!(uy > 0.0) || !(uy <= 1.0)) {
            return SDRE_SIM_SPECIMEN_PARAM_BAD_VALUE;
        }
        s->yield_displacement_m = uy;
        return SDRE_SIM_SPECIMEN_PARAM_SET;
    }
    memcpy((char *)s + row->offset, &v, sizeof v);
    return SDRE_SIM_SPECIMEN_PARAM_SET;
}

bool sdre_sim_specimen_check(const sdre_sim_specimen *s)
{
    size_t i;
    if ((unsigned)s->kind >= KIND_COUNT) {
        return false;
    }
    for (i = 0; i < PARAM_COUNT; ++i) {
        const param_row *r = &params[i];
        if (r->kind == s->kind && r->offset != K0_OFFSET &&
            !in_range(r, field_get(s, r->offset))) {
            return false;
        }
    }
    if (s->kind == SDRE_SIM_SPECIMEN_LRB) {
        return s->bw_beta + s->bw_gamma > 0.0 && s->bw_beta >= s->bw_gamma;
    }
    if (s->kind == SDRE_SIM_SPECIMEN_FPS) {
        return s->friction_slow <= s->friction_fast;
    }
    return true;
}

static double sign_of(double v)
{
    return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
}

double sdre_sim_specimen_force(const sdre_sim_specimen *s, double y_m, double ydot_m_s,
                               double z)
{
    switch (s->kind) {
    case SDRE_SIM_SPECIMEN_LINEAR:
        return s->stiffness_N_m * y_m + s->damping_Ns_m * ydot_m_s;
    case SDRE_SIM_SPECIMEN_LRB: {
        const double k0 = s->yield_force_N / s->yield_displacement_m;
        return s->post_yield_ratio * k0 * y_m + (1.0 - s->post_yield_ratio) * s->yield_force_N * z;
    }
    case SDRE_SIM_SPECIMEN_FPS: {
        /* mu of the sliding speed ydot - u_slide zdot: ydot z^2 while loading, 0 on the
         * pre-sliding (unloading) line, where mu(|ydot|) would damp negatively */
        const double sliding_m_s = z * ydot_m_s > 0.0 ? ydot_m_s * z * z : 0.0;
        const double mu = s->friction_fast - (s->friction_fast - s->friction_slow) *
                                                 exp(-s->friction_rate_s_m * fabs(sliding_m_s));
        return s->weight_N / s->radius_m * y_m + mu * s->weight_N * z;
    }
    case SDRE_SIM_SPECIMEN_NONE:
    default:
        return 0.0;
    }
}

double sdre_sim_specimen_z_rate(const sdre_sim_specimen *s, double ydot_m_s, double z)
{
    switch (s->kind) {
    case SDRE_SIM_SPECIMEN_LRB: {
        const double az = fabs(z);
        /* pow(0, eta) is 0 for eta > 0; skip it there (and the call for the common eta = 1) */
        const double zeta = az == 0.0 ? 0.0 : (s->bw_eta == 1.0 ? az : pow(az, s->bw_eta));
        return ydot_m_s / s->yield_displacement_m *
               (s->bw_a - zeta * (s->bw_gamma + s->bw_beta * sign_of(z * ydot_m_s)));
    }
    case SDRE_SIM_SPECIMEN_FPS: {
        /* A = 1, beta = gamma = 1/2, eta = 2: the loading branch 1 - z^2, unloading slope 1 */
        const double loading = z * ydot_m_s > 0.0 ? z * z : 0.0;
        return ydot_m_s / s->slide_displacement_m * (1.0 - loading);
    }
    case SDRE_SIM_SPECIMEN_LINEAR:
    case SDRE_SIM_SPECIMEN_NONE:
    default:
        return 0.0;
    }
}

double sdre_sim_specimen_z_bound(const sdre_sim_specimen *s)
{
    if (s->kind == SDRE_SIM_SPECIMEN_LRB) {
        return pow(s->bw_a / (s->bw_beta + s->bw_gamma), 1.0 / s->bw_eta);
    }
    return s->kind == SDRE_SIM_SPECIMEN_FPS ? 1.0 : 0.0;
}
