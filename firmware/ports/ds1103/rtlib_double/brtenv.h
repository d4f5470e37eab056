/**
 * @file brtenv.h
 * @brief Test double of dSPACE's RTLib1103 entry header, for host builds of the DS1103 port.
 *
 * Declares the documented RTLib1103 functions the port calls, with their documented
 * signatures, and the environment macros (init, RTLIB_SRT_*, RTLIB_BACKGROUND_SERVICE) mapped
 * onto a simulation in rtlib_double.c. Tests drive and inspect the simulation through
 * rtlib_double.h. This is not dSPACE's header; the real one comes with dSPACE's software.
 *
 * Modelled behaviour (docs/ds1103.md lists what it rests on):
 * - ds1103_adc_start(mask): bit k-1 starts converter k; each converter samples the channel its
 *   multiplexer selects (converters 1..4: channels 1..16 via ds1103_adc_mux, reset selects the
 *   first of each four; converters 5..8: channels 17..20).
 * - ds1103_adc_read_ch(ch): returns the last conversion of ch's converter, [-1, 1); it starts
 *   nothing and does not switch the multiplexer.
 * - ds1103_dac_write(ch, v): clamps v to [-1, 0.999969]; in latched mode the output changes
 *   only at ds1103_dac_strobe().
 * - ds1103_bit_io_init(mask): bit g makes group g (bits 8g..8g+7) an output; writes 0.
 * - RTLIB_SRT_ISR_BEGIN(): a timer interrupt that arrives while the previous tick runs is an
 *   overrun: the timer interrupt is disabled, and the nested entry returns at once.
 * - ts_timestamp_read(ts): the time of the interrupt being served, (interrupts - 1) x period;
 *   host_service(nr, ts): ControlDesk's data capture, recorded with nr and the time in ts.
 */
#ifndef RTLIB1103_DOUBLE_BRTENV_H
#define RTLIB1103_DOUBLE_BRTENV_H

#ifdef __cplusplus
extern "C" {
#endif

/* dstypes.h */
typedef unsigned short UInt16;
typedef short Int16;
typedef unsigned int UInt32;
typedef int Int32;
typedef float Float32;
typedef double Float64;
typedef double dsfloat;

/* Io1103.h */
#define DS1103_DACMODE_LATCHED 0
#define DS1103_DACMODE_TRANSPARENT 1
#define DS1103_ADC1 0x0001
#define DS1103_ADC2 0x0002
#define DS1103_ADC3 0x0004
#define DS1103_ADC4 0x0008
#define DS1103_ADC5 0x0010
#define DS1103_ADC6 0x0020
#define DS1103_ADC7 0x0040
#define DS1103_ADC8 0x0080
#define DS1103_DAC_MIN (-1.0)
#define DS1103_DAC_MAX 0.999969

void ds1103_adc_start(UInt16 mask);
void ds1103_adc_mux(UInt16 channel);
Float64 ds1103_adc_read_ch(UInt16 channel);
Float64 ds1103_adc_read_conv(UInt16 converter);
void ds1103_dac_init(UInt16 dac_mode);
void ds1103_dac_write(UInt16 channel, Float64 value);
void ds1103_dac_strobe(void);
void ds1103_bit_io_init(UInt16 mask);
void ds1103_bit_io_write(UInt32 value);
void ds1103_bit_io_set(UInt32 mask);
void ds1103_bit_io_clear(UInt32 mask);
UInt32 ds1103_bit_io_read(void);

/* Time stamps and the host service, as dSPACE's handcoded examples use them:
 *   ts_timestamp_type ts; ts_timestamp_read(&ts); ... host_service(1, &ts); */
typedef struct ts_timestamp_type {
    UInt32 mat;   /* whole seconds */
    UInt32 fract; /* fraction of a second, in units of 2^-32 s */
} ts_timestamp_type;
typedef ts_timestamp_type *ts_timestamp_ptr_type;
void ts_timestamp_read(ts_timestamp_ptr_type ts);
void host_service(Int32 service_number, ts_timestamp_ptr_type ts);

/* What the environment macros expand to in the double. */
void rtlib_double_init(void);
void rtlib_double_srt_start(double period_s, void (*isr)(void));
int rtlib_double_isr_begin(void);
void rtlib_double_isr_end(void);
void rtlib_double_background_service(void);

#define init() rtlib_double_init()
#define RTLIB_SRT_START(sample_time, isr) rtlib_double_srt_start((double)(sample_time), isr)
/* Like RTLib's, it returns from the interrupt function on an overrun. */
#define RTLIB_SRT_ISR_BEGIN()               \
    {                                       \
        if (rtlib_double_isr_begin() != 0) { \
            return;                         \
        }                                   \
    }
#define RTLIB_SRT_ISR_END() rtlib_double_isr_end()
#define RTLIB_BACKGROUND_SERVICE() rtlib_double_background_service()

#ifdef __cplusplus
}
#endif

#endif /* RTLIB1103_DOUBLE_BRTENV_H */
