// Estimators on synthetic series with a known answer.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "addedmass/core/random.hpp"
#include "addedmass/compare/analysis/statistics.hpp"
#include "addedmass/dem/bed.hpp"
#include "addedmass/core/error.hpp"

namespace {
using namespace addedmass;

// Gaussian numbers from a portable generator (Box-Muller), so the test is the same everywhere.
struct Normal {
  core::SplitMix64 rng;
  explicit Normal(std::uint64_t seed) : rng(seed) {}
  double operator()() {
    const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
};

// AR(1): x_t = mu + phi (x_{t-1} - mu) + sigma e_t, stationary from the first sample.
// tau_int = (1 + phi) / (2 (1 - phi)) exactly.
std::vector<double> ar1(std::size_t n, double mu, double phi, double sigma, std::uint64_t seed) {
  Normal normal(seed);
  std::vector<double> x(n);
  double y = normal() * sigma / std::sqrt(1.0 - phi * phi);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = mu + y;
    y = phi * y + sigma * normal();
  }
  return x;
}

TEST(Statistics, IndependentSamplesGiveTheTextbookError) {
  const auto x = ar1(10000, 3.0, 0.0, 2.0, 7);
  const auto e = compare::estimate_mean(x);
  EXPECT_NEAR(e.standard_deviation, 2.0, 0.05);
  EXPECT_NEAR(e.tau_int, 0.5, 0.05);
  EXPECT_NEAR(e.standard_error, 2.0 / 100.0, 0.002);
  EXPECT_NEAR(e.mean, 3.0, 4 * e.standard_error);
  EXPECT_TRUE(e.reliable);
}

TEST(Statistics, IntegratedAutocorrelationTimeOfAnAr1Series) {
  for (const double phi : {0.5, 0.8, 0.95}) {
    const double exact = (1 + phi) / (2 * (1 - phi));
    double sum = 0.0;
    const int seeds = 50;
    for (int s = 0; s < seeds; ++s) sum += compare::estimate_mean(ar1(20000, 0.0, phi, 1.0, 100 + s)).tau_int;
    // Sokal's window leaves a bias of order exp(-c) and the mean of 50 seeds is good to ~2%.
    EXPECT_NEAR(sum / seeds / exact, 1.0, 0.06) << "phi = " << phi;
  }
}

// The 95% interval covers the true mean in about 95% of seeds: 1000 seeds give the
// coverage to +-0.7% (one standard deviation), so [0.93, 0.97] fails only for a wrong
// error bar, not by chance.
TEST(Statistics, NinetyFivePercentIntervalCoversTheTruthInNinetyFivePercentOfSeeds) {
  for (const double phi : {0.0, 0.9}) {
    int covered = 0;
    const int seeds = 1000;
    for (int s = 0; s < seeds; ++s) {
      const auto e = compare::estimate_mean(ar1(2000, 5.0, phi, 1.0, 1000 * (phi > 0) + s));
      if (std::abs(e.mean - 5.0) <= e.half_width_95) ++covered;
    }
    const double coverage = static_cast<double>(covered) / seeds;
    EXPECT_GT(coverage, 0.93) << "phi = " << phi;
    EXPECT_LT(coverage, 0.97) << "phi = " << phi;
  }
}

TEST(Statistics, NaiveErrorWouldUndercoverACorrelatedSeries) {
  // The check above means something: s / sqrt(n) on the same series covers far less.
  int covered = 0;
  for (int s = 0; s < 300; ++s) {
    const auto x = ar1(2000, 5.0, 0.9, 1.0, 5000 + s);
    const auto e = compare::estimate_mean(x);
    if (std::abs(e.mean - 5.0) <= 1.96 * e.standard_deviation / std::sqrt(2000.0)) ++covered;
  }
  EXPECT_LT(covered, 0.5 * 300);
}

TEST(Statistics, WindowMeanVarianceMatchesTheExactSumForAr1) {
  const double phi = 0.7, variance = 2.0;
  std::vector<double> rho(200);
  for (std::size_t k = 0; k < rho.size(); ++k) rho[k] = std::pow(phi, static_cast<double>(k));
  for (const std::size_t n : {1u, 3u, 10u, 100u}) {
    // Var(mean) = (1/n^2) sum_{i,j} variance phi^|i-j|.
    double exact = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) exact += variance * std::pow(phi, std::abs(static_cast<double>(i) - static_cast<double>(j)));
    exact /= static_cast<double>(n * n);
    EXPECT_NEAR(compare::window_mean_variance(variance, rho, n), exact, 1e-12 * exact) << n;
  }
}

TEST(Statistics, StationarityFlagsADriftAndPassesAStationarySeries) {
  auto x = ar1(4000, 1.0, 0.8, 0.02, 3);
  EXPECT_TRUE(compare::check_stationarity(x).stationary);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += 0.05 * static_cast<double>(i) / static_cast<double>(x.size());  // 5% creep
  const auto s = compare::check_stationarity(x);
  EXPECT_FALSE(s.stationary);
  EXPECT_GT(s.difference, 0.0);
}

TEST(Statistics, TooFewOrNonFiniteSamplesAreRefused) {
  const std::vector<double> three = {1, 2, 3};
  EXPECT_THROW(compare::estimate_mean(three), core::InvalidParameter);
  const std::vector<double> nan = {1, 2, NAN, 4, 5};
  EXPECT_THROW(compare::estimate_mean(nan), core::InvalidParameter);
}

TEST(Statistics, ShortCorrelatedSeriesIsMarkedUnreliable) {
  const auto e = compare::estimate_mean(ar1(100, 0.0, 0.95, 1.0, 9));
  EXPECT_FALSE(e.reliable);
}

}  // namespace
