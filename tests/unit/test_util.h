/* Small assertion helpers shared by the core's cmocka tests. */
#ifndef SDRE_TEST_UTIL_H
#define SDRE_TEST_UTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

/* |got - want| <= tol * max(|want|, floor): relative with an absolute floor. */
#define ASSERT_CLOSE(got, want, tol, floor_)                                                      \
    do {                                                                                       \
        const double g_ = (got), w_ = (want);                                                  \
        const double s_ = fabs(w_) > (floor_) ? fabs(w_) : (floor_);                           \
        if (!(fabs(g_ - w_) <= (tol) * s_)) {                                                  \
            fail_msg("%s = %.17g, expected %.17g (tol %.3g, rel err %.3g)", #got, g_, w_,       \
                     (double)(tol), fabs(g_ - w_) / s_);                                       \
        }                                                                                      \
    } while (0)

/* The reference metric e (sdre_reference_error), shared with the golden and target tests. */
#include "sdre_reference.h"

#endif
