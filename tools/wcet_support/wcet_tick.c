/* Ticks of the controller for the worst-case count of tools/wcet, built for the PowerPC 750 and
 * run under qemu-ppc -cpu 750.
 *
 *   wcet_tick prepare FILE   runs the closed loops (controller against the simulated rig of
 *                            host_sim/, untraced), picks the ticks to measure and writes, for each,
 *                            the controller as it was before the tick and the tick's inputs
 *   wcet_tick replay FILE    restores each record and runs it once between wcet_region_begin()
 *                            and wcet_region_end(), then prints one "record,..." line for it
 *
 * Only replay runs under the instruction trace; the analyzer (wcet_analyze.py) counts the
 * instructions executed between the entry of wcet_region_begin and the entry of wcet_region_end.
 * Inside the region there is nothing but the measured call: the HAL reads and writes a buffer.
 *
 * Records: ticks of the closed loops (paper law and tracking mode with adaptation on the
 * structured route, paper law on the generic route) and probes of sdre_poly_roots on a cold
 * start with max_sweeps = 0..3, whose differences are the cost of one sweep with every root
 * pending (what the analyzer's cap bound multiplies). */
#include "sdre.h"
#include "sdre_sim_sil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The region markers: kept out of line so that their entry addresses exist in the binary. */
__attribute__((noinline)) void wcet_region_begin(unsigned index);
__attribute__((noinline)) void wcet_region_end(unsigned index);
void wcet_region_begin(unsigned index)
{
    __asm__ volatile("" : : "r"(index) : "memory");
}
void wcet_region_end(unsigned index)
{
    __asm__ volatile("" : : "r"(index) : "memory");
}

enum { RECORD_TICK = 0, RECORD_POLY_PROBE = 1 };

typedef struct wcet_record {
    char label[64];
    int kind;
    sdre_controller controller; /* before the tick */
    double time_s;
    sdre_setpoint setpoint;
    sdre_hal_inputs inputs;
    double quintic[SDRE_MODEL_N + 1]; /* RECORD_POLY_PROBE */
    unsigned max_sweeps;              /* RECORD_POLY_PROBE */
} wcet_record;

#define MAX_RECORDS 128u
#define LOOP_SECONDS 3.0
static wcet_record records[MAX_RECORDS];
static unsigned record_count;

/* ---- the HAL of the measured tick: a buffer in, a buffer out ------------------------------- */
typedef struct buffer_hal {
    sdre_hal_inputs in;
    sdre_hal_outputs out;
} buffer_hal;

/* Field by field, as a board's HAL fills the inputs from its converters (a struct copy here
 * would be a memcpy call, a cost of this harness, not of the tick). */
static sdre_hal_status buffer_read(void *ctx, sdre_hal_inputs *in)
{
    const sdre_hal_inputs *from = &((buffer_hal *)ctx)->in;
    in->position_V = from->position_V;
    in->pressure_a_V = from->pressure_a_V;
    in->pressure_b_V = from->pressure_b_V;
    in->spool_V = from->spool_V;
    in->estop_pressed = from->estop_pressed;
    return SDRE_HAL_OK;
}

static sdre_hal_status buffer_write(void *ctx, const sdre_hal_outputs *out)
{
    ((buffer_hal *)ctx)->out = *out;
    return SDRE_HAL_OK;
}

static const sdre_hal_ops buffer_ops = {buffer_read, buffer_write};

/* ---- closed loops ---------------------------------------------------------------------------- */
typedef struct loop_spec {
    const char *name;
    sdre_control_mode mode;
    sdre_gain_method method;
    double seconds;
} loop_spec;

typedef struct tick_info {
    unsigned sweeps;
    bool cold;
    sdre_status status;
} tick_info;

#define MAX_TICKS 4000u
static tick_info infos[MAX_TICKS];
static sdre_sim_sil work;

/* Runs the loop; with @p pick (sorted tick indices, @p pick_count of them) the controller and
 * inputs before each picked tick are stored as records labelled @p name. */
static unsigned run_loop(const loop_spec *spec, const unsigned *pick, unsigned pick_count)
{
    sdre_sim_sil_config cfg;
    sdre_hal rig_hal, hal;
    buffer_hal buffer;
    sdre_tick_report report;
    size_t cursor = 0;
    unsigned k, ticks, next = 0;

    sdre_sim_sil_config_paper(&cfg);
    cfg.controller.mode = spec->mode;
    cfg.controller.method = spec->method;
    if (!sdre_sim_rig_init(&work.rig, &cfg.rig) ||
        sdre_controller_init(&work.controller, &cfg.controller) != SDRE_OK) {
        fprintf(stderr, "wcet_tick: %s: the loop does not initialise\n", spec->name);
        exit(2);
    }
    sdre_sim_rig_hal(&work.rig, &rig_hal);
    hal.ops = &buffer_ops;
    hal.ctx = &buffer;
    ticks = (unsigned)(spec->seconds / cfg.rig.tick_s + 0.5);
    if (ticks > MAX_TICKS) {
        ticks = MAX_TICKS;
    }
    for (k = 0; k < ticks; ++k) {
        const double t = work.rig.time_s;
        sdre_setpoint sp;
        sdre_sim_reference_eval(&cfg.reference, t, &cursor, &sp);
        if (rig_hal.ops->read_inputs(rig_hal.ctx, &buffer.in) != SDRE_HAL_OK) {
            fprintf(stderr, "wcet_tick: %s: rig read failed\n", spec->name);
            exit(2);
        }
        infos[k].cold = !work.controller.ws.structured.warm;
        if (pick != NULL && next < pick_count && pick[next] == k) {
            wcet_record *r = &records[record_count++];
            memset(r, 0, sizeof *r);
            r->kind = RECORD_TICK;
            r->controller = work.controller;
            r->time_s = t;
            r->setpoint = sp;
            r->inputs = buffer.in;
            snprintf(r->label, sizeof r->label, "%s t=%.3f s", spec->name, t);
            ++next;
        }
        (void)sdre_controller_step(&work.controller, &hal, t, &sp, &report);
        infos[k].sweeps = work.controller.ws.structured.sweeps;
        infos[k].status = report.gain_status;
        if (rig_hal.ops->write_outputs(rig_hal.ctx, &buffer.out) != SDRE_HAL_OK) {
            fprintf(stderr, "wcet_tick: %s: rig write failed\n", spec->name);
            exit(2);
        }
        sdre_sim_rig_advance(&work.rig);
    }
    if (work.controller.faults_latched != 0u) {
        fprintf(stderr, "wcet_tick: %s: faults latched (0x%x)\n", spec->name,
                (unsigned)work.controller.faults_latched);
        exit(2);
    }
    return ticks;
}

static int cmp_unsigned(const void *a, const void *b)
{
    const unsigned x = *(const unsigned *)a, y = *(const unsigned *)b;
    return x < y ? -1 : (x > y ? 1 : 0);
}

static bool picked(const unsigned *pick, unsigned n, unsigned k)
{
    unsigned i;
    for (i = 0; i < n; ++i) {
        if (pick[i] == k) {
            return true;
        }
    }
    return false;
}

/* Which ticks of a loop to measure: one every 100 ms, the three solved ticks with the most
 * Aberth sweeps, the first cold starts that solved, and the first held-gain ticks. */
static void prepare_loop(const loop_spec *spec)
{
    unsigned pick[48];
    unsigned n = 0, k, m, ticks;
    ticks = run_loop(spec, NULL, 0);
    for (k = 100u; k < ticks; k += 100u) {
        pick[n++] = k;
    }
    if (spec->method == SDRE_METHOD_STRUCTURED) {
        for (m = 0; m < 3u; ++m) {
            unsigned best = 0, best_sweeps = 0;
            for (k = 1; k < ticks; ++k) { /* tick 0 primes the filters */
                if (infos[k].status == SDRE_OK && infos[k].sweeps > best_sweeps &&
                    !picked(pick, n, k)) {
                    best = k;
                    best_sweeps = infos[k].sweeps;
                }
            }
            if (best_sweeps > 0u) {
                pick[n++] = best;
            }
        }
        for (m = 0, k = 1; k < ticks && m < 3u; ++k) {
            if (infos[k].cold && infos[k].status == SDRE_OK && !picked(pick, n, k)) {
                pick[n++] = k;
                ++m;
            }
        }
    }
    for (m = 0, k = 1; k < ticks && m < 2u; ++k) {
        if (infos[k].status != SDRE_OK && !picked(pick, n, k)) {
            pick[n++] = k;
            ++m;
        }
    }
    qsort(pick, n, sizeof pick[0], cmp_unsigned);
    (void)run_loop(spec, pick, n);
}

/* Probes: the quintic of a solved tick's state, cold start, 0..3 sweeps. */
static void prepare_sweep_probes(const wcet_record *base)
{
    sdre_sdc sdc;
    const sdre_controller_config *cfg = &base->controller.cfg;
    double c[SDRE_MODEL_N + 1];
    unsigned s;
    if (sdre_model_sdc(&cfg->model, base->controller.state, &sdc) != SDRE_OK) {
        fprintf(stderr, "wcet_tick: probe state has no SDC\n");
        exit(2);
    }
    sdre_structured_quintic(&sdc, cfg->q / cfg->r, c);
    for (s = 0; s <= 3u; ++s) {
        wcet_record *r = &records[record_count++];
        memset(r, 0, sizeof *r);
        r->kind = RECORD_POLY_PROBE;
        memcpy(r->quintic, c, sizeof c);
        r->max_sweeps = s;
        snprintf(r->label, sizeof r->label, "probe: sdre_poly_roots, cold, max_sweeps=%u", s);
    }
}

static int prepare(const char *path)
{
    static const loop_spec loops[] = {
        {"paper", SDRE_MODE_PAPER, SDRE_METHOD_STRUCTURED, LOOP_SECONDS},
        {"tracking", SDRE_MODE_TRACKING, SDRE_METHOD_STRUCTURED, LOOP_SECONDS},
        {"paper generic", SDRE_MODE_PAPER, SDRE_METHOD_GENERIC, 1.0},
    };
    unsigned i, first_paper = 0;
    FILE *f;
    for (i = 0; i < sizeof loops / sizeof loops[0]; ++i) {
        const unsigned before = record_count;
        prepare_loop(&loops[i]);
        if (i == 0u) {
            first_paper = before;
        }
    }
    /* the state of the probes: the paper loop's tick at 1 s */
    for (i = first_paper; i < record_count; ++i) {
        if (records[i].time_s > 0.999 && records[i].kind == RECORD_TICK) {
            break;
        }
    }
    {
        const wcet_record base = records[i];
        prepare_sweep_probes(&base);
    }
    f = fopen(path, "wb");
    if (f == NULL || fwrite(&record_count, sizeof record_count, 1, f) != 1 ||
        fwrite(records, sizeof records[0], record_count, f) != record_count || fclose(f) != 0) {
        fprintf(stderr, "wcet_tick: cannot write %s\n", path);
        return 2;
    }
    printf("prepared %u records\n", record_count);
    return 0;
}

static sdre_controller replay_controller;

static int replay(const char *path)
{
    FILE *f = fopen(path, "rb");
    buffer_hal buffer;
    sdre_hal hal;
    unsigned i;
    if (f == NULL || fread(&record_count, sizeof record_count, 1, f) != 1 ||
        record_count > MAX_RECORDS ||
        fread(records, sizeof records[0], record_count, f) != record_count) {
        fprintf(stderr, "wcet_tick: cannot read %s\n", path);
        return 2;
    }
    fclose(f);
    hal.ops = &buffer_ops;
    hal.ctx = &buffer;
    /* what a tick's data can span, for the analyzer's cache-line bound */
    /* structured_controller: without the generic route's workspace, which a tick of the
     * structured route never addresses (sdre_gain_sdc() hands it ws->structured only) */
    printf("sizes,controller=%u,structured_controller=%u,report=%u,io=%u\n",
           (unsigned)sizeof(sdre_controller),
           (unsigned)(sizeof(sdre_controller) - sizeof(sdre_generic_ws)),
           (unsigned)sizeof(sdre_tick_report),
           (unsigned)(sizeof(buffer) + sizeof(hal) + sizeof(sdre_setpoint)));
    for (i = 0; i < record_count; ++i) {
        const wcet_record *r = &records[i];
        if (r->kind == RECORD_TICK) {
            sdre_tick_report report;
            sdre_tick_outcome out;
            replay_controller = r->controller;
            buffer.in = r->inputs;
            wcet_region_begin(i);
            out = sdre_controller_step(&replay_controller, &hal, r->time_s, &r->setpoint,
                                       &report);
            wcet_region_end(i);
            printf("record,%u,%s,outcome=%d,gain=%s,sweeps=%u,cold=%d\n", i, r->label, (int)out,
                   sdre_status_name(report.gain_status),
                   replay_controller.ws.structured.sweeps,
                   r->controller.ws.structured.warm ? 0 : 1);
        } else {
            sdre_complex roots[SDRE_MODEL_N];
            unsigned sweeps = 0;
            sdre_status st;
            memset(roots, 0, sizeof roots);
            wcet_region_begin(i);
            st = sdre_poly_roots(SDRE_MODEL_N, r->quintic, false, r->max_sweeps, roots, &sweeps);
            wcet_region_end(i);
            printf("record,%u,%s,status=%s,sweeps=%u\n", i, r->label, sdre_status_name(st),
                   sweeps);
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "prepare") == 0) {
        return prepare(argv[2]);
    }
    if (argc == 3 && strcmp(argv[1], "replay") == 0) {
        return replay(argv[2]);
    }
    fprintf(stderr, "usage: wcet_tick prepare|replay FILE\n");
    return 2;
}
