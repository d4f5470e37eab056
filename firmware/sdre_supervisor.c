/* Supervisor: time, E-stop, stroke and plausibility checks, safe command (see
 * sdre_supervisor.h). */
#include "sdre_supervisor.h"

#include <math.h>

uint32_t sdre_supervisor_check_time(double time_s, bool *has_time, double *last_time_s)
{
    if (!isfinite(time_s) || (*has_time && !(time_s > *last_time_s))) {
        return SDRE_FAULT_TIME;
    }
    *last_time_s = time_s;
    *has_time = true;
    return 0u;
}

uint32_t sdre_supervisor_check_estop(const sdre_measurement *m)
{
    return m->estop_pressed ? (uint32_t)SDRE_FAULT_ESTOP : 0u;
}

/* Frozen position transducer: flow through the valve that the position does not show. */
static bool position_implausible(const sdre_controller_config *cfg, const double x[SDRE_MODEL_N],
                                 uint32_t *implausible_ticks)
{
    const sdre_model_params *m = &cfg->model;
    const double ve = sdre_model_ve_substitute(m, x[SDRE_X_VE]);
    const double headroom = m->supply_pressure_Pa - fabs(x[SDRE_X_PL]);
    double flow_speed;
    if (cfg->plausibility_speed_m_s <= 0.0 || cfg->plausibility_ticks == 0u) {
        return false;
    }
    flow_speed = sdre_model_flow_coefficient(m, ve) * ve * sqrt(headroom > 0.0 ? headroom : 0.0) /
                 m->piston_area_m2;
    if (fabs(flow_speed) > cfg->plausibility_speed_m_s &&
        fabs(x[SDRE_X_YDOT]) < cfg->plausibility_ratio * fabs(flow_speed)) {
        if (*implausible_ticks < cfg->plausibility_ticks) {
            ++*implausible_ticks;
        }
    } else {
        *implausible_ticks = 0u;
    }
    return *implausible_ticks >= cfg->plausibility_ticks;
}

uint32_t sdre_supervisor_check_state(const sdre_controller_config *cfg,
                                     const double x[SDRE_MODEL_N], uint32_t *implausible_ticks)
{
    uint32_t faults = 0u;
    if (fabs(x[SDRE_X_Y]) > cfg->stroke_limit_m) {
        faults |= SDRE_FAULT_STROKE_LIMIT;
    }
    if (position_implausible(cfg, x, implausible_ticks)) {
        faults |= SDRE_FAULT_POSITION_PLAUSIBILITY;
    }
    return faults;
}

sdre_tick_outcome sdre_supervisor_outputs(const sdre_controller_config *cfg,
                                          uint32_t faults_latched, const sdre_law_output *law,
                                          sdre_hal_outputs *out)
{
    if (faults_latched != 0u || law == NULL) {
        /* Safe state: spool centred (no flow); the valve stays enabled unless the E-stop is
         * open. */
        out->valve_V = cfg->valve_safe_V;
        out->valve_enable = (faults_latched & SDRE_FAULT_ESTOP) == 0u;
        return SDRE_TICK_SAFE;
    }
    out->valve_V = law->u_V;
    out->valve_enable = true;
    return law->gain_status == SDRE_OK ? SDRE_TICK_CONTROL : SDRE_TICK_HELD_GAIN;
}
