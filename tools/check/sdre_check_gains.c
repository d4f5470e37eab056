/**
 * @file sdre_check_gains.c
 * @brief sdre-check-gains: compares gains with the 60-digit reference or with another build's
 *        gains, with the reference metric e (sdre_reference.h). Used by the tool and target tests.
 *
 *   sdre-check-gains reference REFERENCE.csv OUTPUT.csv [MAX_E] [--edge-resolution REL]
 *       OUTPUT holds one `status,K1..K5` line per row of REFERENCE (sdre-gain, gain_rows):
 *       every status must agree (ok against ok, anything else against not_stabilizable) and
 *       every ok row's e at most MAX_E (default: no bound). With --edge-resolution, an ok row
 *       whose spool position is within REL (relative) of a dead-band edge of the reference's
 *       `# Parameters:` line may answer no_convergence (counted; the generic route's limit,
 *       SDRE_GENERIC_EDGE_RESOLUTION).
 *   sdre-check-gains outputs HOST.csv TARGET.csv MAX_E
 *       two such outputs of the same rows (a target and the host build): statuses identical,
 *       e of each target gain against the host's at most MAX_E.
 *   sdre-check-gains demo HOST.txt TARGET.txt MAX_E MAX_POSITION_M MAX_COMMAND_V
 *       two outputs of the target demo (firmware/ports/cortex_m7/target_demo.c): gain lines
 *       as above (IEEE bit patterns), the closed-loop traces of the paper law ("tick" lines) and
 *       of the tracking mode ("track" lines), each with the same bounds (same outcome every
 *       printed tick, |y_target - y_host| <= MAX_POSITION_M, |u_target - u_host| <=
 *       MAX_COMMAND_V), and the target's "RESULT PASS".
 * Exit status: 0 within the bounds, 1 outside them (or a NaN), 2 usage or unreadable input.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sdre_reference.h"
#include "sdre_version.h"

#define MAX_ROWS 8192
#define MAX_TICKS 65536

enum { CHECK_PASS = 0, CHECK_FAIL = 1, CHECK_USAGE = 2 };

static sdre_reference_row g_reference[MAX_ROWS];
static sdre_reference_output g_first[MAX_ROWS];
static sdre_reference_output g_second[MAX_ROWS];
static double g_errors[MAX_ROWS];
static double g_sorted[MAX_ROWS];
static size_t g_error_rows[MAX_ROWS];

static void usage(FILE *f)
{
    fprintf(f, "usage: sdre-check-gains reference REFERENCE.csv OUTPUT.csv [MAX_E] "
               "[--edge-resolution REL]\n"
               "       sdre-check-gains outputs HOST.csv TARGET.csv MAX_E\n"
               "       sdre-check-gains demo HOST.txt TARGET.txt MAX_E MAX_POSITION_M "
               "MAX_COMMAND_V\n"
               "       sdre-check-gains --version | --help\n"
               "e = max_i |K_i - K*_i| s_i / sum_j |K*_j| s_j, s = (2.2 m/s, 0.2 m, 6e6 Pa, "
               "5000 V/s, 10 V)\n"
               "exit status: 0 within the bounds, 1 outside (or NaN), 2 usage or input error\n");
}

static int parse_bound(const char *text, double *value)
{
    double v;
    if (!sdre_csv_parse_double(text, &v) || !(v >= 0.0)) {
        fprintf(stderr, "sdre-check-gains: '%s' is not a bound (a number >= 0)\n", text);
        return 0;
    }
    *value = v;
    return 1;
}

/* Largest relative difference of the entries (absolute where the reference entry is 0). */
static double entry_relative_difference(const double *K, const double *K_ref)
{
    double worst = 0.0;
    size_t i;
    for (i = 0u; i < SDRE_REFERENCE_N; ++i) {
        const double d = fabs(K[i] - K_ref[i]);
        const double r = K_ref[i] != 0.0 ? d / fabs(K_ref[i]) : d;
        if (!(r <= worst)) {
            worst = r;
        }
    }
    return worst;
}

/* Distance in units in the last place, through the ordered integer image of the doubles. */
static uint64_t ulp_distance(double a, double b)
{
    int64_t ia;
    int64_t ib;
    memcpy(&ia, &a, sizeof ia);
    memcpy(&ib, &b, sizeof ib);
    if (ia < 0) {
        ia = INT64_MIN - ia;
    }
    if (ib < 0) {
        ib = INT64_MIN - ib;
    }
    return ia > ib ? (uint64_t)ia - (uint64_t)ib : (uint64_t)ib - (uint64_t)ia;
}

static void print_stats(const char *label, size_t compared, const sdre_reference_stats *st)
{
    printf("%s: compared %lu, e_median %.3e, e_max %.3e (row %lu), NaN %lu\n", label,
           (unsigned long)compared, st->median, st->max,
           compared > 0u ? (unsigned long)g_error_rows[st->max_index] : 0ul,
           (unsigned long)st->nan_count);
}

static int read_failed(sdre_reference_read_status status, const char *message)
{
    if (status != SDRE_REFERENCE_READ_OK) {
        fprintf(stderr, "sdre-check-gains: %s\n", message);
        return 1;
    }
    return 0;
}

static int check_reference(const char *ref_path, const char *out_path, double max_e,
                           double edge_resolution)
{
    double v_ep = 0.0;
    double v_en = 0.0;
    size_t unresolved = 0u;
    char message[256];
    size_t ref_count = 0u;
    size_t out_count = 0u;
    size_t compared = 0u;
    size_t mismatches = 0u;
    double entry_max = 0.0;
    sdre_reference_stats st;
    size_t i;
    if (read_failed(sdre_reference_read_hydraulic(ref_path, g_reference, MAX_ROWS, &ref_count,
                                                  message, sizeof message), message) ||
        read_failed(sdre_reference_read_outputs(out_path, g_first, MAX_ROWS, &out_count,
                                                message, sizeof message), message)) {
        return CHECK_USAGE;
    }
    if (edge_resolution > 0.0 && (!sdre_reference_read_parameter(ref_path, "vep", &v_ep) ||
                                  !sdre_reference_read_parameter(ref_path, "ven", &v_en))) {
        fprintf(stderr, "sdre-check-gains: %s: no vep and ven in a '# Parameters:' line\n",
                ref_path);
        return CHECK_USAGE;
    }
    if (out_count != ref_count) {
        printf("FAIL: %lu lines of output for %lu reference rows\n", (unsigned long)out_count,
               (unsigned long)ref_count);
        return CHECK_FAIL;
    }
    for (i = 0u; i < ref_count; ++i) {
        const sdre_reference_row *ref = &g_reference[i];
        const sdre_reference_output *out = &g_first[i];
        double r;
        if (ref->ok && strcmp(out->status, "no_convergence") == 0 &&
            sdre_reference_edge_distance(ref, v_ep, v_en) < edge_resolution) {
            ++unresolved;
            continue;
        }
        if (ref->ok != out->ok) {
            if (mismatches < 10u) {
                printf("status mismatch: row %lu (line %lu): reference %s, output '%s'\n",
                       (unsigned long)i, (unsigned long)ref->line,
                       ref->ok ? "ok" : "not_stabilizable", out->status);
            }
            ++mismatches;
            continue;
        }
        if (!ref->ok) {
            continue;
        }
        g_errors[compared] = sdre_reference_error(out->K, ref->K);
        g_error_rows[compared] = i;
        ++compared;
        r = entry_relative_difference(out->K, ref->K);
        if (!(r <= entry_max)) {
            entry_max = r;
        }
    }
    sdre_reference_stats_of(g_errors, compared, g_sorted, &st);
    printf("rows %lu, status mismatches %lu, entry relative difference max %.3e\n",
           (unsigned long)ref_count, (unsigned long)mismatches, entry_max);
    if (edge_resolution > 0.0) {
        printf("no_convergence within %.1e of a dead-band edge (allowed): %lu\n",
               edge_resolution, (unsigned long)unresolved);
    }
    print_stats("against the reference", compared, &st);
    if (mismatches > 0u || (compared > 0u && !(st.max <= max_e))) {
        printf("FAIL (bound e <= %.1e)\n", max_e);
        return CHECK_FAIL;
    }
    printf("PASS (bound e <= %.1e)\n", max_e);
    return CHECK_PASS;
}

/* Compares two sets of gains of the same rows; returns the number of failures. */
static size_t compare_gain_sets(const sdre_reference_output *host, size_t host_count,
                                const sdre_reference_output *target, size_t target_count,
                                double max_e, const char *label)
{
    size_t failures = 0u;
    size_t compared = 0u;
    size_t identical = 0u;
    uint64_t ulp_max = 0u;
    double entry_max = 0.0;
    sdre_reference_stats st;
    size_t i;
    if (host_count != target_count) {
        printf("FAIL: %s: %lu rows on the target, %lu on the host\n", label,
               (unsigned long)target_count, (unsigned long)host_count);
        return 1u;
    }
    for (i = 0u; i < host_count; ++i) {
        size_t j;
        double r;
        bool same = true;
        if (strcmp(host[i].status, target[i].status) != 0) {
            printf("FAIL: %s: row %lu: status %s on the target, %s on the host\n", label,
                   (unsigned long)i, target[i].status, host[i].status);
            ++failures;
            continue;
        }
        if (!host[i].ok) {
            continue;
        }
        g_errors[compared] = sdre_reference_error(target[i].K, host[i].K);
        g_error_rows[compared] = i;
        if (!(g_errors[compared] <= max_e)) {
            printf("FAIL: %s: row %lu: e = %.3e > %.1e\n", label, (unsigned long)i,
                   g_errors[compared], max_e);
            ++failures;
        }
        ++compared;
        r = entry_relative_difference(target[i].K, host[i].K);
        if (!(r <= entry_max)) {
            entry_max = r;
        }
        for (j = 0u; j < SDRE_REFERENCE_N; ++j) {
            const uint64_t d = ulp_distance(target[i].K[j], host[i].K[j]);
            ulp_max = d > ulp_max ? d : ulp_max;
            same = same && memcmp(&target[i].K[j], &host[i].K[j], sizeof(double)) == 0;
        }
        identical += same ? 1u : 0u;
    }
    sdre_reference_stats_of(g_errors, compared, g_sorted, &st);
    print_stats(label, compared, &st);
    printf("%s: rows %lu, bit-identical %lu, entry relative difference max %.3e, "
           "ulp max %llu, bound e <= %.1e\n",
           label, (unsigned long)host_count, (unsigned long)identical, entry_max,
           (unsigned long long)ulp_max, max_e);
    return failures;
}

static int check_outputs(const char *host_path, const char *target_path, double max_e)
{
    char message[256];
    size_t host_count = 0u;
    size_t target_count = 0u;
    size_t failures;
    if (read_failed(sdre_reference_read_outputs(host_path, g_first, MAX_ROWS, &host_count,
                                                message, sizeof message), message) ||
        read_failed(sdre_reference_read_outputs(target_path, g_second, MAX_ROWS, &target_count,
                                                message, sizeof message), message)) {
        return CHECK_USAGE;
    }
    failures = compare_gain_sets(g_first, host_count, g_second, target_count, max_e,
                                 "target vs host gains");
    printf(failures == 0u ? "PASS\n" : "FAIL (%lu)\n", (unsigned long)failures);
    return failures == 0u ? CHECK_PASS : CHECK_FAIL;
}

/* ---- the target demo's output ---------------------------------------------------------------- */

typedef struct demo_tick {
    unsigned long tick;
    unsigned long outcome;
    double y_m;
    double u_V;
} demo_tick;

/* The two closed-loop traces: the paper law and the tracking mode. */
enum { DEMO_TRACES = 2, DEMO_SUMMARIES = 6 };
static const char *const k_trace_keys[DEMO_TRACES] = {"tick", "track"};
static const char *const k_trace_names[DEMO_TRACES] = {"closed loop", "tracking loop"};

typedef struct demo_output {
    size_t gain_count;
    size_t tick_count[DEMO_TRACES];
    bool result_pass;
    char summaries[DEMO_SUMMARIES][256];
} demo_output;

static demo_tick g_ticks_host[DEMO_TRACES][MAX_TICKS];
static demo_tick g_ticks_target[DEMO_TRACES][MAX_TICKS];
static const char *const k_summary_keys[DEMO_SUMMARIES] = {
    "loop_init", "gain_summary", "loop_summary", "track_init", "track_summary", "RESULT"};

/* "0x" and 16 hex digits: the IEEE bit pattern of a double. */
static bool parse_bits(const char *text, double *value)
{
    uint64_t bits = 0u;
    size_t i;
    if (text[0] != '0' || text[1] != 'x' || strlen(text) != 18u) {
        return false;
    }
    for (i = 2u; i < 18u; ++i) {
        const char c = text[i];
        unsigned digit;
        if (c >= '0' && c <= '9') {
            digit = (unsigned)(c - '0');
        } else if (c >= 'a' && c <= 'f') {
            digit = (unsigned)(c - 'a') + 10u;
        } else {
            return false;
        }
        bits = (bits << 4u) | digit;
    }
    memcpy(value, &bits, sizeof *value);
    return true;
}

static bool parse_unsigned(const char *text, unsigned long *value)
{
    char *end = NULL;
    unsigned long v = strtoul(text, &end, 10);
    if (end == text || *end != '\0') {
        return false;
    }
    *value = v;
    return true;
}

/* Copies at most size - 1 characters of src and terminates dst. */
static void copy_truncated(char *dst, size_t size, const char *src)
{
    size_t len = strlen(src);
    if (len >= size) {
        len = size - 1u;
    }
    memcpy(dst, src, len);
    dst[len] = '\0';
}

static int read_demo(const char *path, sdre_reference_output *gains,
                     demo_tick ticks[DEMO_TRACES][MAX_TICKS], demo_output *out)
{
    static char line[SDRE_CSV_LINE_MAX];
    char *fields[SDRE_CSV_MAX_FIELDS];
    char whole[256];
    FILE *f = fopen(path, "r");
    size_t line_no = 0u;
    memset(out, 0, sizeof *out);
    if (f == NULL) {
        fprintf(stderr, "sdre-check-gains: %s: cannot open\n", path);
        return 0;
    }
    while (sdre_csv_read_line(f, line, sizeof line) == SDRE_CSV_LINE_OK) {
        size_t n;
        size_t k;
        size_t trace = DEMO_TRACES;
        bool bad = false;
        ++line_no;
        copy_truncated(whole, sizeof whole, line);
        n = sdre_csv_split(line, fields, SDRE_CSV_MAX_FIELDS);
        for (k = 0u; k < DEMO_TRACES; ++k) {
            trace = strcmp(fields[0], k_trace_keys[k]) == 0 ? k : trace;
        }
        if (strcmp(fields[0], "gain") == 0) {
            sdre_reference_output *g = &gains[out->gain_count];
            bad = out->gain_count >= MAX_ROWS || n < 3u + SDRE_REFERENCE_N ||
                  strlen(fields[2]) >= sizeof g->status;
            if (!bad) {
                strcpy(g->status, fields[2]);
                g->ok = strcmp(fields[2], "ok") == 0;
                g->line = line_no;
                for (k = 0u; k < SDRE_REFERENCE_N; ++k) {
                    g->K[k] = (double)NAN;
                    bad = bad || (g->ok && !parse_bits(fields[3u + k], &g->K[k]));
                }
                ++out->gain_count;
            }
        } else if (trace < DEMO_TRACES) {
            /* the index stays inside the array; a trace longer than it is rejected here */
            demo_tick *t = &ticks[trace][out->tick_count[trace] % MAX_TICKS];
            double position_m = 0.0;
            bad = out->tick_count[trace] >= MAX_TICKS || n < 6u ||
                  !parse_unsigned(fields[1], &t->tick) ||
                  !parse_unsigned(fields[2], &t->outcome) || !parse_bits(fields[3], &position_m) ||
                  !parse_bits(fields[4], &t->y_m) || !parse_bits(fields[5], &t->u_V);
            if (!bad) {
                ++out->tick_count[trace];
            }
        } else {
            for (k = 0u; k < DEMO_SUMMARIES; ++k) {
                if (strncmp(fields[0], k_summary_keys[k], strlen(k_summary_keys[k])) == 0) {
                    copy_truncated(out->summaries[k], sizeof out->summaries[k], whole);
                }
            }
            out->result_pass = out->result_pass || strcmp(whole, "RESULT PASS") == 0;
        }
        if (bad) {
            fprintf(stderr, "sdre-check-gains: %s:%lu: malformed demo line\n", path,
                    (unsigned long)line_no);
            fclose(f);
            return 0;
        }
    }
    fclose(f);
    return 1;
}

/* One closed-loop trace of the target against the host's; returns the number of failures. */
static size_t compare_traces(const char *name, const demo_tick *host, size_t host_count,
                             const demo_tick *target, size_t target_count, double max_position_m,
                             double max_command_V)
{
    size_t failures = 0u;
    size_t outcome_differences = 0u;
    double dy = 0.0;
    double du = 0.0;
    size_t i;
    if (host_count != target_count || host_count == 0u) {
        printf("FAIL: %s: %lu trace lines on the target, %lu on the host\n", name,
               (unsigned long)target_count, (unsigned long)host_count);
        ++failures;
    }
    for (i = 0u; i < host_count && i < target_count; ++i) {
        const demo_tick *h = &host[i];
        const demo_tick *t = &target[i];
        const double ey = fabs(t->y_m - h->y_m);
        const double eu = fabs(t->u_V - h->u_V);
        outcome_differences += (h->tick != t->tick || h->outcome != t->outcome) ? 1u : 0u;
        dy = (ey <= dy) ? dy : ey; /* a NaN replaces the largest and then fails the bound */
        du = (eu <= du) ? du : eu;
    }
    printf("%s: %lu trace points, outcome differences %lu, max |dy| %.3e m (bound "
           "%.1e), max |du| %.3e V (bound %.1e)\n",
           name, (unsigned long)host_count, (unsigned long)outcome_differences, dy,
           max_position_m, du, max_command_V);
    if (outcome_differences > 0u || !(dy <= max_position_m) || !(du <= max_command_V)) {
        printf("FAIL: %s differs from the host beyond the bounds\n", name);
        ++failures;
    }
    return failures;
}

static int check_demo(const char *host_path, const char *target_path, double max_e,
                      double max_position_m, double max_command_V)
{
    demo_output host;
    demo_output target;
    size_t failures;
    size_t i;
    if (!read_demo(host_path, g_first, g_ticks_host, &host) ||
        !read_demo(target_path, g_second, g_ticks_target, &target)) {
        return CHECK_USAGE;
    }
    failures = compare_gain_sets(g_first, host.gain_count, g_second, target.gain_count, max_e,
                                 "target vs host gains at the reference states");
    for (i = 0u; i < DEMO_TRACES; ++i) {
        failures += compare_traces(k_trace_names[i], g_ticks_host[i], host.tick_count[i],
                                   g_ticks_target[i], target.tick_count[i], max_position_m,
                                   max_command_V);
    }
    for (i = 0u; i < DEMO_SUMMARIES; ++i) {
        printf("  host   %s\n  target %s\n", host.summaries[i][0] ? host.summaries[i] : "(missing)",
               target.summaries[i][0] ? target.summaries[i] : "(missing)");
    }
    if (!target.result_pass) {
        printf("FAIL: the target did not report RESULT PASS\n");
        ++failures;
    }
    printf(failures == 0u ? "PASS\n" : "FAIL (%lu)\n", (unsigned long)failures);
    return failures == 0u ? CHECK_PASS : CHECK_FAIL;
}

int main(int argc, char **argv)
{
    double bounds[3] = {(double)INFINITY, 0.0, 0.0};
    if (argc == 2 && strcmp(argv[1], "--help") == 0) {
        usage(stdout);
        return CHECK_PASS;
    }
    if (argc == 2 && strcmp(argv[1], "--version") == 0) {
        printf("sdre-check-gains %s\n", SDRE_VERSION_STRING);
        return CHECK_PASS;
    }
    if (argc >= 4 && strcmp(argv[1], "reference") == 0) {
        /* REFERENCE OUTPUT [MAX_E] [--edge-resolution REL] */
        int positional = argc;
        if (argc >= 6 && strcmp(argv[argc - 2], "--edge-resolution") == 0) {
            if (!parse_bound(argv[argc - 1], &bounds[1])) {
                return CHECK_USAGE;
            }
            positional = argc - 2;
        }
        if (positional == 5 && !parse_bound(argv[4], &bounds[0])) {
            return CHECK_USAGE;
        }
        if (positional == 4 || positional == 5) {
            return check_reference(argv[2], argv[3], bounds[0], bounds[1]);
        }
    }
    if (argc == 5 && strcmp(argv[1], "outputs") == 0) {
        if (!parse_bound(argv[4], &bounds[0])) {
            return CHECK_USAGE;
        }
        return check_outputs(argv[2], argv[3], bounds[0]);
    }
    if (argc == 7 && strcmp(argv[1], "demo") == 0) {
        if (!parse_bound(argv[4], &bounds[0]) || !parse_bound(argv[5], &bounds[1]) ||
            !parse_bound(argv[6], &bounds[2])) {
            return CHECK_USAGE;
        }
        return check_demo(argv[2], argv[3], bounds[0], bounds[1], bounds[2]);
    }
    usage(stderr);
    return CHECK_USAGE;
}
