/* Reference stage: the setpoint generators and the demand of a tick (see sdre_demand.h). */
#include "sdre_demand.h"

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

/* The setpoint's flat reference shifted by dt (s) in time: its Taylor series, exact for the
 * quintic the six derivatives define. */
static void shifted_reference(const sdre_setpoint *sp, double dt, sdre_flat_reference *out)
{
    const double d[SDRE_FLAT_ORDER + 1] = {sp->position_m, sp->velocity_m_s,
                                           sp->acceleration_m_s2, sp->jerk_m_s3, sp->snap_m_s4,
                                           sp->crackle_m_s5};
    int j;
    for (j = 0; j <= SDRE_FLAT_ORDER; ++j) {
        /* Horner in dt: sum_k d[j + k] dt^k / k! */
        double acc = 0.0;
        int k;
        for (k = SDRE_FLAT_ORDER - j; k >= 0; --k) {
            acc = d[j + k] + acc * dt / (double)(k + 1);
        }
        out->y[j] = acc;
    }
}

/* The model inverse along the reference shifted by dt; false when the inverse rejects it. */
static bool inverse_at(const sdre_controller_config *cfg, const sdre_model_params *model,
                       const sdre_setpoint *sp, double dt, sdre_inverse_output *out)
{
    sdre_flat_reference ref;
    shifted_reference(sp, dt, &ref);
    return sdre_inverse_compute(model, &cfg->inverse, &ref, out) != SDRE_INVERSE_INVALID_INPUT;
}

/* Tracking: each entry of x_d is the inverse at the time the estimate of that entry describes,
 * the tick's time less the lag of its filter (an estimate compared with the present reference
 * would read the filter's lag as a tracking error); u_ff is the inverse half a tick ahead. */
static uint32_t tracking_demand(const sdre_controller_config *cfg,
                                const sdre_model_params *model, const sdre_setpoint *sp,
                                sdre_demand *d)
{
    const double two_pi = 2.0 * SDRE_PI;
    /* Critically damped state-variable filters: low-frequency delay 2 / w. */
    const double position_lag_s = 2.0 / (two_pi * cfg->position_filter_hz);
    const double spool_lag_s = 2.0 / (two_pi * cfg->spool_filter_hz);
    /* First-order recursion y += alpha (u - y): delay (1 - alpha) / alpha ticks. */
    const double alpha = 1.0 - exp(-two_pi * cfg->pressure_filter_hz * cfg->tick_s);
    const double pressure_lag_s = (1.0 - alpha) / alpha * cfg->tick_s;
    sdre_inverse_output inv;
    if (!inverse_at(cfg, model, sp, cfg->feedforward_lead_s, &inv)) {
        return SDRE_FAULT_SETPOINT;
    }
    d->u_ff_V = inv.command_V;
    if (!inverse_at(cfg, model, sp, -position_lag_s, &inv)) {
        return SDRE_FAULT_SETPOINT;
    }
    d->x_d[SDRE_X_YDOT] = inv.state[SDRE_X_YDOT];
    d->x_d[SDRE_X_Y] = inv.state[SDRE_X_Y];
    if (!inverse_at(cfg, model, sp, -pressure_lag_s, &inv)) {
        return SDRE_FAULT_SETPOINT;
    }
    d->x_d[SDRE_X_PL] = inv.state[SDRE_X_PL];
    if (!inverse_at(cfg, model, sp, -spool_lag_s, &inv)) {
        return SDRE_FAULT_SETPOINT;
    }
    d->x_d[SDRE_X_VEDOT] = inv.state[SDRE_X_VEDOT];
    d->x_d[SDRE_X_VE] = inv.state[SDRE_X_VE];
    return 0u;
}

uint32_t sdre_demand_from_setpoint(const sdre_controller_config *cfg,
                                   const sdre_model_params *inverse_model, const sdre_setpoint *sp,
                                   const double x[SDRE_MODEL_N], sdre_demand *d)
{
    memset(d->x_d, 0, sizeof d->x_d);
    d->u_ff_V = 0.0;
    if (sp != NULL) {
        d->x_d[SDRE_X_YDOT] = sp->velocity_m_s;
        d->x_d[SDRE_X_Y] = sp->position_m;
    } else {
        d->x_d[SDRE_X_Y] = x[SDRE_X_Y]; /* no reference: hold where it is */
    }
    if (!isfinite(d->x_d[SDRE_X_YDOT]) || !isfinite(d->x_d[SDRE_X_Y]) ||
        fabs(d->x_d[SDRE_X_Y]) > cfg->stroke_limit_m) {
        return SDRE_FAULT_SETPOINT;
    }
    if (cfg->mode == SDRE_MODE_TRACKING) {
        sdre_setpoint hold;
        uint32_t fault;
        memset(&hold, 0, sizeof hold);
        hold.position_m = d->x_d[SDRE_X_Y];
        if (sp != NULL && !(isfinite(sp->acceleration_m_s2) && isfinite(sp->jerk_m_s3) &&
                            isfinite(sp->snap_m_s4) && isfinite(sp->crackle_m_s5))) {
            return SDRE_FAULT_SETPOINT;
        }
        fault = tracking_demand(cfg, inverse_model, sp != NULL ? sp : &hold, d);
        if (fault != 0u || !(isfinite(d->u_ff_V))) {
            memset(d->x_d, 0, sizeof d->x_d);
            d->x_d[SDRE_X_Y] = hold.position_m;
            d->u_ff_V = 0.0;
            return SDRE_FAULT_SETPOINT;
        }
    }
    return 0u;
}
