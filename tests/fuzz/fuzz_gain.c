/* libFuzzer target: the gain routes on arbitrary numbers (docs/fuzzing.md).
 *
 * First byte even: sdre_gain_hydraulic() with both routes (structured and generic) on the same
 * model, states, q and r, up to four states in a row on one workspace (warm starts, as the
 * controller does). Odd: sdre_gain_generic() and sdre_hamiltonian_eigenvalues() with arbitrary
 * n, A, B, Q, r.
 *
 * Invariants (include/sdre/sdre_gain.h), any violation aborts:
 *  - the status is one of sdre_status;
 *  - the output (K, eig) is written only with SDRE_OK, byte for byte untouched otherwise;
 *  - with SDRE_OK every entry of K is finite and every closed-loop pole has Re < 0;
 *  - structured route: K_y is exactly sqrt(q/r); generic route: within 10 % of it;
 *  - invalid input (parameters failing sdre_model_params_check(), a non-finite state, q < 0,
 *    r <= 0, a non-finite q, r or q/r, n outside 1..SDRE_MAX_N, a negative diagonal of Q)
 *    gives SDRE_INVALID_INPUT;
 *  - valid input with a35 == 0 or q == 0 gives SDRE_NOT_STABILIZABLE on both routes, and the
 *    generic route of the hydraulic model gives it only then; an SDC that is not finite for a
 *    finite state (a denormal ve) gives SDRE_INVALID_INPUT on both routes.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "fuzz_input.h"
#include "sdre.h"

#define SENTINEL_BYTE 0xA5u

static bool status_known(sdre_status s)
{
    return s == SDRE_OK || s == SDRE_INVALID_INPUT || s == SDRE_NOT_STABILIZABLE ||
           s == SDRE_NO_CONVERGENCE;
}

static bool untouched(const void *p, size_t size)
{
    const unsigned char *b = (const unsigned char *)p;
    size_t i;
    for (i = 0; i < size; ++i) {
        if (b[i] != SENTINEL_BYTE) {
            return false;
        }
    }
    return true;
}

static bool all_finite(const double *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        if (!isfinite(v[i])) {
            return false;
        }
    }
    return true;
}

static bool poles_stable(const sdre_complex *poles, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        if (!(poles[i].re < 0.0)) {
            return false;
        }
    }
    return true;
}

static bool sdc_finite(const sdre_sdc *s)
{
    const double v[] = {s->a11, s->a13, s->a15, s->a31, s->a35, s->a44, s->a45, s->b4};
    return all_finite(v, sizeof v / sizeof v[0]);
}

/* The operating envelope's scale of each state (docs/reference.md): ydot (m/s), y (m),
 * P_L (Pa), vedot (V/s), ve (V). */
static const double state_scale[SDRE_MODEL_N] = {2.2, 0.2, 6e6, 5000.0, 10.0};

static void fuzz_state(fuzz_input *in, const sdre_model_params *p, double x[SDRE_MODEL_N])
{
    size_t i;
    for (i = 0; i < SDRE_MODEL_N; ++i) {
        /* the dead-band edges and ve = 0 are where the routes differ most */
        const uint8_t pick = fuzz_u8(in);
        if (i == SDRE_X_VE && pick < 48u) {
            static const double offset[] = {0.0, 1e-15, -1e-15, 1e-12, -1e-12, 1e-9, -1e-9, 1e-6};
            const double edge = (pick & 1u) ? p->deadband_pos_V : p->deadband_neg_V;
            x[i] = pick < 8u ? 0.0 : edge * (1.0 + offset[(pick >> 1) % 8u]);
        } else if (pick < 64u) {
            x[i] = 0.0;
        } else {
            x[i] = fuzz_double_in(in, -state_scale[i], state_scale[i]);
        }
    }
}

static void check_hydraulic(const sdre_model_params *p, const double x[SDRE_MODEL_N], double q,
                            double r, sdre_gain_method method, sdre_gain_ws *ws)
{
    double K[SDRE_MODEL_N];
    sdre_sdc sdc;
    sdre_status st;
    const bool params_ok = sdre_model_params_check(p) == SDRE_OK;
    const bool weights_ok = isfinite(q) && isfinite(r) && q >= 0.0 && r > 0.0 && isfinite(q / r);
    const bool valid = params_ok && weights_ok && all_finite(x, SDRE_MODEL_N);

    memset(K, SENTINEL_BYTE, sizeof K);
    st = sdre_gain_hydraulic(p, x, q, r, method, ws, K);
    FUZZ_CHECK(status_known(st));
    if (!valid) {
        FUZZ_CHECK(st == SDRE_INVALID_INPUT);
    }
    if (st != SDRE_OK) {
        FUZZ_CHECK(untouched(K, sizeof K));
    } else {
        const double ky = sqrt(q / r);
        FUZZ_CHECK(all_finite(K, SDRE_MODEL_N));
        if (method == SDRE_METHOD_STRUCTURED) {
            FUZZ_CHECK(K[SDRE_X_Y] == ky);
            FUZZ_CHECK(poles_stable(ws->structured.poles, SDRE_MODEL_N));
        } else {
            FUZZ_CHECK(fabs(K[SDRE_X_Y] - ky) <= 0.1 * ky);
            FUZZ_CHECK(poles_stable(ws->generic.poles, SDRE_MODEL_N));
        }
    }
    if (valid) {
        FUZZ_CHECK(sdre_model_sdc(p, x, &sdc) == SDRE_OK);
        if (!sdc_finite(&sdc)) {
            /* A spool position so small (a denormal) that v_e0 / ve overflows: the SDC is not
             * finite although the state is. Both routes reject it alike (sdre_gain.h). */
            FUZZ_CHECK(st == SDRE_INVALID_INPUT);
        } else if (sdc.a35 == 0.0 || q == 0.0) {
            FUZZ_CHECK(st == SDRE_NOT_STABILIZABLE);
        } else if (method == SDRE_METHOD_GENERIC) {
            /* the rule decides stabilizability; INVALID_INPUT remains for a dense H that
             * overflows (parameters 2^+-900 off the paper's) */
            FUZZ_CHECK(st != SDRE_NOT_STABILIZABLE);
        }
    }
}

static void fuzz_hydraulic(fuzz_input *in)
{
    sdre_model_params p;
    sdre_gain_ws ws_structured, ws_generic;
    double x[SDRE_MODEL_N];
    double q, r;
    unsigned rows, k;
    size_t i;
    const uint8_t flags = fuzz_u8(in);

    sdre_model_params_default(&p);
    if (flags & 1u) { /* a model away from the paper's: every parameter may move */
        for (i = 0; i < sdre_model_param_count(); ++i) {
            double *field = sdre_model_param_field(&p, i);
            if (fuzz_u8(in) < 96u) {
                *field = fuzz_double_near(in, *field);
            }
        }
    }
    q = (flags & 2u) ? fuzz_double_near(in, 1e6) : 1e6;
    r = (flags & 4u) ? fuzz_double_near(in, 1.0) : 1.0;
    sdre_gain_ws_init(&ws_structured);
    sdre_gain_ws_init(&ws_generic);
    rows = 1u + (unsigned)(flags >> 6);
    for (k = 0; k < rows; ++k) {
        fuzz_state(in, &p, x);
        check_hydraulic(&p, x, q, r, SDRE_METHOD_STRUCTURED, &ws_structured);
        check_hydraulic(&p, x, q, r, SDRE_METHOD_GENERIC, &ws_generic);
    }
}

static void fuzz_generic(fuzz_input *in)
{
    double A[SDRE_MAX_N * SDRE_MAX_N], B[SDRE_MAX_N], Q[SDRE_MAX_N * SDRE_MAX_N];
    double K[SDRE_MAX_N];
    sdre_complex eig[2 * SDRE_MAX_N];
    sdre_generic_ws ws;
    sdre_status st;
    double r;
    size_t i, j;
    const uint8_t flags = fuzz_u8(in);
    /* n = 0 and n = SDRE_MAX_N + 1 are outside the domain; the arrays hold SDRE_MAX_N^2 */
    const size_t n = (size_t)(fuzz_u8(in) % (SDRE_MAX_N + 2u));
    const size_t used = n <= SDRE_MAX_N ? n : SDRE_MAX_N;
    const double scale = (flags & 2u) ? fuzz_double_near(in, 1.0) : 1.0;
    bool valid = n >= 1u && n <= SDRE_MAX_N;

    memset(A, 0, sizeof A);
    memset(B, 0, sizeof B);
    memset(Q, 0, sizeof Q);
    for (i = 0; i < used * used; ++i) {
        A[i] = fuzz_u8(in) < 80u ? 0.0 : scale * fuzz_double_in(in, -10.0, 10.0);
    }
    for (i = 0; i < used; ++i) {
        B[i] = fuzz_u8(in) < 40u ? 0.0 : fuzz_double_in(in, -10.0, 10.0);
    }
    for (i = 0; i < used; ++i) {
        for (j = i; j < used; ++j) {
            /* symmetric unless the input asks otherwise; a dominant diagonal is PSD */
            const double v = fuzz_u8(in) < 128u ? 0.0 : fuzz_double_in(in, i == j ? 0.0 : -1.0,
                                                                           10.0);
            Q[i * used + j] = v;
            Q[j * used + i] = (flags & 4u) && i != j ? fuzz_double_in(in, -1.0, 10.0) : v;
        }
    }
    r = (flags & 8u) ? fuzz_double_near(in, 1.0) : 1.0;

    valid = valid && isfinite(r) && r > 0.0 && all_finite(A, used * used) &&
            all_finite(B, used) && all_finite(Q, used * used);
    for (i = 0; i < used; ++i) {
        valid = valid && Q[i * used + i] >= 0.0;
    }

    memset(&ws, 0, sizeof ws);
    memset(K, SENTINEL_BYTE, sizeof K);
    st = sdre_gain_generic(n, A, B, Q, r, &ws, K);
    FUZZ_CHECK(status_known(st));
    if (!valid) {
        FUZZ_CHECK(st == SDRE_INVALID_INPUT);
    }
    if (st == SDRE_OK) {
        FUZZ_CHECK(all_finite(K, n));
        FUZZ_CHECK(untouched(K + n, (SDRE_MAX_N - n) * sizeof K[0]));
        FUZZ_CHECK(poles_stable(ws.poles, n));
    } else {
        FUZZ_CHECK(untouched(K, sizeof K));
    }

    memset(&ws, 0, sizeof ws);
    memset(eig, SENTINEL_BYTE, sizeof eig);
    st = sdre_hamiltonian_eigenvalues(n, A, B, Q, r, &ws, eig);
    FUZZ_CHECK(st == SDRE_OK || st == SDRE_INVALID_INPUT || st == SDRE_NO_CONVERGENCE);
    if (!valid) {
        FUZZ_CHECK(st == SDRE_INVALID_INPUT);
    }
    if (st == SDRE_OK) {
        FUZZ_CHECK(untouched(eig + 2u * n, (2u * SDRE_MAX_N - 2u * n) * sizeof eig[0]));
    } else {
        FUZZ_CHECK(untouched(eig, sizeof eig));
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_input in = {data, size, 0u};
    if (fuzz_u8(&in) & 1u) {
        fuzz_generic(&in);
    } else {
        fuzz_hydraulic(&in);
    }
    return 0;
}
