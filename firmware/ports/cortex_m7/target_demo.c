/**
 * @file target_demo.c
 * @brief Gain at the reference states and two closed-loop runs on a built-in actuator model,
 *        the paper's law and the tracking mode (see target_demo.h). No heap, no printf: text
 *        is assembled in fixed buffers.
 */
#include "target_demo.h"
#include "sdre_reference.h" /* the metric e, shared with the host tests */

#include <math.h>
#include <stdint.h>
#include <string.h>

/* ---- text output --------------------------------------------------------------------------- */

#define LINE_CAPACITY 256u

typedef struct line_buffer {
    char text[LINE_CAPACITY];
    size_t length;
} line_buffer;

static void line_reset(line_buffer *b)
{
    b->length = 0u;
    b->text[0] = '\0';
}

static void line_put(line_buffer *b, const char *s)
{
    while (*s != '\0' && b->length + 2u < LINE_CAPACITY) {
        b->text[b->length++] = *s++;
    }
    b->text[b->length] = '\0';
}

static void line_put_unsigned(line_buffer *b, unsigned long value)
{
    char digits[24];
    size_t n = 0u;
    do {
        digits[n++] = (char)('0' + (int)(value % 10u));
        value /= 10u;
    } while (value != 0u && n < sizeof digits);
    while (n > 0u && b->length + 2u < LINE_CAPACITY) {
        b->text[b->length++] = digits[--n];
    }
    b->text[b->length] = '\0';
}

/* The exact bit pattern: the host side decodes it without any rounding. */
static void line_put_bits(line_buffer *b, double value)
{
    static const char hex[] = "0123456789abcdef";
    uint64_t bits;
    char text[19];
    unsigned i;
    memcpy(&bits, &value, sizeof bits);
    text[0] = '0';
    text[1] = 'x';
    for (i = 0u; i < 16u; ++i) {
        text[2u + i] = hex[(unsigned)(bits >> (60u - 4u * i)) & 0xFu];
    }
    text[18] = '\0';
    line_put(b, text);
}

/* A rounded decimal for people reading the console (about 6 significant digits). */
static void line_put_decimal(line_buffer *b, double value)
{
    int exponent = 0;
    unsigned long mantissa;
    char digits[8];
    int i;
    if (value != value) {
        line_put(b, "nan");
        return;
    }
    if (value < 0.0) {
        line_put(b, "-");
        value = -value;
    }
    if (value > 1.7e308) {
        line_put(b, "inf");
        return;
    }
    if (value != 0.0) {
        for (i = 0; i < 400 && value >= 10.0; ++i) {
            value /= 10.0;
            ++exponent;
        }
        for (i = 0; i < 400 && value < 1.0; ++i) {
            value *= 10.0;
            --exponent;
        }
    }
    mantissa = (unsigned long)(value * 100000.0 + 0.5);
    if (mantissa >= 1000000ul) {
        mantissa /= 10u;
        ++exponent;
    }
    for (i = 5; i >= 0; --i) {
        digits[i] = (char)('0' + (int)(mantissa % 10u));
        mantissa /= 10u;
    }
    digits[6] = '\0';
    {
        char first[2];
        first[0] = digits[0];
        first[1] = '\0';
        line_put(b, first);
        line_put(b, ".");
        line_put(b, &digits[1]);
    }
    line_put(b, "e");
    if (exponent < 0) {
        line_put(b, "-");
        exponent = -exponent;
    }
    line_put_unsigned(b, (unsigned long)exponent);
}

static void line_emit(line_buffer *b, sdre_demo_emit emit, void *ctx)
{
    line_put(b, "\n");
    emit(ctx, b->text);
    line_reset(b);
}

/* ---- gain at the reference states ------------------------------------------------------------ */

/* Workspaces live in static storage: the 5x5 Hamiltonian scratch is too large for a frame the
 * footprint budget wants to see. */
static sdre_gain_ws demo_gain_ws;

unsigned sdre_demo_gain_rows(sdre_demo_emit emit, void *ctx)
{
    sdre_model_params params;
    line_buffer line;
    unsigned failures = 0u;
    unsigned compared = 0u;
    double e_max = 0.0;
    size_t i;

    sdre_model_params_default(&params);
    line_reset(&line);
    for (i = 0u; i < sdre_demo_reference_row_count; ++i) {
        const sdre_demo_reference_row *row = &sdre_demo_reference_rows[i];
        double K[SDRE_MODEL_N] = {0.0, 0.0, 0.0, 0.0, 0.0};
        sdre_status status;
        size_t j;

        /* Cold start per row: the rows are unrelated states, as the host tools treat them. */
        sdre_gain_ws_init(&demo_gain_ws);
        status = sdre_gain_hydraulic(&params, row->x, row->q, row->r, SDRE_METHOD_STRUCTURED,
                                     &demo_gain_ws, K);
        line_put(&line, "gain,");
        line_put_unsigned(&line, (unsigned long)i);
        line_put(&line, ",");
        line_put(&line, sdre_status_name(status));
        for (j = 0u; j < SDRE_MODEL_N; ++j) {
            line_put(&line, ",");
            if (status == SDRE_OK) {
                line_put_bits(&line, K[j]);
            } else {
                line_put(&line, "-");
            }
        }
        if ((status == SDRE_OK) != (row->stabilizable != 0)) {
            ++failures;
            line_put(&line, ",status_mismatch");
        } else if (status == SDRE_OK) {
            double e = sdre_reference_error(K, row->K);
            ++compared;
            line_put(&line, ",e=");
            line_put_decimal(&line, e);
            if (!(e <= SDRE_DEMO_GAIN_E_MAX)) {
                ++failures;
                line_put(&line, ",too_far");
            }
            if (!(e <= e_max)) {
                e_max = e;
            }
        }
        line_emit(&line, emit, ctx);
    }
    line_put(&line, "gain_summary,rows=");
    line_put_unsigned(&line, (unsigned long)sdre_demo_reference_row_count);
    line_put(&line, ",compared=");
    line_put_unsigned(&line, compared);
    line_put(&line, ",failures=");
    line_put_unsigned(&line, failures);
    line_put(&line, ",e_max=");
    line_put_decimal(&line, e_max);
    line_put(&line, ",e_limit=");
    line_put_decimal(&line, SDRE_DEMO_GAIN_E_MAX);
    line_emit(&line, emit, ctx);
    return failures;
}

/* ---- closed loop on a built-in plant --------------------------------------------------------- */

/* The actuator of docs/design.md section 1 with the controller's own parameters:
 * semi-implicit Euler, PLANT_SUBSTEPS per tick, Karnopp stick-slip friction. */
#define PLANT_SUBSTEPS 10u
/* Below this speed (m/s) the table sticks while the net force stays below break-away. */
#define PLANT_STICK_SPEED 1e-5
/* Tank pressure (Pa) and the chamber split: P_A = (P_s + P_L)/2, P_B = (P_s - P_L)/2. */

typedef struct demo_plant {
    sdre_model_params p;
    double ydot_m_s;
    double y_m;
    double PL_Pa;
    double vedot_V_s;
    double ve_V;
    double u_V; /**< last command written by the controller */
    const sdre_controller_config *cal; /**< sensor calibrations, to produce volts */
} demo_plant;

static double volts_from_SI(const sdre_sensor_cal *cal, double si)
{
    return (si - cal->offset_SI) / cal->scale_SI_per_V;
}

static sdre_hal_status plant_read(void *ctx, sdre_hal_inputs *in)
{
    const demo_plant *plant = (const demo_plant *)ctx;
    const double ps = plant->p.supply_pressure_Pa;
    in->position_V = volts_from_SI(&plant->cal->position, plant->y_m);
    in->pressure_a_V = volts_from_SI(&plant->cal->pressure_a, 0.5 * (ps + plant->PL_Pa));
    in->pressure_b_V = volts_from_SI(&plant->cal->pressure_b, 0.5 * (ps - plant->PL_Pa));
    in->spool_V = volts_from_SI(&plant->cal->spool, plant->ve_V);
    in->estop_pressed = false;
    return SDRE_HAL_OK;
}

static sdre_hal_status plant_write(void *ctx, const sdre_hal_outputs *out)
{
    demo_plant *plant = (demo_plant *)ctx;
    plant->u_V = out->valve_enable ? out->valve_V : 0.0;
    return SDRE_HAL_OK;
}

static const sdre_hal_ops plant_hal_ops = {plant_read, plant_write};

static void plant_advance(demo_plant *s, double tick_s)
{
    const sdre_model_params *p = &s->p;
    const double h = tick_s / (double)PLANT_SUBSTEPS;
    const double breakaway_N = p->coulomb_friction_N + p->guide_friction_coeff * p->guide_normal_load_N;
    const double w = p->valve_natural_freq_rad_s;
    unsigned k;
    for (k = 0u; k < PLANT_SUBSTEPS; ++k) {
        double net_N = p->piston_area_m2 * s->PL_Pa - p->viscous_friction_Ns_m * s->ydot_m_s;
        double vt = sdre_model_ve_substitute(p, s->ve_V);
        double head = p->supply_pressure_Pa - fabs(s->PL_Pa);
        double flow = sdre_model_flow_coefficient(p, vt) * s->ve_V * sqrt(head > 0.0 ? head : 0.0);
        double veddot = w * w * (p->valve_input_gain * s->u_V + p->spool_bias_V - s->ve_V)
                        - 2.0 * p->valve_damping * w * s->vedot_V_s;

        if (fabs(s->ydot_m_s) < PLANT_STICK_SPEED && fabs(net_N) <= breakaway_N) {
            s->ydot_m_s = 0.0;
        } else {
            double direction = s->ydot_m_s != 0.0 ? s->ydot_m_s : net_N;
            double friction_N = direction > 0.0 ? breakaway_N : -breakaway_N;
            s->ydot_m_s += h * (net_N - friction_N) / p->mass_kg;
        }
        s->y_m += h * s->ydot_m_s;
        s->PL_Pa += h * 2.0 * p->bulk_modulus_Pa / p->chamber_volume_m3
                    * (flow - p->piston_area_m2 * s->ydot_m_s);
        if (s->PL_Pa > p->supply_pressure_Pa) {
            s->PL_Pa = p->supply_pressure_Pa;
        } else if (s->PL_Pa < -p->supply_pressure_Pa) {
            s->PL_Pa = -p->supply_pressure_Pa;
        }
        s->vedot_V_s += h * veddot;
        s->ve_V += h * s->vedot_V_s;
    }
}

static sdre_controller demo_controller;
static sdre_controller_config demo_config;
static demo_plant demo_plant_state;

/* What distinguishes the two closed-loop runs: the law, the length, the criterion and the
 * prefixes of their lines. */
typedef struct demo_loop_spec {
    sdre_control_mode mode;  /**< the law */
    unsigned ticks;          /**< length of the run (ticks) */
    double settle_s;         /**< the error counts from here on (s) */
    double limit_m;          /**< largest |y - y_d| after settle_s (m) */
    const char *init_key;    /**< first field of the init line: "loop_init", "track_init" */
    const char *tick_key;    /**< ... of the trace lines: "tick", "track" */
    const char *summary_key; /**< ... of the summary line: "loop_summary", "track_summary" */
} demo_loop_spec;

static unsigned run_loop(const demo_loop_spec *spec, sdre_demo_emit emit, void *ctx)
{
    const sdre_sine sine = {SDRE_DEMO_SINE_AMPLITUDE_M, SDRE_DEMO_SINE_FREQUENCY_HZ, 0.0};
    demo_plant *plant = &demo_plant_state;
    sdre_hal hal;
    sdre_tick_report report;
    line_buffer line;
    sdre_status init_status;
    double max_error_m = 0.0;
    unsigned counts[3] = {0u, 0u, 0u};
    unsigned failed;
    unsigned k;

    line_reset(&line);
    sdre_controller_config_default(&demo_config);
    demo_config.mode = spec->mode;
    memset(plant, 0, sizeof *plant);
    sdre_model_params_default(&plant->p);
    plant->cal = &demo_config;
    hal.ops = &plant_hal_ops;
    hal.ctx = plant;

    init_status = sdre_controller_init(&demo_controller, &demo_config);
    line_put(&line, spec->init_key);
    line_put(&line, ",");
    line_put(&line, sdre_status_name(init_status));
    line_emit(&line, emit, ctx);
    if (init_status != SDRE_OK) {
        return 1u;
    }

    memset(&report, 0, sizeof report);
    for (k = 0u; k < spec->ticks; ++k) {
        const double t = (double)k * demo_config.tick_s;
        sdre_setpoint sp;
        sdre_tick_outcome outcome;
        sdre_sine_setpoint(&sine, t, &sp);
        outcome = sdre_controller_step(&demo_controller, &hal, t, &sp, &report);
        if ((unsigned)outcome < 3u) {
            ++counts[outcome];
        }
        if (t >= spec->settle_s) {
            double err = fabs(plant->y_m - sp.position_m);
            if (!(err <= max_error_m)) {
                max_error_m = err;
            }
        }
        if (k % SDRE_DEMO_PRINT_EVERY == 0u) {
            line_put(&line, spec->tick_key);
            line_put(&line, ",");
            line_put_unsigned(&line, k);
            line_put(&line, ",");
            line_put_unsigned(&line, (unsigned long)outcome);
            line_put(&line, ",");
            line_put_bits(&line, sp.position_m);
            line_put(&line, ",");
            line_put_bits(&line, plant->y_m);
            line_put(&line, ",");
            line_put_bits(&line, report.u_V);
            line_put(&line, ",y=");
            line_put_decimal(&line, plant->y_m);
            line_put(&line, ",u=");
            line_put_decimal(&line, report.u_V);
            line_emit(&line, emit, ctx);
        }
        plant_advance(plant, demo_config.tick_s);
    }
    failed = (counts[SDRE_TICK_SAFE] != 0u || !(max_error_m <= spec->limit_m)) ? 1u : 0u;
    line_put(&line, spec->summary_key);
    line_put(&line, ",ticks=");
    line_put_unsigned(&line, spec->ticks);
    line_put(&line, ",control=");
    line_put_unsigned(&line, counts[SDRE_TICK_CONTROL]);
    line_put(&line, ",held=");
    line_put_unsigned(&line, counts[SDRE_TICK_HELD_GAIN]);
    line_put(&line, ",safe=");
    line_put_unsigned(&line, counts[SDRE_TICK_SAFE]);
    line_put(&line, ",max_error_m=");
    line_put_bits(&line, max_error_m);
    line_put(&line, ",");
    line_put_decimal(&line, max_error_m);
    if (spec->mode != SDRE_MODE_PAPER) {
        line_put(&line, ",limit_m=");
        line_put_decimal(&line, spec->limit_m);
    }
    line_put(&line, failed ? ",FAIL" : ",ok");
    line_emit(&line, emit, ctx);
    return failed;
}

unsigned sdre_demo_closed_loop(sdre_demo_emit emit, void *ctx)
{
    const demo_loop_spec paper = {SDRE_MODE_PAPER, SDRE_DEMO_TICKS, 0.25, 0.02,
                                  "loop_init", "tick", "loop_summary"};
    return run_loop(&paper, emit, ctx);
}

unsigned sdre_demo_tracking_loop(sdre_demo_emit emit, void *ctx)
{
    const demo_loop_spec tracking = {SDRE_MODE_TRACKING, SDRE_DEMO_TRACKING_TICKS,
                                     SDRE_DEMO_TRACKING_SETTLE_S, SDRE_DEMO_TRACKING_LIMIT_M,
                                     "track_init", "track", "track_summary"};
    return run_loop(&tracking, emit, ctx);
}
