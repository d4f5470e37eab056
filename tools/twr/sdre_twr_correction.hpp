// Iterative drive correction (time waveform replication) on uniformly sampled records: the
// closed loop's frequency response from drive to measured position, estimated from the runs,
// and the update d_{k+1} = d_k + L (r - y_k) with L = g Q conj(H) / (|H|^2 + eps).
// Host code (C++17, Eigen's FFT). docs/drive-correction.md derives the update and its bounds.
#ifndef SDRE_TWR_CORRECTION_HPP
#define SDRE_TWR_CORRECTION_HPP

#include <complex>
#include <cstddef>
#include <vector>

namespace sdre_twr {

/** Settings of the correction. */
struct CorrectionConfig {
    double sample_period_s = 1e-3; /**< of drive, target and measurement (s) */
    double gain = 0.8;             /**< g: the share of the estimated error removed per run (-) */
    double settled_gain = 0.6;     /**< the gain from update settled_after + 1 on (simulated
                                        mode): the steady state feeds g/(2 - g) of a run's
                                        noise response into the next drive (-) */
    long settled_after = 4;        /**< updates at gain before settled_gain takes over (>= 0) */
    double bandwidth_hz = 10.0;    /**< B: Q(f) = 1 / (1 + (f/B)^4), half gain at B (Hz) */
    double regularisation = 0.01;  /**< eps: bounds |L| by g / (2 sqrt(eps)) where |H| falls */
    double smoothing_hz = 0.25;    /**< the spectra are averaged over +/- this (Hz) */
    double start_s = 0.0;          /**< the error before start_s / 2 is ignored, and faded in
                                        up to start_s (s): a run's start-up transient */
    double end_s = 0.0;            /**< > 0: the error after end_s is faded out over end_fade_s
                                        (s): the end of a record run past the test's end */
    double end_fade_s = 0.0;       /**< (s) */
    double stroke_m = 0.2;         /**< the corrected drive is clipped to +/- this (m) */
};

/** What one update did. */
struct CorrectionStep {
    std::vector<double> next_drive; /**< d_{k+1} (m), as long as the drive */
    double correction_rms_m = 0.0;  /**< rms of d_{k+1} - d_k (m) */
    double correction_max_m = 0.0;  /**< max |d_{k+1} - d_k| (m) */
    double measured_max_error_m = 0.0; /**< max |r - y_k| over [start_s, end_s] */
    double measured_rms_error_m = 0.0; /**< rms of r - y_k over the same samples */
    std::size_t clipped = 0;        /**< samples of d_{k+1} clipped to the stroke */
};

/** The frequency response estimate and the update. One object per repeated test. */
class DriveCorrection {
public:
    /** @p samples: length of every record of the test (>= 16). Throws std::invalid_argument
     *  for fewer samples or settings outside their ranges. */
    DriveCorrection(const CorrectionConfig &config, std::size_t samples);

    /** Adds two runs of the test to the estimate of H: the drives they followed and the
     *  positions measured (all of the constructor's length). Their differences carry the
     *  loop's response to the drive's difference alone (the target's own response, the
     *  repeatable nonlinear part, cancels), tapered (Tukey, 10 % each end) before the FFT. */
    void add_pair(const std::vector<double> &drive_a, const std::vector<double> &measured_a,
                  const std::vector<double> &drive_b, const std::vector<double> &measured_b);

    /** Sets g for the next updates (the simulated loop's schedule). Throws
     *  std::invalid_argument outside 0 < @p gain < 2. */
    void set_gain(double gain);

    /** The next drive from the last run (its drive, the target and the measured position). */
    CorrectionStep next(const std::vector<double> &drive, const std::vector<double> &target,
                        const std::vector<double> &measured) const;

    /** H at FFT bin @p bin (0 .. fft_size()/2): the cross-spectrum and the drive difference's
     *  spectrum, both averaged over +/- smoothing_bins() bins, (S_yd + lambda) / (S_dd +
     *  lambda), lambda ten times the power of that average's error (the part of the measured
     *  difference the drive's does not explain, at least the white noise measured from 0.3 fs
     *  up): shrunk toward 1 (a loop that follows its drive, the tracking mode's design) where
     *  the pairs did not excite the loop clearly. 1 before any pair. */
    std::complex<double> response(std::size_t bin) const;

    /** The learning filter L at bin @p bin (Q, g and the regularisation included). */
    std::complex<double> learning(std::size_t bin) const;

    /** Frequency of bin @p bin (Hz). */
    double bin_hz(std::size_t bin) const;

    /** g of the next update. */
    double gain() const { return config_.gain; }
    std::size_t fft_size() const { return fft_size_; }
    std::size_t pairs() const { return pairs_; }
    std::size_t smoothing_bins() const { return smoothing_bins_; }
    /** Noise power per bin of the measured differences, summed over the pairs (m^2). */
    double noise_power() const { return noise_power_; }

private:
    CorrectionConfig config_;
    std::size_t samples_;
    std::size_t fft_size_;
    std::size_t smoothing_bins_;
    std::size_t pairs_ = 0;
    std::vector<std::complex<double>> cross_;  // sum of dY conj(dD) per bin
    std::vector<double> drive_power_;          // sum of |dD|^2 per bin
    std::vector<std::complex<double>> cross_smooth_;
    std::vector<double> drive_power_smooth_;
    std::vector<double> measured_power_;       // sum of |dY|^2 per bin
    std::vector<double> residual_smooth_;      // averaged |dY - H dD|^2
    double noise_power_ = 0.0;
};

/** A broadband identification signal: Gaussian noise (std::mt19937_64 from @p seed) kept
 *  between @p low_hz and @p high_hz, scaled to @p rms_m, faded in and out with the error
 *  weight of @p config (start_s, end_s). */
std::vector<double> excitation(const CorrectionConfig &config, std::size_t samples, double rms_m,
                               double low_hz, double high_hz, unsigned long long seed);

/** The smallest 2^k >= @p n. */
std::size_t next_power_of_two(std::size_t n);

}  // namespace sdre_twr

#endif  // SDRE_TWR_CORRECTION_HPP
