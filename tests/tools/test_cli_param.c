/* NAME=VALUE model parameters of sdre-gain and sdre-sil (sdre_cli.h): the name's length at
 * and around its buffer (32 bytes with the NUL), empty names, values with garbage, and that a
 * refused argument leaves the parameters unchanged. Under ASan (preset asan) a write past the
 * name's buffer is an error of its own. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "sdre_cli.h"

/* "xxx...x=1" with a name of @p len characters. */
static const char *name_of_length(char *buf, size_t len)
{
    memset(buf, 'x', len);
    memcpy(buf + len, "=1", 3);
    return buf;
}

static void test_name_length_at_the_buffer(void **state)
{
    char arg[64];
    sdre_model_params p, before;
    (void)state;
    sdre_model_params_default(&p);
    before = p;
    /* 31 characters fit (with the NUL): looked up, unknown */
    assert_int_equal(sdre_cli_set_model_param(&p, name_of_length(arg, 31)),
                     SDRE_CLI_PARAM_UNKNOWN_NAME);
    /* 32 and more do not: refused before any copy */
    assert_int_equal(sdre_cli_set_model_param(&p, name_of_length(arg, 32)),
                     SDRE_CLI_PARAM_NOT_NAME_VALUE);
    assert_int_equal(sdre_cli_set_model_param(&p, name_of_length(arg, 33)),
                     SDRE_CLI_PARAM_NOT_NAME_VALUE);
    assert_memory_equal(&p, &before, sizeof p);
}

static void test_names_and_values(void **state)
{
    sdre_model_params p, before;
    (void)state;
    sdre_model_params_default(&p);
    before = p;
    assert_int_equal(sdre_cli_set_model_param(&p, "=441"), SDRE_CLI_PARAM_NOT_NAME_VALUE);
    assert_int_equal(sdre_cli_set_model_param(&p, "m441"), SDRE_CLI_PARAM_NOT_NAME_VALUE);
    assert_int_equal(sdre_cli_set_model_param(&p, "mass=441"), SDRE_CLI_PARAM_UNKNOWN_NAME);
    assert_int_equal(sdre_cli_set_model_param(&p, "m=12abc"), SDRE_CLI_PARAM_BAD_VALUE);
    assert_int_equal(sdre_cli_set_model_param(&p, "m="), SDRE_CLI_PARAM_BAD_VALUE);
    assert_memory_equal(&p, &before, sizeof p);
    assert_int_equal(sdre_cli_set_model_param(&p, "m=512.5"), SDRE_CLI_PARAM_SET);
    assert_true(p.mass_kg == 512.5);
    assert_int_equal(sdre_cli_set_model_param(&p, "ven= -0.25 "), SDRE_CLI_PARAM_SET);
    assert_true(p.deadband_neg_V == -0.25);
    assert_string_equal(sdre_cli_param_message(SDRE_CLI_PARAM_NOT_NAME_VALUE),
                        "expects NAME=VALUE");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_name_length_at_the_buffer),
        cmocka_unit_test(test_names_and_values),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
