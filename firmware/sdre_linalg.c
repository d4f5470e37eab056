/* Dense eigenvalue kernels: radix-2 balancing, Householder Hessenberg reduction, Francis
 * double-shift QR (after EISPACK balanc/orthes/hqr). Row-major, leading dimension ld. */
#include "sdre_linalg.h"
#include "sdre_sqrt.h"

#include <float.h>
#include <math.h>

#define BALANCE_MAX_SWEEPS 64u /* each sweep changes scales by powers of 2; far more than needed */
#define BALANCE_FACTOR 0.95    /* scale only when the row+column norm drops by 5 % (dgebal) */

void sdre_balance(size_t n, size_t ld, double *a, double *scale)
{
    unsigned sweep;
    size_t i, j;

    for (i = 0; i < n; ++i) {
        scale[i] = 1.0;
    }
    /* LAPACK 3.5+ dgebal scaling: 2-norms of the whole row and column (diagonal included),
     * radix 2, accept a scale only when the row+column sum drops below 95 %. */
    for (sweep = 0; sweep < BALANCE_MAX_SWEEPS; ++sweep) {
        bool changed = false;
        for (i = 0; i < n; ++i) {
            double c = 0.0, r = 0.0, f = 1.0, g, s;
            unsigned guard;
            for (j = 0; j < n; ++j) {
                c += a[j * ld + i] * a[j * ld + i];
                r += a[i * ld + j] * a[i * ld + j];
            }
            c = sdre_sqrt(c);
            r = sdre_sqrt(r);
            if (c == 0.0 || r == 0.0) {
                continue; /* isolated row or column: nothing to balance against */
            }
            s = c + r;
            g = r / 2.0;
            /* The guards only bound the loops: finite norms are within 2^2100 of each other
             * and each pass closes the gap by 4, so at most about 525 passes. */
            for (guard = 0; c < g && guard < 1024u; ++guard) { /* GCOVR_EXCL_BR_LINE */
                f *= 2.0;
                c *= 2.0;
                r /= 2.0;
                g /= 2.0;
            }
            g = c / 2.0;
            for (guard = 0; g >= r && guard < 1024u; ++guard) { /* GCOVR_EXCL_BR_LINE */
                f /= 2.0;
                c /= 2.0;
                g /= 2.0;
                r *= 2.0;
            }
            if (c + r < BALANCE_FACTOR * s) {
                scale[i] *= f;
                for (j = 0; j < n; ++j) {
                    a[i * ld + j] /= f; /* row i of D^-1 A */
                }
                for (j = 0; j < n; ++j) {
                    a[j * ld + i] *= f; /* column i of A D */
                }
                changed = true;
            }
        }
        if (!changed) {
            break;
        }
    }
}

void sdre_hessenberg(size_t n, size_t ld, double *a)
{
    size_t k, i, j;
    if (n < 3u) {
        return;
    }
    for (k = 0; k + 2u < n; ++k) {
        double v[SDRE_LINALG_MAX_N];
        double alpha = 0.0, norm, vnorm2 = 0.0, scale = 0.0;
        for (i = k + 1u; i < n; ++i) {
            scale += fabs(a[i * ld + k]);
        }
        if (scale == 0.0) {
            continue;
        }
        for (i = k + 1u; i < n; ++i) {
            v[i] = a[i * ld + k] / scale;
            alpha += v[i] * v[i];
        }
        norm = sdre_sqrt(alpha);
        if (v[k + 1u] < 0.0) {
            norm = -norm;
        }
        v[k + 1u] += norm; /* v = x + sign(x1) |x| e1: no cancellation */
        for (i = k + 1u; i < n; ++i) {
            vnorm2 += v[i] * v[i];
        }
        /* A <- (I - 2 v v^T / v^T v) A (I - 2 v v^T / v^T v) */
        for (j = 0; j < n; ++j) {
            double dot = 0.0;
            for (i = k + 1u; i < n; ++i) {
                dot += v[i] * a[i * ld + j];
            }
            dot *= 2.0 / vnorm2;
            for (i = k + 1u; i < n; ++i) {
                a[i * ld + j] -= dot * v[i];
            }
        }
        for (i = 0; i < n; ++i) {
            double dot = 0.0;
            for (j = k + 1u; j < n; ++j) {
                dot += a[i * ld + j] * v[j];
            }
            dot *= 2.0 / vnorm2;
            for (j = k + 1u; j < n; ++j) {
                a[i * ld + j] -= dot * v[j];
            }
        }
        a[(k + 1u) * ld + k] = -norm * scale;
        for (i = k + 2u; i < n; ++i) {
            a[i * ld + k] = 0.0;
        }
    }
}

static double sign_of(double magnitude, double sign_source)
{
    return sign_source >= 0.0 ? fabs(magnitude) : -fabs(magnitude);
}

/* 1-based element access keeps the transcription of the classic algorithm readable. */
#define H(i, j) h[((i) - 1u) * ld + ((j) - 1u)]

sdre_status sdre_hqr(size_t n, size_t ld, double *h, sdre_complex *eig)
{
    double wr[SDRE_LINALG_MAX_N + 1], wi[SDRE_LINALG_MAX_N + 1];
    size_t nn, m, l, k, j, i, mmin;
    unsigned total = 0;
    /* dlahqr's budget: 30 sweeps per row, at least 300 */
    const unsigned total_cap = SDRE_QR_ITERATIONS_PER_EIGENVALUE * (unsigned)(n > 10u ? n : 10u);
    double anorm = 0.0, t = 0.0;
    double p = 0.0, q = 0.0, r = 0.0, s, w, x, y, z, u, v;

    if (h == NULL || eig == NULL || n == 0u || n > SDRE_LINALG_MAX_N || ld < n) {
        return SDRE_INVALID_INPUT;
    }
    for (i = 1; i <= n; ++i) {
        for (j = (i > 1u ? i - 1u : 1u); j <= n; ++j) {
            if (!isfinite(H(i, j))) {
                return SDRE_INVALID_INPUT;
            }
            anorm += fabs(H(i, j));
        }
    }
    nn = n;
    while (nn >= 1u) {
        unsigned its = 0;
        for (;;) {
            /* Look for a single small subdiagonal element. */
            for (l = nn; l >= 2u; --l) {
                s = fabs(H(l - 1u, l - 1u)) + fabs(H(l, l));
                if (s == 0.0) {
                    s = anorm;
                }
                if (fabs(H(l, l - 1u)) <= DBL_EPSILON * s) {
                    /* Ahues-Tisseur test (LAPACK dlahqr): deflate only when the neglected
                     * coupling is also small against the local eigenvalue gap. The plain test
                     * costs small eigenvalues their relative accuracy, and the Hamiltonian's
                     * near-zero pair at the dead-band edge is exactly such a case. */
                    const double hl = fabs(H(l, l - 1u)), hu = fabs(H(l - 1u, l));
                    const double ab = fmax(hl, hu), ba = fmin(hl, hu);
                    const double gap = fabs(H(l - 1u, l - 1u) - H(l, l));
                    const double aa = fmax(fabs(H(l, l)), gap), bb = fmin(fabs(H(l, l)), gap);
                    const double sum = aa + ab;
                    if (hl == 0.0 || ba * (ab / sum) <= fmax(DBL_MIN, DBL_EPSILON * (bb * (aa / sum)))) {
                        H(l, l - 1u) = 0.0;
                        break;
                    }
                }
            }
            x = H(nn, nn);
            if (l == nn) { /* one root found */
                wr[nn] = x + t;
                wi[nn] = 0.0;
                --nn;
                break;
            }
            y = H(nn - 1u, nn - 1u);
            w = H(nn, nn - 1u) * H(nn - 1u, nn);
            if (l == nn - 1u) { /* two roots found */
                p = 0.5 * (y - x);
                q = p * p + w;
                z = sdre_sqrt(fabs(q));
                x += t;
                if (q >= 0.0) {
                    z = p + sign_of(z, p);
                    wr[nn - 1u] = x + z;
                    wr[nn] = x + z;
                    if (z != 0.0) {
                        wr[nn] = x - w / z;
                    }
                    wi[nn - 1u] = 0.0;
                    wi[nn] = 0.0;
                } else {
                    wr[nn - 1u] = x + p;
                    wr[nn] = x + p;
                    wi[nn - 1u] = z;
                    wi[nn] = -z;
                }
                /* l == nn - 1 and l >= 1 here, so nn >= 2: the first branch is not reached. */
                if (nn < 2u) { /* GCOVR_EXCL_BR_LINE */
                    nn = 0;  /* GCOVR_EXCL_LINE */
                } else {
                    nn -= 2u;
                }
                break;
            }
            if (total >= total_cap) {
                return SDRE_NO_CONVERGENCE;
            }
            if (its > 0u && its % 10u == 0u) { /* exceptional shift, as dlahqr every 10 */
                t += x;
                for (i = 1; i <= nn; ++i) {
                    H(i, i) -= x;
                }
                s = fabs(H(nn, nn - 1u)) + fabs(H(nn - 1u, nn - 2u));
                x = 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            }
            ++its;
            ++total;
            /* Form shift and look for two consecutive small subdiagonal elements. */
            for (m = nn - 2u; m >= l; --m) {
                z = H(m, m);
                r = x - z;
                s = y - z;
                p = (r * s - w) / H(m + 1u, m) + H(m, m + 1u);
                q = H(m + 1u, m + 1u) - z - r - s;
                r = H(m + 2u, m + 1u);
                s = fabs(p) + fabs(q) + fabs(r);
                p /= s;
                q /= s;
                r /= s;
                if (m == l) {
                    break;
                }
                u = fabs(H(m, m - 1u)) * (fabs(q) + fabs(r));
                v = fabs(p) * (fabs(H(m - 1u, m - 1u)) + fabs(z) + fabs(H(m + 1u, m + 1u)));
                if (u <= DBL_EPSILON * v) {
                    break;
                }
            }
            for (i = m + 2u; i <= nn; ++i) {
                H(i, i - 2u) = 0.0;
                if (i != m + 2u) {
                    H(i, i - 3u) = 0.0;
                }
            }
            /* Double QR step on rows l..nn and columns m..nn. */
            for (k = m; k <= nn - 1u; ++k) {
                if (k != m) {
                    p = H(k, k - 1u);
                    q = H(k + 1u, k - 1u);
                    r = 0.0;
                    if (k != nn - 1u) {
                        r = H(k + 2u, k - 1u);
                    }
                    x = fabs(p) + fabs(q) + fabs(r);
                    if (x != 0.0) {
                        p /= x;
                        q /= x;
                        r /= x;
                    }
                }
                s = sign_of(sdre_sqrt(p * p + q * q + r * r), p);
                if (s != 0.0) {
                    if (k == m) {
                        if (l != m) {
                            H(k, k - 1u) = -H(k, k - 1u);
                        }
                    } else {
                        H(k, k - 1u) = -s * x;
                    }
                    p += s;
                    x = p / s;
                    y = q / s;
                    z = r / s;
                    q /= p;
                    r /= p;
                    for (j = k; j <= nn; ++j) {
                        p = H(k, j) + q * H(k + 1u, j);
                        if (k != nn - 1u) {
                            p += r * H(k + 2u, j);
                            H(k + 2u, j) -= p * z;
                        }
                        H(k + 1u, j) -= p * y;
                        H(k, j) -= p * x;
                    }
                    mmin = nn < k + 3u ? nn : k + 3u;
                    for (i = l; i <= mmin; ++i) {
                        p = x * H(i, k) + y * H(i, k + 1u);
                        if (k != nn - 1u) {
                            p += z * H(i, k + 2u);
                            H(i, k + 2u) -= p * r;
                        }
                        H(i, k + 1u) -= p * q;
                        H(i, k) -= p;
                    }
                }
            }
        }
    }
    for (i = 1; i <= n; ++i) {
        eig[i - 1u].re = wr[i];
        eig[i - 1u].im = wi[i];
        if (!isfinite(wr[i]) || !isfinite(wi[i])) {
            return SDRE_NO_CONVERGENCE;
        }
    }
    return SDRE_OK;
}
