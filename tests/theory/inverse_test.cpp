// From C_AM back to alpha: the minimum, both branches, round trips, no solution below.
#include <gtest/gtest.h>

#include <boost/math/tools/minima.hpp>
#include <cmath>

#include "addedmass/core/error.hpp"
#include "addedmass/theory/inverse.hpp"

namespace {
using namespace addedmass::theory;
namespace core = addedmass::core;
using addedmass::core::InvalidParameter;
using addedmass::core::NoSolution;

double cam_of(double a, int dim) { return dim == 2 ? cam_cylinder(a) : cam_sphere(a); }

TEST(Inverse, MinimumAgreesWithBrentMinimisation) {
  for (int dim : {2, 3}) {
    const CamMinimum m = cam_minimum(dim);
    const auto [alpha, value] =
        boost::math::tools::brent_find_minima([dim](double a) { return cam_of(a, dim); }, 0.05, 2.0, 40);
    EXPECT_NEAR(m.alpha, alpha, 1e-7);  // brent locates a minimum only to ~sqrt(eps)
    EXPECT_NEAR(m.cam, value, 1e-14);
    EXPECT_LE(m.cam, value);
  }
}

// dC/da = 0 is a polynomial equation: 12 a^3 + 6 a^2 - 1 = 0 for Eq. (1) (from
// C = 1/(4a) - 1/4 + 3a/2 + 3a^2/2), 72 a^4 + 48 a^3 + 12 a^2 - 1 = 0 for the sphere. Its
// root by Newton's method in long double is a value the code never computes.
TEST(Inverse, MinimumIsTheRootOfTheDerivativePolynomial) {
  const auto newton = [](auto p, auto dp) {
    long double a = 0.3L;
    for (int i = 0; i < 60; ++i) a -= p(a) / dp(a);
    return a;
  };
  const long double a2 = newton([](long double a) { return 12 * a * a * a + 6 * a * a - 1; },
                                [](long double a) { return 36 * a * a + 12 * a; });
  const long double a3 = newton([](long double a) { return 72 * a * a * a * a + 48 * a * a * a + 12 * a * a - 1; },
                                [](long double a) { return 288 * a * a * a + 144 * a * a + 24 * a; });
  EXPECT_NEAR(cam_minimum(2).alpha, static_cast<double>(a2), 1e-13);
  EXPECT_NEAR(cam_minimum(3).alpha, static_cast<double>(a3), 1e-13);
  const long double c2 = (1 - a2 + 6 * a2 * a2 + 6 * a2 * a2 * a2) / (4 * a2);
  const long double c3 = (1 - 4 * a3 + 12 * a3 * a3 + 24 * a3 * a3 * a3 + 24 * a3 * a3 * a3 * a3) / (8 * a3);
  EXPECT_NEAR(cam_minimum(2).cam, static_cast<double>(c2), 4e-16);
  EXPECT_NEAR(cam_minimum(3).cam, static_cast<double>(c3), 4e-16);
}

TEST(Inverse, RoundTripsOnBothBranches) {
  for (int dim : {2, 3}) {
    const CamMinimum m = cam_minimum(dim);
    for (int e = -60; e <= 60; ++e) {
      const double alpha = m.alpha * std::pow(10.0, e / 5.0);
      if (std::abs(e) < 1) continue;
      const double cam = cam_of(alpha, dim);
      const auto solutions = invert_cam(cam, dim);
      ASSERT_EQ(solutions.size(), 2u) << "alpha " << alpha;
      const auto& mine = alpha < m.alpha ? solutions[0] : solutions[1];
      EXPECT_EQ(mine.small_alpha_branch, alpha < m.alpha);
      EXPECT_NEAR(mine.alpha / alpha, 1.0, 1e-13) << "dim " << dim << " alpha " << alpha;
      // The closed form carries up to 3 ulp (ClosedForm tests) and alpha is one of two
      // neighbouring doubles: 4 eps bounds the residual.
      for (const auto& s : solutions) EXPECT_NEAR(cam_of(s.alpha, dim) / cam, 1.0, 4 * 2.2204e-16);
      EXPECT_LT(solutions[0].alpha, m.alpha);
      EXPECT_GT(solutions[1].alpha, m.alpha);
    }
  }
}

TEST(Inverse, ThePapersValueGivesTheLawsTwoGrainSizes) {
  const auto s = invert_cam(39.0 / 32.0, 2);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[0].alpha, 0.25, 1e-15);
  EXPECT_NEAR(s[0].grain_over_body_diameter, 0.0, 1e-14);
  EXPECT_GT(s[1].grain_over_body_diameter, 0.0);
}

TEST(Inverse, BelowTheMinimumThereIsNoSolutionAndTheMessageSaysSo) {
  try {
    invert_cam(0.8, 2);  // the paper's DEM value at D = 15 d
    FAIL() << "0.8 accepted";
  } catch (const NoSolution& e) {
    EXPECT_NE(std::string(e.what()).find("below the minimum"), std::string::npos) << e.what();
  }
  EXPECT_THROW(invert_cam(0.5, 3), NoSolution);
}

TEST(Inverse, AtTheMinimumThereIsOneSolution) {
  for (int dim : {2, 3}) {
    const CamMinimum m = cam_minimum(dim);
    const auto s = invert_cam(m.cam, dim);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_EQ(s[0].alpha, m.alpha);
  }
}

TEST(Inverse, ExtremeValuesStillInvert) {
  for (int dim : {2, 3}) {
    for (double cam : {1e6, 1e100, 1e300}) {
      const auto s = invert_cam(cam, dim);
      ASSERT_EQ(s.size(), 2u);
      EXPECT_NEAR(cam_of(s[0].alpha, dim) / cam, 1.0, 1e-15) << cam;
      EXPECT_NEAR(cam_of(s[1].alpha, dim) / cam, 1.0, 1e-15) << cam;
    }
  }
  // The leading terms: 1/(4a) on the small branch, (3/2) a^2 on the large one.
  const auto s = invert_cam(1e100, 2);
  EXPECT_NEAR(s[0].alpha * 4.0e100, 1.0, 1e-15);
  EXPECT_NEAR(1.5 * s[1].alpha * s[1].alpha / 1e100, 1.0, 1e-15);
}

TEST(Inverse, RejectsBadInput) {
  for (double bad : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()})
    EXPECT_THROW(invert_cam(bad, 2), InvalidParameter);
  EXPECT_THROW(invert_cam(2.0, 5), InvalidParameter);
}

}  // namespace
