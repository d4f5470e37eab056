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
 *
 * Tick cost: sdre_controller_step() over two periods of the paper's sine (0.04 m, 1 Hz, 2000
 * ticks) in the paper mode and in the tracking mode, each against the readings the simulated
 * rig (host_sim, default: noise on, seed 1, 16-bit converters) gave in that mode's closed loop,
 * recorded once and replayed from memory: the timed loop holds the controller's tick and an
 * array copy, no plant and no I/O. The replay reproduces the recorded commands bit for bit
 * (checked), so every tick takes the path it took in the loop. Each repetition times one pass
 * of each mode from the same initialised controller; the figure is the median over repetitions
 * of the time per tick. Target: tracking at most 1.5x the paper mode. For information, the
 * model inverse (sdre_inverse_compute) is timed alone on the same sine.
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
#include "sdre_sim_rig.h"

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

// ---- tick cost -----------------------------------------------------------------------------

constexpr size_t kTickCount = 2000;  // two periods of the paper's sine at 1 kHz

// One mode's closed loop on the rig, recorded for the replay.
struct TickRun {
    const char *name;
    sdre_control_mode mode;
    sdre_controller fresh;                  // initialised, never stepped
    std::vector<sdre_hal_inputs> readings;  // what the rig's HAL returned, tick by tick
    std::vector<sdre_hal_status> read_status;
    std::vector<double> commands_V;         // what the controller wrote in the recorded loop
    std::vector<double> ns_per_tick;
    long held = 0, safe = 0;
    bool replay_exact = true;
    bool ok = false;
};

// The rig's backend with every reading and command kept.
struct RecordingHal {
    sdre_sim_rig *rig;
    TickRun *run;
};

sdre_hal_status record_read(void *ctx, sdre_hal_inputs *in)
{
    auto *r = static_cast<RecordingHal *>(ctx);
    const sdre_hal_status st = sdre_sim_rig_ops()->read_inputs(r->rig, in);
    r->run->readings.push_back(*in);
    r->run->read_status.push_back(st);
    return st;
}

sdre_hal_status record_write(void *ctx, const sdre_hal_outputs *out)
{
    auto *r = static_cast<RecordingHal *>(ctx);
    r->run->commands_V.push_back(out->valve_V);
    return sdre_sim_rig_ops()->write_outputs(r->rig, out);
}

const sdre_hal_ops recording_ops = {record_read, record_write};

// The recorded readings played back from memory; the commands are kept for the check.
struct ReplayHal {
    const sdre_hal_inputs *readings;
    const sdre_hal_status *read_status;
    double *commands_V;
    size_t k;  // readings consumed
    size_t w;  // commands written
};

sdre_hal_status replay_read(void *ctx, sdre_hal_inputs *in)
{
    auto *r = static_cast<ReplayHal *>(ctx);
    *in = r->readings[r->k];
    return r->read_status[r->k++];
}

sdre_hal_status replay_write(void *ctx, const sdre_hal_outputs *out)
{
    auto *r = static_cast<ReplayHal *>(ctx);
    r->commands_V[r->w++] = out->valve_V;
    return SDRE_HAL_OK;
}

const sdre_hal_ops replay_ops = {replay_read, replay_write};

// Initialises the controller in run.mode and records its closed loop on the rig.
bool record_run(TickRun &run, const std::vector<sdre_setpoint> &setpoints)
{
    sdre_controller_config cfg;
    sdre_controller_config_default(&cfg);
    cfg.mode = run.mode;
    if (sdre_controller_init(&run.fresh, &cfg) != SDRE_OK) {
        return false;
    }
    sdre_sim_rig_config rig_cfg;
    sdre_sim_rig_config_default(&rig_cfg);
    static sdre_sim_rig rig;
    if (!sdre_sim_rig_init(&rig, &rig_cfg)) {
        return false;
    }
    static sdre_controller c;
    c = run.fresh;
    RecordingHal ctx{&rig, &run};
    const sdre_hal hal{&recording_ops, &ctx};
    for (size_t k = 0; k < setpoints.size(); ++k) {
        sdre_tick_report report;
        const double t = static_cast<double>(k) * cfg.tick_s;
        const sdre_tick_outcome out = sdre_controller_step(&c, &hal, t, &setpoints[k], &report);
        run.held += out == SDRE_TICK_HELD_GAIN ? 1 : 0;
        run.safe += out == SDRE_TICK_SAFE ? 1 : 0;
        sdre_sim_rig_advance(&rig);
    }
    return run.readings.size() == setpoints.size() && run.commands_V.size() == setpoints.size();
}

// One timed pass over the recorded readings; returns ns per tick.
double time_pass(TickRun &run, const std::vector<sdre_setpoint> &setpoints, double tick_s)
{
    static sdre_controller c;
    static std::vector<double> commands;
    commands.assign(setpoints.size(), NAN);
    c = run.fresh;
    ReplayHal ctx{run.readings.data(), run.read_status.data(), commands.data(), 0, 0};
    const sdre_hal hal{&replay_ops, &ctx};
    sdre_tick_report report;
    const size_t n = setpoints.size();
    const auto t0 = Clock::now();
    for (size_t k = 0; k < n; ++k) {
        (void)sdre_controller_step(&c, &hal, static_cast<double>(k) * tick_s, &setpoints[k],
                                   &report);
    }
    const auto t1 = Clock::now();
    run.replay_exact = run.replay_exact && ctx.w == n &&
                       std::memcmp(commands.data(), run.commands_V.data(), n * sizeof(double)) == 0;
    return std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(n);
}

// The model inverse alone at the sine's references (the tracking demand calls it per tick).
double time_inverse(const sdre_controller_config &cfg, const std::vector<sdre_setpoint> &setpoints)
{
    std::vector<sdre_flat_reference> refs(setpoints.size());
    for (size_t k = 0; k < setpoints.size(); ++k) {
        const sdre_setpoint &sp = setpoints[k];
        const double d[SDRE_FLAT_ORDER + 1] = {sp.position_m, sp.velocity_m_s,
                                               sp.acceleration_m_s2, sp.jerk_m_s3, sp.snap_m_s4,
                                               sp.crackle_m_s5};
        std::memcpy(refs[k].y, d, sizeof d);
    }
    volatile double sink = 0.0;
    double acc = 0.0;
    const auto t0 = Clock::now();
    for (const sdre_flat_reference &ref : refs) {
        sdre_inverse_output out;
        (void)sdre_inverse_compute(&cfg.model, &cfg.inverse, &ref, &out);
        acc += out.command_V;
    }
    const auto t1 = Clock::now();
    sink = sink + acc;
    return std::chrono::duration<double, std::nano>(t1 - t0).count() /
           static_cast<double>(refs.size());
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

    // Tick cost of the two modes.
    const sdre_sine sine = {0.04, 1.0, 0.0};
    sdre_controller_config cfg;
    sdre_controller_config_default(&cfg);
    std::vector<sdre_setpoint> setpoints(kTickCount);
    for (size_t k = 0; k < kTickCount; ++k) {
        sdre_sine_setpoint(&sine, static_cast<double>(k) * cfg.tick_s, &setpoints[k]);
    }
    static TickRun runs[2];
    runs[0].name = "paper mode";
    runs[0].mode = SDRE_MODE_PAPER;
    runs[1].name = "tracking mode";
    runs[1].mode = SDRE_MODE_TRACKING;
    for (TickRun &run : runs) {
        run.ok = record_run(run, setpoints);
    }
    if (!runs[0].ok || !runs[1].ok) {
        std::printf("tick cost: a controller did not initialise or the rig failed; not timed\n");
        return 0;
    }
    std::vector<double> inverse_ns;
    for (long rep = 0; rep < repeat; ++rep) {
        for (TickRun &run : runs) {
            run.ns_per_tick.push_back(time_pass(run, setpoints, cfg.tick_s));
        }
        inverse_ns.push_back(time_inverse(cfg, setpoints));
    }
    std::printf("tick cost: sdre_controller_step over the paper sine (0.04 m, 1 Hz), %zu ticks "
                "replayed from the rig's readings, %ld repetitions\n",
                kTickCount, repeat);
    std::printf("%-40s %14s %9s %9s %13s\n", "mode", "median ns/tick", "held", "safe",
                "replay exact");
    for (TickRun &run : runs) {
        std::printf("%-40s %14.0f %9ld %9ld %13s\n", run.name, median(run.ns_per_tick), run.held,
                    run.safe, run.replay_exact ? "yes" : "NO");
    }
    const double t_paper = median(runs[0].ns_per_tick);
    const double t_tracking = median(runs[1].ns_per_tick);
    const double t_inverse = median(inverse_ns);
    const double tick_ratio = t_tracking / t_paper;
    std::printf("model inverse alone (sdre_inverse_compute): %.0f ns per call; the tracking "
                "tick costs %.0f ns more than the paper tick (information)\n",
                t_inverse, t_tracking - t_paper);
    std::printf("tracking tick vs paper tick: %.2fx the time (target <= 1.5x): %s\n",
                tick_ratio, tick_ratio <= 1.5 && runs[0].replay_exact && runs[1].replay_exact
                                ? "PASS" : "FAIL");
    return 0;
}
