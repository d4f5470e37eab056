/* Supervisor: time, E-stop, stroke, plausibility, frozen-reading, residual and limit checks,
 * the faults' actions, the reference sequence and the outputs (see sdre_supervisor.h). */
#include "sdre_supervisor.h"
#include "sdre_sqrt.h"

#include <math.h>
#include <string.h>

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

double sdre_supervisor_flow_speed(const sdre_model_params *m, double ve_V, double pl_Pa)
{
    const double headroom = m->supply_pressure_Pa - fabs(pl_Pa);
    const double ve = sdre_model_ve_substitute(m, ve_V);
    if (!(headroom > 0.0)) {
        return 0.0;
    }
    return sdre_model_flow_coefficient(m, ve) * ve * sdre_sqrt(headroom) / m->piston_area_m2;
}

/* Frozen position transducer: flow through the valve that the position does not show. */
static bool position_implausible(const sdre_controller_config *cfg, const double x[SDRE_MODEL_N],
                                 uint32_t *implausible_ticks)
{
    double flow_speed;
    if (cfg->plausibility_speed_m_s <= 0.0 || cfg->plausibility_ticks == 0u) {
        return false;
    }
    flow_speed = sdre_supervisor_flow_speed(&cfg->model, x[SDRE_X_VE], x[SDRE_X_PL]);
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

/* Bits whose action the configuration does not choose: nothing measured can be trusted
 * (SAFE), or the E-stop (VALVE_OFF). */
sdre_fault_action sdre_fault_action_of(const sdre_controller_config *cfg, uint32_t fault)
{
    if (cfg == NULL) {
        return SDRE_ACTION_SAFE;
    }
    switch (fault) {
    case SDRE_FAULT_ESTOP: return SDRE_ACTION_VALVE_OFF;
    case SDRE_FAULT_STROKE_LIMIT: return cfg->stroke_limit_action;
    case SDRE_FAULT_FOLLOWING_ERROR: return cfg->following_error_action;
    case SDRE_FAULT_LOAD_PRESSURE: return cfg->load_pressure_action;
    case SDRE_FAULT_COMMAND_LIMIT: return cfg->command_limit_action;
    default: break;
    }
    return SDRE_ACTION_SAFE;
}

sdre_fault_action sdre_supervisor_action(const sdre_controller_config *cfg, uint32_t faults)
{
    sdre_fault_action worst = SDRE_ACTION_INDICATE;
    uint32_t i;
    /* up to the highest latched bit only: the fault-free tick asks four times */
    for (i = 0; i < SDRE_FAULT_COUNT && (faults >> i) != 0u; ++i) {
        const uint32_t bit = (uint32_t)1u << i;
        if ((faults & bit) != 0u) {
            const sdre_fault_action a = sdre_fault_action_of(cfg, bit);
            worst = a > worst ? a : worst;
        }
    }
    return worst;
}

const char *sdre_fault_name(uint32_t fault)
{
    static const char *const names[SDRE_FAULT_COUNT] = {
        "position_sensor", "pressure_a", "pressure_b", "spool_sensor", "hal_read", "hal_write",
        "overrun", "estop", "stroke_limit", "time", "setpoint", "command",
        "position_plausibility", "position_frozen", "pressure_a_frozen", "pressure_b_frozen",
        "spool_frozen", "position_residual", "following_error", "load_pressure",
        "command_limit"};
    uint32_t i;
    for (i = 0; i < SDRE_FAULT_COUNT; ++i) {
        if (fault == ((uint32_t)1u << i)) {
            return names[i];
        }
    }
    return "unknown";
}

uint32_t sdre_supervisor_check_frozen(const sdre_controller_config *cfg,
                                      const sdre_measurement *m, uint32_t invalid,
                                      sdre_supervisor_state *s)
{
    static const uint32_t invalid_bit[SDRE_CHANNEL_COUNT] = {
        SDRE_FAULT_POSITION_SENSOR, SDRE_FAULT_PRESSURE_A, SDRE_FAULT_PRESSURE_B,
        SDRE_FAULT_SPOOL_SENSOR};
    static const uint32_t frozen_bit[SDRE_CHANNEL_COUNT] = {
        SDRE_FAULT_POSITION_FROZEN, SDRE_FAULT_PRESSURE_A_FROZEN, SDRE_FAULT_PRESSURE_B_FROZEN,
        SDRE_FAULT_SPOOL_FROZEN};
    const double value[SDRE_CHANNEL_COUNT] = {m->position_m, m->pressure_a_Pa, m->pressure_b_Pa,
                                              m->spool_V};
    const double scale[SDRE_CHANNEL_COUNT] = {
        cfg->position.scale_SI_per_V, cfg->pressure_a.scale_SI_per_V,
        cfg->pressure_b.scale_SI_per_V, cfg->spool.scale_SI_per_V};
    uint32_t faults = 0u;
    size_t ch;
    if (cfg->frozen_ticks == 0u) {
        return 0u;
    }
    for (ch = 0; ch < SDRE_CHANNEL_COUNT; ++ch) {
        if ((invalid & (invalid_bit[ch] | SDRE_FAULT_HAL_READ | SDRE_FAULT_OVERRUN)) != 0u) {
            s->frozen_primed[ch] = false; /* the invalid reading is a fault of its own */
            s->frozen_run[ch] = 0u;
            continue;
        }
        /* A converter with noise toggles by an LSB within a few ticks; a dead channel repeats
         * its code. */
        if (!s->frozen_primed[ch] ||
            fabs(value[ch] - s->frozen_anchor_SI[ch]) >= cfg->frozen_change_V * fabs(scale[ch])) {
            s->frozen_anchor_SI[ch] = value[ch];
            s->frozen_primed[ch] = true;
            s->frozen_run[ch] = 0u;
        } else if (s->frozen_run[ch] < cfg->frozen_ticks) {
            ++s->frozen_run[ch];
        } else {
            /* the run is at its threshold already: it stays there (saturating count) */
        }
        if (s->frozen_run[ch] >= cfg->frozen_ticks) {
            faults |= frozen_bit[ch];
        }
    }
    return faults;
}

/* The model's flow speed (m/s) with flow gain @p gain and dead-band edge @p edge_V on the side
 * of @p ve_V: gain (ve - edge) sqrt(headroom) / A_p beyond the edge, 0 inside. */
static double side_flow_speed(const sdre_model_params *m, double ve_V, double gain,
                              double edge_V, double sqrt_headroom)
{
    const bool beyond = ve_V > 0.0 ? ve_V > edge_V : ve_V < edge_V;
    return beyond ? gain * (ve_V - edge_V) * sqrt_headroom / m->piston_area_m2 : 0.0;
}

/* The interval of flow speeds a plant whose flow gains and dead-band edges are within the
 * fraction @p rel of the model's can give at spool @p ve_V and load pressure @p pl_Pa. */
static void flow_speed_interval(const sdre_model_params *m, double ve_V, double pl_Pa,
                                double rel, double *lo, double *hi)
{
    const double headroom = m->supply_pressure_Pa - fabs(pl_Pa);
    const double root = headroom > 0.0 ? sdre_sqrt(headroom) : 0.0;
    const double gain = ve_V > 0.0 ? m->flow_gain_pos : m->flow_gain_neg;
    const double edge = ve_V > 0.0 ? m->deadband_pos_V : m->deadband_neg_V;
    /* least flow: gain low, band wide; most: gain high, band narrow */
    const double a = side_flow_speed(m, ve_V, gain * (1.0 - rel), edge * (1.0 + rel), root);
    const double b = side_flow_speed(m, ve_V, gain * (1.0 + rel), edge * (1.0 - rel), root);
    *lo = a < b ? a : b;
    *hi = a < b ? b : a;
}

/* The part of @p moved_m outside [lo_m - noise_m, hi_m + noise_m] (m). */
static double outside(double moved_m, double lo_m, double hi_m, double noise_m)
{
    const double lo = lo_m - noise_m, hi = hi_m + noise_m;
    return moved_m < lo ? moved_m - lo : (moved_m > hi ? moved_m - hi : 0.0);
}

uint32_t sdre_supervisor_check_residual(const sdre_controller_config *cfg,
                                        const sdre_measurement *m, sdre_supervisor_state *s)
{
    const sdre_model_params *p = &cfg->model;
    const double pl = m->pressure_a_Pa - m->pressure_b_Pa;
    const uint32_t block_ticks[2] = {cfg->residual_block_ticks, cfg->residual_drift_block_ticks};
    double lo, hi;
    size_t b;
    if (cfg->residual_abs_m <= 0.0) {
        return 0u;
    }
    flow_speed_interval(p, m->spool_V, pl, cfg->residual_rel, &lo, &hi);
    if (!s->residual_primed) {
        for (b = 0; b < 2u; ++b) {
            s->block_start_position_m[b] = m->position_m;
            s->block_lo_m[b] = 0.0;
            s->block_hi_m[b] = 0.0;
            s->block_ticks[b] = 0u;
        }
        s->residual_fault = false;
    } else {
        /* A_p ydot = Q_L - V_0 / (2 beta) dP_L/dt over the tick (trapezoid for the flow). */
        const double compressibility_m_per_Pa =
            p->chamber_volume_m3 / (2.0 * p->bulk_modulus_Pa * p->piston_area_m2);
        const double squeeze_m = compressibility_m_per_Pa * (pl - s->last_load_pressure_Pa);
        const double lo_m = 0.5 * (lo + s->last_flow_lo_m_s) * cfg->tick_s - squeeze_m;
        const double hi_m = 0.5 * (hi + s->last_flow_hi_m_s) * cfg->tick_s - squeeze_m;
        for (b = 0; b < 2u; ++b) {
            s->block_lo_m[b] += lo_m;
            s->block_hi_m[b] += hi_m;
            if (++s->block_ticks[b] < block_ticks[b]) {
                continue;
            }
            /* Over a block the reading's noise enters through its two ends only, so a fixed
             * allowance covers it; only what no plant within the mismatch allowance explains
             * counts. Short blocks see a jump; long blocks, summed, a drift. */
            {
                const double e = outside(m->position_m - s->block_start_position_m[b],
                                         s->block_lo_m[b], s->block_hi_m[b],
                                         cfg->residual_noise_m);
                if (b == 0u) {
                    s->residual_fast_m = e;
                } else {
                    s->residual_slow_m = s->residual_slow_decay * s->residual_slow_m + e;
                }
            }
            s->residual_fault = fabs(s->residual_fast_m) > cfg->residual_abs_m ||
                                fabs(s->residual_slow_m) > cfg->residual_abs_m;
            s->block_start_position_m[b] = m->position_m;
            s->block_lo_m[b] = 0.0;
            s->block_hi_m[b] = 0.0;
            s->block_ticks[b] = 0u;
        }
    }
    s->last_load_pressure_Pa = pl;
    s->last_flow_lo_m_s = lo;
    s->last_flow_hi_m_s = hi;
    s->residual_primed = true;
    return s->residual_fault ? (uint32_t)SDRE_FAULT_POSITION_RESIDUAL : 0u;
}

/* A run of consecutive ticks beyond a threshold (0 disables); true once it reaches @p ticks. */
static bool limit_run(double value, double threshold, uint32_t ticks, uint32_t *run)
{
    if (!(threshold > 0.0)) {
        *run = 0u;
        return false;
    }
    if (fabs(value) > threshold) {
        if (*run < ticks) {
            ++*run;
        }
    } else {
        *run = 0u;
    }
    return *run >= ticks;
}

uint32_t sdre_supervisor_check_readings(const sdre_controller_config *cfg,
                                        const sdre_measurement *m, uint32_t invalid,
                                        sdre_supervisor_state *s)
{
    const uint32_t unread = SDRE_FAULT_HAL_READ | SDRE_FAULT_OVERRUN;
    uint32_t faults = 0u;
    if ((invalid & (unread | SDRE_FAULT_POSITION_SENSOR)) == 0u &&
        fabs(m->position_m) > cfg->stroke_limit_m) {
        faults |= SDRE_FAULT_STROKE_LIMIT;
    }
    if ((invalid & (unread | SDRE_FAULT_PRESSURE_A | SDRE_FAULT_PRESSURE_B)) != 0u) {
        s->pressure_run = 0u;
    } else if (limit_run(m->pressure_a_Pa - m->pressure_b_Pa, cfg->load_pressure_limit_Pa,
                         cfg->load_pressure_ticks, &s->pressure_run)) {
        faults |= SDRE_FAULT_LOAD_PRESSURE;
    } else {
        /* inside the limit, or above it for fewer than cfg->load_pressure_ticks ticks */
    }
    return faults;
}

uint32_t sdre_supervisor_check_limits(const sdre_controller_config *cfg,
                                      const double x[SDRE_MODEL_N], double y_d_m,
                                      sdre_supervisor_state *s)
{
    return limit_run(x[SDRE_X_Y] - y_d_m, cfg->following_error_m, cfg->following_error_ticks,
                     &s->following_run)
               ? (uint32_t)SDRE_FAULT_FOLLOWING_ERROR
               : 0u;
}

uint32_t sdre_supervisor_check_command(const sdre_controller_config *cfg, double u_unlimited_V,
                                       sdre_supervisor_state *s)
{
    return limit_run(u_unlimited_V, cfg->command_limit_V, cfg->command_limit_ticks,
                     &s->command_run)
               ? (uint32_t)SDRE_FAULT_COMMAND_LIMIT
               : 0u;
}

/* A reference the sequence makes stays inside the soft stroke: a hold taken at a position
 * beyond it (the reason of a stroke fault) is held at the limit. */
static double inside_stroke(const sdre_controller_config *cfg, double position_m)
{
    const double limit = cfg->stroke_limit_m;
    return position_m > limit ? limit : (position_m < -limit ? -limit : position_m);
}

/* A setpoint at rest at position_m. Field by field: a memset call costs more than the six
 * stores (docs/wcet.md). */
static void at_rest(double position_m, sdre_setpoint *buf)
{
    buf->position_m = position_m;
    buf->velocity_m_s = 0.0;
    buf->acceleration_m_s2 = 0.0;
    buf->jerk_m_s3 = 0.0;
    buf->snap_m_s4 = 0.0;
    buf->crackle_m_s5 = 0.0;
}

static const sdre_setpoint *hold_at(const sdre_controller_config *cfg, double position_m,
                                    sdre_setpoint *buf)
{
    at_rest(inside_stroke(cfg, position_m), buf);
    return buf;
}

const sdre_setpoint *sdre_supervisor_reference(const sdre_controller_config *cfg,
                                               sdre_fault_action action,
                                               const double x[SDRE_MODEL_N],
                                               const sdre_setpoint *sp, sdre_supervisor_state *s,
                                               sdre_setpoint *buf)
{
    const double dt = cfg->tick_s;
    if (action >= SDRE_ACTION_SAFE) {
        return sp; /* the law does not run */
    }
    if (action == SDRE_ACTION_HOLD) {
        if (s->phase != SDRE_PHASE_HOLD) {
            s->phase = SDRE_PHASE_HOLD;
            s->hold_position_m = x[SDRE_X_Y];
        }
        return hold_at(cfg, s->hold_position_m, buf);
    }
    if (action == SDRE_ACTION_STOP) {
        double v;
        if (s->phase != SDRE_PHASE_STOP) {
            s->phase = SDRE_PHASE_STOP;
            s->stop_position_m = s->has_reference ? s->last_reference_m : x[SDRE_X_Y];
            s->stop_velocity_m_s = s->has_reference ? s->last_reference_m_s : 0.0;
        }
        v = s->stop_velocity_m_s;
        at_rest(0.0, buf);
        if (v != 0.0) {
            const double dv = cfg->stop_deceleration_m_s2 * dt;
            const double v_new = fabs(v) > dv ? v - (v > 0.0 ? dv : -dv) : 0.0;
            buf->acceleration_m_s2 = v_new != 0.0 ? (v > 0.0 ? -cfg->stop_deceleration_m_s2
                                                             : cfg->stop_deceleration_m_s2)
                                                  : 0.0;
            s->stop_position_m += 0.5 * (v + v_new) * dt;
            s->stop_velocity_m_s = v_new;
        }
        buf->position_m = inside_stroke(cfg, s->stop_position_m);
        buf->velocity_m_s = buf->position_m == s->stop_position_m ? s->stop_velocity_m_s : 0.0;
        return buf;
    }
    /* INDICATE (or nothing latched): the start-up sequence, then the setpoint. A fault reset
     * from HOLD or STOP approaches from the held reference. */
    if (s->phase == SDRE_PHASE_HOLD || s->phase == SDRE_PHASE_STOP) {
        if (s->phase == SDRE_PHASE_STOP) {
            s->hold_position_m = s->stop_position_m;
        }
        s->phase = SDRE_PHASE_STARTUP_HOLD;
        s->phase_time_s = cfg->startup_hold_s; /* already held: approach at once */
        s->hold_pending = false;
    }
    if (s->phase == SDRE_PHASE_STARTUP_HOLD) {
        if (s->hold_pending) {
            s->hold_position_m = x[SDRE_X_Y];
            s->hold_pending = false;
        }
        if (s->phase_time_s < cfg->startup_hold_s || sp == NULL) {
            s->phase_time_s += dt;
            if (sp == NULL && !(s->phase_time_s < cfg->startup_hold_s)) {
                s->phase = SDRE_PHASE_FOLLOW; /* nothing to approach: hold as the demand does */
                return sp;
            }
            return hold_at(cfg, s->hold_position_m, buf);
        }
        if (cfg->startup_speed_m_s <= 0.0) {
            s->phase = SDRE_PHASE_FOLLOW; /* no approach configured: the setpoint at once */
            return sp;
        }
        s->phase = SDRE_PHASE_APPROACH;
        s->approach_offset_m = isfinite(sp->position_m)
                                   ? inside_stroke(cfg, s->hold_position_m) - sp->position_m
                                   : 0.0;
    }
    if (s->phase == SDRE_PHASE_APPROACH) {
        const double step = cfg->startup_speed_m_s * dt;
        const double offset = s->approach_offset_m;
        if (sp == NULL || !isfinite(sp->position_m) || !isfinite(sp->velocity_m_s) ||
            fabs(sp->position_m) > cfg->stroke_limit_m) {
            s->phase = SDRE_PHASE_FOLLOW; /* the demand holds, or rejects the setpoint */
            return sp;
        }
        buf->position_m = sp->position_m + offset;
        buf->velocity_m_s = sp->velocity_m_s;
        buf->acceleration_m_s2 = sp->acceleration_m_s2;
        buf->jerk_m_s3 = sp->jerk_m_s3;
        buf->snap_m_s4 = sp->snap_m_s4;
        buf->crackle_m_s5 = sp->crackle_m_s5;
        /* the offset closes at the start-up speed; its rate enters the reference's velocity */
        if (fabs(offset) > step) {
            s->approach_offset_m = offset - (offset > 0.0 ? step : -step);
            buf->velocity_m_s -= offset > 0.0 ? cfg->startup_speed_m_s : -cfg->startup_speed_m_s;
        } else {
            s->approach_offset_m = 0.0;
            buf->velocity_m_s -= offset / dt;
            s->phase = SDRE_PHASE_FOLLOW;
        }
        if (inside_stroke(cfg, buf->position_m) != buf->position_m) {
            buf->position_m = inside_stroke(cfg, buf->position_m);
            buf->velocity_m_s = 0.0;
        }
        return buf;
    }
    return sp;
}

void sdre_supervisor_note_reference(sdre_supervisor_state *s, double position_m,
                                    double velocity_m_s)
{
    s->last_reference_m = position_m;
    s->last_reference_m_s = velocity_m_s;
    s->has_reference = true;
}

void sdre_supervisor_restart(const sdre_controller_config *cfg, sdre_supervisor_state *s)
{
    (void)memset(s, 0, sizeof *s);
    s->phase = SDRE_PHASE_STARTUP_HOLD;
    s->hold_pending = true;
    /* the forgetting of a drift block, once per configuration: no exp() in a tick */
    s->residual_slow_decay = exp(-(double)cfg->residual_drift_block_ticks * cfg->tick_s /
                                 cfg->residual_slow_tau_s);
}

sdre_tick_outcome sdre_supervisor_outputs(const sdre_controller_config *cfg,
                                          uint32_t faults_latched, const sdre_law_output *law,
                                          sdre_supervisor_state *s, sdre_hal_outputs *out)
{
    const sdre_fault_action action = sdre_supervisor_action(cfg, faults_latched);
    double u;
    if (action >= SDRE_ACTION_SAFE || law == NULL) {
        /* Safe state: spool centred (no flow); the valve stays enabled unless the action turns
         * it off. */
        out->valve_V = cfg->valve_safe_V;
        out->valve_enable = action != SDRE_ACTION_VALVE_OFF;
        if (s != NULL) {
            s->last_command_V = out->valve_V; /* the law's command ramps from here */
            s->has_command = true;
        }
        return SDRE_TICK_SAFE;
    }
    u = law->u_V;
    if (s != NULL && cfg->command_slew_V_per_s > 0.0 && s->has_command) {
        const double step = cfg->command_slew_V_per_s * cfg->tick_s;
        const double lo = s->last_command_V - step, hi = s->last_command_V + step;
        u = u < lo ? lo : (u > hi ? hi : u);
    }
    if (s != NULL) {
        s->last_command_V = u;
        s->has_command = true;
    }
    out->valve_V = u;
    out->valve_enable = true;
    return law->gain_status == SDRE_OK ? SDRE_TICK_CONTROL : SDRE_TICK_HELD_GAIN;
}
