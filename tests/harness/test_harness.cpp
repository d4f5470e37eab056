/**
 * @file test_harness.cpp
 * @brief Randomised verification of the gain engine against Eigen and LAPACK (host only).
 *
 * Usage: test_harness [--lapack=NAME] [--lapack-file=PATH] [--blas=NAME] [--blas-file=PATH]
 *   The run first reports which shared objects provide dgeev_ (LAPACK) and dgemm_ (BLAS) and
 *   fails unless they are the expected ones: NAME as sdre_reference::loaded_library_of() names
 *   implementations (reference, openblas, mkl, blis, atlas), PATH a file that must resolve to
 *   the same object (symbolic links, Debian's alternatives among them, followed at run time).
 *
 * Part 1, hydraulic model: kStates random states of the operating envelope
 *   |ydot| <= 2.2 m/s, |y| <= 0.2 m, |PL| <= 0.98 Ps, |vedot| <= 5000 V/s, 0.45 V <= |ve| <= 10 V,
 *   q/r log-uniform in 1e2..1e10 (r log-uniform in 1e-2..1e2), fixed seed. For each state:
 *   - the core's eigenvalues of H (sdre_hamiltonian_eigenvalues) against Eigen's EigenSolver on
 *     H balanced by LAPACK dgebal (scaling only: a similarity by powers of two, exact);
 *   - eig(A - B K) (Eigen, balanced) against the stable eigenvalues of H (Eigen), both routes;
 *   - K of both routes against LAPACK's Schur method (metric e, tools/common/sdre_reference.h);
 *   - the Riccati residual of LAPACK's P (the yardstick itself);
 *   - optimality of each K without any Riccati solver: the cost matrix of the closed loop,
 *     (A-BK)'P + P(A-BK) + Q + r K'K = 0 (Kronecker form, Eigen LU), must give back K = B'P/r.
 * Part 2, random single-input systems n = 1..8: the same checks against LAPACK, and systems
 *   with an unstable uncontrollable mode that must be reported not stabilizable.
 *
 * Bounds. No bound is a fixed number: each case gets a first-order error bound from its own
 * conditioning, under the error model below, and a comparison of two computed values allows the
 * sum of their two bounds. A value is reported as its ratio to that bound; the run fails on any
 * ratio above 1. u = 2^-53 is the unit roundoff, EPS = 2u LAPACK's dlamch('Precision').
 *   Backward errors are those LAPACK's own test suite accepts of an implementation: a
 *   factorization of an N x N matrix M passes when ||M - factors|| / (N ||M|| EPS) is below 20
 *   for orthogonal reductions and Schur forms (TESTING/nep.in) and below 30 for LU
 *   (TESTING/dtest.in); we apply them in the Frobenius norm. Any LAPACK that passes its test
 *   suite, and the core held to the same standard, is within these: the bounds do not depend on
 *   which implementation ran.
 *   (E) Dense eigenvalues. Householder Hessenberg reduction and Francis QR (Eigen's
 *       EigenSolver, LAPACK dgeev/dgees/dgeevx, the core's EISPACK-style hqr) return the exact
 *       eigenvalues of M + E for the N x N matrix M they work on (the balanced one), with
 *       ||E||_F <= 20 N EPS ||M||_F. To first order eigenvalue i then moves by at most
 *       ||E||_2 / s_i, s_i = |y_i^H x_i| / (||x_i|| ||y_i||) its reciprocal condition number in
 *       the same coordinates (RCONDE of LAPACK dgeevx on M itself).
 *   (P) Single-input placement. A backward-stable placement returns the exact gain of
 *       (A + dA, B + dB) for the requested poles, ||dA|| + ||dB|| ||K|| <= 20 n EPS (||A|| +
 *       ||B|| ||K||); the poles of A - B K then miss their targets by at most that over
 *       s_i(A - B K). We require it in the coordinates that balance A - B K (dgebal, the matrix
 *       Eigen gets): the closed loop must be as accurate as a backward-stable placement in its
 *       own best-scaled coordinates would make it, whichever way the core computed it. The
 *       core's gain is required to be as accurate as its route (eigenvalues of H by (E),
 *       placement by (P)) allows: its closed-loop poles miss the exact stable eigenvalues of H
 *       by at most dmu_i = (E)-bound of H + (P)-bound, and K by at most
 *       R = sum_i ||J^-1 e_i|| dmu_i, J = d mu / d K, J_i = -(y_i^H B) x_i^T / (y_i^H x_i)
 *       (first-order sensitivity of the poles to K, from Eigen's eigenvectors of A - B K).
 *       When B K is small against A, J is small and R large: the eigenvalue route's own limit.
 *       The generic route then refines its placed gain K_p by Newton steps on the Riccati
 *       equation (the harness places again at ws->poles to get K_p). Its poles are allowed the
 *       smaller of (E) + (P) for K_p plus ||J_i|| ||(K - K_p) S|| (J_i row i of J, to first
 *       order |d mu_i| <= ||J_i|| ||dK S||), and ||J_i|| times the bound on ||(K - K*) S|| from
 *       LAPACK's gain with (S), or from (L)'s certificate (K*'s poles are exact).
 *   (L) The optimality check. With Acl = A - B K, P_K the cost of K and P* the stabilizing
 *       Riccati solution, Acl'(P_K - P*) + (P_K - P*)Acl = -r (K - K*)'(K - K*); hence
 *       B'P_K/r - K = -(K - K*) + q exactly, ||q S|| <= rho ||(K - K*) S||^2 with
 *       rho = ||G|| r max_j(d_j/s_j)^2 (G: right-hand side of the Lyapunov equation -> K S,
 *       d its balancing, S = diag(s) the metric's weights). The check's own rounding is ||G||
 *       times its backward error (forming Acl, the Kronecker matrix L and the right-hand side,
 *       LU at 30 n^2 EPS ||L||) plus forming B'P/r. A K within R reads as at most
 *       R + own error + rho R^2; conversely a measured defect d certifies ||(K - K*) S|| <= x,
 *       the small root of x = d + own error + rho x^2.
 *   (S) LAPACK's Schur method. dgees computes the stable invariant subspace of T^-1 H T + E,
 *       ||E||_F by (E); P then solves the Riccati equation of H + T E T^-1 exactly. Its
 *       residual is at most ||[-P I] T|| ||E|| ||T^-1 [I; P]||, and K S moves by
 *       G vec(Dc [-P I] T E T^-1 [I; P] Dc) (the closed-loop Lyapunov operator of (L), Dc its
 *       balancing), bounded for the worst E of that norm. dgesv (P U11 = U21) adds
 *       -P dU11 U11^-1 with the LU backward error of U11, or of Z11 = D1^-1 U11 when
 *       T = diag(D1, D2) (partial pivoting is blind to power-of-two column scalings); the
 *       residual is then measured as D2^-1 Res D1, that of the balanced equation. A comparison
 *       with LAPACK's K allows the smaller of this bound and the certificate of (L).
 *   Forming sums and products: |fl(x'y) - x'y| <= N u |x|'|y| for N terms (Higham, Accuracy
 *   and Stability of Numerical Algorithms, 3.1).
 * A first-order bound means nothing once a perturbation disk reaches half-way to the next
 * eigenvalue, or a gain bound half the gain: such a case is beyond double precision for that
 * check. It is counted and reported, and the run fails when more than kMaxBeyondFraction of a
 * check's cases are.
 */
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <lapacke.h>

#include "sdre.h"
#include "sdre_lapack_reference.hpp"
#include "sdre_reference.h"

namespace {

using Eigen::MatrixXcd;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using cd = std::complex<double>;
using CVec = std::vector<cd>;

constexpr int kStates = 10000;           // random hydraulic states
constexpr int kGenericPerN = 500;        // random generic systems per n
constexpr int kUncontrollablePerN = 50;  // generic systems with an unstable uncontrollable mode
constexpr std::uint64_t kSeed = 20240611u;

constexpr double kU = 0x1.0p-53;    // unit roundoff of IEEE double
constexpr double kUlp = 0x1.0p-52;  // LAPACK's EPS, dlamch('Precision') = 2 u
// LAPACK's own acceptance thresholds for its test ratios (TESTING/nep.in, TESTING/dtest.in):
// a computed factorization passes when ||A - factors|| / (N ||A|| EPS) is below them.
constexpr double kThresholdOrthogonal = 20.0;  // nep.in: Hessenberg and Schur forms (dhst01)
constexpr double kThresholdLU = 30.0;          // dtest.in: LU (dget01)
// Relative backward error allowed to an N x N orthogonal-transformation algorithm ((E), (P)),
// and to an N x N LU factorization: what LAPACK's test suite accepts of an implementation.
double orthogonal_backward(long N) { return kThresholdOrthogonal * static_cast<double>(N) * kUlp; }
double lu_backward(long N) { return kThresholdLU * static_cast<double>(N) * kUlp; }
// An inner product of N terms: |fl(x'y) - x'y| <= gamma_N |x|'|y|, gamma_N ~ N u (Higham 3.1).
double inner_product(long N) { return static_cast<double>(N) * kU; }
// The test keeps its power: at most this fraction of a check's cases may be beyond double
// precision (a first-order bound that reaches the next eigenvalue, or half the gain).
constexpr double kMaxBeyondFraction = 0.01;
// First-order bounds hold while a perturbation stays well inside what it perturbs.
constexpr double kFirstOrderLimit = 0.5;

const double *const kEnvelope = sdre_reference_scale;  // the metric's envelope scales

// Portable random numbers: the engine is standard, the transformations are written out (the
// standard distributions differ between libraries).
class Random {
public:
    explicit Random(std::uint64_t seed) : engine_(seed) {}
    double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    double log_uniform(double lo, double hi)
    {
        return std::exp(uniform(std::log(lo), std::log(hi)));
    }
    double sign() { return (engine_() & 1u) ? 1.0 : -1.0; }
    double normal()
    {
        double u1 = uniform();
        while (u1 <= 0.0) {
            u1 = uniform();
        }
        const double u2 = uniform();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
    }

private:
    std::mt19937_64 engine_;
};

int g_failures = 0;

// Counts a failure; prints the first few of each kind (kind: a short tag).
void fail(const std::string &message, const char *kind = "")
{
    static std::vector<std::pair<std::string, int>> printed;
    ++g_failures;
    for (auto &p : printed) {
        if (p.first == kind) {
            if (++p.second <= 3) {
                std::printf("FAIL: %s\n", message.c_str());
            }
            return;
        }
    }
    printed.emplace_back(kind, 1);
    std::printf("FAIL: %s\n", message.c_str());
}

/** One check over many cases: each case's measured value against that case's derived bound.
 *  Cases whose bound is not finite, or that the caller finds beyond double precision, are
 *  counted apart. */
class Check {
public:
    explicit Check(std::string name) : name_(std::move(name)) {}

    void add(double value, double bound, const std::string &where)
    {
        if (std::isnan(value)) {
            value = INFINITY;
        }
        if (!(bound > 0.0) || !std::isfinite(bound)) {
            beyond_precision(where);
            return;
        }
        const double ratio = value / bound;
        ratios_.push_back(ratio);
        values_.push_back(value);
        if (ratio > 1.0) {
            ++violations_;
        }
        if (ratios_.size() == 1u || ratio > worst_ratio_) {
            worst_ratio_ = ratio;
            worst_value_ = value;
            worst_bound_ = bound;
            worst_where_ = where;
        }
    }

    void beyond_precision(const std::string &where)
    {
        if (beyond_++ == 0) {
            beyond_where_ = where;
        }
    }

    void report()
    {
        const long cases = static_cast<long>(ratios_.size()) + beyond_;
        const bool too_many = static_cast<double>(beyond_) > kMaxBeyondFraction * cases;
        std::printf("  %-56s %s\n      value median %.2e; ratio to bound median %.2e, worst %.2e; "
                    "beyond double precision: %ld of %ld\n",
                    name_.c_str(), violations_ == 0 && !too_many ? "ok" : "EXCEEDED",
                    median(values_), median(ratios_), worst_ratio_, beyond_, cases);
        if (!ratios_.empty()) {
            std::printf("      worst: %.3e against its bound %.3e at %s\n", worst_value_,
                        worst_bound_, worst_where_.c_str());
        }
        if (beyond_ > 0) {
            std::printf("      first beyond double precision: %s\n", beyond_where_.c_str());
        }
        if (violations_ > 0) {
            fail(name_ + ": " + std::to_string(violations_) + " cases above their bound, worst " +
                     std::to_string(worst_ratio_) + " times the bound",
                 name_.c_str());
        }
        if (too_many) {
            fail(name_ + ": " + std::to_string(beyond_) + " of " + std::to_string(cases) +
                     " cases beyond double precision",
                 name_.c_str());
        }
    }

private:
    static double median(std::vector<double> v)
    {
        if (v.empty()) {
            return 0.0;
        }
        std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
        return v[v.size() / 2];
    }

    std::string name_;
    std::vector<double> ratios_, values_;
    long violations_ = 0;
    long beyond_ = 0;
    double worst_ratio_ = 0.0, worst_value_ = 0.0, worst_bound_ = 0.0;
    std::string worst_where_, beyond_where_;
};

std::string describe_state(const double x[5], double q, double r)
{
    char buf[256];
    std::snprintf(buf, sizeof buf, "x = (%.17g, %.17g, %.17g, %.17g, %.17g), q = %.17g, r = %.17g",
                  x[0], x[1], x[2], x[3], x[4], q, r);
    return buf;
}

// Balance a copy of M by powers of two (LAPACK dgebal, scaling only) and return the diagonal d
// of D with Mb = D^-1 M D.
MatrixXd balance(const MatrixXd &M, VectorXd &d)
{
    MatrixXd Mb = M;
    const lapack_int n = static_cast<lapack_int>(M.rows());
    lapack_int ilo = 0, ihi = 0;
    d.resize(n);
    LAPACKE_dgebal_work(LAPACK_COL_MAJOR, 'S', n, Mb.data(), n, &ilo, &ihi, d.data());
    return Mb;
}

// D^-1 M D for a positive diagonal d (powers of two: exact).
MatrixXd similar(const MatrixXd &M, const VectorXd &d)
{
    return d.cwiseInverse().asDiagonal() * M * d.asDiagonal();
}

CVec eigen_eigenvalues_of(const MatrixXd &M)
{
    Eigen::EigenSolver<MatrixXd> es(M, false);
    CVec out;
    if (es.info() != Eigen::Success) {
        return out;
    }
    for (int i = 0; i < es.eigenvalues().size(); ++i) {
        out.push_back(es.eigenvalues()[i]);
    }
    return out;
}

double norm2(const MatrixXd &M)
{
    if (M.size() == 0) {
        return 0.0;
    }
    // Largest eigenvalue of the smaller Gram matrix: cheaper than an SVD of a wide matrix.
    const MatrixXd gram = M.rows() <= M.cols() ? MatrixXd(M * M.transpose())
                                                : MatrixXd(M.transpose() * M);
    Eigen::SelfAdjointEigenSolver<MatrixXd> es(gram, Eigen::EigenvaluesOnly);
    return std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff()));
}

/** Eigenvalues of a matrix with their condition numbers (LAPACK dgeevx, sense 'E'). The
 *  perturbation disks of a solver with backward error ||E||_F <= backward are
 *  backward * inv_s[i] around value[i]. */
struct Spectrum {
    CVec value;
    std::vector<double> inv_s;  // 1 / s_i
    std::vector<double> gap;    // distance to the nearest other eigenvalue
    double norm_fro = 0.0;      // ||M||_F of the matrix dgeevx analysed (balanced if asked)
    bool ok = false;

    std::size_t nearest(const cd &z) const
    {
        std::size_t best = 0;
        for (std::size_t i = 1; i < value.size(); ++i) {
            if (std::abs(z - value[i]) < std::abs(z - value[best])) {
                best = i;
            }
        }
        return best;
    }
    double radius(const cd &z, double backward) const
    {
        return value.empty() ? INFINITY : backward * inv_s[nearest(z)];
    }
    // Every disk well inside its separation: the first-order theory holds and the disks
    // identify the eigenvalues.
    bool resolvable(double backward) const
    {
        if (!ok) {
            return false;
        }
        for (std::size_t i = 0; i < value.size(); ++i) {
            if (!(backward * inv_s[i] < kFirstOrderLimit * gap[i])) {
                return false;
            }
        }
        return true;
    }
};

// balanc: 'N' (M already in the coordinates of interest), 'B' (as dgeev balances).
Spectrum spectrum_of(const MatrixXd &M, char balanc)
{
    Spectrum s;
    const lapack_int n = static_cast<lapack_int>(M.rows());
    MatrixXd a = M;
    std::vector<double> wr(n), wi(n), vl(n * n), vr(n * n), scale(n), rconde(n), rcondv(n);
    lapack_int ilo = 0, ihi = 0;
    double abnrm = 0.0;
    const lapack_int info = LAPACKE_dgeevx(LAPACK_COL_MAJOR, balanc, 'V', 'V', 'E', n, a.data(), n,
                                           wr.data(), wi.data(), vl.data(), n, vr.data(), n, &ilo,
                                           &ihi, scale.data(), &abnrm, rconde.data(),
                                           rcondv.data());
    if (info != 0) {
        return s;
    }
    s.norm_fro = a.norm();  // a holds the Schur form of the balanced M: the same F-norm
    for (lapack_int i = 0; i < n; ++i) {
        s.value.emplace_back(wr[i], wi[i]);
        s.inv_s.push_back(rconde[i] > 0.0 ? 1.0 / rconde[i] : INFINITY);
    }
    for (lapack_int i = 0; i < n; ++i) {
        double g = INFINITY;
        for (lapack_int j = 0; j < n; ++j) {
            if (j != i) {
                g = std::min(g, std::abs(s.value[i] - s.value[j]));
            }
        }
        s.gap.push_back(g);
    }
    s.ok = true;
    return s;
}

/** A solver's perturbation disks: its backward error (E) on the matrix whose spectrum this is. */
struct Disks {
    const Spectrum *spectrum;
    double backward;
    double radius(const cd &z) const { return spectrum->radius(z, backward); }
    bool resolvable() const { return spectrum->resolvable(backward); }
};

Disks eigensolver_disks(const Spectrum &s)
{
    return Disks{&s, orthogonal_backward(static_cast<long>(s.value.size())) * s.norm_fro};
}

// Greedy matching (largest first, nearest unused partner) of two computations of one spectrum.
std::vector<std::pair<cd, cd>> match(const CVec &got, const CVec &expected)
{
    std::vector<std::pair<cd, cd>> pairs;
    if (got.size() != expected.size() || got.empty()) {
        return pairs;
    }
    CVec g = got;
    std::sort(g.begin(), g.end(),
              [](const cd &a, const cd &b) { return std::abs(a) > std::abs(b); });
    std::vector<bool> used(expected.size(), false);
    for (const cd &v : g) {
        std::size_t best = expected.size();
        double best_d = INFINITY;
        for (std::size_t j = 0; j < expected.size(); ++j) {
            if (!used[j] && std::abs(v - expected[j]) < best_d) {
                best_d = std::abs(v - expected[j]);
                best = j;
            }
        }
        if (best == expected.size()) {
            return {};
        }
        used[best] = true;
        pairs.emplace_back(v, expected[best]);
    }
    return pairs;
}

// Largest |a - b| over matched pairs relative to the sum of the two solvers' disks there.
double eigenvalue_ratio(const CVec &a, const Disks &da, const CVec &b, const Disks &db)
{
    const auto pairs = match(a, b);
    if (pairs.empty()) {
        return INFINITY;
    }
    double worst = 0.0;
    for (const auto &p : pairs) {
        const double bound = da.radius(p.first) + db.radius(p.second);
        worst = std::max(worst, std::abs(p.first - p.second) / bound);
    }
    return worst;
}

CVec stable_part(const CVec &eig)
{
    CVec s;
    for (const cd &v : eig) {
        if (v.real() < 0.0) {
            s.push_back(v);
        }
    }
    return s;
}

MatrixXd rowmajor_to_matrix(int n, const double *a)
{
    MatrixXd M(n, n);
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            M(i, j) = a[i * n + j];
        }
    }
    return M;
}

MatrixXd hamiltonian(const MatrixXd &A, const VectorXd &B, const MatrixXd &Q, double r)
{
    const long n = A.rows();
    MatrixXd H(2 * n, 2 * n);
    H << A, -B * B.transpose() / r, -Q, -A.transpose();
    return H;
}

// The project's metrics (tools/common/sdre_reference.h); a NaN error counts as infinite here.
double envelope_error(const double *K, const double *K_ref)
{
    const double e = sdre_reference_error(K, K_ref);
    return std::isnan(e) ? INFINITY : e;
}

double normwise_error(int n, const double *K, const double *K_ref)
{
    const double e = sdre_reference_normwise_error(static_cast<size_t>(n), K, K_ref);
    return std::isnan(e) ? INFINITY : e;
}

/** How a gain error is measured: in the coordinates z = x / s the error of K is that of
 *  K S (S = diag(s)). Hydraulic: metric e, ||dK S||_inf / ||K_ref S||_1 with s the envelope;
 *  generic systems: ||dK||_2 / ||K_ref||_2 (s = 1). An absolute bound b on ||dK S||_2 is a
 *  bound of b / ||K_ref S||_1 on e (||.||_inf <= ||.||_2) and of b / ||K_ref||_2 normwise. */
struct GainMetric {
    VectorXd s;
    bool envelope;
    double value(const VectorXd &K, const VectorXd &K_ref) const
    {
        return envelope ? envelope_error(K.data(), K_ref.data())
                        : normwise_error(static_cast<int>(K.size()), K.data(), K_ref.data());
    }
    double bound(double absolute, const VectorXd &K_ref) const
    {
        const VectorXd z = K_ref.cwiseProduct(s);
        return absolute / (envelope ? z.lpNorm<1>() : z.norm());
    }
};

/** The optimality check (L) on one gain K. */
struct CostCheck {
    bool ok = false;            // A - B K stable and the solve finite
    VectorXd K_implied;         // B'P_K / r
    MatrixXd G;                 // right-hand side (check's coordinates, vec) -> K S
    double gain_map = INFINITY;  // ||G||_2
    double own_error = INFINITY;  // bound on the check's rounding in K_implied S (2-norm)
    double second_order = INFINITY;  // rho
    VectorXd d;                 // the check's balancing of A - B K
    double gain_error(double absolute) const  // the check's reading for a K off by `absolute`
    {
        return absolute + own_error + second_order * absolute * absolute;
    }
    // Certified ||(K - K*) S||_2 from the measured defect ||(K_implied - K) S||_2: the small
    // root of x = defect + own_error + rho x^2 (K on that branch: x < 1 / (2 rho)); infinite
    // when there is no root.
    double certified_error(double defect) const
    {
        const double a = defect + own_error;
        const double disc = 1.0 - 4.0 * second_order * a;
        return ok && disc > 0.0 ? 2.0 * a / (1.0 + std::sqrt(disc)) : INFINITY;
    }
};

CostCheck closed_loop_cost(const MatrixXd &A, const VectorXd &B, const MatrixXd &Q, double r,
                           const VectorXd &K, const VectorXd &s)
{
    CostCheck c;
    const long n = A.rows();
    const MatrixXd Acl = A - B * K.transpose();
    VectorXd d;
    const MatrixXd T = balance(Acl, d);  // T = D^-1 Acl D; in z = D^-1 x: cost matrix X = D P D
    for (const cd &v : eigen_eigenvalues_of(T)) {
        if (!(v.real() < 0.0)) {
            return c;  // no finite cost
        }
    }
    const MatrixXd Dm = d.asDiagonal();
    const MatrixXd M = Dm * (Q + r * K * K.transpose()) * Dm;
    const MatrixXd I = MatrixXd::Identity(n, n);
    MatrixXd L(n * n, n * n);
    // vec(T'X) = (I kron T') vec X, vec(X T) = (T' kron I) vec X (column-major vec).
    for (long i = 0; i < n; ++i) {
        for (long j = 0; j < n; ++j) {
            L.block(i * n, j * n, n, n) = I(i, j) * T.transpose() + T(j, i) * I;
        }
    }
    const VectorXd vecM = Eigen::Map<const VectorXd>(M.data(), n * n);
    const Eigen::FullPivLU<MatrixXd> lu(L);
    const VectorXd vecX = lu.solve(-vecM);
    MatrixXd X = Eigen::Map<const MatrixXd>(vecX.data(), n, n);
    const double x_norm = X.norm();
    X = 0.5 * (X + X.transpose());
    // K = B'P/r = (D^-1 B)' X D^-1 / r.
    const VectorXd Bc = B.cwiseQuotient(d);
    c.K_implied = (Bc.transpose() * X).transpose().cwiseQuotient(d) / r;
    // G = F L^-1, F: vec X -> K S, (K S)_j = sum_i Bc_i X_ij s_j / (d_j r).
    MatrixXd F = MatrixXd::Zero(n, n * n);
    for (long j = 0; j < n; ++j) {
        for (long i = 0; i < n; ++i) {
            F(j, i + j * n) = Bc(i) * s(j) / (d(j) * r);
        }
    }
    c.G = F * lu.inverse();
    c.gain_map = norm2(c.G);
    // Backward error of the check: Acl formed with |d(a - b k)| <= 2u(|a| + |b k|) (in the
    // check's coordinates), L's diagonal blocks with one addition (u), its LU (30 n^2 EPS),
    // the right-hand side with three operations per entry (3u); then B'X/r, n + 1 terms.
    const MatrixXd Ac = similar(A, d);
    const VectorXd Kc = K.cwiseProduct(d);
    const double dT =
        2.0 * kU * (Ac.cwiseAbs() + Bc.cwiseAbs() * Kc.cwiseAbs().transpose()).norm();
    const double dL = (kU + lu_backward(n * n)) * L.norm();
    const MatrixXd M_abs = Q.cwiseAbs() + r * K.cwiseAbs() * K.cwiseAbs().transpose();
    const double dM = 3.0 * kU * (Dm * M_abs * Dm).norm();
    const VectorXd forming = ((Bc.cwiseAbs().transpose() * X.cwiseAbs()).transpose())
                                 .cwiseQuotient(d)
                                 .cwiseProduct(s) *
                             (inner_product(n + 1) / r);
    c.own_error = c.gain_map * (2.0 * dT * x_norm + dL * x_norm + dM) + forming.norm();
    c.second_order = c.gain_map * r * std::pow(d.cwiseQuotient(s).maxCoeff(), 2);
    c.d = d;
    c.ok = c.K_implied.allFinite() && std::isfinite(c.own_error);
    return c;
}

/** The closed loop of a computed K: its poles (Eigen, balanced), their disks under (E) for
 *  Eigen and under (P) for the placement, and J^-1 of (P). */
struct ClosedLoop {
    CVec mu;               // eigenvalues of A - B K, Eigen on the dgebal-balanced matrix
    Spectrum eigen_coords;  // spectrum of that balanced matrix
    double eigen_backward = INFINITY;  // (E) plus forming A - B K
    double place_backward = INFINITY;  // (P), in the same coordinates
    MatrixXcd J_inverse;    // d(K S) / d mu, columns in the order of mu
    std::vector<double> sensitivity;  // ||J e_i'||_2: |d mu_i| per unit ||d(K S)||_2
    bool ok = false;
};

ClosedLoop closed_loop(const MatrixXd &A, const VectorXd &B, const VectorXd &K,
                       const VectorXd &s)
{
    ClosedLoop c;
    const long n = A.rows();
    const MatrixXd Acl = A - B * K.transpose();
    VectorXd dE;
    const MatrixXd AclE = balance(Acl, dE);
    Eigen::EigenSolver<MatrixXd> es(AclE, true);
    if (es.info() != Eigen::Success) {
        return c;
    }
    for (long i = 0; i < n; ++i) {
        c.mu.push_back(es.eigenvalues()(i));
    }
    c.eigen_coords = spectrum_of(AclE, 'N');
    const VectorXd BE = B.cwiseQuotient(dE), KE = K.cwiseProduct(dE);
    const MatrixXd AE = similar(A, dE);
    const MatrixXd forming = AE.cwiseAbs() + BE.cwiseAbs() * KE.cwiseAbs().transpose();
    c.eigen_backward = orthogonal_backward(n) * AclE.norm() + 2.0 * kU * forming.norm();
    c.place_backward = orthogonal_backward(n) * (AE.norm() + BE.norm() * KE.norm());
    // d mu_i = w_i dAcl_E v_i, dAcl_E = -B_E (dK S) S^-1 D_E (W = V^-1, so w_i v_i = 1).
    const MatrixXcd V = es.eigenvectors();
    const Eigen::FullPivLU<MatrixXcd> vlu(V);
    const MatrixXcd W = vlu.inverse();
    MatrixXcd J(n, n);
    for (long i = 0; i < n; ++i) {
        const cd wb = W.row(i) * BE.cast<cd>();
        for (long j = 0; j < n; ++j) {
            J(i, j) = -wb * (dE(j) / s(j)) * V(j, i);
        }
    }
    const Eigen::FullPivLU<MatrixXcd> jlu(J);
    c.J_inverse = jlu.inverse();
    for (long i = 0; i < n; ++i) {
        c.sensitivity.push_back(J.row(i).norm());
    }
    c.ok = vlu.isInvertible() && jlu.isInvertible() && c.J_inverse.allFinite() &&
           c.eigen_coords.ok;
    return c;
}

/** Bound R of (P) on ||(K - K*) S||_2 for a gain from the eigenvalue route; H_required: the
 *  (E)-disks of H that the route's poles must meet. Infinite when the first-order theory does
 *  not hold. */
double route_gain_bound(const ClosedLoop &cl, const Disks &H_required)
{
    if (!cl.ok || !H_required.resolvable() ||
        !cl.eigen_coords.resolvable(cl.place_backward)) {
        return INFINITY;
    }
    double R = 0.0;
    for (std::size_t i = 0; i < cl.mu.size(); ++i) {
        const double dmu = H_required.radius(cl.mu[i]) +
                           cl.eigen_coords.radius(cl.mu[i], cl.place_backward);
        R += cl.J_inverse.col(static_cast<long>(i)).norm() * dmu;
    }
    return R;
}

/** Bounds (S) for LAPACK's Schur solution. */
struct SchurBounds {
    double gain = INFINITY;            // on ||(K - K*) S||_2, first order
    double residual_value = INFINITY;  // relative Riccati residual of P (weighted, see below)
    double residual_bound = INFINITY;  // its bound, evaluation included
};

SchurBounds schur_bounds(const MatrixXd &A, const VectorXd &B, const MatrixXd &Q, double r,
                         const MatrixXd &P, const VectorXd &K,
                         const sdre_reference::SchurFactors &f, const CostCheck &cost,
                         const VectorXd &s)
{
    SchurBounds b;
    const long n = A.rows(), m = 2 * n;
    const MatrixXd T = Eigen::Map<const MatrixXd>(f.balancing, m, m);
    MatrixXd T_inverse = T.transpose();  // T = permutation x diagonal: invert the entries
    for (long i = 0; i < m * m; ++i) {
        if (T_inverse.data()[i] != 0.0) {
            T_inverse.data()[i] = 1.0 / T_inverse.data()[i];
        }
    }
    MatrixXd left(n, m), right(m, n);
    left << -P, MatrixXd::Identity(n, n);
    right << MatrixXd::Identity(n, n), P;
    const double E = orthogonal_backward(m) * f.balanced_norm_fro;
    const MatrixXd U11 = Eigen::Map<const MatrixXd>(f.u11, n, n);
    if (!Eigen::FullPivLU<MatrixXd>(U11).isInvertible()) {
        return b;
    }
    const MatrixXd Acl = A - B * K.transpose();
    // When T = diag(D1, D2) (scaling, no permutation): the residual is measured as
    // D2^-1 Res D1, the residual of the balanced equation for D2^-1 P D1, and dgesv's backward
    // error is that of Z11 = D1^-1 U11 (partial pivoting on U11' = Z11' D1 is exactly that on
    // Z11', columns scaled by powers of two). Otherwise D1 = D2 = I.
    VectorXd wl = VectorXd::Ones(n), wr = VectorXd::Ones(n);
    const MatrixXd T_diagonal = T.diagonal().asDiagonal();
    if (T == T_diagonal) {
        wl = T.diagonal().tail(n).cwiseInverse();
        wr = T.diagonal().head(n);
    }
    const MatrixXd Z11 = wr.cwiseInverse().asDiagonal() * U11;
    const Eigen::FullPivLU<MatrixXd> zlu(Z11);
    const MatrixXd Z11_inverse = zlu.inverse();
    // dP = -P dU11 U11^-1 = -(P D1) dZ11 (Z11^-1 D1^-1), ||dZ11||_F <= 30 n EPS ||Z11||_F.
    const double dZ11 = lu_backward(n) * Z11.norm();
    const auto Wl = wl.asDiagonal();
    const auto Wr = wr.asDiagonal();
    const MatrixXd AtP = A.transpose() * P, PA = P * A, PBBP = P * B * B.transpose() * P / r;
    const MatrixXd residual = AtP + PA - PBBP + Q;
    const double den = (Wl * AtP * Wr).norm() + (Wl * PA * Wr).norm() +
                       (Wl * PBBP * Wr).norm() + (Wl * Q * Wr).norm();
    b.residual_value = (Wl * residual * Wr).norm() / den;
    // Bound: subspace error; dgesv's dP = -P dU11 U11^-1 through the Lyapunov operator,
    // Acl' dP + dP Acl; the evaluation (inner products of up to 2n + 1 terms, three sums).
    const MatrixXd Aa = A.cwiseAbs(), Pa = P.cwiseAbs();
    const VectorXd PBa = Pa * B.cwiseAbs();
    const double evaluation =
        inner_product(2 * n + 4) *
        ((Wl * Aa.transpose() * Pa * Wr).norm() + (Wl * Pa * Aa * Wr).norm() +
         (Wl * PBa * PBa.transpose() * Wr).norm() / r + (Wl * Q.cwiseAbs() * Wr).norm());
    const double dP = norm2(Wl * P * Wr) * dZ11 * norm2(Z11_inverse);  // ||D2^-1 dP D1||
    const double lyapunov = norm2(Wl * Acl.transpose() * wl.cwiseInverse().asDiagonal()) +
                            norm2(wr.cwiseInverse().asDiagonal() * Acl * Wr);
    b.residual_bound = (norm2(Wl * left * T) * E * norm2(T_inverse * right * Wr) +
                        lyapunov * dP + evaluation) /
                       den;
    if (cost.ok) {
        const MatrixXd Dc = cost.d.asDiagonal();
        // First order: K S moves by G vec(X E Y), X = Dc [-P I] T, Y = T^-1 [I; P] Dc; the worst
        // E of norm ||E||_F gives ||M||_2 ||E||_F, row j of M = vec(X' G_j Y'), G_j = row j of
        // G as an n x n matrix.
        const MatrixXd X = Dc * left * T, Y = T_inverse * right * Dc;
        MatrixXd Mrows(n, m * m);
        for (long j = 0; j < n; ++j) {
            const MatrixXd Gj = Eigen::Map<const MatrixXd>(cost.G.row(j).eval().data(), n, n);
            const MatrixXd Xj = X.transpose() * Gj * Y.transpose();
            Mrows.row(j) = Eigen::Map<const VectorXd>(Xj.data(), m * m).transpose();
        }
        const VectorXd forming = (B.cwiseAbs().transpose() * Pa).transpose().cwiseProduct(s) *
                                 (inner_product(n + 1) / r);
        // dK S = -K dU11 U11^-1 S = -(K D1) dZ11 (Z11^-1 D1^-1 S).
        b.gain = norm2(Mrows) * E +
                 K.cwiseProduct(wr).norm() * dZ11 *
                     norm2(Z11_inverse * wr.cwiseInverse().asDiagonal() * s.asDiagonal()) +
                 forming.norm();
    }
    return b;
}

/** Everything one gain is checked by: the closed loop against H, optimality, LAPACK. */
struct GainChecks {
    Check *closed_loop;  // may be nullptr
    Check *optimality;
    Check *vs_schur;
};

struct SchurSolution {
    bool ok = false;
    VectorXd K;
    // Bound on ||(K - K*) S||_2: the smaller of (S), a priori, and the certificate of (L),
    // a posteriori; both hold, so either serves a comparison.
    double gain_bound = INFINITY;
};

// Bound on ||(K - K*) S||_2 from LAPACK's K_S and its bound (S)/(L), ||(K - K_S) S|| +
// ||(K_S - K*) S||, and from (L)'s certificate for K itself. Both hold: the smaller.
double gain_error_bound(const VectorXd &K, const VectorXd &s, const SchurSolution &schur,
                        const CostCheck &cost)
{
    double bound = INFINITY;
    if (schur.ok) {
        bound = (K - schur.K).cwiseProduct(s).norm() + schur.gain_bound;
    }
    if (cost.ok) {
        bound = std::min(bound, cost.certified_error((cost.K_implied - K).cwiseProduct(s).norm()));
    }
    return bound;
}

// The gain the generic route placed before its Newton steps: the placement again, at the poles
// it left in ws.poles, with the route's controllability tolerance. Empty on a failed placement.
VectorXd placed_gain(int n, const double *A, const double *B, const sdre_generic_ws &ws,
                     double controllability_tol)
{
    double K[SDRE_MAX_N];
    if (sdre_place_single_input(static_cast<std::size_t>(n), A, B, ws.poles, controllability_tol,
                                K) != SDRE_OK) {
        return VectorXd();
    }
    return Eigen::Map<const VectorXd>(K, n);
}

// The checks of one gain K from the eigenvalue route. H_eigen: Eigen's eigenvalues of the
// dgebal-balanced H with their disks; H_required: the disks the route's poles must meet.
// placed: nullptr when K is the placed gain itself; else the gain the route placed before it
// refined it (the generic route's Newton steps on the Riccati equation), K moved off it.
void check_route_gain(const MatrixXd &A, const VectorXd &B, const MatrixXd &Q, double r,
                      const VectorXd &K, const GainMetric &metric, const CVec &H_eigen,
                      const Disks &H_eigen_disks, const Disks &H_required,
                      const SchurSolution &schur, const GainChecks &checks,
                      const VectorXd *placed, const std::string &where)
{
    const ClosedLoop cl = closed_loop(A, B, K, metric.s);
    const CostCheck cost = closed_loop_cost(A, B, Q, r, K, metric.s);
    // Closed loop: Eigen's poles of A - B K against Eigen's stable eigenvalues of H, allowing
    // (E) for both Eigen computations, and for a placed gain the route's (E) + (P).
    // A refined gain gets the smaller of two disks, both first order with J = d mu / d(K S) of
    // (P) (|d mu_i| <= ||J e_i'|| ||dK S||: the perturbation -B dK' through the eigenvector
    // pair, sharper than Bauer-Fike's ||B|| ||dK|| / s_i):
    //   - from the placed gain K_p: its poles by (E) + (P), moved by ||J e_i'|| ||(K - K_p) S||;
    //   - from the exact gain K*, whose poles are the exact stable eigenvalues of H:
    //     ||J e_i'|| ||(K - K*) S||, ||(K - K*) S|| bounded through LAPACK's gain and (L)
    //     (gain_error_bound()).
    std::vector<double> route_radius;  // refined: the smaller disk, in the order of cl.mu
    bool refined_resolvable = placed != nullptr && cl.ok;
    if (placed != nullptr && cl.ok) {
        const double to_exact = gain_error_bound(K, metric.s, schur, cost);
        const double step = (K - *placed).cwiseProduct(metric.s).norm();
        const bool placed_disks = H_required.resolvable();
        for (std::size_t i = 0; i < cl.mu.size(); ++i) {
            const cd mu = cl.mu[i];
            double rad = cl.sensitivity[i] * to_exact;
            if (placed_disks) {
                rad = std::min(rad, cl.eigen_coords.radius(mu, cl.place_backward) +
                                        H_required.radius(mu) + cl.sensitivity[i] * step);
            }
            refined_resolvable = refined_resolvable && std::isfinite(rad) &&
                                 rad + cl.eigen_coords.radius(mu, cl.eigen_backward) <
                                     kFirstOrderLimit *
                                         cl.eigen_coords.gap[cl.eigen_coords.nearest(mu)];
            route_radius.push_back(rad);
        }
    }
    if (checks.closed_loop != nullptr) {
        const bool resolvable =
            cl.ok && H_eigen_disks.resolvable() &&
            (placed != nullptr
                 ? refined_resolvable && cl.eigen_coords.resolvable(cl.eigen_backward)
                 : H_required.resolvable() &&
                       cl.eigen_coords.resolvable(cl.eigen_backward + cl.place_backward));
        const auto pairs = match(cl.mu, stable_part(H_eigen));
        if (!resolvable) {
            checks.closed_loop->beyond_precision(where);
        } else if (pairs.empty()) {
            checks.closed_loop->add(INFINITY, 1.0, where + " (no match)");
        } else {
            double worst = 0.0;
            for (const auto &p : pairs) {
                const std::size_t i = static_cast<std::size_t>(
                    std::find(cl.mu.begin(), cl.mu.end(), p.first) - cl.mu.begin());
                const double route =
                    placed != nullptr ? route_radius[i]
                                      : cl.eigen_coords.radius(p.first, cl.place_backward) +
                                            H_required.radius(p.second);
                const double bound = cl.eigen_coords.radius(p.first, cl.eigen_backward) + route +
                                     H_eigen_disks.radius(p.second);
                worst = std::max(worst, std::abs(p.first - p.second) / bound);
            }
            checks.closed_loop->add(worst, 1.0, where);
        }
    }
    const double R = route_gain_bound(cl, H_required);
    const bool linear = R < kFirstOrderLimit * K.cwiseProduct(metric.s).norm();
    // Optimality: the check reads -(K - K*) up to its own error and the quadratic term.
    if (!cost.ok) {
        checks.optimality->add(INFINITY, 1.0, where + " (closed loop unstable)");
    } else if (!linear) {
        checks.optimality->beyond_precision(where);
    } else {
        checks.optimality->add(metric.value(cost.K_implied, K),
                               metric.bound(cost.gain_error(R), K), where);
    }
    if (schur.ok) {
        const double schur_gain = schur.K.cwiseProduct(metric.s).norm();
        if (!linear || !(schur.gain_bound < kFirstOrderLimit * schur_gain)) {
            checks.vs_schur->beyond_precision(where);
        } else {
            checks.vs_schur->add(metric.value(K, schur.K),
                                 metric.bound(R + schur.gain_bound, schur.K), where);
        }
    }
}

// LAPACK's Schur solution, its bound (S), and the checks of it.
SchurSolution schur_solution(int n, const double *A, const double *B, const double *Q, double r,
                             const GainMetric &metric, Check *residual, Check *optimality,
                             const std::string &where, sdre_reference::Outcome *outcome)
{
    SchurSolution out;
    double K[sdre_reference::kMaxN], P[sdre_reference::kMaxN * sdre_reference::kMaxN];
    sdre_reference::SchurFactors factors;
    *outcome = sdre_reference::schur_lqr(n, A, B, Q, r, K, P, &factors);
    if (*outcome != sdre_reference::Outcome::ok) {
        return out;
    }
    const MatrixXd Am = rowmajor_to_matrix(n, A), Qm = rowmajor_to_matrix(n, Q),
                   Pm = rowmajor_to_matrix(n, P);
    const VectorXd Bm = Eigen::Map<const VectorXd>(B, n);
    out.K = Eigen::Map<const VectorXd>(K, n);
    const CostCheck cost = closed_loop_cost(Am, Bm, Qm, r, out.K, metric.s);
    const SchurBounds b = schur_bounds(Am, Bm, Qm, r, Pm, out.K, factors, cost, metric.s);
    const double defect =
        cost.ok ? (cost.K_implied - out.K).cwiseProduct(metric.s).norm() : INFINITY;
    out.gain_bound = std::min(b.gain, cost.certified_error(defect));
    out.ok = true;
    if (residual != nullptr) {
        residual->add(b.residual_value, b.residual_bound, where);
    }
    if (!cost.ok) {
        optimality->add(INFINITY, 1.0, where + " (closed loop unstable)");
    } else if (!(b.gain < kFirstOrderLimit * out.K.cwiseProduct(metric.s).norm())) {
        optimality->beyond_precision(where);
    } else {
        optimality->add(metric.value(cost.K_implied, out.K),
                        metric.bound(cost.gain_error(b.gain), out.K), where);
    }
    return out;
}

// The core's eigenvalues of H and the balancing it used (ws->scale after the call).
bool core_eigenvalues(int n, const double *A, const double *B, const double *Q, double r,
                      sdre_generic_ws *ws, CVec &eig, VectorXd &scale)
{
    sdre_complex out[2 * SDRE_MAX_N];
    if (sdre_hamiltonian_eigenvalues(static_cast<std::size_t>(n), A, B, Q, r, ws, out) !=
        SDRE_OK) {
        return false;
    }
    eig.clear();
    scale.resize(2 * n);
    for (int i = 0; i < 2 * n; ++i) {
        eig.emplace_back(out[i].re, out[i].im);
        scale(i) = ws->scale[i];
    }
    return true;
}

/** H as each eigenvalue solver sees it. */
struct HamiltonianSpectra {
    MatrixXd H;
    Spectrum eigen_balanced;  // dgebal 'S' (the matrix Eigen gets)
    Spectrum core_balanced;   // the core's balancing
    CVec eigen_values;        // Eigen's eigenvalues
};

HamiltonianSpectra hamiltonian_spectra(const MatrixXd &Am, const VectorXd &Bm, const MatrixXd &Qm,
                                       double r, const VectorXd &core_scale)
{
    HamiltonianSpectra h;
    h.H = hamiltonian(Am, Bm, Qm, r);
    VectorXd d;
    const MatrixXd Hb = balance(h.H, d);
    h.eigen_values = eigen_eigenvalues_of(Hb);
    h.eigen_balanced = spectrum_of(Hb, 'N');
    h.core_balanced = spectrum_of(similar(h.H, core_scale), 'N');
    return h;
}

// ------------------------------------------------------------------ part 1: hydraulic model
void hydraulic_random_states()
{
    Random rng(kSeed);
    sdre_model_params params;
    sdre_model_params_default(&params);
    const double Ps = params.supply_pressure_Pa;
    const GainMetric metric{Eigen::Map<const VectorXd>(kEnvelope, 5), true};

    Check c_heig{"H eigenvalues, core vs Eigen"};
    Check c_cl_s{"eig(A-BK) vs stable eig(H), structured"};
    Check c_cl_g{"eig(A-BK) vs stable eig(H), generic"};
    Check c_e_s{"structured vs LAPACK Schur (e)"};
    Check c_e_g{"generic vs LAPACK Schur (e)"};
    Check c_res{"LAPACK Schur Riccati residual (relative)"};
    Check c_opt_s{"optimality B'P(K)/r vs K, structured (e)"};
    Check c_opt_g{"optimality B'P(K)/r vs K, generic (e)"};
    Check c_opt_l{"optimality B'P(K)/r vs K, LAPACK (e)"};
    Check c_ky{"K_y vs sqrt(q/r), structured (relative)"};
    long bad_status = 0;
    unsigned max_sweeps = 0;

    static sdre_gain_ws ws;
    for (int k = 0; k < kStates; ++k) {
        double x[5];
        x[0] = rng.uniform(-2.2, 2.2);
        x[1] = rng.uniform(-0.2, 0.2);
        x[2] = rng.uniform(-0.98, 0.98) * Ps;
        x[3] = rng.uniform(-5000.0, 5000.0);
        x[4] = rng.sign() * rng.uniform(0.45, 10.0);
        const double r = rng.log_uniform(1e-2, 1e2);
        const double q = r * rng.log_uniform(1e2, 1e10);
        const std::string where = describe_state(x, q, r);

        sdre_sdc sdc;
        if (sdre_model_sdc(&params, x, &sdc) != SDRE_OK) {
            fail("sdre_model_sdc rejected " + where);
            continue;
        }
        double A[25], B[5], Q[25] = {0.0};
        sdre_sdc_to_dense(&sdc, A, B);
        Q[1 * 5 + 1] = q;
        const MatrixXd Am = rowmajor_to_matrix(5, A);
        const VectorXd Bm = Eigen::Map<const VectorXd>(B, 5);
        const MatrixXd Qm = rowmajor_to_matrix(5, Q);

        // The core's eigenvalues of H, then H as Eigen and as the core see it.
        CVec eig_core;
        VectorXd core_scale = VectorXd::Ones(10);
        const bool have_core_eig =
            core_eigenvalues(5, A, B, Q, r, &ws.generic, eig_core, core_scale);
        if (!have_core_eig) {
            fail("sdre_hamiltonian_eigenvalues failed at " + where);
        }
        const HamiltonianSpectra h = hamiltonian_spectra(Am, Bm, Qm, r, core_scale);
        if (h.eigen_values.size() != 10u || stable_part(h.eigen_values).size() != 5u ||
            !h.eigen_balanced.ok || !h.core_balanced.ok) {
            fail("Eigen or dgeevx: no 5 stable eigenvalues of H at " + where);
            continue;
        }
        const Disks eigen_disks = eigensolver_disks(h.eigen_balanced);
        // The core's poles, by either route, must be as good as (E) on its balanced H.
        const Disks core_disks = eigensolver_disks(h.core_balanced);
        if (have_core_eig) {
            if (eigen_disks.resolvable() && core_disks.resolvable()) {
                c_heig.add(eigenvalue_ratio(eig_core, core_disks, h.eigen_values, eigen_disks), 1.0,
                           where);
            } else {
                c_heig.beyond_precision(where);
            }
        }

        sdre_reference::Outcome o;
        const SchurSolution schur =
            schur_solution(5, A, B, Q, r, metric, &c_res, &c_opt_l, where, &o);
        if (!schur.ok) {
            fail(std::string("LAPACK Schur ") + sdre_reference::outcome_name(o) + " at " + where);
        }

        for (int m = 0; m < 2; ++m) {
            const sdre_gain_method method = m == 0 ? SDRE_METHOD_STRUCTURED : SDRE_METHOD_GENERIC;
            double K[5];
            sdre_gain_ws_init(&ws);
            const sdre_status s = sdre_gain_hydraulic(&params, x, q, r, method, &ws, K);
            if (s != SDRE_OK) {
                ++bad_status;
                fail(std::string(m == 0 ? "structured" : "generic") + " returned " +
                     sdre_status_name(s) + " at " + where);
                continue;
            }
            if (m == 0) {
                max_sweeps = std::max(max_sweeps, ws.structured.sweeps);
                // The exact identity K_y = sqrt(q/r): both sides are a division and a square
                // root, each side within 1.5 u (correctly rounded operations).
                const double ky = std::sqrt(q / r);
                c_ky.add(std::fabs(K[1] - ky) / ky, 2.0 * 1.5 * kU, where);
            }
            const VectorXd Kv = Eigen::Map<const VectorXd>(K, 5);
            // The generic route of the hydraulic model places with tolerance 0.
            const VectorXd Kp = m == 1 ? placed_gain(5, A, B, ws.generic, 0.0) : VectorXd();
            if (m == 1 && Kp.size() != 5) {
                fail("generic: placement at ws.poles failed at " + where);
                continue;
            }
            check_route_gain(Am, Bm, Qm, r, Kv, metric, h.eigen_values, eigen_disks, core_disks,
                             schur,
                             GainChecks{m == 0 ? &c_cl_s : &c_cl_g, m == 0 ? &c_opt_s : &c_opt_g,
                                        m == 0 ? &c_e_s : &c_e_g},
                             m == 1 ? &Kp : nullptr, where);
        }
    }
    std::printf("Hydraulic model, %d random envelope states (seed %llu):\n", kStates,
                static_cast<unsigned long long>(kSeed));
    std::printf("  non-ok statuses of the core: %ld; most Aberth sweeps (cold): %u\n", bad_status,
                max_sweeps);
    for (Check *c : {&c_heig, &c_cl_s, &c_cl_g, &c_e_s, &c_e_g, &c_res, &c_opt_s, &c_opt_g,
                     &c_opt_l, &c_ky}) {
        c->report();
    }
}

// ------------------------------------------------------- part 2: random generic systems
// The case as one line of generic_gains.txt (n A B Q r), replayable with sdre-gain --generic.
std::string generic_case_line(int n, const double *A, const double *B, const double *Q, double r)
{
    std::string line = std::to_string(n);
    char buf[40];
    auto put = [&](double v) {
        std::snprintf(buf, sizeof buf, " %.17g", v);
        line += buf;
    };
    for (int i = 0; i < n * n; ++i) put(A[i]);
    for (int i = 0; i < n; ++i) put(B[i]);
    for (int i = 0; i < n * n; ++i) put(Q[i]);
    put(r);
    return line;
}

MatrixXd random_orthogonal(Random &rng, int n)
{
    MatrixXd G(n, n);
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            G(i, j) = rng.normal();
        }
    }
    Eigen::HouseholderQR<MatrixXd> qr(G);
    return qr.householderQ();
}

void to_rowmajor(const MatrixXd &M, double *a)
{
    for (long i = 0; i < M.rows(); ++i) {
        for (long j = 0; j < M.cols(); ++j) {
            a[i * M.cols() + j] = M(i, j);
        }
    }
}

void generic_random_systems()
{
    Random rng(kSeed + 1u);
    Check c_k{"generic systems: core vs LAPACK Schur (normwise)"};
    Check c_cl{"generic systems: eig(A-BK) vs stable eig(H)"};
    Check c_opt{"generic systems: optimality B'P(K)/r vs K (normwise)"};
    Check c_opt_l{"generic systems: optimality, LAPACK K (normwise)"};
    Check c_res{"generic systems: LAPACK Schur Riccati residual (relative)"};
    Check c_eig{"generic systems: H eigenvalues, core vs Eigen"};
    Check c_eig_ref{"generic systems: H eigenvalues, dgeev vs Eigen"};
    long bad_status = 0, uncontrollable_ok = 0, schur_failed = 0;
    static sdre_generic_ws ws;

    for (int n = 1; n <= SDRE_MAX_N; ++n) {
        const GainMetric metric{VectorXd::Ones(n), false};
        for (int k = 0; k < kGenericPerN + kUncontrollablePerN; ++k) {
            const bool uncontrollable = k >= kGenericPerN && n >= 2;
            if (k >= kGenericPerN && n < 2) {
                break;
            }
            const double a_scale = rng.log_uniform(1e-2, 1e2);
            MatrixXd Am(n, n);
            VectorXd Bm(n);
            for (int i = 0; i < n; ++i) {
                for (int j = 0; j < n; ++j) {
                    Am(i, j) = a_scale * rng.normal();
                }
                Bm(i) = rng.normal();
            }
            if (uncontrollable) {
                // Last mode unstable and unreachable, hidden by an orthogonal similarity.
                Am.row(n - 1).setZero();
                Am(n - 1, n - 1) = a_scale * rng.uniform(0.1, 2.0);
                Bm(n - 1) = 0.0;
                const MatrixXd U = random_orthogonal(rng, n);
                Am = U * Am * U.transpose();
                Bm = U * Bm;
            }
            const int rows_c = 1 + static_cast<int>(rng.uniform() * n);
            MatrixXd C(rows_c, n);
            for (int i = 0; i < rows_c; ++i) {
                for (int j = 0; j < n; ++j) {
                    C(i, j) = rng.normal();
                }
            }
            MatrixXd Qm = C.transpose() * C;
            Qm = 0.5 * (Qm + Qm.transpose());
            const double r = rng.log_uniform(1e-2, 1e2);
            double A[64], B[8], Q[64], K[8];
            to_rowmajor(Am, A);
            to_rowmajor(Qm, Q);
            for (int i = 0; i < n; ++i) {
                B[i] = Bm(i);
            }
            char label[64];
            std::snprintf(label, sizeof label, "n = %d, case %d%s", n, k,
                          uncontrollable ? " (uncontrollable)" : "");
            const std::string where =
                std::string(label) + ":\n        " + generic_case_line(n, A, B, Q, r);

            const sdre_status s =
                sdre_gain_generic(static_cast<std::size_t>(n), A, B, Q, r, &ws, K);
            if (uncontrollable) {
                if (s != SDRE_NOT_STABILIZABLE) {
                    ++uncontrollable_ok;
                    fail(std::string("unstable uncontrollable mode not detected: ") +
                             sdre_status_name(s) + " at " + where,
                         "uncontrollable");
                }
                continue;
            }
            if (s != SDRE_OK) {
                ++bad_status;
                fail(std::string("generic returned ") + sdre_status_name(s) + " at " + where,
                     "generic status");
                continue;
            }
            const VectorXd Kv = Eigen::Map<const VectorXd>(K, n);
            const VectorXd Kp = placed_gain(n, A, B, ws, SDRE_CONTROLLABILITY_TOL);
            if (Kp.size() != n) {
                fail("generic: placement at ws.poles failed at " + where, "generic status");
                continue;
            }

            // Eigenvalues of H: the core and dgeev against Eigen, each within (E) on the
            // matrix it balanced.
            CVec eig_core;
            VectorXd core_scale = VectorXd::Ones(2 * n);
            const bool have_core_eig = core_eigenvalues(n, A, B, Q, r, &ws, eig_core, core_scale);
            const HamiltonianSpectra h = hamiltonian_spectra(Am, Bm, Qm, r, core_scale);
            if (!h.eigen_balanced.ok || !h.core_balanced.ok ||
                h.eigen_values.size() != static_cast<std::size_t>(2 * n)) {
                fail("Eigen or dgeevx failed on H at " + where, "generic eig status");
                continue;
            }
            const Disks eigen_disks = eigensolver_disks(h.eigen_balanced);
            const Disks core_disks = eigensolver_disks(h.core_balanced);
            if (!have_core_eig) {
                fail("sdre_hamiltonian_eigenvalues failed at " + where, "generic eig status");
            } else if (eigen_disks.resolvable() && core_disks.resolvable()) {
                c_eig.add(eigenvalue_ratio(eig_core, core_disks, h.eigen_values, eigen_disks),
                          1.0, where);
            } else {
                c_eig.beyond_precision(where);
            }
            std::complex<double> eig_dgeev[16];
            const Spectrum dgeev_balanced = spectrum_of(h.H, 'B');  // dgeev balances with 'B'
            const Disks dgeev_disks = eigensolver_disks(dgeev_balanced);
            if (sdre_reference::hamiltonian_eigenvalues_dgeev(n, A, B, Q, r, eig_dgeev) !=
                    sdre_reference::Outcome::ok ||
                !dgeev_balanced.ok) {
                fail("dgeev failed at " + where, "dgeev");
            } else if (eigen_disks.resolvable() && dgeev_disks.resolvable()) {
                c_eig_ref.add(eigenvalue_ratio(CVec(eig_dgeev, eig_dgeev + 2 * n), dgeev_disks,
                                               h.eigen_values, eigen_disks),
                              1.0, where);
            } else {
                c_eig_ref.beyond_precision(where);
            }

            sdre_reference::Outcome o;
            const SchurSolution schur =
                schur_solution(n, A, B, Q, r, metric, &c_res, &c_opt_l, where, &o);
            if (!schur.ok) {
                ++schur_failed;
                c_k.beyond_precision(where + " (no LAPACK Schur solution)");
            }
            check_route_gain(Am, Bm, Qm, r, Kv, metric, h.eigen_values, eigen_disks, core_disks,
                             schur, GainChecks{&c_cl, &c_opt, &c_k}, &Kp, where);
        }
    }
    std::printf("Random single-input systems, n = 1..%d, %d per n (+%d uncontrollable):\n",
                SDRE_MAX_N, kGenericPerN, kUncontrollablePerN);
    std::printf("  non-ok statuses of the core: %ld; undetected uncontrollable: %ld; LAPACK "
                "Schur failures: %ld\n",
                bad_status, uncontrollable_ok, schur_failed);
    for (Check *c : {&c_k, &c_cl, &c_opt, &c_opt_l, &c_res, &c_eig, &c_eig_ref}) {
        c->report();
    }
}

// ------------------------------------------------------------- which LAPACK and BLAS ran
// Prints the object behind `symbol`; false when it is not the expected implementation or file.
bool loaded_as_expected(const char *what, const char *symbol, const std::string &name,
                        const std::string &file)
{
    const sdre_reference::LoadedLibrary lib = sdre_reference::loaded_library_of(symbol);
    std::printf("%s: %s from %s (%s), implementation %s%s%s\n", what, symbol,
                lib.path.empty() ? "?" : lib.path.c_str(),
                lib.real_path.empty() ? "?" : lib.real_path.c_str(), lib.implementation.c_str(),
                lib.detail.empty() ? "" : ": ", lib.detail.c_str());
    bool ok = true;
    if (!name.empty() && lib.implementation != name) {
        std::printf("FAIL: %s is %s, expected %s\n", what, lib.implementation.c_str(),
                    name.c_str());
        ok = false;
    }
    if (!file.empty()) {
        char *real = realpath(file.c_str(), nullptr);
        const std::string expected = real != nullptr ? real : "";
        std::free(real);
        if (expected.empty() || expected != lib.real_path) {
            std::printf("FAIL: %s is %s, expected %s (%s)\n", what, lib.real_path.c_str(),
                        file.c_str(), expected.empty() ? "not found" : expected.c_str());
            ok = false;
        }
    }
    return ok;
}

}  // namespace

int main(int argc, char **argv)
{
    std::string lapack, lapack_file, blas, blas_file;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&](const char *prefix, std::string &out) {
            const std::size_t len = std::strlen(prefix);
            if (a.compare(0, len, prefix) == 0) {
                out = a.substr(len);
                return true;
            }
            return false;
        };
        if (!value("--lapack=", lapack) && !value("--lapack-file=", lapack_file) &&
            !value("--blas=", blas) && !value("--blas-file=", blas_file)) {
            std::printf("usage: %s [--lapack=NAME] [--lapack-file=PATH] [--blas=NAME] "
                        "[--blas-file=PATH]\n",
                        argv[0]);
            return 2;
        }
    }
    const bool lapack_ok = loaded_as_expected("LAPACK", "dgeev_", lapack, lapack_file);
    const bool blas_ok = loaded_as_expected("BLAS", "dgemm_", blas, blas_file);
    (void)loaded_as_expected("LAPACKE", "LAPACKE_dgeev", "", "");
    if (!lapack_ok || !blas_ok) {
        std::printf("FAIL (not the expected LAPACK or BLAS)\n");
        return 1;
    }
    hydraulic_random_states();
    generic_random_systems();
    std::printf("%s (%d failures)\n", g_failures == 0 ? "PASS" : "FAIL", g_failures);
    return g_failures == 0 ? 0 : 1;
}
