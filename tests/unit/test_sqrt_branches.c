/* The portable square root (sdre_sqrt.h), which the PowerPC 750 build uses for sdre_sqrt():
 * compiled on every host, so that its ranges are checked here against the C library's correctly
 * rounded sqrt(): the common range, the scaled ranges below 2^-900 (subnormals included) and
 * above 2^900, and the special operands of the header's contract (+-0, +Inf, NaN, x < 0). */
#include "test_util.h"
#include "sdre_sqrt.h"

#include <float.h>

/* Within 1 ulp of the correctly rounded root (the header's bound). */
static void assert_within_ulp(double x)
{
    const double want = sqrt(x);
    const double got = sdre_sqrt_portable(x);
    const double ulp = nextafter(want, (double)INFINITY) - want;
    if (!(fabs(got - want) <= ulp)) {
        fail_msg("sdre_sqrt_portable(%.17g) = %.17g, sqrt = %.17g (ulp %.3g)", x, got, want, ulp);
    }
}

static void test_common_range(void **state)
{
    double x;
    int k;
    (void)state;
    /* exact squares come out exact: no rounding midpoint is near an exact root */
    assert_true(sdre_sqrt_portable(1.0) == 1.0);
    assert_true(sdre_sqrt_portable(4.0) == 2.0);
    assert_true(sdre_sqrt_portable(0.25) == 0.5);
    assert_true(sdre_sqrt_portable(6e6 * 6e6) == 6e6);
    /* a sweep from 1e-200 to 1e210, 1.37 apart */
    for (x = 1e-200, k = 0; k < 3000; ++k, x *= 1.37) {
        assert_within_ulp(x);
    }
    /* the ends of the unscaled range, 2^-900 and just below 2^901 */
    assert_within_ulp(ldexp(1.0, -900));
    assert_within_ulp(nextafter(ldexp(1.0, 901), 0.0));
}

static void test_scaled_ranges(void **state)
{
    (void)state;
    /* below 2^-900: scaled up by 2^600 first; subnormals included */
    assert_within_ulp(nextafter(ldexp(1.0, -900), 0.0));
    assert_within_ulp(1e-300);
    assert_within_ulp(DBL_MIN);
    assert_within_ulp(1e-310);
    assert_within_ulp(4.9406564584124654e-324); /* the smallest subnormal */
    assert_true(sdre_sqrt_portable(ldexp(1.0, -1000)) == ldexp(1.0, -500));
    /* from 2^901 up: scaled down by 2^600 first */
    assert_within_ulp(ldexp(1.0, 901));
    assert_within_ulp(1e300);
    assert_within_ulp(DBL_MAX);
    assert_true(sdre_sqrt_portable(ldexp(1.0, 1000)) == ldexp(1.0, 500));
}

static void test_special_operands(void **state)
{
    double r;
    (void)state;
    r = sdre_sqrt_portable(0.0);
    assert_true(r == 0.0 && !signbit(r));
    r = sdre_sqrt_portable(-0.0);
    assert_true(r == 0.0 && signbit(r));
    assert_true(sdre_sqrt_portable((double)INFINITY) == (double)INFINITY);
    assert_true(isnan(sdre_sqrt_portable((double)NAN)));
    assert_true(isnan(sdre_sqrt_portable(-1.0)));
    assert_true(isnan(sdre_sqrt_portable(-1e-310)));
    assert_true(isnan(sdre_sqrt_portable(-DBL_MAX)));
    assert_true(isnan(sdre_sqrt_portable(-(double)INFINITY)));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_common_range),
        cmocka_unit_test(test_scaled_ranges),
        cmocka_unit_test(test_special_operands),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
