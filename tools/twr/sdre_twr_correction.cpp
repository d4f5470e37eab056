// Iterative drive correction: frequency response estimate and update (sdre_twr_correction.hpp).
#include "sdre_twr_correction.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <unsupported/Eigen/FFT>

namespace sdre_twr {

namespace {

const double kPi = 3.14159265358979323846;

// Tukey taper: cosine ramps over the first and the last 10 % of the record.
std::vector<double> tukey(std::size_t n)
{
    std::vector<double> w(n, 1.0);
    const std::size_t ramp = std::max<std::size_t>(1u, n / 10u);
    for (std::size_t i = 0; i < ramp && i < n; ++i) {
        const double v = 0.5 - 0.5 * std::cos(kPi * (static_cast<double>(i) + 0.5) /
                                              static_cast<double>(ramp));
        w[i] = v;
        w[n - 1u - i] = v;
    }
    return w;
}

std::vector<std::complex<double>> spectrum(const std::vector<double> &x, std::size_t fft_size)
{
    std::vector<double> padded(fft_size, 0.0);
    std::copy(x.begin(), x.end(), padded.begin());
    Eigen::FFT<double> fft;
    std::vector<std::complex<double>> out;
    fft.fwd(out, padded);
    return out;
}

// The error's weight at @p t: 0 before start_s / 2, a cosine fade-in up to start_s, 1, and past
// end_s (when > 0) a cosine fade-out over end_fade_s.
double error_weight(const CorrectionConfig &c, double t)
{
    const double fade_from_s = 0.5 * c.start_s;
    if (t < fade_from_s) {
        return 0.0;
    }
    if (t < c.start_s) {
        return 0.5 - 0.5 * std::cos(kPi * (t - fade_from_s) / (c.start_s - fade_from_s));
    }
    if (c.end_s > 0.0 && t > c.end_s) {
        const double s = (t - c.end_s) / c.end_fade_s;
        return s < 1.0 ? 0.5 + 0.5 * std::cos(kPi * s) : 0.0;
    }
    return 1.0;
}

}  // namespace

std::size_t next_power_of_two(std::size_t n)
{
    std::size_t p = 1u;
    while (p < n) {
        p *= 2u;
    }
    return p;
}

DriveCorrection::DriveCorrection(const CorrectionConfig &config, std::size_t samples)
    : config_(config), samples_(samples), fft_size_(next_power_of_two(2u * samples)),
      smoothing_bins_(0u)
{
    if (samples < 16u || !(config.sample_period_s > 0.0) || !(config.bandwidth_hz > 0.0) ||
        !(config.gain > 0.0) || !(config.gain < 2.0) || !(config.regularisation > 0.0) ||
        !(config.smoothing_hz >= 0.0) || (config.end_s > 0.0 && !(config.end_fade_s > 0.0))) {
        throw std::invalid_argument("drive correction: at least 16 samples, a period and a "
                                    "bandwidth > 0, 0 < gain < 2, regularisation > 0");
    }
    smoothing_bins_ = static_cast<std::size_t>(config.smoothing_hz / bin_hz(1u));
    cross_.assign(fft_size_ / 2u + 1u, std::complex<double>(0.0, 0.0));
    drive_power_.assign(fft_size_ / 2u + 1u, 0.0);
    cross_smooth_ = cross_;
    drive_power_smooth_ = drive_power_;
    measured_power_ = drive_power_;
    residual_smooth_ = drive_power_;
}

double DriveCorrection::bin_hz(std::size_t bin) const
{
    return static_cast<double>(bin) / (static_cast<double>(fft_size_) * config_.sample_period_s);
}

void DriveCorrection::add_pair(const std::vector<double> &drive_a,
                               const std::vector<double> &measured_a,
                               const std::vector<double> &drive_b,
                               const std::vector<double> &measured_b)
{
    if (drive_a.size() != samples_ || measured_a.size() != samples_ ||
        drive_b.size() != samples_ || measured_b.size() != samples_) {
        throw std::invalid_argument("drive correction: a record of another length");
    }
    const std::vector<double> w = tukey(samples_);
    std::vector<double> dw(samples_), yw(samples_);
    for (std::size_t i = 0; i < samples_; ++i) {
        dw[i] = w[i] * (drive_b[i] - drive_a[i]);
        yw[i] = w[i] * (measured_b[i] - measured_a[i]);
    }
    const std::vector<std::complex<double>> d = spectrum(dw, fft_size_);
    const std::vector<std::complex<double>> y = spectrum(yw, fft_size_);
    const std::size_t half = fft_size_ / 2u;
    // the measurement's white noise: what the difference holds from 0.3 fs to fs/2, where the
    // loop moves nothing
    double noise = 0.0;
    std::size_t noise_bins = 0;
    for (std::size_t b = 0; b <= half; ++b) {
        cross_[b] += y[b] * std::conj(d[b]);
        drive_power_[b] += std::norm(d[b]);
        measured_power_[b] += std::norm(y[b]);
        if (bin_hz(b) * config_.sample_period_s >= 0.3) {
            noise += std::norm(y[b]);
            ++noise_bins;
        }
    }
    noise_power_ += noise / static_cast<double>(noise_bins);
    // moving averages over +/- smoothing_bins_ (prefix sums)
    std::vector<std::complex<double>> cs(half + 2u, std::complex<double>(0.0, 0.0));
    std::vector<double> ps(half + 2u, 0.0), ys(half + 2u, 0.0);
    for (std::size_t b = 0; b <= half; ++b) {
        cs[b + 1u] = cs[b] + cross_[b];
        ps[b + 1u] = ps[b] + drive_power_[b];
        ys[b + 1u] = ys[b] + measured_power_[b];
    }
    for (std::size_t b = 0; b <= half; ++b) {
        const std::size_t lo = b > smoothing_bins_ ? b - smoothing_bins_ : 0u;
        const std::size_t hi = std::min(half, b + smoothing_bins_);
        const double count = static_cast<double>(hi - lo + 1u);
        cross_smooth_[b] = (cs[hi + 1u] - cs[lo]) / count;
        drive_power_smooth_[b] = (ps[hi + 1u] - ps[lo]) / count;
        // what the drive does not explain: noise, and the target's own response changed by
        // the excitation (largest at the target's frequencies)
        const double explained = drive_power_smooth_[b] > 0.0
                                     ? std::norm(cross_smooth_[b]) / drive_power_smooth_[b]
                                     : 0.0;
        residual_smooth_[b] = std::max(0.0, (ys[hi + 1u] - ys[lo]) / count - explained);
    }
    ++pairs_;
}

std::complex<double> DriveCorrection::response(std::size_t bin) const
{
    if (pairs_ == 0u) {
        return {1.0, 0.0};
    }
    const double averaged = static_cast<double>(2u * smoothing_bins_ + 1u);
    const double lambda =
        10.0 * std::max(residual_smooth_[bin], noise_power_) / averaged + 1e-300;
    return (cross_smooth_[bin] + lambda) / (drive_power_smooth_[bin] + lambda);
}

void DriveCorrection::set_gain(double gain)
{
    if (!(gain > 0.0) || !(gain < 2.0)) {
        throw std::invalid_argument("drive correction: 0 < gain < 2");
    }
    config_.gain = gain;
}

std::complex<double> DriveCorrection::learning(std::size_t bin) const
{
    const std::complex<double> h = response(bin);
    const double x = bin_hz(bin) / config_.bandwidth_hz;
    const double q = 1.0 / (1.0 + x * x * x * x);
    return config_.gain * q * std::conj(h) / (std::norm(h) + config_.regularisation);
}

CorrectionStep DriveCorrection::next(const std::vector<double> &drive,
                                     const std::vector<double> &target,
                                     const std::vector<double> &measured) const
{
    if (drive.size() != samples_ || target.size() != samples_ ||
        measured.size() != samples_) {
        throw std::invalid_argument("drive correction: a record of another length");
    }
    CorrectionStep step;
    std::vector<double> e(samples_, 0.0);
    double sum_sq = 0.0;
    std::size_t counted = 0;
    for (std::size_t i = 0; i < samples_; ++i) {
        const double t = static_cast<double>(i) * config_.sample_period_s;
        const double err = target[i] - measured[i];
        const double weight = error_weight(config_, t);
        if (t >= config_.start_s && !(config_.end_s > 0.0 && t > config_.end_s)) {
            step.measured_max_error_m = std::max(step.measured_max_error_m, std::fabs(err));
            sum_sq += err * err;
            ++counted;
        }
        e[i] = weight * err;
    }
    if (counted > 0u) {
        step.measured_rms_error_m = std::sqrt(sum_sq / static_cast<double>(counted));
    }
    std::vector<std::complex<double>> spec = spectrum(e, fft_size_);
    for (std::size_t b = 0; b <= fft_size_ / 2u; ++b) {
        spec[b] *= learning(b);
        if (b > 0u && b < fft_size_ / 2u) {
            spec[fft_size_ - b] = std::conj(spec[b]);  // a real correction
        }
    }
    spec[fft_size_ / 2u] = std::complex<double>(spec[fft_size_ / 2u].real(), 0.0);
    Eigen::FFT<double> fft;
    std::vector<double> correction;
    fft.inv(correction, spec);
    step.next_drive.resize(samples_);
    double c_sq = 0.0;
    for (std::size_t i = 0; i < samples_; ++i) {
        double d = drive[i] + correction[i];
        if (d > config_.stroke_m || d < -config_.stroke_m) {
            d = std::max(-config_.stroke_m, std::min(config_.stroke_m, d));
            ++step.clipped;
        }
        const double c = d - drive[i];
        c_sq += c * c;
        step.correction_max_m = std::max(step.correction_max_m, std::fabs(c));
        step.next_drive[i] = d;
    }
    step.correction_rms_m = std::sqrt(c_sq / static_cast<double>(samples_));
    return step;
}

std::vector<double> excitation(const CorrectionConfig &config, std::size_t samples, double rms_m,
                               double low_hz, double high_hz, unsigned long long seed)
{
    const std::size_t m = next_power_of_two(samples);
    std::mt19937_64 gen(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::vector<double> x(m);
    for (double &v : x) {
        v = normal(gen);
    }
    Eigen::FFT<double> fft;
    std::vector<std::complex<double>> spec;
    fft.fwd(spec, x);
    for (std::size_t b = 0; b < m; ++b) {
        const std::size_t k = b <= m / 2u ? b : m - b;
        const double f = static_cast<double>(k) / (static_cast<double>(m) * config.sample_period_s);
        if (f < low_hz || f > high_hz) {
            spec[b] = 0.0;
        }
    }
    fft.inv(x, spec);
    x.resize(samples);
    // the error weight's fades, so that the signal starts and ends at rest
    double sum_sq = 0.0;
    for (std::size_t i = 0; i < samples; ++i) {
        const double weight = error_weight(config, static_cast<double>(i) * config.sample_period_s);
        x[i] *= weight;
        sum_sq += x[i] * x[i];
    }
    const double rms = std::sqrt(sum_sq / static_cast<double>(samples));
    for (double &v : x) {
        v *= rms > 0.0 ? rms_m / rms : 0.0;
    }
    return x;
}

}  // namespace sdre_twr
