/* Flow-gain adaptation of the tracking mode (see sdre_adaptation.h). */
#include "sdre_adaptation.h"
#include "sdre_sqrt.h"
#include "sdre_checks_internal.h"

#include <math.h>
#include <string.h>

void sdre_adaptation_config_default(sdre_adaptation_config *cfg)
{
    cfg->enabled = true;
    cfg->time_constant_s = 1.0;
    cfg->start_after_s = 0.5;
    cfg->min_opening_V = 0.3;
    cfg->min_weight = 0.1;
    cfg->bound_ratio = 2.0;
    cfg->min_command_V = 0.2;
    cfg->blend_in_s = 0.05;
}


sdre_status sdre_adaptation_config_check(const sdre_adaptation_config *cfg)
{
    if (cfg == NULL || !sdre_finite_positive(cfg->time_constant_s) || !isfinite(cfg->start_after_s) ||
        cfg->start_after_s < 0.0 || !sdre_finite_positive(cfg->min_opening_V) ||
        !sdre_finite_positive(cfg->min_weight) || !isfinite(cfg->bound_ratio) ||
        !sdre_finite_positive(cfg->min_command_V) || !(cfg->bound_ratio > 1.0) ||
        !isfinite(cfg->blend_in_s) || cfg->blend_in_s < 0.0) {
        return SDRE_INVALID_INPUT;
    }
    return SDRE_OK;
}

void sdre_adaptation_init(sdre_adaptation *a, const sdre_adaptation_config *cfg,
                          const sdre_model_params *model, double spool_filter_hz, double tick_s)
{
    (void)memset(a, 0, sizeof *a);
    /* Forgetting per tick for the time constant: lambda = exp(-T / tau). */
    a->forgetting = exp(-tick_s / cfg->time_constant_s);
    sdre_svf_design(&a->command_filter, spool_filter_hz, tick_s);
    a->model_valve_gain = model->valve_input_gain;
    a->valve_gain = a->model_valve_gain;
    a->model_gain[0] = model->flow_gain_pos;
    a->model_gain[1] = model->flow_gain_neg;
    a->flow_gain[0] = a->model_gain[0];
    a->flow_gain[1] = a->model_gain[1];
    a->edge_V[0] = model->deadband_pos_V;
    a->edge_V[1] = model->deadband_neg_V;
    /* the shares start at 0 (memset); 0 s blends in at once */
    a->share_step = cfg->blend_in_s > tick_s ? tick_s / cfg->blend_in_s : 1.0;
}

/* v held within [centre / ratio, centre * ratio] (centre > 0). */
static double bounded(double v, double centre, double ratio)
{
    const double lo = centre / ratio;
    const double hi = centre * ratio;
    return v < lo ? lo : (v > hi ? hi : v);
}

/* The share of an estimate in use, one step further (at most 1). An estimate that replaced the
 * model's value at once would step the inverse's gain and with it u_ff: a transient of about
 * 20 ms, which a drive correction between runs cannot remove (it was the largest error left on
 * the qualification sequence after correction, with the plant 20 % off). */
static double grown_share(double share, double step)
{
    const double next = share + step;
    return next < 1.0 ? next : 1.0;
}

void sdre_adaptation_update(sdre_adaptation *a, const sdre_adaptation_config *cfg,
                            const sdre_model_params *model, const double x[SDRE_MODEL_N],
                            double command_V, bool saturated, double tick_s)
{
    const double ve = x[SDRE_X_VE];
    const double head = model->supply_pressure_Pa - fabs(x[SDRE_X_PL]);
    const double lambda = a->forgetting;
    const double flow = model->piston_area_m2 * x[SDRE_X_YDOT];
    int side;
    if (!cfg->enabled || !isfinite(command_V)) {
        return;
    }
    /* The spool reading of this tick answers the command of the previous one. */
    if (!a->command_primed) {
        sdre_svf_prime(&a->command_filter, command_V);
        a->command_primed = true;
    } else {
        sdre_svf_update(&a->command_filter, a->last_command_V);
    }
    a->last_command_V = command_V;
    a->valid_time_s += tick_s;
    if (a->valid_time_s < cfg->start_after_s || saturated || !(head > 0.0)) {
        return;
    }
    /* Away from the dead band only: near it the orifice law is blended, and its crossings are
     * where ve'' (left out of the valve's z) and the command's spikes are large. */
    if (ve > model->deadband_pos_V + cfg->min_opening_V) {
        side = 0;
    } else if (ve < model->deadband_neg_V - cfg->min_opening_V) {
        side = 1;
    } else {
        return;
    }
    {
        /* The valve: ve_f + (2 zeta / w) vedot_f - v_e0 = k_e u_f. */
        const double u_f = a->command_filter.value;
        const double z = ve +
                         2.0 * model->valve_damping / model->valve_natural_freq_rad_s *
                             x[SDRE_X_VEDOT] -
                         model->spool_bias_V;
        if (fabs(u_f) > cfg->min_command_V && isfinite(z)) {
            a->sum_z_u = lambda * a->sum_z_u + z * u_f;
            a->sum_u_u = lambda * a->sum_u_u + u_f * u_f;
            ++a->valve_updates;
            {
                const double threshold =
                    cfg->min_weight * cfg->min_command_V * cfg->min_command_V / tick_s;
                if (a->sum_u_u > threshold) {
                    const double fit = bounded(a->sum_z_u / a->sum_u_u, a->model_valve_gain,
                                               cfg->bound_ratio);
                    a->valve_share = grown_share(a->valve_share, a->share_step);
                    a->valve_gain =
                        a->model_valve_gain + a->valve_share * (fit - a->model_valve_gain);
                }
            }
        }
    }
    {
        /* Q_L = k (ve - v_edge) s = k (ve s) + (k v_edge) (-s): linear in k and c = k v_edge. */
        const double root = sdre_sqrt(head);
        const double ra = ve * root;
        const double rb = -root;
        const double model_edge = side == 0 ? model->deadband_pos_V : model->deadband_neg_V;
        double *m = a->sums[side];
        double det;
        if (!isfinite(ra) || !isfinite(flow)) {
            return;
        }
        m[0] = lambda * m[0] + ra * ra;
        m[1] = lambda * m[1] + ra * rb;
        m[2] = lambda * m[2] + rb * rb;
        m[3] = lambda * m[3] + flow * ra;
        m[4] = lambda * m[4] + flow * rb;
        ++a->updates[side];
        /* Enough samples (sum of s^2 against min_weight seconds' worth at full head), and a
         * spread of ve for both parameters: the normal equations' determinant against its
         * scale (0 for a single ve, 1 for uncorrelated regressors). */
        det = m[0] * m[2] - m[1] * m[1];
        if (m[2] > cfg->min_weight * model->supply_pressure_Pa / tick_s &&
            det > 0.05 * m[0] * m[2]) {
            const double k = (m[3] * m[2] - m[4] * m[1]) / det;
            const double c = (m[0] * m[4] - m[1] * m[3]) / det;
            if (isfinite(k) && isfinite(c) && k > 0.0) {
                /* |edge| near the model's, on the model's side */
                const double e = bounded(fabs(c / k), fabs(model_edge), cfg->bound_ratio);
                const double gain = bounded(k, a->model_gain[side], cfg->bound_ratio);
                const double share = grown_share(a->share[side], a->share_step);
                a->share[side] = share;
                a->flow_gain[side] =
                    a->model_gain[side] + share * (gain - a->model_gain[side]);
                a->edge_V[side] = model_edge + share * ((side == 0 ? e : -e) - model_edge);
            }
        }
    }
}

void sdre_adaptation_apply(const sdre_adaptation *a, const sdre_model_params *model,
                           sdre_model_params *out)
{
    *out = *model;
    sdre_adaptation_write(a, out);
}

void sdre_adaptation_write(const sdre_adaptation *a, sdre_model_params *model)
{
    model->flow_gain_pos = a->flow_gain[0];
    model->flow_gain_neg = a->flow_gain[1];
    model->deadband_pos_V = a->edge_V[0];
    model->deadband_neg_V = a->edge_V[1];
    model->valve_input_gain = a->valve_gain;
}
