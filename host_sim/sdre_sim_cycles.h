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
 * The measured force of sdre-sil's test results is the controller's real-time estimate; a
 * second one, computed after the run from the recorded position and pressures
 * (sdre_sim_offline_force(), sdre_sim_cycles_finish_offline()), is analysed beside it
 * (sdre_sim_cycle_result.offline).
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
    double force_N;           /**< measured specimen force (N); in sdre-sil the controller's
                                   real-time estimate */
    double offline_force_N;   /**< the post-processed estimate (N, sdre_sim_offline_force()),
                                   analysed beside (NaN: none) */
    double true_position_m;   /**< the plant's displacement (m) */
    double true_force_N;      /**< the specimen's true force (N) */
} sdre_sim_cycle_sample;

/** What the offline force estimate knows of the actuator: the controller's model. */
typedef struct sdre_sim_offline_model {
    double piston_area_m2;    /**< A_p (m^2) */
    double mass_kg;           /**< moving mass m (kg) */
    double viscous_Ns_m;      /**< sigma (N s/m) */
    double friction_N;        /**< F_c + mu N (N) */
    double stick_speed_m_s;   /**< below it the rod is taken as stuck (m/s; the firmware
                                   observer's stick band) */
} sdre_sim_offline_model;

/**
 * @brief The specimen force of a whole recorded run, computed after it (non-causally, as a lab
 *        post-processes the recorded channels) from the measured position y and the measured
 *        load pressure p = P_A - P_B with the actuator's model only:
 *          F = S_h[A_p p - F_f sgn(v)] - m a - sigma v
 *        v and a the slope and curvature of a centred quadratic least-squares fit
 *        (Savitzky-Golay) of y over 2 @p half_width + 1 ticks, S_h the same fit's value applied
 *        to the drive force A_p p - F_f sgn(v): zero phase, and no lag between the terms. Where
 *        |v| < stick_speed_m_s the rod's friction is unknown (static, anywhere in [-F_f, F_f]),
 *        so there the drive force is replaced, before S_h, by the straight line between its
 *        means over the @p stick_side ticks just before and just after that interval (one side
 *        when the other is outside the record). Near the record's ends the window is
 *        shortened symmetrically (the first and last tick: the drive force itself).
 * @param position_m   n measured positions y (m), one per tick.
 * @param load_pressure_Pa n measured P_A - P_B (Pa).
 * @param tick_s       the sample period (s).
 * @param half_width   h of the fit's window (ticks; 0: no smoothing, v = a = 0).
 * @param stick_side   ticks averaged either side of a stick interval (at least 1).
 * @param m            the actuator's model.
 * @param work         2 n doubles of scratch space.
 * @param[out] force_N n forces F (N); untouched on every status but SDRE_OK.
 * @return SDRE_OK; SDRE_INVALID_INPUT for a NULL pointer, n < 3, tick_s not positive and
 *         finite, stick_side 0, a model figure not finite or negative, or a stick speed not
 *         positive.
 */
sdre_status sdre_sim_offline_force(const double *position_m, const double *load_pressure_Pa,
                                   size_t n, double tick_s, size_t half_width,
                                   size_t stick_side, const sdre_sim_offline_model *m,
                                   double *work, double *force_N);

/** Half-width of sdre_sim_offline_force()'s window that sdre-sil uses (ticks; at 1 kHz a
 *  41 ms window: the pressure noise, ~470 N a sample on A_p p, averages out while the
 *  lead-rubber bearing's loop stays within 1.5 % in k_eff, docs/isolator-tests.md). */
#define SDRE_SIM_OFFLINE_HALF_WIDTH 20u

/** The ticks either side of a stick that sdre-sil averages (5 ms at 1 kHz: close to the stick,
 *  where the friction pendulum's force still changes fast). */
#define SDRE_SIM_OFFLINE_STICK_SIDE 5u

/** One full cycle's results. */
typedef struct sdre_sim_cycle_result {
    int32_t block;            /**< protocol block */
    int32_t cycle;            /**< cycle inside the block */
    size_t samples;           /**< ticks of the cycle */
    double start_s;           /**< its first tick (s) */
    double end_s;             /**< its last tick (s) */
    sdre_sim_loop measured;   /**< from the measured position and force (sdre-sil: the
                                   controller's estimate) */
    sdre_sim_loop truth;      /**< from the true position and force */
    sdre_sim_loop offline;    /**< from the measured position and the offline estimate
                                   (NaN without one; not part of status) */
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
    double *true_force_N;             /**< and true F (N), */
    double *offline_force_N;          /**< the offline estimate (N) */
    size_t capacity;                  /**< samples each of the five holds */
    size_t count;                     /**< samples of the cycle in progress */
    sdre_sim_cycle_sample first;      /**< its first sample */
    double last_time_s;               /**< its last sample's time (s) */
    sdre_sim_cycle_result *results;   /**< the full cycles closed so far */
    size_t result_count;
    size_t result_capacity;
    sdre_sim_block_summary *blocks;   /**< after sdre_sim_cycles_finish() */
    size_t block_count;
    bool out_of_memory;               /**< a sample or a result was dropped */
    sdre_sim_cycle_sample *run;       /**< sdre_sim_cycles_record(): the whole run's ticks */
    double *run_pressure_Pa;          /**< and their measured P_A - P_B (Pa) */
    size_t run_count;
    size_t run_capacity;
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

/**
 * @brief Keep one tick of a protocol (its offline_force_N is not used) with its measured load pressure
 *        P_A - P_B (Pa), for sdre_sim_cycles_finish_offline(). Ticks outside a protocol
 *        (block < 0) are not kept; those kept must follow each other (a protocol's ticks do).
 * @return false when memory ran out (the tick is dropped, c->out_of_memory set); true
 *         otherwise.
 */
bool sdre_sim_cycles_record(sdre_sim_cycles *c, const sdre_sim_cycle_sample *s,
                            double load_pressure_Pa);

/**
 * @brief The recorded run's offline force (sdre_sim_offline_force() with
 *        SDRE_SIM_OFFLINE_HALF_WIDTH and SDRE_SIM_OFFLINE_STICK_SIDE) as each tick's
 *        offline_force_N,
 *        then every tick through sdre_sim_cycles_add() and sdre_sim_cycles_finish(). Fewer
 *        than 3 ticks: no cycle (the collector's results are then those of no run).
 * @return false when memory ran out (c->out_of_memory set) or the model or tick_s was refused
 *         (the cycles are still analysed from the samples' force_N, with offline_force_N NaN:
 *         the offline figures NaN, null in the JSON); true otherwise.
 */
bool sdre_sim_cycles_finish_offline(sdre_sim_cycles *c, const sdre_sim_offline_model *m,
                                    double tick_s);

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
