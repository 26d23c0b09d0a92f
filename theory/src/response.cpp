#include "addedmass/theory/response.hpp"

#include <boost/math/tools/toms748_solve.hpp>
#include <limits>

#include <cmath>
#include <string>

#include "addedmass/core/error.hpp"
#include "addedmass/theory/drag.hpp"

namespace addedmass::theory {

void ResponseKernel::validate() const {
  if (!std::isfinite(cam)) throw core::InvalidParameter("cam", "must be finite");
  if (!(lag_time >= 0.0) || !std::isfinite(lag_time)) throw core::InvalidParameter("lag_time", "must be finite and >= 0");
}

std::vector<double> added_mass_response(std::span<const double> t, std::span<const double> u, double displaced_mass,
                                        const ResponseKernel& kernel) {
  kernel.validate();
  core::require_positive_finite(displaced_mass, "displaced_mass");
  if (t.size() != u.size()) throw core::InvalidParameter("speed_m_s", "must have as many samples as time_s");
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(u[i])) throw core::InvalidParameter("time_s", "sample " + std::to_string(i) + " is not finite");
    if (i > 0 && t[i] < t[i - 1]) throw core::InvalidParameter("time_s", "must be ascending (sample " + std::to_string(i) + ")");
  }
  std::vector<double> g(t.size(), 0.0);
  const double scale = kernel.cam * displaced_mass;
  const double T = kernel.lag_time;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double h = t[i] - t[i - 1], du = u[i] - u[i - 1];
    if (T == 0.0) {
      g[i] = h > 0.0 ? scale * du / h : 0.0;
      continue;
    }
    if (h == 0.0) {
      g[i] = g[i - 1] + scale * du / T;  // a step: the kernel's value at 0 times the jump
      continue;
    }
    // dU/dt = a on the interval: g relaxes toward C_AM rho V a, exactly.
    const double target = scale * du / h, decay = std::exp(-h / T);
    g[i] = target + (g[i - 1] - target) * decay;
  }
  return g;
}

double ramp_response(const VelocityProgram& program, double displaced_mass, const ResponseKernel& kernel, double t) {
  kernel.validate();
  const double full = kernel.cam * displaced_mass * program.slope(), ta = program.start_time, tb = program.ramp_end();
  if (!(t > ta)) return 0.0;
  const double T = kernel.lag_time;
  if (T == 0.0) return t < tb ? full : 0.0;
  if (t <= tb) return full * -std::expm1(-(t - ta) / T);
  return full * -std::expm1(-(tb - ta) / T) * std::exp(-(t - tb) / T);
}

double ramp_estimator_fraction(double ramp_duration, double lag_time) {
  core::require_positive_finite(ramp_duration, "ramp_duration");
  if (!(lag_time >= 0.0) || !std::isfinite(lag_time)) throw core::InvalidParameter("lag_time", "must be finite and >= 0");
  if (lag_time == 0.0) return 1.0;
  const double x = ramp_duration / lag_time;
  return 1.0 - (1.0 - std::exp(-x)) / x;
}

double ramp_peak_fraction(double ramp_duration, double lag_time) {
  core::require_positive_finite(ramp_duration, "ramp_duration");
  if (!(lag_time >= 0.0) || !std::isfinite(lag_time)) throw core::InvalidParameter("lag_time", "must be finite and >= 0");
  return lag_time == 0.0 ? 1.0 : -std::expm1(-ramp_duration / lag_time);
}

double lagged_gamma_threshold(double gamma_threshold, double speed_change, double lag_time) {
  core::require_positive_finite(gamma_threshold, "gamma_threshold");
  core::require_positive_finite(speed_change, "delta_u");
  if (!(lag_time >= 0.0) || !std::isfinite(lag_time)) throw core::InvalidParameter("lag_time", "must be finite and >= 0");
  if (lag_time == 0.0) return gamma_threshold;
  // Gamma (1 - exp(-Delta U / (Gamma T))) rises with Gamma toward Delta U / T.
  const double limit = speed_change / lag_time;
  if (!(limit > gamma_threshold)) return std::numeric_limits<double>::infinity();
  const auto excess = [&](double gamma) { return gamma * ramp_peak_fraction(speed_change / gamma, lag_time) - gamma_threshold; };
  double lo = gamma_threshold, hi = 2.0 * gamma_threshold;
  while (excess(hi) < 0.0) hi *= 2.0;
  boost::uintmax_t iterations = 200;
  const auto root = boost::math::tools::toms748_solve(excess, lo, hi, boost::math::tools::eps_tolerance<double>(50), iterations);
  return 0.5 * (root.first + root.second);
}

}  // namespace addedmass::theory
