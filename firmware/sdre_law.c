/* Control-law stage: gain with hold, u = u_ff - K (x - x_d), dead-band inverse, DAC limits
 * (see sdre_law.h). */
#include "sdre_law.h"

#include <math.h>

/* Optional dead-band inverse: the command that puts the spool at the band's edge in the
 * direction of u, scaled by the configured fraction and faded in over |u| < blend. */
static double deadband_inverse(const sdre_controller_config *cfg, double u)
{
    const sdre_model_params *m = &cfg->model;
    const double fade = fabs(u) < cfg->deadband_blend_V ? fabs(u) / cfg->deadband_blend_V : 1.0;
    double edge_V;
    if (cfg->deadband_compensation <= 0.0 || u == 0.0) {
        return 0.0;
    }
    edge_V = u > 0.0 ? m->deadband_pos_V : m->deadband_neg_V;
    return cfg->deadband_compensation * fade * (edge_V - m->spool_bias_V) / m->valve_input_gain;
}

static double dac_limit(const sdre_controller_config *cfg, double u)
{
    return u < cfg->dac_min_V ? cfg->dac_min_V : (u > cfg->dac_max_V ? cfg->dac_max_V : u);
}

uint32_t sdre_law_compute(const sdre_controller_config *cfg, const double x[SDRE_MODEL_N],
                          const sdre_demand *demand, const double held_gain[SDRE_MODEL_N],
                          sdre_gain_ws *ws, sdre_law_output *out)
{
    sdre_sdc sdc;
    double k_new[SDRE_MODEL_N];
    const double *gain;
    double u;
    size_t i;

    /* The model was validated at init: SDC entries and gain, without re-checking it each tick.
     * A tick runs at most SDRE_STRUCTURED_TICK_SWEEPS Aberth sweeps: an unfinished solve holds
     * the gain and resumes on the next tick. */
    ws->structured.sweep_budget = SDRE_STRUCTURED_TICK_SWEEPS;
    out->gain_status = sdre_model_sdc(&cfg->model, x, &sdc);
    if (out->gain_status == SDRE_OK) {
        out->gain_status = sdre_gain_sdc(&sdc, cfg->q, cfg->r, cfg->method, ws, k_new);
    }
    gain = out->gain_status == SDRE_OK ? k_new : held_gain;

    u = demand->u_ff_V;
    for (i = 0; i < SDRE_MODEL_N; ++i) {
        out->gain[i] = gain[i]; /* element copies: no memcpy call for 40 bytes */
        u -= gain[i] * (x[i] - demand->x_d[i]);
    }
    out->saturated = false;
    if (!isfinite(u)) {
        out->u_unlimited_V = u;
        out->u_V = cfg->valve_safe_V;
        return SDRE_FAULT_COMMAND;
    }
    u = u + deadband_inverse(cfg, u);
    out->u_unlimited_V = u;
    out->u_V = dac_limit(cfg, u);
    out->saturated = out->u_V <= cfg->dac_min_V || out->u_V >= cfg->dac_max_V;
    return 0u;
}
