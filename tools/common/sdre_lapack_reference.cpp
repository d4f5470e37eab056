/**
 * @file sdre_lapack_reference.cpp
 * @brief LAPACK Schur method and eigenvalue route (see sdre_lapack_reference.hpp).
 */
#include "sdre_lapack_reference.hpp"

#include <cmath>
#include <cstdlib>
#include <lapacke.h>
#include <utility>

#if defined(__GLIBC__)
#include <dlfcn.h>
#include <link.h>
#endif

namespace sdre_reference {

namespace {

constexpr int kWork = 64 * kMaxH;  // comfortably above dgees/dgeev optimum for n <= 16

lapack_logical select_open_left_half_plane(const double *re, const double *im)
{
    (void)im;
    return *re < 0.0 ? 1 : 0;
}

bool clearly_off_axis(double re, double im)
{
    return std::fabs(re) > kImagAxisMargin * std::hypot(re, im);
}

}  // namespace

const char *outcome_name(Outcome o)
{
    switch (o) {
    case Outcome::ok: return "ok";
    case Outcome::not_stabilizable: return "not_stabilizable";
    case Outcome::failure: return "failure";
    }
    return "unknown";
}

void build_hamiltonian_colmajor(int n, const double *A, const double *B, const double *Q,
                                double r, double *H)
{
    const int m = 2 * n;
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            H[i + j * m] = A[i * n + j];                 // A
            H[i + (j + n) * m] = -B[i] * B[j] / r;       // -B B'/r
            H[(i + n) + j * m] = -Q[i * n + j];          // -Q
            H[(i + n) + (j + n) * m] = -A[j * n + i];    // -A'
        }
    }
}

Outcome schur_lqr(int n, const double *A, const double *B, const double *Q, double r, double *K,
                  double *P, SchurFactors *factors)
{
    if (n < 1 || n > kMaxN || !(r > 0.0)) {
        return Outcome::failure;
    }
    const int m = 2 * n;
    double H[kMaxH * kMaxH];
    double Z[kMaxH * kMaxH];
    double wr[kMaxH], wi[kMaxH], scale[kMaxH];
    double work[kWork];
    lapack_logical bwork[kMaxH];
    lapack_int ilo = 0, ihi = 0, sdim = 0;

    build_hamiltonian_colmajor(n, A, B, Q, r, H);
    if (LAPACKE_dgebal_work(LAPACK_COL_MAJOR, 'B', m, H, m, &ilo, &ihi, scale) != 0) {
        return Outcome::failure;
    }
    if (factors != nullptr) {
        double norm2 = 0.0;
        for (int i = 0; i < m * m; ++i) {
            norm2 += H[i] * H[i];
            factors->balancing[i] = (i % m == i / m) ? 1.0 : 0.0;
        }
        factors->balanced_norm_fro = std::sqrt(norm2);
        // dgebak applied to the identity gives T itself.
        if (LAPACKE_dgebak_work(LAPACK_COL_MAJOR, 'B', 'R', m, ilo, ihi, scale, m,
                                factors->balancing, m) != 0) {
            return Outcome::failure;
        }
    }
    lapack_int info = LAPACKE_dgees_work(LAPACK_COL_MAJOR, 'V', 'S', select_open_left_half_plane,
                                         m, H, m, &sdim, wr, wi, Z, m, work, kWork, bwork);
    if (info != 0) {
        return Outcome::failure;  // no convergence, or reordering failed (info = m + 1, m + 2)
    }
    for (int i = 0; i < m; ++i) {
        if (!clearly_off_axis(wr[i], wi[i])) {
            return Outcome::not_stabilizable;
        }
    }
    if (sdim != n) {
        return Outcome::not_stabilizable;
    }
    // Undo the balancing on the stable invariant subspace basis [U11; U21] (first n columns).
    if (LAPACKE_dgebak_work(LAPACK_COL_MAJOR, 'B', 'R', m, ilo, ihi, scale, n, Z, m) != 0) {
        return Outcome::failure;
    }
    // P U11 = U21  <=>  U11' P' = U21'.
    double M[kMaxN * kMaxN], X[kMaxN * kMaxN];
    lapack_int ipiv[kMaxN];
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            M[i + j * n] = Z[j + i * m];         // U11'(i, j) = U11(j, i)
            X[i + j * n] = Z[(j + n) + i * m];   // U21'(i, j) = U21(j, i)
        }
    }
    if (factors != nullptr) {
        for (int i = 0; i < n; ++i) {
            for (int j = 0; j < n; ++j) {
                factors->u11[i + j * n] = Z[i + j * m];
            }
        }
    }
    if (LAPACKE_dgesv_work(LAPACK_COL_MAJOR, n, n, M, n, ipiv, X, n) != 0) {
        return Outcome::not_stabilizable;  // U11 singular: no stabilizing solution
    }
    // X = P' (column-major), i.e. P(i, j) = X(j, i) = X[j + i n].
    for (int j = 0; j < n; ++j) {
        double s = 0.0;
        for (int i = 0; i < n; ++i) {
            s += B[i] * X[j + i * n];  // (B' P)_j = sum_i B_i P(i, j)
        }
        K[j] = s / r;
    }
    if (P != nullptr) {
        for (int i = 0; i < n; ++i) {
            for (int j = 0; j < n; ++j) {
                P[i * n + j] = X[j + i * n];
            }
        }
    }
    for (int j = 0; j < n; ++j) {
        if (!std::isfinite(K[j])) {
            return Outcome::not_stabilizable;
        }
    }
    return Outcome::ok;
}

Outcome hamiltonian_eigenvalues_dgeev(int n, const double *A, const double *B, const double *Q,
                                      double r, std::complex<double> *eig)
{
    if (n < 1 || n > kMaxN || !(r > 0.0)) {
        return Outcome::failure;
    }
    const int m = 2 * n;
    double H[kMaxH * kMaxH];
    double wr[kMaxH], wi[kMaxH];
    double work[kWork];
    build_hamiltonian_colmajor(n, A, B, Q, r, H);
    lapack_int info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'N', m, H, m, wr, wi, nullptr, 1,
                                         nullptr, 1, work, kWork);
    if (info != 0) {
        return Outcome::failure;
    }
    for (int i = 0; i < m; ++i) {
        eig[i] = std::complex<double>(wr[i], wi[i]);
    }
    return Outcome::ok;
}

Outcome select_stable(int n, const std::complex<double> *eig2n, std::complex<double> *stable)
{
    int count = 0;
    for (int i = 0; i < 2 * n; ++i) {
        const double re = eig2n[i].real();
        const double im = eig2n[i].imag();
        if (!clearly_off_axis(re, im)) {
            return Outcome::not_stabilizable;
        }
        if (re < 0.0) {
            if (count >= n) {
                return Outcome::not_stabilizable;
            }
            stable[count++] = eig2n[i];
        }
    }
    if (count != n) {
        return Outcome::not_stabilizable;
    }
    // dgeev returns pairs adjacent with the positive imaginary part first; keep that, and make
    // sure of it for inputs from elsewhere.
    for (int i = 0; i + 1 < n; ++i) {
        if (stable[i].imag() != 0.0 && stable[i + 1] == std::conj(stable[i])) {
            if (stable[i].imag() < 0.0) {
                std::swap(stable[i], stable[i + 1]);
            }
            ++i;
        }
    }
    return Outcome::ok;
}

#if defined(__GLIBC__)
namespace {

// The link map of the object that defines the symbol at addr.
const link_map *owner_of(const void *addr)
{
    Dl_info info;
    void *map = nullptr;
    if (addr == nullptr || dladdr1(addr, &info, &map, RTLD_DL_LINKMAP) == 0) {
        return nullptr;
    }
    return static_cast<const link_map *>(map);
}

struct Marker {
    const char *symbol;
    const char *implementation;
};

constexpr Marker kMarkers[] = {
    {"openblas_get_config", "openblas"},
    {"mkl_get_version_string", "mkl"},
    {"bli_info_get_version_str", "blis"},
    {"ATL_buildinfo", "atlas"},
};

// The marker that the already loaded object `name` defines itself (not through its own
// dependencies, which dlsym on a handle would also search), or nullptr.
const Marker *marker_defined_by(const char *name, std::string *detail)
{
    void *handle = dlopen(name, RTLD_LAZY | RTLD_NOLOAD);
    if (handle == nullptr) {
        return nullptr;
    }
    link_map *self = nullptr;
    const Marker *found = nullptr;
    if (dlinfo(handle, RTLD_DI_LINKMAP, &self) == 0) {
        for (const Marker &m : kMarkers) {
            void *p = dlsym(handle, m.symbol);
            if (p != nullptr && owner_of(p) == self) {
                found = &m;
                if (std::string(m.symbol) == "openblas_get_config") {
                    using Config = const char *(*)();
                    const char *c = reinterpret_cast<Config>(p)();
                    *detail = c != nullptr ? c : "";
                }
                break;
            }
        }
    }
    dlclose(handle);
    return found;
}

}  // namespace
#endif

LoadedLibrary loaded_library_of(const char *symbol)
{
    LoadedLibrary out;
    out.symbol = symbol;
    out.implementation = "unknown";
#if defined(__GLIBC__)
    const link_map *lm = owner_of(dlsym(RTLD_DEFAULT, symbol));
    if (lm == nullptr || lm->l_name == nullptr || lm->l_name[0] == '\0') {
        return out;
    }
    out.path = lm->l_name;
    if (char *real = realpath(lm->l_name, nullptr)) {
        out.real_path = real;
        std::free(real);
    }
    // An optimized LAPACK or BLAS either defines its version symbol itself or is a thin
    // library linked directly to the one that does (Debian's openblas-pthread/liblapack.so.3
    // links libopenblas.so.0). Netlib's liblapack.so.3 links libblas.so.3, which may be
    // OpenBLAS's: hence direct dependencies only, each checked for its own definitions.
    const Marker *m = marker_defined_by(lm->l_name, &out.detail);
    const char *strtab = nullptr;
    for (const ElfW(Dyn) *d = lm->l_ld; m == nullptr && d->d_tag != DT_NULL; ++d) {
        if (d->d_tag == DT_STRTAB) {
            ElfW(Addr) a = d->d_un.d_ptr;
            if (a < lm->l_addr) {
                a += lm->l_addr;  // not relocated in place on this platform
            }
            strtab = reinterpret_cast<const char *>(a);
        }
    }
    for (const ElfW(Dyn) *d = lm->l_ld; m == nullptr && strtab != nullptr && d->d_tag != DT_NULL;
         ++d) {
        if (d->d_tag == DT_NEEDED) {
            m = marker_defined_by(strtab + d->d_un.d_val, &out.detail);
        }
    }
    out.implementation = m != nullptr ? m->implementation : "reference";
#endif
    return out;
}

}  // namespace sdre_reference
