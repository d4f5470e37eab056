/* Reference stage: the setpoint generators and the demand of a tick (see sdre_demand.h). */
#include "sdre_demand.h"
#include "sdre_inverse_internal.h"

#include <math.h>
#include <stdbool.h>
#include <string.h>

#define SDRE_PI 3.14159265358979323846

void sdre_sine_setpoint(const sdre_sine *gen, double time_s, sdre_setpoint *sp)
{
    double w;
    if (gen == NULL || sp == NULL) {
        return;
    }
    w = 2.0 * SDRE_PI * gen->frequency_hz;
    sp->position_m = gen->offset_m + gen->amplitude_m * sin(w * time_s);
    sp->velocity_m_s = gen->amplitude_m * w * cos(w * time_s);
    sp->acceleration_m_s2 = -w * w * (sp->position_m - gen->offset_m);
    sp->jerk_m_s3 = -w * w * sp->velocity_m_s;
    sp->snap_m_s4 = -w * w * sp->acceleration_m_s2;
    sp->crackle_m_s5 = -w * w * sp->jerk_m_s3;
}

/* The estimators' lags: critically damped state-variable filters delay by 2 / w at low
 * frequency; the first-order recursion y += alpha (u - y) by (1 - alpha) / alpha ticks. */
static void estimate_lags(const sdre_controller_config *cfg, double lag_s[SDRE_DEMAND_LAGS])
{
    const double two_pi = 2.0 * SDRE_PI;
    const double alpha = sdre_estimator_pressure_alpha(cfg->pressure_filter_hz, cfg->tick_s);
    lag_s[SDRE_DEMAND_LAG_POSITION] = 2.0 / (two_pi * cfg->position_filter_hz);
    lag_s[SDRE_DEMAND_LAG_SPOOL] = 2.0 / (two_pi * cfg->spool_filter_hz);
    lag_s[SDRE_DEMAND_LAG_PRESSURE] = (1.0 - alpha) / alpha * cfg->tick_s;
}

/* How far back (ticks) the entry at an estimate's lag lies: the newest entry is the inverse at
 * the tick plus the lead. */
static double ticks_back(const sdre_controller_config *cfg, double lag_s)
{
    return (cfg->feedforward_lead_s + lag_s) / cfg->tick_s;
}

bool sdre_demand_history_fits(const sdre_controller_config *cfg)
{
    double lag_s[SDRE_DEMAND_LAGS];
    const double last = (double)SDRE_DEMAND_HISTORY - 1.0;
    estimate_lags(cfg, lag_s);
    return ticks_back(cfg, lag_s[SDRE_DEMAND_LAG_PRESSURE]) < last &&
           ticks_back(cfg, lag_s[SDRE_DEMAND_LAG_SPOOL]) < last;
}

/* dt^k / k!, k = 0..5: the Taylor series of a shift by dt. */
static void taylor_powers(double dt, double c[SDRE_FLAT_ORDER + 1])
{
    int k;
    c[0] = 1.0;
    for (k = 1; k <= SDRE_FLAT_ORDER; ++k) {
        c[k] = c[k - 1] * dt / (double)k;
    }
}

/* The cubic Hermite interpolation at the lag: between the entries `older` and `older` - 1
 * ticks back, at the fraction u from the older one, with the rates scaled by the tick. */
static void hermite_plan(const sdre_controller_config *cfg, double lag_s, uint32_t *older,
                         double w[4])
{
    const double back = ticks_back(cfg, lag_s);
    const double whole = floor(back);
    const double u = 1.0 - (back - whole);
    const double v = 1.0 - u;
    *older = (uint32_t)whole + 1u;
    w[0] = (1.0 + 2.0 * u) * v * v;            /* older value */
    w[1] = cfg->tick_s * u * v * v;            /* older rate */
    w[2] = u * u * (3.0 - 2.0 * u);            /* newer value */
    w[3] = -cfg->tick_s * u * u * v;           /* newer rate */
}

void sdre_demand_init(const sdre_controller_config *cfg, sdre_demand_memory *m)
{
    (void)memset(m, 0, sizeof *m); /* not primed: the first tick fills the history */
    /* the model and the inverse's configuration were checked with the controller's */
    (void)sdre_inverse_plan_init(&cfg->model, &cfg->inverse, &m->inverse_plan);
    estimate_lags(cfg, m->lag_s);
    taylor_powers(cfg->feedforward_lead_s, m->lead_powers);
    taylor_powers(-m->lag_s[SDRE_DEMAND_LAG_POSITION], m->position_powers);
    hermite_plan(cfg, m->lag_s[SDRE_DEMAND_LAG_PRESSURE], &m->older[0], m->weight[0]);
    hermite_plan(cfg, m->lag_s[SDRE_DEMAND_LAG_SPOOL], &m->older[1], m->weight[1]);
}

/* The setpoint's flat reference at the lead, its Taylor series (exact for the quintic its six
 * derivatives define), written out: a tick's loop passes cost more than its multiplications. */
static void reference_at_lead(const sdre_setpoint *sp, const double c[SDRE_FLAT_ORDER + 1],
                              sdre_flat_reference *out)
{
    const double d0 = sp->position_m, d1 = sp->velocity_m_s, d2 = sp->acceleration_m_s2;
    const double d3 = sp->jerk_m_s3, d4 = sp->snap_m_s4, d5 = sp->crackle_m_s5;
    out->y[0] = d0 + d1 * c[1] + d2 * c[2] + d3 * c[3] + d4 * c[4] + d5 * c[5];
    out->y[1] = d1 + d2 * c[1] + d3 * c[2] + d4 * c[3] + d5 * c[4];
    out->y[2] = d2 + d3 * c[1] + d4 * c[2] + d5 * c[3];
    out->y[3] = d3 + d4 * c[1] + d5 * c[2];
    out->y[4] = d4 + d5 * c[1];
    out->y[5] = d5;
}

/* The cubic Hermite interpolation with the weights w of an entry's value and rate v0, r0 and
 * of the next newer one's v1, r1. */
static double hermite(const double w[4], double v0, double r0, double v1, double r1)
{
    return w[0] * v0 + w[1] * r0 + w[2] * v1 + w[3] * r1;
}

/* Index of the entry `back` ticks before the newest. */
static uint32_t entry_back(const sdre_demand_memory *m, uint32_t back)
{
    return (m->newest + SDRE_DEMAND_HISTORY - back) % SDRE_DEMAND_HISTORY;
}

/* The next entry of the history: the inverse at the lead. The first after init or a refused
 * reference also fills the older entries with its values at rate 0, as if the reference had
 * stood still there: at rest under a preload (a specimen's force) that is exact, where entries
 * of 0 would ask for no load pressure for the ticks of the lags. */
static void remember(sdre_demand_memory *m, const sdre_inverse_output *inv)
{
    const uint32_t slot = (m->newest + 1u) % SDRE_DEMAND_HISTORY;
    const uint32_t count = m->primed ? 1u : SDRE_DEMAND_HISTORY;
    uint32_t i;
    m->newest = slot;
    m->primed = true;
    m->load_pressure_Pa[slot] = inv->state[SDRE_X_PL];
    m->load_pressure_rate_Pa_s[slot] = inv->load_pressure_rate[0];
    m->spool_V[slot] = inv->state[SDRE_X_VE];
    m->spool_rate_V_s[slot] = inv->state[SDRE_X_VEDOT];
    m->spool_acceleration_V_s2[slot] = inv->spool_acceleration_V_s2;
    for (i = 1u; i < count; ++i) {
        const uint32_t k = (slot + i) % SDRE_DEMAND_HISTORY;
        m->load_pressure_Pa[k] = inv->state[SDRE_X_PL];
        m->load_pressure_rate_Pa_s[k] = 0.0;
        m->spool_V[k] = inv->state[SDRE_X_VE];
        m->spool_rate_V_s[k] = 0.0;
        m->spool_acceleration_V_s2[k] = 0.0;
    }
}

/* Tracking: u_ff is the inverse half a tick ahead (the DAC holds the command a tick); each
 * entry of x_d is the reference at the time the estimate of that entry describes, the tick
 * less its filter's lag (an estimate compared with the present reference would read the
 * filter's lag as a tracking error). One evaluation of the inverse a tick: the spool's and the
 * pressure's entries come from the evaluations of the ticks before, kept in the history. The
 * specimen force (F, dF/dt of the observer, or NULL) is carried to the lead as a ramp; its
 * second and third derivatives are taken as 0: they reach u_ff only through the oil's
 * compression and the orifice's pressure drop, about 1 mV for a 300 kN/m spring at 1 m/s^2
 * (docs/tracking.md), and differentiating the estimate twice more would add its noise. */
static bool tracking_demand(const sdre_controller_config *cfg, const sdre_model_params *model,
                            sdre_demand_memory *m, const sdre_setpoint *sp, const double *force,
                            sdre_demand *d)
{
    const double *c = m->position_powers;
    sdre_flat_reference ref;
    sdre_inverse_output inv;
    double jet[4] = {0.0, 0.0, 0.0, 0.0};
    reference_at_lead(sp, m->lead_powers, &ref);
    if (force != NULL) {
        jet[0] = force[0] + force[1] * cfg->feedforward_lead_s;
        jet[1] = force[1];
    }
    /* model and cfg->inverse were checked at init; the adapted flow gains stay positive. The
     * inverse's command is finite on every status (sdre_inverse.h): its test is a guard that
     * no test reaches. */
    if (sdre_inverse_compute_trusted(model, &cfg->inverse, &m->inverse_plan, &ref, jet, &inv) ==
            SDRE_INVERSE_INVALID_INPUT ||
        !isfinite(inv.command_V)) {
        return false;
    }
    remember(m, &inv);
    d->u_ff_V = inv.command_V;
    /* y_d and ydot_d at the position filter's lag: the first two rows of reference_at_lead()'s
     * series with the lag's powers, written out because the four others would be work for
     * nothing (the whole series through reference_at_lead() raised the PowerPC 750's tracking
     * tick bound by 247 cycles, the paper tick's, which does not run it, by 90) */
    d->x_d[SDRE_X_YDOT] = sp->velocity_m_s + sp->acceleration_m_s2 * c[1] +
                          sp->jerk_m_s3 * c[2] + sp->snap_m_s4 * c[3] + sp->crackle_m_s5 * c[4];
    d->x_d[SDRE_X_Y] = sp->position_m + sp->velocity_m_s * c[1] + sp->acceleration_m_s2 * c[2] +
                       sp->jerk_m_s3 * c[3] + sp->snap_m_s4 * c[4] + sp->crackle_m_s5 * c[5];
    {
        /* P_L_d, vedot_d and ve_d between the two entries that bracket their lags */
        const uint32_t p0 = entry_back(m, m->older[0]);
        const uint32_t p1 = (p0 + 1u) % SDRE_DEMAND_HISTORY;
        const uint32_t s0 = entry_back(m, m->older[1]);
        const uint32_t s1 = (s0 + 1u) % SDRE_DEMAND_HISTORY;
        d->x_d[SDRE_X_PL] = hermite(m->weight[0], m->load_pressure_Pa[p0],
                                    m->load_pressure_rate_Pa_s[p0], m->load_pressure_Pa[p1],
                                    m->load_pressure_rate_Pa_s[p1]);
        d->x_d[SDRE_X_VEDOT] = hermite(m->weight[1], m->spool_rate_V_s[s0],
                                       m->spool_acceleration_V_s2[s0], m->spool_rate_V_s[s1],
                                       m->spool_acceleration_V_s2[s1]);
        d->x_d[SDRE_X_VE] = hermite(m->weight[1], m->spool_V[s0], m->spool_rate_V_s[s0],
                                    m->spool_V[s1], m->spool_rate_V_s[s1]);
    }
    /* A finite setpoint's series can leave the stroke (y^(5) near DBL_MAX). The other tests are
     * guards no test reaches: a derivative large enough to overflow ydot_d, or one of the
     * inverse's rates (its states, command and flow are finite on every status), puts the
     * position's series beyond the stroke first, and a refused tick starts the history afresh,
     * so no entry of it is ever interpolated. */
    return fabs(d->x_d[SDRE_X_Y]) <= cfg->stroke_limit_m && isfinite(d->x_d[SDRE_X_YDOT]) &&
           isfinite(d->x_d[SDRE_X_PL]) && isfinite(d->x_d[SDRE_X_VEDOT]) &&
           isfinite(d->x_d[SDRE_X_VE]);
}

/* The hold: y_d at rest, no feed-forward. */
static void hold_demand(double position_m, sdre_demand *d)
{
    d->x_d[SDRE_X_YDOT] = 0.0;
    d->x_d[SDRE_X_Y] = position_m;
    d->x_d[SDRE_X_PL] = 0.0;
    d->x_d[SDRE_X_VEDOT] = 0.0;
    d->x_d[SDRE_X_VE] = 0.0;
    d->u_ff_V = 0.0;
}

uint32_t sdre_demand_from_setpoint(const sdre_controller_config *cfg,
                                   const sdre_model_params *inverse_model,
                                   sdre_demand_memory *m, const sdre_setpoint *sp,
                                   const double specimen_force[2],
                                   const double x[SDRE_MODEL_N], sdre_demand *d)
{
    const bool tracking = cfg->mode == SDRE_MODE_TRACKING;
    sdre_setpoint hold;
    const sdre_setpoint *target = sp;
    hold_demand(sp != NULL ? sp->position_m : x[SDRE_X_Y], d);
    if (sp != NULL) {
        d->x_d[SDRE_X_YDOT] = sp->velocity_m_s;
    }
    if (!isfinite(d->x_d[SDRE_X_YDOT]) || !isfinite(d->x_d[SDRE_X_Y]) ||
        fabs(d->x_d[SDRE_X_Y]) > cfg->stroke_limit_m) {
        m->primed = false; /* tracking: the history starts afresh */
        return SDRE_FAULT_SETPOINT;
    }
    if (!tracking) {
        return 0u;
    }
    if (sp == NULL) {
        hold.position_m = d->x_d[SDRE_X_Y];
        hold.velocity_m_s = 0.0;
        hold.acceleration_m_s2 = 0.0;
        hold.jerk_m_s3 = 0.0;
        hold.snap_m_s4 = 0.0;
        hold.crackle_m_s5 = 0.0;
        target = &hold;
    }
    if (!(isfinite(target->acceleration_m_s2) && isfinite(target->jerk_m_s3) &&
          isfinite(target->snap_m_s4) && isfinite(target->crackle_m_s5)) ||
        !tracking_demand(cfg, inverse_model, m, target, specimen_force, d)) {
        m->primed = false;
        hold_demand(target->position_m, d);
        return SDRE_FAULT_SETPOINT;
    }
    return 0u;
}
