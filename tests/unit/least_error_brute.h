/* The least max |y - table| of any motion whose speed stays within a rise and a fall limit,
 * against a table's linear interpolation, by brute force over every pair of samples: half the
 * largest (y_i - y_j) - rise (t_i - t_j) or (y_j - y_i) - fall (t_i - t_j), j < i. The
 * independent reference of the speed shaping's least error (sdre_trajectory_speed_shaping::
 * least_error_m, a running minimum), for the unit test and for tests/sim/record_capacity.c. */
#ifndef SDRE_LEAST_ERROR_BRUTE_H
#define SDRE_LEAST_ERROR_BRUTE_H

#include <math.h>
#include <stddef.h>

static inline double least_error_brute(const double *t_s, const double *y_m, size_t n,
                                       double rise_m_s, double fall_m_s)
{
    double largest = 0.0;
    size_t i, j;
    for (i = 1u; i < n; ++i) {
        for (j = 0u; j < i; ++j) {
            const double span_s = t_s[i] - t_s[j];
            largest = fmax(largest, (y_m[i] - y_m[j]) - rise_m_s * span_s);
            largest = fmax(largest, (y_m[j] - y_m[i]) - fall_m_s * span_s);
        }
    }
    return 0.5 * largest;
}

#endif
