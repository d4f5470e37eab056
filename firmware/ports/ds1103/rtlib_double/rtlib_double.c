/* Simulation behind the RTLib1103 test double; see brtenv.h for the modelled behaviour. */
#include "rtlib_double.h"

#include <string.h>

#define ADC_CONVERTERS 8u
#define ADC_UNIT_MAX (32767.0 / 32768.0) /* largest 16-bit ADC code, as an RTLib unit */

static struct {
    rtlib_double_entry log[RTLIB_DOUBLE_LOG_CAPACITY];
    size_t log_length;
    unsigned long counts[RTLIB_CALL_KIND_COUNT];

    double adc_input[21];             /* by channel 1..20 */
    unsigned int mux[5];              /* by converter 1..4 */
    double adc_result[ADC_CONVERTERS + 1u];
    unsigned int adc_converted_channel[ADC_CONVERTERS + 1u];
    int adc_fresh[ADC_CONVERTERS + 1u];
    unsigned long stale_reads;
    unsigned long wrong_mux_reads;

    int dac_mode;
    double dac_register[9];
    double dac_output[9];
    unsigned long dac_nan_writes;

    unsigned int dio_groups;
    unsigned long dio_register;
    unsigned long dio_inputs;

    void (*isr)(void);
    double period_s;
    int srt_running;
    int isr_busy;
    int overrun_stops;
    unsigned long interrupts;
    unsigned long overruns;
    rtlib_double_call preempt_call;
    unsigned long preempt_countdown; /* 0: not armed */

    void (*background_hook)(unsigned long pass);
    unsigned long background_passes;
} sim;

static const char *const call_names[RTLIB_CALL_KIND_COUNT] = {
    "init", "ds1103_adc_start", "ds1103_adc_mux", "ds1103_adc_read_ch", "ds1103_adc_read_conv",
    "ds1103_dac_init", "ds1103_dac_write", "ds1103_dac_strobe", "ds1103_bit_io_init",
    "ds1103_bit_io_write", "ds1103_bit_io_set", "ds1103_bit_io_clear", "ds1103_bit_io_read",
    "RTLIB_SRT_START", "RTLIB_SRT_ISR_BEGIN", "RTLIB_SRT_ISR_BEGIN(overrun)",
    "RTLIB_SRT_ISR_END", "RTLIB_BACKGROUND_SERVICE", "ts_timestamp_read", "host_service"};

static void deliver_interrupt(void)
{
    sim.interrupts++;
    sim.isr();
}

static void record(rtlib_double_call call, unsigned long arg, double value)
{
    sim.counts[call]++;
    if (sim.log_length < RTLIB_DOUBLE_LOG_CAPACITY) {
        rtlib_double_entry *e = &sim.log[sim.log_length++];
        e->call = call;
        e->arg = arg;
        e->value = value;
        e->interrupt = sim.interrupts;
    }
    /* A timer interrupt that arrives while this call runs. */
    if (sim.preempt_countdown != 0u && call == sim.preempt_call) {
        sim.preempt_countdown--;
        if (sim.preempt_countdown == 0u && sim.srt_running && sim.isr != NULL) {
            deliver_interrupt();
        }
    }
}

static unsigned int converter_of(unsigned int channel)
{
    return channel <= 16u ? (channel - 1u) / 4u + 1u : channel - 12u;
}

void rtlib_double_reset(void)
{
    unsigned int c;
    memset(&sim, 0, sizeof sim);
    sim.dac_mode = -1;
    sim.overrun_stops = 1;
    for (c = 1u; c <= 4u; ++c) {
        sim.mux[c] = (c - 1u) * 4u + 1u;
    }
}

void rtlib_double_log_clear(void)
{
    sim.log_length = 0u;
    memset(sim.counts, 0, sizeof sim.counts);
}

size_t rtlib_double_log_length(void) { return sim.log_length; }

const rtlib_double_entry *rtlib_double_log_at(size_t i)
{
    return i < sim.log_length ? &sim.log[i] : NULL;
}

long rtlib_double_find(rtlib_double_call call, size_t from)
{
    size_t i;
    for (i = from; i < sim.log_length; ++i) {
        if (sim.log[i].call == call) {
            return (long)i;
        }
    }
    return -1;
}

long rtlib_double_find_last(rtlib_double_call call)
{
    size_t i = sim.log_length;
    while (i > 0u) {
        --i;
        if (sim.log[i].call == call) {
            return (long)i;
        }
    }
    return -1;
}

unsigned long rtlib_double_count(rtlib_double_call call)
{
    return (unsigned)call < RTLIB_CALL_KIND_COUNT ? sim.counts[call] : 0u;
}

const char *rtlib_double_call_name(rtlib_double_call call)
{
    return (unsigned)call < RTLIB_CALL_KIND_COUNT ? call_names[call] : "unknown";
}

void rtlib_double_set_adc(unsigned int channel, double unit)
{
    if (channel < 1u || channel > 20u) {
        return;
    }
    if (unit < -1.0) {
        unit = -1.0;
    }
    if (unit > ADC_UNIT_MAX) {
        unit = ADC_UNIT_MAX;
    }
    sim.adc_input[channel] = unit;
}

unsigned int rtlib_double_mux(unsigned int converter)
{
    return converter >= 1u && converter <= 4u ? sim.mux[converter] : 0u;
}

unsigned long rtlib_double_stale_reads(void) { return sim.stale_reads; }
unsigned long rtlib_double_wrong_mux_reads(void) { return sim.wrong_mux_reads; }
int rtlib_double_dac_mode(void) { return sim.dac_mode; }

double rtlib_double_dac_output(unsigned int channel)
{
    return channel >= 1u && channel <= 8u ? sim.dac_output[channel] : 0.0;
}

double rtlib_double_dac_register(unsigned int channel)
{
    return channel >= 1u && channel <= 8u ? sim.dac_register[channel] : 0.0;
}

unsigned long rtlib_double_dac_nan_writes(void) { return sim.dac_nan_writes; }

void rtlib_double_set_digital_input(unsigned int bit, int level)
{
    if (bit >= 32u) {
        return;
    }
    if (level) {
        sim.dio_inputs |= 1ul << bit;
    } else {
        sim.dio_inputs &= ~(1ul << bit);
    }
}

static unsigned long output_mask(void)
{
    unsigned long mask = 0u;
    unsigned int g;
    for (g = 0u; g < 4u; ++g) {
        if (sim.dio_groups & (1u << g)) {
            mask |= 0xFFul << (8u * g);
        }
    }
    return mask;
}

static unsigned long pins(void)
{
    unsigned long out = output_mask();
    return ((sim.dio_register & out) | (sim.dio_inputs & ~out)) & 0xFFFFFFFFul;
}

int rtlib_double_digital_pin(unsigned int bit)
{
    return bit < 32u ? (int)((pins() >> bit) & 1u) : 0;
}

unsigned int rtlib_double_dio_output_groups(void) { return sim.dio_groups; }
int rtlib_double_srt_running(void) { return sim.srt_running; }
double rtlib_double_srt_period(void) { return sim.period_s; }

unsigned long rtlib_double_fire(unsigned long n)
{
    unsigned long delivered = 0u;
    while (delivered < n && sim.srt_running && sim.isr != NULL) {
        deliver_interrupt();
        delivered++;
    }
    return delivered;
}

void rtlib_double_preempt_at(rtlib_double_call call, unsigned long nth)
{
    sim.preempt_call = call;
    sim.preempt_countdown = nth;
}

void rtlib_double_set_overrun_stops(int stops) { sim.overrun_stops = stops; }
unsigned long rtlib_double_overruns(void) { return sim.overruns; }

void rtlib_double_set_background_hook(void (*hook)(unsigned long pass))
{
    sim.background_hook = hook;
}

/* ---- brtenv.h: environment ---- */

void rtlib_double_init(void) { record(RTLIB_CALL_INIT, 0u, 0.0); }

void rtlib_double_srt_start(double period_s, void (*isr)(void))
{
    sim.isr = isr;
    sim.period_s = period_s;
    sim.isr_busy = 0;
    sim.srt_running = 1;
    record(RTLIB_CALL_SRT_START, 0u, period_s);
}

int rtlib_double_isr_begin(void)
{
    if (sim.isr_busy) {
        sim.overruns++;
        if (sim.overrun_stops) {
            sim.srt_running = 0;
        }
        record(RTLIB_CALL_ISR_OVERRUN, 0u, 0.0);
        return 1;
    }
    sim.isr_busy = 1;
    record(RTLIB_CALL_ISR_BEGIN, 0u, 0.0);
    return 0;
}

void rtlib_double_isr_end(void)
{
    record(RTLIB_CALL_ISR_END, 0u, 0.0);
    sim.isr_busy = 0;
}

void rtlib_double_background_service(void)
{
    sim.background_passes++;
    record(RTLIB_CALL_BACKGROUND, 0u, 0.0);
    if (sim.background_hook != NULL) {
        sim.background_hook(sim.background_passes);
    }
}

/* ---- brtenv.h: time stamps and the host service ---- */

#define STAMP_FRACTION_UNITS 4294967296.0 /* 2^32 */

void ts_timestamp_read(ts_timestamp_ptr_type ts)
{
    double t = sim.interrupts > 0u ? (double)(sim.interrupts - 1u) * sim.period_s : 0.0;
    double whole = (double)(unsigned long)t;
    if (ts != NULL) {
        ts->mat = (UInt32)whole;
        ts->fract = (UInt32)((t - whole) * STAMP_FRACTION_UNITS);
    }
    record(RTLIB_CALL_TIMESTAMP_READ, 0u, t);
}

void host_service(Int32 service_number, ts_timestamp_ptr_type ts)
{
    double t = -1.0; /* no stamp */
    if (ts != NULL) {
        t = (double)ts->mat + (double)ts->fract / STAMP_FRACTION_UNITS;
    }
    record(RTLIB_CALL_HOST_SERVICE, (unsigned long)service_number, t);
}

/* ---- brtenv.h: I/O ---- */

void ds1103_adc_start(UInt16 mask)
{
    unsigned int conv;
    for (conv = 1u; conv <= ADC_CONVERTERS; ++conv) {
        if (mask & (1u << (conv - 1u))) {
            unsigned int ch = conv <= 4u ? sim.mux[conv] : conv + 12u;
            sim.adc_result[conv] = sim.adc_input[ch];
            sim.adc_converted_channel[conv] = ch;
            sim.adc_fresh[conv] = 1;
        }
    }
    record(RTLIB_CALL_ADC_START, mask, 0.0);
}

void ds1103_adc_mux(UInt16 channel)
{
    if (channel >= 1u && channel <= 16u) {
        sim.mux[converter_of(channel)] = channel;
    }
    record(RTLIB_CALL_ADC_MUX, channel, 0.0);
}

static double read_converter(unsigned int conv)
{
    if (!sim.adc_fresh[conv]) {
        sim.stale_reads++;
    }
    sim.adc_fresh[conv] = 0;
    return sim.adc_result[conv];
}

Float64 ds1103_adc_read_ch(UInt16 channel)
{
    double v = 0.0;
    if (channel >= 1u && channel <= 20u) {
        unsigned int conv = converter_of(channel);
        if (sim.adc_converted_channel[conv] != channel) {
            sim.wrong_mux_reads++;
        }
        v = read_converter(conv);
    }
    record(RTLIB_CALL_ADC_READ_CH, channel, v);
    return v;
}

Float64 ds1103_adc_read_conv(UInt16 converter)
{
    double v = 0.0;
    if (converter >= 1u && converter <= ADC_CONVERTERS) {
        v = read_converter(converter);
    }
    record(RTLIB_CALL_ADC_READ_CONV, converter, v);
    return v;
}

void ds1103_dac_init(UInt16 dac_mode)
{
    unsigned int ch;
    sim.dac_mode = dac_mode;
    for (ch = 1u; ch <= 8u; ++ch) {
        sim.dac_register[ch] = 0.0;
        sim.dac_output[ch] = 0.0;
    }
    record(RTLIB_CALL_DAC_INIT, dac_mode, 0.0);
}

void ds1103_dac_write(UInt16 channel, Float64 value)
{
    double v = value;
    if (v != v) {
        sim.dac_nan_writes++;
    }
    if (v < DS1103_DAC_MIN) {
        v = DS1103_DAC_MIN;
    }
    if (v > DS1103_DAC_MAX) {
        v = DS1103_DAC_MAX;
    }
    if (channel >= 1u && channel <= 8u && sim.dac_mode >= 0) {
        sim.dac_register[channel] = v;
        if (sim.dac_mode == DS1103_DACMODE_TRANSPARENT) {
            sim.dac_output[channel] = v;
        }
    }
    record(RTLIB_CALL_DAC_WRITE, channel, value);
}

void ds1103_dac_strobe(void)
{
    if (sim.dac_mode == DS1103_DACMODE_LATCHED) {
        memcpy(sim.dac_output, sim.dac_register, sizeof sim.dac_output);
    }
    record(RTLIB_CALL_DAC_STROBE, 0u, 0.0);
}

void ds1103_bit_io_init(UInt16 mask)
{
    sim.dio_groups = mask & 0xFu;
    sim.dio_register = 0u;
    record(RTLIB_CALL_BIT_IO_INIT, mask, 0.0);
}

void ds1103_bit_io_write(UInt32 value)
{
    sim.dio_register = value;
    record(RTLIB_CALL_BIT_IO_WRITE, value, 0.0);
}

void ds1103_bit_io_set(UInt32 mask)
{
    sim.dio_register |= mask;
    record(RTLIB_CALL_BIT_IO_SET, mask, 0.0);
}

void ds1103_bit_io_clear(UInt32 mask)
{
    sim.dio_register &= ~(unsigned long)mask;
    record(RTLIB_CALL_BIT_IO_CLEAR, mask, 0.0);
}

UInt32 ds1103_bit_io_read(void)
{
    UInt32 v = (UInt32)pins();
    record(RTLIB_CALL_BIT_IO_READ, v, 0.0);
    return v;
}
