/* sdre-sil's outputs: per-tick CSV log, metrics (JSON and list), stdout table. */
#if !defined(_WIN32)
#define _POSIX_C_SOURCE 200809L
#endif

#include "sdre_sil_output.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <string.h>
#if defined(_WIN32)
#include <windows.h>
#else
#include <time.h>
#endif

#include "sdre.h"

double sdre_sil_now_s(void)
{
#if defined(_WIN32)
    LARGE_INTEGER count, frequency;
    QueryPerformanceCounter(&count);
    QueryPerformanceFrequency(&frequency);
    return (double)count.QuadPart / (double)frequency.QuadPart;
#else
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
#endif
}

void sdre_sil_log_header(FILE *f)
{
    fputs("time_s,y_ref_m,ydot_ref_m_s,"
          "y_meas_m,pa_meas_Pa,pb_meas_Pa,ve_meas_V,"
          "ydot_est_m_s,y_est_m,pl_est_Pa,vedot_est_V_s,ve_est_V,"
          "ydot_true_m_s,y_true_m,pl_true_Pa,vedot_true_V_s,ve_true_V,"
          "u_unlimited_V,u_V,valve_in_V,"
          "k_ydot,k_y,k_pl,k_vedot,k_ve,gain_status,outcome,faults,"
          "specimen_force_N,specimen_force_estimate_N,"
          "protocol_block,protocol_cycle,protocol_full_cycle\n",
          f);
}

/* The log is written every tick; printf's %g costs more than the simulation itself, so numbers
 * are formatted here: 9 significant digits, the shortest of plain or e-notation like %.9g
 * (within one unit of the ninth digit), which every CSV reader parses. */
static char *put_uint(char *p, unsigned long long v)
{
    char digits[24];
    int n = 0;
    do {
        digits[n++] = (char)('0' + (int)(v % 10u));
        v /= 10u;
    } while (v != 0u && n < 24);
    while (n > 0) {
        *p++ = digits[--n];
    }
    return p;
}

static const double pow10_table[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                       1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                       1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

static char *put_double(char *p, double v)
{
    int e, k, i, last;
    double scaled;
    uint32_t d;
    char digits[9];
    if (isnan(v)) {
        memcpy(p, "nan", 3);
        return p + 3;
    }
    if (v < 0.0) {
        *p++ = '-';
        v = -v;
    }
    if (isinf(v)) {
        memcpy(p, "inf", 3);
        return p + 3;
    }
    if (v == 0.0) {
        *p++ = '0';
        return p;
    }
    e = (int)floor(log10(v));
    k = 8 - e;
    if (k > 22 || k < -22) {
        return p + sprintf(p, "%.9g", v);
    }
    scaled = k >= 0 ? v * pow10_table[k] : v / pow10_table[-k];
    d = (uint32_t)(scaled + 0.5);
    if (d >= 1000000000u) { /* log10 rounded up, or the rounding carried */
        d = (d + 5u) / 10u;
        ++e;
    } else if (d < 100000000u) {
        --e;
        k = 8 - e;
        if (k > 22) {
            return p + sprintf(p, "%.9g", v);
        }
        d = (uint32_t)(v * pow10_table[k] + 0.5);
    }
    for (i = 8; i >= 0; --i) {
        digits[i] = (char)('0' + (int)(d % 10u));
        d /= 10u;
    }
    for (last = 8; last > 0 && digits[last] == '0'; --last) {
    }
    if (e >= -5 && e < 9) {
        if (e >= 0) {
            for (i = 0; i <= e; ++i) {
                *p++ = digits[i];
            }
            if (last > e) {
                *p++ = '.';
                for (i = e + 1; i <= last; ++i) {
                    *p++ = digits[i];
                }
            }
        } else {
            *p++ = '0';
            *p++ = '.';
            for (i = 0; i < -e - 1; ++i) {
                *p++ = '0';
            }
            for (i = 0; i <= last; ++i) {
                *p++ = digits[i];
            }
        }
        return p;
    }
    *p++ = digits[0];
    if (last > 0) {
        *p++ = '.';
        for (i = 1; i <= last; ++i) {
            *p++ = digits[i];
        }
    }
    *p++ = 'e';
    if (e < 0) {
        *p++ = '-';
        e = -e;
    } else {
        *p++ = '+';
    }
    if (e < 10) {
        *p++ = '0';
    }
    return put_uint(p, (unsigned long long)e);
}

void sdre_sil_log_tick(void *user, const sdre_sim_tick *tk)
{
    sdre_sil_log *sink = (sdre_sil_log *)user;
    const double t_enter = sdre_sil_now_s();
    const sdre_tick_report *r = tk->report;
    const char *outcome = tk->outcome == SDRE_TICK_CONTROL     ? "control"
                          : tk->outcome == SDRE_TICK_HELD_GAIN ? "held_gain"
                                                               : "safe";
    const double values[24] = {tk->setpoint.position_m, tk->setpoint.velocity_m_s,
                               r->position_m, r->pressure_a_Pa, r->pressure_b_Pa, r->spool_V,
                               r->state[0], r->state[1], r->state[2], r->state[3], r->state[4],
                               tk->true_state[0], tk->true_state[1], tk->true_state[2],
                               tk->true_state[3], tk->true_state[4],
                               r->u_unlimited_V, r->u_V, tk->valve_input_V,
                               r->gain[0], r->gain[1], r->gain[2], r->gain[3], r->gain[4]};
    char line[1024];
    char *p = line;
    const char *status = sdre_status_name(r->gain_status);
    size_t i;
    unsigned long long us = (unsigned long long)floor(tk->time_s * 1e6 + 0.5);
    char frac[7];
    /* time in microseconds as s.uuuuuu */
    p = put_uint(p, us / 1000000u);
    *p++ = '.';
    for (i = 6; i > 0; --i) {
        frac[i - 1u] = (char)('0' + (int)(us % 10u));
        us /= 10u;
    }
    memcpy(p, frac, 6);
    p += 6;
    for (i = 0; i < 24u; ++i) {
        *p++ = ',';
        p = put_double(p, values[i]);
    }
    *p++ = ',';
    memcpy(p, status, strlen(status));
    p += strlen(status);
    *p++ = ',';
    memcpy(p, outcome, strlen(outcome));
    p += strlen(outcome);
    *p++ = ',';
    p = put_uint(p, (unsigned long long)r->faults);
    *p++ = ',';
    p = put_double(p, tk->specimen_force_N);
    *p++ = ',';
    p = put_double(p, r->specimen_force_estimate_N);
    /* block and cycle: -1 outside; full cycle 0 or 1 */
    {
        const int32_t where[2] = {tk->protocol_block, tk->protocol_cycle};
        for (i = 0; i < 2u; ++i) {
            *p++ = ',';
            if (where[i] < 0) {
                *p++ = '-';
            }
            p = put_uint(p, (unsigned long long)(where[i] < 0 ? -(long long)where[i]
                                                              : (long long)where[i]));
        }
        *p++ = ',';
        *p++ = tk->protocol_full_cycle ? '1' : '0';
    }
    *p++ = '\n';
    if (fwrite(line, 1, (size_t)(p - line), sink->f) != (size_t)(p - line)) {
        sink->write_error = true;
    }
    sink->seconds += sdre_sil_now_s() - t_enter;
}


static sdre_sil_metric number(const char *key, double v)
{
    sdre_sil_metric m;
    memset(&m, 0, sizeof(m));
    m.key = key;
    m.kind = SDRE_SIL_VALUE_NUMBER;
    m.number = v;
    return m;
}

static sdre_sil_metric count(const char *key, unsigned long long v)
{
    sdre_sil_metric m = number(key, 0.0);
    m.kind = SDRE_SIL_VALUE_COUNT;
    m.count = v;
    return m;
}

static sdre_sil_metric flag(const char *key, bool v)
{
    sdre_sil_metric m = number(key, 0.0);
    m.kind = SDRE_SIL_VALUE_BOOL;
    m.flag = v;
    return m;
}

static sdre_sil_metric text(const char *key, const char *v)
{
    sdre_sil_metric m = number(key, 0.0);
    m.kind = SDRE_SIL_VALUE_TEXT;
    m.text = v;
    return m;
}

/* The --controller word of @p mode. */
static const char *controller_name(sdre_control_mode mode)
{
    return mode == SDRE_MODE_TRACKING ? "tracking" : "paper";
}

void sdre_sil_metrics_list(const sdre_sil_result *r, sdre_sil_metric list[SDRE_SIL_METRIC_COUNT])
{
    const sdre_sim_sil_config *cfg = &r->config;
    const sdre_sim_metrics *m = &r->metrics;
    const bool sine = !cfg->reference.use_trajectory;
    size_t n = 0;
    list[n++] = text("scenario", cfg->identification ? "identification"
                                 : sine                ? "paper-sine"
                                                       : "trajectory");
    list[n++] = text("controller", controller_name(cfg->controller.mode));
    list[n++] = number("amplitude_m", sine ? cfg->reference.sine.amplitude_m : (double)NAN);
    list[n++] = number("frequency_hz", sine ? cfg->reference.sine.frequency_hz : (double)NAN);
    list[n++] = number("q", cfg->controller.q);
    list[n++] = number("r", cfg->controller.r);
    list[n++] = number("position_filter_hz", cfg->controller.position_filter_hz);
    list[n++] = number("deadband_compensation", cfg->controller.deadband_compensation);
    list[n++] = flag("noise", cfg->rig.noise);
    list[n++] = count("seed", (unsigned long long)cfg->rig.seed);
    list[n++] = count("substeps", cfg->rig.substeps);
    list[n++] = text("plant_flow",
                     cfg->rig.plant.flow_law == SDRE_SIM_FLOW_SYMMETRIC ? "symmetric" : "orifice");
    list[n++] = number("window_start_s", cfg->metrics_start_s);
    list[n++] = number("max_abs_error_m", m->max_abs_error_m);
    list[n++] = number("rms_error_m", m->rms_error_m);
    list[n++] = number("p2p_error_m", m->p2p_error_m);
    list[n++] = number("amplitude_error_m", m->has_sine_fit ? m->amplitude_error_m : (double)NAN);
    list[n++] = number("phase_lag_s", m->has_sine_fit ? m->phase_lag_s : (double)NAN);
    list[n++] = number("max_abs_u_V", m->max_abs_u_V);
    list[n++] = number("max_abs_position_m", m->max_abs_position_m);
    list[n++] = number("max_abs_u_run_V", m->max_abs_u_run_V);
    list[n++] = number("max_abs_position_run_m", m->max_abs_position_run_m);
    list[n++] = number("peak_reference_speed_m_s", m->peak_reference_speed_m_s);
    /* the bound of sdre_sim_metrics_within_bound(): peak reference speed x 45 ms + 1 mm */
    list[n++] = number("error_bound_m", m->peak_reference_speed_m_s * 0.045 + 0.001);
    list[n++] = flag("within_bound", sdre_sim_metrics_within_bound(m, cfg->rig.plant.stroke_limit_m));
    list[n++] = count("gain_holds", m->gain_holds);
    list[n++] = count("fault_ticks", m->fault_ticks);
    list[n++] = count("saturated_ticks", m->saturated_ticks);
    list[n++] = number("speed_limit_rise_m_s", r->shaping_rise_limit_m_s);
    list[n++] = number("speed_limit_fall_m_s", r->shaping_fall_limit_m_s);
    list[n++] = number("speed_shaping_shift_m", isfinite(r->shaping_rise_limit_m_s)
                                                    ? r->shaping_largest_shift_m
                                                    : (double)NAN);
    list[n++] = count("speed_shaping_samples", r->shaping_shifted_samples);
    list[n++] = number("speed_shaping_lead_share", r->shaping_lead_share);
    list[n++] = number("speed_shaping_least_error_m", isfinite(r->shaping_rise_limit_m_s)
                                                          ? r->shaping_least_error_m
                                                          : (double)NAN);
    list[n++] = count("faults", m->faults);
    list[n++] = number("first_fault_s", m->first_fault_s);
    list[n] = text("fault_names", r->fault_names_text);
    list[n].kind = SDRE_SIL_VALUE_NAMES;
    list[n].names = r->fault_names;
    list[n++].name_count = r->fault_name_count;
    list[n++] = count("nonfinite_commands", m->nonfinite_commands);
    list[n++] = flag("fault_campaign", r->campaign.enabled);
    list[n++] = count("campaign_injected", r->campaign.injected);
    list[n++] = count("campaign_detected", r->campaign.detected_count);
    list[n++] = count("campaign_missed", r->campaign.missed);
    list[n++] = count("campaign_false_alarms", r->campaign.false_alarms);
    list[n++] = count("campaign_resets", r->campaign.resets);
    list[n++] = count("campaign_resets_refused", r->campaign.resets_refused);
    list[n++] = count("campaign_forced_clears", r->campaign.forced_clears);
    list[n++] = count("ticks", m->ticks);
    list[n++] = flag("completed", r->outcome == SDRE_SIM_SIL_COMPLETED);
    list[n++] = number("sim_seconds", m->sim_seconds);
    list[n++] = number("wall_seconds", m->wall_seconds);
    list[n++] = number("log_seconds", r->log_seconds);
    list[n++] = number("speed_up", r->speed_up);
    list[n] = number("speed_up_without_log", r->speed_up_without_log);
}

void sdre_sil_metrics_write_json(FILE *f, const sdre_sil_metric *list, size_t count_,
                                 const sdre_sim_cycles *cycles)
{
    size_t i;
    fputs("{\n", f);
    for (i = 0; i < count_; ++i) {
        const sdre_sil_metric *m = &list[i];
        const char *sep = i + 1u < count_ || cycles != NULL ? "," : "";
        switch (m->kind) {
        case SDRE_SIL_VALUE_NUMBER:
            if (isfinite(m->number)) {
                fprintf(f, "  \"%s\": %.9g%s\n", m->key, m->number, sep);
            } else {
                fprintf(f, "  \"%s\": null%s\n", m->key, sep);
            }
            break;
        case SDRE_SIL_VALUE_COUNT:
            fprintf(f, "  \"%s\": %llu%s\n", m->key, m->count, sep);
            break;
        case SDRE_SIL_VALUE_BOOL:
            fprintf(f, "  \"%s\": %s%s\n", m->key, m->flag ? "true" : "false", sep);
            break;
        case SDRE_SIL_VALUE_NAMES: {
            size_t k;
            fprintf(f, "  \"%s\": [", m->key);
            for (k = 0; k < m->name_count; ++k) {
                fprintf(f, "%s\"%s\"", k > 0u ? ", " : "", m->names[k]);
            }
            fprintf(f, "]%s\n", sep);
            break;
        }
        case SDRE_SIL_VALUE_TEXT:
        default:
            fprintf(f, "  \"%s\": \"%s\"%s\n", m->key, m->text, sep);
            break;
        }
    }
    if (cycles != NULL) {
        sdre_sim_cycles_write_json(f, cycles);
        fputs("\n", f);
    }
    fputs("}\n", f);
}

/* printf into @p print, one piece at a time (a piece never exceeds a path and a line) */
static void emit(sdre_sil_print_fn print, void *user, const char *format, ...)
{
    char piece[SDRE_SIL_PATH_MAX + 256u];
    va_list args;
    va_start(args, format);
    vsnprintf(piece, sizeof(piece), format, args);
    va_end(args);
    print(user, piece);
}

static void row(sdre_sil_print_fn print, void *user, const char *name, double v,
                const char *sim, const char *exp_)
{
    if (isfinite(v)) {
        emit(print, user, "  %-30s %12.6g   %-18s %s\n", name, v, sim, exp_);
    } else {
        emit(print, user, "  %-30s %12s   %-18s %s\n", name, "n/a", sim, exp_);
    }
}

void sdre_sil_table_print(const sdre_sil_options *o, const sdre_sil_result *r,
                          sdre_sil_print_fn print, void *user)
{
    const sdre_sim_sil_config *cfg = &r->config;
    const sdre_sim_metrics *m = &r->metrics;
    if (cfg->identification) {
        static const char *const phases[] = {"not started", "running", "done", "aborted"};
        emit(print, user, "sdre-sil: identification profile, %u segments, %s (segment %u), %.3g s",
             (unsigned)cfg->excitation.segment_count,
             phases[(unsigned)r->excitation.phase & 3u], (unsigned)r->excitation.segment,
             cfg->duration_s);
    } else if (cfg->reference.use_trajectory) {
        emit(print, user, "sdre-sil: trajectory %s (%zu samples), %.3g s", o->trajectory_path,
             r->trajectory_samples, cfg->duration_s);
    } else {
        emit(print, user, "sdre-sil: sine %.4g m, %.4g Hz, %.3g s",
             cfg->reference.sine.amplitude_m, cfg->reference.sine.frequency_hz, cfg->duration_s);
    }
    emit(print, user,
         ", controller %s, noise %s (seed %llu), q = %g, r = %g, position filter %g Hz, "
         "%llu sub-steps\n",
         controller_name(cfg->controller.mode), cfg->rig.noise ? "on" : "off",
         (unsigned long long)cfg->rig.seed, cfg->controller.q,
         cfg->controller.r, cfg->controller.position_filter_hz,
         (unsigned long long)cfg->rig.substeps);
    emit(print, user, "metrics over t >= %g s (%u ticks), error = true y - y_d\n\n",
         cfg->metrics_start_s, (unsigned)m->window_ticks);
    emit(print, user, "  %-30s %12s   %-18s %s\n", "metric", "this run", "paper sim (Fig.2)",
         "paper exp (Fig.4)");
    row(print, user, "max tracking error (m)", m->max_abs_error_m, "~0.008", "0.009");
    row(print, user, "peak-to-peak difference (m)", m->p2p_error_m, "~0.001", "3e-5");
    row(print, user, "phase lag (s)", m->has_sine_fit ? m->phase_lag_s : (double)NAN, "0.03",
        "0.035");
    row(print, user, "amplitude error (m)", m->has_sine_fit ? m->amplitude_error_m : (double)NAN,
        "", "");
    row(print, user, "rms tracking error (m)", m->rms_error_m, "", "");
    row(print, user, "max |u| (V)", m->max_abs_u_V, "", "");
    row(print, user, "max |y| whole run (m)", m->max_abs_position_run_m, "", "");
    emit(print, user, "  %-30s %12u\n", "gain holds", (unsigned)m->gain_holds);
    emit(print, user, "  %-30s %12u (latched bits 0x%x)\n", "fault ticks",
         (unsigned)m->fault_ticks, (unsigned)m->faults);
    emit(print, user, "  %-30s %12u (command at a DAC limit)\n", "saturated ticks",
         (unsigned)m->saturated_ticks);
    if (r->shaping_shifted_samples > 0u) {
        /* a file beyond the valve's speed: what the shaping did, and what no motion beats */
        emit(print, user,
             "  %-30s %12u (shaped to %.4g / %.4g m/s, by at most %.3g mm)\n"
             "  %-30s %12.6g (no motion within those speeds comes closer to the file)\n",
             "speed-shaped samples", (unsigned)r->shaping_shifted_samples,
             r->shaping_rise_limit_m_s, r->shaping_fall_limit_m_s,
             r->shaping_largest_shift_m * 1e3, "least error possible (m)",
             r->shaping_least_error_m);
    }
    if (r->fault_name_count > 0u) {
        emit(print, user, "  %-30s %12.6g s (%s)\n", "first fault", m->first_fault_s,
             r->fault_names_text);
    }
    if (r->campaign.enabled) {
        const sdre_sim_campaign *c = &r->campaign;
        size_t k;
        emit(print, user,
             "\nfault campaign: %u injected, %u detected, %u missed, %u false alarms, %u resets "
             "(%u refused, %u forced clears)\n",
             (unsigned)c->injected, (unsigned)c->detected_count, (unsigned)c->missed,
             (unsigned)c->false_alarms, (unsigned)c->resets, (unsigned)c->resets_refused,
             (unsigned)c->forced_clears);
        emit(print, user, "  %-20s %8s %14s\n", "kind", "count", "max latency (s)");
        for (k = 0; k < (size_t)SDRE_SIM_CAMPAIGN_KIND_COUNT; ++k) {
            emit(print, user, "  %-20s %8u %14.4f%s\n",
                 sdre_sim_campaign_kind_name((sdre_sim_campaign_kind)k), (unsigned)c->per_kind[k],
                 c->max_latency_s[k], (c->missed_kinds & (1u << k)) != 0u ? "  MISSED" : "");
        }
    }
    emit(print, user, "\nspeed-up over real time: %.0fx (%.3f s simulated in %.4f s wall",
         r->speed_up, m->sim_seconds, m->wall_seconds);
    if (o->log_path[0] != '\0') {
        emit(print, user, ", of which %.4f s writing the log; %.0fx without it", r->log_seconds,
             r->speed_up_without_log);
    }
    emit(print, user, ")\n");
    if (r->outcome == SDRE_SIM_SIL_NONFINITE) {
        emit(print, user, "run stopped: a non-finite value at t = %.3f s\n", m->sim_seconds);
    }
}
