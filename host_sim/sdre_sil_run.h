/**
 * @file sdre_sil_run.h
 * @brief One sdre-sil run from its options: reference (sine or trajectory file), rig and
 *        controller, the run, its metrics and the files and table the options ask for. The
 *        command line (sdre_sil_main.c) and the Octave/MATLAB gateway sdre_sil both call it.
 */
#ifndef SDRE_SIL_RUN_H
#define SDRE_SIL_RUN_H

#include <stdbool.h>
#include <stddef.h>
#include "sdre_sil_options.h"
#include "sdre_sim_sil.h"

#ifdef __cplusplus
extern "C" {
#endif

/** How a run ended; the values are sdre-sil's exit statuses. */
typedef enum sdre_sil_run_status {
    SDRE_SIL_RUN_COMPLETED = 0,    /**< every tick ran, everything finite, files written */
    SDRE_SIL_RUN_SETUP_FAILED = 1, /**< a file could not be written, the controller refused
                                        its configuration, or (tracking mode) the trajectory
                                        file is not uniformly sampled or the smoother's
                                        bandwidth is outside the range its sample period
                                        allows; or the identification profile was aborted
                                        by a limit or a fault (files and table written) */
    SDRE_SIL_RUN_BAD_OPTIONS = 2,  /**< the options make no run: parameters not physical, an
                                        amplitude beyond the stroke, an unreadable trajectory
                                        file, no metrics window */
    SDRE_SIL_RUN_NONFINITE = 3     /**< the plant or the controller went non-finite; metrics up
                                        to there, files and table written */
} sdre_sil_run_status;

/** Receives text for stdout (the table). */
typedef void (*sdre_sil_print_fn)(void *user, const char *text);

/** What a caller adds to a run. */
typedef struct sdre_sil_hooks {
    sdre_sim_tick_fn on_tick; /**< called every tick after the log (NULL: none) */
    void *tick_user;
    sdre_sil_print_fn print;  /**< the table, unless quiet (NULL: no table) */
    void *print_user;
} sdre_sil_hooks;

/** What a run did. */
typedef struct sdre_sil_result {
    sdre_sim_sil_config config;     /**< as run (duration, metrics window, ...); the trajectory
                                         arrays are freed: time_s and position_m are NULL, in
                                         the trajectory and in the smoother's table */
    size_t trajectory_samples;      /**< rows of the trajectory file, 0 for the sine */
    /** Tracking mode with a trajectory file: the speed shaping (--speed-shaping). The limits
     *  are NaN when it was off. */
    double shaping_rise_limit_m_s;  /**< the model's rising cruising speed at the command */
    double shaping_fall_limit_m_s;  /**< the falling one (a magnitude) */
    double shaping_lead_share;      /**< the share of a shortfall led by (--speed-shaping-lead) */
    double shaping_largest_shift_m; /**< max |shaped - file| (m); 0: nothing reshaped */
    size_t shaping_shifted_samples; /**< samples the shaping moved */
    double shaping_least_error_m;   /**< the least max |y - file| of any motion within the
                                         limits (sdre_trajectory_speed_shaping::least_error_m) */
    sdre_sim_sil_outcome outcome;
    sdre_status controller_init_status; /**< of sdre_controller_init() */
    sdre_sim_metrics metrics;       /**< wall_seconds included */
    double log_seconds;             /**< host time spent writing the log (s) */
    double speed_up;                /**< simulated over wall time (-) */
    double speed_up_without_log;    /**< the same without the log's time (-) */
    const char *fault_names[SDRE_FAULT_COUNT]; /**< names (sdre_fault_name()) of the bits of
                                                    metrics.faults_seen, lowest bit first */
    size_t fault_name_count;        /**< entries of fault_names */
    char fault_names_text[SDRE_FAULT_COUNT * 24u]; /**< the same, comma-separated */
    sdre_sim_campaign campaign;     /**< the fault campaign's results (enabled false: none) */
    long max_rss_third_kib;         /**< the process's peak resident set (getrusage ru_maxrss,
                                         KiB) after a third of the ticks; 0 when not sampled */
    long max_rss_end_kib;           /**< the same at the end of the run */
    sdre_excitation excitation;     /**< --scenario identification: the profile's state at the
                                         end (phase, segment, abort reason) */
    sdre_protocol protocol;         /**< --protocol: the protocol config.reference.protocol
                                         points to (ready false: none) */
} sdre_sil_result;

/**
 * @brief Run @p o: check it, load a trajectory file, open the log, run, write the metrics JSON
 *        (with a protocol's cycles, sdre_sim_cycles.h) and the cycles CSV, print the table
 *        through hooks->print unless o->quiet.
 * @param hooks may be NULL (no observer, no table).
 * @param[out] result filled as far as the run got (zeroed before anything else).
 * @param[out] message on every status but COMPLETED, why (no trailing newline), at most
 *             @p message_len bytes (NUL included; see SDRE_SIL_MESSAGE_MAX).
 * @return the status; the files and the table exist for COMPLETED and NONFINITE (a later write
 *         error turns either into SETUP_FAILED), never for BAD_OPTIONS.
 */
sdre_sil_run_status sdre_sil_run(const sdre_sil_options *o, const sdre_sil_hooks *hooks,
                                 sdre_sil_result *result, char *message, size_t message_len);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_SIL_RUN_H */
