/**
 * @file sdre_sim_rig.h
 * @brief The simulated rig: plant, sensors, converters, discrete I/O, fault injection, and the
 *        HAL backend (sdre_hal_ops) the controller talks to.
 *
 * The rig owns simulated time. One tick k, in lock-step with the controller:
 *   controller step at t_k (read_inputs samples the plant at t_k, write_outputs latches the DAC)
 *   -> sdre_sim_rig_advance(): the plant integrates over [t_k, t_k + tick] with the latched
 *      command held (zero-order hold), in cfg.substeps RK4 sub-steps.
 *
 * Sensor chain per channel: true value (SI) -> volts = offset_V + scale_V_per_SI * value
 * -> + Gaussian noise (datasheet uncertainty taken as 3 sigma; xoshiro256** seeded with
 * cfg.seed, drawn in the fixed order position, P_A, P_B, spool, so runs are reproducible)
 * -> fault injection -> 16-bit ADC (clamped to [min, max - 1 LSB], rounded to the LSB).
 * Defaults match sdre_controller_config_default(): y = 0.02 m/V * V (+/-10 V = +/-0.2 m),
 * P = 4e6 Pa/V * V (0..10 V = 0..400 bar), spool ve = 1 V/V * V.
 *
 * Valve output: the command is clamped to the DAC range and rounded to its 16-bit LSB. The valve
 * receives it only while valve_enable is true and the E-stop is released; otherwise it receives
 * 0 V (amplifier off: the spool returns to its bias v_e0, inside the dead band, no flow). The
 * E-stop acts on the amplifier directly, as a hard-wired safety chain does, whatever the software
 * writes. A non-finite command is latched as 0 V and counted.
 */
#ifndef SDRE_SIM_RIG_H
#define SDRE_SIM_RIG_H

#include <stdint.h>
#include <stdbool.h>
#include "sdre_hal.h"
#include "sdre_sim_plant.h"
#include "sdre_sim_prng.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Analogue input channels. */
typedef enum sdre_sim_channel {
    SDRE_SIM_CH_POSITION = 0,   /**< position transducer, SI = m */
    SDRE_SIM_CH_PRESSURE_A = 1, /**< chamber A, SI = Pa */
    SDRE_SIM_CH_PRESSURE_B = 2, /**< chamber B, SI = Pa */
    SDRE_SIM_CH_SPOOL = 3,      /**< spool LVDT, SI = V of spool position */
    SDRE_SIM_CH_COUNT = 4
} sdre_sim_channel;

/** Injectable sensor faults. */
typedef enum sdre_sim_fault_kind {
    SDRE_SIM_FAULT_NONE = 0,    /**< healthy */
    SDRE_SIM_FAULT_STUCK = 1,   /**< reading frozen at the last healthy conversion */
    SDRE_SIM_FAULT_NAN = 2,     /**< reading NaN (a broken conversion result) */
    SDRE_SIM_FAULT_FIXED = 3,   /**< sensor output forced to value_V (open wire, rail), then ADC */
    SDRE_SIM_FAULT_OFFSET = 4,  /**< sensor output shifted by value_V (drift), then ADC */
    SDRE_SIM_FAULT_DROPOUT = 5, /**< no conversion: read_inputs returns SDRE_HAL_IO_ERROR */
    SDRE_SIM_FAULT_DRIFT = 6    /**< sensor output shifted by value_V x (t - start_s) (V/s), then
                                     ADC: a drift growing from the fault's start */
} sdre_sim_fault_kind;

/** One fault, active for start_s <= t < end_s (rig time). */
typedef struct sdre_sim_fault {
    sdre_sim_fault_kind kind;
    double start_s;  /**< (s) */
    double end_s;    /**< (s), INFINITY for a permanent fault */
    double value_V;  /**< for FIXED and OFFSET (V), DRIFT (V/s); for the valve, the setpoint
                          and the clock see sdre_sim_rig_config */
} sdre_sim_fault;

/** Transducer model of one channel: volts = offset_V + scale_V_per_SI * value. */
typedef struct sdre_sim_sensor {
    double scale_V_per_SI;  /**< sensitivity (V per SI unit) */
    double offset_V;        /**< output at value 0 (V) */
    double noise_sigma_SI;  /**< one standard deviation of the noise (SI) */
} sdre_sim_sensor;

/** Rig configuration. */
typedef struct sdre_sim_rig_config {
    sdre_sim_plant_config plant;
    double tick_s;                              /**< control period (s), 1e-3 */
    unsigned substeps;                          /**< RK4 sub-steps per tick, 10 */
    double initial_position_m;                  /**< plant position at t = 0 (m) */
    bool noise;                                 /**< sensor noise on */
    uint64_t seed;                              /**< noise seed */
    sdre_sim_sensor sensor[SDRE_SIM_CH_COUNT];  /**< transducers */
    double adc_min_V;                           /**< ADC range (V), -10 */
    double adc_max_V;                           /**< (V), +10 */
    unsigned adc_bits;                          /**< 16; 0 = no quantization */
    double dac_min_V;                           /**< DAC range (V), -10 */
    double dac_max_V;                           /**< (V), +10 */
    unsigned dac_bits;                          /**< 16; 0 = no quantization */
    /* Fault schedule, copied into the rig at init (all SDRE_SIM_FAULT_NONE by default). */
    sdre_sim_fault fault[SDRE_SIM_CH_COUNT];    /**< per-channel sensor faults */
    sdre_sim_fault read_fault;                  /**< HAL-level read fault (see sdre_sim_rig) */
    sdre_sim_fault write_fault;                 /**< HAL-level write fault */
    sdre_sim_fault estop;                       /**< E-stop pressed while active (any kind) */
    sdre_sim_fault valve_fault;                 /**< the valve's input while active: FIXED
                                                     forces it to value_V (a dead amplifier at
                                                     0 V, a jammed one), OFFSET adds value_V */
    sdre_sim_fault setpoint_fault;              /**< the controller's setpoint while active
                                                     (sdre_sim_sil_run()): NAN makes it NaN,
                                                     OFFSET adds value_V metres to its position
                                                     (a reference step) */
    sdre_sim_fault clock_fault;                 /**< while active (any kind) the controller is
                                                     given the previous tick's time again */
} sdre_sim_rig_config;

/** Rig state. Caller-owned; the HAL context is a pointer to it. */
typedef struct sdre_sim_rig {
    sdre_sim_rig_config cfg;
    sdre_sim_plant plant;
    sdre_sim_prng prng;
    uint64_t tick_count;                         /**< ticks advanced; time = tick_count * tick */
    double time_s;                               /**< rig time (s) */
    double dac_V;                                /**< latched DAC output (V) */
    bool valve_enable;                           /**< latched enable output */
    bool estop_pressed;                          /**< E-stop input (set by a test or tool; the
                                                      schedule cfg.estop presses it as well) */
    sdre_sim_fault fault[SDRE_SIM_CH_COUNT];     /**< per-channel sensor faults */
    sdre_sim_fault read_fault;                   /**< HAL-level: DROPOUT -> IO error on read;
                                                      any other kind -> SDRE_HAL_OVERRUN */
    sdre_sim_fault write_fault;                  /**< HAL-level: any kind -> write fails
                                                      (SDRE_HAL_IO_ERROR), outputs not latched */
    sdre_sim_fault valve_fault;                  /**< the valve's input (cfg.valve_fault) */
    double last_good_V[SDRE_SIM_CH_COUNT];       /**< last healthy conversion (for STUCK) */
    sdre_hal_inputs last_inputs;                 /**< what the last read returned */
    uint32_t reads;                              /**< read_inputs calls */
    uint32_t writes;                             /**< successful write_outputs calls */
    uint32_t nonfinite_commands;                 /**< commands latched as 0 V because not finite */
} sdre_sim_rig;

/** @brief Paper rig: plant defaults, 1 ms, 10 sub-steps, noise on with seed 1, calibration of
 *         sdre_controller_config_default(), 16-bit +/-10 V converters. */
void sdre_sim_rig_config_default(sdre_sim_rig_config *cfg);

/** @brief Initialise @p rig at t = 0 (valve disabled, 0 V latched, E-stop released, the
 *         configured fault schedule armed).
 *  @return false for a bad configuration (plant, tick, substeps, converter ranges). */
bool sdre_sim_rig_init(sdre_sim_rig *rig, const sdre_sim_rig_config *cfg);

/** @brief Fill @p hal with the rig's backend (ops table and context @p rig). */
void sdre_sim_rig_hal(sdre_sim_rig *rig, sdre_hal *hal);

/** @brief The backend's operations (read_inputs, write_outputs); context: sdre_sim_rig *. */
const sdre_hal_ops *sdre_sim_rig_ops(void);

/** @brief Integrate the plant over the next tick with the latched command held; time += tick. */
void sdre_sim_rig_advance(sdre_sim_rig *rig);

/** @brief The voltage the valve amplifier passes on now: the DAC output when enabled and the
 *         E-stop is released, else 0 V; an active valve fault forces (FIXED) or shifts (OFFSET)
 *         it. */
double sdre_sim_rig_valve_input_V(const sdre_sim_rig *rig);

/** @brief true while the E-stop is pressed (by estop_pressed or the schedule). */
bool sdre_sim_rig_estop(const sdre_sim_rig *rig);

/** @brief Whether @p f is active at rig time @p t_s (start_s <= t < end_s, kind not NONE). */
bool sdre_sim_fault_active(const sdre_sim_fault *f, double t_s);

/** @brief Inject (or with SDRE_SIM_FAULT_NONE clear) a fault on channel @p ch. */
void sdre_sim_rig_inject(sdre_sim_rig *rig, sdre_sim_channel ch, sdre_sim_fault_kind kind,
                         double start_s, double end_s, double value_V);

/** @brief Convert a voltage as the ADC does: clamp to [min, max - LSB], round to the LSB.
 *         NaN passes through. */
double sdre_sim_adc_convert(const sdre_sim_rig_config *cfg, double volts);

/** @brief Convert a command as the DAC does; a non-finite command gives 0 V. */
double sdre_sim_dac_convert(const sdre_sim_rig_config *cfg, double volts);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_SIM_RIG_H */
