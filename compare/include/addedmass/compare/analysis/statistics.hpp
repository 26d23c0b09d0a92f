#pragma once
// The mean of a correlated series with an honest error bar.
//
// Successive force blocks are correlated (a force chain outlives a block), so the naive
// error s / sqrt(n) is too small. The variance of the mean of n samples of a stationary
// series is (sigma^2 / n) 2 tau_int, with tau_int = 1/2 + sum_k rho(k) the integrated
// autocorrelation time in samples. tau_int is estimated with Sokal's automatic window:
// the smallest W with W >= c tau_int(W) (c = 6), which keeps the bias of the truncated sum
// and the noise of the long-lag terms both small. The effective number of independent
// samples is n_eff = n / (2 tau_int); the 95% interval uses Student's t with n_eff - 1
// degrees of freedom.
#include <span>
#include <vector>

namespace addedmass::compare {

struct MeanEstimate {
  double mean = 0.0;
  double standard_error = 0.0;     // of the mean, correlation included
  double standard_deviation = 0.0; // of one sample
  double tau_int = 0.5;            // integrated autocorrelation time [samples]
  double effective_samples = 0.0;  // n / (2 tau_int)
  double half_width_95 = 0.0;      // of the 95% interval of the mean
  std::size_t samples = 0;
  int window = 0;                  // Sokal's W
  bool reliable = true;            // false: the series is too short for its correlation
                                   // (n < 50 tau_int); the error bar is then a lower bound
  std::vector<double> autocorrelation;  // rho(0..W)
};

// Throws InvalidParameter("samples") for fewer than 4 samples or a non-finite one.
MeanEstimate estimate_mean(std::span<const double> samples);

// The variance of the mean of n successive samples of a stationary series whose one-sample
// variance and autocorrelation (rho(0) = 1, rho(k) = 0 beyond its end) are given:
// (sigma^2 / n) (1 + 2 sum_{k<n} (1 - k/n) rho(k)). For a window shorter than tau_int.
double window_mean_variance(double variance, std::span<const double> autocorrelation, std::size_t n);

// The sample autocorrelation rho(0..lags-1) of a series, C(k) / C(0) with
// C(k) = sum_i (x_i - mean)(x_{i+k} - mean) / N, not truncated: for window_mean_variance
// over a window whose length the series' own correlation (with its negative lobes) spans.
std::vector<double> sample_autocorrelation(std::span<const double> samples, std::size_t lags);

// Two halves of a window compared: a window is called stationary when its halves' means
// differ by less than 2.58 combined standard errors (a 1% false alarm rate for a
// stationary series).
struct StationarityCheck {
  double first_half = 0.0, second_half = 0.0;
  double difference = 0.0;        // second - first
  double difference_error = 0.0;  // combined standard error
  double z = 0.0;                 // difference / difference_error
  bool stationary = true;
};
StationarityCheck check_stationarity(std::span<const double> samples);

// Student's t quantile with the given (possibly fractional) degrees of freedom.
double student_t_quantile(double probability, double degrees_of_freedom);

}  // namespace addedmass::compare
