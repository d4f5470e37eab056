/* libFuzzer target: every text the host tools read (docs/fuzzing.md). The first byte picks the
 * reader, the rest is its text:
 *   0  sdre-gain --input: sdre_csv_read_line / is_skippable / split / parse_hydraulic, as
 *      tools/gain/sdre_gain_main.c runs them, with line buffers down to 2 bytes
 *   1  sdre-gain --generic: sdre_csv_parse_generic per line, sdre_csv_next_token
 *   2  the reference readers of tools/common/sdre_reference_io.c on a file: hydraulic table,
 *      generic cases, gain-tool outputs, the `# Parameters:` line
 *   3  NAME=VALUE model parameters (tools/common/sdre_cli.c), sdre_csv_parse_double
 *   4  sdre-sil's command line (host_sim/sdre_sil_options.c): NUL-separated arguments
 *   5  sdre-sil --trajectory FILE: the trajectory reader (load_trajectory() of
 *      host_sim/sdre_sil_run.c), reached through sdre_sil_run() with a two-tick run; in the
 *      tracking mode also the smoother and the speed shaping of the accepted table
 *   6  sdre-sil --protocol: a protocol file's text (host_sim/sdre_sim_protocol_io.c), or with
 *      the knob's high bit the qualification form; an accepted protocol evaluated finite and
 *      inside its extent
 *
 * Invariants, any violation aborts (ASan reports every read out of bounds): a reader accepts
 * or rejects, with a status of its enum; what it accepts is what its header promises (field
 * counts, n in range, a parameter set to the strtod() value of its text, the options left
 * consistent); messages are NUL-terminated inside the buffer they were given; outputs are
 * untouched where the header says so.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fuzz_input.h"
#include "sdre.h"
#include "sdre_cli.h"
#include "sdre_csv.h"
#include "sdre_reference.h"
#include "sdre_sil_options.h"
#include "sdre_sil_run.h"
#include "sdre_sim_protocol_io.h"

#define SENTINEL_BYTE 0xA5u

/* One scratch file per process for the readers that take a path (libFuzzer runs one input at
 * a time per process; parallel jobs are separate processes). */
static const char *scratch_path(void)
{
    static char path[64];
    if (path[0] == '\0') {
        const char *dir = getenv("TMPDIR");
        int fd;
        snprintf(path, sizeof path, "%s/sdre-fuzz-XXXXXX", dir != NULL && dir[0] == '/' &&
                                                               strlen(dir) < 40u ? dir : "/tmp");
        fd = mkstemp(path);
        FUZZ_CHECK(fd >= 0);
        close(fd);
    }
    return path;
}

static void write_scratch(const uint8_t *data, size_t size)
{
    FILE *f = fopen(scratch_path(), "wb");
    FUZZ_CHECK(f != NULL);
    FUZZ_CHECK(fwrite(data, 1u, size, f) == size);
    FUZZ_CHECK(fclose(f) == 0);
}

/* The input as a stream, through the C library's own FILE machinery. */
static FILE *open_memory(const uint8_t *data, size_t size)
{
    FILE *f;
    if (size == 0u) {
        return fopen("/dev/null", "r");
    }
    f = fmemopen((void *)(uintptr_t)data, size, "r");
    FUZZ_CHECK(f != NULL);
    return f;
}

static bool terminated_within(const char *buf, size_t size)
{
    return size == 0u || memchr(buf, '\0', size) != NULL;
}

/* sdre-gain --input, line by line; line buffers from 2 bytes to SDRE_CSV_LINE_MAX. */
static void fuzz_hydraulic_lines(const uint8_t *data, size_t size, size_t line_size)
{
    static char line[SDRE_CSV_LINE_MAX + 1];
    char *fields[SDRE_CSV_MAX_FIELDS];
    FILE *f = open_memory(data, size);
    unsigned guard;
    FUZZ_CHECK(line_size >= 2u && line_size <= SDRE_CSV_LINE_MAX);
    line[line_size] = (char)SENTINEL_BYTE; /* the reader keeps to its buffer */
    for (guard = 0; guard <= size + 1u; ++guard) {
        const sdre_csv_line_kind kind = sdre_csv_read_line(f, line, line_size);
        sdre_csv_hydraulic_row row;
        size_t count, i;
        FUZZ_CHECK(line[line_size] == (char)SENTINEL_BYTE);
        FUZZ_CHECK(kind == SDRE_CSV_LINE_OK || kind == SDRE_CSV_LINE_EOF ||
                   kind == SDRE_CSV_LINE_TOO_LONG || kind == SDRE_CSV_LINE_ERROR);
        if (kind == SDRE_CSV_LINE_EOF || kind == SDRE_CSV_LINE_ERROR) {
            break;
        }
        if (kind != SDRE_CSV_LINE_OK) {
            continue;
        }
        FUZZ_CHECK(terminated_within(line, line_size));
        FUZZ_CHECK(strchr(line, '\n') == NULL);
        if (sdre_csv_is_skippable(line)) {
            continue;
        }
        count = sdre_csv_split(line, fields, SDRE_CSV_MAX_FIELDS);
        FUZZ_CHECK(count >= 1u);
        for (i = 0; i < count && i < SDRE_CSV_MAX_FIELDS; ++i) {
            FUZZ_CHECK(fields[i] >= line && fields[i] < line + line_size);
            FUZZ_CHECK(strchr(fields[i], ',') == NULL);
        }
        if (count > SDRE_CSV_MAX_FIELDS) {
            count = SDRE_CSV_MAX_FIELDS;
        }
        memset(&row, SENTINEL_BYTE, sizeof row);
        if (sdre_csv_parse_hydraulic(fields, count, &row)) {
            double v;
            FUZZ_CHECK(count >= SDRE_CSV_HYDRAULIC_INPUTS);
            /* the seven numbers are the fields' own values */
            FUZZ_CHECK(sdre_csv_parse_double(fields[1], &v));
            FUZZ_CHECK(memcmp(&v, &row.x[1], sizeof v) == 0);
            FUZZ_CHECK(sdre_csv_parse_double(fields[6], &v));
            FUZZ_CHECK(memcmp(&v, &row.r, sizeof v) == 0);
        } else {
            FUZZ_CHECK(count < SDRE_CSV_HYDRAULIC_INPUTS ||
                       !sdre_csv_parse_double(fields[0], &row.q) ||
                       !sdre_csv_parse_double(fields[1], &row.q) ||
                       !sdre_csv_parse_double(fields[2], &row.q) ||
                       !sdre_csv_parse_double(fields[3], &row.q) ||
                       !sdre_csv_parse_double(fields[4], &row.q) ||
                       !sdre_csv_parse_double(fields[5], &row.q) ||
                       !sdre_csv_parse_double(fields[6], &row.q));
        }
    }
    fclose(f);
}

/* sdre-gain --generic, line by line, and the tokenizer on each line. */
static void fuzz_generic_lines(const uint8_t *data, size_t size, size_t token_size)
{
    static char line[SDRE_CSV_LINE_MAX];
    static sdre_csv_generic_case c;
    char token[64];
    FILE *f = open_memory(data, size);
    unsigned guard;
    for (guard = 0; guard <= size + 1u; ++guard) {
        const sdre_csv_line_kind kind = sdre_csv_read_line(f, line, sizeof line);
        const char *rest = NULL;
        const char *cursor;
        unsigned tokens = 0u;
        if (kind != SDRE_CSV_LINE_OK && kind != SDRE_CSV_LINE_TOO_LONG) {
            break;
        }
        if (kind != SDRE_CSV_LINE_OK || sdre_csv_is_skippable(line)) {
            continue;
        }
        if (sdre_csv_parse_generic(line, &c, &rest)) {
            FUZZ_CHECK(c.n >= 1u && c.n <= SDRE_CSV_GENERIC_MAX_N);
            FUZZ_CHECK(rest != NULL && rest >= line && rest <= line + strlen(line));
            FUZZ_CHECK(*rest == '\0' || rest[-1] == '|');
        }
        cursor = line;
        while (sdre_csv_next_token(&cursor, token, token_size)) {
            FUZZ_CHECK(strlen(token) < token_size);
            FUZZ_CHECK(token[0] != '\0');
            FUZZ_CHECK(cursor >= line && cursor <= line + strlen(line));
            FUZZ_CHECK(++tokens <= strlen(line));
        }
    }
    fclose(f);
}

static bool read_status_known(sdre_reference_read_status s)
{
    return s == SDRE_REFERENCE_READ_OK || s == SDRE_REFERENCE_READ_CANNOT_OPEN ||
           s == SDRE_REFERENCE_READ_MALFORMED || s == SDRE_REFERENCE_READ_TOO_MANY ||
           s == SDRE_REFERENCE_READ_EMPTY;
}

/* The reference readers on the input as a file; arrays of 1..16 entries, messages of 1..300
 * bytes. */
static void fuzz_reference_files(const uint8_t *data, size_t size, size_t max, size_t message_size)
{
    static sdre_reference_row rows[17];
    static sdre_reference_generic cases[17];
    static sdre_reference_output outputs[17];
    char message[301];
    size_t count, i;
    sdre_reference_read_status st;
    double value;
    const char *path = scratch_path();

    write_scratch(data, size);

    memset(rows, SENTINEL_BYTE, sizeof rows);
    memset(message, SENTINEL_BYTE, sizeof message);
    count = (size_t)-1;
    st = sdre_reference_read_hydraulic(path, rows, max, &count, message, message_size);
    FUZZ_CHECK(read_status_known(st) && st != SDRE_REFERENCE_READ_CANNOT_OPEN);
    FUZZ_CHECK(count <= max);
    FUZZ_CHECK(((const unsigned char *)&rows[max])[0] == SENTINEL_BYTE);
    FUZZ_CHECK(message[message_size] == (char)SENTINEL_BYTE);
    if (st == SDRE_REFERENCE_READ_OK) {
        FUZZ_CHECK(count >= 1u);
    } else {
        FUZZ_CHECK(terminated_within(message, message_size));
    }
    for (i = 0; i < count; ++i) {
        size_t k;
        FUZZ_CHECK(rows[i].line >= 1u);
        for (k = 0; k < SDRE_REFERENCE_N; ++k) {
            FUZZ_CHECK(rows[i].ok || isnan(rows[i].K[k]));
        }
    }

    memset(cases, SENTINEL_BYTE, sizeof cases);
    memset(message, SENTINEL_BYTE, sizeof message);
    count = (size_t)-1;
    st = sdre_reference_read_generic(path, cases, max, &count, message, message_size);
    FUZZ_CHECK(read_status_known(st) && st != SDRE_REFERENCE_READ_CANNOT_OPEN);
    FUZZ_CHECK(count <= max);
    FUZZ_CHECK(((const unsigned char *)&cases[max])[0] == SENTINEL_BYTE);
    FUZZ_CHECK(message[message_size] == (char)SENTINEL_BYTE);
    if (st != SDRE_REFERENCE_READ_OK) {
        FUZZ_CHECK(terminated_within(message, message_size));
    }
    for (i = 0; i < count; ++i) {
        FUZZ_CHECK(cases[i].in.n >= 1u && cases[i].in.n <= SDRE_REFERENCE_GENERIC_MAX_N);
        FUZZ_CHECK(terminated_within(cases[i].status, sizeof cases[i].status));
    }

    memset(outputs, SENTINEL_BYTE, sizeof outputs);
    memset(message, SENTINEL_BYTE, sizeof message);
    count = (size_t)-1;
    st = sdre_reference_read_outputs(path, outputs, max, &count, message, message_size);
    FUZZ_CHECK(read_status_known(st) && st != SDRE_REFERENCE_READ_CANNOT_OPEN);
    FUZZ_CHECK(count <= max);
    FUZZ_CHECK(((const unsigned char *)&outputs[max])[0] == SENTINEL_BYTE);
    FUZZ_CHECK(message[message_size] == (char)SENTINEL_BYTE);
    if (st != SDRE_REFERENCE_READ_OK) {
        FUZZ_CHECK(terminated_within(message, message_size));
    }
    for (i = 0; i < count; ++i) {
        size_t k;
        FUZZ_CHECK(terminated_within(outputs[i].status, sizeof outputs[i].status));
        FUZZ_CHECK(outputs[i].ok == (strcmp(outputs[i].status, "ok") == 0));
        for (k = 0; k < SDRE_REFERENCE_N; ++k) {
            FUZZ_CHECK(outputs[i].ok || isnan(outputs[i].K[k]));
        }
    }

    for (i = 0; i < sdre_model_param_count(); ++i) {
        (void)sdre_reference_read_parameter(path, sdre_model_param_name(i), &value);
    }
    (void)sdre_reference_read_parameter(path, "", &value);
}

/* NAME=VALUE: the named field takes exactly the strtod() value of the text after '=', nothing
 * else changes; any refusal leaves the parameters alone. */
static void fuzz_name_value(const uint8_t *data, size_t size)
{
    char text[512];
    sdre_model_params before, after;
    sdre_cli_param_result res;
    const size_t len = size < sizeof text - 1u ? size : sizeof text - 1u;
    const char *eq;
    double v;

    memcpy(text, data, len);
    text[len] = '\0';
    sdre_model_params_default(&before);
    after = before;
    res = sdre_cli_set_model_param(&after, text);
    FUZZ_CHECK(res == SDRE_CLI_PARAM_SET || res == SDRE_CLI_PARAM_NOT_NAME_VALUE ||
               res == SDRE_CLI_PARAM_UNKNOWN_NAME || res == SDRE_CLI_PARAM_BAD_VALUE);
    FUZZ_CHECK(sdre_cli_param_message(res) != NULL);
    eq = strchr(text, '=');
    if (res != SDRE_CLI_PARAM_SET) {
        FUZZ_CHECK(memcmp(&before, &after, sizeof before) == 0);
    } else {
        char name[512];
        size_t index, i;
        FUZZ_CHECK(eq != NULL && eq > text);
        memcpy(name, text, (size_t)(eq - text));
        name[eq - text] = '\0';
        index = sdre_model_param_find(name);
        FUZZ_CHECK(index < sdre_model_param_count());
        v = strtod(eq + 1, NULL);
        for (i = 0; i < sdre_model_param_count(); ++i) {
            const double *b = sdre_model_param_field(&before, i);
            const double *a = sdre_model_param_field(&after, i);
            FUZZ_CHECK(memcmp(i == index ? &v : b, a, sizeof v) == 0);
        }
    }
    if (eq != NULL) {
        double parsed;
        if (sdre_csv_parse_double(eq + 1, &parsed)) {
            v = strtod(eq + 1, NULL);
            FUZZ_CHECK(memcmp(&v, &parsed, sizeof v) == 0);
        }
    }
}

/* sdre-sil's command line: the input split at NULs into argv[1..]. */
static void fuzz_sil_args(const uint8_t *data, size_t size, size_t message_len, bool no_value)
{
    enum { MAX_ARGS = 64 };
    static sdre_sil_options o;
    static char text[4097];
    char *argv[MAX_ARGS + 1];
    char message[SDRE_SIL_MESSAGE_MAX + 1];
    int argc = 1;
    size_t i;
    const size_t len = size < sizeof text - 1u ? size : sizeof text - 1u;
    sdre_sil_option_status st;

    memcpy(text, data, len);
    text[len] = '\0';
    argv[0] = (char *)"sdre-sil";
    argv[argc++] = text;
    for (i = 0; i < len && argc < MAX_ARGS; ++i) {
        if (text[i] == '\0') {
            argv[argc++] = &text[i + 1u];
        }
    }
    argv[argc] = NULL;
    sdre_sil_options_default(&o);
    memset(message, SENTINEL_BYTE, sizeof message);
    st = sdre_sil_options_parse_args(&o, argc, argv, message, message_len);
    FUZZ_CHECK(st == SDRE_SIL_OPTION_SET || st == SDRE_SIL_OPTION_UNKNOWN ||
               st == SDRE_SIL_OPTION_NEEDS_VALUE || st == SDRE_SIL_OPTION_TAKES_NO_VALUE ||
               st == SDRE_SIL_OPTION_BAD_VALUE || st == SDRE_SIL_OPTION_UNKNOWN_PARAMETER);
    FUZZ_CHECK(message[message_len] == (char)SENTINEL_BYTE);
    if (st != SDRE_SIL_OPTION_SET) {
        FUZZ_CHECK(terminated_within(message, message_len));
    }
    FUZZ_CHECK(terminated_within(o.trajectory_path, sizeof o.trajectory_path));
    FUZZ_CHECK(terminated_within(o.log_path, sizeof o.log_path));
    FUZZ_CHECK(terminated_within(o.metrics_path, sizeof o.metrics_path));
    FUZZ_CHECK(o.trajectory_bandwidth_hz > 0.0 && isfinite(o.trajectory_bandwidth_hz));

    /* every option by name, the first argument as its value (or none) */
    for (i = 0; i < sdre_sil_option_count(); ++i) {
        const sdre_sil_option *opt = sdre_sil_option_at(i);
        FUZZ_CHECK(opt != NULL && sdre_sil_option_find(opt->name) == opt);
        memset(message, SENTINEL_BYTE, sizeof message);
        st = sdre_sil_options_set(&o, opt->name, no_value ? NULL : text, message,
                                  message_len);
        FUZZ_CHECK(message[message_len] == (char)SENTINEL_BYTE);
        if (st != SDRE_SIL_OPTION_SET) {
            FUZZ_CHECK(terminated_within(message, message_len));
        }
    }
    FUZZ_CHECK(sdre_sil_option_at(sdre_sil_option_count()) == NULL);
}

/* A trajectory file through sdre_sil_run(): at most two ticks are simulated, so the run is
 * cheap and the reader is what is exercised. */
static void fuzz_trajectory(const uint8_t *data, size_t size, uint8_t flags)
{
    static sdre_sil_options o;
    static sdre_sil_result result;
    char message[SDRE_SIL_MESSAGE_MAX];
    sdre_sil_run_status st;
    const char *path = scratch_path();

    write_scratch(data, size);
    sdre_sil_options_default(&o);
    FUZZ_CHECK(sdre_sil_options_set(&o, "trajectory", path, message, sizeof message) ==
               SDRE_SIL_OPTION_SET);
    FUZZ_CHECK(sdre_sil_options_set(&o, "duration", "0.002", message, sizeof message) ==
               SDRE_SIL_OPTION_SET);
    FUZZ_CHECK(sdre_sil_options_set(&o, "controller", (flags & 1u) ? "tracking" : "paper",
                                    message, sizeof message) == SDRE_SIL_OPTION_SET);
    FUZZ_CHECK(sdre_sil_options_set(&o, "quiet", NULL, message, sizeof message) ==
               SDRE_SIL_OPTION_SET);
    if (flags & 2u) {
        FUZZ_CHECK(sdre_sil_options_set(&o, "trajectory-bandwidth", "100", message,
                                        sizeof message) == SDRE_SIL_OPTION_SET);
    }
    memset(message, SENTINEL_BYTE, sizeof message);
    st = sdre_sil_run(&o, NULL, &result, message, sizeof message);
    FUZZ_CHECK(st == SDRE_SIL_RUN_COMPLETED || st == SDRE_SIL_RUN_SETUP_FAILED ||
               st == SDRE_SIL_RUN_BAD_OPTIONS || st == SDRE_SIL_RUN_NONFINITE);
    if (st != SDRE_SIL_RUN_COMPLETED) {
        FUZZ_CHECK(terminated_within(message, sizeof message));
    }
    if (st == SDRE_SIL_RUN_COMPLETED || st == SDRE_SIL_RUN_NONFINITE) {
        /* the file was read: at least two samples (the reader's own rule) */
        FUZZ_CHECK(result.trajectory_samples >= 2u);
        /* tracking mode: the speed shaping ran on the accepted table; its report is finite */
        if (flags & 1u) {
            FUZZ_CHECK(result.shaping_rise_limit_m_s > 0.0 && result.shaping_fall_limit_m_s > 0.0);
            FUZZ_CHECK(isfinite(result.shaping_largest_shift_m) &&
                       result.shaping_largest_shift_m >= 0.0);
            FUZZ_CHECK(result.shaping_shifted_samples <= result.trajectory_samples);
            FUZZ_CHECK(isfinite(result.shaping_least_error_m) &&
                       result.shaping_least_error_m >= 0.0);
        }
    }
    FUZZ_CHECK(result.config.reference.trajectory.time_s == NULL);
    FUZZ_CHECK(result.config.reference.trajectory.position_m == NULL);
}

/* A protocol text: accepted means initialised and evaluable everywhere; refused means a
 * terminated message and the protocol untouched. */
static void fuzz_protocol(const uint8_t *data, size_t size, uint8_t knob)
{
    static sdre_protocol p, before;
    static char text[8193];
    char message[SDRE_SIL_MESSAGE_MAX + 1];
    const size_t message_len = 1u + (knob & 0x7Fu) * 4u;
    const size_t skip = (knob & 0x80u) ? 14u : 0u; /* room for "qualification:" */
    const size_t len = size < sizeof text - 1u - skip ? size : sizeof text - 1u - skip;
    bool ok;
    memcpy(text, "qualification:", skip);
    memcpy(text + skip, data, len);
    text[skip + len] = '\0';
    memset(&p, SENTINEL_BYTE, sizeof p);
    memcpy(&before, &p, sizeof p);
    memset(message, SENTINEL_BYTE, sizeof message);
    ok = skip > 0u ? sdre_sim_protocol_from_spec(text, 0.0, &p, message, message_len)
                   : sdre_sim_protocol_parse(text, "fuzz", 0.0, &p, message, message_len);
    FUZZ_CHECK(message[message_len] == (char)SENTINEL_BYTE);
    if (!ok) {
        FUZZ_CHECK(terminated_within(message, message_len));
        FUZZ_CHECK(memcmp(&p, &before, sizeof p) == 0);
        return;
    }
    FUZZ_CHECK(p.ready && p.count >= 1u && p.count <= SDRE_PROTOCOL_MAX_BLOCKS);
    FUZZ_CHECK(isfinite(p.start_s[p.count]) && p.min_position_m <= p.max_position_m);
    {
        size_t i;
        for (i = 0; i <= 64u; ++i) {
            sdre_flat_reference r;
            sdre_protocol_where w;
            const double t = p.start_s[p.count] * (double)i / 64.0;
            /* a huge amplitude at a high frequency may overflow: refused, never non-finite */
            if (sdre_protocol_eval(&p, t, &r, &w) == SDRE_OK) {
                FUZZ_CHECK(isfinite(r.y[0]) && isfinite(r.y[5]));
                FUZZ_CHECK(r.y[0] >= p.min_position_m - 1e-9 * (1.0 + fabs(p.min_position_m)) &&
                           r.y[0] <= p.max_position_m + 1e-9 * (1.0 + fabs(p.max_position_m)));
                FUZZ_CHECK(w.block >= -1 && w.block < (int32_t)p.count && w.cycle >= -1);
            }
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    uint8_t selector, knob;
    if (size < 2u) {
        return 0;
    }
    selector = data[0];
    knob = data[1];
    data += 2;
    size -= 2u;
    switch (selector % 7u) {
    case 0:
        /* small buffers exercise TOO_LONG; the tool's own size now and then */
        fuzz_hydraulic_lines(data, size, (knob & 0x80u) ? SDRE_CSV_LINE_MAX : 2u + (knob & 0x7Fu));
        break;
    case 1:
        fuzz_generic_lines(data, size, 1u + (knob % 63u));
        break;
    case 2:
        fuzz_reference_files(data, size, 1u + (knob % 16u), 1u + (size_t)knob);
        break;
    case 3:
        fuzz_name_value(data, size);
        break;
    case 4:
        fuzz_sil_args(data, size, (knob & 0x80u) ? SDRE_SIL_MESSAGE_MAX : 1u + (knob & 0x3Fu),
                      (knob & 0x40u) != 0u);
        break;
    case 5:
        fuzz_trajectory(data, size, knob);
        break;
    default:
        fuzz_protocol(data, size, knob);
        break;
    }
    return 0;
}
