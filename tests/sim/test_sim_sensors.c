/* The rig's transducers with a non-zero offset on every channel (the default calibration has
 * none): volts = offset + scale x value, then the 16-bit converter (noise off). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "sdre_sim_rig.h"
#include "sim_test_util.h"

static void test_transducer_offsets(void **state)
{
    static const double offset_V[SDRE_SIM_CH_COUNT] = {0.5, -0.25, 0.75, -1.5};
    sdre_sim_rig_config cfg;
    sdre_sim_rig rig;
    sdre_hal hal;
    sdre_hal_inputs in;
    double pa, pb, want[SDRE_SIM_CH_COUNT], got[SDRE_SIM_CH_COUNT];
    const double lsb = 20.0 / 65536.0;
    size_t ch;
    (void)state;
    sdre_sim_rig_config_default(&cfg);
    cfg.noise = false;
    cfg.initial_position_m = 0.03;
    for (ch = 0; ch < SDRE_SIM_CH_COUNT; ++ch) {
        cfg.sensor[ch].offset_V = offset_V[ch];
    }
    assert_true(sdre_sim_rig_init(&rig, &cfg));
    sdre_sim_rig_hal(&rig, &hal);
    memset(&in, 0, sizeof in);
    assert_int_equal(hal.ops->read_inputs(hal.ctx, &in), SDRE_HAL_OK);
    sdre_sim_plant_chamber_pressures(&rig.plant, &pa, &pb);
    want[SDRE_SIM_CH_POSITION] = 0.5 + 0.03 / 0.02;
    want[SDRE_SIM_CH_PRESSURE_A] = -0.25 + pa / 4e6;
    want[SDRE_SIM_CH_PRESSURE_B] = 0.75 + pb / 4e6;
    want[SDRE_SIM_CH_SPOOL] = -1.5 + rig.plant.x[SDRE_X_VE];
    got[SDRE_SIM_CH_POSITION] = in.position_V;
    got[SDRE_SIM_CH_PRESSURE_A] = in.pressure_a_V;
    got[SDRE_SIM_CH_PRESSURE_B] = in.pressure_b_V;
    got[SDRE_SIM_CH_SPOOL] = in.spool_V;
    for (ch = 0; ch < SDRE_SIM_CH_COUNT; ++ch) {
        assert_near(got[ch], want[ch], 0.5 * lsb); /* the converter rounds to its code */
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_transducer_offsets),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
