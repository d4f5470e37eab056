/* The core's portable square root (sdre_sqrt_portable(), firmware/sdre_sqrt.c) against the
 * C library's sqrt, which IEEE 754 requires to be correctly rounded: special values, powers of
 * two and their neighbours, exact squares and their neighbours (the inputs closest to rounding
 * midpoints), subnormals, and random bit patterns over the whole positive range.
 * Build: cc -std=c99 -O2 -Ifirmware tools/wcet_support/sqrt_check.c firmware/sdre_sqrt.c -lm
 * Usage: sqrt_check [RANDOM_COUNT]   (default 4000000). Prints the counts; exits 1 on any result
 * that differs from sqrt() by more than 1 ulp, and reports results off by exactly 1 ulp (not
 * correctly rounded) separately; exits 1 on those too unless --allow-1ulp is given. */
#include "sdre_sqrt.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct tally {
    unsigned long checked;
    unsigned long off_by_one_ulp;
    unsigned long wrong;
} tally;

static uint64_t bits_of(double x)
{
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    return b;
}

static double from_bits(uint64_t b)
{
    double x;
    memcpy(&x, &b, sizeof x);
    return x;
}

static void check(tally *t, double x)
{
    const double want = sqrt(x);
    const double got = sdre_sqrt_portable(x);
    t->checked++;
    if (isnan(want) && isnan(got)) {
        return;
    }
    if (bits_of(want) == bits_of(got)) {
        return;
    }
    if (isfinite(want) && isfinite(got) && want > 0.0 &&
        (nextafter(want, INFINITY) == got || nextafter(want, 0.0) == got)) {
        if (t->off_by_one_ulp < 10u) {
            printf("1 ulp: sqrt(%.17g) = %.17g, got %.17g\n", x, want, got);
        }
        t->off_by_one_ulp++;
        return;
    }
    if (t->wrong < 10u) {
        printf("WRONG: sqrt(%.17g) = %.17g, got %.17g\n", x, want, got);
    }
    t->wrong++;
}

/* splitmix64: a reproducible stream of bit patterns */
static uint64_t next_random(uint64_t *state)
{
    uint64_t z = (*state += UINT64_C(0x9E3779B97F4A7C15));
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

int main(int argc, char **argv)
{
    unsigned long random_count = 4000000ul;
    int allow_one_ulp = 0;
    tally t = {0, 0, 0};
    uint64_t state = UINT64_C(20261216);
    unsigned long i;
    int a, e;

    for (a = 1; a < argc; ++a) {
        if (strcmp(argv[a], "--allow-1ulp") == 0) {
            allow_one_ulp = 1;
        } else {
            random_count = strtoul(argv[a], NULL, 10);
        }
    }
    check(&t, 0.0);
    check(&t, -0.0);
    check(&t, -1.0);
    check(&t, INFINITY);
    check(&t, -INFINITY);
    check(&t, (double)NAN);
    check(&t, DBL_MAX);
    check(&t, DBL_MIN);
    check(&t, nextafter(0.0, 1.0)); /* the smallest subnormal */
    check(&t, nextafter(DBL_MIN, 0.0));
    for (e = -1074; e <= 1023; ++e) {
        const double p = ldexp(1.0, e);
        check(&t, p);
        check(&t, nextafter(p, 0.0));
        check(&t, nextafter(p, INFINITY));
    }
    /* Squares of random doubles and their neighbours: sqrt lands next to a representable value
     * or a midpoint, where a last-bit error would show. */
    for (i = 0; i < random_count / 4u; ++i) {
        const double m = 1.0 + (double)(next_random(&state) >> 11) * 0x1p-53;
        const int scale = (int)(next_random(&state) % 1200u) - 600;
        const double r = ldexp(m, scale / 2);
        const double sq = r * r;
        if (isfinite(sq) && sq > 0.0) {
            check(&t, sq);
            check(&t, nextafter(sq, 0.0));
            check(&t, nextafter(sq, INFINITY));
        }
        /* (r + ulp/2)^2: the square of a midpoint, rounded, and its neighbours */
        {
            const double mid = (r + 0.5 * (nextafter(r, INFINITY) - r));
            const double msq = mid * mid;
            if (isfinite(msq) && msq > 0.0) {
                check(&t, msq);
                check(&t, nextafter(msq, 0.0));
                check(&t, nextafter(msq, INFINITY));
            }
        }
    }
    /* Random positive bit patterns: every exponent, subnormals included. */
    for (i = 0; i < random_count; ++i) {
        const double x = from_bits(next_random(&state) & UINT64_C(0x7FFFFFFFFFFFFFFF));
        check(&t, x);
    }
    printf("sqrt_check: %lu inputs, %lu off by 1 ulp, %lu wrong\n", t.checked, t.off_by_one_ulp,
           t.wrong);
    if (t.wrong > 0u || (t.off_by_one_ulp > 0u && !allow_one_ulp)) {
        return 1;
    }
    return 0;
}
