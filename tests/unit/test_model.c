/* The hydraulic model: defaults, parameter table, flow coefficient and SDC entries against
 * values worked out by hand from eqs. (11), (15), (17)-(18). */
#include "test_util.h"
#include "sdre.h"

#include <string.h>

static void test_defaults_and_check(void **state)
{
    sdre_model_params p;
    (void)state;
    sdre_model_params_default(&p);
    assert_true(p.mass_kg == 441.0 && p.valve_damping == 0.7 && p.ve_zero_substitute_V == 1e-6);
    assert_int_equal(sdre_model_params_check(&p), SDRE_OK);
    p.deadband_neg_V = 0.1;
    assert_int_equal(sdre_model_params_check(&p), SDRE_INVALID_INPUT);
    sdre_model_params_default(&p);
    p.bulk_modulus_Pa = (double)NAN;
    assert_int_equal(sdre_model_params_check(&p), SDRE_INVALID_INPUT);
    sdre_model_params_default(&p);
    p.mass_kg = 0.0;
    assert_int_equal(sdre_model_params_check(&p), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_model_params_check(NULL), SDRE_INVALID_INPUT);
}

static void test_parameter_table(void **state)
{
    static const char *const names[] = {"m", "sigma", "Fc", "mu", "N", "Ap", "V0", "beta", "kqp",
                                        "kqn", "vep", "ven", "ve0", "ke", "wn", "zeta", "Ps",
                                        "dve"};
    sdre_model_params p;
    size_t i;
    (void)state;
    sdre_model_params_default(&p);
    assert_int_equal(sdre_model_param_count(), 18);
    for (i = 0; i < 18; ++i) {
        assert_string_equal(sdre_model_param_name(i), names[i]);
        assert_int_equal(sdre_model_param_find(names[i]), i);
    }
    assert_int_equal(sdre_model_param_find("beta_"), 18);
    assert_int_equal(sdre_model_param_find("BETA"), 18);
    assert_int_equal(sdre_model_param_find(""), 18);
    assert_int_equal(sdre_model_param_find(NULL), 18);
    assert_null(sdre_model_param_name(18));
    *sdre_model_param_field(&p, sdre_model_param_find("beta")) = 1.2e9;
    assert_true(p.bulk_modulus_Pa == 1.2e9);
    *sdre_model_param_field(&p, sdre_model_param_find("dve")) = 2e-6;
    assert_true(p.ve_zero_substitute_V == 2e-6);
    assert_null(sdre_model_param_field(&p, 18));
}

static void test_flow_coefficient(void **state)
{
    sdre_model_params p;
    const double just_above = 0.43 * (1.0 + 1e-9);
    (void)state;
    sdre_model_params_default(&p);
    /* dead band, edges included */
    assert_true(sdre_model_flow_coefficient(&p, 0.43) == 0.0);
    assert_true(sdre_model_flow_coefficient(&p, -0.21) == 0.0);
    assert_true(sdre_model_flow_coefficient(&p, 0.0) == 0.0);
    assert_true(sdre_model_flow_coefficient(&p, 0.2) == 0.0);
    /* outside: k (1 - edge/ve) */
    ASSERT_CLOSE(sdre_model_flow_coefficient(&p, 2.0), 6.15e-7 * (1.0 - 0.43 / 2.0), 1e-15, 0.0);
    ASSERT_CLOSE(sdre_model_flow_coefficient(&p, -1.0), 5.86e-7 * (1.0 - 0.21), 1e-15, 0.0);
    /* near the edge the cancellation-free form keeps full relative accuracy: the exact value is
     * k (just_above - 0.43) / just_above with a Sterbenz-exact difference */
    ASSERT_CLOSE(sdre_model_flow_coefficient(&p, just_above),
                 6.15e-7 * ((just_above - 0.43) / just_above), 1e-15, 0.0);
    /* eq. (15) */
    assert_true(sdre_model_ve_substitute(&p, 0.0) == 1e-6);
    assert_true(sdre_model_ve_substitute(&p, -3.0) == -3.0);
    /* friction sign, sgn(0) = 0 */
    assert_true(sdre_model_sliding_friction(&p, 0.0) == 0.0);
    ASSERT_CLOSE(sdre_model_sliding_friction(&p, -1e-12), -(950.0 + 43.26), 1e-15, 0.0);
}

static void test_sdc_hand_values(void **state)
{
    /* x = (0.1 m/s, 0.01 m, 1 MPa, 0 V/s, 2 V), worked out by hand:
     * a11 = -23555/441, a13 = 0.01/441, a15 = -(950 + 43.26)/(441 * 2), a31 = -2e9*0.01/0.004,
     * a35 = 2e9 * 6.15e-7 * (1 - 0.43/2) * sqrt(5e6) / 0.004, a44 = -2*0.7*152.3,
     * a45 = -(1 - 0.01/2) * 152.3^2, b4 = 152.3^2 * 0.49 */
    sdre_model_params p;
    sdre_sdc s;
    const double x[5] = {0.1, 0.01, 1e6, 0.0, 2.0};
    double A[25], B[5];
    (void)state;
    sdre_model_params_default(&p);
    assert_int_equal(sdre_model_sdc(&p, x, &s), SDRE_OK);
    ASSERT_CLOSE(s.a11, -53.412698412698413, 1e-15, 0.0);
    ASSERT_CLOSE(s.a13, 2.2675736961451247e-05, 1e-15, 0.0);
    ASSERT_CLOSE(s.a15, -1.1261451247165533, 1e-15, 0.0);
    ASSERT_CLOSE(s.a31, -5e9, 1e-15, 0.0);
    ASSERT_CLOSE(s.a35, 2e9 * 6.15e-7 * 0.785 * 2236.0679774997898 / 0.004, 1e-14, 0.0);
    ASSERT_CLOSE(s.a44, -213.22, 1e-15, 0.0);
    ASSERT_CLOSE(s.a45, -0.995 * 23195.29, 1e-14, 0.0);
    ASSERT_CLOSE(s.b4, 11365.6921, 1e-15, 0.0);
    sdre_sdc_to_dense(&s, A, B);
    assert_true(A[5] == 1.0 && A[23] == 1.0 && A[2 * 5 + 4] == s.a35 && B[3] == s.b4);
    assert_true(A[1] == 0.0 && A[6] == 0.0 && B[4] == 0.0);
}

static void test_sdc_rules(void **state)
{
    sdre_model_params p;
    sdre_sdc s;
    double x[5] = {0.5, 0.0, 6e6, 0.0, 2.0};
    (void)state;
    sdre_model_params_default(&p);
    /* at and beyond supply pressure no flow: a35 exactly 0, never a NaN from sqrt */
    assert_int_equal(sdre_model_sdc(&p, x, &s), SDRE_OK);
    assert_true(s.a35 == 0.0);
    x[2] = -7.2e6;
    assert_int_equal(sdre_model_sdc(&p, x, &s), SDRE_OK);
    assert_true(s.a35 == 0.0);
    /* dead band */
    x[2] = 0.0;
    x[4] = 0.3;
    assert_int_equal(sdre_model_sdc(&p, x, &s), SDRE_OK);
    assert_true(s.a35 == 0.0);
    /* centred spool: eq. (15) substitute makes a45 = -(1 - 0.01/1e-6) w^2, a15 huge */
    x[4] = 0.0;
    assert_int_equal(sdre_model_sdc(&p, x, &s), SDRE_OK);
    ASSERT_CLOSE(s.a45, (0.01 / 1e-6 - 1.0) * 23195.29, 1e-14, 0.0);
    ASSERT_CLOSE(s.a15, -993.26 / (441.0 * 1e-6), 1e-14, 0.0);
    /* non-finite state: invalid, output untouched */
    memset(&s, 0x5a, sizeof s);
    x[1] = (double)NAN;
    assert_int_equal(sdre_model_sdc(&p, x, &s), SDRE_INVALID_INPUT);
    {
        sdre_sdc pattern;
        memset(&pattern, 0x5a, sizeof pattern);
        assert_memory_equal(&s, &pattern, sizeof s);
    }
    x[1] = (double)INFINITY;
    assert_int_equal(sdre_model_sdc(&p, x, &s), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_model_sdc(NULL, x, &s), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_model_sdc(&p, NULL, &s), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_model_sdc(&p, x, NULL), SDRE_INVALID_INPUT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_and_check), cmocka_unit_test(test_parameter_table),
        cmocka_unit_test(test_flow_coefficient),   cmocka_unit_test(test_sdc_hand_values),
        cmocka_unit_test(test_sdc_rules),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
