/**
 * @file rtlib_double.h
 * @brief Control and inspection of the RTLib1103 test double (brtenv.h): the call log, the
 *        analogue and digital inputs, the DAC and digital outputs, and the simulated SRT.
 */
#ifndef RTLIB1103_DOUBLE_H
#define RTLIB1103_DOUBLE_H

#include <stddef.h>

#include "brtenv.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Every call the double records. */
typedef enum rtlib_double_call {
    RTLIB_CALL_INIT = 0,
    RTLIB_CALL_ADC_START,     /**< arg: mask */
    RTLIB_CALL_ADC_MUX,       /**< arg: channel */
    RTLIB_CALL_ADC_READ_CH,   /**< arg: channel, value: returned unit */
    RTLIB_CALL_ADC_READ_CONV, /**< arg: converter, value: returned unit */
    RTLIB_CALL_DAC_INIT,      /**< arg: mode */
    RTLIB_CALL_DAC_WRITE,     /**< arg: channel, value: unit as passed (before RTLib's clamp) */
    RTLIB_CALL_DAC_STROBE,
    RTLIB_CALL_BIT_IO_INIT,   /**< arg: group mask */
    RTLIB_CALL_BIT_IO_WRITE,  /**< arg: value */
    RTLIB_CALL_BIT_IO_SET,    /**< arg: mask */
    RTLIB_CALL_BIT_IO_CLEAR,  /**< arg: mask */
    RTLIB_CALL_BIT_IO_READ,   /**< arg: value returned */
    RTLIB_CALL_SRT_START,     /**< value: period (s) */
    RTLIB_CALL_ISR_BEGIN,     /**< a tick passed the overrun check */
    RTLIB_CALL_ISR_OVERRUN,   /**< a nested entry was turned away */
    RTLIB_CALL_ISR_END,
    RTLIB_CALL_BACKGROUND,
    RTLIB_CALL_TIMESTAMP_READ, /**< value: the time stamp returned (s) */
    RTLIB_CALL_HOST_SERVICE,   /**< arg: service number, value: time of its stamp (s) */
    RTLIB_CALL_KIND_COUNT
} rtlib_double_call;

/** One log entry. */
typedef struct rtlib_double_entry {
    rtlib_double_call call;
    unsigned long arg;
    double value;
    unsigned long interrupt; /**< timer interrupts delivered before this call (nested too) */
} rtlib_double_entry;

/** Log capacity; later calls are counted but not logged. */
#define RTLIB_DOUBLE_LOG_CAPACITY 16384u

/** @brief Power-up state: log and counters cleared, inputs 0, DAC uninitialised, SRT stopped,
 *         overrun stops the timer, no preemption armed, no background hook. */
void rtlib_double_reset(void);
/** @brief Clear the log and the per-call counters only. */
void rtlib_double_log_clear(void);
size_t rtlib_double_log_length(void);
/** @return entry @p i, NULL past the end. */
const rtlib_double_entry *rtlib_double_log_at(size_t i);
/** @return index of the first entry of @p call at or after @p from, or -1. */
long rtlib_double_find(rtlib_double_call call, size_t from);
/** @return index of the last logged entry of @p call, or -1. */
long rtlib_double_find_last(rtlib_double_call call);
/** @return calls of @p call since the last reset or log clear (also beyond the log capacity). */
unsigned long rtlib_double_count(rtlib_double_call call);
const char *rtlib_double_call_name(rtlib_double_call call);

/** @brief Analogue value at ADC channel 1..20 (RTLib unit, 1.0 = 10 V; clamped to [-1, 1)). */
void rtlib_double_set_adc(unsigned int channel, double unit);
/** @return the multiplexer selection of converter 1..4 (a channel 1..16). */
unsigned int rtlib_double_mux(unsigned int converter);
/** @return reads of a converter not started since its previous read. */
unsigned long rtlib_double_stale_reads(void);
/** @return reads of a multiplexed channel whose converter had converted another channel. */
unsigned long rtlib_double_wrong_mux_reads(void);

/** @return -1 before ds1103_dac_init, else the mode. */
int rtlib_double_dac_mode(void);
/** @return DAC channel 1..8 output (RTLib unit) as it appears at the connector. */
double rtlib_double_dac_output(unsigned int channel);
/** @return DAC channel 1..8 value written and not yet strobed in latched mode. */
double rtlib_double_dac_register(unsigned int channel);
/** @return ds1103_dac_write calls with a NaN value (undefined on the real board). */
unsigned long rtlib_double_dac_nan_writes(void);

/** @brief Level (0/1) at digital port bit 0..31 when its group is an input. */
void rtlib_double_set_digital_input(unsigned int bit, int level);
/** @return the level at digital port bit 0..31 (driven by the port for output groups). */
int rtlib_double_digital_pin(unsigned int bit);
/** @return the ds1103_bit_io_init group mask, 0 before the call. */
unsigned int rtlib_double_dio_output_groups(void);

/** @return nonzero while the timer interrupt is enabled. */
int rtlib_double_srt_running(void);
double rtlib_double_srt_period(void);
/** @brief Deliver up to @p n timer interrupts (each runs the ISR to its end).
 *  @return how many were delivered (fewer once an overrun stopped the timer). */
unsigned long rtlib_double_fire(unsigned long n);
/** @brief During the @p nth call (1-based, counted from now) of @p call, the timer fires
 *         again: the ISR is entered nested, as a late tick's next interrupt would. */
void rtlib_double_preempt_at(rtlib_double_call call, unsigned long nth);
/** @brief Nonzero (default, as RTLib1103 does): an overrun disables the timer interrupt.
 *         Zero: the timer keeps running after an overrun. */
void rtlib_double_set_overrun_stops(int stops);
/** @return overruns seen by RTLIB_SRT_ISR_BEGIN. */
unsigned long rtlib_double_overruns(void);

/** @brief Called at each RTLIB_BACKGROUND_SERVICE() with the pass number (1, 2, ...). */
void rtlib_double_set_background_hook(void (*hook)(unsigned long pass));

#ifdef __cplusplus
}
#endif

#endif /* RTLIB1103_DOUBLE_H */
