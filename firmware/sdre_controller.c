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
    memset(cfg, 0, sizeof *cfg);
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
    cfg->deadband_compensation = 0.0; /* the paper's law */
    cfg->deadband_blend_V = 0.05;
    cfg->nominal_state[SDRE_X_VE] = 1.0; /* spool open, at rest: a stabilizable state */
    cfg->mode = SDRE_MODE_PAPER;
    sdre_inverse_config_default(&cfg->inverse);
    cfg->feedforward_lead_s = 0.5 * cfg->tick_s;
    sdre_adaptation_config_default(&cfg->adaptation);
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
        cfg->feedforward_lead_s > 10.0 * cfg->tick_s) {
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
    memset(c, 0, sizeof *c);
    c->cfg = *cfg;
    sdre_estimator_init(&c->estimator, cfg->position_filter_hz, cfg->spool_filter_hz,
                        cfg->pressure_filter_hz, cfg->tick_s);
    sdre_gain_ws_init(&c->ws);
    sdre_adaptation_init(&c->adaptation, &cfg->adaptation, &cfg->model, cfg->spool_filter_hz,
                         cfg->tick_s);
    sdre_demand_lags(cfg, c->estimate_lag_s);
    st = sdre_gain_hydraulic(&cfg->model, cfg->nominal_state, cfg->q, cfg->r, cfg->method, &c->ws,
                             c->gain);
    if (st != SDRE_OK) {
        return st;
    }
    memcpy(c->state, cfg->nominal_state, sizeof c->state);
    c->has_time = false;
    return SDRE_OK;
}

bool sdre_controller_clear_faults(sdre_controller *c)
{
    if (c == NULL) {
        return false;
    }
    c->faults_latched = 0u;
    c->implausible_ticks = 0u;
    sdre_estimator_restart(&c->estimator); /* the filters restart from the next valid reading */
    return true;
}

/* The report, filled once from the stages' results. A tick that ended safe (law NULL) reports
 * the state and gain it started from, so it still logs meaningful values. */
static void fill_report(sdre_tick_report *report, const sdre_controller *c, double time_s,
                        const sdre_measurement *meas, const double x[SDRE_MODEL_N],
                        const sdre_demand *demand, const sdre_law_output *law,
                        const sdre_hal_outputs *out, sdre_tick_outcome outcome)
{
    memset(report, 0, sizeof *report);
    report->time_s = time_s;
    report->position_m = meas->position_m;
    report->pressure_a_Pa = meas->pressure_a_Pa;
    report->pressure_b_Pa = meas->pressure_b_Pa;
    report->spool_V = meas->spool_V;
    memcpy(report->reference, demand->x_d, sizeof report->reference);
    if (law != NULL) {
        memcpy(report->state, x, sizeof report->state);
        memcpy(report->gain, law->gain, sizeof report->gain);
        report->u_unlimited_V = law->u_unlimited_V;
        report->gain_status = law->gain_status;
        report->saturated = law->saturated;
    } else {
        memcpy(report->state, c->state, sizeof report->state);
        memcpy(report->gain, c->gain, sizeof report->gain);
        report->u_unlimited_V = out->valve_V;
        report->gain_status = SDRE_NOT_STABILIZABLE;
        report->saturated = false;
    }
    report->u_V = out->valve_V;
    report->faults = c->faults_latched;
    report->outcome = outcome;
}

sdre_tick_outcome sdre_controller_step(sdre_controller *c, const sdre_hal *hal, double time_s,
                                       const sdre_setpoint *sp, sdre_tick_report *report)
{
    const sdre_controller_config *cfg;
    sdre_measurement meas;
    double x[SDRE_MODEL_N];
    sdre_demand demand;
    sdre_law_output law;
    bool law_ran = false;
    uint32_t faults;
    sdre_hal_outputs out;
    sdre_tick_outcome outcome;

    if (c == NULL || hal == NULL || hal->ops == NULL || hal->ops->read_inputs == NULL ||
        hal->ops->write_outputs == NULL) {
        return SDRE_TICK_SAFE;
    }
    cfg = &c->cfg;
    ++c->ticks;

    /* Acquisition: the tick's time and readings. */
    faults = sdre_supervisor_check_time(time_s, &c->has_time, &c->last_time_s);
    faults |= sdre_acquire(cfg, hal, &meas);
    faults |= sdre_supervisor_check_estop(&meas);

    /* Estimation: only fully valid readings reach the filters, so a fault never corrupts the
     * last good state; each new estimate is supervised. */
    if (faults == 0u && c->faults_latched == 0u) {
        sdre_estimator_update(&c->estimator, meas.position_m, meas.pressure_a_Pa,
                              meas.pressure_b_Pa, meas.spool_V);
        sdre_estimator_state(&c->estimator, x);
        faults |= sdre_supervisor_check_state(cfg, x, &c->implausible_ticks);
    } else {
        sdre_estimator_state(&c->estimator, x);
    }

    /* Reference. */
    if (cfg->mode == SDRE_MODE_TRACKING) {
        sdre_model_params adapted;
        sdre_adaptation_apply(&c->adaptation, &cfg->model, &adapted);
        faults |= sdre_demand_from_setpoint(cfg, &adapted, c->estimate_lag_s, sp, x, &demand);
    } else {
        faults |= sdre_demand_from_setpoint(cfg, &cfg->model, c->estimate_lag_s, sp, x, &demand);
    }

    /* Law, only while no fault is latched. */
    c->faults_latched |= faults;
    if (c->faults_latched == 0u) {
        c->faults_latched |= sdre_law_compute(cfg, x, &demand, c->gain, &c->ws, &law);
        law_ran = true;
        if (law.gain_status != SDRE_OK) {
            ++c->gain_holds;
            if (law.gain_status != SDRE_NOT_STABILIZABLE) {
                ++c->gain_failures;
            }
        }
    }

    /* Supervisor: the law's command, or the safe one while a fault is latched. */
    outcome = sdre_supervisor_outputs(cfg, c->faults_latched, law_ran ? &law : NULL, &out);
    if (hal->ops->write_outputs(hal->ctx, &out) != SDRE_HAL_OK) {
        c->faults_latched |= SDRE_FAULT_HAL_WRITE; /* the next tick goes safe */
    }
    if (outcome == SDRE_TICK_SAFE) {
        ++c->fault_ticks;
    } else {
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
        memcpy(c->gain, law.gain, sizeof c->gain);
    }
    if (outcome != SDRE_TICK_SAFE) {
        memcpy(c->state, x, sizeof c->state);
    }
    return outcome;
}
