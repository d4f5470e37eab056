/**
 * @file sdre_linalg.h
 * @brief Small dense numerics of the core: complex pairs, balancing, Hessenberg reduction,
 *        Francis double-shift QR, polynomial roots, single-input pole placement.
 *
 * Matrices are row-major with a leading dimension @c ld (>= n). Sizes are bounded by
 * SDRE_LINALG_MAX_N; every loop has a fixed bound.
 */
#ifndef SDRE_LINALG_H
#define SDRE_LINALG_H

#include <stddef.h>
#include <stdbool.h>
#include "sdre_status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SDRE_MAX_N 8                        /**< largest state dimension of the generic gain */
#define SDRE_LINALG_MAX_N ((size_t)2 * SDRE_MAX_N) /**< largest matrix the eigenvalue routines take */
#define SDRE_POLY_MAX_DEGREE 8              /**< largest polynomial degree of sdre_poly_roots */
#define SDRE_QR_ITERATIONS_PER_EIGENVALUE 30u /**< QR sweep budget per row, times max(order, 10), as dlahqr */

/** A complex number as a pair of doubles (no <complex.h>: not every target compiler has it). */
typedef struct sdre_complex {
    double re;
    double im;
} sdre_complex;

/**
 * @brief Balance a square matrix in place by a diagonal similarity D^-1 A D with powers of two
 *        (exact in binary floating point), as LAPACK dgebal's scaling step (no permutation).
 * @param[out] scale the diagonal of D (n entries).
 */
void sdre_balance(size_t n, size_t ld, double *a, double *scale);

/**
 * @brief Reduce a square matrix to upper Hessenberg form in place by Householder similarities
 *        (eigenvalues preserved; the transformation is not kept). Entries below the first
 *        subdiagonal are set to 0.
 */
void sdre_hessenberg(size_t n, size_t ld, double *a);

/**
 * @brief All eigenvalues of an upper Hessenberg matrix by Francis double-shift QR (EISPACK hqr
 *        style), destroying @p h.
 * @param[out] eig n eigenvalues, complex pairs adjacent with positive imaginary part first.
 * @return SDRE_OK; SDRE_NO_CONVERGENCE when the sweep budget
 *         (SDRE_QR_ITERATIONS_PER_EIGENVALUE * max(n, 10))
 *         is reached (then @p eig holds garbage); SDRE_INVALID_INPUT for n = 0, n >
 *         SDRE_LINALG_MAX_N, ld < n, NULL or a non-finite entry.
 */
sdre_status sdre_hqr(size_t n, size_t ld, double *h, sdre_complex *eig);

/**
 * @brief Roots of the real polynomial c[0] + c[1] z + ... + c[deg] z^deg by Aberth-Ehrlich
 *        iteration.
 * @param[in,out] roots deg entries; on input the starting points when @p warm is true, else
 *        ignored (starting points then come from the Newton polygon of |c_k|).
 * @param[out] iterations sweeps used (may be NULL).
 * @return SDRE_OK; SDRE_NO_CONVERGENCE when @p max_sweeps sweeps did not converge;
 *         SDRE_INVALID_INPUT for deg = 0, deg > SDRE_POLY_MAX_DEGREE, c[deg] == 0, c[0] == 0,
 *         NULL or non-finite coefficients. @p roots is written in every case but
 *         SDRE_INVALID_INPUT.
 */
sdre_status sdre_poly_roots(size_t deg, const double *c, bool warm, unsigned max_sweeps,
                            sdre_complex *roots, unsigned *iterations);

/**
 * @brief Single-input pole placement: the K (1 x n) with eig(A - B K) = @p poles.
 *
 * Method: power-of-two balancing of A, orthogonal reduction of (A, B) to controller-Hessenberg
 * form (B -> beta e1, A upper Hessenberg), then the Ackermann row recursion in those coordinates
 * with each factor scaled by the subdiagonal it introduces, then back-transformation.
 *
 * @param poles n poles, closed under conjugation (pairs adjacent, any order of the two).
 * @param controllability_tol beta and every subdiagonal must exceed this times the Frobenius
 *        norm of the balanced [A B], else the pair counts as not controllable. 0 accepts all but
 *        exact zeros (for callers that decide controllability by a rule of their own).
 * @return SDRE_OK with @p K written; SDRE_NOT_STABILIZABLE when (A, B) is not controllable;
 *         SDRE_NO_CONVERGENCE when K is not finite; SDRE_INVALID_INPUT for n out of
 *         1..SDRE_MAX_N, NULL, non-finite entries, a negative or non-finite tolerance, or poles
 *         not closed under conjugation. @p K is untouched on every status but SDRE_OK.
 */
sdre_status sdre_place_single_input(size_t n, const double *A, const double *B,
                                    const sdre_complex *poles, double controllability_tol,
                                    double *K);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_LINALG_H */
