/**
 * @file sdre_sil_output.h
 * @brief What sdre-sil writes: the per-tick CSV log, the metrics (one list of key/value pairs
 *        that is both the --metrics JSON and the gateway's info struct) and the stdout table.
 */
#ifndef SDRE_SIL_OUTPUT_H
#define SDRE_SIL_OUTPUT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>
#include "sdre_sil_options.h"
#include "sdre_sil_run.h"
#include "sdre_sim_cycles.h"
#include "sdre_sim_sil.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief A monotonic host clock (s), for wall times. */
double sdre_sil_now_s(void);

/** The per-tick log: a CSV file, its write errors and the time spent writing it. */
typedef struct sdre_sil_log {
    FILE *f;             /**< open for writing */
    bool write_error;    /**< a line was not written completely */
    double seconds;      /**< host time spent formatting and writing (s) */
} sdre_sil_log;

/** @brief The log's header line (column names with units) to @p f. */
void sdre_sil_log_header(FILE *f);

/** @brief One log line for @p tick (an sdre_sim_tick_fn; @p user: sdre_sil_log *). Numbers
 *         have 9 significant digits, time is in whole microseconds. */
void sdre_sil_log_tick(void *user, const sdre_sim_tick *tick);

/** Kinds of metric values. */
typedef enum sdre_sil_value_kind {
    SDRE_SIL_VALUE_NUMBER = 0, /**< a real; NaN when it does not apply (JSON null) */
    SDRE_SIL_VALUE_COUNT = 1,  /**< a non-negative integer */
    SDRE_SIL_VALUE_BOOL = 2,   /**< true or false */
    SDRE_SIL_VALUE_TEXT = 3,   /**< a word */
    SDRE_SIL_VALUE_NAMES = 4   /**< a list of words (JSON array); text holds them
                                    comma-separated as well */
} sdre_sil_value_kind;

/** One metric. */
typedef struct sdre_sil_metric {
    const char *key;             /**< JSON key, also a valid MATLAB field name */
    sdre_sil_value_kind kind;
    double number;               /**< NUMBER */
    unsigned long long count;    /**< COUNT */
    bool flag;                   /**< BOOL */
    const char *text;            /**< TEXT (static storage); NAMES comma-separated */
    const char *const *names;    /**< NAMES: the words */
    size_t name_count;           /**< NAMES: how many */
} sdre_sil_metric;

/** Entries of sdre_sil_metrics_list(). */
#define SDRE_SIL_METRIC_COUNT 53u

/** @brief The metrics of @p r, in the order of the JSON file: the settings that shaped the run,
 *         then the paper's metrics, the bound, the counters, the faults (first_fault_s: time of
 *         the first latched fault, null when none; fault_names: every bit latched during the
 *         run), the fault campaign's results and the timing. */
void sdre_sil_metrics_list(const sdre_sil_result *r, sdre_sil_metric list[SDRE_SIL_METRIC_COUNT]);

/** @brief @p list as a JSON object to @p f (non-finite numbers as null), then, unless @p cycles
 *         is NULL, its members "cycles" and "blocks" (sdre_sim_cycles_write_json()). */
void sdre_sil_metrics_write_json(FILE *f, const sdre_sil_metric *list, size_t count,
                                 const sdre_sim_cycles *cycles);

/** @brief The table of the run (settings, the paper's metrics beside this run's, timing) to
 *         @p print, one or more lines per call. */
void sdre_sil_table_print(const sdre_sil_options *o, const sdre_sil_result *r,
                          sdre_sil_print_fn print, void *user);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_SIL_OUTPUT_H */
