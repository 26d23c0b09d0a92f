// The Hertz stiffness of a sphere pair (3D), against Hertz's theory written out here: the
// contact time of an undamped two-sphere collision, integrated in the test, against the
// closed form; the damping calibrated as in 2D giving the asked restitution.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "addedmass/core/error.hpp"
#include "addedmass/model/calibration.hpp"
#include "addedmass/model/contact_law.hpp"

namespace {
using namespace addedmass;

constexpr double kE = 1e9, kNu = 0.3, kD = 1e-3, kRho = 2500.0;

// m* z'' = -k z^(3/2) - lambda z' (the force clamped at zero, the grains part when it is),
// by classical Runge-Kutta with steps of t_c / 20000: e_n and the contact time.
struct Outcome {
  double restitution, contact_time;
};
Outcome collide_rk4(double effective_mass, double stiffness, double lambda, double speed) {
  const double tc = model::hertz_contact_time(effective_mass, stiffness, speed), h = tc / 20000.0;
  const auto accel = [&](double z, double v) {
    const double f = z > 0.0 ? stiffness * z * std::sqrt(z) + lambda * v : 0.0;
    return -std::max(f, 0.0) / effective_mass;
  };
  double z = 0.0, v = speed, t = 0.0;
  for (int i = 0; i < 1000000; ++i) {
    const double k1z = v, k1v = accel(z, v);
    const double k2z = v + 0.5 * h * k1v, k2v = accel(z + 0.5 * h * k1z, v + 0.5 * h * k1v);
    const double k3z = v + 0.5 * h * k2v, k3v = accel(z + 0.5 * h * k2z, v + 0.5 * h * k2v);
    const double k4z = v + h * k3v, k4v = accel(z + h * k3z, v + h * k3v);
    const double zn = z + h / 6.0 * (k1z + 2 * k2z + 2 * k3z + k4z), vn = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    // The end of contact where the force vanishes, interpolated within the step.
    const double f_now = stiffness * std::pow(std::max(z, 0.0), 1.5) + lambda * v;
    const double f_next = stiffness * std::pow(std::max(zn, 0.0), 1.5) + lambda * vn;
    if (i > 0 && (zn <= 0.0 || f_next <= 0.0)) {
      const double s = zn <= 0.0 ? z / (z - zn) : f_now / (f_now - f_next);
      return {-(v + s * (vn - v)) / speed, t + s * h};
    }
    z = zn, v = vn, t += h;
  }
  return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
}

TEST(SphereLaw, EqualSpheresGetHertzsStiffnessAndAWallTheHalfSpaceOne) {
  const double e_star = kE / (2.0 * (1.0 - kNu * kNu));
  EXPECT_NEAR(model::hertz_sphere_stiffness(kE, kNu, kD, kD), kE * std::sqrt(kD) / (3.0 * (1.0 - kNu * kNu)), 1e-12 * kE * std::sqrt(kD));
  // d and 2 d: R* = (d/2)(d) / (3 d / 2) = d / 3.
  EXPECT_NEAR(model::hertz_sphere_stiffness(kE, kNu, kD, 2.0 * kD), 4.0 / 3.0 * e_star * std::sqrt(kD / 3.0), 1e-9 * kE * std::sqrt(kD));
  const double wall = model::hertz_sphere_stiffness(kE, kNu, kD, std::numeric_limits<double>::infinity());
  EXPECT_NEAR(wall, 4.0 / 3.0 * e_star * std::sqrt(kD / 2.0), 1e-9 * kE * std::sqrt(kD));
  // Against the paper's disks, E sqrt(d) / 2: 2 / (3 (1 - nu^2)) of it, 0.73 at nu = 0.3.
  EXPECT_NEAR(model::hertz_sphere_stiffness(kE, kNu, kD, kD) / model::hertz_stiffness(kE, kD), 2.0 / (3.0 * (1.0 - kNu * kNu)), 1e-12);
}

// Hertz's contact time for two spheres, t_c = 2.8683 (m*^2 / (R* E*^2 v))^(1/5) (Johnson,
// Contact Mechanics, Sec. 11.4), its constant from Gamma functions: 2 (5/4)^(2/5) (2/5)
// sqrt(pi) Gamma(2/5) / Gamma(9/10) (3/4)^(2/5).
TEST(SphereLaw, AnUndampedTwoSphereCollisionLastsHertzsContactTime) {
  const double mass = kRho * std::numbers::pi * std::pow(kD, 3) / 6.0, m_star = mass / 2.0;
  const double e_star = kE / (2.0 * (1.0 - kNu * kNu)), r_star = kD / 4.0;
  const double constant = 2.0 * std::pow(1.25, 0.4) * 0.4 * std::sqrt(std::numbers::pi) * std::tgamma(0.4) / std::tgamma(0.9) * std::pow(0.75, 0.4);
  EXPECT_NEAR(constant, 2.8683, 1e-4);
  const double k = model::hertz_sphere_stiffness(kE, kNu, kD, kD);
  for (const double v : {0.1, 1.0, 3.0}) {
    const Outcome o = collide_rk4(m_star, k, 0.0, v);
    const double hertz = constant * std::pow(m_star * m_star / (r_star * e_star * e_star * v), 0.2);
    EXPECT_NEAR(o.contact_time, hertz, 1e-6 * hertz) << v;
    EXPECT_NEAR(o.restitution, 1.0, 1e-6) << v;
  }
}

// lambda calibrated as in 2D (the dimensionless ODE does not know the dimension) gives the
// asked e_n in the test's own integration, at the calibration speed; slower collisions
// restitute less (beta ~ v^(-1/5)).
TEST(SphereLaw, TheDampingCalibratedAsInTwoDimensionsGivesTheAskedRestitution) {
  const double m_star = kRho * std::numbers::pi * std::pow(kD, 3) / 12.0;
  const double k = model::hertz_sphere_stiffness(kE, kNu, kD, kD);
  for (const double e_n : {0.1, 0.5, 0.9}) {
    const model::Calibration c = model::calibrate_damping(e_n, 1.0, m_star, k, model::EndOfContact::clamped);
    const Outcome o = collide_rk4(m_star, k, c.lambda, 1.0);
    EXPECT_NEAR(o.restitution, e_n, 2e-5) << e_n;
    EXPECT_NEAR(o.contact_time, c.contact_time, 1e-5 * c.contact_time) << e_n;
    EXPECT_LT(collide_rk4(m_star, k, c.lambda, 0.1).restitution, e_n) << e_n;
  }
}

TEST(SphereLaw, RefusesWhatIsNotAMaterialOrASize) {
  const auto named = [](auto call, const std::string& name) {
    try {
      call();
      ADD_FAILURE() << "accepted: " << name;
    } catch (const core::InvalidParameter& e) {
      EXPECT_EQ(e.parameter(), name);
    }
  };
  named([] { model::hertz_sphere_stiffness(-1.0, kNu, kD, kD); }, "youngs_modulus");
  named([] { model::hertz_sphere_stiffness(kE, 0.5, kD, kD); }, "poisson_ratio");
  named([] { model::hertz_sphere_stiffness(kE, std::nan(""), kD, kD); }, "poisson_ratio");
  named([] { model::hertz_sphere_stiffness(kE, kNu, 0.0, kD); }, "diameter");
  named([] { model::hertz_sphere_stiffness(kE, kNu, kD, -kD); }, "diameter");
}

}  // namespace
