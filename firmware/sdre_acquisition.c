/* Acquisition stage: HAL read, calibration and validity windows (see sdre_acquisition.h). */
#include "sdre_acquisition.h"

#include <math.h>

bool sdre_sensor_cal_valid(const sdre_sensor_cal *cal)
{
    return isfinite(cal->scale_SI_per_V) && cal->scale_SI_per_V != 0.0 &&
           isfinite(cal->offset_SI) && isfinite(cal->adc_min_V) && isfinite(cal->adc_max_V) &&
           cal->adc_min_V < cal->adc_max_V && isfinite(cal->min_SI) && isfinite(cal->max_SI) &&
           cal->min_SI < cal->max_SI;
}

bool sdre_sensor_calibrate(const sdre_sensor_cal *cal, double volts, double *si)
{
    double value;
    if (!isfinite(volts) || volts < cal->adc_min_V || volts > cal->adc_max_V) {
        return false;
    }
    value = cal->offset_SI + cal->scale_SI_per_V * volts;
    if (!isfinite(value) || value < cal->min_SI || value > cal->max_SI) {
        return false;
    }
    *si = value;
    return true;
}

uint32_t sdre_acquire(const sdre_controller_config *cfg, const sdre_hal *hal,
                      sdre_measurement *m)
{
    sdre_hal_inputs in;
    sdre_hal_status hs;
    uint32_t faults = 0u;
    /* field by field: two memset calls cost more than the ten stores (docs/wcet.md) */
    m->position_m = 0.0;
    m->pressure_a_Pa = 0.0;
    m->pressure_b_Pa = 0.0;
    m->spool_V = 0.0;
    m->estop_pressed = false;
    in.position_V = 0.0;
    in.pressure_a_V = 0.0;
    in.pressure_b_V = 0.0;
    in.spool_V = 0.0;
    in.estop_pressed = false;
    hs = hal->ops->read_inputs(hal->ctx, &in);
    if (hs == SDRE_HAL_OVERRUN) {
        return SDRE_FAULT_OVERRUN;
    }
    if (hs != SDRE_HAL_OK) {
        return SDRE_FAULT_HAL_READ; /* the values must not be used */
    }
    if (!sdre_sensor_calibrate(&cfg->position, in.position_V, &m->position_m)) {
        faults |= SDRE_FAULT_POSITION_SENSOR;
    }
    if (!sdre_sensor_calibrate(&cfg->pressure_a, in.pressure_a_V, &m->pressure_a_Pa)) {
        faults |= SDRE_FAULT_PRESSURE_A;
    }
    if (!sdre_sensor_calibrate(&cfg->pressure_b, in.pressure_b_V, &m->pressure_b_Pa)) {
        faults |= SDRE_FAULT_PRESSURE_B;
    }
    if (!sdre_sensor_calibrate(&cfg->spool, in.spool_V, &m->spool_V)) {
        faults |= SDRE_FAULT_SPOOL_SENSOR;
    }
    m->estop_pressed = in.estop_pressed;
    return faults;
}
