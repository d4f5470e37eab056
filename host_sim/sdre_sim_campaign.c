/* Fault campaign for soak runs (see sdre_sim_campaign.h). */
#include "sdre_sim_campaign.h"

#include <math.h>
#include <string.h>

/* Position channel: 0.02 m/V, so 1 V of offset is 20 mm of reading. */
#define POSITION_M_PER_V 0.02

static const char *const kind_names[SDRE_SIM_CAMPAIGN_KIND_COUNT] = {
    "position_stuck", "pressure_a_stuck", "pressure_b_stuck", "spool_stuck", "position_jump",
    "position_drift", "position_nan", "pressure_b_rail", "spool_rail", "read_dropout",
    "read_overrun", "write_error", "estop", "valve_dead", "load_pressure", "stroke",
    "setpoint_nan", "clock_stuck"};

const char *sdre_sim_campaign_kind_name(sdre_sim_campaign_kind kind)
{
    return (unsigned)kind < (unsigned)SDRE_SIM_CAMPAIGN_KIND_COUNT ? kind_names[kind] : "unknown";
}

static double uniform(sdre_sim_campaign *c, double lo, double hi)
{
    return lo + (hi - lo) * sdre_sim_prng_uniform(&c->prng);
}

void sdre_sim_campaign_start(sdre_sim_campaign *c, uint64_t seed, double t0_s)
{
    memset(c, 0, sizeof *c);
    c->enabled = true;
    sdre_sim_prng_seed(&c->prng, seed);
    c->stage = 0;
    c->next_s = t0_s + uniform(c, 2.0, 10.0);
}

static void set_fault(sdre_sim_fault *f, sdre_sim_fault_kind kind, double start_s, double end_s,
                      double value)
{
    f->kind = kind;
    f->start_s = start_s;
    f->end_s = end_s;
    f->value_V = value;
}

/* Inject kind @p k at @p t into the rig; returns its duration (s) and sets the expected bits. */
static double inject(sdre_sim_campaign *c, sdre_sim_rig *rig, sdre_sim_campaign_kind k, double t)
{
    const double end = (double)INFINITY; /* removed by the campaign */
    const double y = rig->plant.x[SDRE_X_Y];
    switch (k) {
    case SDRE_SIM_CAMPAIGN_POSITION_STUCK:
        set_fault(&rig->fault[SDRE_SIM_CH_POSITION], SDRE_SIM_FAULT_STUCK, t, end, 0.0);
        c->expected = SDRE_FAULT_POSITION_FROZEN;
        return 0.5;
    case SDRE_SIM_CAMPAIGN_PRESSURE_A_STUCK:
        set_fault(&rig->fault[SDRE_SIM_CH_PRESSURE_A], SDRE_SIM_FAULT_STUCK, t, end, 0.0);
        c->expected = SDRE_FAULT_PRESSURE_A_FROZEN;
        return 0.5;
    case SDRE_SIM_CAMPAIGN_PRESSURE_B_STUCK:
        set_fault(&rig->fault[SDRE_SIM_CH_PRESSURE_B], SDRE_SIM_FAULT_STUCK, t, end, 0.0);
        c->expected = SDRE_FAULT_PRESSURE_B_FROZEN;
        return 0.5;
    case SDRE_SIM_CAMPAIGN_SPOOL_STUCK:
        set_fault(&rig->fault[SDRE_SIM_CH_SPOOL], SDRE_SIM_FAULT_STUCK, t, end, 0.0);
        c->expected = SDRE_FAULT_SPOOL_FROZEN;
        return 0.5;
    case SDRE_SIM_CAMPAIGN_POSITION_JUMP:
        set_fault(&rig->fault[SDRE_SIM_CH_POSITION], SDRE_SIM_FAULT_OFFSET, t, end,
                  (uniform(c, 0.0, 1.0) < 0.5 ? -0.005 : 0.005) / POSITION_M_PER_V);
        c->expected = SDRE_FAULT_POSITION_RESIDUAL;
        return 0.5;
    case SDRE_SIM_CAMPAIGN_POSITION_DRIFT:
        set_fault(&rig->fault[SDRE_SIM_CH_POSITION], SDRE_SIM_FAULT_DRIFT, t, end,
                  (uniform(c, 0.0, 1.0) < 0.5 ? -0.1 : 0.1) / POSITION_M_PER_V);
        c->expected = SDRE_FAULT_POSITION_RESIDUAL;
        return 1.0;
    case SDRE_SIM_CAMPAIGN_POSITION_NAN:
        set_fault(&rig->fault[SDRE_SIM_CH_POSITION], SDRE_SIM_FAULT_NAN, t, end, 0.0);
        c->expected = SDRE_FAULT_POSITION_SENSOR;
        return 0.2;
    case SDRE_SIM_CAMPAIGN_PRESSURE_B_RAIL:
        set_fault(&rig->fault[SDRE_SIM_CH_PRESSURE_B], SDRE_SIM_FAULT_FIXED, t, end, 10.0);
        c->expected = SDRE_FAULT_PRESSURE_B;
        return 0.2;
    case SDRE_SIM_CAMPAIGN_SPOOL_RAIL:
        set_fault(&rig->fault[SDRE_SIM_CH_SPOOL], SDRE_SIM_FAULT_FIXED, t, end, -10.0);
        c->expected = SDRE_FAULT_SPOOL_SENSOR;
        return 0.2;
    case SDRE_SIM_CAMPAIGN_READ_DROPOUT:
        set_fault(&rig->read_fault, SDRE_SIM_FAULT_DROPOUT, t, end, 0.0);
        c->expected = SDRE_FAULT_HAL_READ;
        return 0.05;
    case SDRE_SIM_CAMPAIGN_READ_OVERRUN:
        set_fault(&rig->read_fault, SDRE_SIM_FAULT_FIXED, t, end, 0.0);
        c->expected = SDRE_FAULT_OVERRUN;
        return 0.05;
    case SDRE_SIM_CAMPAIGN_WRITE_ERROR:
        set_fault(&rig->write_fault, SDRE_SIM_FAULT_FIXED, t, end, 0.0);
        c->expected = SDRE_FAULT_HAL_WRITE;
        return 0.05;
    case SDRE_SIM_CAMPAIGN_ESTOP:
        set_fault(&rig->cfg.estop, SDRE_SIM_FAULT_FIXED, t, end, 0.0);
        c->expected = SDRE_FAULT_ESTOP;
        return 0.5;
    case SDRE_SIM_CAMPAIGN_VALVE_DEAD:
        set_fault(&rig->valve_fault, SDRE_SIM_FAULT_FIXED, t, end, 0.0);
        c->expected = SDRE_FAULT_FOLLOWING_ERROR | SDRE_FAULT_COMMAND_LIMIT;
        return 1.5;
    case SDRE_SIM_CAMPAIGN_LOAD_PRESSURE:
        set_fault(&rig->fault[SDRE_SIM_CH_PRESSURE_A], SDRE_SIM_FAULT_DRIFT, t, end, 4.0);
        c->expected = SDRE_FAULT_LOAD_PRESSURE;
        return 1.0;
    case SDRE_SIM_CAMPAIGN_STROKE:
        /* the reading lands just inside the transducer's range, beyond the soft limit */
        set_fault(&rig->fault[SDRE_SIM_CH_POSITION], SDRE_SIM_FAULT_OFFSET, t, end,
                  (0.195 - y) / POSITION_M_PER_V);
        c->expected = SDRE_FAULT_STROKE_LIMIT;
        return 0.2;
    case SDRE_SIM_CAMPAIGN_SETPOINT_NAN:
        set_fault(&rig->cfg.setpoint_fault, SDRE_SIM_FAULT_NAN, t, end, 0.0);
        c->expected = SDRE_FAULT_SETPOINT;
        return 0.01;
    case SDRE_SIM_CAMPAIGN_CLOCK_STUCK:
    case SDRE_SIM_CAMPAIGN_KIND_COUNT:
    default:
        set_fault(&rig->cfg.clock_fault, SDRE_SIM_FAULT_FIXED, t, end, 0.0);
        c->expected = SDRE_FAULT_TIME;
        return 0.01;
    }
}

static void remove_all(sdre_sim_rig *rig)
{
    size_t ch;
    for (ch = 0; ch < SDRE_SIM_CH_COUNT; ++ch) {
        rig->fault[ch].kind = SDRE_SIM_FAULT_NONE;
    }
    rig->read_fault.kind = SDRE_SIM_FAULT_NONE;
    rig->write_fault.kind = SDRE_SIM_FAULT_NONE;
    rig->valve_fault.kind = SDRE_SIM_FAULT_NONE;
    rig->cfg.estop.kind = SDRE_SIM_FAULT_NONE;
    rig->cfg.setpoint_fault.kind = SDRE_SIM_FAULT_NONE;
    rig->cfg.clock_fault.kind = SDRE_SIM_FAULT_NONE;
}

void sdre_sim_campaign_before(sdre_sim_campaign *c, sdre_sim_rig *rig, double t_s)
{
    if (!c->enabled) {
        return;
    }
    if (c->stage == 0 && t_s >= c->next_s) {
        c->kind = (sdre_sim_campaign_kind)(sdre_sim_prng_next(&c->prng) %
                                           (uint64_t)SDRE_SIM_CAMPAIGN_KIND_COUNT);
        c->next_s = t_s + inject(c, rig, c->kind, t_s);
        c->inject_s = t_s;
        c->detected = false;
        c->stage = 1;
        ++c->injected;
        ++c->per_kind[c->kind];
    } else if (c->stage == 1 && t_s >= c->next_s) {
        remove_all(rig);
        if (!c->detected) {
            ++c->missed;
            c->missed_kinds |= 1u << (unsigned)c->kind;
        }
        c->stage = 2;
        c->tries = 0u;
        c->next_s = t_s + uniform(c, 0.2, 1.0);
    }
}

void sdre_sim_campaign_after(sdre_sim_campaign *c, sdre_controller *ctl, double t_s,
                             uint32_t faults)
{
    if (!c->enabled) {
        return;
    }
    if (c->stage == 1 && !c->detected && (faults & c->expected) == c->expected) {
        const double latency = t_s - c->inject_s;
        c->detected = true;
        ++c->detected_count;
        if (latency > c->max_latency_s[c->kind]) {
            c->max_latency_s[c->kind] = latency;
        }
    }
    if (c->stage == 0 && faults != 0u) {
        /* nothing injected: a false alarm; reset it to go on */
        ++c->false_alarms;
        c->false_alarm_faults |= faults;
        ++c->resets;
        if (!sdre_controller_reset(ctl, NULL)) {
            ++c->resets_refused;
            (void)sdre_controller_clear_faults(ctl);
        }
    }
    if (c->stage == 2 && t_s >= c->next_s) {
        ++c->resets;
        ++c->tries;
        if (sdre_controller_reset(ctl, NULL)) {
            c->stage = 0;
            c->next_s = t_s + uniform(c, 2.0, 10.0);
        } else {
            ++c->resets_refused;
            if (c->tries >= SDRE_SIM_CAMPAIGN_RESET_TRIES) {
                ++c->forced_clears;
                (void)sdre_controller_clear_faults(ctl);
                c->stage = 0;
                c->next_s = t_s + uniform(c, 2.0, 10.0);
            } else {
                c->next_s = t_s + 0.5;
            }
        }
    }
}
