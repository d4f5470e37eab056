/*
 * sdre_gain: the core's SDRE gain from MATLAB or Octave (docs/octave.md).
 *
 *   K = sdre_gain(x, q, r)
 *   [K, status] = sdre_gain(x, q, r, params, method)
 *
 * x: 5 x N double (columns ydot (m/s), y (m), P_L (Pa), vedot (V/s), ve (V)), or one state as a
 * 1 x 5 row; K has the size of x, column j the gain of column j (u = -K(:,j)' (x - x_d)).
 * q >= 0, r > 0: Q = diag(0, q, 0, 0, 0), R = r. params: struct of model parameters (names of
 * sdre_model_param_name(): m sigma Fc mu N Ap V0 beta kqp kqn vep ven ve0 ke wn zeta Ps dve),
 * the rest the identified rig's; [] for all defaults. method: 'structured' (default) or
 * 'generic'. status: 1 x N cellstr of sdre_status_name(); a column without 'ok' has NaN in K.
 * Without the status output, such columns raise the warning sdre:notOk.
 *
 * One workspace is warm-started along the columns, as the controller does from tick to tick:
 * column j starts from the roots of column j - 1 (the first from a cold start), so a batch of
 * states along a trajectory costs about half the sweeps. The result is bit for bit that of
 * `sdre-gain --warm-start` on the same rows; a single column is a cold start.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "mex.h"
#include "sdre.h"
#include "sdre_mex_args.h"

#define USAGE "[K, status] = sdre_gain(x, q, r[, params[, method]])"

/* The model parameters: the rig's, overridden by the fields of @p a (a scalar struct, [] or
 * NULL). */
static void read_params(const mxArray *a, sdre_model_params *p)
{
    int i, nfields;
    sdre_model_params_default(p);
    if (a == NULL || (sdre_mex_is_empty(a) && !mxIsStruct(a))) {
        return; /* absent or [] */
    }
    if (!mxIsStruct(a) || mxGetNumberOfElements(a) != 1u) {
        sdre_mex_error("sdre:invalidInput", "params must be a scalar struct or []");
    }
    nfields = mxGetNumberOfFields(a);
    for (i = 0; i < nfields; ++i) {
        const char *name = mxGetFieldNameByNumber(a, i);
        const mxArray *value = mxGetFieldByNumber(a, 0, i);
        double *field = sdre_model_param_field(p, sdre_model_param_find(name));
        char what[96];
        if (field == NULL) {
            sdre_mex_error("sdre:unknownParameter",
                           "params.%s is no model parameter (m sigma Fc mu N Ap V0 beta kqp kqn "
                           "vep ven ve0 ke wn zeta Ps dve)",
                           name);
        }
        if (value == NULL) {
            sdre_mex_error("sdre:invalidInput", "params.%s is not set", name);
        }
        snprintf(what, sizeof(what), "params.%s", name);
        *field = sdre_mex_number(value, what);
    }
    if (sdre_model_params_check(p) != SDRE_OK) {
        sdre_mex_error("sdre:invalidInput",
                       "params: the parameter set is not physically meaningful "
                       "(sdre_model_params_check)");
    }
}

static sdre_gain_method read_method(const mxArray *a)
{
    char text[16];
    sdre_mex_text(a, text, sizeof(text), "method");
    if (strcmp(text, "structured") == 0) {
        return SDRE_METHOD_STRUCTURED;
    }
    if (strcmp(text, "generic") != 0) {
        sdre_mex_error("sdre:invalidInput", "method must be 'structured' or 'generic', not '%s'",
                       text);
    }
    return SDRE_METHOD_GENERIC;
}

void mexFunction(int nlhs, mxArray *plhs[], int nrhs, const mxArray *prhs[])
{
    sdre_model_params params;
    sdre_gain_method method = SDRE_METHOD_STRUCTURED;
    sdre_gain_ws ws;
    const double *x;
    double *K;
    double q, r;
    size_t rows, cols, n, j, not_ok = 0, first_not_ok = 0;
    sdre_status first_status = SDRE_OK;
    mxArray *status_cell = NULL;

    sdre_mex_check_counts(nlhs, 2, nrhs, 3, 5, USAGE);
    rows = mxGetM(prhs[0]);
    cols = mxGetN(prhs[0]);
    if (!sdre_mex_is_real_double(prhs[0]) || mxGetNumberOfDimensions(prhs[0]) != (mwSize)2 ||
        !(rows == SDRE_MODEL_N || (rows == 1u && cols == SDRE_MODEL_N))) {
        sdre_mex_error("sdre:invalidInput",
                       "x must be a real double 5 x N matrix (one state per column) or a 1 x 5 "
                       "row");
    }
    n = rows == SDRE_MODEL_N ? cols : 1u;
    q = sdre_mex_number(prhs[1], "q");
    r = sdre_mex_number(prhs[2], "r");
    if (q < 0.0) {
        sdre_mex_error("sdre:invalidInput", "q must be >= 0, not %g", q);
    }
    if (!(r > 0.0)) {
        sdre_mex_error("sdre:invalidInput", "r must be > 0, not %g", r);
    }
    read_params(nrhs > 3 ? prhs[3] : NULL, &params);
    if (nrhs > 4) {
        method = read_method(prhs[4]);
    }

    sdre_gain_ws_init(&ws); /* once: the columns warm-start each other */
    x = (const double *)mxGetData(prhs[0]);
    plhs[0] = mxCreateDoubleMatrix((mwSize)rows, (mwSize)cols, mxREAL);
    K = (double *)mxGetData(plhs[0]);
    if (nlhs > 1) {
        status_cell = mxCreateCellMatrix(1, (mwSize)n);
        plhs[1] = status_cell;
    }
    for (j = 0; j < n; ++j) {
        double xj[SDRE_MODEL_N], kj[SDRE_MODEL_N];
        sdre_status status;
        size_t i;
        for (i = 0; i < SDRE_MODEL_N; ++i) {
            xj[i] = x[j * SDRE_MODEL_N + i]; /* column-major: a 1 x 5 row is one column too */
        }
        status = sdre_gain_hydraulic(&params, xj, q, r, method, &ws, kj);
        for (i = 0; i < SDRE_MODEL_N; ++i) {
            K[j * SDRE_MODEL_N + i] = status == SDRE_OK ? kj[i] : (double)NAN;
        }
        if (status != SDRE_OK) {
            if (not_ok == 0u) {
                first_not_ok = j;
                first_status = status;
            }
            ++not_ok;
        }
        if (status_cell != NULL) {
            mxSetCell(status_cell, (mwIndex)j, mxCreateString(sdre_status_name(status)));
        }
    }
    if (not_ok > 0u && status_cell == NULL) {
        mexWarnMsgIdAndTxt("sdre:notOk",
                           "%u of %u states have no gain (first: column %u, %s): K is NaN there; "
                           "ask for [K, status] to see each column's status",
                           (unsigned)not_ok, (unsigned)n, (unsigned)(first_not_ok + 1u),
                           sdre_status_name(first_status));
    }
}
