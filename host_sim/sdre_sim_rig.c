/* Simulated rig and its HAL backend. */
#include "sdre_sim_rig.h"

#include <math.h>
#include <string.h>

/* Datasheet uncertainties (section VI of the paper), read as 3 sigma. The spool LVDT has none
 * in the paper: +/-0.01 V (0.1 % of its 10 V span) is our assumption. */
#define POSITION_UNCERTAINTY_M 1.2e-4
#define PRESSURE_UNCERTAINTY_PA 1.0e5
#define SPOOL_UNCERTAINTY_V 0.01

void sdre_sim_rig_config_default(sdre_sim_rig_config *cfg)
{
    memset(cfg, 0, sizeof(*cfg));
    sdre_sim_plant_config_default(&cfg->plant);
    cfg->tick_s = 1e-3;
    cfg->substeps = 10u;
    cfg->initial_position_m = 0.0;
    cfg->noise = true;
    cfg->seed = 1u;
    /* Calibration of sdre_controller_config_default(), inverted. */
    cfg->sensor[SDRE_SIM_CH_POSITION].scale_V_per_SI = 1.0 / 0.02;
    cfg->sensor[SDRE_SIM_CH_POSITION].noise_sigma_SI = POSITION_UNCERTAINTY_M / 3.0;
    cfg->sensor[SDRE_SIM_CH_PRESSURE_A].scale_V_per_SI = 1.0 / 4e6;
    cfg->sensor[SDRE_SIM_CH_PRESSURE_A].noise_sigma_SI = PRESSURE_UNCERTAINTY_PA / 3.0;
    cfg->sensor[SDRE_SIM_CH_PRESSURE_B] = cfg->sensor[SDRE_SIM_CH_PRESSURE_A];
    cfg->sensor[SDRE_SIM_CH_SPOOL].scale_V_per_SI = 1.0;
    cfg->sensor[SDRE_SIM_CH_SPOOL].noise_sigma_SI = SPOOL_UNCERTAINTY_V / 3.0;
    cfg->adc_min_V = -10.0;
    cfg->adc_max_V = 10.0;
    cfg->adc_bits = 16u;
    cfg->dac_min_V = -10.0;
    cfg->dac_max_V = 10.0;
    cfg->dac_bits = 16u;
}

static bool range_ok(double lo, double hi, unsigned bits)
{
    return isfinite(lo) && isfinite(hi) && lo < hi && bits <= 32u;
}

bool sdre_sim_rig_init(sdre_sim_rig *rig, const sdre_sim_rig_config *cfg)
{
    size_t ch;
    if (rig == NULL || cfg == NULL || !isfinite(cfg->tick_s) || !(cfg->tick_s > 0.0) ||
        cfg->substeps == 0u || !range_ok(cfg->adc_min_V, cfg->adc_max_V, cfg->adc_bits) ||
        !range_ok(cfg->dac_min_V, cfg->dac_max_V, cfg->dac_bits)) {
        return false;
    }
    for (ch = 0; ch < SDRE_SIM_CH_COUNT; ++ch) {
        const sdre_sim_sensor *s = &cfg->sensor[ch];
        if (!isfinite(s->scale_V_per_SI) || s->scale_V_per_SI == 0.0 || !isfinite(s->offset_V) ||
            !isfinite(s->noise_sigma_SI) || s->noise_sigma_SI < 0.0) {
            return false;
        }
    }
    memset(rig, 0, sizeof(*rig));
    if (!sdre_sim_plant_init(&rig->plant, &cfg->plant, cfg->initial_position_m)) {
        return false;
    }
    rig->cfg = *cfg;
    sdre_sim_prng_seed(&rig->prng, cfg->seed);
    rig->dac_V = 0.0;
    rig->valve_enable = false;
    rig->estop_pressed = false;
    for (ch = 0; ch < SDRE_SIM_CH_COUNT; ++ch) {
        rig->fault[ch] = cfg->fault[ch];
        rig->last_good_V[ch] = (double)NAN;
    }
    rig->read_fault = cfg->read_fault;
    rig->write_fault = cfg->write_fault;
    rig->valve_fault = cfg->valve_fault;
    return true;
}

static double quantize(double volts, double lo, double hi, unsigned bits)
{
    double lsb;
    double code;
    if (isnan(volts)) {
        return volts;
    }
    if (bits == 0u) {
        return volts < lo ? lo : (volts > hi ? hi : volts);
    }
    lsb = (hi - lo) / ldexp(1.0, (int)bits);
    code = floor((volts - lo) / lsb + 0.5);
    if (code < 0.0) {
        code = 0.0;
    }
    if (code > ldexp(1.0, (int)bits) - 1.0) {
        code = ldexp(1.0, (int)bits) - 1.0;
    }
    return lo + code * lsb;
}

double sdre_sim_adc_convert(const sdre_sim_rig_config *cfg, double volts)
{
    return quantize(volts, cfg->adc_min_V, cfg->adc_max_V, cfg->adc_bits);
}

double sdre_sim_dac_convert(const sdre_sim_rig_config *cfg, double volts)
{
    if (!isfinite(volts)) {
        return 0.0;
    }
    return quantize(volts, cfg->dac_min_V, cfg->dac_max_V, cfg->dac_bits);
}

static bool fault_active(const sdre_sim_fault *f, double t)
{
    return f->kind != SDRE_SIM_FAULT_NONE && t >= f->start_s && t < f->end_s;
}

bool sdre_sim_fault_active(const sdre_sim_fault *f, double t_s)
{
    return fault_active(f, t_s);
}

void sdre_sim_rig_inject(sdre_sim_rig *rig, sdre_sim_channel ch, sdre_sim_fault_kind kind,
                         double start_s, double end_s, double value_V)
{
    if (rig == NULL || (unsigned)ch >= (unsigned)SDRE_SIM_CH_COUNT) {
        return;
    }
    rig->fault[ch].kind = kind;
    rig->fault[ch].start_s = start_s;
    rig->fault[ch].end_s = end_s;
    rig->fault[ch].value_V = value_V;
}

/* One channel through transducer, noise, fault and ADC. Noise is drawn whether or not a fault
 * is active, so a fault does not shift the noise sequence of the other channels. */
static double read_channel(sdre_sim_rig *rig, sdre_sim_channel ch, double value_SI,
                           bool *dropped)
{
    const sdre_sim_sensor *s = &rig->cfg.sensor[ch];
    const sdre_sim_fault *f = &rig->fault[ch];
    double volts = s->offset_V + s->scale_V_per_SI * value_SI;
    if (rig->cfg.noise && s->noise_sigma_SI > 0.0) {
        volts += s->scale_V_per_SI * s->noise_sigma_SI * sdre_sim_prng_normal(&rig->prng);
    }
    if (!fault_active(f, rig->time_s)) {
        const double v = sdre_sim_adc_convert(&rig->cfg, volts);
        rig->last_good_V[ch] = v;
        return v;
    }
    switch (f->kind) {
    case SDRE_SIM_FAULT_STUCK:
        return isnan(rig->last_good_V[ch]) ? sdre_sim_adc_convert(&rig->cfg, volts)
                                           : rig->last_good_V[ch];
    case SDRE_SIM_FAULT_NAN:
        return (double)NAN;
    case SDRE_SIM_FAULT_FIXED:
        return sdre_sim_adc_convert(&rig->cfg, f->value_V);
    case SDRE_SIM_FAULT_OFFSET:
        return sdre_sim_adc_convert(&rig->cfg, volts + f->value_V);
    case SDRE_SIM_FAULT_DRIFT:
        return sdre_sim_adc_convert(&rig->cfg, volts + f->value_V * (rig->time_s - f->start_s));
    case SDRE_SIM_FAULT_DROPOUT:
        *dropped = true;
        return (double)NAN;
    case SDRE_SIM_FAULT_NONE:
    default:
        return sdre_sim_adc_convert(&rig->cfg, volts);
    }
}

static sdre_hal_status rig_read_inputs(void *ctx, sdre_hal_inputs *in)
{
    sdre_sim_rig *rig = (sdre_sim_rig *)ctx;
    double pa_Pa;
    double pb_Pa;
    bool dropped = false;
    if (rig == NULL || in == NULL) {
        return SDRE_HAL_IO_ERROR;
    }
    rig->reads++;
    sdre_sim_plant_chamber_pressures(&rig->plant, &pa_Pa, &pb_Pa);
    in->position_V = read_channel(rig, SDRE_SIM_CH_POSITION, rig->plant.x[SDRE_X_Y], &dropped);
    in->pressure_a_V = read_channel(rig, SDRE_SIM_CH_PRESSURE_A, pa_Pa, &dropped);
    in->pressure_b_V = read_channel(rig, SDRE_SIM_CH_PRESSURE_B, pb_Pa, &dropped);
    in->spool_V = read_channel(rig, SDRE_SIM_CH_SPOOL, rig->plant.x[SDRE_X_VE], &dropped);
    in->estop_pressed = sdre_sim_rig_estop(rig);
    rig->last_inputs = *in;
    if (dropped) {
        return SDRE_HAL_IO_ERROR;
    }
    if (fault_active(&rig->read_fault, rig->time_s)) {
        return rig->read_fault.kind == SDRE_SIM_FAULT_DROPOUT ? SDRE_HAL_IO_ERROR
                                                              : SDRE_HAL_OVERRUN;
    }
    return SDRE_HAL_OK;
}

static sdre_hal_status rig_write_outputs(void *ctx, const sdre_hal_outputs *out)
{
    sdre_sim_rig *rig = (sdre_sim_rig *)ctx;
    if (rig == NULL || out == NULL) {
        return SDRE_HAL_IO_ERROR;
    }
    if (fault_active(&rig->write_fault, rig->time_s)) {
        return SDRE_HAL_IO_ERROR;
    }
    if (!isfinite(out->valve_V)) {
        rig->nonfinite_commands++;
    }
    rig->dac_V = sdre_sim_dac_convert(&rig->cfg, out->valve_V);
    rig->valve_enable = out->valve_enable;
    rig->writes++;
    return SDRE_HAL_OK;
}

static const sdre_hal_ops rig_ops = {rig_read_inputs, rig_write_outputs};

const sdre_hal_ops *sdre_sim_rig_ops(void)
{
    return &rig_ops;
}

void sdre_sim_rig_hal(sdre_sim_rig *rig, sdre_hal *hal)
{
    hal->ops = &rig_ops;
    hal->ctx = rig;
}

bool sdre_sim_rig_estop(const sdre_sim_rig *rig)
{
    return rig->estop_pressed || fault_active(&rig->cfg.estop, rig->time_s);
}

double sdre_sim_rig_valve_input_V(const sdre_sim_rig *rig)
{
    const double v = (rig->valve_enable && !sdre_sim_rig_estop(rig)) ? rig->dac_V : 0.0;
    if (fault_active(&rig->valve_fault, rig->time_s)) {
        return rig->valve_fault.kind == SDRE_SIM_FAULT_OFFSET ? v + rig->valve_fault.value_V
                                                              : rig->valve_fault.value_V;
    }
    return v;
}

void sdre_sim_rig_advance(sdre_sim_rig *rig)
{
    sdre_sim_plant_advance(&rig->plant, sdre_sim_rig_valve_input_V(rig), rig->cfg.tick_s,
                           rig->cfg.substeps);
    rig->tick_count++;
    rig->time_s = (double)rig->tick_count * rig->cfg.tick_s;
}
