// The lagged added-mass response against closed forms: a ramp's rise and relaxation, a
// step's exponential, a sine's amplitude and phase, the impulse, and the paper's estimator.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "addedmass/core/error.hpp"
#include "addedmass/theory/drag.hpp"
#include "addedmass/theory/response.hpp"

namespace {
namespace theory = addedmass::theory;
constexpr double kMass = 0.02;  // rho V [kg]

struct Samples {
  std::vector<double> t, u;
};
// U(t) on a fine grid from a function.
// U(t) at t = i t_end / n, i = 0 ... n (both ends included).
template <class F>
Samples sampled(F&& speed, double t_end, double h) {
  Samples s;
  const long n = std::lround(t_end / h);
  for (long i = 0; i <= n; ++i) {
    const double t = t_end * static_cast<double>(i) / static_cast<double>(n);
    s.t.push_back(t);
    s.u.push_back(speed(t));
  }
  return s;
}

TEST(Response, ARampRisesAndRelaxesOverTheLagTime) {
  const double ta = 0.01, gamma = 200.0, tau = 0.005, T = 0.001, cam = 0.8;
  const auto speed = [&](double t) { return t <= ta ? 1.0 : t < ta + tau ? 1.0 + gamma * (t - ta) : 1.0 + gamma * tau; };
  const Samples s = sampled(speed, 0.03, 1e-5);
  const auto g = theory::added_mass_response(s.t, s.u, kMass, {cam, T});
  const double full = cam * kMass * gamma;
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    const double t = s.t[i];
    const double expected = t <= ta ? 0.0
                            : t <= ta + tau ? full * (1.0 - std::exp(-(t - ta) / T))
                                            : full * (1.0 - std::exp(-tau / T)) * std::exp(-(t - ta - tau) / T);
    ASSERT_NEAR(g[i], expected, 1e-9 * full) << t;
  }
}

TEST(Response, ItsImpulseIsTheAddedMassTimesTheChangeOfSpeedWhateverTheLag) {
  for (double T : {0.0, 2e-4, 1e-3, 4e-3}) {
    const auto speed = [](double t) { return t <= 0.01 ? 1.0 : t < 0.015 ? 1.0 + 200.0 * (t - 0.01) : 2.0; };
    const Samples s = sampled(speed, 0.08, 1e-6);
    const auto g = theory::added_mass_response(s.t, s.u, kMass, {0.8, T});
    double impulse = 0.0;
    for (std::size_t i = 1; i < g.size(); ++i) impulse += 0.5 * (g[i] + g[i - 1]) * (s.t[i] - s.t[i - 1]);
    EXPECT_NEAR(impulse / (0.8 * kMass * 1.0), 1.0, 2e-3) << T;
  }
}

TEST(Response, AStepDecaysFromItsJumpOverTheLag) {
  const double T = 5e-4;
  const std::vector<double> t = {0.0, 0.001, 0.001, 0.0015, 0.002, 0.004};
  const std::vector<double> u = {1.0, 1.0, 1.5, 1.5, 1.5, 1.5};
  const auto g = theory::added_mass_response(t, u, kMass, {0.8, T});
  const double jump = 0.8 * kMass * 0.5 / T;
  EXPECT_EQ(g[1], 0.0);
  EXPECT_NEAR(g[2], jump, 1e-12 * jump);
  for (std::size_t i = 3; i < t.size(); ++i) EXPECT_NEAR(g[i], jump * std::exp(-(t[i] - 0.001) / T), 1e-12 * jump) << t[i];
}

// Driven at omega, the response is the instantaneous one filtered once: amplitude
// 1 / sqrt(1 + (omega T)^2) of C_AM rho V A omega, lagging by atan(omega T).
TEST(Response, ASineIsFilteredByTheFirstOrderLag) {
  const double f = 200.0, A = 0.3, T = 1e-3, w = 2 * std::numbers::pi * f;
  const auto speed = [&](double t) { return 1.0 + A * std::sin(w * t); };
  const Samples s = sampled(speed, 0.1, 2e-7);
  const auto g = theory::added_mass_response(s.t, s.u, kMass, {0.8, T});
  const double gain = 1.0 / std::sqrt(1.0 + w * w * T * T), lag = std::atan(w * T);
  for (std::size_t i = s.t.size() - 4000; i < s.t.size(); i += 97) {
    // Past the transient (100 T): the steady oscillation.
    const double expected = 0.8 * kMass * A * w * gain * std::cos(w * s.t[i] - lag);
    EXPECT_NEAR(g[i], expected, 1e-5 * 0.8 * kMass * A * w) << s.t[i];
  }
}

TEST(Response, WithoutALagItIsTheAddedMassTimesTheAcceleration) {
  const std::vector<double> t = {0.0, 0.001, 0.002, 0.003}, u = {1.0, 1.0, 1.25, 1.25};
  const auto g = theory::added_mass_response(t, u, kMass, {0.8, 0.0});
  EXPECT_EQ(g[1], 0.0);
  EXPECT_NEAR(g[2], 0.8 * kMass * 250.0, 1e-12);
  EXPECT_EQ(g[3], 0.0);
}

// The paper's estimator, the mean over the ramp of the response over C_AM rho V Gamma,
// against its closed form.
TEST(Response, ThePapersEstimatorSeesTheFractionOfTheClosedForm) {
  EXPECT_EQ(theory::ramp_estimator_fraction(0.004, 0.0), 1.0);
  for (double T : {2e-4, 1e-3, 8e-3})
    for (double tau : {2.5e-4, 4e-3, 1.6e-2}) {
      const double gamma = 1.0 / tau;
      const auto speed = [&](double t) { return t <= 0.0 ? 1.0 : t < tau ? 1.0 + gamma * t : 2.0; };
      const Samples s = sampled(speed, tau, tau / 20000);
      const auto g = theory::added_mass_response(s.t, s.u, kMass, {0.8, T});
      double mean = 0.0;
      for (std::size_t i = 1; i < g.size(); ++i) mean += 0.5 * (g[i] + g[i - 1]) * (s.t[i] - s.t[i - 1]) / tau;
      EXPECT_NEAR(mean / (0.8 * kMass * gamma), theory::ramp_estimator_fraction(tau, T), 1e-6) << T << " " << tau;
    }
}

// The ramp's closed form against the response computed from its samples.
TEST(Response, TheRampsClosedFormIsTheSampledResponse) {
  theory::VelocityProgram program;
  program.initial_speed = 2.0;
  program.final_speed = 1.0;
  program.acceleration = 250.0;
  program.start_time = 0.01;
  const Samples s = sampled([&](double t) { return program.speed(t); }, 0.03, 1e-6);
  for (double T : {0.0, 3e-4, 2e-3}) {
    const auto g = theory::added_mass_response(s.t, s.u, kMass, {0.8, T});
    for (std::size_t i = 1; i < s.t.size(); i += 1237) {
      if (T == 0.0 && std::abs(s.t[i] - program.start_time) < 2e-6) continue;  // the instant force's corners
      EXPECT_NEAR(theory::ramp_response(program, kMass, {0.8, T}, s.t[i]), g[i], 1e-6 * 0.8 * kMass * 250.0) << T << " " << s.t[i];
    }
  }
}

TEST(Response, RefusesTimesThatGoBackAndImpossibleKernels) {
  const std::vector<double> t = {0.0, 0.002, 0.001}, u = {1.0, 1.0, 1.0};
  EXPECT_THROW(theory::added_mass_response(t, u, kMass, {}), addedmass::core::InvalidParameter);
  const std::vector<double> ok = {0.0, 0.001, 0.002};
  EXPECT_THROW(theory::added_mass_response(ok, u, kMass, {0.8, -1e-3}), addedmass::core::InvalidParameter);
  EXPECT_THROW(theory::added_mass_response(ok, u, 0.0, {}), addedmass::core::InvalidParameter);
  EXPECT_THROW(theory::ramp_estimator_fraction(0.0, 1e-3), addedmass::core::InvalidParameter);
}

// The lagged threshold solves Gamma (1 - exp(-Delta U / (Gamma T))) = Gamma_0 (checked by
// its residual), rises with T from Gamma_0 at T = 0, and is infinite once Delta U / T is not
// past Gamma_0.
TEST(Response, TheLaggedThresholdSolvesItsPeakAndRisesWithTheLag) {
  const double g0 = 28.35, du = 0.1;
  EXPECT_EQ(theory::lagged_gamma_threshold(g0, du, 0.0), g0);
  double previous = g0;
  for (const double T : {5e-4, 1e-3, 2e-3, 3e-3}) {
    const double g = theory::lagged_gamma_threshold(g0, du, T);
    EXPECT_NEAR(g * theory::ramp_peak_fraction(du / g, T), g0, 1e-12 * g0) << T;
    EXPECT_GT(g, previous) << T;
    previous = g;
  }
  EXPECT_NEAR(theory::lagged_gamma_threshold(g0, du, 1e-7), g0, 1e-6 * g0);
  EXPECT_TRUE(std::isinf(theory::lagged_gamma_threshold(g0, du, du / g0)));
  EXPECT_TRUE(std::isinf(theory::lagged_gamma_threshold(g0, du, 0.01)));
  EXPECT_NEAR(theory::ramp_peak_fraction(0.002, 0.001), 1.0 - std::exp(-2.0), 1e-15);
  EXPECT_THROW(theory::lagged_gamma_threshold(g0, -1.0, 1e-3), addedmass::core::InvalidParameter);
  EXPECT_THROW(theory::lagged_gamma_threshold(g0, du, std::nan("")), addedmass::core::InvalidParameter);
}

}  // namespace
