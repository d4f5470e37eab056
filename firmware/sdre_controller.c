/* The 1 kHz SDRE position controller: configuration, init, and the tick as its pipeline of
 * stages (see sdre_controller.h and docs/design.md section 6). */
#include "sdre_controller.h"
#include "sdre_checks_internal.h"
#include "sdre_acquisition.h"
#include "sdre_demand.h"
#include "sdre_law.h"
#include "sdre_supervisor.h"

#include <math.h>
#include <string.h>

void sdre_controller_config_default(sdre_controller_config *cfg)
{
    if (cfg == NULL) {
        return;
    }
    (void)memset(cfg, 0, sizeof *cfg);
    sdre_model_params_default(&cfg->model);
    cfg->q = 1e6; /* with the 160 Hz position filter Fig. 2 is reproduced: docs/sil.md */
    cfg->r = 1.0;
    cfg->method = SDRE_METHOD_STRUCTURED;
    cfg->tick_s = 1e-3;
    /* Magnetostrictive transducer, FS 0.4 m over +/-10 V. The last 5 mV of the ADC count as rail. */
    cfg->position.scale_SI_per_V = 0.02;
    cfg->position.offset_SI = 0.0;
    cfg->position.adc_min_V = -9.995;
    cfg->position.adc_max_V = 9.995;
    cfg->position.min_SI = -0.2;
    cfg->position.max_SI = 0.2;
    /* Strain-gauge pressure transducers, 0..400 bar over 0..10 V; a little below 0 V is noise. */
    cfg->pressure_a.scale_SI_per_V = 4e6;
    cfg->pressure_a.offset_SI = 0.0;
    cfg->pressure_a.adc_min_V = -0.25;
    cfg->pressure_a.adc_max_V = 9.995;
    cfg->pressure_a.min_SI = -1e6;
    cfg->pressure_a.max_SI = 4e7;
    cfg->pressure_b = cfg->pressure_a;
    /* Spool LVDT in model units: 1 V of reading is 1 V of ve. */
    cfg->spool.scale_SI_per_V = 1.0;
    cfg->spool.offset_SI = 0.0;
    cfg->spool.adc_min_V = -9.995;
    cfg->spool.adc_max_V = 9.995;
    cfg->spool.min_SI = -10.0;
    cfg->spool.max_SI = 10.0;
    cfg->position_filter_hz = 160.0;
    cfg->spool_filter_hz = 150.0;
    cfg->pressure_filter_hz = 100.0;
    cfg->dac_min_V = -10.0;
    cfg->dac_max_V = 10.0;
    cfg->valve_safe_V = -cfg->model.spool_bias_V / cfg->model.valve_input_gain;
    cfg->stroke_limit_m = 0.19;
    /* 0.05 m/s of flow with under 10 % of it seen for 100 ms: far outside what model mismatch
     * of 30 % or a motion reversal (mechanical time constant m/sigma = 19 ms) produce. */
    cfg->plausibility_speed_m_s = 0.05;
    cfg->plausibility_ratio = 0.1;
    cfg->plausibility_ticks = 100u;
    /* Frozen readings: half an LSB of the 16-bit +/-10 V converter. With the transducers' noise
     * (sigma 6.5, 27 and 11 LSB for position, pressure, spool) a live channel's longest run
     * without such a change was 3 ticks over every SIL scenario; without noise, 38 ticks at the
     * sine's turning points (docs/faults.md). */
    cfg->frozen_change_V = 0.5 * 20.0 / 65536.0;
    cfg->frozen_ticks = 100u;
    /* Position residual (docs/faults.md): the reading's motion against the flow over 20 ms
     * blocks (a jump), and over 0.2 s blocks summed over 1 s (a drift); the mismatch allowance
     * covers a plant's
     * flow gains and dead-band edges 35 % off the model, the noise allowance the transducer's
     * +/-1.2e-4 m at both ends of a block. */
    cfg->residual_block_ticks = 20u;
    cfg->residual_drift_block_ticks = 200u;
    cfg->residual_noise_m = 3.0 * 1.41421356237309505 * 1.2e-4 / 3.0; /* datasheet 3 sigma */
    cfg->residual_slow_tau_s = 1.0;
    cfg->residual_abs_m = 0.001;
    cfg->residual_rel = 0.35;
    /* Limits (docs/faults.md): above what every nominal, mismatched and playback scenario
     * reaches. */
    cfg->following_error_m = 0.025;
    cfg->following_error_ticks = 100u;
    cfg->following_error_action = SDRE_ACTION_STOP;
    cfg->load_pressure_limit_Pa = 0.95 * cfg->model.supply_pressure_Pa;
    cfg->load_pressure_ticks = 20u;
    /* a load pressure near P_s: centre the spool (no flow holds the force; a closed loop could
     * act on a drifting pressure reading) */
    cfg->load_pressure_action = SDRE_ACTION_SAFE;
    cfg->command_limit_V = 9.99;
    cfg->command_limit_ticks = 500u;
    cfg->command_limit_action = SDRE_ACTION_INDICATE;
    cfg->stroke_limit_action = SDRE_ACTION_SAFE;
    cfg->command_slew_V_per_s = 0.0; /* the paper's law: no limit */
    cfg->stop_deceleration_m_s2 = 2.0;
    cfg->startup_hold_s = 0.02;
    cfg->startup_speed_m_s = 0.05;
    cfg->deadband_compensation = 0.0; /* the paper's law */
    cfg->deadband_blend_V = 0.05;
    cfg->nominal_state[SDRE_X_VE] = 1.0; /* spool open, at rest: a stabilizable state */
    cfg->mode = SDRE_MODE_PAPER;
    sdre_inverse_config_default(&cfg->inverse);
    cfg->feedforward_lead_s = 0.5 * cfg->tick_s;
    sdre_adaptation_config_default(&cfg->adaptation);
    /* docs/tracking.md section 7: at 12 Hz the pressure and position noise leave about 270 N
     * rms, what the loops' extremes (k_eff) allow; a stick band wider than 2 mm/s holds the
     * observer's rod still while the rig's still slides into a turn. */
    cfg->force_observer = true;
    cfg->force_observer_hz = 12.0;
    cfg->force_observer_stick_m_s = 0.002;
}


static bool action_valid(sdre_fault_action a)
{
    return a == SDRE_ACTION_INDICATE || a == SDRE_ACTION_HOLD || a == SDRE_ACTION_STOP ||
           a == SDRE_ACTION_SAFE || a == SDRE_ACTION_VALVE_OFF;
}

static sdre_status config_check(const sdre_controller_config *cfg)
{
    const double nyquist_hz = 0.5 / cfg->tick_s;
    size_t i;
    if (sdre_model_params_check(&cfg->model) != SDRE_OK || !isfinite(cfg->q) || cfg->q < 0.0 ||
        !sdre_finite_positive(cfg->r) || !sdre_finite_positive(cfg->tick_s) ||
        (cfg->method != SDRE_METHOD_STRUCTURED && cfg->method != SDRE_METHOD_GENERIC) ||
        !sdre_sensor_cal_valid(&cfg->position) || !sdre_sensor_cal_valid(&cfg->pressure_a) ||
        !sdre_sensor_cal_valid(&cfg->pressure_b) || !sdre_sensor_cal_valid(&cfg->spool) ||
        !sdre_finite_positive(cfg->position_filter_hz) || !(cfg->position_filter_hz < nyquist_hz) ||
        !sdre_finite_positive(cfg->spool_filter_hz) || !(cfg->spool_filter_hz < nyquist_hz) ||
        !sdre_finite_positive(cfg->pressure_filter_hz) || !(cfg->pressure_filter_hz < nyquist_hz) ||
        !isfinite(cfg->dac_min_V) || !isfinite(cfg->dac_max_V) ||
        !(cfg->dac_min_V < cfg->dac_max_V) || !isfinite(cfg->valve_safe_V) ||
        cfg->valve_safe_V < cfg->dac_min_V || cfg->valve_safe_V > cfg->dac_max_V ||
        !sdre_finite_positive(cfg->stroke_limit_m) || !isfinite(cfg->plausibility_speed_m_s) ||
        cfg->plausibility_speed_m_s < 0.0 || !isfinite(cfg->plausibility_ratio) ||
        cfg->plausibility_ratio < 0.0 || cfg->plausibility_ratio >= 1.0 ||
        !isfinite(cfg->deadband_compensation) || cfg->deadband_compensation < 0.0 ||
        cfg->deadband_compensation > 1.0 || !sdre_finite_positive(cfg->deadband_blend_V) ||
        (cfg->mode != SDRE_MODE_PAPER && cfg->mode != SDRE_MODE_TRACKING) ||
        sdre_inverse_config_check(&cfg->inverse) != SDRE_OK ||
        sdre_adaptation_config_check(&cfg->adaptation) != SDRE_OK ||
        !isfinite(cfg->feedforward_lead_s) || cfg->feedforward_lead_s < 0.0 ||
        cfg->feedforward_lead_s > 10.0 * cfg->tick_s ||
        (cfg->mode == SDRE_MODE_TRACKING && !sdre_demand_history_fits(cfg)) ||
        !sdre_finite_positive(cfg->force_observer_hz) ||
        !(2.0 * 3.14159265358979323846 * cfg->force_observer_hz * cfg->tick_s < 1.0) ||
        !sdre_finite_positive(cfg->force_observer_stick_m_s)) {
        return SDRE_INVALID_INPUT;
    }
    if (!isfinite(cfg->frozen_change_V) || cfg->frozen_change_V < 0.0 ||
        cfg->residual_block_ticks == 0u || cfg->residual_drift_block_ticks == 0u ||
        !isfinite(cfg->residual_noise_m) ||
        cfg->residual_noise_m < 0.0 ||
        !sdre_finite_positive(cfg->residual_slow_tau_s) || !isfinite(cfg->residual_abs_m) ||
        cfg->residual_abs_m < 0.0 || !isfinite(cfg->residual_rel) || cfg->residual_rel < 0.0 ||
        cfg->residual_rel >= 1.0 ||
        !isfinite(cfg->following_error_m) || cfg->following_error_m < 0.0 ||
        !isfinite(cfg->load_pressure_limit_Pa) || cfg->load_pressure_limit_Pa < 0.0 ||
        !isfinite(cfg->command_limit_V) || cfg->command_limit_V < 0.0 ||
        !action_valid(cfg->following_error_action) || !action_valid(cfg->load_pressure_action) ||
        !action_valid(cfg->command_limit_action) || !action_valid(cfg->stroke_limit_action) ||
        !isfinite(cfg->command_slew_V_per_s) || cfg->command_slew_V_per_s < 0.0 ||
        !sdre_finite_positive(cfg->stop_deceleration_m_s2) || !isfinite(cfg->startup_hold_s) ||
        cfg->startup_hold_s < 0.0 || !isfinite(cfg->startup_speed_m_s) ||
        cfg->startup_speed_m_s < 0.0) {
        return SDRE_INVALID_INPUT;
    }
    for (i = 0; i < SDRE_MODEL_N; ++i) {
        if (!isfinite(cfg->nominal_state[i])) {
            return SDRE_INVALID_INPUT;
        }
    }
    return SDRE_OK;
}

sdre_status sdre_controller_init(sdre_controller *c, const sdre_controller_config *cfg)
{
    sdre_status st;
    if (c == NULL || cfg == NULL) {
        return SDRE_INVALID_INPUT;
    }
    st = config_check(cfg);
    if (st != SDRE_OK) {
        return st;
    }
    (void)memset(c, 0, sizeof *c);
    c->cfg = *cfg;
    sdre_estimator_init(&c->estimator, cfg->position_filter_hz, cfg->spool_filter_hz,
                        cfg->pressure_filter_hz, cfg->tick_s);
    sdre_gain_ws_init(&c->ws);
    sdre_adaptation_init(&c->adaptation, &cfg->adaptation, &cfg->model, cfg->spool_filter_hz,
                         cfg->tick_s);
    c->inverse_model = cfg->model;
    sdre_demand_init(cfg, &c->demand);
    sdre_force_observer_init(&c->force_observer, &cfg->model, cfg->force_observer_hz,
                             cfg->force_observer_stick_m_s, cfg->tick_s);
    st = sdre_gain_hydraulic(&cfg->model, cfg->nominal_state, cfg->q, cfg->r, cfg->method, &c->ws,
                             c->gain);
    if (st != SDRE_OK) {
        return st;
    }
    (void)memcpy(c->state, cfg->nominal_state, sizeof c->state);
    c->has_time = false;
    sdre_supervisor_restart(cfg, &c->sup);
    return SDRE_OK;
}

/* The detectors and the start-up sequence start again; a frozen channel's run and the last
 * command (the slew limit's origin) carry over. */
static void restart_supervision(sdre_controller *c)
{
    /* cppcheck-suppress misra-c2012-9.3 ; a struct copy, not a partial array initializer */
    sdre_supervisor_state kept = c->sup;
    c->implausible_ticks = 0u;
    sdre_estimator_restart(&c->estimator); /* the filters restart from the next valid reading */
    sdre_force_observer_restart(&c->force_observer);
    sdre_supervisor_restart(&c->cfg, &c->sup);
    (void)memcpy(c->sup.frozen_anchor_SI, kept.frozen_anchor_SI, sizeof c->sup.frozen_anchor_SI);
    (void)memcpy(c->sup.frozen_run, kept.frozen_run, sizeof c->sup.frozen_run);
    (void)memcpy(c->sup.frozen_primed, kept.frozen_primed, sizeof c->sup.frozen_primed);
    c->sup.active = kept.active;
    c->sup.last_command_V = kept.last_command_V;
    c->sup.has_command = kept.has_command;
}

bool sdre_controller_set_command_offset(sdre_controller *c, double offset_V)
{
    if (c == NULL || !isfinite(offset_V)) {
        return false;
    }
    c->command_offset_V = offset_V;
    return true;
}

bool sdre_controller_clear_faults(sdre_controller *c)
{
    if (c == NULL) {
        return false;
    }
    c->faults_latched = 0u;
    restart_supervision(c);
    return true;
}

bool sdre_controller_reset(sdre_controller *c, uint32_t *remaining)
{
    uint32_t kept;
    if (c == NULL) {
        if (remaining != NULL) {
            *remaining = 0xFFFFFFFFu;
        }
        return false;
    }
    kept = c->faults_latched & c->sup.active;
    if (kept != c->faults_latched) {
        const sdre_fault_action before = sdre_supervisor_action(&c->cfg, c->faults_latched);
        const uint32_t cleared = c->faults_latched & ~kept;
        c->faults_latched = kept;
        if (before >= SDRE_ACTION_SAFE &&
            sdre_supervisor_action(&c->cfg, kept) < SDRE_ACTION_SAFE) {
            restart_supervision(c); /* the state was not tracked: start up again */
        }
        /* a cleared limit needs fresh evidence */
        if ((cleared & SDRE_FAULT_FOLLOWING_ERROR) != 0u) {
            c->sup.following_run = 0u;
        }
        if ((cleared & SDRE_FAULT_LOAD_PRESSURE) != 0u) {
            c->sup.pressure_run = 0u;
        }
        if ((cleared & SDRE_FAULT_COMMAND_LIMIT) != 0u) {
            c->sup.command_run = 0u;
        }
    }
    if (remaining != NULL) {
        *remaining = c->faults_latched;
    }
    return c->faults_latched == 0u;
}

/* The report, filled once from the stages' results. A tick that ended safe (law NULL) reports
 * the state and gain it started from, so it still logs meaningful values. */
/* A state-sized copy by elements: a memcpy call costs more than the 40 bytes (docs/wcet.md).
 * Written out, because compilers turn a copy loop back into a memcpy call. */
static void copy_state(double dst[SDRE_MODEL_N], const double src[SDRE_MODEL_N])
{
    dst[0] = src[0];
    dst[1] = src[1];
    dst[2] = src[2];
    dst[3] = src[3];
    dst[4] = src[4];
}

static void fill_report(sdre_tick_report *report, const sdre_controller *c, double time_s,
                        const sdre_measurement *meas, const double x[SDRE_MODEL_N],
                        const sdre_demand *demand, const sdre_law_output *law,
                        const sdre_hal_outputs *out, sdre_tick_outcome outcome)
{
    /* every field written below, no memset call first (test_controller: a report filled with
     * a pattern keeps none of it) */
    report->time_s = time_s;
    report->position_m = meas->position_m;
    report->pressure_a_Pa = meas->pressure_a_Pa;
    report->pressure_b_Pa = meas->pressure_b_Pa;
    report->spool_V = meas->spool_V;
    copy_state(report->reference, demand->x_d);
    if (law != NULL) {
        copy_state(report->state, x);
        copy_state(report->gain, law->gain);
        report->u_unlimited_V = law->u_unlimited_V;
        report->gain_status = law->gain_status;
        report->saturated = law->saturated;
    } else {
        copy_state(report->state, c->state);
        copy_state(report->gain, c->gain);
        report->u_unlimited_V = out->valve_V;
        report->gain_status = SDRE_NOT_STABILIZABLE;
        report->saturated = false;
    }
    report->u_V = out->valve_V;
    report->faults = c->faults_latched;
    report->outcome = outcome;
    report->action = sdre_supervisor_action(&c->cfg, c->faults_latched);
    report->phase = c->sup.phase;
    report->position_residual_m[0] = c->sup.residual_fast_m;
    report->position_residual_m[1] = c->sup.residual_slow_m;
    report->specimen_force_estimate_N = c->force_observer.force_N;
}

sdre_tick_outcome sdre_controller_step(sdre_controller *c, const sdre_hal *hal, double time_s,
                                       const sdre_setpoint *sp, sdre_tick_report *report)
{
    const sdre_controller_config *cfg;
    sdre_measurement meas;
    double x[SDRE_MODEL_N];
    sdre_demand demand;
    sdre_law_output law;
    sdre_setpoint sequence_sp;
    const sdre_setpoint *reference;
    bool law_ran = false;
    bool estimated = false;
    uint32_t faults;
    uint32_t active;
    sdre_hal_outputs out;
    sdre_tick_outcome outcome;

    if (c == NULL || hal == NULL || hal->ops == NULL || hal->ops->read_inputs == NULL ||
        hal->ops->write_outputs == NULL) {
        return SDRE_TICK_SAFE;
    }
    cfg = &c->cfg;
    ++c->ticks;
    /* defined on every path, also where the law does not run (by fields: no memset call) */
    law.gain[0] = 0.0;
    law.gain[1] = 0.0;
    law.gain[2] = 0.0;
    law.gain[3] = 0.0;
    law.gain[4] = 0.0;
    law.gain_status = SDRE_OK;
    law.u_unlimited_V = 0.0;
    law.u_V = 0.0;
    law.saturated = false;

    /* Acquisition: the tick's time and readings; the frozen-reading check sees every reading,
     * also while a fault is latched, so that a reset knows whether a channel lives again. */
    faults = sdre_supervisor_check_time(time_s, &c->has_time, &c->last_time_s);
    faults |= sdre_acquire(cfg, hal, &meas);
    faults |= sdre_supervisor_check_estop(&meas);
    faults |= sdre_supervisor_check_frozen(cfg, &meas, faults, &c->sup) |
              sdre_supervisor_check_readings(cfg, &meas, faults, &c->sup);

    /* Estimation: only fully valid readings reach the filters, and only while no fault that
     * stops the loop (SAFE or worse) is latched, so a fault never corrupts the last good state;
     * each new estimate is supervised. */
    if (faults == 0u && sdre_supervisor_action(cfg, c->faults_latched) < SDRE_ACTION_SAFE) {
        sdre_estimator_update(&c->estimator, meas.position_m, meas.pressure_a_Pa,
                              meas.pressure_b_Pa, meas.spool_V);
        sdre_force_observer_update(&c->force_observer, meas.position_m,
                                   meas.pressure_a_Pa - meas.pressure_b_Pa);
        sdre_estimator_state(&c->estimator, x);
        faults |= sdre_supervisor_check_state(cfg, x, &c->implausible_ticks);
        faults |= sdre_supervisor_check_residual(cfg, &meas, &c->sup);
        estimated = true;
    } else {
        sdre_estimator_state(&c->estimator, x);
        c->sup.residual_primed = false; /* no increment across a gap */
    }
    c->faults_latched |= faults;

    /* Reference: the sequence (start-up, hold, controlled stop) shapes the setpoint. */
    reference = sdre_supervisor_reference(cfg, sdre_supervisor_action(cfg, c->faults_latched), x,
                                          sp, &c->sup, &sequence_sp);
    {
        const double force[2] = {c->force_observer.force_N, c->force_observer.force_rate_N_s};
        if (cfg->mode == SDRE_MODE_TRACKING) {
            sdre_adaptation_write(&c->adaptation, &c->inverse_model);
        }
        faults |= sdre_demand_from_setpoint(cfg, &c->inverse_model, &c->demand, reference,
                                            cfg->force_observer ? force : NULL, x, &demand);
    }
    if (estimated) {
        faults |= sdre_supervisor_check_limits(cfg, x, demand.x_d[SDRE_X_Y], &c->sup);
    }
    c->faults_latched |= faults;

    demand.u_ff_V += c->command_offset_V; /* commissioning: 0 but in a command chirp */

    /* Law, while the latched faults allow a closed loop. */
    if (sdre_supervisor_action(cfg, c->faults_latched) < SDRE_ACTION_SAFE) {
        const uint32_t law_fault = sdre_law_compute(cfg, x, &demand, c->gain, &c->ws, &law);
        law_ran = true;
        faults |= law_fault;
        if (law_fault == 0u) {
            faults |= sdre_supervisor_check_command(cfg, law.u_unlimited_V, &c->sup);
        }
        c->faults_latched |= faults;
        if (reference != NULL) {
            sdre_supervisor_note_reference(&c->sup, reference->position_m,
                                           reference->velocity_m_s);
        } else {
            sdre_supervisor_note_reference(&c->sup, demand.x_d[SDRE_X_Y],
                                           demand.x_d[SDRE_X_YDOT]);
        }
        if (law.gain_status != SDRE_OK) {
            ++c->gain_holds;
            if (law.gain_status != SDRE_NOT_STABILIZABLE) {
                ++c->gain_failures;
            }
        }
    }

    /* Supervisor: the law's command, or the safe one while such a fault is latched. */
    outcome = sdre_supervisor_outputs(cfg, c->faults_latched, law_ran ? &law : NULL, &c->sup,
                                      &out);
    if (hal->ops->write_outputs(hal->ctx, &out) != SDRE_HAL_OK) {
        c->faults_latched |= SDRE_FAULT_HAL_WRITE; /* the next tick goes safe */
        faults |= SDRE_FAULT_HAL_WRITE;
    }
    /* What a reset may clear: causes seen this tick. The state's detectors count only when the
     * state was estimated; a non-finite command is a one-tick event. */
    active = faults & ~(uint32_t)SDRE_FAULT_COMMAND;
    c->sup.active = active;
    if (outcome == SDRE_TICK_SAFE) {
        ++c->fault_ticks;
    } else {
        /* Saturated is what went out: the slew limit may hold a command off the DAC limit the
         * law reached (or the law's limited command may be slewed to a limit from below). */
        law.saturated = out.valve_V <= cfg->dac_min_V || out.valve_V >= cfg->dac_max_V;
        if (law.saturated) {
            ++c->saturated_ticks;
        }
        if (cfg->mode == SDRE_MODE_TRACKING) {
            sdre_adaptation_update(&c->adaptation, &cfg->adaptation, &cfg->model, x, out.valve_V,
                                   law.saturated, cfg->tick_s);
        }
    }

    if (report != NULL) {
        fill_report(report, c, time_s, &meas, x, &demand,
                    outcome == SDRE_TICK_SAFE ? NULL : &law, &out, outcome);
    }

    /* Commit: a valid gain is kept as the held one (also when its command was not finite);
     * the state is the last good one once a command went out. */
    if (law_ran && law.gain_status == SDRE_OK) {
        copy_state(c->gain, law.gain);
    }
    if (outcome != SDRE_TICK_SAFE) {
        copy_state(c->state, x);
    }
    return outcome;
}
