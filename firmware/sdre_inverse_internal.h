/* The model inverse for callers that validated the model and the configuration themselves
 * (internal to the core: the controller checks both at init and calls it once a tick). */
#ifndef SDRE_INVERSE_INTERNAL_H
#define SDRE_INVERSE_INTERNAL_H

#include "sdre_inverse.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * @brief sdre_inverse_compute_loaded() without the checks of @p p (sdre_model_params_check())
 *        and @p cfg (sdre_inverse_config_check()), which the caller guarantees, with the
 *        constants of @p plan (sdre_inverse_plan_init() of @p cfg and a model that has @p p's
 *        friction, piston, oil, supply and valve dynamics: the adaptation changes only the flow
 *        gains, the dead-band edges and the valve gain); @p cfg and @p plan must not be NULL.
 * @return as sdre_inverse_compute_loaded() (a NULL @p out or @p ref, or a non-finite reference
 *         or specimen force, is still SDRE_INVERSE_INVALID_INPUT).
 */
sdre_inverse_status sdre_inverse_compute_trusted(const sdre_model_params *p,
                                                 const sdre_inverse_config *cfg,
                                                 const sdre_inverse_plan *plan,
                                                 const sdre_flat_reference *ref,
                                                 const double specimen_force[4],
                                                 sdre_inverse_output *out);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_INVERSE_INTERNAL_H */
