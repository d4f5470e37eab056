/**
 * @file sdre_excitation.h
 * @brief Commissioning: the identification profile a rig runs under the paper's law, segment by
 *        segment, with per-segment limits (docs/identification.md).
 *
 * Each tick, before sdre_controller_step(): sdre_excitation_reference() gives the setpoint and
 * the command offset (sdre_controller_set_command_offset()); after it,
 * sdre_excitation_check() compares the estimated state with the segment's limits and aborts
 * the profile on the first violation or controller fault. Segments:
 *   POSITION_CHIRP  y_d = y0 + a(t) sin(phi(t)), logarithmic sweep f_start..f_end; a is the
 *                   amplitude, capped at speed_m_s / (2 pi f) (so the setpoint's peak speed
 *                   stays below speed_m_s), faded in and out over cfg.taper_s;
 *   POSITION_RAMP   triangle around y0 of the amplitude at +/- speed_m_s: slow crossings of the
 *                   valve's dead band in both directions; with f_start_hz > 0 a command-offset
 *                   sweep of sweep_amplitude_V rides on it (accelerations without a reversal
 *                   of the motion);
 *   COMMAND_CHIRP   y_d = y0 held by the position loop, the command offset a(t) sin(phi(t)) V
 *                   (amplitude in V, no cap): the valve's own dynamics.
 * Before cfg.start_s the profile holds y0; once done it holds y0 with no offset; once aborted
 * it returns no setpoint (the controller holds the measured position) and no offset.
 */
#ifndef SDRE_EXCITATION_H
#define SDRE_EXCITATION_H

#include <stdint.h>
#include "sdre_status.h"
#include "sdre_controller.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Most segments of a profile. */
#define SDRE_EXCITATION_MAX_SEGMENTS 12u

/** What a segment does. */
typedef enum sdre_excitation_kind {
    SDRE_EXCITATION_POSITION_CHIRP = 0, /**< position sweep around y0 */
    SDRE_EXCITATION_POSITION_RAMP = 1,  /**< triangle around y0 at constant speed */
    SDRE_EXCITATION_COMMAND_CHIRP = 2   /**< command-offset sweep, position held at y0 */
} sdre_excitation_kind;

/** One segment and its limits (each checked on the estimated state, all must be > 0). */
typedef struct sdre_excitation_segment {
    sdre_excitation_kind kind;
    double duration_s;           /**< (s, > 0) */
    double amplitude;            /**< m for the position segments, V for the command chirp */
    double speed_m_s;            /**< ramp speed; position chirp: setpoint speed cap (m/s) */
    double f_start_hz;           /**< chirps: first frequency (Hz, > 0); ramps: 0 or that of
                                      the superimposed sweep */
    double f_end_hz;             /**< chirps: last frequency (Hz, >= f_start_hz) */
    double sweep_amplitude_V;    /**< ramp with f_start_hz > 0: its command sweep (V, > 0) */
    double max_excursion_m;      /**< limit on |y - y0| (m) */
    double max_speed_m_s;        /**< limit on |ydot| (m/s) */
    double max_load_pressure_Pa; /**< limit on |P_L| (Pa) */
} sdre_excitation_segment;

/** A profile. */
typedef struct sdre_excitation_config {
    double working_point_m; /**< y0 (m) */
    double start_s;         /**< the first segment starts here (s, >= 0) */
    double taper_s;         /**< chirps fade in and out over this (s, >= 0, <= half a chirp) */
    uint32_t segment_count; /**< 1 .. SDRE_EXCITATION_MAX_SEGMENTS */
    sdre_excitation_segment segment[SDRE_EXCITATION_MAX_SEGMENTS];
} sdre_excitation_config;

/* Why a profile was aborted (sdre_excitation::abort_reason, bits). */
#define SDRE_EXCITATION_LIMIT_EXCURSION 1u  /**< |y - y0| above the segment's limit */
#define SDRE_EXCITATION_LIMIT_SPEED 2u      /**< |ydot| above it */
#define SDRE_EXCITATION_LIMIT_PRESSURE 4u   /**< |P_L| above it */
#define SDRE_EXCITATION_CONTROLLER_FAULT 8u /**< the controller latched a fault */

/** Where a profile is. */
typedef enum sdre_excitation_phase {
    SDRE_EXCITATION_WAITING = 0, /**< before cfg.start_s */
    SDRE_EXCITATION_RUNNING = 1, /**< in segment sdre_excitation::segment */
    SDRE_EXCITATION_DONE = 2,    /**< every segment ran */
    SDRE_EXCITATION_ABORTED = 3  /**< a limit or a fault stopped it */
} sdre_excitation_phase;

/** Profile state. Caller-owned; treat the fields as read-only. */
typedef struct sdre_excitation {
    sdre_excitation_config cfg;
    sdre_excitation_phase phase;
    uint32_t segment;       /**< current segment; on abort the one that was running */
    double segment_start_s; /**< its start time (s) */
    uint32_t abort_reason;  /**< SDRE_EXCITATION_* bits: why the profile ended early (0 otherwise) */
    sdre_setpoint sp;       /**< the last setpoint handed out */
} sdre_excitation;

/** @brief The commissioning profile of docs/identification.md around y0 = 0: two position
 *         chirps, dead-band ramps at four speeds, a command chirp, a ramp with a command sweep
 *         on it and a command chirp across the hydraulic resonance (118.25 s after a 1 s
 *         hold). */
void sdre_excitation_config_default(sdre_excitation_config *cfg);

/** @brief End time of the profile: start_s plus every segment's duration (s); NaN for NULL. */
double sdre_excitation_end_s(const sdre_excitation_config *cfg);

/**
 * @brief Copy @p cfg into @p e and wait for its start.
 * @return SDRE_OK; SDRE_INVALID_INPUT for NULL, a segment count outside
 *         1..SDRE_EXCITATION_MAX_SEGMENTS, an unknown kind, a value not finite, a duration,
 *         amplitude or limit not > 0, a ramp speed (or a ramp's sweep amplitude) not > 0, a
 *         chirp speed cap < 0, chirp
 *         (or a ramp's sweep) frequencies not 0 < f_start <= f_end, a negative start or taper,
 *         or a taper longer than half a chirp; @p e is untouched then.
 */
sdre_status sdre_excitation_init(sdre_excitation *e, const sdre_excitation_config *cfg);

/**
 * @brief The reference of the tick at @p time_s (advancing the segments).
 * @param[out] command_offset_V the command offset of the tick (V; 0 but in a command chirp).
 * @return the setpoint (inside @p e); NULL when aborted (hold the measured position) or when
 *         @p e or @p command_offset_V is NULL.
 */
const sdre_setpoint *sdre_excitation_reference(sdre_excitation *e, double time_s,
                                               double *command_offset_V);

/**
 * @brief Supervise the tick that just ran: while running, abort on a latched controller fault
 *        or when the estimated state of @p report exceeds a limit of the current segment.
 * @return the phase after the check (SDRE_EXCITATION_ABORTED also for a NULL argument).
 */
sdre_excitation_phase sdre_excitation_check(sdre_excitation *e, const sdre_tick_report *report);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_EXCITATION_H */
