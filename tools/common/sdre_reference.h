/**
 * @file sdre_reference.h
 * @brief The reference data (tests/data, docs/reference.md) and the error metric e: one module
 *        for every test, tool and target that compares gains with the 60-digit reference.
 *
 * Two parts, so that a bare-metal image can take the metric without stdio:
 *  - sdre_reference_metric.c: e, the normwise error and their statistics (<math.h> only);
 *  - sdre_reference_io.c: readers of the hydraulic table, the generic cases and the
 *    `status,K1..K5` output lines of the gain tools (C99 stdio, through sdre_csv.h).
 *
 * NaN is never lost: a NaN anywhere in a gain makes its error NaN, and a NaN error is the worst
 * of any statistics, so that `e <= bound` fails on it.
 */
#ifndef SDRE_REFERENCE_H
#define SDRE_REFERENCE_H

#include <stdbool.h>
#include <stddef.h>

#include "sdre_csv.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Entries of a hydraulic gain: K_ydot, K_y, K_PL, K_vedot, K_ve. */
#define SDRE_REFERENCE_N 5
/** Largest state dimension of a generic case (that of the readers). */
#define SDRE_REFERENCE_GENERIC_MAX_N SDRE_CSV_GENERIC_MAX_N
/** Longest status name kept by the readers, terminator included. */
#define SDRE_REFERENCE_STATUS_MAX 32

/**
 * Envelope scales s of e, the largest magnitude of each state over the operating envelope:
 * ydot 2.2 m/s, y 0.2 m, P_L 6e6 Pa, vedot 5000 V/s, ve 10 V. s_i K_i is then the largest
 * contribution of state i to the valve command (V).
 */
extern const double sdre_reference_scale[SDRE_REFERENCE_N];

/**
 * @brief The control-action error of a gain against the reference gain,
 *        e = max_i |K_i - K*_i| s_i / sum_j |K*_j| s_j.
 * @return e >= 0; +Inf when an entry of @p K is infinite and @p K_ref is finite; NaN when an
 *         entry of either is NaN or when the denominator is zero or not finite.
 */
double sdre_reference_error(const double K[SDRE_REFERENCE_N], const double K_ref[SDRE_REFERENCE_N]);

/**
 * @brief Normwise relative error |K - K*|_2 / |K*|_2 of an n-vector (the generic cases).
 * @return the error; NaN when an entry is NaN, when n is 0 or when |K*| is zero.
 */
double sdre_reference_normwise_error(size_t n, const double *K, const double *K_ref);

/** Statistics of a set of errors. */
typedef struct sdre_reference_stats {
    size_t count;     /**< errors taken */
    size_t nan_count; /**< how many were NaN */
    double median;    /**< the middle of the sorted errors (upper middle for an even count),
                           NaN counted as larger than any number; NaN when count is 0 */
    double max;       /**< the largest, NaN when any is NaN or count is 0 */
    size_t max_index; /**< index in the caller's order of the largest (first NaN if any) */
} sdre_reference_stats;

/**
 * @brief Statistics of @p errors[0..count-1]; @p scratch (count entries) receives the sorted
 *        errors (NaN last). @p errors is not modified. A bounded insertion sort: meant for the
 *        few thousand rows of the reference data, not for large sets.
 */
void sdre_reference_stats_of(const double *errors, size_t count, double *scratch,
                             sdre_reference_stats *stats);

/** One row of the hydraulic table (tests/data/hydraulic_gains.csv). */
typedef struct sdre_reference_row {
    sdre_csv_hydraulic_row in;      /**< state (ydot m/s, y m, P_L Pa, vedot V/s, ve V), q, r */
    bool ok;                        /**< reference status ok; otherwise not_stabilizable */
    double K[SDRE_REFERENCE_N];     /**< reference gain when ok, NaN otherwise */
    size_t line;                    /**< line number in the file, for messages */
} sdre_reference_row;

/** One case of the generic file (tests/data/generic_gains.txt). */
typedef struct sdre_reference_generic {
    sdre_csv_generic_case in;                /**< n, A, B, Q, r */
    char status[SDRE_REFERENCE_STATUS_MAX];  /**< reference status name (sdre_status_name) */
    double K[SDRE_REFERENCE_GENERIC_MAX_N];  /**< reference gain when status is ok */
    size_t line;                             /**< line number in the file */
} sdre_reference_generic;

/** One `status,K1,...,K5` line of a gain tool (sdre-gain, the target gain-rows programs). */
typedef struct sdre_reference_output {
    char status[SDRE_REFERENCE_STATUS_MAX]; /**< status name, "" for an empty line */
    bool ok;                                /**< status is "ok" */
    double K[SDRE_REFERENCE_N];             /**< the gain when ok (parsed exactly), else NaN */
    size_t line;                            /**< line number in the file */
} sdre_reference_output;

/** Outcome of the readers. */
typedef enum sdre_reference_read_status {
    SDRE_REFERENCE_READ_OK = 0,          /**< everything read; *count set */
    SDRE_REFERENCE_READ_CANNOT_OPEN = 1, /**< the file cannot be opened */
    SDRE_REFERENCE_READ_MALFORMED = 2,   /**< a line is not of the format (message names it) */
    SDRE_REFERENCE_READ_TOO_MANY = 3,    /**< more entries than the caller's array holds */
    SDRE_REFERENCE_READ_EMPTY = 4        /**< no entry at all */
} sdre_reference_read_status;

/**
 * @brief Read the hydraulic table: `#` comment lines, one header line, then
 *        `ydot,y,PL,vedot,ve,q,r,status,K1..K5` rows (K empty unless status is ok).
 * @param[out] rows    at most @p max_rows rows
 * @param[out] count   rows read (also on error: those before the failing line)
 * @param[out] message a one-line reason on error (may be NULL)
 * @return SDRE_REFERENCE_READ_OK, or the first error met; statuses other than ok and
 *         not_stabilizable are malformed.
 */
sdre_reference_read_status sdre_reference_read_hydraulic(const char *path, sdre_reference_row *rows,
                                                         size_t max_rows, size_t *count,
                                                         char *message, size_t message_size);

/**
 * @brief The value of @p name in the `# Parameters: NAME=VALUE ...` comment line of a reference
 *        file (the model the gains were computed for).
 * @return true with @p value written; false when the file, the line or the name is missing or
 *         the value does not parse.
 */
bool sdre_reference_read_parameter(const char *path, const char *name, double *value);

/**
 * @brief Relative distance |ve / v_edge - 1| of a row's spool position ve to the dead-band edge
 *        on its side: @p v_ep (> 0) for ve > 0, @p v_en (< 0) for ve < 0.
 * @return the distance; +Inf for ve == 0 or a NaN ve.
 */
double sdre_reference_edge_distance(const sdre_reference_row *row, double v_ep, double v_en);

/**
 * @brief Read the generic file: `n A B Q r | status K(n)` per line, `#` comments.
 * @return as sdre_reference_read_hydraulic(); K is read only for status ok.
 */
sdre_reference_read_status sdre_reference_read_generic(const char *path,
                                                       sdre_reference_generic *cases,
                                                       size_t max_cases, size_t *count,
                                                       char *message, size_t message_size);

/**
 * @brief Read a gain tool's output: one `status,K1,...,K5` line per input row (K only for ok;
 *        an empty line stands for a row without output). No header, no comments.
 * @return as sdre_reference_read_hydraulic(); an ok line whose five K do not parse is malformed.
 */
sdre_reference_read_status sdre_reference_read_outputs(const char *path,
                                                       sdre_reference_output *rows,
                                                       size_t max_rows, size_t *count,
                                                       char *message, size_t message_size);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_REFERENCE_H */
