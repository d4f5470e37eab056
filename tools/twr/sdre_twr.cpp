// sdre-twr: iterative drive correction (time waveform replication) for a repeated test.
//
// Simulated: sdre-twr --iterations N [--drive-out FILE] [--metrics FILE] [--twr-* ...]
//            [any sdre-sil option]
//   runs sdre-sil's run in-process N times; the drive (the reference table the controller
//   follows) of run k+1 is d_k + L (r - y_k), y_k the position the controller measured in run k.
// Rig: sdre-twr --from-log LOG.csv --drive D.csv --target R.csv --drive-out NEXT.csv
//   one update from a measured run. docs/drive-correction.md: formats, options, convergence.
// Exit status: 0 done; 1 a file could not be read or written, or a run's set-up failed;
// 2 usage error; 3 a run went non-finite; 4 a run latched a controller fault.
#include <cerrno>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "sdre.h"
#include "sdre_sil_options.h"
#include "sdre_sil_run.h"
#include "sdre_twr_correction.hpp"

namespace {

const int kExitFile = 1;
const int kExitUsage = 2;
const int kExitFault = 4;

struct TwrOptions {
    long iterations = 5;
    double tolerance_m = 0.0;  // stop once a correction's rms is below it (0: never)
    double excitation_m = 2e-4;  // rms of the identification run's excitation (0: none)
    std::string drive_out;
    std::string metrics;
    std::string from_log;
    std::string drive_in;
    std::string target_in;
    std::string log_position_column = "y_meas_m";
    std::string pair_log;    // rig mode: a second run (identification) for H
    std::string pair_drive;
    std::string excitation_out;
    bool quiet = false;
    bool help = false;
    bool start_given = false;
    sdre_twr::CorrectionConfig correction;
};

void usage(std::FILE *f)
{
    std::fputs(
        "usage: sdre-twr --iterations N [options] [sdre-sil options]\n"
        "       sdre-twr --from-log LOG.csv --drive D.csv --target R.csv --drive-out NEXT.csv\n"
        "Iterative drive correction: the drive of each run is the previous one plus\n"
        "L (r - y), L = g Q conj(H) / (|H|^2 + eps), H estimated from the runs.\n"
        "  --iterations N        runs, the first one with the uncorrected reference (default 5)\n"
        "  --twr-gain G          g, 0 < G < 2 (default 0.8)\n"
        "  --twr-settled-gain G  g from update N+1 on, 0 < G < 2 (default 0.6): less of each\n"
        "                        run's noise fed back once the error has settled\n"
        "  --twr-settled-after N updates at --twr-gain before it (default 4; simulated mode)\n"
        "  --twr-bandwidth HZ    Q's half-gain frequency (default 10)\n"
        "  --twr-regularisation EPS  (default 0.01)\n"
        "  --twr-start S         ignore the error before S/2, fade it in up to S (s; default:\n"
        "                        the run's metrics start, 0 with --from-log)\n"
        "  --twr-excitation M    rms of the identification run's broadband excitation, added\n"
        "                        to the target up to three times the bandwidth (default 2e-4 m; 0:\n"
        "                        none, H = 1)\n"
        "  --twr-tolerance M     stop once a correction's rms is below M metres (default 0:\n"
        "                        run all N)\n"
        "  --drive-out FILE      the last drive run (simulated) or the next drive (--from-log),\n"
        "                        time_s,position_m\n"
        "  --metrics FILE        JSON: \"iterations\", max/rms error and correction per run\n"
        "  --from-log LOG.csv    rig mode: a run's log (columns time_s and the measured position)\n"
        "  --drive D.csv         rig mode: the drive that run followed (time_s,position_m,\n"
        "                        uniformly sampled)\n"
        "  --target R.csv        rig mode: the target (time_s,position_m)\n"
        "  --pair-log L0.csv --pair-drive D0.csv  rig mode: a second run of the same target\n"
        "                        (the identification run) whose difference gives H; without\n"
        "                        it H = 1\n"
        "  --excitation-out D0.csv  rig mode, with --drive only: write the\n"
        "                        identification drive (the drive plus the excitation)\n"
        "  --log-position-column NAME  the log's measured position column (default y_meas_m)\n"
        "  --quiet               no table\n"
        "  --help                this text and sdre-sil's options\n"
        "Run k uses --seed + k - 1, the identification run --seed + N: each run has its own\n"
        "sensor noise.\n",
        f);
}

bool parse_number(const char *text, double *value)
{
    char *end = nullptr;
    errno = 0;
    const double v = std::strtod(text, &end);
    if (end == text || *end != '\0' || errno != 0 || !std::isfinite(v)) {
        return false;
    }
    *value = v;
    return true;
}

// Takes sdre-twr's own options out of argv; the rest goes to sdre-sil's parser.
bool parse_twr_args(int argc, char **argv, TwrOptions *t, std::vector<char *> *rest,
                    std::string *message)
{
    rest->push_back(argv[0]);
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool has_value = i + 1 < argc;
        auto value = [&]() -> const char * { return argv[++i]; };
        auto number = [&](double *out) {
            if (!has_value) {
                *message = a + " needs a value";
                return false;
            }
            const char *v = value();
            if (!parse_number(v, out)) {
                *message = a + ": not a number: " + v;
                return false;
            }
            return true;
        };
        auto text = [&](std::string *out) {
            if (!has_value) {
                *message = a + " needs a value";
                return false;
            }
            *out = value();
            return true;
        };
        double x = 0.0;
        if (a == "--iterations") {
            if (!number(&x)) return false;
            if (!(x >= 1.0 && x <= 1000.0 && x == std::floor(x))) {
                *message = "--iterations: a whole number 1..1000";
                return false;
            }
            t->iterations = static_cast<long>(x);
        } else if (a == "--twr-gain") {
            if (!number(&t->correction.gain)) return false;
            if (!(t->correction.gain > 0.0 && t->correction.gain < 2.0)) {
                *message = "--twr-gain: 0 < G < 2";
                return false;
            }
        } else if (a == "--twr-settled-gain") {
            if (!number(&t->correction.settled_gain)) return false;
            if (!(t->correction.settled_gain > 0.0 && t->correction.settled_gain < 2.0)) {
                *message = "--twr-settled-gain: 0 < G < 2";
                return false;
            }
        } else if (a == "--twr-settled-after") {
            if (!number(&x)) return false;
            if (!(x >= 0.0 && x <= 1000.0 && x == std::floor(x))) {
                *message = "--twr-settled-after: a whole number 0..1000";
                return false;
            }
            t->correction.settled_after = static_cast<long>(x);
        } else if (a == "--twr-bandwidth") {
            if (!number(&t->correction.bandwidth_hz)) return false;
            if (!(t->correction.bandwidth_hz > 0.0)) {
                *message = "--twr-bandwidth: > 0 Hz";
                return false;
            }
        } else if (a == "--twr-regularisation") {
            if (!number(&t->correction.regularisation)) return false;
            if (!(t->correction.regularisation > 0.0)) {
                *message = "--twr-regularisation: > 0";
                return false;
            }
        } else if (a == "--twr-start") {
            if (!number(&t->correction.start_s)) return false;
            if (!(t->correction.start_s >= 0.0)) {
                *message = "--twr-start: >= 0 s";
                return false;
            }
            t->start_given = true;
        } else if (a == "--twr-excitation") {
            if (!number(&t->excitation_m)) return false;
            if (!(t->excitation_m >= 0.0 && t->excitation_m <= 0.01)) {
                *message = "--twr-excitation: 0 .. 0.01 m";
                return false;
            }
        } else if (a == "--twr-tolerance") {
            if (!number(&t->tolerance_m)) return false;
            if (!(t->tolerance_m >= 0.0)) {
                *message = "--twr-tolerance: >= 0 m";
                return false;
            }
        } else if (a == "--drive-out") {
            if (!text(&t->drive_out)) return false;
        } else if (a == "--metrics") {
            if (!text(&t->metrics)) return false;
        } else if (a == "--from-log") {
            if (!text(&t->from_log)) return false;
        } else if (a == "--drive") {
            if (!text(&t->drive_in)) return false;
        } else if (a == "--target") {
            if (!text(&t->target_in)) return false;
        } else if (a == "--pair-log") {
            if (!text(&t->pair_log)) return false;
        } else if (a == "--pair-drive") {
            if (!text(&t->pair_drive)) return false;
        } else if (a == "--excitation-out") {
            if (!text(&t->excitation_out)) return false;
        } else if (a == "--log-position-column") {
            if (!text(&t->log_position_column)) return false;
        } else if (a == "--quiet") {
            t->quiet = true;
        } else if (a == "--help" || a == "-h") {
            t->help = true;
        } else {
            rest->push_back(argv[i]);
        }
    }
    return true;
}

// A CSV table: a header line (after optional '#' lines), then rows of numbers; blank and '#'
// lines skipped. Columns picked by name, or by position when @p names holds "#0", "#1".
bool read_columns(const std::string &path, const std::vector<std::string> &names,
                  std::vector<std::vector<double>> *columns, std::string *message)
{
    std::ifstream in(path);
    if (!in) {
        *message = "cannot open " + path + ": " + std::strerror(errno);
        return false;
    }
    std::string line;
    std::vector<std::size_t> index;
    std::size_t lineno = 0;
    columns->assign(names.size(), {});
    auto split = [](const std::string &s) {
        std::vector<std::string> out;
        std::stringstream ss(s);
        std::string field;
        while (std::getline(ss, field, ',')) {
            out.push_back(field);
        }
        return out;
    };
    while (std::getline(in, line)) {
        ++lineno;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        const std::size_t first = line.find_first_not_of(" \t");
        if (first == std::string::npos || line[first] == '#') continue;
        const std::vector<std::string> fields = split(line);
        if (index.empty()) {  // the header
            for (const std::string &name : names) {
                std::size_t k = fields.size();
                if (name.size() > 1u && name[0] == '#') {
                    k = static_cast<std::size_t>(std::atoi(name.c_str() + 1));
                } else {
                    for (std::size_t j = 0; j < fields.size(); ++j) {
                        if (fields[j].find_first_not_of(" \t") != std::string::npos &&
                            fields[j].substr(fields[j].find_first_not_of(" \t")) == name) {
                            k = j;
                        }
                    }
                }
                if (k >= fields.size()) {
                    *message = path + ": no column " + name;
                    return false;
                }
                index.push_back(k);
            }
            continue;
        }
        for (std::size_t c = 0; c < names.size(); ++c) {
            double v = 0.0;
            std::string f = index[c] < fields.size() ? fields[index[c]] : "";
            const std::size_t b = f.find_first_not_of(" \t");
            const std::size_t e = f.find_last_not_of(" \t");
            f = b == std::string::npos ? "" : f.substr(b, e - b + 1u);
            if (!parse_number(f.c_str(), &v)) {
                *message = path + ":" + std::to_string(lineno) + ": not a number in column " +
                           names[c];
                return false;
            }
            (*columns)[c].push_back(v);
        }
    }
    if (index.empty() || (*columns)[0].size() < 2u) {
        *message = path + ": fewer than two rows";
        return false;
    }
    return true;
}

// Linear interpolation of (t, y) at @p time, held outside.
double interpolate(const std::vector<double> &t, const std::vector<double> &y, double time,
                   std::size_t *cursor)
{
    if (time <= t.front()) return y.front();
    if (time >= t.back()) return y.back();
    std::size_t i = *cursor < t.size() && t[*cursor] <= time ? *cursor : 0u;
    while (i + 1u < t.size() && t[i + 1u] <= time) ++i;
    *cursor = i;
    const double s = (time - t[i]) / (t[i + 1u] - t[i]);
    return y[i] + s * (y[i + 1u] - y[i]);
}

bool write_drive(const std::string &path, double t0, double dt, const std::vector<double> &d,
                 std::string *message)
{
    std::FILE *f = std::fopen(path.c_str(), "w");
    if (f == nullptr) {
        *message = "cannot write " + path + ": " + std::strerror(errno);
        return false;
    }
    std::fputs("time_s,position_m\n", f);
    for (std::size_t i = 0; i < d.size(); ++i) {
        std::fprintf(f, "%.9g,%.12g\n", t0 + static_cast<double>(i) * dt, d[i]);
    }
    if (std::fclose(f) != 0) {
        *message = "write error on " + path;
        return false;
    }
    return true;
}

// One run's row of the metrics and the table.
struct IterationRow {
    long iteration = 0;
    double max_abs_error_m = NAN;      // true position against the target, metrics window
    double rms_error_m = NAN;
    double measured_max_error_m = NAN; // measured position against the target (corrected part)
    double measured_rms_error_m = NAN;
    double correction_rms_m = NAN;     // of the update computed after this run
    double correction_max_m = NAN;
    double gain = NAN;                 // g of that update
    double max_abs_position_m = NAN;
    double max_abs_u_V = NAN;
    unsigned long saturated_ticks = 0;
    unsigned long faults = 0;
    unsigned long clipped = 0;
};

void json_number(std::FILE *f, const char *key, double v, bool comma = true)
{
    if (std::isfinite(v)) {
        std::fprintf(f, "\"%s\": %.9g%s", key, v, comma ? ", " : "");
    } else {
        std::fprintf(f, "\"%s\": null%s", key, comma ? ", " : "");
    }
}

void json_row(std::FILE *f, const IterationRow &r)
{
    std::fprintf(f, "{\"iteration\": %ld, ", r.iteration);
    json_number(f, "max_abs_error_m", r.max_abs_error_m);
    json_number(f, "rms_error_m", r.rms_error_m);
    json_number(f, "measured_max_abs_error_m", r.measured_max_error_m);
    json_number(f, "measured_rms_error_m", r.measured_rms_error_m);
    json_number(f, "correction_rms_m", r.correction_rms_m);
    json_number(f, "correction_max_abs_m", r.correction_max_m);
    json_number(f, "gain", r.gain);
    json_number(f, "max_abs_position_m", r.max_abs_position_m);
    json_number(f, "max_abs_u_V", r.max_abs_u_V);
    std::fprintf(f, "\"saturated_ticks\": %lu, \"faults\": %lu, \"clipped_samples\": %lu}",
                 r.saturated_ticks, r.faults, r.clipped);
}

bool write_metrics(const std::string &path, const TwrOptions &t, const std::string &mode,
                   const std::vector<IterationRow> &rows, const IterationRow *identification,
                   const sdre_twr::DriveCorrection *corr, bool converged, std::string *message)
{
    std::FILE *f = std::fopen(path.c_str(), "w");
    if (f == nullptr) {
        *message = "cannot write " + path + ": " + std::strerror(errno);
        return false;
    }
    std::fprintf(f, "{\n  \"tool\": \"sdre-twr\", \"mode\": \"%s\", ", mode.c_str());
    json_number(f, "gain", t.correction.gain);
    json_number(f, "settled_gain", t.correction.settled_gain);
    json_number(f, "settled_after", static_cast<double>(t.correction.settled_after));
    json_number(f, "bandwidth_hz", t.correction.bandwidth_hz);
    json_number(f, "regularisation", t.correction.regularisation);
    json_number(f, "start_s", t.correction.start_s);
    json_number(f, "excitation_rms_m", t.excitation_m);
    std::fprintf(f, "\"converged\": %s,\n", converged ? "true" : "false");
    if (identification != nullptr) {
        std::fputs("  \"identification\": ", f);
        json_row(f, *identification);
        std::fputs(",\n", f);
    }
    if (corr != nullptr) {
        // the estimate of H the corrections used, at a few frequencies
        std::fputs("  \"frequency_response\": [", f);
        const double freqs[] = {0.5, 1.0, 2.0, 3.0, 5.0, 7.0, 10.0, 15.0, 20.0, 30.0, 50.0};
        bool first = true;
        for (double fr : freqs) {
            const std::size_t bin =
                static_cast<std::size_t>(std::lround(fr / corr->bin_hz(1u)));
            if (bin > corr->fft_size() / 2u) continue;
            const std::complex<double> h = corr->response(bin);
            std::fprintf(f, "%s\n    {", first ? "" : ",");
            json_number(f, "frequency_hz", corr->bin_hz(bin));
            json_number(f, "gain", std::abs(h));
            json_number(f, "phase_deg", std::arg(h) * 180.0 / 3.14159265358979323846, false);
            std::fputs("}", f);
            first = false;
        }
        std::fputs("\n  ],\n", f);
    }
    std::fputs("  \"iterations\": [\n", f);
    for (std::size_t i = 0; i < rows.size(); ++i) {
        std::fputs("    ", f);
        json_row(f, rows[i]);
        std::fputs(i + 1u < rows.size() ? ",\n" : "\n", f);
    }
    std::fputs("  ]\n}\n", f);
    if (std::fclose(f) != 0) {
        *message = "write error on " + path;
        return false;
    }
    return true;
}

// What a run's ticks hand over: the target and the measured position for the correction, and
// the true position's error against the target over [metrics_start_s, end_s) for the metrics.
struct Recorder {
    std::vector<double> target;
    std::vector<double> measured;
    double metrics_start_s = 0.0;
    double end_s = INFINITY;
    double max_abs_error_m = 0.0;
    double sum_sq = 0.0;
    std::size_t window = 0;
};

void record_tick(void *user, const sdre_sim_tick *tick)
{
    Recorder *rec = static_cast<Recorder *>(user);
    rec->target.push_back(tick->setpoint.position_m);
    rec->measured.push_back(tick->report->position_m);  // the reading, never the plant's state
    if (tick->time_s >= rec->metrics_start_s && tick->time_s < rec->end_s) {
        const double err = tick->true_state[SDRE_X_Y] - tick->setpoint.position_m;
        rec->max_abs_error_m = std::max(rec->max_abs_error_m, std::fabs(err));
        rec->sum_sq += err * err;
        ++rec->window;
    }
}

void print_header(bool quiet)
{
    if (!quiet) {
        std::printf("%4s %12s %12s %14s %14s %8s\n", "run", "max|e| mm", "rms e mm",
                    "meas max mm", "corr rms mm", "faults");
    }
}

void print_row(bool quiet, const IterationRow &r)
{
    if (!quiet) {
        std::printf("%4ld %12.4f %12.4f %14.4f %14.5f %8lu\n", r.iteration,
                    1e3 * r.max_abs_error_m, 1e3 * r.rms_error_m, 1e3 * r.measured_max_error_m,
                    1e3 * r.correction_rms_m, r.faults);
        std::fflush(stdout);
    }
}

// Rig: the identification drive for a second run, the drive plus the broadband excitation.
int excitation_mode(TwrOptions &t)
{
    std::string message;
    std::vector<std::vector<double>> drive;
    if (t.drive_in.empty()) {
        std::fprintf(stderr, "sdre-twr: --excitation-out needs --drive\n");
        return kExitUsage;
    }
    if (!read_columns(t.drive_in, {"#0", "#1"}, &drive, &message)) {
        std::fprintf(stderr, "sdre-twr: %s\n", message.c_str());
        return kExitFile;
    }
    const std::vector<double> &td = drive[0];
    const std::size_t n = td.size();
    const double dt = (td.back() - td.front()) / static_cast<double>(n - 1u);
    sdre_twr::CorrectionConfig cfg = t.correction;
    cfg.sample_period_s = dt;
    cfg.start_s = t.start_given ? t.correction.start_s - td.front() : 0.0;
    std::vector<double> d = sdre_twr::excitation(cfg, n, t.excitation_m, 0.1,
                                                 3.0 * cfg.bandwidth_hz, 1u);
    for (std::size_t i = 0; i < n; ++i) {
        d[i] += drive[1][i];
    }
    if (!write_drive(t.excitation_out, td.front(), dt, d, &message)) {
        std::fprintf(stderr, "sdre-twr: %s\n", message.c_str());
        return kExitFile;
    }
    return 0;
}

int rig_mode(TwrOptions &t)
{
    std::string message;
    std::vector<std::vector<double>> drive, target, log;
    if (t.drive_in.empty() || t.target_in.empty() || t.drive_out.empty()) {
        std::fprintf(stderr, "sdre-twr: --from-log needs --drive, --target and --drive-out\n");
        return kExitUsage;
    }
    if (!read_columns(t.drive_in, {"#0", "#1"}, &drive, &message) ||
        !read_columns(t.target_in, {"#0", "#1"}, &target, &message) ||
        !read_columns(t.from_log, {"time_s", t.log_position_column}, &log, &message)) {
        std::fprintf(stderr, "sdre-twr: %s\n", message.c_str());
        return kExitFile;
    }
    const std::vector<double> &td = drive[0];
    const std::size_t n = td.size();
    const double dt = (td.back() - td.front()) / static_cast<double>(n - 1u);
    for (std::size_t i = 1; i < n; ++i) {
        if (!(std::fabs(td[i] - td.front() - static_cast<double>(i) * dt) <= 1e-6 * dt)) {
            std::fprintf(stderr, "sdre-twr: %s: not uniformly sampled at row %zu\n",
                         t.drive_in.c_str(), i + 1u);
            return kExitFile;
        }
    }
    if (n < 16u) {
        std::fprintf(stderr, "sdre-twr: %s: fewer than 16 samples\n", t.drive_in.c_str());
        return kExitFile;
    }
    // target and measurement on the drive's grid
    std::vector<double> r(n), y(n);
    std::size_t cr = 0, cy = 0;
    for (std::size_t i = 0; i < n; ++i) {
        r[i] = interpolate(target[0], target[1], td[i], &cr);
        y[i] = interpolate(log[0], log[1], td[i], &cy);
    }
    t.correction.sample_period_s = dt;
    if (!t.start_given) {
        t.correction.start_s = 0.0;
    }
    sdre_twr::CorrectionConfig cfg = t.correction;
    cfg.start_s = t.correction.start_s - td.front();
    sdre_twr::DriveCorrection corr(cfg, n);
    if (!t.pair_log.empty()) {
        std::vector<std::vector<double>> pair_drive, pair_log;
        if (!read_columns(t.pair_drive, {"#0", "#1"}, &pair_drive, &message) ||
            !read_columns(t.pair_log, {"time_s", t.log_position_column}, &pair_log, &message)) {
            std::fprintf(stderr, "sdre-twr: %s\n", message.c_str());
            return kExitFile;
        }
        std::vector<double> dp(n), yp(n);
        std::size_t cd = 0, cp = 0;
        for (std::size_t i = 0; i < n; ++i) {
            dp[i] = interpolate(pair_drive[0], pair_drive[1], td[i], &cd);
            yp[i] = interpolate(pair_log[0], pair_log[1], td[i], &cp);
        }
        corr.add_pair(drive[1], y, dp, yp);
    }
    const sdre_twr::CorrectionStep step = corr.next(drive[1], r, y);
    IterationRow row;
    row.iteration = 1;
    row.gain = t.correction.gain; // one update: the caller's schedule
    row.measured_max_error_m = step.measured_max_error_m;
    row.measured_rms_error_m = step.measured_rms_error_m;
    row.correction_rms_m = step.correction_rms_m;
    row.correction_max_m = step.correction_max_m;
    row.clipped = step.clipped;
    print_header(t.quiet);
    print_row(t.quiet, row);
    if (!write_drive(t.drive_out, td.front(), dt, step.next_drive, &message) ||
        (!t.metrics.empty() &&
         !write_metrics(t.metrics, t, "rig", {row}, nullptr, &corr, false, &message))) {
        std::fprintf(stderr, "sdre-twr: %s\n", message.c_str());
        return kExitFile;
    }
    return 0;
}

int sim_mode(TwrOptions &t, std::vector<char *> &rest)
{
    static sdre_sil_options options;  // large: off the stack
    static sdre_sil_result result;
    char message[SDRE_SIL_MESSAGE_MAX];
    sdre_sil_options_default(&options);
    const sdre_sil_option_status parsed = sdre_sil_options_parse_args(
        &options, static_cast<int>(rest.size()), rest.data(), message, sizeof(message));
    if (parsed != SDRE_SIL_OPTION_SET) {
        std::fprintf(stderr, "sdre-twr: %s\n", message);
        return kExitUsage;
    }
    if (options.help || t.help) {
        usage(stdout);
        std::puts("\nsdre-sil options:");
        sdre_sil_options_usage(stdout);
        return 0;
    }
    if (options.version) {
        std::printf("sdre-twr %s\n", SDRE_VERSION_STRING);
        return 0;
    }
    if (options.metrics_path[0] != '\0') {
        std::fprintf(stderr, "sdre-twr: --metrics is sdre-twr's (per run)\n");
        return kExitUsage;
    }
    options.quiet = true;
    const uint64_t seed = options.sil.rig.seed;
    // A probe run (sdre-sil's own, uncorrected) gives the test's duration and metrics window.
    // Every run then goes on past that end by a tail, so that the smoother's preview and the
    // correction's reach find the target there, not the end of the table.
    {
        const sdre_sil_run_status status = sdre_sil_run(&options, nullptr, &result, message,
                                                        sizeof(message));
        if (status != SDRE_SIL_RUN_COMPLETED) {
            std::fprintf(stderr, "sdre-twr: %s\n", message);
            return static_cast<int>(status);
        }
    }
    const double test_end_s = result.config.duration_s;
    const double metrics_start_s = result.config.metrics_start_s;
    const double dt = result.config.rig.tick_s;
    const double tail_s =
        0.5 + 2.0 * SDRE_TRAJECTORY_KERNEL_HB / options.trajectory_bandwidth_hz;
    options.duration_s = test_end_s + tail_s;
    t.correction.sample_period_s = dt;
    t.correction.stroke_m = result.config.rig.plant.stroke_limit_m;
    if (!t.start_given) {
        t.correction.start_s = metrics_start_s;
    }
    t.correction.end_s = test_end_s;
    t.correction.end_fade_s = 0.5 * tail_s;

    std::vector<IterationRow> rows;
    std::vector<double> drive, target, times;
    sdre_sim_trajectory table = {nullptr, nullptr, 0u};
    std::unique_ptr<sdre_twr::DriveCorrection> corr;
    IterationRow identification;
    bool have_identification = false;
    bool converged = false;
    int exit_status = 0;
    std::string err;
    print_header(t.quiet);
    // The correction learns the drive from the file itself; a speed-shaped first run would
    // start it from another table than the later runs, whose drive is never reshaped.
    options.speed_shaping_command_V = 0.0;
    for (long k = 1; k <= t.iterations; ++k) {
        Recorder rec;
        rec.metrics_start_s = metrics_start_s - 1e-9 * dt;
        rec.end_s = test_end_s - 0.5 * dt;
        sdre_sil_hooks hooks = {record_tick, &rec, nullptr, nullptr};
        options.sil.rig.seed = seed + static_cast<uint64_t>(k - 1);
        options.drive = k == 1 ? nullptr : &table;
        const sdre_sil_run_status status = sdre_sil_run(&options, &hooks, &result, message,
                                                        sizeof(message));
        if (status != SDRE_SIL_RUN_COMPLETED) {
            std::fprintf(stderr, "sdre-twr: run %ld: %s\n", k, message);
            exit_status = static_cast<int>(status);
            break;
        }
        IterationRow row;
        row.iteration = k;
        row.max_abs_error_m = rec.max_abs_error_m;
        row.rms_error_m = rec.window > 0u ? std::sqrt(rec.sum_sq / static_cast<double>(rec.window))
                                          : static_cast<double>(NAN);
        row.max_abs_position_m = result.metrics.max_abs_position_run_m;
        row.max_abs_u_V = result.metrics.max_abs_u_run_V;
        row.saturated_ticks = result.metrics.saturated_ticks;
        row.faults = result.metrics.faults_seen;
        if (k == 1) {
            // the first run's target, sampled on the tick grid, is the uncorrected drive
            target = rec.target;
            drive = rec.target;
            times.resize(drive.size());
            for (std::size_t i = 0; i < times.size(); ++i) {
                times[i] = static_cast<double>(i) * dt;
            }
            try {
                corr.reset(new sdre_twr::DriveCorrection(t.correction, drive.size()));
            } catch (const std::exception &e) {
                std::fprintf(stderr, "sdre-twr: %s\n", e.what());
                return kExitUsage;
            }
        }
        if (rec.measured.size() != drive.size()) {
            std::fprintf(stderr, "sdre-twr: run %ld: %zu ticks, the first had %zu\n", k,
                         rec.measured.size(), drive.size());
            exit_status = kExitFile;
            break;
        }
        if (k == 1 && t.excitation_m > 0.0) {
            // the identification run: the target plus broadband noise; H from its difference
            // with run 1 (the corrections' own differences carry the noise they were computed
            // from, which would bias the estimate)
            std::vector<double> probe = sdre_twr::excitation(
                t.correction, drive.size(), t.excitation_m, 0.1, 3.0 * t.correction.bandwidth_hz,
                static_cast<unsigned long long>(seed));
            for (std::size_t i = 0; i < probe.size(); ++i) {
                probe[i] += drive[i];
            }
            sdre_sim_trajectory probe_table = {times.data(), probe.data(), probe.size()};
            Recorder id;
            id.metrics_start_s = rec.metrics_start_s;
            id.end_s = rec.end_s;
            sdre_sil_hooks id_hooks = {record_tick, &id, nullptr, nullptr};
            options.sil.rig.seed = seed + static_cast<uint64_t>(t.iterations);
            options.drive = &probe_table;
            const sdre_sil_run_status id_status =
                sdre_sil_run(&options, &id_hooks, &result, message, sizeof(message));
            if (id_status != SDRE_SIL_RUN_COMPLETED || id.measured.size() != drive.size()) {
                std::fprintf(stderr, "sdre-twr: identification run: %s\n",
                             id_status != SDRE_SIL_RUN_COMPLETED ? message : "tick count");
                exit_status = id_status != SDRE_SIL_RUN_COMPLETED ? static_cast<int>(id_status)
                                                                  : kExitFile;
                break;
            }
            identification.iteration = 0;
            identification.max_abs_error_m = id.max_abs_error_m;
            identification.rms_error_m =
                id.window > 0u ? std::sqrt(id.sum_sq / static_cast<double>(id.window)) : NAN;
            identification.max_abs_position_m = result.metrics.max_abs_position_run_m;
            identification.max_abs_u_V = result.metrics.max_abs_u_run_V;
            identification.saturated_ticks = result.metrics.saturated_ticks;
            identification.faults = result.metrics.faults_seen;
            have_identification = true;
            if (identification.faults != 0u) {
                std::fprintf(stderr, "sdre-twr: the identification run latched faults 0x%lx (%s)\n",
                             identification.faults, result.fault_names_text);
                exit_status = kExitFault;
                break;
            }
            corr->add_pair(drive, rec.measured, probe, id.measured);
        }
        // the schedule: settled_after updates at gain, then settled_gain (both checked with
        // the options)
        if (k == t.correction.settled_after + 1) {
            corr->set_gain(t.correction.settled_gain);
        }
        row.gain = corr->gain();
        const sdre_twr::CorrectionStep step = corr->next(drive, target, rec.measured);
        row.measured_max_error_m = step.measured_max_error_m;
        row.measured_rms_error_m = step.measured_rms_error_m;
        row.correction_rms_m = step.correction_rms_m;
        row.correction_max_m = step.correction_max_m;
        row.clipped = step.clipped;
        rows.push_back(row);
        print_row(t.quiet, row);
        if (row.faults != 0u) {
            std::fprintf(stderr, "sdre-twr: run %ld latched faults 0x%lx (%s)\n", k, row.faults,
                         result.fault_names_text);
            exit_status = kExitFault;
            break;
        }
        if (k == t.iterations) {
            break;  // the drive that ran last is the result
        }
        if (t.tolerance_m > 0.0 && step.correction_rms_m < t.tolerance_m) {
            converged = true;
            break;
        }
        drive = step.next_drive;
        table.time_s = times.data();
        table.position_m = drive.data();
        table.count = drive.size();
    }
    if (!t.drive_out.empty() && !drive.empty() &&
        !write_drive(t.drive_out, 0.0, dt, drive, &err)) {
        std::fprintf(stderr, "sdre-twr: %s\n", err.c_str());
        return kExitFile;
    }
    if (!t.metrics.empty() &&
        !write_metrics(t.metrics, t, "simulated", rows, have_identification ? &identification : nullptr,
                       corr.get(), converged, &err)) {
        std::fprintf(stderr, "sdre-twr: %s\n", err.c_str());
        return kExitFile;
    }
    return exit_status;
}

}  // namespace

int main(int argc, char **argv)
{
    TwrOptions t;
    std::vector<char *> rest;
    std::string message;
    if (!parse_twr_args(argc, argv, &t, &rest, &message)) {
        std::fprintf(stderr, "sdre-twr: %s\n", message.c_str());
        usage(stderr);
        return kExitUsage;
    }
    if (!t.excitation_out.empty() && t.from_log.empty()) {
        return excitation_mode(t);
    }
    if (!t.from_log.empty()) {
        if (t.help) {
            usage(stdout);
            return 0;
        }
        return rig_mode(t);
    }
    return sim_mode(t, rest);
}
