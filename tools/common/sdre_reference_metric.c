/**
 * @file sdre_reference_metric.c
 * @brief The reference error metric e and its statistics (sdre_reference.h). <math.h> only, so
 *        that bare-metal images can link it.
 */
#include "sdre_reference.h"

#include <math.h>

const double sdre_reference_scale[SDRE_REFERENCE_N] = {2.2, 0.2, 6e6, 5000.0, 10.0};

double sdre_reference_error(const double K[SDRE_REFERENCE_N], const double K_ref[SDRE_REFERENCE_N])
{
    double largest = 0.0;
    double total = 0.0;
    size_t i;
    for (i = 0u; i < SDRE_REFERENCE_N; ++i) {
        const double d = fabs(K[i] - K_ref[i]) * sdre_reference_scale[i];
        if (isnan(d) || isnan(K_ref[i])) {
            return (double)NAN;
        }
        if (d > largest) {
            largest = d;
        }
        total += fabs(K_ref[i]) * sdre_reference_scale[i];
    }
    if (!(total > 0.0) || isinf(total)) {
        return (double)NAN;
    }
    return largest / total;
}

double sdre_reference_normwise_error(size_t n, const double *K, const double *K_ref)
{
    double num = 0.0;
    double den = 0.0;
    size_t i;
    if (n == 0u) {
        return (double)NAN;
    }
    for (i = 0u; i < n; ++i) {
        const double d = K[i] - K_ref[i];
        if (isnan(d) || isnan(K_ref[i])) {
            return (double)NAN;
        }
        num += d * d;
        den += K_ref[i] * K_ref[i];
    }
    if (!(den > 0.0) || isinf(den)) {
        return (double)NAN;
    }
    return sqrt(num / den);
}

/* a sorts before b: numbers ascending, NaN after every number. */
static bool sorts_before(double a, double b)
{
    if (isnan(a)) {
        return false;
    }
    return isnan(b) || a < b;
}

void sdre_reference_stats_of(const double *errors, size_t count, double *scratch,
                             sdre_reference_stats *stats)
{
    size_t i;
    stats->count = count;
    stats->nan_count = 0u;
    stats->median = (double)NAN;
    stats->max = (double)NAN;
    stats->max_index = 0u;
    if (count == 0u) {
        return;
    }
    for (i = 0u; i < count; ++i) {
        const double e = errors[i];
        size_t j = i;
        if (isnan(e)) {
            if (stats->nan_count == 0u) {
                stats->max_index = i;
            }
            ++stats->nan_count;
        } else if (stats->nan_count == 0u && sorts_before(errors[stats->max_index], e)) {
            stats->max_index = i;
        }
        /* Insertion into the sorted prefix scratch[0..i-1]. */
        while (j > 0u && sorts_before(e, scratch[j - 1u])) {
            scratch[j] = scratch[j - 1u];
            --j;
        }
        scratch[j] = e;
    }
    stats->median = scratch[count / 2u];
    stats->max = scratch[count - 1u];
}
