/* Small input checks shared by the core's modules (internal to the core). */
#ifndef SDRE_CHECKS_INTERNAL_H
#define SDRE_CHECKS_INTERNAL_H

#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

/** @return true when @p v is finite and > 0 (false for NaN, Inf, 0 and negatives). */
bool sdre_finite_positive(double v);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_CHECKS_INTERNAL_H */
