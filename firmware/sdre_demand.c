/* Reference stage: the setpoint generators and the demand of a tick (see sdre_demand.h). */
#include "sdre_demand.h"

#include <math.h>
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
}

uint32_t sdre_demand_from_setpoint(const sdre_controller_config *cfg, const sdre_setpoint *sp,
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
    return 0u;
}
