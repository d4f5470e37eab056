/**
 * @file test_golden_gains.c
 * @brief The core's gains against the 60-digit reference data (tests/data, docs/reference.md).
 *
 * Usage: test_golden_gains HYDRAULIC_CSV GENERIC_TXT
 * The paths come from the command line so the same binary runs on the host and, for the
 * cross targets, under the emulator.
 *
 * Accuracy metric for the hydraulic model (sdre_reference.h): the error of the control action
 * over the operating envelope,
 *     e = max_i |K_i - K*_i| s_i / sum_j |K*_j| s_j,   s = (2.2 m/s, 0.2 m, 6e6 Pa, 5000 V/s, 10 V).
 * For the generic cases: normwise |K - K*|_2 / |K*|_2.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "sdre.h"
#include "sdre_reference.h"

/* Bounds; each is the requirement, the measured value is printed by the test. */
#define STRUCTURED_MAX_E 1e-11     /* structured route, every ok row */
#define GENERIC_MEDIAN_E 1e-13     /* generic route on the hydraulic rows, median */
#define GENERIC_MAX_E 2e-3         /* generic route, worst row (dead-band edge rows) */
#define GENERIC_FILE_MAX_REL 1e-6  /* generic_gains.txt, normwise relative error */

#define MAX_HYDRAULIC_ROWS 1024
#define MAX_GENERIC_CASES 256

static const char *g_hydraulic_path;
static const char *g_generic_path;
static sdre_reference_row g_rows[MAX_HYDRAULIC_ROWS];
static size_t g_row_count;
static sdre_reference_generic g_cases[MAX_GENERIC_CASES];
static size_t g_case_count;

static int load_hydraulic(void **state)
{
    char message[256];
    (void)state;
    if (sdre_reference_read_hydraulic(g_hydraulic_path, g_rows, MAX_HYDRAULIC_ROWS, &g_row_count,
                                      message, sizeof message) != SDRE_REFERENCE_READ_OK) {
        print_error("%s\n", message);
        return -1;
    }
    return 0;
}

static int load_generic(void **state)
{
    char message[256];
    (void)state;
    if (sdre_reference_read_generic(g_generic_path, g_cases, MAX_GENERIC_CASES, &g_case_count,
                                    message, sizeof message) != SDRE_REFERENCE_READ_OK) {
        print_error("%s\n", message);
        return -1;
    }
    return 0;
}

static int load_all(void **state)
{
    return (load_hydraulic(state) == 0 && load_generic(state) == 0) ? 0 : -1;
}

/* Runs one route over every hydraulic row; returns the number of status mismatches and the
 * statistics of e over the ok rows (the line of the worst in *worst_line). The generic route may
 * answer no_convergence on an ok row within SDRE_GENERIC_EDGE_RESOLUTION of a dead-band edge
 * (its documented limit): those rows are counted in *unresolved, not as mismatches. */
static size_t run_hydraulic(sdre_gain_method method, sdre_reference_stats *stats,
                            size_t *worst_line, size_t *unresolved)
{
    static sdre_gain_ws ws;
    static double errors[MAX_HYDRAULIC_ROWS];
    static double sorted[MAX_HYDRAULIC_ROWS];
    static size_t lines[MAX_HYDRAULIC_ROWS];
    sdre_model_params params;
    size_t mismatches = 0u;
    size_t compared = 0u;
    size_t i;
    sdre_model_params_default(&params);
    *unresolved = 0u;
    for (i = 0u; i < g_row_count; ++i) {
        const sdre_reference_row *row = &g_rows[i];
        double K[SDRE_MODEL_N] = {0.0, 0.0, 0.0, 0.0, 0.0};
        sdre_status status;
        sdre_gain_ws_init(&ws);
        status = sdre_gain_hydraulic(&params, row->in.x, row->in.q, row->in.r, method, &ws, K);
        if (method == SDRE_METHOD_GENERIC && row->ok && status == SDRE_NO_CONVERGENCE &&
            sdre_reference_edge_distance(row, params.deadband_pos_V, params.deadband_neg_V) <
                SDRE_GENERIC_EDGE_RESOLUTION) {
            print_message("line %lu: no_convergence %.1e from a dead-band edge (allowed)\n",
                          (unsigned long)row->line,
                          sdre_reference_edge_distance(row, params.deadband_pos_V, params.deadband_neg_V));
            ++*unresolved;
            continue;
        }
        if ((status == SDRE_OK) != row->ok ||
            (!row->ok && status != SDRE_NOT_STABILIZABLE)) {
            print_message("line %lu: status %s, reference %s\n", (unsigned long)row->line,
                          sdre_status_name(status), row->ok ? "ok" : "not_stabilizable");
            ++mismatches;
            continue;
        }
        if (row->ok) {
            errors[compared] = sdre_reference_error(K, row->K);
            lines[compared] = row->line;
            ++compared;
        }
    }
    sdre_reference_stats_of(errors, compared, sorted, stats);
    *worst_line = compared > 0u ? lines[stats->max_index] : 0u;
    return mismatches;
}

static void test_hydraulic_structured(void **state)
{
    sdre_reference_stats st;
    size_t worst_line = 0u;
    size_t unresolved = 0u;
    size_t mismatches;
    (void)state;
    mismatches = run_hydraulic(SDRE_METHOD_STRUCTURED, &st, &worst_line, &unresolved);
    assert_int_equal(unresolved, 0); /* the exemption is the generic route's alone */
    assert_true(st.count > 0u);
    print_message("structured: %lu rows, %lu compared, e median %.3e, e max %.3e (line %lu), "
                  "status mismatches %lu\n",
                  (unsigned long)g_row_count, (unsigned long)st.count, st.median, st.max,
                  (unsigned long)worst_line, (unsigned long)mismatches);
    assert_int_equal(mismatches, 0);
    assert_true(st.max <= STRUCTURED_MAX_E);
}

static void test_hydraulic_generic(void **state)
{
    sdre_reference_stats st;
    size_t worst_line = 0u;
    size_t unresolved = 0u;
    size_t mismatches;
    (void)state;
    mismatches = run_hydraulic(SDRE_METHOD_GENERIC, &st, &worst_line, &unresolved);
    assert_true(st.count > 0u);
    print_message("generic: %lu rows, %lu compared, e median %.3e, e max %.3e (line %lu), "
                  "status mismatches %lu, no_convergence within %.0e of an edge %lu\n",
                  (unsigned long)g_row_count, (unsigned long)st.count, st.median, st.max,
                  (unsigned long)worst_line, (unsigned long)mismatches,
                  SDRE_GENERIC_EDGE_RESOLUTION, (unsigned long)unresolved);
    assert_int_equal(mismatches, 0);
    assert_true(st.median <= GENERIC_MEDIAN_E);
    assert_true(st.max < GENERIC_MAX_E);
}

/* The integrator entry K_y is sqrt(q/r) exactly (docs/design.md section 4): a closed-form check
 * that needs no reference solver, at the bound of each route. */
static void test_hydraulic_position_gain_closed_form(void **state)
{
    static sdre_gain_ws ws;
    sdre_model_params params;
    size_t i;
    size_t failures = 0u;
    int m;
    (void)state;
    sdre_model_params_default(&params);
    for (m = 0; m < 2; ++m) {
        for (i = 0u; i < g_row_count; ++i) {
            const sdre_reference_row *row = &g_rows[i];
            double K[SDRE_MODEL_N];
            double expected = sqrt(row->in.q / row->in.r);
            sdre_gain_ws_init(&ws);
            if (!row->ok) {
                continue;
            }
            if (sdre_gain_hydraulic(&params, row->in.x, row->in.q, row->in.r,
                                    m == 0 ? SDRE_METHOD_STRUCTURED : SDRE_METHOD_GENERIC, &ws,
                                    K) != SDRE_OK) {
                continue; /* status is the other tests' business */
            }
            if (!(fabs(K[SDRE_X_Y] - expected) <= (m == 0 ? STRUCTURED_MAX_E : GENERIC_MAX_E) *
                                                       expected)) {
                print_message("line %lu (%s): K_y %.17g, sqrt(q/r) %.17g\n",
                              (unsigned long)row->line, m == 0 ? "structured" : "generic",
                              K[SDRE_X_Y], expected);
                ++failures;
            }
        }
    }
    assert_int_equal(failures, 0);
}

static void test_generic_file(void **state)
{
    static sdre_generic_ws ws;
    static double errors[MAX_GENERIC_CASES];
    static double sorted[MAX_GENERIC_CASES];
    static size_t lines[MAX_GENERIC_CASES];
    sdre_reference_stats st;
    size_t i;
    size_t mismatches = 0u;
    size_t compared = 0u;
    (void)state;
    for (i = 0u; i < g_case_count; ++i) {
        const sdre_reference_generic *c = &g_cases[i];
        double K[SDRE_MAX_N];
        sdre_status status;
        memset(&ws, 0, sizeof ws);
        status = sdre_gain_generic(c->in.n, c->in.A, c->in.B, c->in.Q, c->in.r, &ws, K);
        if (strcmp(sdre_status_name(status), c->status) != 0) {
            print_message("line %lu (n = %lu): status %s, reference %s\n",
                          (unsigned long)c->line, (unsigned long)c->in.n,
                          sdre_status_name(status), c->status);
            ++mismatches;
            continue;
        }
        if (status == SDRE_OK) {
            errors[compared] = sdre_reference_normwise_error(c->in.n, K, c->K);
            lines[compared] = c->line;
            ++compared;
        }
    }
    sdre_reference_stats_of(errors, compared, sorted, &st);
    assert_true(compared > 0u);
    print_message("generic file: %lu cases, %lu compared, rel median %.3e, rel max %.3e "
                  "(line %lu), status mismatches %lu\n",
                  (unsigned long)g_case_count, (unsigned long)compared, st.median, st.max,
                  (unsigned long)lines[st.max_index], (unsigned long)mismatches);
    assert_int_equal(mismatches, 0);
    assert_true(st.max <= GENERIC_FILE_MAX_REL);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hydraulic_structured),
        cmocka_unit_test(test_hydraulic_generic),
        cmocka_unit_test(test_hydraulic_position_gain_closed_form),
        cmocka_unit_test(test_generic_file),
    };
    if (argc != 3) {
        fprintf(stderr, "usage: %s HYDRAULIC_CSV GENERIC_TXT\n", argc > 0 ? argv[0] : "test");
        return 2;
    }
    g_hydraulic_path = argv[1];
    g_generic_path = argv[2];
    return cmocka_run_group_tests(tests, load_all, NULL);
}
