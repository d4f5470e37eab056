/* One sdre-sil run from its options. */
#include "sdre_sil_run.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "sdre.h"
#include "sdre_sil_output.h"
#include "sdre_sim_protocol_io.h"

/* Rest after a protocol's end when no --duration is given (s): the last motion settles. */
#define SIL_PROTOCOL_SETTLE_S 1.0
#include "sdre_sim_cycles.h"

/* Trajectory CSV: header line, then time_s,position_m rows. Returns false and a message on
 * error; on success the caller frees *t_out and *y_out. */
static bool load_trajectory(const char *path, double **t_out, double **y_out, size_t *n_out,
                            double stroke_m, char *msg, size_t msg_len)
{
    FILE *f = fopen(path, "r");
    char line[512];
    size_t n = 0, cap = 0, lineno = 0;
    double *t = NULL, *y = NULL;
    if (f == NULL) {
        snprintf(msg, msg_len, "cannot open %s: %s", path, strerror(errno));
        return false;
    }
    while (fgets(line, sizeof(line), f) != NULL) {
        char *p = line;
        char *end = NULL;
        double tv, yv;
        ++lineno;
        if (strchr(line, '\n') == NULL && !feof(f)) {
            /* a line longer than the buffer: its rest would be read as a row of its own */
            snprintf(msg, msg_len, "%s:%zu: line longer than %zu characters", path, lineno,
                     sizeof(line) - 2u);
            goto fail;
        }
        if (lineno == 1u) {
            continue; /* header */
        }
        while (*p == ' ' || *p == '\t') ++p;
        if (*p == '\0' || *p == '\n' || *p == '\r' || *p == '#') {
            continue;
        }
        errno = 0;
        tv = strtod(p, &end);
        if (end == p || errno != 0) goto bad;
        p = end;
        while (*p == ' ' || *p == '\t') ++p;
        if (*p != ',') goto bad;
        ++p;
        yv = strtod(p, &end);
        if (end == p || errno != 0) goto bad;
        p = end;
        while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') ++p;
        if (*p != '\0' && *p != ',') goto bad;
        if (!isfinite(tv) || !isfinite(yv)) goto bad;
        if (n > 0u && !(tv > t[n - 1u])) {
            snprintf(msg, msg_len, "%s:%zu: time not increasing", path, lineno);
            goto fail;
        }
        if (fabs(yv) > stroke_m) {
            snprintf(msg, msg_len, "%s:%zu: position %g m outside the stroke +/-%g m", path,
                     lineno, yv, stroke_m);
            goto fail;
        }
        if (n == cap) {
            size_t ncap = cap == 0u ? 1024u : 2u * cap;
            double *nt = (double *)realloc(t, ncap * sizeof(double));
            double *ny;
            if (nt == NULL) goto oom;
            t = nt;
            ny = (double *)realloc(y, ncap * sizeof(double));
            if (ny == NULL) goto oom;
            y = ny;
            cap = ncap;
        }
        t[n] = tv;
        y[n] = yv;
        ++n;
    }
    fclose(f);
    if (n < 2u) {
        snprintf(msg, msg_len, "%s: fewer than two samples", path);
        free(t);
        free(y);
        return false;
    }
    *t_out = t;
    *y_out = y;
    *n_out = n;
    return true;
bad:
    snprintf(msg, msg_len, "%s:%zu: expected 'time_s,position_m'", path, lineno);
    goto fail;
oom:
    snprintf(msg, msg_len, "%s: out of memory", path);
fail:
    fclose(f);
    free(t);
    free(y);
    return false;
}

/* The log first (its time is measured alone), then the caller's observer; on a soak (a fault
 * campaign) the peak resident set once a third of the ticks have run. */
typedef struct tick_fanout {
    sdre_sil_log *log;
    const sdre_sil_hooks *hooks;
    unsigned long long ticks;       /* ticks seen */
    unsigned long long third_tick;  /* sample the resident set here (0: never) */
    long max_rss_third_kib;
    sdre_sim_cycles *cycles;        /* a protocol's cycle analysis (NULL: none) */
} tick_fanout;

static long max_rss_kib(void)
{
    struct rusage usage;
    return getrusage(RUSAGE_SELF, &usage) == 0 ? usage.ru_maxrss : 0L;
}

/* What the cycle analysis takes from a tick: the measured position, the controller's
 * specimen-force estimate (the offline one, computed after the run, goes beside it), the
 * plant's position and the specimen's true force. */
static void cycle_sample(const sdre_sim_tick *tick, sdre_sim_cycle_sample *s)
{
    s->time_s = tick->time_s;
    s->block = tick->protocol_block;
    s->cycle = tick->protocol_cycle;
    s->full_cycle = tick->protocol_full_cycle;
    s->position_m = tick->report->position_m;
    s->force_N = tick->report->specimen_force_estimate_N;
    s->offline_force_N = (double)NAN; /* computed after the run */
    s->true_position_m = tick->true_state[SDRE_X_Y];
    s->true_force_N = tick->specimen_force_N;
}

static void fan_out(void *user, const sdre_sim_tick *tick)
{
    tick_fanout *fo = (tick_fanout *)user;
    if (++fo->ticks == fo->third_tick) {
        fo->max_rss_third_kib = max_rss_kib();
    }
    if (fo->log != NULL) {
        sdre_sil_log_tick(fo->log, tick);
    }
    if (fo->hooks != NULL && fo->hooks->on_tick != NULL) {
        fo->hooks->on_tick(fo->hooks->tick_user, tick);
    }
    if (fo->cycles != NULL) {
        sdre_sim_cycle_sample sample;
        cycle_sample(tick, &sample);
        /* out of memory: reported at the end */
        (void)sdre_sim_cycles_record(fo->cycles, &sample,
                                     tick->report->pressure_a_Pa - tick->report->pressure_b_Pa);
    }
}

/* Tracking mode: the trajectory reaches the controller through the firmware's smoother (as on a
 * board), which needs a uniformly sampled table and a bandwidth that the sample period supports;
 * SETUP_FAILED with the reason otherwise. */
static sdre_sil_run_status smooth_trajectory(const sdre_sil_options *o, sdre_sim_sil_config *cfg,
                                             char *message, size_t message_len)
{
    const sdre_sim_trajectory *tr = &cfg->reference.trajectory;
    const double dt = sdre_sim_trajectory_sample_period(tr);
    size_t i;
    /* the smoother's own check, repeated here to name the first sample off the grid */
    for (i = 1; i < tr->count; ++i) {
        const double on_grid_s = tr->time_s[0] + (double)i * dt;
        if (!(fabs(tr->time_s[i] - on_grid_s) <= SDRE_TRAJECTORY_UNIFORM_TOLERANCE * dt)) {
            snprintf(message, message_len,
                     "%s: not uniformly sampled: sample %zu (from 0) at t = %.9g s, the mean "
                     "step %.9g s puts it at %.9g s; the tracking mode's smoother needs a "
                     "uniform table (resample the file)",
                     o->trajectory_path, i, tr->time_s[i], dt, on_grid_s);
            return SDRE_SIL_RUN_SETUP_FAILED;
        }
    }
    if (sdre_sim_reference_smooth(&cfg->reference, o->trajectory_bandwidth_hz) != SDRE_OK) {
        /* sdre_trajectory_smoother_init(): at least SDRE_TRAJECTORY_MIN_HALF_SAMPLES samples per
         * kernel half-width, at most SDRE_TRAJECTORY_MAX_TAPS in the window */
        const double highest_hz =
            SDRE_TRAJECTORY_KERNEL_HB / (SDRE_TRAJECTORY_MIN_HALF_SAMPLES * dt);
        const double lowest_hz = 2.0 * SDRE_TRAJECTORY_KERNEL_HB /
                                 (((double)SDRE_TRAJECTORY_MAX_TAPS - 1.0) * dt);
        snprintf(message, message_len,
                 "--trajectory-bandwidth %g Hz outside %.4g..%.4g Hz, the smoother's range for "
                 "the %g s sample period of %s",
                 o->trajectory_bandwidth_hz, lowest_hz, highest_hz, dt, o->trajectory_path);
        return SDRE_SIL_RUN_SETUP_FAILED;
    }
    return SDRE_SIL_RUN_COMPLETED;
}

/* Tracking mode, a trajectory file: the table reshaped to the model's cruising speed at
 * o->speed_shaping_command_V (sdre_trajectory_limit_speed(), into a new *shaped array), which
 * the controller follows through the smoother while the metrics compare with the file
 * (*target). A file inside that speed is left as it is. BAD_OPTIONS for a command the model
 * cannot cruise at, SETUP_FAILED out of memory. */
static sdre_sil_run_status shape_trajectory(const sdre_sil_options *o, sdre_sim_sil_config *cfg,
                                            sdre_sim_reference *target, double **shaped,
                                            sdre_sil_result *result, char *message,
                                            size_t message_len)
{
    sdre_trajectory_speed_shaping shaping;
    double rise_m_s, fall_m_s, *work;
    /* the default, the DAC's limit: the least shortfall (docs/tracking.md, "Records") */
    const double command_V = isnan(o->speed_shaping_command_V)
                                 ? fmin(cfg->controller.dac_max_V, -cfg->controller.dac_min_V)
                                 : o->speed_shaping_command_V;
    if (cfg->controller.mode != SDRE_MODE_TRACKING || !cfg->reference.smooth_trajectory ||
        !(command_V > 0.0)) {
        return SDRE_SIL_RUN_COMPLETED;
    }
    if (sdre_inverse_speed_capacity(&cfg->controller.model, command_V, &rise_m_s, &fall_m_s) !=
        SDRE_OK) {
        snprintf(message, message_len,
                 "--speed-shaping %g V: at that command the model's spool stays in the dead "
                 "band, or its friction takes the whole supply pressure",
                 command_V);
        return SDRE_SIL_RUN_BAD_OPTIONS;
    }
    *shaped = (double *)malloc(cfg->reference.trajectory.count * sizeof(double));
    work = (double *)malloc(cfg->reference.trajectory.count * sizeof(double));
    if (*shaped == NULL || work == NULL) {
        free(work);
        snprintf(message, message_len, "out of memory");
        return SDRE_SIL_RUN_SETUP_FAILED;
    }
    /* the smoother is initialised and the options hold the lead share in [0, 1], so neither
     * call can refuse */
    (void)sdre_trajectory_limit_speed(&cfg->reference.smoother, rise_m_s, fall_m_s,
                                      o->speed_shaping_lead_share, *shaped, work, &shaping);
    free(work);
    result->shaping_rise_limit_m_s = rise_m_s;
    result->shaping_fall_limit_m_s = fall_m_s;
    result->shaping_lead_share = o->speed_shaping_lead_share;
    result->shaping_largest_shift_m = shaping.largest_shift_m;
    result->shaping_shifted_samples = shaping.shifted_samples;
    result->shaping_least_error_m = shaping.least_error_m;
    if (shaping.shifted_samples == 0u) {
        free(*shaped);
        *shaped = NULL;
        return SDRE_SIL_RUN_COMPLETED;
    }
    *target = cfg->reference;
    cfg->reference.trajectory.position_m = *shaped;
    (void)sdre_sim_reference_smooth(&cfg->reference, o->trajectory_bandwidth_hz);
    cfg->reference.metrics_target = target;
    return SDRE_SIL_RUN_COMPLETED;
}

/* A caller's drive table (o->drive): the controller follows it, the metrics compare with the
 * options' reference, moved to *target. SETUP_FAILED when the tracking mode's smoother refuses
 * the table. */
static sdre_sil_run_status set_up_drive(const sdre_sil_options *o, sdre_sim_sil_config *cfg,
                                        sdre_sim_reference *target, char *message,
                                        size_t message_len)
{
    *target = cfg->reference;
    memset(&cfg->reference, 0, sizeof cfg->reference);
    cfg->reference.use_trajectory = true;
    cfg->reference.trajectory = *o->drive;
    cfg->reference.metrics_target = target;
    if (cfg->controller.mode == SDRE_MODE_TRACKING &&
        sdre_sim_reference_smooth(&cfg->reference, o->trajectory_bandwidth_hz) != SDRE_OK) {
        snprintf(message, message_len,
                 "the drive table (%zu samples) is not uniformly sampled or its sample period "
                 "does not support the smoother's %g Hz",
                 o->drive->count, o->trajectory_bandwidth_hz);
        return SDRE_SIL_RUN_SETUP_FAILED;
    }
    return SDRE_SIL_RUN_COMPLETED;
}

/* A test protocol (--protocol) read into *storage from the rig's start position, inside the
 * stroke; the run lasts the protocol and SIL_PROTOCOL_SETTLE_S more unless --duration says
 * otherwise, the metrics cover all of it (the protocol starts at rest). BAD_OPTIONS with the
 * parser's message (file, line, field) otherwise. */
static sdre_sil_run_status set_up_protocol(const sdre_sil_options *o, sdre_sim_sil_config *cfg,
                                           sdre_protocol *storage, char *message,
                                           size_t message_len)
{
    const double stroke = cfg->rig.plant.stroke_limit_m;
    if (o->trajectory_path[0] != '\0') {
        snprintf(message, message_len, "give --protocol or --trajectory, not both");
        return SDRE_SIL_RUN_BAD_OPTIONS;
    }
    if (!sdre_sim_protocol_from_spec(o->protocol_spec, cfg->rig.initial_position_m, storage,
                                     message, message_len)) {
        return SDRE_SIL_RUN_BAD_OPTIONS;
    }
    if (storage->min_position_m < -stroke || storage->max_position_m > stroke) {
        snprintf(message, message_len,
                 "%s: the protocol reaches %g..%g m, beyond the stroke +/-%g m", o->protocol_spec,
                 storage->min_position_m, storage->max_position_m, stroke);
        return SDRE_SIL_RUN_BAD_OPTIONS;
    }
    cfg->reference.protocol = storage;
    cfg->duration_s = isfinite(o->duration_s)
                          ? o->duration_s
                          : storage->start_s[storage->count] + SIL_PROTOCOL_SETTLE_S;
    cfg->metrics_start_s = 0.0;
    return SDRE_SIL_RUN_COMPLETED;
}

/* Reference, duration and metrics window of the run; BAD_OPTIONS with a message otherwise
 * (SETUP_FAILED for a file the tracking mode's smoother cannot take). */
static sdre_sil_run_status set_up_reference(const sdre_sil_options *o, sdre_sim_sil_config *cfg,
                                            double **traj_t, double **traj_y, size_t *traj_n,
                                            sdre_protocol *protocol, char *message,
                                            size_t message_len)
{
    if (o->protocol_spec[0] != '\0') {
        return set_up_protocol(o, cfg, protocol, message, message_len);
    }
    if (o->trajectory_path[0] != '\0') {
        if (!load_trajectory(o->trajectory_path, traj_t, traj_y, traj_n,
                             cfg->rig.plant.stroke_limit_m, message, message_len)) {
            return SDRE_SIL_RUN_BAD_OPTIONS;
        }
        cfg->reference.use_trajectory = true;
        cfg->reference.trajectory.time_s = *traj_t;
        cfg->reference.trajectory.position_m = *traj_y;
        cfg->reference.trajectory.count = *traj_n;
        cfg->duration_s = isfinite(o->duration_s) ? o->duration_s : (*traj_t)[*traj_n - 1u];
        cfg->metrics_start_s = 1.0;
        if (!(cfg->duration_s > 0.0)) {
            snprintf(message, message_len, "trajectory ends at t <= 0; give --duration");
            return SDRE_SIL_RUN_BAD_OPTIONS;
        }
        if (cfg->controller.mode == SDRE_MODE_TRACKING) {
            return smooth_trajectory(o, cfg, message, message_len);
        }
        return SDRE_SIL_RUN_COMPLETED;
    }
    if (cfg->identification) {
        /* the profile and half a second of rest after it; metrics after the start-up hold */
        cfg->duration_s = isfinite(o->duration_s) ? o->duration_s
                                                  : sdre_excitation_end_s(&cfg->excitation) + 0.5;
        cfg->metrics_start_s = cfg->excitation.start_s;
        if (!(cfg->duration_s > cfg->metrics_start_s + 0.01)) {
            snprintf(message, message_len, "--duration %g s ends before the profile starts (%g s)",
                     cfg->duration_s, cfg->metrics_start_s);
            return SDRE_SIL_RUN_BAD_OPTIONS;
        }
        return SDRE_SIL_RUN_COMPLETED;
    }
    if (cfg->reference.sine.amplitude_m > cfg->rig.plant.stroke_limit_m) {
        snprintf(message, message_len, "amplitude %g m beyond the stroke +/-%g m",
                 cfg->reference.sine.amplitude_m, cfg->rig.plant.stroke_limit_m);
        return SDRE_SIL_RUN_BAD_OPTIONS;
    }
    /* default: 5 s, and never fewer than 5 periods (metrics skip the first one) */
    cfg->duration_s = isfinite(o->duration_s) ? o->duration_s
                                              : fmax(5.0, 5.0 / cfg->reference.sine.frequency_hz);
    cfg->metrics_start_s = 1.0 / cfg->reference.sine.frequency_hz;
    if (!(cfg->duration_s > cfg->metrics_start_s + 0.01)) {
        snprintf(message, message_len,
                 "--duration %g s leaves no metrics window after the first period (%g s)",
                 cfg->duration_s, cfg->metrics_start_s);
        return SDRE_SIL_RUN_BAD_OPTIONS;
    }
    return SDRE_SIL_RUN_COMPLETED;
}

static sdre_sil_run_status write_metrics(const char *path, const sdre_sil_result *result,
                                         const sdre_sim_cycles *cycles, char *message,
                                         size_t message_len)
{
    sdre_sil_metric list[SDRE_SIL_METRIC_COUNT];
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        snprintf(message, message_len, "cannot write %s: %s", path, strerror(errno));
        return SDRE_SIL_RUN_SETUP_FAILED;
    }
    sdre_sil_metrics_list(result, list);
    sdre_sil_metrics_write_json(f, list, SDRE_SIL_METRIC_COUNT, cycles);
    if (fclose(f) != 0) {
        snprintf(message, message_len, "write error on %s", path);
        return SDRE_SIL_RUN_SETUP_FAILED;
    }
    return SDRE_SIL_RUN_COMPLETED;
}

/* The metrics JSON (with the cycles) and the cycles CSV that the options ask for. */
static sdre_sil_run_status write_cycle_files(const sdre_sil_options *o,
                                             const sdre_sil_result *result,
                                             const sdre_sim_cycles *cycles, char *message,
                                             size_t message_len)
{
    FILE *f;
    if (cycles->out_of_memory) {
        snprintf(message, message_len, "out of memory in the cycle analysis");
        return SDRE_SIL_RUN_SETUP_FAILED;
    }
    if (o->metrics_path[0] != '\0') {
        const sdre_sil_run_status status =
            write_metrics(o->metrics_path, result, cycles, message, message_len);
        if (status != SDRE_SIL_RUN_COMPLETED) {
            return status;
        }
    }
    if (o->cycles_csv_path[0] == '\0') {
        return SDRE_SIL_RUN_COMPLETED;
    }
    f = fopen(o->cycles_csv_path, "w");
    if (f == NULL) {
        snprintf(message, message_len, "cannot write %s: %s", o->cycles_csv_path,
                 strerror(errno));
        return SDRE_SIL_RUN_SETUP_FAILED;
    }
    sdre_sim_cycles_write_csv(f, cycles);
    if (fclose(f) != 0) {
        snprintf(message, message_len, "write error on %s", o->cycles_csv_path);
        return SDRE_SIL_RUN_SETUP_FAILED;
    }
    return SDRE_SIL_RUN_COMPLETED;
}

sdre_sil_run_status sdre_sil_run(const sdre_sil_options *o, const sdre_sil_hooks *hooks,
                                 sdre_sil_result *result, char *message, size_t message_len)
{
    sdre_sim_sil_config *cfg = &result->config;
    sdre_sim_sil *work;
    sdre_sil_log log = {NULL, false, 0.0};
    tick_fanout fanout;
    double *traj_t = NULL, *traj_y = NULL, *traj_shaped = NULL;
    size_t traj_n = 0;
    sdre_sil_run_status status;
    sdre_sim_reference drive_target; /* o->drive: the options' reference, the metrics' target */
    sdre_sim_reference shaping_target; /* a reshaped trajectory file: the file, the metrics'
                                          target */
    double t0, wall;
    const bool want_cycles = o->metrics_path[0] != '\0' || o->cycles_csv_path[0] != '\0';
    const bool observed = o->log_path[0] != '\0' || (hooks != NULL && hooks->on_tick != NULL) ||
                          o->sil.fault_campaign || want_cycles;
    sdre_sim_cycles cycles;
    uint32_t bits;
    size_t i;

    memset(result, 0, sizeof(*result));
    memset(&drive_target, 0, sizeof drive_target);
    memset(&shaping_target, 0, sizeof shaping_target);
    result->shaping_rise_limit_m_s = (double)NAN; /* no shaping until shape_trajectory() */
    result->shaping_fall_limit_m_s = (double)NAN;
    result->shaping_lead_share = (double)NAN;
    sdre_sim_cycles_init(&cycles, SDRE_SIM_CYCLES_EXTREME_FRACTION); /* allocates nothing yet */
    *cfg = o->sil;
    if (sdre_model_params_check(&cfg->rig.plant.model) != SDRE_OK) {
        snprintf(message, message_len, "plant parameters not physical");
        return SDRE_SIL_RUN_BAD_OPTIONS;
    }
    if (sdre_model_params_check(&cfg->controller.model) != SDRE_OK) {
        snprintf(message, message_len, "model parameters not physical");
        return SDRE_SIL_RUN_BAD_OPTIONS;
    }
    {
        /* the supervisor's load-pressure limit is a fraction of the supply
         * (sdre_controller_config_default()): it follows --model-param Ps (a 21 MPa rig) */
        sdre_controller_config defaults;
        sdre_controller_config_default(&defaults);
        cfg->controller.load_pressure_limit_Pa *=
            cfg->controller.model.supply_pressure_Pa / defaults.model.supply_pressure_Pa;
    }
    if (!sdre_sim_specimen_check(&cfg->rig.plant.specimen)) {
        snprintf(message, message_len, "--specimen %s: parameters not usable (ranges: --help)",
                 sdre_sim_specimen_kind_name(cfg->rig.plant.specimen.kind));
        return SDRE_SIL_RUN_BAD_OPTIONS;
    }
    cfg->rig.tick_s = cfg->controller.tick_s;
    status = set_up_reference(o, cfg, &traj_t, &traj_y, &traj_n, &result->protocol, message,
                              message_len);
    if (status == SDRE_SIL_RUN_COMPLETED && o->drive != NULL) {
        status = set_up_drive(o, cfg, &drive_target, message, message_len);
        if (status != SDRE_SIL_RUN_COMPLETED) {
            cfg->reference = drive_target;
        }
    }
    if (status == SDRE_SIL_RUN_COMPLETED && o->drive == NULL) {
        /* a drive table (sdre-twr) is the corrected reference: not reshaped */
        status = shape_trajectory(o, cfg, &shaping_target, &traj_shaped, result, message,
                                  message_len);
    }
    if (status != SDRE_SIL_RUN_COMPLETED) {
        free(traj_t);
        free(traj_y);
        free(traj_shaped);
        memset(&cfg->reference.trajectory, 0, sizeof cfg->reference.trajectory);
        memset(&cfg->reference.smoother, 0, sizeof cfg->reference.smoother);
        return status;
    }
    result->trajectory_samples = traj_n;

    work = (sdre_sim_sil *)malloc(sizeof(*work));
    if (work == NULL) {
        snprintf(message, message_len, "out of memory");
        free(traj_t);
        free(traj_y);
        free(traj_shaped);
        return SDRE_SIL_RUN_SETUP_FAILED;
    }
    if (o->log_path[0] != '\0') {
        log.f = fopen(o->log_path, "w");
        if (log.f == NULL) {
            snprintf(message, message_len, "cannot write %s: %s", o->log_path, strerror(errno));
            free(work);
            free(traj_t);
            free(traj_y);
            free(traj_shaped);
            return SDRE_SIL_RUN_SETUP_FAILED;
        }
        setvbuf(log.f, NULL, _IOFBF, 1u << 20);
        sdre_sil_log_header(log.f);
    }
    fanout.log = log.f != NULL ? &log : NULL;
    fanout.hooks = hooks;
    fanout.ticks = 0u;
    fanout.third_tick =
        o->sil.fault_campaign ? (unsigned long long)floor(cfg->duration_s / cfg->rig.tick_s / 3.0)
                              : 0u;
    fanout.max_rss_third_kib = 0;
    fanout.cycles = want_cycles ? &cycles : NULL;

    t0 = sdre_sil_now_s();
    result->outcome = sdre_sim_sil_run(cfg, work, observed ? fan_out : NULL, &fanout,
                                       &result->metrics);
    if (log.f != NULL && fclose(log.f) != 0) {
        log.write_error = true;
    }
    wall = sdre_sil_now_s() - t0;
    result->controller_init_status = work->init_status;
    result->campaign = work->campaign;
    result->excitation = work->excitation;
    free(work);
    if (o->sil.fault_campaign) {
        result->max_rss_third_kib = fanout.max_rss_third_kib;
        result->max_rss_end_kib = max_rss_kib();
    }
    /* the names of every fault latched during the run */
    bits = result->metrics.faults_seen;
    result->fault_name_count = 0u;
    result->fault_names_text[0] = '\0';
    for (i = 0; i < SDRE_FAULT_COUNT; ++i) {
        if ((bits & (1u << i)) != 0u) {
            const char *name = sdre_fault_name(1u << i);
            result->fault_names[result->fault_name_count++] = name;
            if (result->fault_name_count > 1u) {
                strcat(result->fault_names_text, ",");
            }
            strcat(result->fault_names_text, name);
        }
    }
    if (o->drive != NULL) {
        cfg->reference = drive_target; /* the config as the options describe it */
    } else if (traj_shaped != NULL) {
        cfg->reference = shaping_target; /* the file, as the options describe it */
    }
    free(traj_t);
    free(traj_y);
    free(traj_shaped);
    cfg->reference.trajectory.time_s = NULL;
    cfg->reference.trajectory.position_m = NULL;
    cfg->reference.smoother.table.time_s = NULL;
    cfg->reference.smoother.table.position_m = NULL;
    result->metrics.wall_seconds = wall;
    result->log_seconds = log.seconds;
    result->speed_up = wall > 0.0 ? result->metrics.sim_seconds / wall : (double)INFINITY;
    result->speed_up_without_log = wall - log.seconds > 0.0
                                       ? result->metrics.sim_seconds / (wall - log.seconds)
                                       : (double)INFINITY;

    {
        /* beside the controller's real-time estimate, the post-processed one: the specimen
         * force from the measured channels, zero-phase, with the controller's model
         * (sdre_sim_offline_force()) */
        const sdre_model_params *mp = &cfg->controller.model;
        sdre_sim_offline_model om;
        om.piston_area_m2 = mp->piston_area_m2;
        om.mass_kg = mp->mass_kg;
        om.viscous_Ns_m = mp->viscous_friction_Ns_m;
        om.friction_N =
            mp->coulomb_friction_N + mp->guide_friction_coeff * mp->guide_normal_load_N;
        om.stick_speed_m_s = cfg->controller.force_observer_stick_m_s;
        /* out of memory: reported with the files; a refused model leaves the offline figures
         * null beside the controller's */
        (void)sdre_sim_cycles_finish_offline(&cycles, &om, cfg->rig.tick_s);
    }
    if (result->outcome == SDRE_SIM_SIL_BAD_CONFIG) {
        sdre_sim_cycles_free(&cycles);
        snprintf(message, message_len, "configuration refused (controller init: %s)",
                 sdre_status_name(result->controller_init_status));
        return SDRE_SIL_RUN_SETUP_FAILED;
    }
    status = write_cycle_files(o, result, &cycles, message, message_len);
    sdre_sim_cycles_free(&cycles);
    if (status != SDRE_SIL_RUN_COMPLETED) {
        return status;
    }
    if (!o->quiet && hooks != NULL && hooks->print != NULL) {
        sdre_sil_table_print(o, result, hooks->print, hooks->print_user);
    }
    if (log.write_error) {
        snprintf(message, message_len, "write error on %s", o->log_path);
        return SDRE_SIL_RUN_SETUP_FAILED;
    }
    if (result->outcome == SDRE_SIM_SIL_NONFINITE) {
        snprintf(message, message_len, "plant or controller went non-finite");
        return SDRE_SIL_RUN_NONFINITE;
    }
    if (cfg->identification && result->excitation.phase == SDRE_EXCITATION_ABORTED) {
        const uint32_t why = result->excitation.abort_reason;
        snprintf(message, message_len,
                 "identification profile aborted in segment %u at a limit:%s%s%s%s",
                 (unsigned)result->excitation.segment,
                 (why & SDRE_EXCITATION_LIMIT_EXCURSION) != 0u ? " excursion" : "",
                 (why & SDRE_EXCITATION_LIMIT_SPEED) != 0u ? " speed" : "",
                 (why & SDRE_EXCITATION_LIMIT_PRESSURE) != 0u ? " load pressure" : "",
                 (why & SDRE_EXCITATION_CONTROLLER_FAULT) != 0u ? " controller fault" : "");
        return SDRE_SIL_RUN_SETUP_FAILED;
    }
    return SDRE_SIL_RUN_COMPLETED;
}
