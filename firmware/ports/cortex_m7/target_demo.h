/**
 * @file target_demo.h
 * @brief The computation the Cortex-M7 image runs, kept portable so that the same source built
 *        for the host gives the reference output:
 *         - the SDRE gain at the reference states (table generated from hydraulic_gains.csv),
 *           checked against the 60-digit gains;
 *         - the controller closing the loop on a small built-in model of the actuator (the
 *           paper's 0.04 m, 1 Hz sine), once with the paper's law and once in the tracking mode
 *           (SDRE_MODE_TRACKING).
 *
 * Output is line by line through a callback; doubles are printed as their IEEE-754 bit patterns
 * (16 hex digits, exact, no printf needed) next to a rounded decimal for people.
 */
#ifndef SDRE_TARGET_DEMO_H
#define SDRE_TARGET_DEMO_H

#include <stddef.h>
#include "sdre.h"

/** Receives one NUL-terminated line (with its '\n'). */
typedef void (*sdre_demo_emit)(void *ctx, const char *line);

/** One reference state and its 60-digit gain (generated table, reference_states.c). */
typedef struct sdre_demo_reference_row {
    double x[SDRE_MODEL_N]; /**< state (m/s, m, Pa, V/s, V) */
    double q;               /**< position weight */
    double r;               /**< input weight */
    int stabilizable;       /**< 1: status ok, K valid; 0: not_stabilizable */
    double K[SDRE_MODEL_N]; /**< 60-digit reference gain, rounded to double */
} sdre_demo_reference_row;

extern const sdre_demo_reference_row sdre_demo_reference_rows[];
extern const size_t sdre_demo_reference_row_count;

/** Largest e (README of the reference data) the self-check accepts: the structured route's
 *  tolerance of the golden tests (tests/golden). */
#define SDRE_DEMO_GAIN_E_MAX 1e-11

/** The reference of both closed-loop runs: the paper's sine. */
#define SDRE_DEMO_SINE_AMPLITUDE_M 0.04
#define SDRE_DEMO_SINE_FREQUENCY_HZ 1.0

/** Ticks of the paper-law run (1 s at 1 kHz) and the print interval of both runs. */
#define SDRE_DEMO_TICKS 1000u
#define SDRE_DEMO_PRINT_EVERY 20u

/** Tracking run: two periods of the sine (four turns); the error counts from 0.25 s on, as in
 *  the paper-law run: the start from rest against a reference already at 0.25 m/s dies out
 *  within 0.1 s. */
#define SDRE_DEMO_TRACKING_TICKS 2000u
#define SDRE_DEMO_TRACKING_SETTLE_S 0.25
/** The built-in plant is the controller's own model without noise, so it must meet the
 *  tracking goal of the simulated rig for this sine (tests/sim: 0.08 mm). What remains is made
 *  at the turns, where the model has no exact inverse: the spool crosses the dead band (the
 *  inverse's blend passes less flow than the motion needs) and the table sticks (the inverse
 *  smooths the friction's sign). */
#define SDRE_DEMO_TRACKING_LIMIT_M 8e-5

/**
 * @brief Gain at every reference row with the structured route, one "gain,..." line a row, then
 *        a "gain_summary,..." line.
 * @return rows whose status differs from the reference or whose e exceeds SDRE_DEMO_GAIN_E_MAX.
 */
unsigned sdre_demo_gain_rows(sdre_demo_emit emit, void *ctx);

/**
 * @brief Closed loop, controller against the built-in plant, "tick,..." lines every
 *        SDRE_DEMO_PRINT_EVERY ticks and a "loop_summary,..." line.
 * @return 0 when the controller initialised, never latched a fault and tracked within 0.02 m
 *         after the first 0.25 s; 1 otherwise.
 */
unsigned sdre_demo_closed_loop(sdre_demo_emit emit, void *ctx);

/**
 * @brief The same closed loop in the tracking mode (u = u_ff - K(x)(x - x_d), x_d and u_ff from
 *        the model inverse), SDRE_DEMO_TRACKING_TICKS ticks: "track_init,..." line, "track,..."
 *        lines every SDRE_DEMO_PRINT_EVERY ticks (the fields of the "tick" lines) and a
 *        "track_summary,..." line.
 * @return 0 when the controller initialised, never latched a fault and kept |y - y_d| within
 *         SDRE_DEMO_TRACKING_LIMIT_M from SDRE_DEMO_TRACKING_SETTLE_S on; 1 otherwise.
 */
unsigned sdre_demo_tracking_loop(sdre_demo_emit emit, void *ctx);

#endif /* SDRE_TARGET_DEMO_H */
