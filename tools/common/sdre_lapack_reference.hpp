/**
 * @file sdre_lapack_reference.hpp
 * @brief LAPACK solutions of the single-input LQR/SDRE problem, the double-precision yardsticks
 *        of the harness and of sdre-bench (host only).
 *
 *   Schur method: H = [A, -B B'/r; -Q, -A'], dgebal (permute and scale), dgees with the stable
 *   eigenvalues ordered first (select callback), dgebak on the first n Schur vectors
 *   [U11; U21], P = U21 U11^-1 (dgesv), K = B' P / r.
 *   Eigenvalue route: dgeev on H (balances internally), the n stable eigenvalues, then any
 *   pole placement.
 *
 * Column-major work arrays of fixed size: no allocation per call, so calls can be timed.
 */
#ifndef SDRE_LAPACK_REFERENCE_HPP
#define SDRE_LAPACK_REFERENCE_HPP

#include <complex>
#include <cstddef>
#include <string>

namespace sdre_reference {

constexpr int kMaxN = 8;           ///< largest state dimension
constexpr int kMaxH = 2 * kMaxN;   ///< largest Hamiltonian order

/** Outcome of a reference solve. */
enum class Outcome {
    ok,                ///< solution computed
    not_stabilizable,  ///< not n eigenvalues of H clearly stable, or U11 singular
    failure            ///< LAPACK reported an error (no convergence, reordering failed)
};

const char *outcome_name(Outcome o);

/** Eigenvalues with |Re| <= kImagAxisMargin |lambda| count as on the imaginary axis. */
constexpr double kImagAxisMargin = 1e-10;

/** What an error analysis of schur_lqr() needs besides K and P. */
struct SchurFactors {
    /** T, 2n x 2n column-major (leading dimension 2n): dgees worked on T^-1 H T (dgebal 'B',
     *  a permutation times a power-of-two diagonal, so exact). */
    double balancing[kMaxH * kMaxH];
    double balanced_norm_fro;  ///< ||T^-1 H T||_F
    /** U11, n x n column-major (leading dimension n), of the stable basis [U11; U21] = T Z1
     *  (Z1: the first n Schur vectors); P solves P U11 = U21. */
    double u11[kMaxN * kMaxN];
};

/**
 * @brief Schur-method LQR gain.
 * @param A n x n row-major; @param B n; @param Q n x n row-major; @param r > 0.
 * @param[out] K n entries (u = -K x); @param[out] P n x n row-major (may be nullptr).
 * @param[out] factors balancing and U11 of the solve (may be nullptr); set when ok.
 */
Outcome schur_lqr(int n, const double *A, const double *B, const double *Q, double r, double *K,
                  double *P, SchurFactors *factors = nullptr);

/**
 * @brief All 2n eigenvalues of H by dgeev (eigenvalues only).
 * @return ok, or failure when dgeev did not converge.
 */
Outcome hamiltonian_eigenvalues_dgeev(int n, const double *A, const double *B, const double *Q,
                                      double r, std::complex<double> *eig);

/**
 * @brief The n stable eigenvalues among 2n, conjugate pairs adjacent (positive imaginary part
 *        first) as sdre_place_single_input() expects.
 * @return ok, or not_stabilizable when not exactly n are clearly left of the imaginary axis.
 */
Outcome select_stable(int n, const std::complex<double> *eig2n, std::complex<double> *stable);

/** @brief Fills the Hamiltonian (2n x 2n) column-major with leading dimension 2n. */
void build_hamiltonian_colmajor(int n, const double *A, const double *B, const double *Q,
                                double r, double *H);

/** The shared object that provides a LAPACK or BLAS routine in this process. */
struct LoadedLibrary {
    std::string symbol;          ///< the routine looked up (e.g. dgeev_)
    std::string path;            ///< file name as the dynamic linker opened it; empty if absent
    std::string real_path;       ///< path with every symbolic link resolved
    /** "openblas", "mkl", "blis" or "atlas" when the object, or a library it links directly,
     *  defines that implementation's version symbol (openblas_get_config,
     *  mkl_get_version_string, bli_info_get_version_str, ATL_buildinfo); "reference" when none
     *  does (Netlib LAPACK and BLAS define none); "unknown" when the routine is not found or
     *  the platform cannot tell (not glibc). */
    std::string implementation;
    std::string detail;          ///< openblas_get_config() for OpenBLAS, else empty
};

/** @brief Which object provides @p symbol (resolved as the global scope resolves it). */
LoadedLibrary loaded_library_of(const char *symbol);

}  // namespace sdre_reference

#endif  // SDRE_LAPACK_REFERENCE_HPP
