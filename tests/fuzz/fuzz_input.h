/* Reading a libFuzzer input as a stream of decisions and numbers, shared by the fuzz targets.
 * An exhausted input reads as zero bytes, so every input is a complete, deterministic case. */
#ifndef SDRE_FUZZ_INPUT_H
#define SDRE_FUZZ_INPUT_H

#include <float.h>
#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct fuzz_input {
    const uint8_t *data;
    size_t size;
    size_t pos;
} fuzz_input;

/* An invariant of the code under test: a violation aborts, so libFuzzer keeps the input. */
#define FUZZ_CHECK(cond)                                                                      \
    do {                                                                                      \
        if (!(cond)) {                                                                        \
            fprintf(stderr, "%s:%d: invariant violated: %s\n", __FILE__, __LINE__, #cond);    \
            abort();                                                                          \
        }                                                                                     \
    } while (0)

static inline bool fuzz_left(const fuzz_input *in)
{
    return in->pos < in->size;
}

static inline uint8_t fuzz_u8(fuzz_input *in)
{
    return in->pos < in->size ? in->data[in->pos++] : 0u;
}

static inline uint16_t fuzz_u16(fuzz_input *in)
{
    uint16_t hi = fuzz_u8(in);
    return (uint16_t)((hi << 8) | fuzz_u8(in));
}

static inline uint32_t fuzz_u32(fuzz_input *in)
{
    uint32_t hi = fuzz_u16(in);
    return (hi << 16) | fuzz_u16(in);
}

/* Eight raw bytes: every bit pattern, NaN payloads and denormals included. */
static inline double fuzz_raw_double(fuzz_input *in)
{
    uint8_t b[sizeof(double)];
    double v;
    size_t i;
    for (i = 0; i < sizeof b; ++i) {
        b[i] = fuzz_u8(in);
    }
    memcpy(&v, b, sizeof v);
    return v;
}

/* Values at the edges of double arithmetic. */
static inline double fuzz_special_double(uint8_t k)
{
    static const double table[] = {0.0,          -0.0,          1.0,         -1.0,
                                   (double)NAN,  -(double)NAN,  (double)INFINITY,
                                   -(double)INFINITY, DBL_MIN,  -DBL_MIN,    DBL_MAX,
                                   -DBL_MAX,     4.9406564584124654e-324, -4.9406564584124654e-324,
                                   DBL_EPSILON,  1e-300,        1e300,       -1e300,
                                   0.5,          2.0,           1e-12,       1e12};
    return table[k % (sizeof table / sizeof table[0])];
}

/* A number around @p nominal: mostly on the nominal's scale (factor 2^(-8..8), either sign,
 * or a small relative perturbation), sometimes a special value or raw bytes. */
static inline double fuzz_double_near(fuzz_input *in, double nominal)
{
    const uint8_t how = fuzz_u8(in);
    switch (how & 7u) {
    case 0:
        return fuzz_raw_double(in);
    case 1:
        return fuzz_special_double(fuzz_u8(in));
    case 2:
    case 3: { /* relative perturbation up to +/-2^-6, down to the last bits */
        const int16_t k = (int16_t)fuzz_u16(in);
        return nominal * (1.0 + ldexp((double)k, -21 - (int)(how >> 4)));
    }
    case 4:
        return nominal;
    default: { /* anywhere within 2^-8..2^8 of the nominal's magnitude, either sign */
        const int16_t k = (int16_t)fuzz_u16(in);
        const double v = fabs(nominal) * exp2((double)k / 4096.0);
        return (how & 8u) ? -v : v;
    }
    }
}

/* A number inside [lo, hi] (uniform in 16 bits), or now and then outside it, special or raw. */
static inline double fuzz_double_in(fuzz_input *in, double lo, double hi)
{
    const uint8_t how = fuzz_u8(in);
    if (how < 8u) {
        return fuzz_raw_double(in);
    }
    if (how < 24u) {
        return fuzz_special_double(fuzz_u8(in));
    }
    if (how < 40u) { /* beyond the interval by up to its width */
        const double w = hi - lo;
        return (how & 1u) ? hi + w * (double)fuzz_u16(in) / 65535.0
                          : lo - w * (double)fuzz_u16(in) / 65535.0;
    }
    return lo + (hi - lo) * (double)fuzz_u16(in) / 65535.0;
}

#endif /* SDRE_FUZZ_INPUT_H */
