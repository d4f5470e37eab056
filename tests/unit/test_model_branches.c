/* sdre_model_params_check() field by field against the ranges its header documents (every
 * parameter NaN and infinite, the positive ones at 0 and below, the frictions below 0, the lower
 * dead-band edge at 0 and above, the spool bias anywhere finite), and the NULL cases of the
 * parameter table. */
#include "test_util.h"
#include "sdre.h"

#include <string.h>

typedef enum { RANGE_POSITIVE, RANGE_NON_NEGATIVE, RANGE_NEGATIVE, RANGE_FINITE } range;

/* The documented range of each tool name (sdre_model.h). */
static range range_of(const char *name)
{
    static const char *const non_negative[] = {"sigma", "Fc", "mu", "N"};
    size_t i;
    for (i = 0; i < sizeof non_negative / sizeof non_negative[0]; ++i) {
        if (strcmp(name, non_negative[i]) == 0) {
            return RANGE_NON_NEGATIVE;
        }
    }
    if (strcmp(name, "ven") == 0) {
        return RANGE_NEGATIVE;
    }
    if (strcmp(name, "ve0") == 0) {
        return RANGE_FINITE;
    }
    return RANGE_POSITIVE;
}

static sdre_status check_with(size_t index, double value)
{
    sdre_model_params p;
    sdre_model_params_default(&p);
    *sdre_model_param_field(&p, index) = value;
    return sdre_model_params_check(&p);
}

static void test_every_field_against_its_range(void **state)
{
    size_t i;
    (void)state;
    assert_int_equal(sdre_model_param_count(), 18);
    for (i = 0; i < sdre_model_param_count(); ++i) {
        const char *name = sdre_model_param_name(i);
        const range r = range_of(name);
        print_message("parameter %s\n", name);
        assert_int_equal(check_with(i, (double)NAN), SDRE_INVALID_INPUT);
        assert_int_equal(check_with(i, (double)INFINITY), SDRE_INVALID_INPUT);
        assert_int_equal(check_with(i, -(double)INFINITY), SDRE_INVALID_INPUT);
        switch (r) {
        case RANGE_POSITIVE:
            assert_int_equal(check_with(i, 0.0), SDRE_INVALID_INPUT);
            assert_int_equal(check_with(i, -1.0), SDRE_INVALID_INPUT);
            assert_int_equal(check_with(i, 0.5), SDRE_OK);
            break;
        case RANGE_NON_NEGATIVE:
            assert_int_equal(check_with(i, -1e-12), SDRE_INVALID_INPUT);
            assert_int_equal(check_with(i, 0.0), SDRE_OK);
            break;
        case RANGE_NEGATIVE:
            assert_int_equal(check_with(i, 0.0), SDRE_INVALID_INPUT);
            assert_int_equal(check_with(i, 0.1), SDRE_INVALID_INPUT);
            assert_int_equal(check_with(i, -0.5), SDRE_OK);
            break;
        case RANGE_FINITE:
        default:
            assert_int_equal(check_with(i, -3.0), SDRE_OK);
            assert_int_equal(check_with(i, 3.0), SDRE_OK);
            break;
        }
    }
}

static void test_null_parameters(void **state)
{
    (void)state;
    sdre_model_params_default(NULL); /* documented as a fill; NULL is ignored */
    assert_null(sdre_model_param_field(NULL, 0));
    assert_null(sdre_model_param_field(NULL, 18));
    /* a name that starts like a parameter's but is longer than any */
    assert_int_equal(sdre_model_param_find("sigmasigmasigmasigmasigmasigma"), 18);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_field_against_its_range),
        cmocka_unit_test(test_null_parameters),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
