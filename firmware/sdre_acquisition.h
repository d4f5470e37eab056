/* Acquisition stage of the controller tick (internal): one HAL read, calibration to SI units and
 * the validity window of each sensor. */
#ifndef SDRE_ACQUISITION_H
#define SDRE_ACQUISITION_H

#include <stdbool.h>
#include <stdint.h>
#include "sdre_controller.h"

#ifdef __cplusplus
extern "C" {
#endif

/** One tick's readings in SI units. A channel whose reading is invalid, and every channel when
 *  the read failed, reads 0. */
typedef struct sdre_measurement {
    double position_m;    /**< calibrated position (m) */
    double pressure_a_Pa; /**< calibrated chamber A (Pa) */
    double pressure_b_Pa; /**< calibrated chamber B (Pa) */
    double spool_V;       /**< calibrated spool position (V, model units) */
    bool estop_pressed;   /**< E-stop chain open; false when the read failed */
} sdre_measurement;

/**
 * @brief Whether @p cal is usable: all fields finite, scale non-zero, adc_min_V < adc_max_V,
 *        min_SI < max_SI.
 * @return true when usable, false otherwise.
 */
bool sdre_sensor_cal_valid(const sdre_sensor_cal *cal);

/**
 * @brief Calibrate one reading: SI = offset_SI + scale_SI_per_V * volts.
 * @return true and *si set when @p volts is finite and inside [adc_min_V, adc_max_V] and the SI
 *         value is finite and inside [min_SI, max_SI]; false otherwise (NaN, open wire, rail,
 *         out of the sensor's range), *si untouched.
 */
bool sdre_sensor_calibrate(const sdre_sensor_cal *cal, double volts, double *si);

/**
 * @brief Read all inputs through @p hal (whose ops must be set) and calibrate them with the
 *        four channel calibrations of @p cfg into @p m.
 * @return 0 when every reading is valid; SDRE_FAULT_OVERRUN when the backend reports
 *         SDRE_HAL_OVERRUN and SDRE_FAULT_HAL_READ for any other error (then all readings 0 and
 *         estop_pressed false); otherwise the OR of SDRE_FAULT_POSITION_SENSOR,
 *         SDRE_FAULT_PRESSURE_A, SDRE_FAULT_PRESSURE_B and SDRE_FAULT_SPOOL_SENSOR for the
 *         invalid readings. The E-stop is reported in m->estop_pressed, not as a fault bit (the
 *         supervisor decides on it).
 */
uint32_t sdre_acquire(const sdre_controller_config *cfg, const sdre_hal *hal,
                      sdre_measurement *m);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_ACQUISITION_H */
