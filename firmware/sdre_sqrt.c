/* The portable square root of the core (see sdre_sqrt.h): used for sdre_sqrt() when
 * SDRE_PORTABLE_SQRT is defined; always compiled, so that tools/wcet_support/sqrt_check.c can
 * compare it with the C library on any host. */
#include "sdre_sqrt.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

/* Below 2^-900 or above 2^900 the operand is scaled by 2^+-600 first, so that y^2 and the
 * residual stay clear of underflow and overflow. */
#define SDRE_SQRT_UP 4.149515568880993e+180     /* 2^600 (exact as a double) */
#define SDRE_SQRT_DOWN 2.409919865102884e-181   /* 2^-600 */
#define SDRE_SQRT_UP_HALF 2.037035976334486e+90 /* 2^300 */
#define SDRE_SQRT_DOWN_HALF 4.909093465297727e-91 /* 2^-300 */
/* High word of the bit pattern: x in [2^-900, 2^901) with the sign clear is
 * hi - SDRE_SQRT_HI_LOW < SDRE_SQRT_HI_SPAN (unsigned; negatives wrap above the span). */
#define SDRE_SQRT_HI_LOW 0x07B00000u  /* biased exponent 1023 - 900, at bit 20 */
#define SDRE_SQRT_HI_SPAN 0x70900000u /* 1801 exponents */

double sdre_sqrt_portable(double x)
{
    double half_x, y, s, scale = 1.0;
    uint64_t bits;
    (void)memcpy(&bits, &x, sizeof bits);
    if (!((uint32_t)(bits >> 32) - SDRE_SQRT_HI_LOW < SDRE_SQRT_HI_SPAN)) {
        if (!(x > 0.0)) {
            return x == 0.0 ? x : (double)NAN; /* +-0 stay; negatives and NaN give NaN */
        }
        if (x > DBL_MAX) {
            return x; /* +Inf */
        }
        if (x < 1.0) {
            x *= SDRE_SQRT_UP;
            scale = SDRE_SQRT_DOWN_HALF;
        } else {
            x *= SDRE_SQRT_DOWN;
            scale = SDRE_SQRT_UP_HALF;
        }
        (void)memcpy(&bits, &x, sizeof bits);
    }
    /* 1/sqrt(x) to about 3.5 % from the bit pattern: halving the biased exponent halves log2 x. */
    half_x = 0.5 * x;
    bits = UINT64_C(0x5FE6EB50C7B537A9) - (bits >> 1);
    (void)memcpy(&y, &bits, sizeof y);
    /* Newton on 1/sqrt, y += y (1/2 - x y^2 / 2): the relative error squares,
     * 3.5e-2 -> 1.8e-3 -> 5e-6 -> 4e-11 -> rounding level. */
    y = fma(y, fma(-(half_x * y), y, 0.5), y);
    y = fma(y, fma(-(half_x * y), y, 0.5), y);
    y = fma(y, fma(-(half_x * y), y, 0.5), y);
    y = fma(y, fma(-(half_x * y), y, 0.5), y);
    s = x * y;
    /* Newton on sqrt from s: the residual x - s^2 rounded once (fma), error squared again. */
    return scale * fma(0.5 * y, fma(-s, s, x), s);
}
