/* Unit tests of the reference module (tools/common/sdre_reference.h): the metric e against
 * values worked out by hand, NaN and Inf propagation, the statistics, and the readers on
 * crafted files, so that the golden and target tests can trust what it reports. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "test_util.h"

static const double k_ref[SDRE_REFERENCE_N] = {-0.24375, 1000.0, 1.9307e-07, 0.0044131, 1.0516};

/* den = sum |K*_j| s_j, by hand: 0.53625 + 200 + 1.15842 + 22.0655 + 10.516 */
static double reference_denominator(void)
{
    return 0.24375 * 2.2 + 1000.0 * 0.2 + 1.9307e-07 * 6e6 + 0.0044131 * 5000.0 + 1.0516 * 10.0;
}

static void test_error_by_hand(void **state)
{
    double K[SDRE_REFERENCE_N];
    const double den = reference_denominator();
    (void)state;
    memcpy(K, k_ref, sizeof K);
    assert_true(sdre_reference_error(K, k_ref) == 0.0);
    /* One entry off: its scaled difference over den. The P_L entry, 1e-9 off, is 6e-3 V. */
    K[2] += 1e-9;
    ASSERT_CLOSE(sdre_reference_error(K, k_ref), 1e-9 * 6e6 / den, 1e-6, 0.0);
    /* Two entries off: the larger scaled one counts, not the sum. */
    K[0] += 0.01; /* 0.022 V */
    ASSERT_CLOSE(sdre_reference_error(K, k_ref), 0.022 / den, 1e-9, 0.0);
    assert_true(fabs(den - 234.2761) < 1e-3);
}

static void test_error_sign_and_scale(void **state)
{
    double K[SDRE_REFERENCE_N];
    double K2[SDRE_REFERENCE_N];
    size_t i;
    (void)state;
    /* A difference of either sign is the same error; scaling both gains leaves e unchanged. */
    memcpy(K, k_ref, sizeof K);
    memcpy(K2, k_ref, sizeof K2);
    K[4] += 0.001;
    K2[4] -= 0.001;
    assert_true(sdre_reference_error(K, k_ref) == sdre_reference_error(K2, k_ref));
    for (i = 0u; i < SDRE_REFERENCE_N; ++i) {
        K2[i] = 4.0 * K[i];
        K[i] = 4.0 * k_ref[i];
    }
    ASSERT_CLOSE(sdre_reference_error(K2, K), 0.001 * 10.0 / reference_denominator(), 1e-9, 0.0);
}

static void test_error_non_finite(void **state)
{
    double K[SDRE_REFERENCE_N];
    double R[SDRE_REFERENCE_N];
    size_t i;
    (void)state;
    for (i = 0u; i < SDRE_REFERENCE_N; ++i) {
        /* NaN in any position of either gain, even next to a larger difference elsewhere. */
        memcpy(K, k_ref, sizeof K);
        K[0] = 1e6;
        K[i] = (double)NAN;
        assert_true(isnan(sdre_reference_error(K, k_ref)));
        memcpy(R, k_ref, sizeof R);
        R[i] = (double)NAN;
        assert_true(isnan(sdre_reference_error(k_ref, R)));
        memcpy(K, k_ref, sizeof K);
        K[i] = (double)INFINITY;
        assert_true(isinf(sdre_reference_error(K, k_ref)));
    }
    memset(R, 0, sizeof R);
    assert_true(isnan(sdre_reference_error(k_ref, R))); /* no scale to compare with */
}

static void test_normwise(void **state)
{
    const double ref[3] = {3.0, 0.0, 4.0};
    const double K[3] = {3.0, 0.5, 4.0};
    const double bad[3] = {3.0, (double)NAN, 4.0};
    const double zero[3] = {0.0, 0.0, 0.0};
    (void)state;
    ASSERT_CLOSE(sdre_reference_normwise_error(3u, K, ref), 0.1, 1e-15, 0.0);
    assert_true(isnan(sdre_reference_normwise_error(3u, bad, ref)));
    assert_true(isnan(sdre_reference_normwise_error(3u, K, zero)));
    assert_true(isnan(sdre_reference_normwise_error(0u, K, ref)));
}

static void test_stats(void **state)
{
    const double e[5] = {3e-15, 1e-16, 7e-14, 2e-15, 5e-16};
    const double with_nan[4] = {1e-16, (double)NAN, 1e-12, (double)NAN};
    double sorted[5];
    sdre_reference_stats st;
    (void)state;
    sdre_reference_stats_of(e, 5u, sorted, &st);
    assert_int_equal(st.count, 5);
    assert_int_equal(st.nan_count, 0);
    assert_true(st.median == 2e-15);
    assert_true(st.max == 7e-14);
    assert_int_equal(st.max_index, 2);
    assert_true(sorted[0] == 1e-16 && sorted[4] == 7e-14);
    /* NaN is the worst: it is the maximum, counted, and its first index reported. */
    sdre_reference_stats_of(with_nan, 4u, sorted, &st);
    assert_int_equal(st.nan_count, 2);
    assert_true(isnan(st.max));
    assert_int_equal(st.max_index, 1);
    assert_true(isnan(st.median)); /* sorted: 1e-16, 1e-12, NaN, NaN */
    sdre_reference_stats_of(e, 0u, sorted, &st);
    assert_true(isnan(st.max) && isnan(st.median));
}

static const char *write_file(const char *name, const char *text)
{
    FILE *f = fopen(name, "w");
    assert_non_null(f);
    assert_true(fputs(text, f) >= 0);
    assert_int_equal(fclose(f), 0);
    return name;
}

static void test_read_hydraulic(void **state)
{
    sdre_reference_row rows[4];
    size_t count = 99u;
    char message[256];
    const char *path = write_file(
        "test_reference_hydraulic.csv",
        "# comment\n"
        "ydot,y,PL,vedot,ve,q,r,status,K1,K2,K3,K4,K5\n"
        "0.1,0.0,0.0,0.0,2.0,1e6,1.0,ok,-0.5,1000,2e-7,0.004,1.05\n"
        "0.0,0.0,0.0,0.0,0.0,1e6,100.0,not_stabilizable,,,,,\r\n");
    (void)state;
    assert_int_equal(sdre_reference_read_hydraulic(path, rows, 4u, &count, message, sizeof message),
                     SDRE_REFERENCE_READ_OK);
    assert_int_equal(count, 2);
    assert_true(rows[0].ok && rows[0].K[1] == 1000.0 && rows[0].in.x[4] == 2.0);
    assert_true(rows[0].in.q == 1e6 && rows[0].in.r == 1.0 && rows[0].line == 3u);
    assert_true(!rows[1].ok && isnan(rows[1].K[0]));
    /* Too small an array, an unknown status, a missing field, a bad gain. */
    assert_int_equal(sdre_reference_read_hydraulic(path, rows, 1u, &count, message, sizeof message),
                     SDRE_REFERENCE_READ_TOO_MANY);
    path = write_file("test_reference_bad.csv", "h\n1,2,3,4,5,6,7,fine,,,,,\n");
    assert_int_equal(sdre_reference_read_hydraulic(path, rows, 4u, &count, message, sizeof message),
                     SDRE_REFERENCE_READ_MALFORMED);
    assert_non_null(strstr(message, "fine"));
    path = write_file("test_reference_bad.csv", "h\n1,2,3,4,5,6,7,ok,1,2,3,4\n");
    assert_int_equal(sdre_reference_read_hydraulic(path, rows, 4u, &count, message, sizeof message),
                     SDRE_REFERENCE_READ_MALFORMED);
    path = write_file("test_reference_bad.csv", "h\n1,2,3,4,5,6,7,ok,1,2,x,4,5\n");
    assert_int_equal(sdre_reference_read_hydraulic(path, rows, 4u, &count, message, sizeof message),
                     SDRE_REFERENCE_READ_MALFORMED);
    path = write_file("test_reference_bad.csv", "# only a comment\nh\n");
    assert_int_equal(sdre_reference_read_hydraulic(path, rows, 4u, &count, message, sizeof message),
                     SDRE_REFERENCE_READ_EMPTY);
    assert_int_equal(sdre_reference_read_hydraulic("no/such/file.csv", rows, 4u, &count, message,
                                                   sizeof message),
                     SDRE_REFERENCE_READ_CANNOT_OPEN);
    (void)remove("test_reference_hydraulic.csv");
    (void)remove("test_reference_bad.csv");
}

static void test_read_generic_and_outputs(void **state)
{
    static sdre_reference_generic cases[2];
    sdre_reference_output out[4];
    size_t count = 0u;
    char message[256];
    const char *path = write_file("test_reference_generic.txt",
                                  "# n A B Q r | status K\n"
                                  "1 2.0 1.0 1.0 1.0 | ok 4.23606797749979\n"
                                  "1 2.0 0.0 1.0 1.0 | not_stabilizable\n");
    (void)state;
    assert_int_equal(sdre_reference_read_generic(path, cases, 2u, &count, message, sizeof message),
                     SDRE_REFERENCE_READ_OK);
    assert_int_equal(count, 2);
    assert_string_equal(cases[0].status, "ok");
    assert_true(cases[0].K[0] == 4.23606797749979 && cases[0].in.n == 1u);
    assert_string_equal(cases[1].status, "not_stabilizable");
    path = write_file("test_reference_generic.txt", "1 2.0 1.0 1.0 1.0 | ok\n");
    assert_int_equal(sdre_reference_read_generic(path, cases, 2u, &count, message, sizeof message),
                     SDRE_REFERENCE_READ_MALFORMED);
    path = write_file("test_reference_generic.txt", "1 2.0 1.0 1.0 1.0\n");
    assert_int_equal(sdre_reference_read_generic(path, cases, 2u, &count, message, sizeof message),
                     SDRE_REFERENCE_READ_MALFORMED);

    path = write_file("test_reference_out.csv",
                      "ok,-0.5,1000,2e-7,0.004,1.05\nnot_stabilizable\n\nok,nan,1,1,1,1\n");
    assert_int_equal(sdre_reference_read_outputs(path, out, 4u, &count, message, sizeof message),
                     SDRE_REFERENCE_READ_OK);
    assert_int_equal(count, 4);
    assert_true(out[0].ok && out[0].K[4] == 1.05);
    assert_true(!out[1].ok && !out[2].ok && out[2].status[0] == '\0');
    assert_true(out[3].ok && isnan(out[3].K[0])); /* NaN passes the reader, fails the metric */
    path = write_file("test_reference_out.csv", "ok,1,2,3\n");
    assert_int_equal(sdre_reference_read_outputs(path, out, 4u, &count, message, sizeof message),
                     SDRE_REFERENCE_READ_MALFORMED);
    (void)remove("test_reference_generic.txt");
    (void)remove("test_reference_out.csv");
}

static void test_parameter_and_edge(void **state)
{
    sdre_reference_row row;
    double v = 0.0;
    const char *path = write_file("test_reference_params.csv",
                                  "# SDRE gains\n# Parameters: m=441.0 vep=0.43 ven=-0.21 dve=1e-06\n"
                                  "h\n");
    (void)state;
    assert_true(sdre_reference_read_parameter(path, "vep", &v) && v == 0.43);
    assert_true(sdre_reference_read_parameter(path, "ven", &v) && v == -0.21);
    assert_true(sdre_reference_read_parameter(path, "dve", &v) && v == 1e-6);
    assert_false(sdre_reference_read_parameter(path, "ve", &v));  /* a prefix is not a name */
    assert_false(sdre_reference_read_parameter(path, "zeta", &v));
    assert_false(sdre_reference_read_parameter("no/such/file", "vep", &v));
    (void)remove("test_reference_params.csv");
    memset(&row, 0, sizeof row);
    row.in.x[4] = 0.43 * (1.0 + 1e-9);
    ASSERT_CLOSE(sdre_reference_edge_distance(&row, 0.43, -0.21), 1e-9, 1e-6, 0.0);
    row.in.x[4] = -0.21 * (1.0 - 1e-3); /* inside the dead band, on the negative side */
    ASSERT_CLOSE(sdre_reference_edge_distance(&row, 0.43, -0.21), 1e-3, 1e-9, 0.0);
    row.in.x[4] = 0.0;
    assert_true(isinf(sdre_reference_edge_distance(&row, 0.43, -0.21)));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_error_by_hand),
        cmocka_unit_test(test_error_sign_and_scale),
        cmocka_unit_test(test_error_non_finite),
        cmocka_unit_test(test_normwise),
        cmocka_unit_test(test_stats),
        cmocka_unit_test(test_read_hydraulic),
        cmocka_unit_test(test_read_generic_and_outputs),
        cmocka_unit_test(test_parameter_and_edge),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
