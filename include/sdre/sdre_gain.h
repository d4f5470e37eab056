/**
 * @file sdre_gain.h
 * @brief The state-dependent Riccati gain: K(x) = R^-1 B^T P(x), obtained as the single-input
 *        gain that places eig(A - B K) at the n stable eigenvalues of the Hamiltonian
 *            H = [ A  -B B^T / r ;  -Q  -A^T ]                                   (eq. 19)
 *
 * Two routes:
 *  - sdre_gain_generic(): any single-input system with n <= SDRE_MAX_N: balancing, Hessenberg,
 *    Francis QR on H, selection of the stable eigenvalues, pole placement, then at most four
 *    Newton (Kleinman) steps on the Riccati equation from the placed gain, kept only when they
 *    converge (poles QR resolves poorly, next to a dead-band edge or an almost uncontrollable
 *    mode, make the placed gain inaccurate or ill-conditioned; the Riccati gain is neither).
 *  - sdre_gain_structured(): the hydraulic model's sparsity: the characteristic polynomial of H
 *    in closed form (a quintic in w = s^2), its roots by Aberth-Ehrlich, and a closed-form
 *    placement. The default for the hydraulic model; about 20x cheaper.
 * Sign convention: u = -K (x - x_d).
 */
#ifndef SDRE_GAIN_H
#define SDRE_GAIN_H

#include <stddef.h>
#include <stdbool.h>
#include "sdre_status.h"
#include "sdre_linalg.h"
#include "sdre_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Which route computes the gain of the hydraulic model. */
typedef enum sdre_gain_method {
    SDRE_METHOD_STRUCTURED = 0, /**< closed-form quintic + closed-form placement (default) */
    SDRE_METHOD_GENERIC = 1     /**< dense Hamiltonian eigenvalues + pole placement */
} sdre_gain_method;

/** Eigenvalues with real part >= -SDRE_STABLE_MARGIN * |lambda| count as not clearly stable. */
#define SDRE_STABLE_MARGIN 1e-10
/** The generic route's pair (A, B) counts as not controllable when a subdiagonal of its
 *  controller-Hessenberg form is below this times ||[A B]||_F (rounding leaves 1e-16 on an exactly
 *  unreachable mode). */
#define SDRE_CONTROLLABILITY_TOL 1e-13
/** Relative distance |ve / v_edge - 1| from a dead-band edge (v_ep, v_en) inside which the
 *  generic route of the hydraulic model may answer SDRE_NO_CONVERGENCE: there dense rounding
 *  hides the position mode (measured from about 1e-10; a decade of margin). The structured route
 *  resolves the same states down to about 1e-15. */
#define SDRE_GENERIC_EDGE_RESOLUTION 1e-9
/** Aberth-Ehrlich sweep cap of the structured route, per solve; a warm solve that runs out is
 *  repeated once from a cold start, so one tick runs at most twice this many sweeps: the bound
 *  that makes the tick's worst case finite (docs/wcet.md). */
#define SDRE_STRUCTURED_MAX_SWEEPS 60u
/** Aberth sweeps one controller tick may run (sdre_law_compute() sets it as
 *  sdre_structured_ws::sweep_budget): the cap that bounds the tick (docs/wcet.md). Of the
 *  758,000 solved ticks of every closed loop of the tests, 1,807 needed 3 sweeps and 2 needed 4
 *  (docs/wcet.md has the histogram), the rest 1 or 2: the few that need more hold the gain one
 *  tick and finish on the next. A cold start (the Newton polygon) may take a few ticks. */
#define SDRE_STRUCTURED_TICK_SWEEPS 3u
/** Budgeted calls in a row an unfinished solve is carried over before the next call starts cold
 *  again (SDRE_STRUCTURED_TICK_SWEEPS times this many sweeps from one start). */
#define SDRE_STRUCTURED_MAX_CARRIES 8u

/** Scratch and warm-start memory of the structured route. Initialise with
 *  sdre_structured_ws_init(); reuse it from tick to tick (the previous roots are the starting
 *  points of the next solve). */
typedef struct sdre_structured_ws {
    sdre_complex w_roots[SDRE_MODEL_N]; /**< roots of the quintic in w = s^2 of the last solve,
                                             or the iterates of an unfinished one (carries > 0) */
    bool warm;                          /**< w_roots hold a converged solution */
    unsigned sweeps;                    /**< Aberth sweeps of the last call */
    sdre_complex poles[SDRE_MODEL_N];   /**< closed-loop poles (stable eigenvalues of H) of the
                                             last SDRE_OK solve (1/s); a later call that fails
                                             after its roots may have overwritten them */
    unsigned sweep_budget;              /**< sweeps one call may run; 0 (the default): a
                                             complete solve, SDRE_STRUCTURED_MAX_SWEEPS and, when
                                             a warm start runs out, as many from a cold start */
    unsigned carries;                   /**< budgeted calls in a row that ran out of sweeps:
                                             the next call resumes from their iterates */
} sdre_structured_ws;

/** Unknowns of a symmetric SDRE_MAX_N x SDRE_MAX_N Lyapunov solution: n(n+1)/2 = 36. */
#define SDRE_LYAP_MAX_UNKNOWNS (SDRE_MAX_N * (SDRE_MAX_N + 1) / 2)

/** Scratch of the Newton refinement of the generic gain (13.5 KiB). Held in the caller's
 *  workspace so that a tick's stack stays small. Matrices SDRE_MAX_N x SDRE_MAX_N row-major
 *  (leading dimension SDRE_MAX_N); nothing in it outlives one call. */
typedef struct sdre_newton_ws {
    size_t n;                             /**< state dimension of the current problem */
    double r;                             /**< input weight */
    double a[SDRE_MAX_N * SDRE_MAX_N];    /**< A' = D^-1 A D (A balanced) */
    double b[SDRE_MAX_N];                 /**< B' = D^-1 B */
    double q[SDRE_MAX_N * SDRE_MAX_N];    /**< Q' = D Q D */
    double d[SDRE_MAX_N];                 /**< balancing diagonal D */
    double p[SDRE_MAX_N * SDRE_MAX_N];    /**< cost matrix P' of the current iterate */
    double acl[SDRE_MAX_N * SDRE_MAX_N];  /**< A' - B' K' */
    double c[SDRE_MAX_N * SDRE_MAX_N];    /**< constant term of the Lyapunov equation */
    double x[SDRE_MAX_N * SDRE_MAX_N];    /**< its solution */
    double lu[SDRE_LYAP_MAX_UNKNOWNS * SDRE_LYAP_MAX_UNKNOWNS]; /**< the Lyapunov operator on the
                                             n(n+1)/2 unknowns, then its LU factors */
    double y[SDRE_LYAP_MAX_UNKNOWNS];     /**< right-hand side, then the unknowns */
} sdre_newton_ws;

/** Scratch memory of the generic route (about 16 KiB). */
typedef struct sdre_generic_ws {
    double h[SDRE_LINALG_MAX_N * SDRE_LINALG_MAX_N]; /**< Hamiltonian, then its Schur-like form */
    double scale[SDRE_LINALG_MAX_N];                 /**< balancing diagonal */
    sdre_complex eig[SDRE_LINALG_MAX_N];             /**< all 2n eigenvalues of H */
    sdre_complex poles[SDRE_MAX_N];                  /**< the n stable ones, of the last solve */
    sdre_newton_ws newton;                           /**< scratch of the Newton refinement */
} sdre_generic_ws;

/** @brief Reset @p ws to a cold start. */
void sdre_structured_ws_init(sdre_structured_ws *ws);

/**
 * @brief All 2n eigenvalues of H (eq. 19) of a single-input system.
 * @param A n x n row-major; @param B n; @param Q n x n row-major, symmetric PSD; @param r > 0.
 * @param[out] eig 2n eigenvalues (complex pairs adjacent).
 * @return SDRE_OK; SDRE_NO_CONVERGENCE when QR hit its cap; SDRE_INVALID_INPUT for n out of
 *         1..SDRE_MAX_N, NULL, non-finite input, r <= 0, Q not symmetric or with a negative
 *         diagonal entry. @p eig is untouched on every status but SDRE_OK.
 */
sdre_status sdre_hamiltonian_eigenvalues(size_t n, const double *A, const double *B,
                                         const double *Q, double r, sdre_generic_ws *ws,
                                         sdre_complex *eig);

/**
 * @brief Generic single-input SDRE/LQR gain for n <= SDRE_MAX_N: the gain placed at the stable
 *        eigenvalues of H, then refined by at most four Newton (Kleinman) steps on the Riccati
 *        equation, each a Lyapunov solve on the n(n+1)/2 symmetric unknowns in ws->newton
 *        (2/3 m^3 + O(m^2 + n^3) flops, m = n(n+1)/2: 3.0e3 per solve at n = 5, 3.4e4 at
 *        n = 8). A refined gain replaces the placed one only when the iteration visibly
 *        converges.
 * @param[out] K n entries, u = -K x.
 * @return SDRE_OK with @p K written and ws->poles the stable eigenvalues of H that the gain was
 *         placed at (the exact closed-loop poles, to their accuracy; a refined K, closer to the
 *         exact gain, has its poles within that gain error of them);
 *         SDRE_NOT_STABILIZABLE when fewer than n eigenvalues of H are clearly stable
 *         (Re < -SDRE_STABLE_MARGIN |lambda|) or (A, B) is not controllable to
 *         SDRE_CONTROLLABILITY_TOL (an unreachable unstable mode leaves n stable eigenvalues in H,
 *         its mirror among them, but no stabilizing gain; an unreachable stable mode leaves K
 *         undetermined by the poles, so the eigenvalue route reports it the same way);
 *         SDRE_NO_CONVERGENCE when QR hit its cap or the gain is not finite;
 *         SDRE_INVALID_INPUT as for sdre_hamiltonian_eigenvalues().
 *         @p K is untouched on every status but SDRE_OK.
 */
sdre_status sdre_gain_generic(size_t n, const double *A, const double *B, const double *Q,
                              double r, sdre_generic_ws *ws, double *K);

/**
 * @brief Coefficients, lowest first, of the quintic p(w) whose roots w_i give the eigenvalues
 *        +/- sqrt(w_i) of H for the hydraulic SDC with Q = diag(0, q, 0, 0, 0), R = r
 *        (docs/design.md section 4). Normalised to a leading coefficient of 1.
 */
void sdre_structured_quintic(const sdre_sdc *sdc, double q_over_r, double c[SDRE_MODEL_N + 1]);

/**
 * @brief Structured gain of the hydraulic model.
 * @param ws warm-start memory (required).
 * @param[out] K 5 entries [K_ydot (V s/m), K_y (V/m), K_PL (V/Pa), K_vedot (s), K_ve (-)].
 * @return SDRE_OK with @p K written and ws->poles the closed-loop poles;
 *         SDRE_NOT_STABILIZABLE when a35 == 0 (dead band, |P_L| >= P_s), q == 0 (nothing to
 *         regulate: no stabilizing optimum), or a root lies on the imaginary axis; SDRE_NO_CONVERGENCE when Aberth hit its cap from both warm and cold
 *         starts or a post-check failed (K_y != sqrt(q/r) to 1e-6, non-finite K); with a
 *         ws->sweep_budget also when the solve ran out of that budget: then its iterates are
 *         kept in ws->w_roots and the next call resumes from them (ws->carries counts such
 *         calls; after SDRE_STRUCTURED_MAX_CARRIES the next call starts cold);
 *         SDRE_INVALID_INPUT for NULL, non-finite entries, q < 0, r <= 0, q or r non-finite,
 *         or q/r not representable (overflow).
 *         @p K is untouched on every status but SDRE_OK.
 */
sdre_status sdre_gain_structured(const sdre_sdc *sdc, double q, double r, sdre_structured_ws *ws,
                                 double K[SDRE_MODEL_N]);

/** Workspace for sdre_gain_hydraulic(): both routes. */
typedef struct sdre_gain_ws {
    sdre_structured_ws structured;
    sdre_generic_ws generic;
} sdre_gain_ws;

/** @brief Cold-start @p ws. */
void sdre_gain_ws_init(sdre_gain_ws *ws);

/**
 * @brief SDRE gain of the hydraulic model from its SDC entries (sdre_model_sdc()), for callers
 *        that validated the parameters once (the controller does at init).
 * @return as sdre_gain_hydraulic().
 */
sdre_status sdre_gain_sdc(const sdre_sdc *sdc, double q, double r, sdre_gain_method method,
                          sdre_gain_ws *ws, double K[SDRE_MODEL_N]);

/**
 * @brief SDRE gain of the hydraulic model at state @p x with Q = diag(0, q, 0, 0, 0), R = r:
 *        sdre_model_sdc() followed by the chosen route.
 * @return as sdre_gain_structured() / sdre_gain_generic(); SDRE_INVALID_INPUT also for a model
 *         that fails sdre_model_params_check() and, on both routes, for SDC entries that are not
 *         finite (a denormal spool position overflows v_e0/ve in a45); SDRE_NOT_STABILIZABLE whenever a35 == 0 for both
 *         routes, and only then (the rule decides stabilizability); for the generic route
 *         SDRE_NO_CONVERGENCE when the dense Hamiltonian shows fewer than five clearly stable
 *         eigenvalues or its K_y misses sqrt(q/r) by more than 10 %: dense rounding hides the
 *         position mode within about 1e-10 relative of a dead-band edge
 *         (SDRE_GENERIC_EDGE_RESOLUTION), where the structured route still resolves it.
 *         @p K is untouched on every status but SDRE_OK.
 */
sdre_status sdre_gain_hydraulic(const sdre_model_params *p, const double x[SDRE_MODEL_N],
                                double q, double r, sdre_gain_method method, sdre_gain_ws *ws,
                                double K[SDRE_MODEL_N]);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_GAIN_H */
