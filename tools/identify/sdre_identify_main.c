/* sdre-identify: the actuator model's parameters from a commissioning log (measured channels
 * only), by least squares on LAPACK; see --help and docs/identification.md. */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "sdre.h"
#include "sdre_cli.h"
#include "sdre_csv.h"

#define EXIT_BAD_INPUT 2

/* The log's columns the identification reads (sdre-sil --log and the DS1103 program write
 * them under these names); every other column is ignored. */
enum { COL_TIME, COL_Y, COL_PA, COL_PB, COL_VE, COL_U, COL_COUNT };
static const char *const k_column[COL_COUNT] = {"time_s",     "y_meas_m",  "pa_meas_Pa",
                                                "pb_meas_Pa", "ve_meas_V", "u_V"};

/* Fewest rows and most spread of the sample period that the smoothing accepts. */
#define MIN_ROWS 5000u
#define PERIOD_TOLERANCE 0.01
/* The smoothing kernel reaches this many standard deviations either side. */
#define KERNEL_SIGMAS 4.0
/* An estimate whose standard error exceeds this fraction of it (or, for the dead-band edges,
 * EDGE_SE_MAX_V) is refused: the log does not excite it enough. */
#define REL_SE_MAX 0.05
#define EDGE_SE_MAX_V 0.02
/* Force balance: only samples whose smoothed speed stays above this over the kernel's reach
 * (sliding, one friction sign). */
#define SLIDING_SPEED_M_S 0.01
/* Flow: least samples with the spool beyond each dead-band edge. */
#define MIN_EDGE_SAMPLES 2000u

typedef struct log_data {
    size_t n;
    double *col[COL_COUNT];
    double dt;
} log_data;

static void fail_input(const char *path, const char *fmt, const char *detail, size_t row)
{
    fprintf(stderr, "sdre-identify: %s: ", path);
    fprintf(stderr, fmt, detail, row);
    fputc('\n', stderr);
    exit(EXIT_BAD_INPUT);
}

static void *xmalloc(size_t bytes)
{
    void *p = malloc(bytes == 0u ? 1u : bytes);
    if (p == NULL) {
        fputs("sdre-identify: out of memory\n", stderr);
        exit(1);
    }
    return p;
}

/* Read the columns of k_column from a CSV with a header line; every problem exits 2. */
static void read_log(const char *path, log_data *log)
{
    static char line[SDRE_CSV_LINE_MAX];
    char *fields[SDRE_CSV_MAX_FIELDS];
    size_t index[COL_COUNT];
    size_t cap = 0u, row = 1u, nf, c, i;
    FILE *f = fopen(path, "r");
    sdre_csv_line_kind kind;
    memset(log, 0, sizeof *log);
    if (f == NULL) {
        fprintf(stderr, "sdre-identify: cannot open %s: %s\n", path, strerror(errno));
        exit(EXIT_BAD_INPUT);
    }
    if (sdre_csv_read_line(f, line, sizeof line) != SDRE_CSV_LINE_OK) {
        fail_input(path, "no header line%s", "", 0u);
    }
    nf = sdre_csv_split(line, fields, SDRE_CSV_MAX_FIELDS);
    if (nf > SDRE_CSV_MAX_FIELDS) {
        nf = SDRE_CSV_MAX_FIELDS;
    }
    for (c = 0; c < COL_COUNT; ++c) {
        index[c] = nf;
        for (i = 0; i < nf; ++i) {
            if (strcmp(fields[i], k_column[c]) == 0) {
                index[c] = i;
            }
        }
        if (index[c] == nf) {
            fail_input(path, "missing column '%s' (the log needs time_s, y_meas_m, pa_meas_Pa, "
                             "pb_meas_Pa, ve_meas_V and u_V)%.0zu",
                       k_column[c], 0u);
        }
    }
    while ((kind = sdre_csv_read_line(f, line, sizeof line)) != SDRE_CSV_LINE_EOF) {
        ++row;
        if (kind != SDRE_CSV_LINE_OK) {
            fail_input(path, "%sunreadable line %zu", "", row);
        }
        if (sdre_csv_is_skippable(line)) {
            continue;
        }
        nf = sdre_csv_split(line, fields, SDRE_CSV_MAX_FIELDS);
        if (log->n == cap) {
            cap = cap == 0u ? 65536u : 2u * cap;
            for (c = 0; c < COL_COUNT; ++c) {
                double *p = (double *)realloc(log->col[c], cap * sizeof(double));
                if (p == NULL) {
                    fputs("sdre-identify: out of memory\n", stderr);
                    exit(1);
                }
                log->col[c] = p;
            }
        }
        for (c = 0; c < COL_COUNT; ++c) {
            double v = (double)NAN; /* fail_input() exits; NaN would fail the next check too */
            if (index[c] >= nf || !sdre_csv_parse_double(fields[index[c]], &v)) {
                fail_input(path, "column '%s' missing or not a number in line %zu",
                           k_column[c], row);
            }
            if (!isfinite(v)) {
                fail_input(path, "column '%s' is NaN or infinite in line %zu", k_column[c],
                           row);
            }
            log->col[c][log->n] = v;
        }
        if (log->n > 0u && !(log->col[COL_TIME][log->n] > log->col[COL_TIME][log->n - 1u])) {
            fail_input(path, "%stime not increasing (non-monotonic time) in line %zu", "", row);
        }
        ++log->n;
    }
    fclose(f);
    if (log->n < MIN_ROWS) {
        char what[64];
        snprintf(what, sizeof what, "%zu", log->n);
        fail_input(path, "only %s rows: too little excitation (at least %zu needed)", what,
                   MIN_ROWS);
    }
    log->dt = (log->col[COL_TIME][log->n - 1u] - log->col[COL_TIME][0]) / (double)(log->n - 1u);
    for (i = 1; i < log->n; ++i) {
        const double step = log->col[COL_TIME][i] - log->col[COL_TIME][i - 1u];
        if (fabs(step - log->dt) > PERIOD_TOLERANCE * log->dt) {
            fail_input(path, "%snot uniformly sampled at line %zu (the smoothing needs a fixed "
                             "sample period)",
                       "", i + 2u);
        }
    }
}

/* ------------------------------------------------------------------------------------------ */
/* Non-causal smoothing: convolution with a Gaussian of standard deviation sigma_t and with its
 * first and second derivatives, the same kernel for every signal of an equation, so that the
 * filtered signals obey the model's (linear-in-the-filter) equations exactly. */

typedef struct kernel {
    size_t half;  /* taps either side */
    double *g[3]; /* g, g', g'' sampled, times dt */
    double *zoh;  /* a held sample's weight at lag tau: Phi(tau/s) - Phi((tau - dt)/s) */
} kernel;

static void kernel_make(kernel *k, double sigma_t, double dt)
{
    const size_t half = (size_t)ceil(KERNEL_SIGMAS * sigma_t / dt);
    const size_t taps = 2u * half + 1u;
    double m0 = 0.0, m1 = 0.0, m2 = 0.0;
    size_t j, d;
    k->half = half;
    for (d = 0; d < 3; ++d) {
        k->g[d] = (double *)xmalloc(taps * sizeof(double));
    }
    k->zoh = (double *)xmalloc(taps * sizeof(double));
    for (j = 0; j < taps; ++j) {
        const double tau = ((double)j - (double)half) * dt;
        const double z = tau / sigma_t;
        const double g = exp(-0.5 * z * z);
        k->g[0][j] = g;
        k->g[1][j] = -tau / (sigma_t * sigma_t) * g;
        k->g[2][j] = (tau * tau / (sigma_t * sigma_t) - 1.0) / (sigma_t * sigma_t) * g;
        /* a command held over [t_j, t_j + dt) reaches t_j + tau through g over lags
         * (tau - dt, tau] */
        k->zoh[j] = 0.5 * (erf(tau / (sqrt(2.0) * sigma_t)) -
                           erf((tau - dt) / (sqrt(2.0) * sigma_t)));
    }
    /* exact moments of the truncated discrete kernels: sum g = 1; sum g' = 0 (odd) and
     * sum tau g' = -1; sum g'' = 0 (the truncated g'' alone does not vanish on a constant: it
     * would read an offset position as acceleration) and sum tau^2/2 g'' = 1 */
    for (j = 0; j < taps; ++j) {
        m0 += k->g[0][j];
        m2 += k->g[2][j];
    }
    for (j = 0; j < taps; ++j) {
        k->g[2][j] -= m2 / m0 * k->g[0][j];
    }
    m0 = 0.0;
    m2 = 0.0;
    for (j = 0; j < taps; ++j) {
        const double tau = ((double)j - (double)half) * dt;
        m0 += k->g[0][j];
        m1 += tau * k->g[1][j];
        m2 += 0.5 * tau * tau * k->g[2][j];
    }
    for (j = 0; j < taps; ++j) {
        k->g[0][j] /= m0;
        k->g[1][j] /= -m1;
        k->g[2][j] /= m2;
    }
}

/* out[i] = sum_j in[i - j + half] w[j] for the interior samples half .. n - 1 - half, so
 * that out is the convolution (w applied as a function of t_i - t_k); others 0. */
static void convolve(const kernel *k, const double *w, const double *in, size_t n, double *out)
{
    const size_t h = k->half;
    size_t i, j;
    for (i = 0; i < n; ++i) {
        out[i] = 0.0;
    }
    for (i = h; i + h < n; ++i) {
        double s = 0.0;
        for (j = 0; j <= 2u * h; ++j) {
            s += w[j] * in[i + h - j];
        }
        out[i] = s;
    }
}

/* ------------------------------------------------------------------------------------------ */
/* Least squares on LAPACK: y = X theta, X column-major n x p. theta, its covariance
 * (p x p, column-major) from sigma^2 (R^T R)^-1 times the residual's correlation time in
 * samples (the residual of filtered signals is not white), and the fit's statistics. */

#define MAX_P 6

typedef struct fit {
    size_t p, n;
    double theta[MAX_P];
    double cov[MAX_P * MAX_P];
    double rms_residual;
    double r2;          /* 1 - RSS / TSS of the output */
    double corr_samples; /* residual correlation time (samples) the covariance includes */
} fit;

static double residual_stats(const double *X, const double *y, size_t n, size_t p,
                             size_t corr_lag, fit *out);

static bool lsq(const double *X, const double *y, size_t n, size_t p, size_t corr_lag, fit *out)
{
    double *A = (double *)xmalloc(n * p * sizeof(double));
    double *b = (double *)xmalloc(n * sizeof(double));
    double rinv[MAX_P * MAX_P];
    double rss;
    size_t i, j, l;
    lapack_int info;
    memcpy(A, X, n * p * sizeof(double));
    memcpy(b, y, n * sizeof(double));
    info = LAPACKE_dgels(LAPACK_COL_MAJOR, 'N', (lapack_int)n, (lapack_int)p, 1, A,
                         (lapack_int)n, b, (lapack_int)n);
    if (info != 0) {
        free(A);
        free(b);
        return false; /* info > 0: X does not have full rank */
    }
    out->p = p;
    out->n = n;
    memcpy(out->theta, b, p * sizeof(double));
    rss = residual_stats(X, y, n, p, corr_lag, out);
    /* (R^T R)^-1 = R^-1 R^-T from dgels' R (upper triangle of A) */
    memset(rinv, 0, sizeof rinv);
    for (j = 0; j < p; ++j) {
        for (i = 0; i <= j; ++i) {
            rinv[j * p + i] = A[j * n + i];
        }
    }
    info = LAPACKE_dtrtri(LAPACK_COL_MAJOR, 'U', 'N', (lapack_int)p, rinv, (lapack_int)p);
    if (info != 0) {
        free(A);
        free(b);
        return false;
    }
    for (i = 0; i < p; ++i) {
        for (j = 0; j < p; ++j) {
            double s = 0.0;
            for (l = 0; l < p; ++l) {
                s += rinv[l * p + i] * rinv[l * p + j];
            }
            out->cov[j * p + i] = s * rss / (double)(n - p) * out->corr_samples;
        }
    }
    free(A);
    free(b);
    return true;
}

/* Residual e = y - X theta: RMS, R^2, correlation time over corr_lag samples. */
static double residual_stats(const double *X, const double *y, size_t n, size_t p,
                             size_t corr_lag, fit *out)
{
    double *e = (double *)xmalloc(n * sizeof(double));
    double rss = 0.0, tss = 0.0, mean = 0.0, tau = 1.0;
    size_t i, j, l;
    for (i = 0; i < n; ++i) {
        double model = 0.0;
        for (j = 0; j < p; ++j) {
            model += X[j * n + i] * out->theta[j];
        }
        e[i] = y[i] - model;
        rss += e[i] * e[i];
        mean += y[i];
    }
    mean /= (double)n;
    for (i = 0; i < n; ++i) {
        tss += (y[i] - mean) * (y[i] - mean);
    }
    for (l = 1; l <= corr_lag && l < n && rss > 0.0; ++l) {
        double sum = 0.0;
        for (i = 0; i + l < n; ++i) {
            sum += e[i] * e[i + l];
        }
        tau += 2.0 * sum / rss;
    }
    out->corr_samples = tau >= 1.0 ? tau : 1.0;
    out->rms_residual = sqrt(rss / (double)n);
    out->r2 = tss > 0.0 ? 1.0 - rss / tss : 0.0;
    free(e);
    return rss;
}

/* Bias-compensated least squares for regressors with additive noise of known variance
 * noise_var[j] per sample (errors in variables): (X^T X - n diag(noise_var)) theta = X^T y,
 * solved by LAPACK's dgesv; covariance sigma^2 tau N^-1 X^T X N^-1. */
static bool lsq_compensated(const double *X, const double *y, size_t n, size_t p,
                            const double *noise_var, size_t corr_lag, fit *out)
{
    double xtx[MAX_P * MAX_P], nm[MAX_P * MAX_P], ninv[MAX_P * MAX_P], b[MAX_P];
    lapack_int ipiv[MAX_P];
    double rss;
    size_t i, j, l;
    for (i = 0; i < p; ++i) {
        double sy = 0.0;
        for (l = 0; l < n; ++l) {
            sy += X[i * n + l] * y[l];
        }
        b[i] = sy;
        for (j = 0; j < p; ++j) {
            double sum = 0.0;
            for (l = 0; l < n; ++l) {
                sum += X[i * n + l] * X[j * n + l];
            }
            xtx[j * p + i] = sum;
            nm[j * p + i] = sum - (i == j ? (double)n * noise_var[i] : 0.0);
            ninv[j * p + i] = i == j ? 1.0 : 0.0;
        }
    }
    {
        double lu[MAX_P * MAX_P];
        memcpy(lu, nm, sizeof(double) * p * p);
        if (LAPACKE_dgesv(LAPACK_COL_MAJOR, (lapack_int)p, 1, lu, (lapack_int)p, ipiv, b,
                          (lapack_int)p) != 0) {
            return false;
        }
        memcpy(lu, nm, sizeof(double) * p * p);
        if (LAPACKE_dgesv(LAPACK_COL_MAJOR, (lapack_int)p, (lapack_int)p, lu, (lapack_int)p,
                          ipiv, ninv, (lapack_int)p) != 0) {
            return false;
        }
    }
    out->p = p;
    out->n = n;
    memcpy(out->theta, b, p * sizeof(double));
    rss = residual_stats(X, y, n, p, corr_lag, out);
    for (i = 0; i < p; ++i) {
        for (j = 0; j < p; ++j) {
            double sum = 0.0;
            size_t a, c;
            for (a = 0; a < p; ++a) {
                for (c = 0; c < p; ++c) {
                    sum += ninv[a * p + i] * xtx[c * p + a] * ninv[j * p + c];
                }
            }
            out->cov[j * p + i] = sum * rss / (double)(n - p) * out->corr_samples;
        }
    }
    return true;
}

/* A channel's white-noise standard deviation from its fourth differences (median absolute
 * value): x_k-2 - 4 x_k-1 + 6 x_k - 4 x_k+1 + x_k+2 has 70 sigma^2 of white noise and passes a
 * signal of frequency f only as (2 pi f dt)^4, so that even the hydraulic resonance (about
 * 50 Hz, 1 % of its amplitude at 1 kHz) does not count as noise. */
static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : (x > y ? 1 : 0);
}

static double noise_sigma(const double *x, size_t n)
{
    double *d = (double *)xmalloc(n * sizeof(double));
    double med;
    size_t i;
    for (i = 2; i + 2u < n; ++i) {
        d[i - 2u] = fabs(x[i - 2u] - 4.0 * x[i - 1u] + 6.0 * x[i] - 4.0 * x[i + 1u] + x[i + 2u]);
    }
    qsort(d, n - 4u, sizeof(double), cmp_double);
    med = d[(n - 4u) / 2u];
    free(d);
    return 1.482602218505602 * med / sqrt(70.0);
}

/* Sum of a kernel's squared taps: a white noise of variance v passes with variance v times it. */
static double kernel_power(const kernel *k, const double *w)
{
    double sum = 0.0;
    size_t j;
    for (j = 0; j <= 2u * k->half; ++j) {
        sum += w[j] * w[j];
    }
    return sum;
}

/* ------------------------------------------------------------------------------------------ */

typedef struct estimate {
    const char *name; /* tool name (sdre_model_param_name()), or a derived quantity */
    double value;
    double se;
} estimate;

typedef struct submodel {
    const char *name;
    const char *equation;
    size_t samples;
    double rms_residual;
    const char *residual_unit;
    double r2;
} submodel;

typedef struct known {
    double Ap, V0, Ps, mu, N;
} known;

typedef struct results {
    estimate ke, ve0, wn, zeta;
    estimate m, sigma, friction, Fc;
    estimate beta, kqp, kqn, vep, ven;
    submodel valve, force, flow;
} results;

/* A sub-model's report entry from its fit. */
static void set_submodel(submodel *s, const char *name, const char *equation, size_t samples,
                         const fit *ft, const char *residual_unit)
{
    s->name = name;
    s->equation = equation;
    s->samples = samples;
    s->rms_residual = ft->rms_residual;
    s->residual_unit = residual_unit;
    s->r2 = ft->r2;
}

static void refuse_excitation(const char *path, const char *what, double value, double se)
{
    fprintf(stderr,
            "sdre-identify: %s: too little excitation for %s: estimate %.6g with standard error "
            "%.3g (the profile must excite it more; docs/identification.md)\n",
            path, what, value, se);
    exit(EXIT_BAD_INPUT);
}

static void refuse_count(const char *path, const char *what, size_t count, size_t needed)
{
    fprintf(stderr,
            "sdre-identify: %s: too little excitation for %s: %zu samples, at least %zu needed "
            "(docs/identification.md)\n",
            path, what, count, needed);
    exit(EXIT_BAD_INPUT);
}

static void refuse_rank(const char *path, const char *what)
{
    fprintf(stderr,
            "sdre-identify: %s: too little excitation for %s: its regressors are linearly "
            "dependent in this log (docs/identification.md)\n",
            path, what);
    exit(EXIT_BAD_INPUT);
}

static void check_rel(const char *path, const estimate *e)
{
    if (!isfinite(e->value) || !isfinite(e->se) || !(e->se <= REL_SE_MAX * fabs(e->value))) {
        refuse_excitation(path, e->name, e->value, e->se);
    }
}

/* Valve, eq. (12): ve'' = -2 zeta wn ve' - wn^2 ve + wn^2 ke u + wn^2 ve0, on the filtered
 * signals; the held command is filtered as the piecewise-constant signal it is. */
static void identify_valve(const char *path, const log_data *log, const kernel *k, results *r)
{
    const size_t n = log->n, h = k->half, m = n - 2u * h;
    double *f[4];
    double *X = (double *)xmalloc(4u * m * sizeof(double));
    double *y = (double *)xmalloc(m * sizeof(double));
    fit ft;
    size_t i, d;
    double c[4], J[4][4], var[4];
    for (d = 0; d < 4; ++d) {
        f[d] = (double *)xmalloc(n * sizeof(double));
    }
    convolve(k, k->g[2], log->col[COL_VE], n, f[0]);
    convolve(k, k->g[1], log->col[COL_VE], n, f[1]);
    convolve(k, k->g[0], log->col[COL_VE], n, f[2]);
    convolve(k, k->zoh, log->col[COL_U], n, f[3]);
    for (i = 0; i < m; ++i) {
        y[i] = f[0][i + h];
        X[i] = f[1][i + h];
        X[m + i] = f[2][i + h];
        X[2u * m + i] = f[3][i + h];
        X[3u * m + i] = 1.0;
    }
    if (!lsq(X, y, m, 4u, 2u * h, &ft)) {
        refuse_rank(path, "the valve (command and spool)");
    }
    memcpy(c, ft.theta, sizeof c);
    r->wn.name = "wn";
    r->wn.value = sqrt(fmax(-c[1], 0.0));
    r->zeta.name = "zeta";
    r->zeta.value = -c[0] / (2.0 * r->wn.value);
    r->ke.name = "ke";
    r->ke.value = c[2] / (r->wn.value * r->wn.value);
    r->ve0.name = "ve0";
    r->ve0.value = c[3] / (r->wn.value * r->wn.value);
    /* delta method: rows d(wn, zeta, ke, ve0)/d(c0..c3) */
    memset(J, 0, sizeof J);
    J[0][1] = -0.5 / r->wn.value;
    J[1][0] = -0.5 / r->wn.value;
    J[1][1] = c[0] / (2.0 * r->wn.value * r->wn.value) * J[0][1];
    J[2][2] = 1.0 / (r->wn.value * r->wn.value);
    J[2][1] = c[2] / (c[1] * c[1]);
    J[3][3] = J[2][2];
    J[3][1] = c[3] / (c[1] * c[1]);
    for (d = 0; d < 4; ++d) {
        size_t a, b;
        var[d] = 0.0;
        for (a = 0; a < 4; ++a) {
            for (b = 0; b < 4; ++b) {
                var[d] += J[d][a] * ft.cov[b * 4u + a] * J[d][b];
            }
        }
    }
    r->wn.se = sqrt(var[0]);
    r->zeta.se = sqrt(var[1]);
    r->ke.se = sqrt(var[2]);
    r->ve0.se = sqrt(var[3]);
    set_submodel(&r->valve, "valve", "ve'' = -2 zeta wn ve' - wn^2 ve + wn^2 (ke u + ve0)", m,
                 &ft, "V/s^2");
    check_rel(path, &r->wn);
    check_rel(path, &r->zeta);
    check_rel(path, &r->ke);
    for (d = 0; d < 4; ++d) {
        free(f[d]);
    }
    free(X);
    free(y);
}

/* Force balance, eq. (7)-(8) while sliding: yddot = (Ap/m) P_L - (sigma/m) ydot
 * - ((Fc + mu N)/m) sgn(ydot). */
static void identify_force(const char *path, const log_data *log, const kernel *k,
                           const known *kn, results *r)
{
    const size_t n = log->n, h = k->half;
    double *acc = (double *)xmalloc(n * sizeof(double));
    double *vel = (double *)xmalloc(n * sizeof(double));
    double *pl = (double *)xmalloc(n * sizeof(double));
    double *plf = (double *)xmalloc(n * sizeof(double));
    double *X = (double *)xmalloc(3u * n * sizeof(double));
    double *y = (double *)xmalloc(n * sizeof(double));
    size_t *use = (size_t *)xmalloc(n * sizeof(size_t));
    size_t i, m = 0u, run = 0u;
    fit ft;
    double c[3], noise_var[3];
    for (i = 0; i < n; ++i) {
        pl[i] = log->col[COL_PA][i] - log->col[COL_PB][i];
    }
    convolve(k, k->g[2], log->col[COL_Y], n, acc);
    convolve(k, k->g[1], log->col[COL_Y], n, vel);
    convolve(k, k->g[0], pl, n, plf);
    /* sliding with one sign over the whole kernel: |v| > threshold on every sample of the
     * window [i - h, i + h] and the sign constant */
    for (i = h; i + h < n; ++i) {
        if (!(fabs(vel[i]) > SLIDING_SPEED_M_S)) {
            run = 0u;
        } else if (run > 0u && (vel[i] > 0.0) != (vel[i - 1u] > 0.0)) {
            run = 1u;
        } else {
            ++run;
        }
        if (run >= 2u * h + 1u) {
            use[m++] = i - h; /* the centre of 2h + 1 sliding samples of one sign */
        }
    }
    if (m < MIN_ROWS / 5u) {
        refuse_count(path, "the force balance (sliding in one direction over the smoothing)",
                     m, MIN_ROWS / 5u);
    }
    for (i = 0; i < m; ++i) {
        const size_t s = use[i];
        y[i] = acc[s];
        X[i] = plf[s];
        X[m + i] = vel[s];
        X[2u * m + i] = vel[s] > 0.0 ? 1.0 : -1.0;
    }
    /* the noise of the smoothed pressure and speed regressors, compensated */
    noise_var[0] = pow(noise_sigma(pl, n), 2.0) * kernel_power(k, k->g[0]);
    noise_var[1] = pow(noise_sigma(log->col[COL_Y], n), 2.0) * kernel_power(k, k->g[1]);
    noise_var[2] = 0.0;
    if (!lsq_compensated(X, y, m, 3u, noise_var, 2u * h, &ft)) {
        refuse_rank(path, "the force balance");
    }
    memcpy(c, ft.theta, sizeof c);
    r->m.name = "m";
    r->m.value = kn->Ap / c[0];
    r->m.se = kn->Ap / (c[0] * c[0]) * sqrt(ft.cov[0]);
    r->sigma.name = "sigma";
    r->sigma.value = -c[1] / c[0] * kn->Ap;
    r->sigma.se = kn->Ap *
                  sqrt(ft.cov[4] / (c[0] * c[0]) + c[1] * c[1] / pow(c[0], 4.0) * ft.cov[0] -
                       2.0 * c[1] / pow(c[0], 3.0) * ft.cov[1]);
    r->friction.name = "Fc_plus_muN";
    r->friction.value = -c[2] / c[0] * kn->Ap;
    r->friction.se = kn->Ap *
                     sqrt(ft.cov[8] / (c[0] * c[0]) + c[2] * c[2] / pow(c[0], 4.0) * ft.cov[0] -
                          2.0 * c[2] / pow(c[0], 3.0) * ft.cov[2]);
    r->Fc.name = "Fc";
    r->Fc.value = r->friction.value - kn->mu * kn->N;
    r->Fc.se = r->friction.se;
    set_submodel(&r->force, "force_balance",
                 "y'' = (Ap P_L - sigma y' - (Fc + mu N) sgn y') / m, sliding", m, &ft, "m/s^2");
    check_rel(path, &r->m);
    check_rel(path, &r->sigma);
    check_rel(path, &r->friction);
    free(acc);
    free(vel);
    free(pl);
    free(plf);
    free(X);
    free(y);
    free(use);
}

/* Flow, eqs. (9)-(11), solved for the speed (the pressure derivative, noisier in relative
 * terms, is a regressor whose noise is compensated):
 *   y' = (kqp h+(ve) s + kqn h-(ve) s) / Ap - V0 / (2 beta Ap) P_L',
 * h+ = max(ve - vep, 0), h- = min(ve - ven, 0), s = sqrt(max(Ps - sgn(ve) P_L, 0)). Linear in
 * (kqp/Ap, kqn/Ap, -V0/(2 beta Ap)) for given edges; the edges minimise the residual (a grid,
 * then golden sections, in turns); standard errors from the Jacobian in all five. */
typedef struct flow_data {
    size_t n, h, m;
    const kernel *k;
    const double *ve;
    double *s;       /* sqrt of the pressure drop, raw samples */
    double *vel;     /* filtered y' (the output) */
    double *dpl;     /* filtered P_L' */
    double *tmp, *fp, *fn, *ip, *in; /* filtered hinge regressors and their edge derivatives */
    double *X, *y;
    double noise_var[3];
} flow_data;

static void flow_regressors(flow_data *fd, double vep, double ven, bool derivatives)
{
    size_t i;
    for (i = 0; i < fd->n; ++i) {
        fd->tmp[i] = fd->ve[i] > vep ? (fd->ve[i] - vep) * fd->s[i] : 0.0;
    }
    convolve(fd->k, fd->k->g[0], fd->tmp, fd->n, fd->fp);
    for (i = 0; i < fd->n; ++i) {
        fd->tmp[i] = fd->ve[i] < ven ? (fd->ve[i] - ven) * fd->s[i] : 0.0;
    }
    convolve(fd->k, fd->k->g[0], fd->tmp, fd->n, fd->fn);
    if (derivatives) {
        for (i = 0; i < fd->n; ++i) {
            fd->tmp[i] = fd->ve[i] > vep ? fd->s[i] : 0.0;
        }
        convolve(fd->k, fd->k->g[0], fd->tmp, fd->n, fd->ip);
        for (i = 0; i < fd->n; ++i) {
            fd->tmp[i] = fd->ve[i] < ven ? fd->s[i] : 0.0;
        }
        convolve(fd->k, fd->k->g[0], fd->tmp, fd->n, fd->in);
    }
}

/* RMS residual of the compensated fit at the given edges (infinite when singular). */
static double flow_rss(flow_data *fd, double vep, double ven, fit *ft)
{
    const size_t m = fd->m, h = fd->h;
    size_t i;
    flow_regressors(fd, vep, ven, false);
    for (i = 0; i < m; ++i) {
        fd->y[i] = fd->vel[i + h];
        fd->X[i] = fd->fp[i + h];
        fd->X[m + i] = fd->fn[i + h];
        fd->X[2u * m + i] = fd->dpl[i + h];
    }
    if (!lsq_compensated(fd->X, fd->y, m, 3u, fd->noise_var, 0u, ft)) {
        return (double)INFINITY;
    }
    return ft->rms_residual;
}

static double flow_rss_at(flow_data *fd, bool positive, double edge, double other)
{
    fit ft;
    return positive ? flow_rss(fd, edge, other, &ft) : flow_rss(fd, other, edge, &ft);
}

/* Golden-section minimum of the residual over one edge in [lo, hi], the other edge fixed. */
static double golden(flow_data *fd, bool positive, double lo, double hi, double other)
{
    const double gr = 0.6180339887498949;
    double a = lo, b = hi, x1 = b - gr * (b - a), x2 = a + gr * (b - a);
    double f1 = flow_rss_at(fd, positive, x1, other);
    double f2 = flow_rss_at(fd, positive, x2, other);
    int it;
    for (it = 0; it < 40 && b - a > 1e-5; ++it) {
        if (f1 < f2) {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - gr * (b - a);
            f1 = flow_rss_at(fd, positive, x1, other);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + gr * (b - a);
            f2 = flow_rss_at(fd, positive, x2, other);
        }
    }
    return 0.5 * (a + b);
}

/* The best edge on a 0.02 V grid over [lo, hi], refined by golden sections. */
static double grid(flow_data *fd, bool positive, double lo, double hi, double other)
{
    double best = lo, best_rss = (double)INFINITY, e;
    for (e = lo; e <= hi + 1e-12; e += 0.02) {
        const double v = flow_rss_at(fd, positive, e, other);
        if (v < best_rss) {
            best_rss = v;
            best = e;
        }
    }
    return golden(fd, positive, fmax(lo, best - 0.02), fmin(hi, best + 0.02), other);
}

static void identify_flow(const char *path, const log_data *log, const kernel *k,
                          const known *kn, results *r)
{
    flow_data fd;
    const size_t n = log->n;
    double *pl = (double *)xmalloc(n * sizeof(double));
    double vep, ven = -0.02, max_ve = -(double)INFINITY, min_ve = (double)INFINITY;
    double c2;
    size_t i, turn, above = 0u, below = 0u;
    fit ft, gn;
    double *Jm;
    memset(&fd, 0, sizeof fd);
    fd.n = n;
    fd.h = k->half;
    fd.m = n - 2u * k->half;
    fd.k = k;
    fd.ve = log->col[COL_VE];
    fd.s = (double *)xmalloc(n * sizeof(double));
    fd.vel = (double *)xmalloc(n * sizeof(double));
    fd.dpl = (double *)xmalloc(n * sizeof(double));
    fd.tmp = (double *)xmalloc(n * sizeof(double));
    fd.fp = (double *)xmalloc(n * sizeof(double));
    fd.fn = (double *)xmalloc(n * sizeof(double));
    fd.ip = (double *)xmalloc(n * sizeof(double));
    fd.in = (double *)xmalloc(n * sizeof(double));
    fd.X = (double *)xmalloc(5u * fd.m * sizeof(double));
    fd.y = (double *)xmalloc(fd.m * sizeof(double));
    for (i = 0; i < n; ++i) {
        const double ve = fd.ve[i];
        pl[i] = log->col[COL_PA][i] - log->col[COL_PB][i];
        fd.s[i] = sqrt(fmax(kn->Ps - (ve > 0.0 ? pl[i] : ve < 0.0 ? -pl[i] : 0.0), 0.0));
        max_ve = fmax(max_ve, ve);
        min_ve = fmin(min_ve, ve);
    }
    convolve(k, k->g[1], log->col[COL_Y], n, fd.vel);
    convolve(k, k->g[1], pl, n, fd.dpl);
    fd.noise_var[0] = 0.0;
    fd.noise_var[1] = 0.0;
    fd.noise_var[2] = pow(noise_sigma(pl, n), 2.0) * kernel_power(k, k->g[1]);
    /* the edges: grid over the spool's range, then alternate refinements */
    vep = grid(&fd, true, 0.0, fmax(max_ve - 0.05, 0.02), ven);
    ven = grid(&fd, false, fmin(min_ve + 0.05, -0.02), 0.0, vep);
    for (turn = 0; turn < 2u; ++turn) {
        vep = golden(&fd, true, vep - 0.03, vep + 0.03, ven);
        ven = golden(&fd, false, ven - 0.03, ven + 0.03, vep);
    }
    for (i = 0; i < n; ++i) {
        above += fd.ve[i] > vep + 0.02 ? 1u : 0u;
        below += fd.ve[i] < ven - 0.02 ? 1u : 0u;
    }
    if (above < MIN_EDGE_SAMPLES) {
        refuse_count(path, "kqp (the spool 20 mV or more above the dead band)", above,
                     MIN_EDGE_SAMPLES);
    }
    if (below < MIN_EDGE_SAMPLES) {
        refuse_count(path, "kqn (the spool 20 mV or more below the dead band)", below,
                     MIN_EDGE_SAMPLES);
    }
    (void)flow_rss(&fd, vep, ven, &ft);
    c2 = ft.theta[2];
    r->beta.name = "beta";
    r->beta.value = -kn->V0 / (2.0 * kn->Ap * c2);
    r->kqp.name = "kqp";
    r->kqp.value = ft.theta[0] * kn->Ap;
    r->kqn.name = "kqn";
    r->kqn.value = ft.theta[1] * kn->Ap;
    r->vep.name = "vep";
    r->vep.value = vep;
    r->ven.name = "ven";
    r->ven.value = ven;
    set_submodel(&r->flow, "flow",
                 "y' = (kqp max(ve - vep, 0) s + kqn min(ve - ven, 0) s) / Ap - V0/(2 "
                 "beta Ap) P_L', s = sqrt(Ps - sgn(ve) P_L)",
                 fd.m, &ft, "m/s");
    /* Jacobian of the model in (beta, kqp, kqn, vep, ven): a Gauss-Newton fit of the residual
     * gives the covariance (its step is ~0 at the optimum) */
    flow_regressors(&fd, vep, ven, true);
    Jm = fd.X;
    for (i = 0; i < fd.m; ++i) {
        const size_t s = i + fd.h;
        fd.y[i] = fd.vel[s] - (ft.theta[0] * fd.fp[s] + ft.theta[1] * fd.fn[s] +
                               c2 * fd.dpl[s]);
        Jm[i] = kn->V0 / (2.0 * r->beta.value * r->beta.value * kn->Ap) * fd.dpl[s];
        Jm[fd.m + i] = fd.fp[s] / kn->Ap;
        Jm[2u * fd.m + i] = fd.fn[s] / kn->Ap;
        Jm[3u * fd.m + i] = -r->kqp.value / kn->Ap * fd.ip[s];
        Jm[4u * fd.m + i] = -r->kqn.value / kn->Ap * fd.in[s];
    }
    if (!lsq(Jm, fd.y, fd.m, 5u, 2u * fd.h, &gn)) {
        refuse_rank(path, "the flow model (dead band or flow gains)");
    }
    r->beta.se = sqrt(gn.cov[0]);
    r->kqp.se = sqrt(gn.cov[6]);
    r->kqn.se = sqrt(gn.cov[12]);
    r->vep.se = sqrt(gn.cov[18]);
    r->ven.se = sqrt(gn.cov[24]);
    check_rel(path, &r->beta);
    check_rel(path, &r->kqp);
    check_rel(path, &r->kqn);
    if (!(r->vep.se <= EDGE_SE_MAX_V)) {
        refuse_excitation(path, "vep", r->vep.value, r->vep.se);
    }
    if (!(r->ven.se <= EDGE_SE_MAX_V)) {
        refuse_excitation(path, "ven", r->ven.value, r->ven.se);
    }
    free(pl);
    free(fd.s);
    free(fd.vel);
    free(fd.dpl);
    free(fd.tmp);
    free(fd.fp);
    free(fd.fn);
    free(fd.ip);
    free(fd.in);
    free(fd.X);
    free(fd.y);
}

/* ------------------------------------------------------------------------------------------ */
/* Validation: the identified mechanics and flow driven by the measured spool over a window,
 * from the smoothed measured state at its start (output error, no correction on the way). */

typedef struct validation {
    double t0, t1;
    double rms_pl_Pa, rms_ydot_m_s; /* prediction errors */
    double std_pl_Pa, std_ydot_m_s; /* the measured signals' spread over the window */
} validation;

static void model_rhs(const results *r, const known *kn, double ve, const double x[2],
                      double dx[2])
{
    const double ydot = x[0], pl = x[1];
    const double s = sqrt(fmax(kn->Ps - (ve > 0.0 ? pl : -pl), 0.0));
    const double q = ve > r->vep.value   ? r->kqp.value * (ve - r->vep.value) * s
                     : ve < r->ven.value ? r->kqn.value * (ve - r->ven.value) * s
                                         : 0.0;
    /* friction sgn smoothed over 0.5 mm/s: stiction held without a stick state */
    const double fr = r->friction.value * tanh(ydot / 5e-4);
    dx[0] = (kn->Ap * pl - r->sigma.value * ydot - fr) / r->m.value;
    dx[1] = 2.0 * r->beta.value / kn->V0 * (-kn->Ap * ydot + q);
}

static void validate(const log_data *log, const kernel *k, const known *kn, const results *r,
                     validation *v, FILE *csv)
{
    const size_t n = log->n, h = k->half;
    double *pl = (double *)xmalloc(n * sizeof(double));
    double *plf = (double *)xmalloc(n * sizeof(double));
    double *vel = (double *)xmalloc(n * sizeof(double));
    double *vef = (double *)xmalloc(n * sizeof(double));
    const double t_first = log->col[COL_TIME][0];
    size_t i0, i1, i, count = 0u;
    double x[2], sum_pl = 0.0, sum_v = 0.0, m_pl = 0.0, m_v = 0.0, s_pl = 0.0, s_v = 0.0;
    const unsigned sub = 10u;
    for (i = 0; i < n; ++i) {
        pl[i] = log->col[COL_PA][i] - log->col[COL_PB][i];
    }
    convolve(k, k->g[0], pl, n, plf);
    convolve(k, k->g[1], log->col[COL_Y], n, vel);
    convolve(k, k->g[0], log->col[COL_VE], n, vef);
    i0 = (size_t)fmax((v->t0 - t_first) / log->dt, (double)h);
    i1 = (size_t)fmin((v->t1 - t_first) / log->dt, (double)(n - h - 2u));
    if (i1 <= i0 + 10u) {
        i0 = n / 2u;
        i1 = n / 2u + (size_t)(4.0 / log->dt);
        if (i1 + h + 2u > n) {
            i1 = n - h - 2u;
        }
    }
    v->t0 = log->col[COL_TIME][i0];
    v->t1 = log->col[COL_TIME][i1];
    x[0] = vel[i0];
    x[1] = plf[i0];
    if (csv != NULL) {
        fputs("time_s,pl_meas_Pa,pl_model_Pa,ydot_meas_m_s,ydot_model_m_s\n", csv);
    }
    for (i = i0; i <= i1; ++i) {
        unsigned j;
        const double epl = x[1] - plf[i], ev = x[0] - vel[i];
        if (csv != NULL) {
            fprintf(csv, "%.6f,%.6g,%.6g,%.6g,%.6g\n", log->col[COL_TIME][i], plf[i], x[1],
                    vel[i], x[0]);
        }
        sum_pl += epl * epl;
        sum_v += ev * ev;
        m_pl += plf[i];
        m_v += vel[i];
        s_pl += plf[i] * plf[i];
        s_v += vel[i] * vel[i];
        ++count;
        for (j = 0; j < sub; ++j) { /* RK4, the spool linear between samples */
            const double hs = log->dt / (double)sub;
            const double a = (double)j / (double)sub, b = ((double)j + 0.5) / (double)sub,
                         c = ((double)j + 1.0) / (double)sub;
            const double va = vef[i] + a * (vef[i + 1u] - vef[i]);
            const double vb = vef[i] + b * (vef[i + 1u] - vef[i]);
            const double vc = vef[i] + c * (vef[i + 1u] - vef[i]);
            double k1[2], k2[2], k3[2], k4[2], xt[2];
            size_t d;
            model_rhs(r, kn, va, x, k1);
            for (d = 0; d < 2u; ++d) xt[d] = x[d] + 0.5 * hs * k1[d];
            model_rhs(r, kn, vb, xt, k2);
            for (d = 0; d < 2u; ++d) xt[d] = x[d] + 0.5 * hs * k2[d];
            model_rhs(r, kn, vb, xt, k3);
            for (d = 0; d < 2u; ++d) xt[d] = x[d] + hs * k3[d];
            model_rhs(r, kn, vc, xt, k4);
            for (d = 0; d < 2u; ++d) {
                x[d] += hs / 6.0 * (k1[d] + 2.0 * k2[d] + 2.0 * k3[d] + k4[d]);
            }
        }
    }
    m_pl /= (double)count;
    m_v /= (double)count;
    v->rms_pl_Pa = sqrt(sum_pl / (double)count);
    v->rms_ydot_m_s = sqrt(sum_v / (double)count);
    v->std_pl_Pa = sqrt(fmax(s_pl / (double)count - m_pl * m_pl, 0.0));
    v->std_ydot_m_s = sqrt(fmax(s_v / (double)count - m_v * m_v, 0.0));
    free(pl);
    free(plf);
    free(vel);
    free(vef);
}

/* ------------------------------------------------------------------------------------------ */
/* Output */

/* The identified parameters in output order, with their C field names (sdre_model.h). */
static size_t identified_list(const results *r, const estimate **list, const char **field)
{
    const estimate *e[12];
    static const char *const names[12] = {
        "mass_kg",          "viscous_friction_Ns_m", "coulomb_friction_N",
        "bulk_modulus_Pa",  "flow_gain_pos",         "flow_gain_neg",
        "deadband_pos_V",   "deadband_neg_V",        "spool_bias_V",
        "valve_input_gain", "valve_natural_freq_rad_s", "valve_damping"};
    size_t i;
    e[0] = &r->m;
    e[1] = &r->sigma;
    e[2] = &r->Fc;
    e[3] = &r->beta;
    e[4] = &r->kqp;
    e[5] = &r->kqn;
    e[6] = &r->vep;
    e[7] = &r->ven;
    e[8] = &r->ve0;
    e[9] = &r->ke;
    e[10] = &r->wn;
    e[11] = &r->zeta;
    for (i = 0; i < 12u; ++i) {
        list[i] = e[i];
        field[i] = names[i];
    }
    return 12u;
}

static void print_params(FILE *f, const results *r)
{
    const estimate *list[12];
    const char *field[12];
    const size_t count = identified_list(r, list, field);
    size_t i;
    for (i = 0; i < count; ++i) {
        fprintf(f, "%s=%.9g\n", list[i]->name, list[i]->value);
    }
}

static void print_c(FILE *f, const char *path, const results *r, const known *kn)
{
    const estimate *list[12];
    const char *field[12];
    const size_t count = identified_list(r, list, field);
    size_t i;
    fprintf(f, "/* Model identified by sdre-identify from %s (docs/identification.md). */\n",
            path);
    fputs("static void identified_model(sdre_model_params *p)\n{\n", f);
    fputs("    sdre_model_params_default(p); /* dve */\n", f);
    for (i = 0; i < count; ++i) {
        fprintf(f, "    p->%s = %.9g; /* %s, standard error %.3g */\n", field[i], list[i]->value,
                list[i]->name, list[i]->se);
    }
    fprintf(f, "    p->piston_area_m2 = %.9g; /* Ap, known */\n", kn->Ap);
    fprintf(f, "    p->chamber_volume_m3 = %.9g; /* V0, known */\n", kn->V0);
    fprintf(f, "    p->supply_pressure_Pa = %.9g; /* Ps, known */\n", kn->Ps);
    fprintf(f, "    p->guide_friction_coeff = %.9g; /* mu, known */\n", kn->mu);
    fprintf(f, "    p->guide_normal_load_N = %.9g; /* N, known */\n", kn->N);
    fputs("}\n", f);
}

static void json_estimate(FILE *f, const estimate *e, const char *group, bool last)
{
    fprintf(f, "    \"%s\": {\"value\": %.9g, \"standard_error\": %.6g, \"submodel\": \"%s\"}%s\n",
            e->name, e->value, e->se, group, last ? "" : ",");
}

static void json_submodel(FILE *f, const submodel *s, bool last)
{
    fprintf(f,
            "    \"%s\": {\"equation\": \"%s\", \"samples\": %zu, \"rms_residual\": %.6g, "
            "\"residual_unit\": \"%s\", \"r2\": %.9g}%s\n",
            s->name, s->equation, s->samples, s->rms_residual, s->residual_unit, s->r2,
            last ? "" : ",");
}

static void print_json(FILE *f, const char *path, const log_data *log, double sigma_t,
                       double flow_sigma_t, const known *kn, const results *r, const validation *v)
{
    fputs("{\n", f);
    fprintf(f, "  \"log\": \"%s\",\n  \"rows\": %zu,\n  \"sample_period_s\": %.9g,\n", path,
            log->n, log->dt);
    fprintf(f, "  \"smoothing_sigma_s\": %.6g,\n  \"flow_smoothing_sigma_s\": %.6g,\n", sigma_t,
            flow_sigma_t);
    fprintf(f,
            "  \"known\": {\"Ap\": %.9g, \"V0\": %.9g, \"Ps\": %.9g, \"mu\": %.9g, \"N\": "
            "%.9g},\n",
            kn->Ap, kn->V0, kn->Ps, kn->mu, kn->N);
    fputs("  \"estimates\": {\n", f);
    json_estimate(f, &r->ke, "valve", false);
    json_estimate(f, &r->ve0, "valve", false);
    json_estimate(f, &r->wn, "valve", false);
    json_estimate(f, &r->zeta, "valve", false);
    json_estimate(f, &r->m, "force_balance", false);
    json_estimate(f, &r->sigma, "force_balance", false);
    json_estimate(f, &r->friction, "force_balance", false);
    json_estimate(f, &r->Fc, "force_balance", false);
    json_estimate(f, &r->beta, "flow", false);
    json_estimate(f, &r->kqp, "flow", false);
    json_estimate(f, &r->kqn, "flow", false);
    json_estimate(f, &r->vep, "flow", false);
    json_estimate(f, &r->ven, "flow", true);
    fputs("  },\n  \"submodels\": {\n", f);
    json_submodel(f, &r->valve, false);
    json_submodel(f, &r->force, false);
    json_submodel(f, &r->flow, true);
    fputs("  },\n", f);
    fprintf(f,
            "  \"validation\": {\"start_s\": %.6f, \"end_s\": %.6f, \"rms_error_pl_Pa\": %.6g, "
            "\"std_pl_Pa\": %.6g, \"rms_error_ydot_m_s\": %.6g, \"std_ydot_m_s\": %.6g}\n",
            v->t0, v->t1, v->rms_pl_Pa, v->std_pl_Pa, v->rms_ydot_m_s, v->std_ydot_m_s);
    fputs("}\n", f);
}

static void usage(FILE *f)
{
    fputs("usage: sdre-identify LOG.csv [options]\n"
          "The actuator model's parameters from a commissioning log (sdre-sil --scenario\n"
          "identification --log, or the DS1103 program's log): measured columns time_s,\n"
          "y_meas_m, pa_meas_Pa, pb_meas_Pa, ve_meas_V and u_V, uniformly sampled.\n"
          "Prints NAME=VALUE lines (sdre-sil --model-params FILE reads them).\n"
          "  --format params|c|json  standard output: NAME=VALUE lines (default), a C\n"
          "                          initialiser for a board's program, or the report\n"
          "  --report FILE.json      the report: estimates, standard errors, fit residuals\n"
          "  --fit FILE.csv          measured vs model-predicted P_L and ydot over the\n"
          "                          validation window\n"
          "  --validate T0:T1        the validation window (s; default 16:20, the first\n"
          "                          chirp of the default profile)\n"
          "  --smoothing S           the Gaussian smoothing's standard deviation for the\n"
          "                          valve and the force balance (s, default 0.005)\n"
          "  --flow-smoothing S      the same for the flow model (s, default 0.02)\n"
          "  --known NAME=VALUE      a known parameter: Ap, V0, Ps, mu, N (default: the\n"
          "                          paper's)\n"
          "  --version               print 'sdre-identify VERSION' and exit\n"
          "Exit status: 0 identified; 1 a file could not be written; 2 a bad log (missing\n"
          "column, non-monotonic time, NaN, too few rows, too little excitation) or bad\n"
          "options, with a message naming the problem.\n",
          f);
}

static void bad_option(const char *what, const char *value)
{
    fprintf(stderr, "sdre-identify: %s '%s' (see --help)\n", what, value);
    exit(EXIT_BAD_INPUT);
}

/* The log's columns and the two kernels, freed before main returns. */
static void release(log_data *log, kernel *k, kernel *k_flow)
{
    size_t c, d;
    for (c = 0; c < COL_COUNT; ++c) {
        free(log->col[c]);
    }
    for (d = 0; d < 3; ++d) {
        free(k->g[d]);
        free(k_flow->g[d]);
    }
    free(k->zoh);
    free(k_flow->zoh);
}

int main(int argc, char **argv)
{
    const char *path = NULL, *report = NULL, *fit_path = NULL, *format = "params";
    double sigma_t = 0.005;
    /* the flow's compressibility term is a few per cent of the flow and its regressor P_L' the
     * noisiest: a wider kernel keeps its noise compensation small (docs/identification.md) */
    double flow_sigma_t = 0.02;
    kernel k_flow;
    sdre_model_params known_params;
    known kn;
    log_data log;
    kernel k;
    results r;
    validation v;
    int i;
    FILE *csv = NULL;
    sdre_model_params_default(&known_params);
    v.t0 = 16.0;
    v.t1 = 20.0;
    for (i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const char *val = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        }
        if (strcmp(a, "--version") == 0) {
            printf("sdre-identify %s\n", SDRE_VERSION_STRING);
            return 0;
        }
        if (a[0] != '-' || a[1] != '-') {
            if (path != NULL) {
                bad_option("a second log", a);
            }
            path = a;
            continue;
        }
        if (val == NULL) {
            bad_option("missing value for", a);
        }
        ++i;
        if (strcmp(a, "--format") == 0) {
            if (strcmp(val, "params") != 0 && strcmp(val, "c") != 0 && strcmp(val, "json") != 0) {
                bad_option("unknown format", val);
            }
            format = val;
        } else if (strcmp(a, "--report") == 0) {
            report = val;
        } else if (strcmp(a, "--fit") == 0) {
            fit_path = val;
        } else if (strcmp(a, "--validate") == 0) {
            if (sscanf(val, "%lf:%lf", &v.t0, &v.t1) != 2 || !(v.t1 > v.t0)) {
                bad_option("bad window (T0:T1, T1 > T0)", val);
            }
        } else if (strcmp(a, "--smoothing") == 0) {
            if (!sdre_csv_parse_double(val, &sigma_t) || !(sigma_t > 0.0) || !isfinite(sigma_t)) {
                bad_option("bad smoothing", val);
            }
        } else if (strcmp(a, "--flow-smoothing") == 0) {
            if (!sdre_csv_parse_double(val, &flow_sigma_t) || !(flow_sigma_t > 0.0) ||
                !isfinite(flow_sigma_t)) {
                bad_option("bad flow smoothing", val);
            }
        } else if (strcmp(a, "--known") == 0) {
            const char *eq = strchr(val, '=');
            const size_t len = eq != NULL ? (size_t)(eq - val) : 0u;
            const bool allowed = eq != NULL && ((len == 2u && (strncmp(val, "Ap", 2) == 0 ||
                                                              strncmp(val, "V0", 2) == 0 ||
                                                              strncmp(val, "Ps", 2) == 0 ||
                                                              strncmp(val, "mu", 2) == 0)) ||
                                                (len == 1u && val[0] == 'N'));
            if (!allowed || sdre_cli_set_model_param(&known_params, val) != SDRE_CLI_PARAM_SET) {
                bad_option("bad known parameter (Ap, V0, Ps, mu or N =VALUE)", val);
            }
        } else {
            bad_option("unknown option", a);
        }
    }
    if (path == NULL) {
        usage(stderr);
        return EXIT_BAD_INPUT;
    }
    kn.Ap = known_params.piston_area_m2;
    kn.V0 = known_params.chamber_volume_m3;
    kn.Ps = known_params.supply_pressure_Pa;
    kn.mu = known_params.guide_friction_coeff;
    kn.N = known_params.guide_normal_load_N;
    if (!(kn.Ap > 0.0) || !(kn.V0 > 0.0) || !(kn.Ps > 0.0) || !(kn.mu >= 0.0) || !(kn.N >= 0.0)) {
        bad_option("known parameters not physical", "Ap, V0, Ps > 0; mu, N >= 0");
    }

    read_log(path, &log);
    if (sigma_t < log.dt || sigma_t * 2.0 * KERNEL_SIGMAS > 0.05 * (double)log.n * log.dt ||
        flow_sigma_t < log.dt ||
        flow_sigma_t * 2.0 * KERNEL_SIGMAS > 0.05 * (double)log.n * log.dt) {
        char text[96];
        snprintf(text, sizeof text, "%g s and %g s (sample period %g s)", sigma_t, flow_sigma_t,
                 log.dt);
        bad_option("smoothing outside one sample period .. 1/40 of the log", text);
    }
    memset(&r, 0, sizeof r);
    kernel_make(&k, sigma_t, log.dt);
    identify_valve(path, &log, &k, &r);
    identify_force(path, &log, &k, &kn, &r);
    kernel_make(&k_flow, flow_sigma_t, log.dt);
    identify_flow(path, &log, &k_flow, &kn, &r);

    if (fit_path != NULL) {
        csv = fopen(fit_path, "w");
        if (csv == NULL) {
            fprintf(stderr, "sdre-identify: cannot write %s: %s\n", fit_path, strerror(errno));
            release(&log, &k, &k_flow);
            return 1;
        }
    }
    validate(&log, &k, &kn, &r, &v, csv);
    if (csv != NULL && fclose(csv) != 0) {
        fprintf(stderr, "sdre-identify: write error on %s\n", fit_path);
        release(&log, &k, &k_flow);
        return 1;
    }
    if (report != NULL) {
        FILE *f = fopen(report, "w");
        if (f == NULL) {
            fprintf(stderr, "sdre-identify: cannot write %s: %s\n", report, strerror(errno));
            release(&log, &k, &k_flow);
            return 1;
        }
        print_json(f, path, &log, sigma_t, flow_sigma_t, &kn, &r, &v);
        if (fclose(f) != 0) {
            fprintf(stderr, "sdre-identify: write error on %s\n", report);
            release(&log, &k, &k_flow);
            return 1;
        }
    }
    if (strcmp(format, "c") == 0) {
        print_c(stdout, path, &r, &kn);
    } else if (strcmp(format, "json") == 0) {
        print_json(stdout, path, &log, sigma_t, flow_sigma_t, &kn, &r, &v);
    } else {
        print_params(stdout, &r);
    }
    release(&log, &k, &k_flow);
    return 0;
}
