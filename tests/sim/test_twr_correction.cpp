// The drive correction (tools/twr/sdre_twr_correction.hpp) against a loop whose response is
// known in closed form: a first-order lag of 40 ms behind a two-sample delay, y_k = a y_{k-1} +
// (1 - a) d_{k-2}, H(f) = (1 - a) z^-2 / (1 - a z^-1), z = exp(j 2 pi f dt).
#include <cmath>
#include <complex>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "sdre_twr_correction.hpp"

namespace {

const double kPi = 3.14159265358979323846;
const double kDt = 1e-3;
const double kTau = 0.04;
int failures = 0;

void check(bool ok, const char *what, double value, double bound)
{
    std::printf("%s %s: %.6g (bound %.6g)\n", ok ? "ok  " : "FAIL", what, value, bound);
    if (!ok) {
        ++failures;
    }
}

std::vector<double> loop(const std::vector<double> &d)
{
    const double a = std::exp(-kDt / kTau);
    std::vector<double> y(d.size(), 0.0);
    for (std::size_t k = 2; k < d.size(); ++k) {
        y[k] = a * y[k - 1u] + (1.0 - a) * d[k - 2u];
    }
    return y;
}

std::complex<double> loop_response(double f)
{
    const double a = std::exp(-kDt / kTau);
    const std::complex<double> zinv = std::polar(1.0, -2.0 * kPi * f * kDt);
    return (1.0 - a) * zinv * zinv / (1.0 - a * zinv);
}

double max_abs_between(const std::vector<double> &x, std::size_t from, std::size_t to)
{
    double m = 0.0;
    for (std::size_t i = from; i < to; ++i) {
        m = std::fmax(m, std::fabs(x[i]));
    }
    return m;
}

}  // namespace

int main()
{
    const std::size_t n = 8000;  // 8 s
    sdre_twr::CorrectionConfig cfg;
    cfg.sample_period_s = kDt;
    cfg.gain = 0.8;
    cfg.bandwidth_hz = 10.0;
    cfg.start_s = 1.0;
    cfg.end_s = 7.0;
    cfg.end_fade_s = 0.5;
    // the target: 1 Hz and 3 Hz, faded in and out with the weight so that it starts at rest
    std::vector<double> r(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double t = static_cast<double>(i) * kDt;
        const double env = t < 0.5 ? 0.0 : t < 1.0 ? 0.5 - 0.5 * std::cos(2.0 * kPi * (t - 0.5))
                           : t < 7.0 ? 1.0 : t < 7.5 ? 0.5 + 0.5 * std::cos(2.0 * kPi * (t - 7.0))
                                                  : 0.0;
        r[i] = env * (0.03 * std::sin(2.0 * kPi * t) + 0.005 * std::sin(2.0 * kPi * 3.0 * t));
    }

    // identification: the pair (r, r + excitation) gives H within 2 % where it is excited (the
    // +/- 0.25 Hz average and the taper bias it by about 1 %)
    sdre_twr::DriveCorrection corr(cfg, n);
    check(std::abs(corr.response(100) - 1.0) == 0.0, "H before any pair is 1",
          std::abs(corr.response(100) - 1.0), 0.0);
    const std::vector<double> p = sdre_twr::excitation(cfg, n, 2e-4, 0.1, 30.0, 7u);
    double p_sq = 0.0;
    for (double v : p) p_sq += v * v;
    check(std::fabs(std::sqrt(p_sq / static_cast<double>(n)) - 2e-4) < 1e-9,
          "excitation rms (m)", std::sqrt(p_sq / static_cast<double>(n)), 2e-4);
    check(p[0] == 0.0 && p[n - 1u] == 0.0, "excitation starts and ends at rest",
          std::fabs(p[0]) + std::fabs(p[n - 1u]), 0.0);
    std::vector<double> d_id(n);
    for (std::size_t i = 0; i < n; ++i) d_id[i] = r[i] + p[i];
    corr.add_pair(r, loop(r), d_id, loop(d_id));
    for (double f : {1.0, 5.0, 10.0, 20.0}) {
        const std::size_t bin = static_cast<std::size_t>(std::lround(f / corr.bin_hz(1u)));
        const std::complex<double> h = corr.response(bin);
        const std::complex<double> h_true = loop_response(corr.bin_hz(bin));
        char what[64];
        std::snprintf(what, sizeof what, "|H - H_true| / |H_true| at %g Hz", f);
        check(std::abs(h - h_true) / std::abs(h_true) < 0.02, what,
              std::abs(h - h_true) / std::abs(h_true), 0.02);
    }
    // L's low-pass, where H = 1 (no pair yet): g / (1 + (f/B)^4) / (1 + eps) at 5, 10, 100 Hz
    {
        sdre_twr::DriveCorrection fresh(cfg, n);
        for (double f : {5.0, 10.0, 100.0}) {
            const std::size_t bin = static_cast<std::size_t>(std::lround(f / fresh.bin_hz(1u)));
            const double x = fresh.bin_hz(bin) / cfg.bandwidth_hz;
            const double expected = cfg.gain / (1.0 + x * x * x * x) / (1.0 + cfg.regularisation);
            char what[64];
            std::snprintf(what, sizeof what, "|L| at %g Hz with H = 1", f);
            check(std::fabs(std::abs(fresh.learning(bin)) - expected) <= 1e-12 * expected, what,
                  std::abs(fresh.learning(bin)), expected);
        }
    }
    // iterations: the error inside the window falls below 1e-3 of the first run's in 5 updates
    // (|1 - L H| <= 1 - g/(1 + eps) ~ 0.21 up to a few Hz) and stays there over 20
    std::vector<double> d = r;
    const std::size_t from = 1000, to = 7000;
    double first = 0.0, fifth = 0.0, worst_late = 0.0;
    for (int k = 1; k <= 20; ++k) {
        const std::vector<double> y = loop(d);
        std::vector<double> e(n);
        for (std::size_t i = 0; i < n; ++i) e[i] = y[i] - r[i];
        const double m = max_abs_between(e, from, to);
        if (k == 1) first = m;
        if (k == 6) fifth = m;
        if (k > 6) worst_late = std::fmax(worst_late, m);
        const sdre_twr::CorrectionStep step = corr.next(d, r, y);
        if (k == 1) {
            check(std::fabs(step.measured_max_error_m - m) < 1e-15,
                  "measured max error of the window (m)", step.measured_max_error_m, m);
        }
        d = step.next_drive;
    }
    check(first > 1e-3, "run 1 max error (m)", first, 1e-3);
    check(fifth < 1e-3 * first, "run 6 (5 updates) max error (m)", fifth, 1e-3 * first);
    check(worst_late <= fifth * 1.01, "runs 7-20 max error (m)", worst_late, fifth * 1.01);

    // set_gain: the update is linear in g, so the correction at 0.4 is half that at 0.8 on the
    // same run, to rounding; outside (0, 2) it throws and keeps g
    {
        sdre_twr::DriveCorrection at_gain(cfg, n), at_half(cfg, n);
        const std::vector<double> y = loop(r);
        at_half.set_gain(0.5 * cfg.gain);
        const sdre_twr::CorrectionStep full = at_gain.next(r, r, y);
        const sdre_twr::CorrectionStep half = at_half.next(r, r, y);
        check(std::fabs(half.correction_rms_m - 0.5 * full.correction_rms_m) <=
                  1e-12 * full.correction_rms_m,
              "correction rms at half the gain (m)", half.correction_rms_m,
              0.5 * full.correction_rms_m);
        bool threw = false;
        try {
            at_half.set_gain(2.0);
        } catch (const std::invalid_argument &) {
            threw = true;
        }
        const sdre_twr::CorrectionStep again = at_half.next(r, r, y);
        check(threw && again.correction_rms_m == half.correction_rms_m,
              "set_gain(2) refused, the gain kept", again.correction_rms_m, half.correction_rms_m);
    }

    // the stroke clips the drive
    {
        sdre_twr::CorrectionConfig tight = cfg;
        tight.stroke_m = 0.02;
        sdre_twr::DriveCorrection clipped(tight, n);
        const sdre_twr::CorrectionStep step = clipped.next(r, r, loop(r));
        check(max_abs_between(step.next_drive, 0, n) <= 0.02 && step.clipped > 0u,
              "drive clipped to the stroke (m)", max_abs_between(step.next_drive, 0, n), 0.02);
    }
    return failures == 0 ? 0 : 1;
}
