/* Control-law stage of the controller tick (internal): the SDRE gain at the estimated state with
 * hold of the last valid gain, the command and its limits. */
#ifndef SDRE_LAW_H
#define SDRE_LAW_H

#include <stdbool.h>
#include <stdint.h>
#include "sdre_controller.h"
#include "sdre_demand.h"

#ifdef __cplusplus
extern "C" {
#endif

/** What the law computed in one tick. */
typedef struct sdre_law_output {
    double gain[SDRE_MODEL_N]; /**< gain applied: this tick's on SDRE_OK, else the held one */
    sdre_status gain_status;   /**< status of this tick's gain computation */
    double u_unlimited_V;      /**< u_ff - K (x - x_d) plus the dead-band term, before limits (V) */
    double u_V;                /**< the command: u_unlimited_V limited to the DAC range (V) */
    bool saturated;            /**< u_V is at a DAC limit (dac_min_V or dac_max_V) */
} sdre_law_output;

/**
 * @brief One tick of the law at the estimated state @p x for the demand @p demand.
 *
 * Gain: sdre_model_sdc() then sdre_gain_sdc() at @p x (cfg->q, cfg->r, cfg->method, workspace
 * @p ws). On SDRE_OK out->gain is the new gain; on any other status (SDRE_NOT_STABILIZABLE is
 * routine in the dead band) out->gain is a copy of @p held_gain. The law writes no state of its
 * own: keeping the new gain as the held one is the caller's.
 * Command: u = u_ff - sum K_i (x_i - x_d,i); when cfg->deadband_compensation = c > 0 the
 * dead-band inverse c (v_ep - v_e0)/k_e for u > 0, c (v_en - v_e0)/k_e for u < 0, faded in
 * linearly over |u| < cfg->deadband_blend_V, is added; then u is limited to
 * [cfg->dac_min_V, cfg->dac_max_V].
 * @return 0 with every field of @p out set; SDRE_FAULT_COMMAND when u is not finite: then
 *         out->gain and out->gain_status are set, out->u_unlimited_V holds the non-finite u,
 *         out->u_V = cfg->valve_safe_V and out->saturated = false.
 */
uint32_t sdre_law_compute(const sdre_controller_config *cfg, const double x[SDRE_MODEL_N],
                          const sdre_demand *demand, const double held_gain[SDRE_MODEL_N],
                          sdre_gain_ws *ws, sdre_law_output *out);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_LAW_H */
