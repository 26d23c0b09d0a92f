// Eq. (1) and its sphere analogue: exact rationals, 50-digit values over the whole range,
// limits, and the integral they close, evaluated independently in raw (r, theta).
#include <gtest/gtest.h>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/multiprecision/cpp_dec_float.hpp>
#include <cmath>
#include <limits>
#include <numbers>

#include "addedmass/theory/closed_form.hpp"
#include "addedmass/core/error.hpp"

namespace {
using namespace addedmass::theory;
namespace core = addedmass::core;
using addedmass::core::InvalidParameter;
using addedmass::core::NoSolution;
using boost::multiprecision::cpp_dec_float_50;

double ulps_from_reference(double value, const cpp_dec_float_50& reference) {
  const double ref = reference.convert_to<double>();
  const double ulp = std::nextafter(ref, std::numeric_limits<double>::infinity()) - ref;
  return (abs(cpp_dec_float_50(value) - reference) / cpp_dec_float_50(ulp)).convert_to<double>();
}

TEST(ClosedForm, PaperValueAtVanishingGrainSizeIsExactly39Over32) {
  EXPECT_EQ(cam_cylinder(0.25), 39.0 / 32.0);
  EXPECT_EQ(cam_exponential(0.25, 2), 39.0 / 32.0);
}

TEST(ClosedForm, SphereAtQuarterIsExactly39Over64) {
  EXPECT_EQ(cam_sphere(0.25), 39.0 / 64.0);
  EXPECT_EQ(cam_exponential(0.25, 3), 39.0 / 64.0);
}

TEST(ClosedForm, ExactRationalsAtSimpleAlphas) {
  EXPECT_EQ(cam_cylinder(1.0), 3.0);      // (1 - 1 + 6 + 6) / 4
  EXPECT_EQ(cam_cylinder(0.5), 1.375);    // (1 - 1/2 + 3/2 + 3/4) / 2
  EXPECT_EQ(cam_sphere(1.0), 57.0 / 8.0); // (1 - 4 + 12 + 24 + 24) / 8
  EXPECT_EQ(cam_sphere(0.5), 1.625);      // (1 - 2 + 3 + 3 + 3/2) / 4
}

// Few ulp against 50 digits, a from 1e-300 to the edge of overflow.
void expect_few_ulp(int dimension, double log_lo, double log_hi) {
  double worst = 0.0;
  for (double e = log_lo; e <= log_hi; e += 0.0625) {
    const double a = std::pow(10.0, e);
    const cpp_dec_float_50 x(a);
    const cpp_dec_float_50 reference = dimension == 2 ? cam_cylinder_textbook(x) : cam_sphere_textbook(x);
    const double value = dimension == 2 ? cam_cylinder(a) : cam_sphere(a);
    ASSERT_TRUE(std::isfinite(value)) << "a = " << a;
    worst = std::max(worst, ulps_from_reference(value, reference));
  }
  EXPECT_LE(worst, 3.0) << "dimension " << dimension;
  ::testing::Test::RecordProperty("worst_ulps_dim" + std::to_string(dimension), std::to_string(worst));
}

TEST(ClosedForm, CylinderWithinFewUlpOf50DigitsFrom1eMinus300To1e150) { expect_few_ulp(2, -300, 150); }
TEST(ClosedForm, SphereWithinFewUlpOf50DigitsFrom1eMinus300To1e100) { expect_few_ulp(3, -300, 100); }

TEST(ClosedForm, StableFormDoesNotOverflowWhereTheTextbookFormDoes) {
  const double a = 1e103;  // 6 a^3 overflows, C_AM ~ 1.5e206 does not
  EXPECT_FALSE(std::isfinite(cam_cylinder_textbook(a)));
  EXPECT_TRUE(std::isfinite(cam_cylinder(a)));
  EXPECT_NEAR(cam_cylinder(a) / (1.5 * a * a), 1.0, 1e-15);
  EXPECT_TRUE(std::isfinite(cam_cylinder(1e154)));
  EXPECT_THROW(cam_exponential(1e155, 2), InvalidParameter);  // the result itself overflows
}

TEST(ClosedForm, LimitsOfThinAndWideFlows) {
  // lambda << D: the flow is a thin shell of thickness lambda, C_AM -> 1/(4a) (2D), 1/(8a).
  EXPECT_NEAR(cam_cylinder(1e-8) * 4e-8, 1.0, 1e-8);
  EXPECT_NEAR(cam_sphere(1e-8) * 8e-8, 1.0, 1e-7);
  // lambda >> D: C_AM -> (3/2)(a^2 + a) and 3 (a^3 + a^2), up to O(1) terms.
  EXPECT_NEAR(cam_cylinder(1e8) / (1.5e16 + 1.5e8), 1.0, 1e-15);
  EXPECT_NEAR(cam_sphere(1e8) / (3e24 + 3e16), 1.0, 1e-15);
}

TEST(ClosedForm, RejectsBadInput) {
  for (double bad : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()})
    EXPECT_THROW(cam_exponential(bad, 2), InvalidParameter) << bad;
  EXPECT_THROW(cam_exponential(1.0, 1), InvalidParameter);
  EXPECT_THROW(cam_exponential(1.0, 4), InvalidParameter);
}

// The velocity field of Sec. V in Cartesian-free form, straight from the paper's text.
struct Field {
  double radius, lambda;
  int dimension;
  double radial(double r) const { return std::exp(-(r - radius) / lambda); }
  double azimuthal(double r) const {
    return (dimension == 2 ? r / lambda - 1.0 : r / (2.0 * lambda) - 1.0) * radial(r);
  }
};

// The divergence of u/U: 2D (1/r) d(r u_r)/dr + (1/r) du_theta/dtheta; 3D likewise with
// r^2 and sin(theta). The field must be incompressible for C_AM to be its kinetic energy.
TEST(ClosedForm, TheFieldIsDivergenceFreeInBothDimensions) {
  for (int dim : {2, 3}) {
    const Field f{0.5, 0.3, dim};
    for (double r : {0.55, 0.8, 1.7, 3.0}) {
      const double h = 1e-5;
      const double p = dim - 1;  // r^p in the radial term
      const double d_radial = (std::pow(r + h, p) * f.radial(r + h) - std::pow(r - h, p) * f.radial(r - h)) / (2 * h);
      // cos(theta) [ r^-p d(r^p A_r)/dr + p A_theta / r ]
      const double divergence = d_radial / std::pow(r, p) + p * f.azimuthal(r) / r;
      EXPECT_NEAR(divergence, 0.0, 1e-8) << "dim " << dim << " r " << r;
    }
  }
}

// (1/V) * double integral of |u/U|^2 in raw r and theta, without any of the algebra
// behind the closed forms: checks Eq. (1) and the sphere form, derived here.
double raw_double_integral(double alpha, int dimension) {
  using boost::math::quadrature::gauss_kronrod;
  const double D = 1.0, R = 0.5;
  const Field f{R, alpha * D, dimension};
  const double r_max = R + 60.0 * f.lambda;
  const auto over_theta = [&](double r) {
    const auto energy = [&](double theta) {
      const double ur = f.radial(r) * std::cos(theta), ut = f.azimuthal(r) * std::sin(theta);
      const double jacobian = dimension == 2 ? r : 2.0 * std::numbers::pi * r * r * std::sin(theta);
      return (ur * ur + ut * ut) * jacobian;
    };
    const double theta_max = dimension == 2 ? 2.0 * std::numbers::pi : std::numbers::pi;
    return gauss_kronrod<double, 31>::integrate(energy, 0.0, theta_max, 10, 1e-13);
  };
  const double volume = dimension == 2 ? std::numbers::pi * R * R : 4.0 / 3.0 * std::numbers::pi * R * R * R;
  return gauss_kronrod<double, 61>::integrate(over_theta, R, r_max, 15, 1e-12) / volume;
}

TEST(ClosedForm, AgreesWithTheRawDoubleIntegralOfTheField) {
  for (double alpha : {0.1, 0.25, 0.319, 1.0, 2.25}) {
    EXPECT_NEAR(raw_double_integral(alpha, 2) / cam_cylinder(alpha), 1.0, 1e-9) << alpha;
    EXPECT_NEAR(raw_double_integral(alpha, 3) / cam_sphere(alpha), 1.0, 1e-9) << alpha;
  }
}

TEST(SizeRatioLaw, PaperDefaultsAndInverse) {
  const SizeRatioLaw law;
  EXPECT_DOUBLE_EQ(law.alpha(0.0), 0.25);
  EXPECT_DOUBLE_EQ(law.alpha(1.0 / 15.0), 0.25 + 2.0 / 15.0);
  EXPECT_DOUBLE_EQ(law.grain_over_body_diameter(law.alpha(0.07)), 0.07);
  EXPECT_THROW(law.alpha(-0.1), InvalidParameter);
  EXPECT_THROW(law.alpha(std::nan("")), InvalidParameter);
}

}  // namespace
