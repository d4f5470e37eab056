/**
 * @file sdre_ds1103_port.h
 * @brief HAL backend for the dSPACE DS1103 PPC board on RTLib1103 (docs/ds1103.md).
 *
 * One tick through this backend:
 *
 *   read_inputs:   ds1103_adc_start(converters of the four inputs)
 *                  ds1103_adc_read_ch(ch) x 4   -> volts = offset + scale * [-1, 1)
 *                  ds1103_bit_io_read()         -> E-stop input
 *   write_outputs: volts / scale -> clamp to [dac_min_unit, dac_max_unit] -> ds1103_dac_write
 *                  ds1103_bit_io_set/clear(valve enable)
 *                  ds1103_dac_strobe()           (latched mode: one DAC update per tick)
 *
 * The backend deals in volts only; calibration to SI units stays in the controller's
 * configuration (sdre_controller.h). Channel numbers, scalings and the digital I/O lines are
 * in one configuration struct, sdre_ds1103_config.
 *
 * Interlocks of the backend itself, independent of the controller: after an SRT overrun, and
 * while the E-stop input reads "pressed", every write puts the valve to its safe value and
 * drops the valve enable, whatever the command says.
 *
 * Plain C (C89 syntax, no compiler extensions) for dSPACE's Microtec compiler.
 */
#ifndef SDRE_DS1103_PORT_H
#define SDRE_DS1103_PORT_H

#include "sdre_hal.h"
#include "sdre_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** ADC channels of the DS1103: 1..16 multiplexed (4 converters of 4 channels), 17..20 parallel
 *  (one converter each). */
#define SDRE_DS1103_ADC_CHANNELS 20u
/** DAC channels of the DS1103. */
#define SDRE_DS1103_DAC_CHANNELS 8u
/** Bits of the DS1103 digital port (4 groups of 8, each group input or output). */
#define SDRE_DS1103_DIO_BITS 32u
/** Full-scale voltage of the DS1103 ADC and DAC: RTLib unit 1.0 is 10 V. */
#define SDRE_DS1103_FULL_SCALE_V 10.0
/** Upper end of ds1103_dac_write's range (RTLib unit); the lower end is -1.0. */
#define SDRE_DS1103_DAC_MAX_UNIT 0.999969
/** Lower end of ds1103_dac_write's range (RTLib unit). */
#define SDRE_DS1103_DAC_MIN_UNIT (-1.0)

/* ControlDesk's data capture, as dSPACE's handcoded examples do it: the tick's time stamp
 * read right after RTLIB_SRT_ISR_BEGIN() and host service 1 called with it once the tick's
 * values are final (the names and signatures are an assumption, docs/ds1103.md). Expanded in
 * the program only, where brtenv.h declares them; a board build whose RTLib spells them
 * otherwise defines these two macros on its command line. */
#ifndef SDRE_DS1103_TIMESTAMP_READ
#define SDRE_DS1103_TIMESTAMP_READ(stamp_ptr) ts_timestamp_read(stamp_ptr)
#endif
#ifndef SDRE_DS1103_HOST_SERVICE
#define SDRE_DS1103_HOST_SERVICE(stamp_ptr) host_service(1, (stamp_ptr))
#endif

/** One analogue input: volts = offset_V + scale_V_per_unit * ds1103_adc_read_ch(channel). */
typedef struct sdre_ds1103_adc_input {
    unsigned int channel;    /**< ADC channel 1..20 */
    double scale_V_per_unit; /**< 10 V for +/-10 V; negative to invert the wiring polarity */
    double offset_V;         /**< added after scaling (V), e.g. a conditioning amplifier's offset */
} sdre_ds1103_adc_input;

/** Channel numbers and scalings of the rig on the DS1103. */
typedef struct sdre_ds1103_config {
    sdre_ds1103_adc_input position;   /**< position transducer */
    sdre_ds1103_adc_input pressure_a; /**< chamber A pressure transducer */
    sdre_ds1103_adc_input pressure_b; /**< chamber B pressure transducer */
    sdre_ds1103_adc_input spool;      /**< valve spool LVDT */
    unsigned int valve_dac_channel;   /**< DAC channel 1..8 of the valve command */
    double dac_V_per_unit;            /**< DAC volts per RTLib unit (10 V); negative inverts */
    double dac_min_unit;              /**< clamp of the DAC unit, lower end (>= -1) */
    double dac_max_unit;              /**< clamp of the DAC unit, upper end (<= 0.999969) */
    double valve_safe_V;              /**< command that centres the spool (V); the controller's
                                           valve_safe_V */
    unsigned int valve_enable_bit;    /**< digital port bit 0..31 of the valve amplifier enable;
                                           its group of 8 bits becomes an output group */
    int valve_enable_active_high;     /**< nonzero: bit high = valve enabled */
    unsigned int estop_bit;           /**< digital port bit 0..31 of the E-stop chain; its group
                                           must not hold the enable bit (stays an input group) */
    int estop_pressed_level;          /**< input level (0 or 1) that means "E-stop pressed" */
} sdre_ds1103_config;

/** Backend state. Caller-owned (the program keeps it in a static struct); fields read-only.
 *  The volatile fields are shared between the SRT interrupt and its nested (overrunning)
 *  entries. */
typedef struct sdre_ds1103_port {
    sdre_ds1103_config cfg;
    unsigned int adc_start_mask;         /**< ds1103_adc_start mask: bit k-1 = converter k */
    unsigned long dio_set_mask;          /**< valve enable bit as a port mask */
    unsigned int dio_output_groups;      /**< ds1103_bit_io_init mask: bit g = group g output */
    double safe_unit;                    /**< DAC unit of valve_safe_V (clamped) */
    volatile unsigned long srt_entries;  /**< SRT interrupt entries, counted before the RTLib
                                              overrun check: a nested entry is counted too */
    volatile unsigned long ticks_begun;  /**< ticks that passed the RTLib overrun check */
    volatile int overrun_latched;        /**< an SRT overrun was seen; cleared only by a reset */
    int estop_seen;                      /**< the last read saw the E-stop input pressed */
    int outputs_safe;                    /**< the last write put the valve safe and disabled */
    unsigned long reads;                 /**< read_inputs calls */
    unsigned long writes;                /**< write_outputs calls */
    unsigned long interlock_writes;      /**< writes overridden by the backend's interlocks */
    double last_dac_unit;                /**< unit of the last ds1103_dac_write */
    int last_enable;                     /**< enable state of the last write */
} sdre_ds1103_port;

/** @brief The board layout documented in docs/ds1103.md: position ch 1, P_A ch 5, P_B ch 9,
 *         spool ch 13 (one multiplexed 16-bit converter each, so all four convert at once),
 *         valve DAC ch 1, +/-10 V everywhere, valve enable bit 0 active high, E-stop bit 8
 *         pressed when low, valve_safe_V 0. */
void sdre_ds1103_config_default(sdre_ds1103_config *cfg);

/**
 * @brief Check a configuration.
 * @return SDRE_OK; SDRE_INVALID_INPUT for NULL, a channel or bit out of range, two inputs on one
 *         converter (a converter converts one channel per start), scales that are zero or not
 *         finite, a clamp outside [-1, 0.999969] or empty, a safe value that is not finite, the
 *         enable and E-stop bits in one group of 8, or an E-stop level other than 0 or 1.
 */
sdre_status sdre_ds1103_config_check(const sdre_ds1103_config *cfg);

/**
 * @brief Check @p cfg, set up the board and fill @p hal with this backend.
 *
 * Calls, in this order: ds1103_dac_init(DS1103_DACMODE_LATCHED), ds1103_bit_io_init(output
 * groups) (RTLib writes 0 to the whole port here: wire the enable active high so that 0 means
 * disabled), ds1103_dac_write(safe value), the enable bit to "disabled", ds1103_dac_strobe(),
 * ds1103_adc_mux(ch) for each multiplexed input (each converter serves one input, so the
 * multiplexers are set once here and have settled long before the first conversion).
 * Must run after RTLib's init() and before the SRT starts.
 * @return SDRE_OK, or SDRE_INVALID_INPUT (nothing touched, @p hal left unchanged).
 */
sdre_status sdre_ds1103_port_init(sdre_ds1103_port *port, const sdre_ds1103_config *cfg,
                                  sdre_hal *hal);

/** @brief The backend's operations (read_inputs / write_outputs on a sdre_ds1103_port). */
const sdre_hal_ops *sdre_ds1103_hal_ops(void);

/** @brief Call first in the SRT interrupt, before RTLIB_SRT_ISR_BEGIN(). */
void sdre_ds1103_port_isr_entry(sdre_ds1103_port *port);

/** @brief Call right after RTLIB_SRT_ISR_BEGIN(): this tick passed RTLib's overrun check. */
void sdre_ds1103_port_tick_begin(sdre_ds1103_port *port);

/**
 * @brief Latch an overrun when the SRT interrupt has been entered more often than ticks began
 *        (a nested entry that RTLib's overrun check turned away). read_inputs, write_outputs and
 *        the program call this.
 * @return nonzero when an overrun is latched; a NULL @p port reads as an overrun (1).
 */
int sdre_ds1103_port_overrun_check(sdre_ds1103_port *port);

/** @brief Latch an overrun reported by other means (e.g. RTLib's error message). */
void sdre_ds1103_port_latch_overrun(sdre_ds1103_port *port);

/** @brief Valve to its safe value, enable dropped, one strobe; regardless of any command. */
void sdre_ds1103_port_force_safe(sdre_ds1103_port *port);

/**
 * @brief DAC unit for a valve command: @p volts / dac_V_per_unit clamped to
 *        [dac_min_unit, dac_max_unit]; NaN gives the safe value's unit (ds1103_dac_write
 *        converts to a 16-bit integer, where NaN is undefined), +/-Inf the clamp ends; 0 for a NULL
 *        @p port.
 */
double sdre_ds1103_dac_unit(const sdre_ds1103_port *port, double volts);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_DS1103_PORT_H */
