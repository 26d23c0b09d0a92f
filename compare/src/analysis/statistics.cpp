#include "addedmass/compare/analysis/statistics.hpp"

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <numeric>

#include "addedmass/core/error.hpp"

namespace addedmass::compare {
namespace {
constexpr double kSokalFactor = 6.0;
}

double student_t_quantile(double probability, double degrees_of_freedom) {
  core::require_positive_finite(degrees_of_freedom, "degrees_of_freedom");
  if (!(probability > 0.0 && probability < 1.0)) throw core::InvalidParameter("probability", "must lie in (0, 1)");
  return boost::math::quantile(boost::math::students_t(degrees_of_freedom), probability);
}

MeanEstimate estimate_mean(std::span<const double> x) {
  const std::size_t n = x.size();
  if (n < 4) throw core::InvalidParameter("samples", "at least 4 are needed for a mean with an error bar, got " + std::to_string(n));
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(x[i])) throw core::InvalidParameter("samples", "sample " + std::to_string(i) + " is not finite");
  MeanEstimate e;
  e.samples = n;
  const double nd = static_cast<double>(n);
  e.mean = std::accumulate(x.begin(), x.end(), 0.0) / nd;
  std::vector<double> centred(n);
  for (std::size_t i = 0; i < n; ++i) centred[i] = x[i] - e.mean;
  const auto lag = [&](std::size_t k) {
    double c = 0.0;
    for (std::size_t i = 0; i + k < n; ++i) c += centred[i] * centred[i + k];
    return c / nd;  // the biased estimator: positive definite, smaller noise at long lags
  };
  const double c0 = lag(0);
  e.standard_deviation = std::sqrt(c0 * nd / (nd - 1.0));
  e.autocorrelation.push_back(1.0);
  double tau = 0.5;
  std::size_t w = 0;
  if (c0 > 0.0) {
    while (w + 1 < n / 2) {
      ++w;
      const double rho = lag(w) / c0;
      e.autocorrelation.push_back(rho);
      tau += rho;
      if (static_cast<double>(w) >= kSokalFactor * tau) break;
    }
  }
  e.tau_int = std::max(0.5, tau);
  e.window = static_cast<int>(w);
  e.effective_samples = nd / (2.0 * e.tau_int);
  e.standard_error = std::sqrt(c0 * nd / (nd - 1.0) * 2.0 * e.tau_int / nd);
  e.reliable = nd >= 50.0 * e.tau_int;
  const double dof = std::max(1.0, e.effective_samples - 1.0);
  e.half_width_95 = student_t_quantile(0.975, dof) * e.standard_error;
  return e;
}

double window_mean_variance(double variance, std::span<const double> rho, std::size_t n) {
  core::require_nonnegative_finite(variance, "variance");
  if (n == 0) throw core::InvalidParameter("n", "a window of no samples has no mean");
  const double nd = static_cast<double>(n);
  double sum = 1.0;
  for (std::size_t k = 1; k < std::min(n, rho.size()); ++k) sum += 2.0 * (1.0 - static_cast<double>(k) / nd) * rho[k];
  return variance / nd * std::max(sum, 1.0 / nd);
}

std::vector<double> sample_autocorrelation(std::span<const double> x, std::size_t lags) {
  if (x.size() < 2) throw core::InvalidParameter("samples", "at least 2 are needed for an autocorrelation");
  double mean = 0.0;
  for (double v : x) mean += v / static_cast<double>(x.size());
  std::vector<double> rho(std::min(lags, x.size()), 0.0);
  double c0 = 0.0;
  for (double v : x) c0 += (v - mean) * (v - mean);
  if (c0 == 0.0) {
    if (!rho.empty()) rho[0] = 1.0;
    return rho;
  }
  for (std::size_t k = 0; k < rho.size(); ++k) {
    double c = 0.0;
    for (std::size_t i = 0; i + k < x.size(); ++i) c += (x[i] - mean) * (x[i + k] - mean);
    rho[k] = c / c0;
  }
  return rho;
}

StationarityCheck check_stationarity(std::span<const double> x) {
  if (x.size() < 8) throw core::InvalidParameter("samples", "at least 8 are needed to compare two halves");
  const std::size_t half = x.size() / 2;
  const MeanEstimate a = estimate_mean(x.first(half));
  const MeanEstimate b = estimate_mean(x.subspan(x.size() - half));
  StationarityCheck s;
  s.first_half = a.mean;
  s.second_half = b.mean;
  s.difference = b.mean - a.mean;
  s.difference_error = std::hypot(a.standard_error, b.standard_error);
  s.z = s.difference_error > 0.0 ? s.difference / s.difference_error : 0.0;
  s.stationary = std::abs(s.z) < 2.576;
  return s;
}

}  // namespace addedmass::compare
