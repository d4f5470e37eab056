/**
 * @file sdre_mex_args.h
 * @brief Argument checks shared by the MEX gateways sdre_gain and sdre_sil. Only the portable
 *        MEX C API (mex.h, no mxGetPr and no mxGetDoubles), so that Octave's mkoctfile --mex and
 *        MATLAB's mex build the same sources.
 *
 * Every function that checks raises a MATLAB error (mexErrMsgIdAndTxt, it does not return) when
 * the argument is not what it asks for; the gateways call them before they own any memory that
 * is not mxMalloc'd.
 */
#ifndef SDRE_MEX_ARGS_H
#define SDRE_MEX_ARGS_H

#include <stdbool.h>
#include <stddef.h>
#include "mex.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief mexErrMsgIdAndTxt with a printf format (the text is never taken as a format). */
void sdre_mex_error(const char *id, const char *format, ...);

/** @brief sdre:nargin unless min_in <= nrhs <= max_in, sdre:nargout unless nlhs <= max_out;
 *         @p usage is the calling syntax for the message. */
void sdre_mex_check_counts(int nlhs, int max_out, int nrhs, int min_in, int max_in,
                           const char *usage);

/** @brief true for a real, full (not sparse) double array. */
bool sdre_mex_is_real_double(const mxArray *a);

/** @brief true for an empty array of any class ([], {}, '', struct([])). */
bool sdre_mex_is_empty(const mxArray *a);

/** @brief The value of a real, full, finite numeric scalar (any numeric class) named @p what;
 *         sdre:invalidInput otherwise. */
double sdre_mex_number(const mxArray *a, const char *what);

/** @brief A char row vector (or '') named @p what into @p text (NUL-terminated, at most
 *         @p text_len bytes); sdre:invalidInput for other arrays and longer texts. */
void sdre_mex_text(const mxArray *a, char *text, size_t text_len, const char *what);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_MEX_ARGS_H */
