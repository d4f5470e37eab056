/* libFuzzer target: sdre_controller_init() and FUZZ_TICKS sdre_controller_step() ticks against a
 * HAL whose readings, statuses, E-stop, setpoints and tick times come from the input
 * (docs/fuzzing.md). The configuration: paper or tracking mode, adaptation on or off, either gain
 * route, dead-band compensation, weights, DAC range and the model may vary.
 *
 * Invariants (include/sdre/sdre_controller.h, sdre_hal.h), any violation aborts:
 *  - every tick reads the HAL once and writes it once; the command written is finite and inside
 *    [dac_min_V, dac_max_V];
 *  - the return value is the report's outcome; the report's command is the one written and its
 *    faults are the latched ones; the held gain stays finite;
 *  - a safe tick writes valve_safe_V; a tick that is not safe has only faults latched whose
 *    action (sdre_fault_action_of()) keeps the loop closed (INDICATE, HOLD, STOP), apart from a
 *    write error of that very tick; an E-stop read drops the valve enable;
 *  - an operator reset (sdre_controller_clear_faults(), sdre_controller_reset()) leaves exactly
 *    the bits it reports;
 *  - the fault bits follow their causes: a time that is not finite or not after the last
 *    accepted one (SDRE_FAULT_TIME), a HAL read error or overrun, a NaN reading, the E-stop,
 *    a failed write;
 *  - the counters: ticks counts every step, fault_ticks every safe tick;
 *  - a NULL controller or HAL writes nothing and is SDRE_TICK_SAFE.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "fuzz_input.h"
#include "sdre.h"

#define FUZZ_TICKS 400u

typedef struct fake_rig {
    sdre_hal_inputs in;
    sdre_hal_status read_status;
    sdre_hal_status write_status;
    unsigned reads;
    unsigned writes;
    sdre_hal_outputs last;
} fake_rig;

static sdre_hal_status rig_read(void *ctx, sdre_hal_inputs *in)
{
    fake_rig *rig = (fake_rig *)ctx;
    ++rig->reads;
    *in = rig->in;
    return rig->read_status;
}

static sdre_hal_status rig_write(void *ctx, const sdre_hal_outputs *out)
{
    fake_rig *rig = (fake_rig *)ctx;
    ++rig->writes;
    rig->last = *out;
    return rig->write_status;
}

static const sdre_hal_ops rig_ops = {rig_read, rig_write};

static bool all_finite(const double *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        if (!isfinite(v[i])) {
            return false;
        }
    }
    return true;
}

/* A reading (V): inside the sensor's ADC window most of the time, else at or beyond a rail,
 * NaN, Inf, a denormal, raw bytes, or a jump from the last one. */
static double fuzz_reading(fuzz_input *in, double last_V, double lo_V, double hi_V)
{
    const uint8_t how = fuzz_u8(in);
    if (how < 160u) {
        return lo_V + (hi_V - lo_V) * (double)fuzz_u16(in) / 65535.0;
    }
    if (how < 200u) { /* a small step from the last reading, as a real signal moves */
        return last_V + (double)(int8_t)fuzz_u8(in) * 1e-3;
    }
    if (how < 210u) {
        return (how & 1u) ? hi_V : lo_V;
    }
    return fuzz_double_in(in, lo_V, hi_V);
}

static void fuzz_config(fuzz_input *in, sdre_controller_config *cfg)
{
    const uint8_t mode = fuzz_u8(in);
    const uint8_t extra = fuzz_u8(in);
    size_t i;
    sdre_controller_config_default(cfg);
    cfg->mode = (mode & 1u) ? SDRE_MODE_TRACKING : SDRE_MODE_PAPER;
    cfg->adaptation.enabled = (mode & 2u) != 0u;
    cfg->method = (mode & 4u) ? SDRE_METHOD_GENERIC : SDRE_METHOD_STRUCTURED;
    if (mode & 8u) {
        cfg->deadband_compensation = (double)fuzz_u8(in) / 255.0;
    }
    if (mode & 16u) {
        cfg->q = fuzz_double_near(in, cfg->q);
        cfg->r = fuzz_double_near(in, cfg->r);
    }
    if (mode & 32u) { /* a narrower or shifted DAC range; the safe value must lie inside */
        cfg->dac_min_V = -10.0 * (double)(1u + fuzz_u8(in)) / 256.0;
        cfg->dac_max_V = 10.0 * (double)(1u + fuzz_u8(in)) / 256.0;
        cfg->valve_safe_V = fmin(fmax(cfg->valve_safe_V, cfg->dac_min_V), cfg->dac_max_V);
    }
    if (mode & 64u) { /* plant and model disagree: every parameter may move by up to 2^+-8 */
        for (i = 0; i < sdre_model_param_count(); ++i) {
            double *field = sdre_model_param_field(&cfg->model, i);
            if (fuzz_u8(in) < 64u) {
                *field = fuzz_double_near(in, *field);
            }
        }
        cfg->valve_safe_V = fmin(fmax(-cfg->model.spool_bias_V / cfg->model.valve_input_gain,
                                      cfg->dac_min_V),
                                 cfg->dac_max_V);
    }
    if (mode & 128u) { /* the frozen-position check in a few ticks, and the adaptation early */
        cfg->plausibility_ticks = fuzz_u8(in) % 8u;
        cfg->adaptation.start_after_s = 0.0;
    }
    if (extra & 4u) { /* the limit detectors with their actions, the slew limit */
        cfg->following_error_m = 0.05 * (double)fuzz_u8(in) / 255.0;
        cfg->following_error_ticks = fuzz_u8(in) % 16u;
        cfg->following_error_action = (sdre_fault_action)(fuzz_u8(in) % 5u);
        cfg->load_pressure_limit_Pa = 6e6 * (double)fuzz_u8(in) / 255.0;
        cfg->load_pressure_ticks = fuzz_u8(in) % 16u;
        cfg->load_pressure_action = (sdre_fault_action)(fuzz_u8(in) % 5u);
        cfg->command_limit_V = 10.0 * (double)fuzz_u8(in) / 255.0;
        cfg->command_limit_ticks = fuzz_u8(in) % 16u;
        cfg->command_limit_action = (sdre_fault_action)(fuzz_u8(in) % 5u);
        cfg->stroke_limit_action = (sdre_fault_action)(fuzz_u8(in) % 5u);
        cfg->command_slew_V_per_s = 1e5 * (double)fuzz_u8(in) / 255.0;
    }
    if (extra & 8u) { /* the frozen-reading checks and the residual within a few ticks */
        cfg->frozen_ticks = fuzz_u8(in) % 8u;
        cfg->residual_abs_m = 1e-3 * (double)fuzz_u8(in) / 255.0;
        cfg->startup_hold_s = 1e-3 * (double)(fuzz_u8(in) % 8u);
    }
    if (extra & 1u) {
        cfg->feedforward_lead_s = fuzz_double_in(in, 0.0, 5e-3);
    }
    if (extra & 2u) {
        cfg->deadband_blend_V = fuzz_double_near(in, cfg->deadband_blend_V);
    }
}

static void fuzz_setpoint(fuzz_input *in, sdre_setpoint *sp)
{
    /* scale of each derivative of a 0.2 m, few-Hz motion: m, m/s, m/s^2, ... */
    static const double scale[6] = {0.2, 2.0, 50.0, 2e3, 1e5, 5e6};
    double *v[6];
    size_t i;
    const uint8_t which = fuzz_u8(in);
    v[0] = &sp->position_m;
    v[1] = &sp->velocity_m_s;
    v[2] = &sp->acceleration_m_s2;
    v[3] = &sp->jerk_m_s3;
    v[4] = &sp->snap_m_s4;
    v[5] = &sp->crackle_m_s5;
    for (i = 0; i < 6u; ++i) {
        if (which & (1u << i)) {
            *v[i] = fuzz_double_in(in, -scale[i], scale[i]);
        }
    }
}

/* The next tick's time: mostly one tick on, sometimes the same time, backwards, a huge jump,
 * a sub-tick step, NaN or Inf. */
static double fuzz_time(fuzz_input *in, double t, double tick_s)
{
    const uint8_t how = fuzz_u8(in);
    if (how < 200u) {
        return t + tick_s;
    }
    switch (how % 6u) {
    case 0:
        return t;
    case 1:
        return t - tick_s * (double)(1u + fuzz_u8(in));
    case 2:
        return t + 1e6 * (double)fuzz_u8(in);
    case 3:
        return t + ldexp(tick_s, -(int)(fuzz_u8(in) % 60u));
    case 4:
        return fuzz_special_double(fuzz_u8(in));
    default:
        return fuzz_raw_double(in);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_input in = {data, size, 0u};
    static sdre_controller c; /* 18 KiB: kept off the fuzzer's stack, re-initialised each run */
    sdre_controller_config cfg;
    fake_rig rig;
    sdre_hal hal = {&rig_ops, &rig};
    const sdre_hal null_ops = {NULL, &rig};
    sdre_setpoint sp;
    sdre_tick_report report;
    double t = 0.0, last_accepted = 0.0;
    bool has_time = false;
    bool use_setpoint = true;
    uint32_t safe_ticks = 0u;
    unsigned k;

    fuzz_config(&in, &cfg);
    memset(&c, 0, sizeof c);
    if (sdre_controller_init(&c, &cfg) != SDRE_OK) {
        return 0; /* must not be stepped (sdre_controller_init) */
    }

    memset(&rig, 0, sizeof rig);
    /* at rest in the middle of the stroke, chambers at half supply */
    rig.in.pressure_a_V = 5.25;
    rig.in.pressure_b_V = 5.25;
    memset(&sp, 0, sizeof sp);

    FUZZ_CHECK(sdre_controller_step(NULL, &hal, 0.0, &sp, &report) == SDRE_TICK_SAFE);
    FUZZ_CHECK(sdre_controller_step(&c, NULL, 0.0, &sp, &report) == SDRE_TICK_SAFE);
    FUZZ_CHECK(sdre_controller_step(&c, &null_ops, 0.0, &sp, &report) == SDRE_TICK_SAFE);
    FUZZ_CHECK(rig.reads == 0u && rig.writes == 0u && c.ticks == 0u);

    for (k = 0; k < FUZZ_TICKS; ++k) {
        const uint8_t change = fuzz_u8(&in);
        const uint8_t events = fuzz_left(&in) ? fuzz_u8(&in) : 0u;
        uint32_t latched_before;
        bool time_ok;
        sdre_tick_outcome outcome;

        if (change & 1u) {
            rig.in.position_V = fuzz_reading(&in, rig.in.position_V, cfg.position.adc_min_V,
                                             cfg.position.adc_max_V);
        }
        if (change & 2u) {
            rig.in.pressure_a_V = fuzz_reading(&in, rig.in.pressure_a_V,
                                               cfg.pressure_a.adc_min_V, cfg.pressure_a.adc_max_V);
        }
        if (change & 4u) {
            rig.in.pressure_b_V = fuzz_reading(&in, rig.in.pressure_b_V,
                                               cfg.pressure_b.adc_min_V, cfg.pressure_b.adc_max_V);
        }
        if (change & 8u) {
            rig.in.spool_V = fuzz_reading(&in, rig.in.spool_V, cfg.spool.adc_min_V,
                                          cfg.spool.adc_max_V);
        }
        if (change & 16u) {
            fuzz_setpoint(&in, &sp);
        }
        if (events & 1u) {
            rig.in.estop_pressed = !rig.in.estop_pressed;
        }
        if (events & 2u) { /* includes a status outside the enum */
            rig.read_status = (sdre_hal_status)(fuzz_u8(&in) % 4u);
        }
        if (events & 4u) {
            rig.write_status = (sdre_hal_status)(fuzz_u8(&in) % 4u);
        }
        if (events & 8u) {
            use_setpoint = !use_setpoint;
        }
        if (events & 16u) { /* operator reset, everything */
            FUZZ_CHECK(sdre_controller_clear_faults(&c));
            FUZZ_CHECK(c.faults_latched == 0u);
        } else if (events & 32u) { /* operator reset of the faults whose cause has gone */
            uint32_t remaining = 0xDEADBEEFu;
            const uint32_t latched = c.faults_latched;
            const bool all = sdre_controller_reset(&c, &remaining);
            FUZZ_CHECK(remaining == c.faults_latched);
            FUZZ_CHECK((remaining & ~latched) == 0u);
            FUZZ_CHECK(all == (remaining == 0u));
        }
        t = (change & 32u) ? fuzz_time(&in, t, cfg.tick_s) : t + cfg.tick_s;

        rig.reads = 0u;
        rig.writes = 0u;
        latched_before = c.faults_latched;
        outcome = sdre_controller_step(&c, &hal, t, use_setpoint ? &sp : NULL, &report);

        /* the HAL: one read, one write of a finite command inside the DAC range */
        FUZZ_CHECK(rig.reads == 1u && rig.writes == 1u);
        FUZZ_CHECK(isfinite(rig.last.valve_V));
        FUZZ_CHECK(rig.last.valve_V >= cfg.dac_min_V && rig.last.valve_V <= cfg.dac_max_V);

        /* the report */
        FUZZ_CHECK(outcome == SDRE_TICK_CONTROL || outcome == SDRE_TICK_HELD_GAIN ||
                   outcome == SDRE_TICK_SAFE);
        FUZZ_CHECK(report.outcome == outcome);
        FUZZ_CHECK(report.u_V == rig.last.valve_V);
        FUZZ_CHECK(report.faults == c.faults_latched);
        FUZZ_CHECK(all_finite(report.gain, SDRE_MODEL_N) && all_finite(c.gain, SDRE_MODEL_N));
        if (outcome == SDRE_TICK_SAFE) {
            FUZZ_CHECK(rig.last.valve_V == cfg.valve_safe_V);
            FUZZ_CHECK(!report.saturated);
            ++safe_ticks;
        } else {
            /* the loop stays closed only under faults whose action allows it; the write of
             * this very tick acts from the next one */
            const uint32_t acting = (report.faults & ~(uint32_t)SDRE_FAULT_HAL_WRITE) |
                                    (latched_before & (uint32_t)SDRE_FAULT_HAL_WRITE);
            uint32_t bit;
            for (bit = 0; bit < SDRE_FAULT_COUNT; ++bit) {
                if (acting & (1u << bit)) {
                    FUZZ_CHECK(sdre_fault_action_of(&cfg, 1u << bit) < SDRE_ACTION_SAFE);
                }
            }
            FUZZ_CHECK(rig.last.valve_enable);
            FUZZ_CHECK(isfinite(report.u_unlimited_V));
            FUZZ_CHECK(report.saturated ==
                       (report.u_V == cfg.dac_min_V || report.u_V == cfg.dac_max_V));
        }

        /* the fault bits and their causes */
        time_ok = isfinite(t) && (!has_time || t > last_accepted);
        if (time_ok) {
            last_accepted = t;
            has_time = true;
        } else {
            FUZZ_CHECK(report.faults & SDRE_FAULT_TIME);
        }
        if (rig.read_status == SDRE_HAL_OVERRUN) {
            FUZZ_CHECK(report.faults & SDRE_FAULT_OVERRUN);
        } else if (rig.read_status != SDRE_HAL_OK) {
            FUZZ_CHECK(report.faults & SDRE_FAULT_HAL_READ);
        } else {
            if (rig.in.estop_pressed) {
                FUZZ_CHECK(report.faults & SDRE_FAULT_ESTOP);
                FUZZ_CHECK(outcome == SDRE_TICK_SAFE && !rig.last.valve_enable);
            }
            if (isnan(rig.in.position_V)) {
                FUZZ_CHECK(report.faults & SDRE_FAULT_POSITION_SENSOR);
            }
            if (isnan(rig.in.pressure_a_V)) {
                FUZZ_CHECK(report.faults & SDRE_FAULT_PRESSURE_A);
            }
            if (isnan(rig.in.pressure_b_V)) {
                FUZZ_CHECK(report.faults & SDRE_FAULT_PRESSURE_B);
            }
            if (isnan(rig.in.spool_V)) {
                FUZZ_CHECK(report.faults & SDRE_FAULT_SPOOL_SENSOR);
            }
        }
        if (rig.write_status != SDRE_HAL_OK) {
            FUZZ_CHECK(report.faults & SDRE_FAULT_HAL_WRITE);
        }
        FUZZ_CHECK(c.ticks == k + 1u);
        FUZZ_CHECK(c.fault_ticks == safe_ticks);
    }
    return 0;
}
