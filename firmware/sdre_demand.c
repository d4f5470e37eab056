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

/* The setpoint's flat reference shifted by dt (s) in time: its Taylor series, exact for the
 * quintic the six derivatives define. */
static void shifted_reference(const sdre_setpoint *sp, double dt, sdre_flat_reference *out)
{
    static const double inverse_count[SDRE_FLAT_ORDER + 1] = {1.0, 1.0 / 2.0, 1.0 / 3.0,
                                                              1.0 / 4.0, 1.0 / 5.0, 1.0 / 6.0};
    const double d[SDRE_FLAT_ORDER + 1] = {sp->position_m, sp->velocity_m_s,
                                           sp->acceleration_m_s2, sp->jerk_m_s3, sp->snap_m_s4,
                                           sp->crackle_m_s5};
    int j;
    for (j = 0; j <= SDRE_FLAT_ORDER; ++j) {
        /* Horner in dt: sum_k d[j + k] dt^k / k! */
        double acc = 0.0;
        int k;
        for (k = SDRE_FLAT_ORDER - j; k >= 0; --k) {
            acc = d[j + k] + acc * dt * inverse_count[k];
        }
        out->y[j] = acc;
    }
}

/* The model inverse along the reference shifted by dt; false when the inverse rejects it. The
 * specimen force (F, dF/dt of the observer, or NULL) is carried to the shifted time as a ramp;
 * its second and third derivatives are taken as 0: they reach u_ff only through the oil's
 * compression and the orifice's pressure drop, about 1 mV for a 300 kN/m spring at 1 m/s^2
 * (docs/tracking.md), and differentiating the estimate twice more would add its noise. */
static bool inverse_at(const sdre_controller_config *cfg, const sdre_model_params *model,
                       const sdre_setpoint *sp, const double *force, double dt,
                       sdre_inverse_output *out)
{
    sdre_flat_reference ref;
    double jet[4] = {0.0, 0.0, 0.0, 0.0};
    shifted_reference(sp, dt, &ref);
    if (force != NULL) {
        jet[0] = force[0] + force[1] * dt;
        jet[1] = force[1];
    }
    /* model and cfg->inverse were checked at init; the adapted flow gains stay positive */
    return sdre_inverse_compute_trusted(model, &cfg->inverse, &ref, jet, out) !=
           SDRE_INVERSE_INVALID_INPUT;
}

void sdre_demand_lags(const sdre_controller_config *cfg, double lag_s[SDRE_DEMAND_LAGS])
{
    const double two_pi = 2.0 * SDRE_PI;
    /* Critically damped state-variable filters: low-frequency delay 2 / w. */
    const double alpha = 1.0 - exp(-two_pi * cfg->pressure_filter_hz * cfg->tick_s);
    lag_s[SDRE_DEMAND_LAG_POSITION] = 2.0 / (two_pi * cfg->position_filter_hz);
    lag_s[SDRE_DEMAND_LAG_SPOOL] = 2.0 / (two_pi * cfg->spool_filter_hz);
    /* First-order recursion y += alpha (u - y): delay (1 - alpha) / alpha ticks. */
    lag_s[SDRE_DEMAND_LAG_PRESSURE] = (1.0 - alpha) / alpha * cfg->tick_s;
}

/* Tracking: each entry of x_d is the reference at the time the estimate of that entry describes,
 * the tick's time less the lag of its filter (an estimate compared with the present reference
 * would read the filter's lag as a tracking error); u_ff is the inverse half a tick ahead. Two
 * inverse evaluations a tick: y and ydot are the reference's own, P_L_d is carried from the
 * spool's time to the pressure's by its derivatives (the lags differ by about a millisecond). */
static uint32_t tracking_demand(const sdre_controller_config *cfg,
                                const sdre_model_params *model,
                                const double lag_s[SDRE_DEMAND_LAGS], const sdre_setpoint *sp,
                                const double *force, sdre_demand *d)
{
    sdre_flat_reference ref;
    sdre_inverse_output inv;
    double h;
    if (!inverse_at(cfg, model, sp, force, cfg->feedforward_lead_s, &inv)) {
        return SDRE_FAULT_SETPOINT;
    }
    d->u_ff_V = inv.command_V;
    shifted_reference(sp, -lag_s[SDRE_DEMAND_LAG_POSITION], &ref);
    d->x_d[SDRE_X_YDOT] = ref.y[1];
    d->x_d[SDRE_X_Y] = ref.y[0];
    if (!inverse_at(cfg, model, sp, force, -lag_s[SDRE_DEMAND_LAG_SPOOL], &inv)) {
        return SDRE_FAULT_SETPOINT;
    }
    d->x_d[SDRE_X_VEDOT] = inv.state[SDRE_X_VEDOT];
    d->x_d[SDRE_X_VE] = inv.state[SDRE_X_VE];
    h = lag_s[SDRE_DEMAND_LAG_SPOOL] - lag_s[SDRE_DEMAND_LAG_PRESSURE];
    d->x_d[SDRE_X_PL] = inv.state[SDRE_X_PL] +
                        h * (inv.load_pressure_rate[0] + 0.5 * h * inv.load_pressure_rate[1]);
    return 0u;
}

uint32_t sdre_demand_from_setpoint(const sdre_controller_config *cfg,
                                   const sdre_model_params *inverse_model,
                                   const double lag_s[SDRE_DEMAND_LAGS], const sdre_setpoint *sp,
                                   const double x[SDRE_MODEL_N], sdre_demand *d)
{
    return sdre_demand_from_setpoint_loaded(cfg, inverse_model, lag_s, sp, NULL, x, d);
}

uint32_t sdre_demand_from_setpoint_loaded(const sdre_controller_config *cfg,
                                          const sdre_model_params *inverse_model,
                                          const double lag_s[SDRE_DEMAND_LAGS],
                                          const sdre_setpoint *sp,
                                          const double specimen_force[2],
                                          const double x[SDRE_MODEL_N], sdre_demand *d)
{
    (void)memset(d->x_d, 0, sizeof d->x_d);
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
        (void)memset(&hold, 0, sizeof hold);
        hold.position_m = d->x_d[SDRE_X_Y];
        if (sp != NULL && !(isfinite(sp->acceleration_m_s2) && isfinite(sp->jerk_m_s3) &&
                            isfinite(sp->snap_m_s4) && isfinite(sp->crackle_m_s5))) {
            return SDRE_FAULT_SETPOINT;
        }
        fault = tracking_demand(cfg, inverse_model, lag_s, sp != NULL ? sp : &hold,
                                specimen_force, d);
        if (fault != 0u || !(isfinite(d->u_ff_V))) {
            (void)memset(d->x_d, 0, sizeof d->x_d);
            d->x_d[SDRE_X_Y] = hold.position_m;
            d->u_ff_V = 0.0;
            return SDRE_FAULT_SETPOINT;
        }
    }
    return 0u;
}
