/**
 * @file sdre_sim_sil.h
 * @brief Software-in-the-loop run: the SDRE controller against the simulated rig, in lock-step,
 *        with the metrics of the paper's Figs. 2 and 4.
 */
#ifndef SDRE_SIM_SIL_H
#define SDRE_SIM_SIL_H

#include <stddef.h>
#include <stdint.h>
#include <stdbool.h>
#include "sdre_controller.h"
#include "sdre_sim_rig.h"
#include "sdre_sim_campaign.h"
#include "sdre_trajectory.h"
#include "sdre_protocol.h"
#include "sdre_excitation.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A reference trajectory from samples (time_s, position_m), linearly interpolated; velocity is
 *  the slope of the segment. Before the first sample and after the last the position is held
 *  and the velocity is 0. Caller-owned arrays. */
typedef struct sdre_sim_trajectory {
    const double *time_s;     /**< strictly increasing (s) */
    const double *position_m; /**< (m) */
    size_t count;             /**< >= 2 */
} sdre_sim_trajectory;

/** The reference of a run: a sine (paper) or a trajectory table. */
typedef struct sdre_sim_reference {
    bool use_trajectory;              /**< false: sine */
    sdre_sine sine;                   /**< y_d = offset + A sin(2 pi f t) */
    sdre_sim_trajectory trajectory;
    /** Trajectory only. false (the paper mode): the controller gets the linear interpolation
     *  and its slope, higher derivatives 0. true (the tracking mode): it gets the firmware's
     *  table smoother (sdre_trajectory.h) with five derivatives, the code a board runs; the
     *  metrics still compare with the linear interpolation. Set by
     *  sdre_sim_reference_smooth(). */
    bool smooth_trajectory;
    sdre_trajectory_smoother smoother; /**< of the trajectory, when smooth_trajectory */
    /** NULL, or a test protocol (sdre_protocol.h, caller-owned): then the reference is the
     *  protocol, six entries from sdre_protocol_eval() for the controller and for the metrics
     *  alike, and use_trajectory, sine and trajectory are ignored. */
    const sdre_protocol *protocol;
    /** NULL, or what sdre_sim_sil_run()'s metrics compare with instead of this reference (its
     *  sdre_sim_reference_target()) while the controller follows this one: the target of a
     *  corrected drive table (sdre-twr, tools/twr). Caller-owned. */
    const struct sdre_sim_reference *metrics_target;
} sdre_sim_reference;

/** @brief The sample period of a uniformly sampled trajectory: (t_last - t_0) / (count - 1) (s);
 *         NaN for fewer than two samples or NULL arrays. */
double sdre_sim_trajectory_sample_period(const sdre_sim_trajectory *tr);

/**
 * @brief Set @p ref up to give the controller its trajectory through the firmware's smoother of
 *        bandwidth @p bandwidth_hz (Hz), sampled at sdre_sim_trajectory_sample_period().
 * @return SDRE_OK (ref->smooth_trajectory set); SDRE_INVALID_INPUT for NULL, a reference
 *         without a trajectory, a table that is not uniformly sampled
 *         (sdre_trajectory_table_check()) or a bandwidth the smoother refuses for that sample
 *         period (sdre_trajectory_smoother_init()); @p ref is untouched then.
 */
sdre_status sdre_sim_reference_smooth(sdre_sim_reference *ref, double bandwidth_hz);

/** @brief The setpoint the controller gets from @p ref at @p time_s: the sine, the trajectory's
 *         linear interpolation, or (smooth_trajectory) the smoother's output, all six entries
 *         (NaN when the smoother refuses the time, which the controller latches as a setpoint
 *         fault); @p cursor (start at 0) speeds up monotone lookups. */
void sdre_sim_reference_eval(const sdre_sim_reference *ref, double time_s, size_t *cursor,
                             sdre_setpoint *sp);

/** @brief What the metrics compare with at @p time_s: the sine, or the trajectory's linear
 *         interpolation and its slope (higher derivatives 0) also when the controller gets the
 *         smoothed one, so that the smoothing is part of what is measured. @p cursor as for
 *         sdre_sim_reference_eval(). */
void sdre_sim_reference_target(const sdre_sim_reference *ref, double time_s, size_t *cursor,
                               sdre_setpoint *target);

/** Everything of one tick, for a log. */
typedef struct sdre_sim_tick {
    double time_s;                      /**< t_k (s) */
    sdre_setpoint setpoint;             /**< y_d, ydot_d: the reference the metrics compare with
                                             (sdre_sim_reference_target()) */
    sdre_setpoint demand;               /**< the setpoint the controller got
                                             (sdre_sim_reference_eval()); equal to setpoint but
                                             for a smoothed trajectory */
    double true_state[SDRE_MODEL_N];    /**< plant state at t_k */
    const sdre_tick_report *report;     /**< the controller's report of this tick */
    sdre_tick_outcome outcome;
    double valve_input_V;               /**< what the valve received over [t_k, t_k+1) */
    double specimen_force_N;            /**< true specimen force F_s at t_k (N), 0 without a
                                             specimen (sdre_sim_specimen.h) */
    int32_t protocol_block;             /**< block of the protocol the metrics compare with at
                                             t_k; -1 without a protocol, before and after it */
    int32_t protocol_cycle;             /**< cycle inside that block; -1 outside cycles */
    bool protocol_full_cycle;           /**< a cycle at the block's full amplitude, not a ramp
                                             cycle */
} sdre_sim_tick;

/** Called once per tick (may be NULL). */
typedef void (*sdre_sim_tick_fn)(void *user, const sdre_sim_tick *tick);

/** Run configuration. */
typedef struct sdre_sim_sil_config {
    sdre_controller_config controller;  /**< controller set-up (its own model) */
    sdre_sim_rig_config rig;            /**< plant and sensors (the plant's own parameters) */
    sdre_sim_reference reference;
    double duration_s;                  /**< simulated time (s) */
    double metrics_start_s;             /**< metrics use t >= this (s) */
    bool fault_campaign;                /**< run a fault campaign (sdre_sim_campaign.h) */
    uint64_t fault_campaign_seed;       /**< its seed */
    bool identification;                /**< the commissioning profile `excitation` drives the
                                             controller (setpoint and command offset) instead
                                             of the reference, which the metrics then ignore:
                                             they compare with the profile's setpoint */
    sdre_excitation_config excitation;  /**< the profile (sdre_excitation.h) */
} sdre_sim_sil_config;

/** Metrics over the window t >= metrics_start_s (error = true plant y - y_d). */
typedef struct sdre_sim_metrics {
    double max_abs_error_m;
    double rms_error_m;
    double p2p_error_m;         /**< (max y - min y) - (max y_d - min y_d) */
    bool has_sine_fit;          /**< amplitude and phase fitted (sine reference) */
    double amplitude_error_m;   /**< fitted amplitude of y minus that of y_d */
    double phase_lag_s;         /**< lag of y behind y_d at the reference frequency (s) */
    double max_abs_u_V;         /**< command written */
    double max_abs_position_m;  /**< true |y| */
    double max_abs_u_run_V;     /**< over the whole run */
    double max_abs_position_run_m; /**< over the whole run */
    double peak_reference_speed_m_s; /**< max |ydot_d| over the run */
    uint32_t gain_holds;        /**< controller ticks with a held gain (whole run) */
    uint32_t fault_ticks;       /**< controller ticks in the safe state (whole run) */
    uint32_t saturated_ticks;   /**< controller ticks whose command was at a DAC limit
                                     (whole run) */
    uint32_t faults;            /**< latched fault bits at the end */
    uint32_t ticks;             /**< ticks run */
    uint32_t window_ticks;      /**< ticks inside the metrics window */
    double first_fault_s;       /**< time of the first tick that ended with a fault latched
                                     (s); NaN when none did */
    uint32_t faults_seen;       /**< every fault bit latched at some tick of the run (resets
                                     included) */
    uint32_t nonfinite_commands; /**< commands the rig received that were not finite */
    double sim_seconds;         /**< simulated time (s) */
    double wall_seconds;        /**< host time of the run (s), filled by the caller's clock */
} sdre_sim_metrics;

/** How a run ended. */
typedef enum sdre_sim_sil_outcome {
    SDRE_SIM_SIL_COMPLETED = 0,    /**< all ticks ran, everything finite */
    SDRE_SIM_SIL_BAD_CONFIG = 1,   /**< controller or rig refused the configuration */
    SDRE_SIM_SIL_NONFINITE = 2     /**< plant state or controller output went non-finite */
} sdre_sim_sil_outcome;

/** Working memory of a run (about 20 KiB, the controller with its gain workspaces: keep it off
 *  small stacks). */
typedef struct sdre_sim_sil {
    sdre_controller controller;
    sdre_sim_rig rig;
    sdre_status init_status;           /**< of sdre_controller_init() */
    sdre_sim_campaign campaign;        /**< the fault campaign and its results */
    sdre_excitation excitation;        /**< the commissioning profile's state (identification) */
} sdre_sim_sil;

/**
 * @brief Run @p cfg to the end (or to the first non-finite value), calling @p on_tick each tick.
 * @param[out] metrics filled on every outcome (as far as the run got; wall_seconds = 0).
 */
sdre_sim_sil_outcome sdre_sim_sil_run(const sdre_sim_sil_config *cfg, sdre_sim_sil *work,
                                      sdre_sim_tick_fn on_tick, void *user,
                                      sdre_sim_metrics *metrics);

/** @brief Paper set-up: controller and rig defaults, 0.04 m 1 Hz sine, 5 s, metrics after 1 s. */
void sdre_sim_sil_config_paper(sdre_sim_sil_config *cfg);

/** @brief Whether the run keeps the robustness bound: finite, inside the stroke, and
 *         max error <= peak reference speed x 45 ms + 1 mm. */
bool sdre_sim_metrics_within_bound(const sdre_sim_metrics *m, double stroke_m);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_SIM_SIL_H */
