#include "addedmass/model/calibration.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <stdexcept>

#include "addedmass/core/error.hpp"

namespace addedmass::model {
namespace {

// The law in units where k = m_eff = 1 and t* = (m_eff v^2 / k)^(2/5) / v: the damping
// coefficient is then beta = lambda t* / m_eff, and one collision is one ODE.
NormalContact dimensionless_law(double beta) { return {HertzElastic{1.0}, ViscousDamping{beta}, EndOfContact::overlap}; }

struct Parameters {
  double beta;
};

// y = (zeta, zeta'); while in contact zeta'' = -f(zeta, zeta'). The rule's clamp never acts
// here: integration stops where the clamped force reaches zero (end_function).
int rhs(double, const double y[], double dydt[], void* params) {
  const auto* p = static_cast<const Parameters*>(params);
  const double z = std::max(y[0], 0.0);
  dydt[0] = y[1];
  dydt[1] = -dimensionless_law(p->beta).unclamped(z, std::sqrt(z), y[1]);
  return GSL_SUCCESS;
}

// The quantity whose sign change ends the contact: the overlap, or (clamped) the force.
double end_function(const double y[], double beta, EndOfContact rule) {
  if (rule == EndOfContact::overlap) return y[0];
  const double z = std::max(y[0], 0.0);
  return dimensionless_law(beta).unclamped(z, std::sqrt(z), y[1]);
}

}  // namespace

Collision collide_dimensionless(double beta, EndOfContact rule) {
  if (!std::isfinite(beta) || beta < 0.0) throw core::InvalidParameter("beta", "must be finite and >= 0");
  Parameters p{beta};
  gsl_odeiv2_system system{rhs, nullptr, 2, &p};
  // The collision lasts ~3.2 t*; a step of 1e-3 resolves the start (zeta ~ t) and the
  // end; the driver's tolerance keeps the whole trajectory at ~1e-13.
  gsl_odeiv2_driver* driver = gsl_odeiv2_driver_alloc_y_new(&system, gsl_odeiv2_step_rk8pd, 1e-4, 1e-14, 1e-14);
  double t = 0.0;
  double y[2] = {0.0, 1.0};
  const double step = 1e-3;
  // Leave zeta = 0 first: the clamped end function is positive only once zeta' > 0 has
  // built some overlap.
  bool started = false;
  for (int i = 0; i < 10'000'000; ++i) {
    double y_prev[2] = {y[0], y[1]};
    const double t_prev = t;
    if (gsl_odeiv2_driver_apply(driver, &t, t + step, y) != GSL_SUCCESS) break;
    const double g = end_function(y, beta, rule);
    if (!started) {
      if (g > 0.0) started = true;
      continue;
    }
    if (g <= 0.0) {
      // Bisect the step for the end of contact.
      double lo = t_prev, hi = t;
      double y_lo[2] = {y_prev[0], y_prev[1]};
      for (int k = 0; k < 60 && hi - lo > 1e-13; ++k) {
        const double mid = 0.5 * (lo + hi);
        double y_mid[2] = {y_lo[0], y_lo[1]};
        double t_mid = lo;
        gsl_odeiv2_driver_reset(driver);
        gsl_odeiv2_driver_apply(driver, &t_mid, mid, y_mid);
        if (end_function(y_mid, beta, rule) > 0.0) {
          lo = mid;
          y_lo[0] = y_mid[0];
          y_lo[1] = y_mid[1];
        } else {
          hi = mid;
        }
      }
      gsl_odeiv2_driver_free(driver);
      return {-y_lo[1], lo};
    }
  }
  gsl_odeiv2_driver_free(driver);
  // Overdamped under the overlap rule: the grains never part (zeta' -> 0 with zeta > 0).
  return {0.0, std::numeric_limits<double>::infinity()};
}

Calibration calibrate_damping(double restitution, double speed, double effective_mass,
                              double stiffness, EndOfContact rule) {
  if (!std::isfinite(restitution) || restitution <= 0.0 || restitution > 1.0)
    throw core::InvalidParameter("e-n", "the restitution coefficient must lie in (0, 1]");
  core::require_positive_finite(speed, "v0");
  core::require_positive_finite(effective_mass, "mass");
  core::require_positive_finite(stiffness, "stiffness");
  const double time_scale = std::pow(effective_mass * speed * speed / stiffness, 0.4) / speed;
  double beta = 0.0;
  if (restitution < 1.0) {
    const auto residual = [&](double b) { return collide_dimensionless(b, rule).restitution - restitution; };
    // e_n falls from 1 at beta = 0; find an upper bracket by doubling.
    double hi = 0.1;
    while (residual(hi) > 0.0) {
      hi *= 2.0;
      if (hi > 1e3) throw core::InvalidParameter("e-n", "no damping gives so small a restitution under this rule");
    }
    std::uintmax_t iterations = 100;
    const auto [a, b] = boost::math::tools::toms748_solve(residual, 0.0, hi, 1.0 - restitution, residual(hi),
                                                          boost::math::tools::eps_tolerance<double>(40), iterations);
    beta = 0.5 * (a + b);
  }
  const Collision c = collide_dimensionless(beta, rule);
  return {beta * effective_mass / time_scale, beta, c.contact_time * time_scale, time_scale};
}

Collision collide(double lambda, double speed, double effective_mass, double stiffness, EndOfContact rule) {
  core::require_nonnegative_finite(lambda, "lambda");
  core::require_positive_finite(speed, "speed");
  const double time_scale = std::pow(effective_mass * speed * speed / stiffness, 0.4) / speed;
  const Collision c = collide_dimensionless(lambda * time_scale / effective_mass, rule);
  return {c.restitution, c.contact_time * time_scale};
}

}  // namespace addedmass::model
