/* Acquisition stage: calibration SI = offset + scale V with its validity windows, the
 * calibration check, and one HAL read with its fault bits. */
#include "test_util.h"
#include "sdre_acquisition.h"

#include <string.h>

/* A transducer with a non-zero offset and a negative scale, every number a binary fraction so
 * that the calibrated values are exact: SI = 3 - 2.5 V, window [-4, 6] V, range [-9.5, 11.75]. */
static const sdre_sensor_cal k_cal = {-2.5, 3.0, -4.0, 6.0, -9.5, 11.75};

typedef struct {
    sdre_hal_inputs in;
    sdre_hal_status status;
    int reads;
} hal_double;

static sdre_hal_status double_read(void *ctx, sdre_hal_inputs *in)
{
    hal_double *d = (hal_double *)ctx;
    ++d->reads;
    *in = d->in;
    return d->status;
}

static sdre_hal_status double_write(void *ctx, const sdre_hal_outputs *out)
{
    (void)ctx;
    (void)out;
    return SDRE_HAL_OK;
}

static const sdre_hal_ops k_double_ops = {double_read, double_write};

static void test_calibration_offset_and_scale(void **state)
{
    double si = 0.0;
    (void)state;
    assert_true(sdre_sensor_calibrate(&k_cal, 1.5, &si));
    assert_true(si == 3.0 - 2.5 * 1.5); /* -0.75 */
    assert_true(si == -0.75);
    assert_true(sdre_sensor_calibrate(&k_cal, 0.0, &si));
    assert_true(si == 3.0); /* the offset is the value at 0 V */
    assert_true(sdre_sensor_calibrate(&k_cal, -2.0, &si));
    assert_true(si == 8.0);
}

static void test_calibration_windows(void **state)
{
    const double sentinel = 123.25;
    double si;
    (void)state;
    /* -4 V is inside the ADC window but gives 3 + 10 = 13, outside the range: invalid */
    si = sentinel;
    assert_false(sdre_sensor_calibrate(&k_cal, -4.0, &si));
    assert_true(si == sentinel);
    /* the range is closed: -3.5 V gives exactly its upper end 11.75, 5 V its lower end -9.5 */
    assert_true(sdre_sensor_calibrate(&k_cal, -3.5, &si));
    assert_true(si == 11.75);
    assert_true(sdre_sensor_calibrate(&k_cal, 5.0, &si));
    assert_true(si == -9.5);
    si = sentinel;
    assert_false(sdre_sensor_calibrate(&k_cal, -3.75, &si)); /* 12.375 */
    assert_false(sdre_sensor_calibrate(&k_cal, 5.25, &si));  /* -10.125 */
    assert_true(si == sentinel);
    {
        /* a wide range, so only the ADC window decides; it is closed too */
        sdre_sensor_cal wide = k_cal;
        wide.min_SI = -100.0;
        wide.max_SI = 100.0;
        assert_true(sdre_sensor_calibrate(&wide, 6.0, &si));
        assert_true(si == -12.0);
        assert_true(sdre_sensor_calibrate(&wide, -4.0, &si));
        assert_true(si == 13.0);
        si = sentinel;
        assert_false(sdre_sensor_calibrate(&wide, nextafter(6.0, 7.0), &si));
        assert_false(sdre_sensor_calibrate(&wide, nextafter(-4.0, -5.0), &si));
        assert_false(sdre_sensor_calibrate(&wide, (double)NAN, &si));
        assert_false(sdre_sensor_calibrate(&wide, (double)INFINITY, &si));
        assert_false(sdre_sensor_calibrate(&wide, -(double)INFINITY, &si));
        assert_true(si == sentinel); /* untouched on every failure */
    }
}

static void test_calibration_check(void **state)
{
    sdre_sensor_cal c;
    (void)state;
    assert_true(sdre_sensor_cal_valid(&k_cal));
    c = k_cal;
    c.scale_SI_per_V = 0.0;
    assert_false(sdre_sensor_cal_valid(&c));
    c = k_cal;
    c.offset_SI = (double)NAN;
    assert_false(sdre_sensor_cal_valid(&c));
    c = k_cal;
    c.adc_max_V = c.adc_min_V; /* empty window */
    assert_false(sdre_sensor_cal_valid(&c));
    c = k_cal;
    c.min_SI = 20.0; /* range upside down */
    assert_false(sdre_sensor_cal_valid(&c));
    c = k_cal;
    c.max_SI = (double)INFINITY;
    assert_false(sdre_sensor_cal_valid(&c));
}

/* Four channels with four different calibrations: each reading must use its own. */
static void four_channel_config(sdre_controller_config *cfg)
{
    sdre_controller_config_default(cfg);
    cfg->position = k_cal;                                         /* 3 - 2.5 V */
    cfg->pressure_a.scale_SI_per_V = 4e6;
    cfg->pressure_a.offset_SI = 1e5;                               /* 1e5 + 4e6 V */
    cfg->pressure_b.scale_SI_per_V = 2e6;
    cfg->pressure_b.offset_SI = -5e5;                              /* -5e5 + 2e6 V */
    cfg->spool.scale_SI_per_V = 0.5;
    cfg->spool.offset_SI = 0.25;                                   /* 0.25 + 0.5 V */
}

static void test_acquire_calibrates_each_channel(void **state)
{
    sdre_controller_config cfg;
    hal_double d;
    sdre_hal hal = {&k_double_ops, NULL};
    sdre_measurement m;
    (void)state;
    four_channel_config(&cfg);
    memset(&d, 0, sizeof d);
    hal.ctx = &d;
    d.in.position_V = 1.5;
    d.in.pressure_a_V = 2.5;
    d.in.pressure_b_V = 1.25;
    d.in.spool_V = -3.0;
    d.in.estop_pressed = true;
    assert_int_equal(sdre_acquire(&cfg, &hal, &m), 0u); /* the E-stop is not a reading fault */
    assert_int_equal(d.reads, 1);
    assert_true(m.position_m == -0.75);
    assert_true(m.pressure_a_Pa == 1e5 + 4e6 * 2.5);
    assert_true(m.pressure_b_Pa == -5e5 + 2e6 * 1.25);
    assert_true(m.spool_V == 0.25 + 0.5 * -3.0);
    assert_true(m.estop_pressed);
}

static void test_acquire_fault_bits(void **state)
{
    static const struct {
        int channel;
        double volts;
        uint32_t bit;
    } cases[] = {
        {0, (double)NAN, SDRE_FAULT_POSITION_SENSOR},   {0, 9.999, SDRE_FAULT_POSITION_SENSOR},
        {1, -0.5, SDRE_FAULT_PRESSURE_A},       {1, (double)INFINITY, SDRE_FAULT_PRESSURE_A},
        {2, 9.999, SDRE_FAULT_PRESSURE_B},      {3, (double)NAN, SDRE_FAULT_SPOOL_SENSOR},
        {3, -9.999, SDRE_FAULT_SPOOL_SENSOR},
    };
    sdre_controller_config cfg;
    hal_double d;
    sdre_hal hal = {&k_double_ops, NULL};
    sdre_measurement m;
    size_t i;
    (void)state;
    sdre_controller_config_default(&cfg);
    hal.ctx = &d;
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        memset(&d, 0, sizeof d);
        d.in.position_V = 0.5;
        d.in.pressure_a_V = 1.0;
        d.in.pressure_b_V = 1.0;
        d.in.spool_V = 1.0;
        if (cases[i].channel == 0) d.in.position_V = cases[i].volts;
        if (cases[i].channel == 1) d.in.pressure_a_V = cases[i].volts;
        if (cases[i].channel == 2) d.in.pressure_b_V = cases[i].volts;
        if (cases[i].channel == 3) d.in.spool_V = cases[i].volts;
        assert_int_equal(sdre_acquire(&cfg, &hal, &m), cases[i].bit);
        /* the invalid channel reads 0, the others their value */
        assert_true(m.position_m == (cases[i].channel == 0 ? 0.0 : 0.5 * 0.02));
        assert_true(m.pressure_a_Pa == (cases[i].channel == 1 ? 0.0 : 4e6));
        assert_true(m.pressure_b_Pa == (cases[i].channel == 2 ? 0.0 : 4e6));
        assert_true(m.spool_V == (cases[i].channel == 3 ? 0.0 : 1.0));
    }
    /* several at once */
    d.in.position_V = (double)NAN;
    d.in.pressure_a_V = (double)NAN;
    d.in.pressure_b_V = (double)NAN;
    d.in.spool_V = (double)NAN;
    assert_int_equal(sdre_acquire(&cfg, &hal, &m),
                     SDRE_FAULT_POSITION_SENSOR | SDRE_FAULT_PRESSURE_A | SDRE_FAULT_PRESSURE_B |
                         SDRE_FAULT_SPOOL_SENSOR);
}

static void test_acquire_hal_errors(void **state)
{
    sdre_controller_config cfg;
    hal_double d;
    sdre_hal hal = {&k_double_ops, NULL};
    sdre_measurement m;
    (void)state;
    sdre_controller_config_default(&cfg);
    memset(&d, 0, sizeof d);
    hal.ctx = &d;
    d.in.position_V = 0.5;
    d.in.pressure_a_V = 1.0;
    d.in.pressure_b_V = 1.0;
    d.in.spool_V = 1.0;
    d.in.estop_pressed = true;
    /* a failed read's values must not be used: all 0, E-stop not seen */
    d.status = SDRE_HAL_OVERRUN;
    assert_int_equal(sdre_acquire(&cfg, &hal, &m), SDRE_FAULT_OVERRUN);
    assert_true(m.position_m == 0.0 && m.pressure_a_Pa == 0.0 && m.pressure_b_Pa == 0.0 &&
                m.spool_V == 0.0);
    assert_false(m.estop_pressed);
    d.status = SDRE_HAL_IO_ERROR;
    assert_int_equal(sdre_acquire(&cfg, &hal, &m), SDRE_FAULT_HAL_READ);
    assert_true(m.position_m == 0.0 && m.spool_V == 0.0);
    assert_false(m.estop_pressed);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_calibration_offset_and_scale),
        cmocka_unit_test(test_calibration_windows),
        cmocka_unit_test(test_calibration_check),
        cmocka_unit_test(test_acquire_calibrates_each_channel),
        cmocka_unit_test(test_acquire_fault_bits),
        cmocka_unit_test(test_acquire_hal_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
