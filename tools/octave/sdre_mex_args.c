/* Argument checks shared by the MEX gateways. */
#include "sdre_mex_args.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

void sdre_mex_error(const char *id, const char *format, ...)
{
    char text[4608]; /* a path of sdre_sil's and its reason */
    va_list args;
    va_start(args, format);
    vsnprintf(text, sizeof(text), format, args);
    va_end(args);
    mexErrMsgIdAndTxt(id, "%s", text);
}

void sdre_mex_check_counts(int nlhs, int max_out, int nrhs, int min_in, int max_in,
                           const char *usage)
{
    if (nrhs < min_in || nrhs > max_in) {
        sdre_mex_error("sdre:nargin", "%d input arguments, expected %d to %d: %s", nrhs, min_in,
                       max_in, usage);
    }
    if (nlhs > max_out) {
        sdre_mex_error("sdre:nargout", "%d output arguments, at most %d: %s", nlhs, max_out,
                       usage);
    }
}

bool sdre_mex_is_real_double(const mxArray *a)
{
    return mxIsDouble(a) && !mxIsComplex(a) && !mxIsSparse(a);
}

bool sdre_mex_is_empty(const mxArray *a)
{
    return mxGetNumberOfElements(a) == 0u;
}

double sdre_mex_number(const mxArray *a, const char *what)
{
    double v;
    if (!mxIsNumeric(a) || mxIsComplex(a) || mxIsSparse(a) || mxGetNumberOfElements(a) != 1u) {
        sdre_mex_error("sdre:invalidInput", "%s must be a real numeric scalar", what);
    }
    v = mxGetScalar(a);
    if (!isfinite(v)) {
        sdre_mex_error("sdre:invalidInput", "%s must be finite, not %g", what, v);
    }
    return v;
}

void sdre_mex_text(const mxArray *a, char *text, size_t text_len, const char *what)
{
    const size_t n = mxGetNumberOfElements(a);
    if (!mxIsChar(a) || (n > 0u && mxGetM(a) != 1u)) {
        sdre_mex_error("sdre:invalidInput", "%s must be a character row vector", what);
    }
    if (n + 1u > text_len || mxGetString(a, text, (mwSize)text_len) != 0) {
        sdre_mex_error("sdre:invalidInput", "%s is longer than %u characters", what,
                       (unsigned)(text_len - 1u));
    }
}
