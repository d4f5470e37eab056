/**
 * @file sdre_sim_cycles.h
 * @brief The results of an isolator test: per full cycle of a protocol the force-displacement
 *        loop's effective stiffness, dissipated energy, equivalent damping and characteristic
 *        strength, from the measured signals and from the true ones, and per block their means
 *        and cycle-to-cycle variation.
 *
 * Definitions (EN 15129 / ASCE 7 ch. 17, F the force the specimen exerts on the rod, d its
 * displacement):
 *   k_eff = (F+ - F-) / (d+ - d-)      F+, F- the forces at the extreme displacements d+, d-
 *   E     = closed-contour integral of F dd over the cycle (trapezoids, the last sample joined
 *           to the first): the energy dissipated in the cycle (J)
 *   xi_eq = E / (2 pi k_eff d^2),  d = (d+ - d-) / 2
 *   Q     = (F at the upward zero crossings of d - F at the downward ones) / 2: the loop's
 *           intercept at zero displacement, the characteristic strength
 * With extreme_samples = w > 1 an extreme is the mean of (d, F) over the w samples ending at the
 * sample of extreme displacement (the approach, i.e. the loading branch): a noisy force is then
 * averaged where the loop is nearly flat in d, without mixing in the unloading branch; and that
 * sample is the extreme of d's centred mean over 4 w - 3 samples, so that the displacement's
 * noise moves it less (near a peak the force changes fast with time: on the unloading branch,
 * or by the viscous part).
 */
#ifndef SDRE_SIM_CYCLES_H
#define SDRE_SIM_CYCLES_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include "sdre_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The part of a cycle's samples that sdre-sil averages at each extreme (20 samples of a 2 s
 *  cycle at 1 kHz): over 1 % of a sine period the displacement moves by under 0.2 % of the
 *  amplitude, and the force estimate's noise and its error near the reversal average out
 *  (docs/isolator-tests.md: 1.0-1.4 % worst k_eff difference on the qualification sequence
 *  against 1.4-2.2 % for 1 or 5 samples). */
#define SDRE_SIM_CYCLES_EXTREME_FRACTION 0.01

/** One loop's figures. NaN where the loop does not define them. */
typedef struct sdre_sim_loop {
    double d_plus_m;      /**< largest displacement (m; with extreme_samples > 1 the mean
                               over the samples averaged there) */
    double d_minus_m;     /**< smallest displacement (m; the same) */
    double f_plus_N;      /**< force at d_plus_m (N) */
    double f_minus_N;     /**< force at d_minus_m (N) */
    double k_eff_N_m;     /**< effective stiffness (N/m) */
    double energy_J;      /**< energy dissipated over the cycle (J) */
    double xi_eq;         /**< equivalent viscous damping ratio (-) */
    double strength_N;    /**< characteristic strength (N); NaN without an upward and a
                               downward zero crossing */
} sdre_sim_loop;

/**
 * @brief The figures of the closed loop (@p d_m[i], @p force_N[i]), i < @p n, samples in the
 *        order of traversal (see the file comment).
 * @param extreme_samples samples averaged at each extreme (1: the force at the extreme sample).
 * @param[out] loop every field NaN on every status but SDRE_OK.
 * @return SDRE_OK; SDRE_INVALID_INPUT for NULL pointers, n < 4, extreme_samples 0 or above n/4,
 *         a non-finite sample, or no displacement range (d+ <= d-).
 */
sdre_status sdre_sim_loop_analyze(const double *d_m, const double *force_N, size_t n,
                                  size_t extreme_samples, sdre_sim_loop *loop);

/** One tick as the cycle analysis sees it. */
typedef struct sdre_sim_cycle_sample {
    double time_s;            /**< t_k (s) */
    int32_t block;            /**< protocol block, -1 outside a protocol */
    int32_t cycle;            /**< cycle inside the block, -1 outside cycles */
    bool full_cycle;          /**< the cycle is at the block's full amplitude */
    double position_m;        /**< measured displacement (m) */
    double force_N;           /**< measured (estimated) specimen force (N) */
    double true_position_m;   /**< the plant's displacement (m) */
    double true_force_N;      /**< the specimen's true force (N) */
} sdre_sim_cycle_sample;

/** One full cycle's results. */
typedef struct sdre_sim_cycle_result {
    int32_t block;            /**< protocol block */
    int32_t cycle;            /**< cycle inside the block */
    size_t samples;           /**< ticks of the cycle */
    double start_s;           /**< its first tick (s) */
    double end_s;             /**< its last tick (s) */
    sdre_sim_loop measured;   /**< from the measured position and the force estimate */
    sdre_sim_loop truth;      /**< from the true position and force */
    sdre_status status;       /**< sdre_sim_loop_analyze() on the measured loop (then on the
                                   true one when that was SDRE_OK) */
} sdre_sim_cycle_result;

/** A figure over a block's cycles. */
typedef struct sdre_sim_cycle_stat {
    double mean;              /**< mean over the block's analysed cycles */
    double variation;         /**< (max - min) / |mean|, the cycle-to-cycle variation (-) */
} sdre_sim_cycle_stat;

/** One block's summary, over its cycles whose status is SDRE_OK. */
typedef struct sdre_sim_block_summary {
    int32_t block;
    size_t cycles;                    /**< analysed cycles (status SDRE_OK) */
    double amplitude_m;               /**< mean (d+ - d-)/2 of the measured loops (m) */
    sdre_sim_cycle_stat k_eff_N_m;    /**< measured */
    sdre_sim_cycle_stat xi_eq;        /**< measured */
    sdre_sim_cycle_stat energy_J;     /**< measured */
    sdre_sim_cycle_stat strength_N;   /**< measured */
    sdre_sim_cycle_stat k_eff_true_N_m;
    sdre_sim_cycle_stat xi_eq_true;
    sdre_sim_cycle_stat energy_true_J;
    sdre_sim_cycle_stat strength_true_N;
    double max_k_eff_difference;      /**< max |k_eff - k_eff_true| / k_eff_true (-) */
    double max_xi_eq_difference;      /**< max |xi_eq - xi_eq_true| / xi_eq_true (-) */
} sdre_sim_block_summary;

/** The collector: the samples of the cycle in progress, the results so far. Heap-allocated
 *  buffers (host code); sdre_sim_cycles_free() releases them. */
typedef struct sdre_sim_cycles {
    double extreme_fraction;          /**< samples averaged at each extreme, as a part of the
                                           cycle's (at least 1, at most a quarter) */
    double *position_m;               /**< the cycle in progress: measured d (m), */
    double *force_N;                  /**< measured F (N), */
    double *true_position_m;          /**< true d (m) */
    double *true_force_N;             /**< and true F (N) */
    size_t capacity;                  /**< samples each of the four holds */
    size_t count;                     /**< samples of the cycle in progress */
    sdre_sim_cycle_sample first;      /**< its first sample */
    double last_time_s;               /**< its last sample's time (s) */
    sdre_sim_cycle_result *results;   /**< the full cycles closed so far */
    size_t result_count;
    size_t result_capacity;
    sdre_sim_block_summary *blocks;   /**< after sdre_sim_cycles_finish() */
    size_t block_count;
    bool out_of_memory;               /**< a sample or a result was dropped */
} sdre_sim_cycles;

/** @brief An empty collector averaging round(@p extreme_fraction x the cycle's samples) at each
 *         extreme, at least 1 and at most a quarter of them (0: the single extreme sample). */
void sdre_sim_cycles_init(sdre_sim_cycles *c, double extreme_fraction);

/**
 * @brief Add one tick. Samples of a full cycle (block >= 0, cycle >= 0, full_cycle) are kept;
 *        a change of (block, cycle), or a sample outside full cycles, closes the cycle in
 *        progress and analyses it.
 * @return false when memory ran out (the sample or the closed cycle is dropped,
 *         c->out_of_memory set); true otherwise.
 */
bool sdre_sim_cycles_add(sdre_sim_cycles *c, const sdre_sim_cycle_sample *s);

/** @brief Close the cycle in progress and compute the block summaries (blocks in the order
 *         they first appear). */
void sdre_sim_cycles_finish(sdre_sim_cycles *c);

/** @brief Release the buffers; @p c is empty afterwards (init again to reuse it). */
void sdre_sim_cycles_free(sdre_sim_cycles *c);

/** @brief The members `"cycles": [...], "blocks": [...]` of a JSON object (no braces, no
 *         trailing comma or newline), one object per cycle and per block, indented by two
 *         spaces; non-finite numbers as null. */
void sdre_sim_cycles_write_json(FILE *f, const sdre_sim_cycles *c);

/** @brief The cycles as CSV with a header line, one row per cycle (the JSON's cycle keys). */
void sdre_sim_cycles_write_csv(FILE *f, const sdre_sim_cycles *c);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_SIM_CYCLES_H */
