/**
 * @file test_golden_stiff.c
 * @brief The generic route on stiff, nearly uncontrollable single-input systems against their
 *        60-digit reference gains (tests/data/generic_stiff_gains.txt, docs/reference.md).
 *
 * Usage: test_golden_stiff STIFF_TXT
 *
 * Every case has eigenvalues of A over 4 to 6 decades and B nearly orthogonal to the left
 * eigenvector of a stable mode (controllability 1e-8 to 1e-4). There the gain from the poles
 * alone loses up to all its digits (docs/design.md section 5, Newton refinement). The bounds are
 * SciPy's solve_continuous_are level on the same data or better, with margin (measured values
 * in docs/design.md).
 * Metric: normwise |K - K*|_2 / |K*|_2 (sdre_reference_normwise_error()).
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

/* Bounds: the requirement; the measured values are printed. */
#define STIFF_MAX_REL 1e-5     /* worst case (an ill-conditioned one: SciPy 3.2e-6 there) */
#define STIFF_MEDIAN_REL 1e-10 /* median (SciPy 3.0e-11) */

#define MAX_STIFF_CASES 256

static const char *g_path;
static sdre_reference_generic g_cases[MAX_STIFF_CASES];
static size_t g_count;

static int load(void **state)
{
    char message[256];
    (void)state;
    if (sdre_reference_read_generic(g_path, g_cases, MAX_STIFF_CASES, &g_count, message,
                                    sizeof message) != SDRE_REFERENCE_READ_OK) {
        print_error("%s\n", message);
        return -1;
    }
    return 0;
}

static void test_stiff_gains(void **state)
{
    static sdre_generic_ws ws;
    static double errors[MAX_STIFF_CASES];
    static double sorted[MAX_STIFF_CASES];
    static size_t lines[MAX_STIFF_CASES];
    sdre_reference_stats st;
    size_t i;
    size_t mismatches = 0u;
    size_t compared = 0u;
    (void)state;
    for (i = 0u; i < g_count; ++i) {
        const sdre_reference_generic *c = &g_cases[i];
        double K[SDRE_MAX_N];
        sdre_status status;
        assert_string_equal(c->status, "ok"); /* every case is stabilizable by construction */
        memset(&ws, 0, sizeof ws);
        status = sdre_gain_generic(c->in.n, c->in.A, c->in.B, c->in.Q, c->in.r, &ws, K);
        if (status != SDRE_OK) {
            print_message("line %lu (n = %lu): status %s, reference ok\n",
                          (unsigned long)c->line, (unsigned long)c->in.n,
                          sdre_status_name(status));
            ++mismatches;
            continue;
        }
        errors[compared] = sdre_reference_normwise_error(c->in.n, K, c->K);
        lines[compared] = c->line;
        ++compared;
    }
    assert_true(compared > 0u);
    sdre_reference_stats_of(errors, compared, sorted, &st);
    print_message("stiff cases: %lu, %lu compared, rel median %.3e, rel max %.3e (line %lu), "
                  "status mismatches %lu\n",
                  (unsigned long)g_count, (unsigned long)compared, st.median, st.max,
                  (unsigned long)lines[st.max_index], (unsigned long)mismatches);
    assert_int_equal(mismatches, 0);
    assert_true(st.max <= STIFF_MAX_REL);
    assert_true(st.median <= STIFF_MEDIAN_REL);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_stiff_gains),
    };
    if (argc != 2) {
        fprintf(stderr, "usage: %s STIFF_TXT\n", argc > 0 ? argv[0] : "test");
        return 2;
    }
    g_path = argv[1];
    return cmocka_run_group_tests(tests, load, NULL);
}
