/* Complex arithmetic on pairs of doubles (internal). <complex.h> is avoided on purpose: not every
 * target compiler has it, and C99's complex division is slow. */
#ifndef SDRE_COMPLEX_OPS_H
#define SDRE_COMPLEX_OPS_H

#include <math.h>
#include "sdre_linalg.h"
#include "sdre_sqrt.h"

static inline sdre_complex cx(double re, double im)
{
    sdre_complex z;
    z.re = re;
    z.im = im;
    return z;
}
static inline sdre_complex cx_add(sdre_complex a, sdre_complex b) { return cx(a.re + b.re, a.im + b.im); }
static inline sdre_complex cx_sub(sdre_complex a, sdre_complex b) { return cx(a.re - b.re, a.im - b.im); }
static inline sdre_complex cx_mul(sdre_complex a, sdre_complex b)
{
    return cx(a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re);
}
static inline sdre_complex cx_scale(sdre_complex a, double s) { return cx(a.re * s, a.im * s); }
static inline double cx_abs(sdre_complex a) { return hypot(a.re, a.im); }

/* Smith's algorithm: no overflow for large operands. A zero divisor gives a non-finite result,
 * which callers check. */
static inline sdre_complex cx_div(sdre_complex a, sdre_complex b)
{
    double r, d;
    if (fabs(b.re) >= fabs(b.im)) {
        r = b.im / b.re;
        d = b.re + b.im * r;
        return cx((a.re + a.im * r) / d, (a.im - a.re * r) / d);
    }
    r = b.re / b.im;
    d = b.re * r + b.im;
    return cx((a.re * r + a.im) / d, (a.im * r - a.re) / d);
}

/* Principal square root (Re >= 0), without cancellation in either component. */
static inline sdre_complex cx_sqrt(sdre_complex a)
{
    double m, t;
    /* Its one caller takes roots of quintics with c[0] != 0 (sdre_poly_roots rejects c[0] == 0),
     * so 0 is never passed; the guard keeps a.im / (2 t) defined for any caller. */
    if (a.re == 0.0 && a.im == 0.0) { /* GCOVR_EXCL_BR_LINE */
        return cx(0.0, 0.0);         /* GCOVR_EXCL_LINE */
    }
    m = hypot(a.re, a.im);
    if (a.re >= 0.0) {
        t = sdre_sqrt(0.5 * (m + a.re));
        return cx(t, a.im / (2.0 * t));
    }
    t = sdre_sqrt(0.5 * (m - a.re));
    return cx(fabs(a.im) / (2.0 * t), a.im >= 0.0 ? t : -t);
}

#endif /* SDRE_COMPLEX_OPS_H */
