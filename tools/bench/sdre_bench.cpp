/**
 * @file sdre_bench.cpp
 * @brief sdre-bench: time per gain of the core against LAPACK, in one run, on the reference
 *        states (the ok rows of hydraulic_gains.csv).
 *
 * Methods, each starting from the state x (the SDC model is evaluated inside every call):
 *   (a) LAPACK Schur method: dgebal + dgees (stable eigenvalues ordered first) + dgebak + dgesv
 *   (b) LAPACK dgeev eigenvalues of H + the core's pole placement (sdre_place_single_input)
 *   (c) core, structured route, cold: workspace re-initialised before every call
 *   (d) core, structured route, warm: the workspace holds the roots of the previous tick of a
 *       slowly varying trajectory, x_prev = (1 - 1e-3) x (every component 0.1 % away, a move
 *       of about one 1 ms tick at the envelope's speeds); copied in before every call
 *   (e) core, generic route (dense Hamiltonian + QR + placement)
 * Single thread. Each repetition runs every method once over all states (interleaved, so
 * frequency drift hits all alike); the figure is the median over repetitions of the time per
 * gain. Targets: (c) at least 20x faster than (a); (e) at most 0.7x the time of (b).
 * Exit status 0 always (benchmarks do not gate), 2 for a usage error or unreadable data.
 */
#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "sdre.h"
#include "sdre_reference.h"
#include "sdre_lapack_reference.hpp"

#ifndef SDRE_BENCH_DEFAULT_REFERENCE_DIR
#error "SDRE_BENCH_DEFAULT_REFERENCE_DIR: the reference data of the build tree (tests/data)"
#endif

namespace {

using Clock = std::chrono::steady_clock;

struct Row {
    double x[SDRE_MODEL_N];
    double q, r;
    double K_ref[SDRE_MODEL_N];
    sdre_structured_ws warm;  // converged at x_prev (method d)
    bool warm_ok;
};

// The ok rows of the reference table (sdre_reference.h reads and checks the format).
bool load_rows(const std::string &path, std::vector<Row> &rows)
{
    std::vector<sdre_reference_row> table(8192);
    size_t count = 0;
    char message[256];
    if (sdre_reference_read_hydraulic(path.c_str(), table.data(), table.size(), &count, message,
                                      sizeof message) != SDRE_REFERENCE_READ_OK) {
        std::fprintf(stderr, "sdre-bench: %s\n", message);
        return false;
    }
    for (size_t i = 0; i < count; ++i) {
        if (!table[i].ok) {
            continue;  // timing uses the rows where a gain exists
        }
        Row row{};
        std::memcpy(row.x, table[i].in.x, sizeof row.x);
        row.q = table[i].in.q;
        row.r = table[i].in.r;
        std::memcpy(row.K_ref, table[i].K, sizeof row.K_ref);
        rows.push_back(row);
    }
    return true;
}

struct Method {
    const char *name;
    // Computes the gain of row i into K; returns true when ok.
    bool (*gain)(Row &row, double *K);
    std::vector<double> ns_per_gain;
    double e_median = 0.0, e_max = 0.0;
    long failures = 0;
    double mean_sweeps = 0.0;
};

sdre_model_params g_params;
unsigned long g_sweeps = 0;  // Aberth sweeps summed over calls (structured methods)

void dense_model(const Row &row, double *A, double *B, double *Q)
{
    sdre_sdc sdc;
    (void)sdre_model_sdc(&g_params, row.x, &sdc);
    sdre_sdc_to_dense(&sdc, A, B);
    std::memset(Q, 0, sizeof(double) * SDRE_MODEL_N * SDRE_MODEL_N);
    Q[SDRE_X_Y * SDRE_MODEL_N + SDRE_X_Y] = row.q;
}

bool gain_schur(Row &row, double *K)
{
    double A[25], B[5], Q[25];
    dense_model(row, A, B, Q);
    return sdre_reference::schur_lqr(5, A, B, Q, row.r, K, nullptr) ==
           sdre_reference::Outcome::ok;
}

bool gain_dgeev_place(Row &row, double *K)
{
    double A[25], B[5], Q[25];
    std::complex<double> eig[10], stable[5];
    dense_model(row, A, B, Q);
    if (sdre_reference::hamiltonian_eigenvalues_dgeev(5, A, B, Q, row.r, eig) !=
            sdre_reference::Outcome::ok ||
        sdre_reference::select_stable(5, eig, stable) != sdre_reference::Outcome::ok) {
        return false;
    }
    sdre_complex poles[5];
    for (int i = 0; i < 5; ++i) {
        poles[i].re = stable[i].real();
        poles[i].im = stable[i].imag();
    }
    return sdre_place_single_input(5, A, B, poles, 0.0, K) == SDRE_OK;
}

bool gain_structured_cold(Row &row, double *K)
{
    sdre_structured_ws ws;
    sdre_sdc sdc;
    sdre_structured_ws_init(&ws);
    const bool ok = sdre_model_sdc(&g_params, row.x, &sdc) == SDRE_OK &&
                    sdre_gain_structured(&sdc, row.q, row.r, &ws, K) == SDRE_OK;
    g_sweeps += ws.sweeps;
    return ok;
}

bool gain_structured_warm(Row &row, double *K)
{
    sdre_structured_ws ws = row.warm;  // the previous tick's roots
    sdre_sdc sdc;
    const bool ok = sdre_model_sdc(&g_params, row.x, &sdc) == SDRE_OK &&
                    sdre_gain_structured(&sdc, row.q, row.r, &ws, K) == SDRE_OK;
    g_sweeps += ws.sweeps;
    return ok;
}

bool gain_generic(Row &row, double *K)
{
    // the route `sdre-gain --method generic` and the controller take: SDC, rule, dense gain
    static sdre_gain_ws ws;
    return sdre_gain_hydraulic(&g_params, row.x, row.q, row.r, SDRE_METHOD_GENERIC, &ws, K) ==
           SDRE_OK;
}

double median(std::vector<double> v)
{
    if (v.empty()) {
        return NAN;
    }
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

int usage(const char *msg)
{
    std::fprintf(stderr, "sdre-bench: %s\nUsage: sdre-bench [--repeat N] [REFERENCE_DIR]\n", msg);
    return 2;
}

}  // namespace

int main(int argc, char **argv)
{
    long repeat = 201;
    std::string dir = SDRE_BENCH_DEFAULT_REFERENCE_DIR;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--version") {
            std::printf("sdre-bench %s\n", SDRE_VERSION_STRING);
            return 0;
        }
        if (a == "--help" || a == "-h") {
            std::printf("Usage: sdre-bench [--repeat N] [REFERENCE_DIR]\n"
                        "Times the SDRE gain of the core against LAPACK on the ok rows of\n"
                        "REFERENCE_DIR/hydraulic_gains.csv (default %s).\n",
                        SDRE_BENCH_DEFAULT_REFERENCE_DIR);
            std::puts("--version prints 'sdre-bench VERSION' and exits.");
            return 0;
        }
        if (a == "--repeat") {
            char *end = nullptr;
            if (i + 1 >= argc) {
                return usage("--repeat needs a value");
            }
            repeat = std::strtol(argv[++i], &end, 10);
            if (*end != '\0' || repeat < 1) {
                return usage("--repeat expects a positive integer");
            }
        } else if (!a.empty() && a[0] == '-') {
            return usage(("unknown option " + a).c_str());
        } else {
            dir = a;
        }
    }
    sdre_model_params_default(&g_params);
    std::vector<Row> rows;
    const std::string path = dir + "/hydraulic_gains.csv";
    if (!load_rows(path, rows) || rows.empty()) {
        std::fprintf(stderr, "sdre-bench: cannot read ok rows from %s\n", path.c_str());
        return 2;
    }
    // Warm starts: converge at the previous tick's state.
    long warm_count = 0;
    for (Row &row : rows) {
        double x_prev[SDRE_MODEL_N];
        double K[SDRE_MODEL_N];
        sdre_sdc sdc;
        for (int i = 0; i < SDRE_MODEL_N; ++i) {
            x_prev[i] = (1.0 - 1e-3) * row.x[i];
        }
        sdre_structured_ws_init(&row.warm);
        row.warm_ok = sdre_model_sdc(&g_params, x_prev, &sdc) == SDRE_OK &&
                      sdre_gain_structured(&sdc, row.q, row.r, &row.warm, K) == SDRE_OK &&
                      row.warm.warm;
        warm_count += row.warm_ok ? 1 : 0;
    }

    std::vector<Method> methods = {
        {"(a) LAPACK Schur (dgebal+dgees+dgesv)", gain_schur, {}, 0, 0, 0},
        {"(b) LAPACK dgeev + pole placement", gain_dgeev_place, {}, 0, 0, 0},
        {"(c) core structured, cold", gain_structured_cold, {}, 0, 0, 0},
        {"(d) core structured, warm", gain_structured_warm, {}, 0, 0, 0},
        {"(e) core generic", gain_generic, {}, 0, 0, 0},
    };

    // Accuracy against the reference (one pass), so a fast wrong answer shows.
    for (Method &m : methods) {
        std::vector<double> errors;
        g_sweeps = 0;
        for (Row &row : rows) {
            double K[SDRE_MODEL_N];
            if (m.gain(row, K)) {
                errors.push_back(sdre_reference_error(K, row.K_ref));
            } else {
                ++m.failures;
            }
        }
        m.mean_sweeps = static_cast<double>(g_sweeps) / static_cast<double>(rows.size());
        sdre_reference_stats st;
        std::vector<double> sorted(errors.size());
        sdre_reference_stats_of(errors.data(), errors.size(), sorted.data(), &st);
        m.e_median = st.median;  // NaN counts as the worst, so a NaN gain shows as e max NaN
        m.e_max = st.max;
    }

    volatile double sink = 0.0;
    for (long rep = 0; rep < repeat; ++rep) {
        for (Method &m : methods) {
            double acc = 0.0;
            const auto t0 = Clock::now();
            for (Row &row : rows) {
                double K[SDRE_MODEL_N] = {0.0, 0.0, 0.0, 0.0, 0.0};
                (void)m.gain(row, K);
                acc += K[0];
            }
            const auto t1 = Clock::now();
            sink = sink + acc;
            const double ns = std::chrono::duration<double, std::nano>(t1 - t0).count();
            m.ns_per_gain.push_back(ns / static_cast<double>(rows.size()));
        }
    }

    std::printf("sdre-bench: %zu reference states (ok rows of %s), %ld repetitions, single "
                "thread; warm starts converged for %ld states\n",
                rows.size(), path.c_str(), repeat, warm_count);
    std::printf("%-40s %14s %10s %10s %9s %7s\n", "method", "median ns/gain", "e median",
                "e max", "failures", "sweeps");
    for (Method &m : methods) {
        std::printf("%-40s %14.0f %10.2e %10.2e %9ld", m.name, median(m.ns_per_gain), m.e_median,
                    m.e_max, m.failures);
        if (m.mean_sweeps > 0.0) {
            std::printf(" %7.2f", m.mean_sweeps);  // mean Aberth sweeps per gain
        }
        std::printf("\n");
    }
    const double t_schur = median(methods[0].ns_per_gain);
    const double t_dgeev = median(methods[1].ns_per_gain);
    const double t_cold = median(methods[2].ns_per_gain);
    const double t_warm = median(methods[3].ns_per_gain);
    const double t_generic = median(methods[4].ns_per_gain);
    const double speedup = t_schur / t_cold;
    const double ratio = t_generic / t_dgeev;
    std::printf("structured (cold) vs LAPACK Schur: %.1fx faster (target >= 20x): %s\n", speedup,
                speedup >= 20.0 ? "PASS" : "FAIL");
    std::printf("structured (warm) vs LAPACK Schur: %.1fx faster (information)\n",
                t_schur / t_warm);
    std::printf("generic vs dgeev + placement: %.2fx the time (target <= 0.7x): %s\n", ratio,
                ratio <= 0.7 ? "PASS" : "FAIL");
    return 0;
}
