/* The DS1103 port's and program's guards, one condition at a time, against the RTLib1103
 * double: the configuration fields that test_ds1103_port leaves out (a zero DAC scale, a
 * non-finite clamp end, the clamp outside the converter's range or empty, bits beyond the 32
 * of the port), and NULL for every pointer the port and the program take, which must leave the
 * board untouched (no RTLib call in the double's log). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "rtlib_double.h"
#include "sdre_ds1103_program.h"

#define EXPECT_REJECTED(change)                                                                \
    do {                                                                                       \
        sdre_ds1103_config_default(&cfg);                                                      \
        change;                                                                                \
        if (sdre_ds1103_config_check(&cfg) != SDRE_INVALID_INPUT) {                            \
            fail_msg("accepted: %s", #change);                                                 \
        }                                                                                      \
    } while (0)

static void test_config_fields(void **state)
{
    sdre_ds1103_config cfg;
    (void)state;
    sdre_ds1103_config_default(&cfg);
    assert_int_equal(sdre_ds1103_config_check(&cfg), SDRE_OK);
    EXPECT_REJECTED(cfg.dac_V_per_unit = 0.0);
    EXPECT_REJECTED(cfg.dac_V_per_unit = (double)NAN);
    EXPECT_REJECTED(cfg.dac_min_unit = (double)NAN);
    EXPECT_REJECTED(cfg.dac_max_unit = (double)INFINITY);
    EXPECT_REJECTED(cfg.dac_min_unit = -1.01);
    EXPECT_REJECTED(cfg.dac_max_unit = 1.0);
    EXPECT_REJECTED(cfg.dac_max_unit = cfg.dac_min_unit);
    EXPECT_REJECTED(cfg.valve_enable_bit = SDRE_DS1103_DIO_BITS);
    EXPECT_REJECTED(cfg.estop_bit = SDRE_DS1103_DIO_BITS);
    /* the edges that are inside */
    sdre_ds1103_config_default(&cfg);
    cfg.dac_min_unit = SDRE_DS1103_DAC_MIN_UNIT;
    cfg.dac_max_unit = SDRE_DS1103_DAC_MAX_UNIT;
    cfg.estop_bit = SDRE_DS1103_DIO_BITS - 1u;
    cfg.dac_V_per_unit = -10.0; /* an inverting amplifier */
    assert_int_equal(sdre_ds1103_config_check(&cfg), SDRE_OK);
}

static void test_port_null_arguments(void **state)
{
    static sdre_ds1103_port port;
    sdre_ds1103_config cfg;
    sdre_hal hal;
    (void)state;
    rtlib_double_reset();
    sdre_ds1103_config_default(&cfg);
    hal.ops = NULL;
    hal.ctx = NULL;
    sdre_ds1103_config_default(NULL);
    assert_int_equal(sdre_ds1103_port_init(NULL, &cfg, &hal), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_ds1103_port_init(&port, &cfg, NULL), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_ds1103_port_init(&port, NULL, &hal), SDRE_INVALID_INPUT);
    assert_true(hal.ops == NULL && hal.ctx == NULL); /* hal left unchanged */
    sdre_ds1103_port_isr_entry(NULL);
    sdre_ds1103_port_tick_begin(NULL);
    sdre_ds1103_port_latch_overrun(NULL);
    sdre_ds1103_port_force_safe(NULL);
    /* without a port there is no tick to trust: reads as an overrun */
    assert_int_not_equal(sdre_ds1103_port_overrun_check(NULL), 0);
    assert_true(sdre_ds1103_dac_unit(NULL, 5.0) == 0.0);
    assert_int_equal(rtlib_double_log_length(), 0u);
}

static void test_program_null_arguments(void **state)
{
    (void)state;
    rtlib_double_reset();
    sdre_ds1103_rig_calibration(NULL);
    sdre_ds1103_program_configure(NULL);
    sdre_ds1103_program_tick(NULL);
    sdre_ds1103_program_background(NULL);
    assert_int_equal(rtlib_double_log_length(), 0u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config_fields),
        cmocka_unit_test(test_port_null_arguments),
        cmocka_unit_test(test_program_null_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
