/* Software-in-the-loop run and its metrics. */
#include "sdre_sim_sil.h"

#include <math.h>
#include <string.h>

static const double two_pi = 6.283185307179586476925286766559;

void sdre_sim_reference_target(const sdre_sim_reference *ref, double time_s, size_t *cursor,
                               sdre_setpoint *sp)
{
    memset(sp, 0, sizeof *sp);
    if (ref->protocol != NULL) {
        sdre_flat_reference flat;
        sdre_protocol_where where;
        if (sdre_protocol_eval(ref->protocol, time_s, &flat, &where) != SDRE_OK) {
            size_t k;
            for (k = 0; k <= SDRE_FLAT_ORDER; ++k) {
                flat.y[k] = (double)NAN; /* latched by the controller as a setpoint fault */
            }
        }
        sp->position_m = flat.y[0];
        sp->velocity_m_s = flat.y[1];
        sp->acceleration_m_s2 = flat.y[2];
        sp->jerk_m_s3 = flat.y[3];
        sp->snap_m_s4 = flat.y[4];
        sp->crackle_m_s5 = flat.y[5];
        return;
    }
    if (!ref->use_trajectory) {
        /* The firmware's generator (the same on the board). */
        sdre_sine_setpoint(&ref->sine, time_s, sp);
        return;
    }
    {
        const sdre_sim_trajectory *tr = &ref->trajectory;
        size_t i = (cursor != NULL && *cursor < tr->count) ? *cursor : 0u;
        if (tr->count == 0u) {
            sp->position_m = 0.0;
            sp->velocity_m_s = 0.0;
            return;
        }
        if (!(time_s > tr->time_s[0])) {
            sp->position_m = tr->position_m[0];
            sp->velocity_m_s = 0.0;
            return;
        }
        if (time_s >= tr->time_s[tr->count - 1u]) {
            sp->position_m = tr->position_m[tr->count - 1u];
            sp->velocity_m_s = 0.0;
            return;
        }
        if (tr->time_s[i] > time_s) {
            i = 0u; /* time went back: search from the start */
        }
        while (i + 1u < tr->count && tr->time_s[i + 1u] <= time_s) {
            ++i;
        }
        if (cursor != NULL) {
            *cursor = i;
        }
        {
            const double t0 = tr->time_s[i], t1 = tr->time_s[i + 1u];
            const double y0 = tr->position_m[i], y1 = tr->position_m[i + 1u];
            const double slope = (y1 - y0) / (t1 - t0);
            sp->position_m = y0 + slope * (time_s - t0);
            sp->velocity_m_s = slope;
        }
    }
}

void sdre_sim_reference_eval(const sdre_sim_reference *ref, double time_s, size_t *cursor,
                             sdre_setpoint *sp)
{
    sdre_flat_reference flat;
    if (ref->protocol != NULL || !ref->use_trajectory || !ref->smooth_trajectory) {
        sdre_sim_reference_target(ref, time_s, cursor, sp);
        return;
    }
    if (sdre_trajectory_smoother_eval(&ref->smoother, time_s, &flat) != SDRE_OK) {
        size_t k;
        for (k = 0; k <= SDRE_FLAT_ORDER; ++k) {
            flat.y[k] = (double)NAN;
        }
    }
    sp->position_m = flat.y[0];
    sp->velocity_m_s = flat.y[1];
    sp->acceleration_m_s2 = flat.y[2];
    sp->jerk_m_s3 = flat.y[3];
    sp->snap_m_s4 = flat.y[4];
    sp->crackle_m_s5 = flat.y[5];
}

double sdre_sim_trajectory_sample_period(const sdre_sim_trajectory *tr)
{
    if (tr == NULL || tr->time_s == NULL || tr->position_m == NULL || tr->count < 2u) {
        return (double)NAN;
    }
    return (tr->time_s[tr->count - 1u] - tr->time_s[0]) / (double)(tr->count - 1u);
}

sdre_status sdre_sim_reference_smooth(sdre_sim_reference *ref, double bandwidth_hz)
{
    sdre_trajectory_table table;
    sdre_trajectory_smoother smoother;
    if (ref == NULL || !ref->use_trajectory) {
        return SDRE_INVALID_INPUT;
    }
    table.time_s = ref->trajectory.time_s;
    table.position_m = ref->trajectory.position_m;
    table.count = ref->trajectory.count;
    table.sample_period_s = sdre_sim_trajectory_sample_period(&ref->trajectory);
    /* the init checks the table (uniform, finite) and the bandwidth against its period */
    if (sdre_trajectory_smoother_init(&smoother, &table, bandwidth_hz) != SDRE_OK) {
        return SDRE_INVALID_INPUT;
    }
    ref->smoother = smoother;
    ref->smooth_trajectory = true;
    return SDRE_OK;
}

void sdre_sim_sil_config_paper(sdre_sim_sil_config *cfg)
{
    memset(cfg, 0, sizeof(*cfg));
    sdre_controller_config_default(&cfg->controller);
    sdre_sim_rig_config_default(&cfg->rig);
    cfg->rig.tick_s = cfg->controller.tick_s;
    cfg->reference.use_trajectory = false;
    cfg->reference.sine.amplitude_m = 0.04;
    cfg->reference.sine.frequency_hz = 1.0;
    cfg->reference.sine.offset_m = 0.0;
    cfg->duration_s = 5.0;
    cfg->metrics_start_s = 1.0;
}

bool sdre_sim_metrics_within_bound(const sdre_sim_metrics *m, double stroke_m)
{
    const double bound = m->peak_reference_speed_m_s * 0.045 + 0.001;
    return isfinite(m->max_abs_error_m) && m->max_abs_position_run_m <= stroke_m &&
           m->max_abs_error_m <= bound;
}

/* Running sums of a least-squares fit y ~ a sin(wt) + b cos(wt) + c: normal matrix (3x3,
 * row-major) and right-hand sides for y and y_d. */
typedef struct sine_fit {
    double n[9];
    double rhs_y[3];
    double rhs_d[3];
} sine_fit;

static void sine_fit_add(sine_fit *f, double w, double t, double y, double yd)
{
    const double phi[3] = {sin(w * t), cos(w * t), 1.0};
    size_t i, j;
    for (i = 0; i < 3; ++i) {
        for (j = 0; j < 3; ++j) {
            f->n[3 * i + j] += phi[i] * phi[j];
        }
        f->rhs_y[i] += phi[i] * y;
        f->rhs_d[i] += phi[i] * yd;
    }
}

static double det3(const double m[9])
{
    return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
           m[2] * (m[3] * m[7] - m[4] * m[6]);
}

/* Cramer's rule: the normal matrix is well conditioned over a window of whole periods. */
static bool solve3(const double n[9], const double rhs[3], double out[3])
{
    const double d = det3(n);
    size_t col, i;
    if (!(fabs(d) > 0.0)) {
        return false;
    }
    for (col = 0; col < 3; ++col) {
        double m[9];
        memcpy(m, n, sizeof(m));
        for (i = 0; i < 3; ++i) {
            m[3 * i + col] = rhs[i];
        }
        out[col] = det3(m) / d;
    }
    return true;
}

static bool state_finite(const double x[SDRE_MODEL_N])
{
    size_t i;
    for (i = 0; i < SDRE_MODEL_N; ++i) {
        if (!isfinite(x[i])) {
            return false;
        }
    }
    return true;
}

sdre_sim_sil_outcome sdre_sim_sil_run(const sdre_sim_sil_config *cfg, sdre_sim_sil *work,
                                      sdre_sim_tick_fn on_tick, void *user,
                                      sdre_sim_metrics *metrics)
{
    sdre_hal hal;
    sine_fit fit;
    sdre_tick_report report;
    size_t cursor = 0;
    size_t target_cursor = 0;
    uint32_t k, nticks;
    double y_max = -(double)INFINITY, y_min = (double)INFINITY;
    double yd_max = -(double)INFINITY, yd_min = (double)INFINITY;
    double sum_sq = 0.0;
    sdre_sim_sil_outcome outcome = SDRE_SIM_SIL_COMPLETED;
    /* what the plant is compared with: the reference, or the target of a drive table */
    const sdre_sim_reference *measured = cfg->reference.metrics_target != NULL
                                             ? cfg->reference.metrics_target
                                             : &cfg->reference;
    const double w = two_pi * measured->sine.frequency_hz;
    const double tick = cfg->rig.tick_s;
    double last_controller_time_s = 0.0;

    memset(metrics, 0, sizeof(*metrics));
    memset(&fit, 0, sizeof(fit));
    memset(&report, 0, sizeof(report));
    metrics->phase_lag_s = (double)NAN;
    metrics->amplitude_error_m = (double)NAN;
    metrics->first_fault_s = (double)NAN;
    memset(&work->campaign, 0, sizeof work->campaign);
    if (!sdre_sim_rig_init(&work->rig, &cfg->rig) || !isfinite(cfg->duration_s) ||
        !(cfg->duration_s > 0.0) || cfg->duration_s / tick > 4.0e9) {
        return SDRE_SIM_SIL_BAD_CONFIG;
    }
    work->init_status = sdre_controller_init(&work->controller, &cfg->controller);
    if (work->init_status != SDRE_OK) {
        return SDRE_SIM_SIL_BAD_CONFIG;
    }
    if (cfg->identification &&
        sdre_excitation_init(&work->excitation, &cfg->excitation) != SDRE_OK) {
        return SDRE_SIM_SIL_BAD_CONFIG;
    }
    sdre_sim_rig_hal(&work->rig, &hal);
    nticks = (uint32_t)floor(cfg->duration_s / tick + 0.5);
    if (cfg->fault_campaign) {
        sdre_sim_campaign_start(&work->campaign, cfg->fault_campaign_seed, 0.0);
    }

    for (k = 0; k < nticks; ++k) {
        const double t = work->rig.time_s;
        sdre_setpoint sp;     /* what the metrics compare with */
        sdre_setpoint demand; /* what the controller gets (sp but for a smoothed trajectory) */
        sdre_sim_tick rec;
        double true_state[SDRE_MODEL_N];
        sdre_tick_outcome out;
        double controller_time_s;
        const sdre_setpoint *excitation_sp = NULL; /* identification: the profile's setpoint */

        sdre_sim_campaign_before(&work->campaign, &work->rig, t);
        sdre_sim_reference_target(measured, t, &target_cursor, &sp);
        sdre_sim_reference_eval(&cfg->reference, t, &cursor, &demand);
        if (cfg->identification) {
            /* the profile drives the controller; once aborted the controller holds the measured
             * position (no setpoint) and the records keep the profile's last setpoint */
            double offset_V = 0.0;
            excitation_sp = sdre_excitation_reference(&work->excitation, t, &offset_V);
            (void)sdre_controller_set_command_offset(&work->controller, offset_V);
            sp = work->excitation.sp;
            demand = work->excitation.sp;
        }
        if (sdre_sim_fault_active(&work->rig.cfg.setpoint_fault, t)) {
            if (work->rig.cfg.setpoint_fault.kind == SDRE_SIM_FAULT_OFFSET) {
                demand.position_m += work->rig.cfg.setpoint_fault.value_V; /* metres */
            } else {
                demand.position_m = (double)NAN;
            }
        }
        /* a stuck clock hands the controller the previous tick's time again */
        if (k > 0u && sdre_sim_fault_active(&work->rig.cfg.clock_fault, t)) {
            controller_time_s = last_controller_time_s;
        } else {
            controller_time_s = t;
        }
        last_controller_time_s = controller_time_s;
        memcpy(true_state, work->rig.plant.x, sizeof(true_state));
        out = sdre_controller_step(&work->controller, &hal, controller_time_s,
                                   cfg->identification && excitation_sp == NULL ? NULL : &demand,
                                   &report);
        if (cfg->identification) {
            (void)sdre_excitation_check(&work->excitation, &report);
        }
        metrics->ticks = k + 1u;
        if (report.faults != 0u && isnan(metrics->first_fault_s)) {
            metrics->first_fault_s = t;
        }
        metrics->faults_seen |= report.faults;
        sdre_sim_campaign_after(&work->campaign, &work->controller, t, report.faults);

        if (on_tick != NULL) {
            rec.time_s = t;
            rec.setpoint = sp;
            rec.demand = demand;
            memcpy(rec.true_state, true_state, sizeof(true_state));
            rec.report = &report;
            rec.outcome = out;
            rec.valve_input_V = sdre_sim_rig_valve_input_V(&work->rig);
            rec.specimen_force_N = sdre_sim_plant_specimen_force(&work->rig.plant);
            rec.protocol_block = -1;
            rec.protocol_cycle = -1;
            rec.protocol_full_cycle = false;
            if (measured->protocol != NULL) {
                sdre_flat_reference flat;
                sdre_protocol_where where;
                if (sdre_protocol_eval(measured->protocol, t, &flat, &where) == SDRE_OK) {
                    rec.protocol_block = where.block;
                    rec.protocol_cycle = where.cycle;
                    rec.protocol_full_cycle = where.full_cycle;
                }
            }
            on_tick(user, &rec);
        }
        if (!isfinite(report.u_V) || !state_finite(true_state)) {
            outcome = SDRE_SIM_SIL_NONFINITE;
            break;
        }

        {
            const double y = true_state[SDRE_X_Y];
            const double err = y - sp.position_m;
            if (fabs(y) > metrics->max_abs_position_run_m) {
                metrics->max_abs_position_run_m = fabs(y);
            }
            if (fabs(report.u_V) > metrics->max_abs_u_run_V) {
                metrics->max_abs_u_run_V = fabs(report.u_V);
            }
            if (fabs(sp.velocity_m_s) > metrics->peak_reference_speed_m_s) {
                metrics->peak_reference_speed_m_s = fabs(sp.velocity_m_s);
            }
            if (t >= cfg->metrics_start_s - 1e-9 * tick) {
                metrics->window_ticks++;
                if (fabs(err) > metrics->max_abs_error_m) {
                    metrics->max_abs_error_m = fabs(err);
                }
                sum_sq += err * err;
                if (y > y_max) y_max = y;
                if (y < y_min) y_min = y;
                if (sp.position_m > yd_max) yd_max = sp.position_m;
                if (sp.position_m < yd_min) yd_min = sp.position_m;
                if (fabs(report.u_V) > metrics->max_abs_u_V) {
                    metrics->max_abs_u_V = fabs(report.u_V);
                }
                if (fabs(y) > metrics->max_abs_position_m) {
                    metrics->max_abs_position_m = fabs(y);
                }
                if (!measured->use_trajectory && measured->protocol == NULL) {
                    sine_fit_add(&fit, w, t, y, sp.position_m);
                }
            }
        }
        sdre_sim_rig_advance(&work->rig);
        if (!sdre_sim_plant_finite(&work->rig.plant)) {
            outcome = SDRE_SIM_SIL_NONFINITE;
            break;
        }
    }

    metrics->sim_seconds = (double)metrics->ticks * tick;
    metrics->gain_holds = work->controller.gain_holds;
    metrics->fault_ticks = work->controller.fault_ticks;
    metrics->saturated_ticks = work->controller.saturated_ticks;
    metrics->faults = work->controller.faults_latched;
    metrics->nonfinite_commands = work->rig.nonfinite_commands;
    if (metrics->window_ticks > 0u) {
        metrics->rms_error_m = sqrt(sum_sq / (double)metrics->window_ticks);
        metrics->p2p_error_m = (y_max - y_min) - (yd_max - yd_min);
    }
    if (!measured->use_trajectory && measured->protocol == NULL && metrics->window_ticks >= 3u &&
        w > 0.0) {
        double cy[3], cd[3];
        if (solve3(fit.n, fit.rhs_y, cy) && solve3(fit.n, fit.rhs_d, cd)) {
            /* a sin + b cos = A sin(wt + phase), phase = atan2(b, a) */
            const double amp_y = hypot(cy[0], cy[1]);
            const double amp_d = hypot(cd[0], cd[1]);
            double dphi = atan2(cd[1], cd[0]) - atan2(cy[1], cy[0]);
            while (dphi > 0.5 * two_pi) dphi -= two_pi;
            while (dphi <= -0.5 * two_pi) dphi += two_pi;
            metrics->has_sine_fit = true;
            metrics->amplitude_error_m = amp_y - amp_d;
            metrics->phase_lag_s = dphi / w;
        }
    }
    return outcome;
}
