/*
 * sdre_sil: one sdre-sil run from MATLAB or Octave (docs/octave.md).
 *
 *   [t, y, u, info] = sdre_sil()          the paper scenario
 *   [t, y, u, info] = sdre_sil(options)   a struct of sdre-sil's options
 *
 * Field names are sdre-sil's long option names with '_' for '-' (position_filter_hz). A value
 * is a text (exactly what the command line takes), a real scalar (formatted for the option),
 * or true/false for --quiet and --noise. Repeatable options (plant_param, model_param, fault)
 * also take a cell array of texts, applied in order; plant_param and model_param also take a
 * struct of numbers (struct('beta', 1.2e9)). Everything goes through the option table
 * (sdre_sil_options.h) and sdre_sil_run(), the same code as sdre-sil's.
 *
 * t, y, u: one row per tick: time (s), the plant's true position (m, the position the metrics'
 * error uses; not the sensor reading) and the command written to the valve (V). info: the
 * metrics, the fields and values of sdre-sil's --metrics JSON (null there is NaN here). The
 * table is printed unless options.quiet is true, as sdre-sil prints it.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mex.h"
#include "sdre.h"
#include "sdre_mex_args.h"
#include "sdre_sil_options.h"
#include "sdre_sil_output.h"
#include "sdre_sil_run.h"

#define USAGE "[t, y, u, info] = sdre_sil([options])"

/* t, y, u of every tick, in malloc'd arrays that grow (a MATLAB error must not leave the run
 * half-way, so nothing in the run may raise one). */
typedef struct recording {
    double *t, *y, *u;
    size_t count, capacity;
    bool out_of_memory;
} recording;

static void record_tick(void *user, const sdre_sim_tick *tick)
{
    recording *rec = (recording *)user;
    if (rec->out_of_memory) {
        return;
    }
    if (rec->count == rec->capacity) {
        const size_t capacity = rec->capacity == 0u ? 8192u : 2u * rec->capacity;
        double *t = (double *)realloc(rec->t, capacity * sizeof(double));
        double *y, *u;
        if (t != NULL) {
            rec->t = t;
        }
        y = t != NULL ? (double *)realloc(rec->y, capacity * sizeof(double)) : NULL;
        if (y != NULL) {
            rec->y = y;
        }
        u = y != NULL ? (double *)realloc(rec->u, capacity * sizeof(double)) : NULL;
        if (u == NULL) {
            rec->out_of_memory = true;
            return;
        }
        rec->u = u;
        rec->capacity = capacity;
    }
    rec->t[rec->count] = tick->time_s;
    rec->y[rec->count] = tick->true_state[SDRE_X_Y];
    rec->u[rec->count] = tick->report->u_V;
    ++rec->count;
}

static void recording_free(recording *rec)
{
    free(rec->t);
    free(rec->y);
    free(rec->u);
    memset(rec, 0, sizeof(*rec));
}

static void print_to_console(void *user, const char *text)
{
    (void)user;
    mexPrintf("%s", text);
}

/* Set option @p opt from one text (NULL for a flag), raising the gateway's errors. */
static void set_text(sdre_sil_options *o, const sdre_sil_option *opt, const char *field,
                     const char *text)
{
    char message[SDRE_SIL_MESSAGE_MAX];
    const sdre_sil_option_status status =
        sdre_sil_options_set(o, opt->name, text, message, sizeof(message));
    if (status == SDRE_SIL_OPTION_SET) {
        return;
    }
    if (status == SDRE_SIL_OPTION_UNKNOWN_PARAMETER) {
        sdre_mex_error("sdre:unknownParameter", "options.%s: %s", field, message);
    }
    sdre_mex_error("sdre:invalidOption", "options.%s: %s", field, message);
}

/* A real scalar as the option's text: integers without exponent or fraction (counts, seeds),
 * other numbers with 17 digits, which parse back to the same double. */
static void number_text(double v, char *text, size_t text_len)
{
    if (v == floor(v) && fabs(v) < 9.2e18) {
        snprintf(text, text_len, "%.0f", v);
    } else {
        snprintf(text, text_len, "%.17g", v);
    }
}

/* One value (not a cell or struct) of option @p opt. */
static void apply_value(sdre_sil_options *o, const sdre_sil_option *opt, const char *field,
                        const mxArray *value)
{
    static char text[SDRE_SIL_PATH_MAX];
    char what[96];
    snprintf(what, sizeof(what), "options.%s", field);
    if (mxIsChar(value)) {
        if (opt->kind == SDRE_SIL_ARG_FLAG) {
            sdre_mex_error("sdre:invalidInput", "%s must be true or false", what);
        }
        sdre_mex_text(value, text, sizeof(text), what);
        set_text(o, opt, field, text);
        return;
    }
    if (mxIsLogical(value) && mxGetNumberOfElements(value) == 1u) {
        const bool on = mxIsLogicalScalarTrue(value);
        if (opt->kind == SDRE_SIL_ARG_FLAG) {
            if (on) {
                set_text(o, opt, field, NULL);
            }
            return; /* false: the default */
        }
        if (opt->kind == SDRE_SIL_ARG_ON_OFF) {
            set_text(o, opt, field, on ? "on" : "off");
            return;
        }
        sdre_mex_error("sdre:invalidInput", "%s must be a number or a text, not logical", what);
    }
    if (mxIsNumeric(value)) {
        const double v = sdre_mex_number(value, what);
        if (opt->kind == SDRE_SIL_ARG_FLAG) {
            if (v != 0.0) {
                set_text(o, opt, field, NULL);
            }
            return;
        }
        if (opt->kind == SDRE_SIL_ARG_ON_OFF) {
            set_text(o, opt, field, v != 0.0 ? "on" : "off");
            return;
        }
        if (opt->kind == SDRE_SIL_ARG_NAME_VALUE) {
            sdre_mex_error("sdre:invalidInput",
                           "%s takes 'NAME=VALUE' texts or a struct of numbers", what);
        }
        number_text(v, text, sizeof(text));
        set_text(o, opt, field, text);
        return;
    }
    sdre_mex_error("sdre:invalidInput", "%s must be a text or a real scalar", what);
}

/* A struct of numbers for a NAME=VALUE option: every field NAME=value, in order. */
static void apply_struct(sdre_sil_options *o, const sdre_sil_option *opt, const char *field,
                         const mxArray *value)
{
    int i, nfields;
    if (opt->kind != SDRE_SIL_ARG_NAME_VALUE) {
        sdre_mex_error("sdre:invalidInput", "options.%s takes no struct", field);
    }
    if (mxGetNumberOfElements(value) != 1u) {
        sdre_mex_error("sdre:invalidInput", "options.%s must be a scalar struct", field);
    }
    nfields = mxGetNumberOfFields(value);
    for (i = 0; i < nfields; ++i) {
        const char *name = mxGetFieldNameByNumber(value, i);
        const mxArray *v = mxGetFieldByNumber(value, 0, i);
        char what[128], text[128];
        snprintf(what, sizeof(what), "options.%s.%s", field, name);
        if (v == NULL) {
            sdre_mex_error("sdre:invalidInput", "%s is not set", what);
        }
        snprintf(text, sizeof(text), "%.40s=%.17g", name, sdre_mex_number(v, what));
        set_text(o, opt, field, text);
    }
}

/* options.<field> = value. */
static void apply_field(sdre_sil_options *o, const char *field, const mxArray *value)
{
    char name[64];
    size_t i, len = strlen(field);
    const sdre_sil_option *opt = NULL;
    if (len < sizeof(name)) {
        for (i = 0; i <= len; ++i) {
            name[i] = field[i] == '_' ? '-' : field[i];
        }
        opt = sdre_sil_option_find(name);
    }
    if (opt == NULL) {
        sdre_mex_error("sdre:unknownOption",
                       "options.%s is no option of sdre-sil (sdre-sil --help; '-' becomes '_')",
                       field);
    }
    if (opt->kind == SDRE_SIL_ARG_ACTION) {
        sdre_mex_error("sdre:invalidOption", "options.%s is a command-line action of sdre-sil",
                       field);
    }
    if (value == NULL) {
        sdre_mex_error("sdre:invalidInput", "options.%s is not set", field);
    }
    if (mxIsCell(value)) {
        const size_t n = mxGetNumberOfElements(value);
        if (!opt->repeatable) {
            sdre_mex_error("sdre:invalidInput", "options.%s takes one value, not a cell array",
                           field);
        }
        for (i = 0; i < n; ++i) {
            const mxArray *item = mxGetCell(value, (mwIndex)i);
            if (item == NULL || !mxIsChar(item)) {
                sdre_mex_error("sdre:invalidInput", "options.%s{%u} must be a text", field,
                               (unsigned)(i + 1u));
            }
            apply_value(o, opt, field, item);
        }
        return;
    }
    if (mxIsStruct(value)) {
        apply_struct(o, opt, field, value);
        return;
    }
    apply_value(o, opt, field, value);
}

static mxArray *column(const double *v, size_t n)
{
    mxArray *a = mxCreateDoubleMatrix((mwSize)n, 1, mxREAL);
    if (n > 0u) {
        memcpy(mxGetData(a), v, n * sizeof(double));
    }
    return a;
}

/* The metrics as a 1 x 1 struct, one field per JSON key. */
static mxArray *info_struct(const sdre_sil_result *result)
{
    sdre_sil_metric list[SDRE_SIL_METRIC_COUNT];
    const char *keys[SDRE_SIL_METRIC_COUNT];
    mxArray *info;
    size_t i;
    sdre_sil_metrics_list(result, list);
    for (i = 0; i < SDRE_SIL_METRIC_COUNT; ++i) {
        keys[i] = list[i].key;
    }
    info = mxCreateStructMatrix(1, 1, (int)SDRE_SIL_METRIC_COUNT, keys);
    for (i = 0; i < SDRE_SIL_METRIC_COUNT; ++i) {
        const sdre_sil_metric *m = &list[i];
        mxArray *v;
        switch (m->kind) {
        case SDRE_SIL_VALUE_NUMBER:
            v = mxCreateDoubleScalar(isfinite(m->number) ? m->number : (double)NAN);
            break;
        case SDRE_SIL_VALUE_COUNT:
            v = mxCreateDoubleScalar((double)m->count);
            break;
        case SDRE_SIL_VALUE_BOOL:
            v = mxCreateLogicalScalar(m->flag);
            break;
        case SDRE_SIL_VALUE_NAMES: {
            size_t k;
            v = mxCreateCellMatrix(1, (mwSize)m->name_count);
            for (k = 0; k < m->name_count; ++k) {
                mxSetCell(v, (mwIndex)k, mxCreateString(m->names[k]));
            }
            break;
        }
        case SDRE_SIL_VALUE_TEXT:
        default:
            v = mxCreateString(m->text);
            break;
        }
        mxSetFieldByNumber(info, 0, (int)i, v);
    }
    return info;
}

void mexFunction(int nlhs, mxArray *plhs[], int nrhs, const mxArray *prhs[])
{
    static sdre_sil_options options; /* 13 KiB: not on the stack */
    static sdre_sil_result result;
    char message[SDRE_SIL_MESSAGE_MAX];
    recording rec;
    sdre_sil_hooks hooks;
    sdre_sil_run_status status;

    sdre_mex_check_counts(nlhs, 4, nrhs, 0, 1, USAGE);
    sdre_sil_options_default(&options);
    if (nrhs == 1 && !(sdre_mex_is_empty(prhs[0]) && !mxIsStruct(prhs[0]))) {
        int i, nfields;
        if (!mxIsStruct(prhs[0]) || mxGetNumberOfElements(prhs[0]) != 1u) {
            sdre_mex_error("sdre:invalidInput", "options must be a scalar struct or []");
        }
        nfields = mxGetNumberOfFields(prhs[0]);
        for (i = 0; i < nfields; ++i) {
            apply_field(&options, mxGetFieldNameByNumber(prhs[0], i),
                        mxGetFieldByNumber(prhs[0], 0, i));
        }
    }

    memset(&rec, 0, sizeof(rec));
    hooks.on_tick = record_tick;
    hooks.tick_user = &rec;
    hooks.print = print_to_console;
    hooks.print_user = NULL;
    status = sdre_sil_run(&options, &hooks, &result, message, sizeof(message));
    if (status == SDRE_SIL_RUN_COMPLETED && rec.out_of_memory) {
        recording_free(&rec);
        sdre_mex_error("sdre:outOfMemory", "no memory for the %u ticks of t, y, u",
                       (unsigned)result.metrics.ticks);
    }
    if (status != SDRE_SIL_RUN_COMPLETED) {
        recording_free(&rec);
        switch (status) {
        case SDRE_SIL_RUN_BAD_OPTIONS:
            sdre_mex_error("sdre:invalidOption", "%s", message);
            break;
        case SDRE_SIL_RUN_NONFINITE:
            sdre_mex_error("sdre:nonFinite", "%s at t = %.3f s", message,
                           result.metrics.sim_seconds);
            break;
        case SDRE_SIL_RUN_SETUP_FAILED:
        case SDRE_SIL_RUN_COMPLETED:
        default:
            sdre_mex_error("sdre:setupFailed", "%s", message);
            break;
        }
    }
    plhs[0] = column(rec.t, rec.count);
    if (nlhs > 1) {
        plhs[1] = column(rec.y, rec.count);
    }
    if (nlhs > 2) {
        plhs[2] = column(rec.u, rec.count);
    }
    if (nlhs > 3) {
        plhs[3] = info_struct(&result);
    }
    recording_free(&rec);
}
