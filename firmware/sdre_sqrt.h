/* Square root of the core (internal): sdre_sqrt(x).
 *
 * With SDRE_PORTABLE_SQRT defined (the PowerPC 750 build: the 750 has no fsqrt, and glibc's
 * software sqrt with its wrapper costs about 120 instructions a call) it is
 * sdre_sqrt_portable() (firmware/sdre_sqrt.c, one copy in the core), portable C99: a
 * bit-pattern estimate of 1/sqrt(x), four Newton steps on the reciprocal square root (no
 * division), s = x y, and one last correction s + (y/2)(x - s^2) whose residual
 * x - s^2 is one fma() (the 750 has fused multiply-add: fmadd, one instruction). The error before
 * the final rounding is below 1e-31 relative, so the result is the correctly rounded square root
 * except when sqrt(x) lies within that distance of a rounding midpoint, and within 1 ulp always
 * (tools/wcet_support/sqrt_check.c compares it with the C library's correctly rounded sqrt).
 * Without the switch it is <math.h> sqrt: on targets with a hardware square root (or without a
 * hardware fma, where fma() would be a library call) that is the faster one.
 * No loop: one integer compare selects the common range, a few more the rest.
 */
#ifndef SDRE_SQRT_H
#define SDRE_SQRT_H

#include <math.h>

#ifdef __cplusplus
extern "C" {
#endif

/** @return the square root computed as described above (firmware/sdre_sqrt.c): +-0 for +-0,
 *          +Inf for +Inf, NaN for NaN and for x < 0. */
double sdre_sqrt_portable(double x);

#ifdef __cplusplus
}
#endif

#if defined(SDRE_PORTABLE_SQRT)
/** @return sdre_sqrt_portable(x). */
static inline double sdre_sqrt(double x)
{
    return sdre_sqrt_portable(x);
}
#else
/** @return sqrt(x) of <math.h>. */
static inline double sdre_sqrt(double x)
{
    return sqrt(x);
}
#endif

#endif /* SDRE_SQRT_H */
