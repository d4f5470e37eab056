/**
 * @file sdre_protocol.h
 * @brief Test protocols: a sequence of blocks (sine cycles, triangle cycles, holds, moves)
 *        evaluated in real time into the reference y_d(t) with its derivatives of order 0..5,
 *        and where in the protocol t lies (block, cycle, full or ramp cycle).
 *
 * Every block starts and ends at rest: derivatives 1..5 are exactly 0 at both ends, so the
 * reference is C^5 across every boundary whatever the blocks. Inside a block it is smooth and its
 * derivatives are bounded by the block's fields (no step reaches the tracking law's inverse).
 *
 * Smooth step. S(x) = 462 x^6 - 1980 x^7 + 3465 x^8 - 3080 x^9 + 1386 x^10 - 252 x^11 on [0, 1]
 * (the regularised incomplete beta function I_x(6, 6)): S(0) = 0, S(1) = 1, derivatives 1..5
 * zero at both ends, S(x) + S(1 - x) = 1. Its antiderivative is S_int(x), S_int(1) = 1/2.
 *
 * Blocks (c: the position where the block starts, tau: time since the block's start):
 * - SINE: y = c + A e(tau) sin(2 pi tau / T): ramp_cycles R of ramp-in, cycles N at full
 *   amplitude, R of ramp-out; e = S(tau / (R T)) rising, 1, then falling as its mirror image.
 *   T = 1/frequency_hz, or 2 pi A / peak_velocity_m_s.
 * - TRIANGLE: the same envelope around a rounded triangle wave of amplitude A: constant speed V
 *   between the turns; each turn at +A and -A reverses the velocity along V (1 - 2 S) over
 *   transition_s. V = A / (T/4 - 2 S_int(1/2) transition_s), so the turns reach +A and -A
 *   exactly; from a peak speed V, T = 4 (A/V + 2 S_int(1/2) transition_s). Needs
 *   transition_s <= T/2 (turns do not overlap).
 * - HOLD: y = c for duration_s.
 * - MOVE: from c to target_m: speeds up along V S over transition_s, cruises at V, slows down
 *   over transition_s; V = peak_velocity_m_s, lowered to |target_m - c| / transition_s for a
 *   move too short to reach it. Duration |target_m - c| / V + transition_s (0 when
 *   target_m = c: the block is skipped).
 * A cycle block lasts (N + 2 R) T; its cycles are numbered 0..N + 2R - 1 from its start, cycles
 * R..R + N - 1 are the full ones.
 *
 * Cost of one evaluation: a search over at most SDRE_PROTOCOL_MAX_BLOCKS start times, one sin
 * and one cos, two degree-12 polynomial jets.
 */
#ifndef SDRE_PROTOCOL_H
#define SDRE_PROTOCOL_H

#include <stddef.h>
#include <stdint.h>
#include <stdbool.h>
#include "sdre_status.h"
#include "sdre_trajectory.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Most blocks in one protocol (the caller-owned arrays have this size). */
#define SDRE_PROTOCOL_MAX_BLOCKS 64u
/** Most cycles (N + 2 R) in one cycle block. */
#define SDRE_PROTOCOL_MAX_CYCLES 100000u

/** What a block does (fields it reads in sdre_protocol_block). */
typedef enum sdre_protocol_kind {
    SDRE_PROTOCOL_HOLD = 0,     /**< duration_s */
    SDRE_PROTOCOL_MOVE = 1,     /**< target_m, peak_velocity_m_s, transition_s */
    SDRE_PROTOCOL_SINE = 2,     /**< amplitude_m, frequency_hz or peak_velocity_m_s, cycles,
                                     ramp_cycles */
    SDRE_PROTOCOL_TRIANGLE = 3  /**< as SINE, and transition_s (the turns) */
} sdre_protocol_kind;

/** One block. Fields a kind does not read are ignored. */
typedef struct sdre_protocol_block {
    sdre_protocol_kind kind;
    double amplitude_m;       /**< SINE, TRIANGLE: (m), > 0 */
    double frequency_hz;      /**< SINE, TRIANGLE: (Hz), > 0; or 0 to set the period from
                                   peak_velocity_m_s */
    double peak_velocity_m_s; /**< SINE, TRIANGLE with frequency_hz 0: peak speed (m/s), > 0,
                                   else 0; MOVE: cruise speed (m/s), > 0 */
    uint32_t cycles;          /**< SINE, TRIANGLE: cycles at full amplitude, >= 0 */
    uint32_t ramp_cycles;     /**< SINE, TRIANGLE: cycles of ramp-in and again of ramp-out, >= 1;
                                   cycles + 2 ramp_cycles <= SDRE_PROTOCOL_MAX_CYCLES */
    double transition_s;      /**< TRIANGLE: duration of each turn (s); MOVE: of speeding up and
                                   again of slowing down (s); > 0 */
    double duration_s;        /**< HOLD: (s), >= 0 */
    double target_m;          /**< MOVE: position to go to (m) */
} sdre_protocol_block;

/** A checked protocol; caller-owned, filled by sdre_protocol_init(). */
typedef struct sdre_protocol {
    sdre_protocol_block block[SDRE_PROTOCOL_MAX_BLOCKS];
    double start_s[SDRE_PROTOCOL_MAX_BLOCKS + 1u];  /**< block i runs over
                                                         [start_s[i], start_s[i + 1]) (s);
                                                         start_s[0] = 0, start_s[count] the end */
    double start_m[SDRE_PROTOCOL_MAX_BLOCKS + 1u];  /**< position at the start of block i (m);
                                                         start_m[count] the final position */
    double period_s[SDRE_PROTOCOL_MAX_BLOCKS];      /**< cycle blocks: T (s) */
    double speed_m_s[SDRE_PROTOCOL_MAX_BLOCKS];     /**< TRIANGLE: V per metre of amplitude
                                                         (1/s); MOVE: signed cruise speed (m/s) */
    size_t count;                                   /**< blocks */
    double min_position_m;                          /**< lowest position the protocol reaches */
    double max_position_m;                          /**< highest */
    bool ready;                                     /**< set by a successful init */
} sdre_protocol;

/** Where a time lies in a protocol. */
typedef struct sdre_protocol_where {
    int32_t block;   /**< block index; -1 before the start and from the end on */
    int32_t cycle;   /**< cycle index inside a cycle block (ramp cycles included); -1 outside */
    bool full_cycle; /**< the cycle is at the block's full amplitude (not a ramp cycle) */
} sdre_protocol_where;

/**
 * @brief Check one block's fields for its kind (the rules of sdre_protocol_block).
 * @return SDRE_OK; SDRE_INVALID_INPUT for NULL, an unknown kind, a non-finite field it reads or
 *         one out of its range (for TRIANGLE also transition_s > T/2).
 */
sdre_status sdre_protocol_block_check(const sdre_protocol_block *block);

/**
 * @brief Check @p count blocks, copy them into @p protocol and lay them out in time from t = 0,
 *        the first starting at @p start_position_m.
 * @param[out] bad_block index of the first block refused (may be NULL); @p count when the
 *             count itself or the protocol as a whole (a time or position that overflows) is.
 * @return SDRE_OK; SDRE_INVALID_INPUT for NULL @p protocol or @p blocks, @p count 0 or above
 *         SDRE_PROTOCOL_MAX_BLOCKS, a non-finite start position, a block that fails
 *         sdre_protocol_block_check() or an end time or position that is not finite;
 *         @p protocol is untouched then.
 */
sdre_status sdre_protocol_init(sdre_protocol *protocol, const sdre_protocol_block *blocks,
                               size_t count, double start_position_m, size_t *bad_block);

/**
 * @brief The reference and its derivatives of order 0..5 at @p time_s, and where it lies. Before
 *        0 the start position, from the end on the final one, at rest.
 * @return SDRE_OK; SDRE_INVALID_INPUT for NULL, a protocol not initialised, a non-finite time
 *         or a result that overflows; @p ref and @p where are untouched then.
 */
sdre_status sdre_protocol_eval(const sdre_protocol *protocol, double time_s,
                               sdre_flat_reference *ref, sdre_protocol_where *where);

/** Blocks of the qualification sequence. */
#define SDRE_PROTOCOL_QUALIFICATION_BLOCKS 9u
/** Fewest cycles at 0.75 D (ASCE 7-16 17.8.2.2: 30 S_M1 / (S_MS B_M D_M), at least 10). */
#define SDRE_PROTOCOL_QUALIFICATION_MIN_FINAL_CYCLES 10u
/** The pause between its cycle blocks, in periods T_M. */
#define SDRE_PROTOCOL_QUALIFICATION_PAUSE_PERIODS 0.5

/**
 * @brief The isolator qualification sequence in the style of ASCE 7-16 17.8.2.2, sines at the
 *        frequency 1/T_M around the start position: 3 full cycles at each of 0.25, 0.5, 0.67
 *        and 1.0 D, then @p final_cycles at 0.75 D; every sine with one ramp-in and one
 *        ramp-out cycle, a hold of SDRE_PROTOCOL_QUALIFICATION_PAUSE_PERIODS T_M between them.
 * @param[out] blocks SDRE_PROTOCOL_QUALIFICATION_BLOCKS blocks: sine, hold, sine, hold, sine,
 *             hold, sine, hold, sine.
 * @return SDRE_OK; SDRE_INVALID_INPUT for NULL, @p displacement_m or @p period_s not finite or
 *         <= 0, or @p final_cycles outside SDRE_PROTOCOL_QUALIFICATION_MIN_FINAL_CYCLES..
 *         SDRE_PROTOCOL_MAX_CYCLES - 2; @p blocks is untouched then.
 */
sdre_status sdre_protocol_qualification(double displacement_m, double period_s,
                                        uint32_t final_cycles, sdre_protocol_block *blocks);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_PROTOCOL_H */
