/**
 * @file sdre_sil_options.h
 * @brief The options of sdre-sil as one table (long name, argument, help text, setter). The
 *        command line, its usage text and the Octave/MATLAB gateway sdre_sil all go through it:
 *        adding an option is one row in the table of sdre_sil_options.c (plus its field here).
 */
#ifndef SDRE_SIL_OPTIONS_H
#define SDRE_SIL_OPTIONS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>
#include "sdre_sim_sil.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Longest path an option keeps, terminating NUL included. */
#define SDRE_SIL_PATH_MAX 4096u
/** Room for every message of this module and of sdre_sil_run() (a path and its reason),
 *  terminating NUL included; only a longer option value is cut short. */
#define SDRE_SIL_MESSAGE_MAX (SDRE_SIL_PATH_MAX + 256u)

/** Default bandwidth (Hz) of the smoother a trajectory file passes through in the tracking mode
 *  (--trajectory-bandwidth). Not the firmware's SDRE_TRAJECTORY_DEFAULT_BANDWIDTH_HZ (5 Hz): on
 *  ground-motion records band-limited at 4 Hz (tests/sim/make_record.py) the 5 Hz kernel keeps
 *  88 % of 3 Hz and 72 % of 4 Hz, and the smoothing alone puts the reference 0.6-2.3 mm off the
 *  table; at 8 Hz it keeps 98 % and 94 % (0.14-0.55 mm off). Higher bandwidths gain little
 *  more and pass more of a record's noise floor into the derivatives (docs/tracking.md). */
#define SDRE_SIL_TRAJECTORY_BANDWIDTH_HZ 8.0


/** Everything the options set. Start from sdre_sil_options_default(). */
typedef struct sdre_sil_options {
    /** Controller, rig and sine reference of the run. The options write q, r, the position
     *  filter, the dead-band compensation, both parameter sets, the plant's flow law, sub-steps,
     *  noise, seed, the fault schedule, the E-stop and the sine's amplitude and frequency here;
     *  sdre_sil_run() fills in the duration, the metrics window and a trajectory. */
    sdre_sim_sil_config sil;
    double duration_s;                         /**< simulated time (s); NaN: the default */
    char trajectory_path[SDRE_SIL_PATH_MAX];   /**< "" for the sine */
    double trajectory_bandwidth_hz;            /**< tracking mode: bandwidth of the trajectory
                                                    file's smoother (Hz, > 0; default
                                                    SDRE_SIL_TRAJECTORY_BANDWIDTH_HZ) */
    double speed_shaping_command_V;            /**< tracking mode, trajectory file: the
                                                    table is reshaped to the model's cruising
                                                    speed at this command (V, > 0; 0: off;
                                                    NaN, the default: the DAC's limit, the
                                                    smaller of dac_max_V and -dac_min_V) */
    double speed_shaping_lead_share;           /**< the share of each shortfall the shaped
                                                    table leads by, in [0, 1] (default
                                                    SDRE_TRAJECTORY_SHAPING_LEAD_SHARE) */
    char protocol_spec[SDRE_SIL_PATH_MAX];     /**< --protocol: a protocol file or
                                                    "qualification:D=..,T=..[,N=..]"
                                                    (sdre_sim_protocol_io.h), "" for none */
    char log_path[SDRE_SIL_PATH_MAX];          /**< per-tick CSV, "" for none */
    char metrics_path[SDRE_SIL_PATH_MAX];      /**< metrics JSON, "" for none */
    char cycles_csv_path[SDRE_SIL_PATH_MAX];   /**< per-cycle results CSV
                                                    (sdre_sim_cycles.h), "" for none */
    bool quiet;                                /**< no table */
    bool help;                                 /**< --help was given: print the usage, run nothing */
    bool version;                              /**< --version was given: print it, run nothing */
    /** Not an option: a caller's drive table (sdre-twr), caller-owned, NULL by default. When
     *  set, the controller follows it (tracking mode: through the smoother of
     *  trajectory_bandwidth_hz, so it must be uniformly sampled) and the metrics compare with
     *  the options' reference, which still sets the duration and the metrics window. */
    const sdre_sim_trajectory *drive;
} sdre_sil_options;

/** What an option's argument is. */
typedef enum sdre_sil_arg_kind {
    SDRE_SIL_ARG_FLAG = 0,       /**< no argument */
    SDRE_SIL_ARG_ACTION = 1,     /**< no argument; the command line stops there (--help) */
    SDRE_SIL_ARG_NUMBER = 2,     /**< a finite real number */
    SDRE_SIL_ARG_COUNT = 3,      /**< a non-negative integer (decimal, 0x hex or 0 octal) */
    SDRE_SIL_ARG_ON_OFF = 4,     /**< on or off */
    SDRE_SIL_ARG_TEXT = 5,       /**< a word, a path or a structured text such as CH:KIND:START */
    SDRE_SIL_ARG_NAME_VALUE = 6  /**< NAME=VALUE, NAME one of sdre_model_param_name() (or, for
                                      --specimen-param, of sdre_sim_specimen_param_name()) */
} sdre_sil_arg_kind;

/** Outcome of setting an option. */
typedef enum sdre_sil_option_status {
    SDRE_SIL_OPTION_SET = 0,               /**< applied */
    SDRE_SIL_OPTION_UNKNOWN = 1,           /**< no option of that name */
    SDRE_SIL_OPTION_NEEDS_VALUE = 2,       /**< the option takes a value and got none */
    SDRE_SIL_OPTION_TAKES_NO_VALUE = 3,    /**< a flag or action got a value */
    SDRE_SIL_OPTION_BAD_VALUE = 4,         /**< the value was refused; the message says why */
    SDRE_SIL_OPTION_UNKNOWN_PARAMETER = 5  /**< NAME=VALUE with a NAME that is no model
                                                (or specimen) parameter */
} sdre_sil_option_status;

/** One row of the table. */
typedef struct sdre_sil_option {
    const char *name;        /**< long name without the leading "--" */
    sdre_sil_arg_kind kind;
    const char *metavar;     /**< the argument in the usage text; NULL for flags and actions */
    bool repeatable;         /**< every occurrence adds (faults, parameters); else the last wins */
    const char *help;        /**< usage text, lines separated by '\n' */
    /** Applies @p value (NULL for flags and actions) to @p o; on refusal writes a message of
     *  at most @p message_len bytes (NUL included). Returns SET, BAD_VALUE or
     *  UNKNOWN_PARAMETER. */
    sdre_sil_option_status (*set)(sdre_sil_options *o, const char *value, char *message,
                                  size_t message_len);
} sdre_sil_option;

/** @brief The defaults: the paper scenario (sdre_sim_sil_config_paper()), 0.04 m 1 Hz sine,
 *         noise on with seed 1, 10 sub-steps, a trajectory smoother of
 *         SDRE_SIL_TRAJECTORY_BANDWIDTH_HZ, no files, the table printed. */
void sdre_sil_options_default(sdre_sil_options *o);

/** @brief Number of rows of the table. */
size_t sdre_sil_option_count(void);

/** @brief Row @p index (NULL when @p index >= sdre_sil_option_count()). */
const sdre_sil_option *sdre_sil_option_at(size_t index);

/** @brief The row of long name @p name (without "--"; NULL when there is none). */
const sdre_sil_option *sdre_sil_option_find(const char *name);

/**
 * @brief Set option @p name (long name without "--") to @p value (NULL for flags and actions).
 * @param[out] message on every status but SET, why (no trailing newline), at most
 *             @p message_len bytes (NUL included; see SDRE_SIL_MESSAGE_MAX).
 * @return SDRE_SIL_OPTION_SET; UNKNOWN for a name not in the table; NEEDS_VALUE for a NULL
 *         @p value where the option takes one; TAKES_NO_VALUE for a value given to a flag or an
 *         action; BAD_VALUE or UNKNOWN_PARAMETER as the option's setter. @p o keeps the
 *         options set so far on every status.
 */
sdre_sil_option_status sdre_sil_options_set(sdre_sil_options *o, const char *name,
                                            const char *value, char *message,
                                            size_t message_len);

/**
 * @brief Apply the command line argv[1..argc-1] ("--name [value]" pairs; "-h" is "--help") in
 *        order, stopping after the first action (--help, --version: o->help, o->version).
 *        A valued option takes the next argument, whatever it looks like.
 * @return SDRE_SIL_OPTION_SET when every argument was applied; otherwise the status of the first
 *         one that was not, with @p message as for sdre_sil_options_set() (UNKNOWN also for an
 *         argument that is no "--name").
 */
sdre_sil_option_status sdre_sil_options_parse_args(sdre_sil_options *o, int argc,
                                                   char *const *argv, char *message,
                                                   size_t message_len);

/** @brief The usage text, generated from the table, to @p f. */
void sdre_sil_options_usage(FILE *f);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_SIL_OPTIONS_H */
