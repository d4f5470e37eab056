/**
 * @file sdre_adaptation.h
 * @brief Adaptation of the tracking mode: least-squares estimates of the valve's two flow gains,
 *        its dead-band edges and its gain from the rig's own measurements, for the model inverse
 *        (docs/tracking.md section 5).
 *
 * The orifice law of the model, Q_L = k_q (ve - v_edge) sqrt(P_s - |P_L|) outside the dead
 * band, is a static relation between measured quantities: the load flow Q_L = A_p ydot (the
 * compressibility term V_0/(2 beta) dP_L/dt is below 0.1 % of it on the rig's motions), the spool
 * position ve (LVDT) and the load pressure P_L, linear in k_q and k_q v_edge: each side's pair is
 * fitted by recursive least squares with exponential forgetting, Q_L = k_q (ve s) +
 * (k_q v_edge)(-s), s = sqrt(P_s - |P_L|), over ticks where the spool is well outside the dead
 * band and the command is not at a DAC limit (the freeze), after a start-up time, bounded to a
 * band around the model's values, and blended in from the model's value over blend_in_s of
 * updates (a sudden replacement would step u_ff). The estimate is not a gradient on the tracking error: its error does not drive its own
 * update, and with a time constant far above the loop's (1 s against tens of ms) the loop sees a
 * slowly varying feed-forward scale.
 */
#ifndef SDRE_ADAPTATION_H
#define SDRE_ADAPTATION_H

#include <stdbool.h>
#include <stdint.h>
#include "sdre_status.h"
#include "sdre_model.h"
#include "sdre_estimator.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Settings of the flow-gain adaptation. */
typedef struct sdre_adaptation_config {
    bool enabled;                /**< adapt (default true in the tracking mode) */
    double time_constant_s;      /**< forgetting time of the least squares (s), > 0; default 1 */
    double start_after_s;        /**< no update before this much time of valid ticks (s), >= 0;
                                      default 0.5: the filters and the loop settle first */
    double min_opening_V;        /**< |ve - v_edge| below this is not used (V), > 0; default 0.3:
                                      clear of the dead band's blend and of spool noise */
    double min_weight;           /**< excitation an estimate needs before it is used, in
                                      seconds of samples: sum(s^2) above this times P_s / tick
                                      for the flow fit, sum(u_f^2) above this times
                                      min_command_V^2 / tick for the valve; > 0; default 0.1 */
    double bound_ratio;          /**< estimates stay within [model / r, model * r], r > 1;
                                      default 2 */
    double min_command_V;        /**< valve gain: |filtered command| below this is not used
                                      (V), > 0; default 0.2 */
    double blend_in_s;           /**< an estimate replaces the model's value gradually, its share
                                      growing from 0 to 1 over this much time of the ticks that
                                      update it (s), >= 0; default 0.05: a sudden replacement
                                      steps u_ff. 0 (or up to one tick): at once */
} sdre_adaptation_config;

/** Estimator state: index 0 is the positive side (k_qp, ve > v_ep), 1 the negative (k_qn).
 *  The valve gain k_e is estimated alike from the valve's own equation filtered by the spool's
 *  state-variable filter: with u_f the command through the same filter,
 *  ve_f + (2 zeta / w) vedot_f - v_e0 = k_e u_f (ve_f''/w^2 left out: below 2 % at 3 Hz). */
typedef struct sdre_adaptation {
    sdre_svf command_filter;  /**< the command through the spool's filter */
    bool command_primed;      /**< the command filter holds a command */
    double last_command_V;    /**< the command of the previous tick (V), acting now */
    double sum_z_u;           /**< forgetting sums of z u_f (V^2) */
    double sum_u_u;           /**< forgetting sums of u_f^2 (V^2) */
    double valve_gain;        /**< k_e in use (-) */
    double model_valve_gain;  /**< the model's k_e */
    uint32_t valve_updates;   /**< ticks that updated k_e */
    double sums[2][5];      /**< forgetting sums of the regression Q_L = k a + c b, a = ve s,
                                 b = -s, s = sqrt(P_s - |P_L|), c = k v_edge: a a, a b, b b,
                                 Q_L a, Q_L b */
    double flow_gain[2];    /**< the estimates in use, model + share (fit - model)
                                 (m^3/(s V Pa^0.5)) */
    double edge_V[2];       /**< the dead-band edges in use (V): v_ep, v_en */
    double model_gain[2];   /**< the model's values, the start and the centre of the bounds */
    double valid_time_s;    /**< time of valid ticks so far (s) */
    double forgetting;      /**< exp(-tick / time constant), per tick (-) */
    uint32_t updates[2];    /**< ticks that updated each side */
    double share[2];        /**< each side's share of its estimate in use, 0..1 (-) */
    double valve_share;     /**< the valve gain's share of its estimate in use, 0..1 (-) */
    double share_step;      /**< a share's growth per update tick: tick / blend_in_s, at most 1 */
} sdre_adaptation;

/** @brief Fill @p cfg with the defaults (documented on each field). */
void sdre_adaptation_config_default(sdre_adaptation_config *cfg);

/** @return SDRE_OK, or SDRE_INVALID_INPUT for NULL or a field outside its range. */
sdre_status sdre_adaptation_config_check(const sdre_adaptation_config *cfg);

/** @brief Start from the model's gains (@p a fully written); @p spool_filter_hz and @p tick_s
 *         design the command filter as the estimator's spool filter; @p cfg->time_constant_s
 *         sets the forgetting (the updates must then use the same tick). */
void sdre_adaptation_init(sdre_adaptation *a, const sdre_adaptation_config *cfg,
                          const sdre_model_params *model, double spool_filter_hz, double tick_s);

/**
 * @brief One tick of @p tick_s with the estimated state @p x (SDRE_X_* order, finite), the
 *        command @p command_V written this tick, and whether it was at a DAC limit. Does nothing when @p cfg->enabled is false,
 *        during the start-up time, while @p saturated, or where the spool is within
 *        min_opening_V of an edge; a non-finite regressor is skipped.
 */
void sdre_adaptation_update(sdre_adaptation *a, const sdre_adaptation_config *cfg,
                            const sdre_model_params *model, const double x[SDRE_MODEL_N],
                            double command_V, bool saturated, double tick_s);

/** @brief @p model with the flow gains and the valve gain replaced by the estimates (@p out
 *         fully written). */
void sdre_adaptation_apply(const sdre_adaptation *a, const sdre_model_params *model,
                           sdre_model_params *out);

/** @brief The estimates written into @p model, which keeps its other fields: the flow gains,
 *         the dead-band edges and the valve gain (five stores a tick, not a copy of the model). */
void sdre_adaptation_write(const sdre_adaptation *a, sdre_model_params *model);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_ADAPTATION_H */
