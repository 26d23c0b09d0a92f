// Every quadrature method against the closed forms over alpha = 1e-12 ... 1e12, with
// honest error estimates; potential flow as a field nothing is tuned to.
#include <gtest/gtest.h>

#include <cmath>

#include "addedmass/theory/closed_form.hpp"
#include "addedmass/core/error.hpp"
#include "addedmass/theory/quadrature.hpp"
#include "addedmass/theory/work_precision.hpp"

namespace {
using namespace addedmass::theory;
namespace core = addedmass::core;
using addedmass::core::InvalidParameter;
using addedmass::core::NoSolution;

struct Case {
  Method method;
  int dimension;
};

class EveryMethod : public ::testing::TestWithParam<Case> {};

TEST_P(EveryMethod, MeetsTheToleranceAndItsOwnErrorEstimateOnTheExponentialField) {
  const auto [method, dim] = GetParam();
  for (int e = -12; e <= 12; ++e) {
    const double alpha = std::pow(10.0, e);
    for (double tol : {1e-6, 1e-10, 1e-13}) {
      const auto field = make_exponential_field(alpha, dim);
      QuadratureOptions options;
      options.relative_tolerance = tol;
      const QuadratureResult r = integrate_cam(*field, method, options);
      ASSERT_TRUE(r.converged) << method_name(method) << " alpha " << alpha << " tol " << tol << ": " << r.message;
      const double error = relative_error_against_reference(r.cam, alpha, dim);
      EXPECT_LE(error, tol) << method_name(method) << " alpha " << alpha << " tol " << tol;
      // Honest: the true error stays within the reported estimate.
      EXPECT_LE(error * std::abs(r.cam), r.error_estimate) << method_name(method) << " alpha " << alpha << " tol " << tol;
      EXPECT_GT(r.evaluations, 0);
      EXPECT_GT(r.seconds, 0.0);
    }
  }
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  std::string name(method_name(info.param.method));
  for (char& c : name)
    if (c == '-') c = '_';
  return name + "_dim" + std::to_string(info.param.dimension);
}

std::vector<Case> every_case() {
  std::vector<Case> cases;
  for (Method m : all_methods())
    for (int d : {2, 3}) cases.push_back({m, d});
  for (int d : {2, 3}) cases.push_back({Method::automatic, d});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Quadrature, EveryMethod, ::testing::ValuesIn(every_case()), case_name);

TEST(Quadrature, AutomaticUsesTheExactTwoNodeRuleIn2DAndThreeIn3D) {
  for (int dim : {2, 3}) {
    const auto field = make_exponential_field(0.3, dim);
    const QuadratureResult r = integrate_cam(*field, Method::automatic);
    EXPECT_EQ(r.method, Method::gauss_laguerre);
    EXPECT_EQ(r.evaluations, dim == 2 ? 2 : 3);
    EXPECT_NEAR(r.cam, cam_exponential(0.3, dim), 4e-16 * r.cam);
  }
}

TEST(Quadrature, PotentialFlowGivesOneForTheCylinderAndOneHalfForTheSphere) {
  for (Method m : {Method::gsl_qag, Method::gsl_qagiu, Method::boost_gauss_kronrod, Method::boost_exp_sinh,
                   Method::automatic}) {
    for (int dim : {2, 3}) {
      const auto field = make_potential_field(dim);
      QuadratureOptions options;
      options.relative_tolerance = 1e-12;
      const QuadratureResult r = integrate_cam(*field, m, options);
      ASSERT_TRUE(r.converged) << method_name(m) << ": " << r.message;
      EXPECT_NEAR(r.cam, dim == 2 ? 1.0 : 0.5, 1e-12) << method_name(m) << " dim " << dim;
    }
  }
}

TEST(Quadrature, GaussLaguerreSaysItFailsOnAnAlgebraicTailRatherThanReturnAWrongValue) {
  const auto field = make_potential_field(2);
  QuadratureOptions options;
  options.relative_tolerance = 1e-10;
  const QuadratureResult r = integrate_cam(*field, Method::gauss_laguerre, options);
  EXPECT_FALSE(r.converged);
  EXPECT_FALSE(r.message.empty());
}

TEST(Quadrature, EveryMethodCountsItsEvaluationsEvenWhenItFails) {
  QuadratureOptions options;
  options.relative_tolerance = 1e-10;
  for (Method m : all_methods()) {
    const QuadratureResult potential = integrate_cam(*make_potential_field(2), m, options);
    EXPECT_GT(potential.evaluations, 0) << method_name(m);
    const QuadratureResult raw = integrate_cam_raw_radius(1e-6, 2, m, options);
    EXPECT_GT(raw.evaluations, 0) << method_name(m);
  }
}

TEST(Quadrature, GslSaysItCannotReachTolerancesBelowFiftyEpsilon) {
  const auto field = make_exponential_field(0.25, 2);
  QuadratureOptions options;
  options.relative_tolerance = 1e-15;
  for (Method m : {Method::gsl_qag, Method::gsl_qagiu}) {
    const QuadratureResult r = integrate_cam(*field, m, options);
    EXPECT_FALSE(r.converged) << method_name(m);
    EXPECT_NE(r.message.find("50 epsilon"), std::string::npos) << r.message;
  }
}

TEST(Quadrature, RejectsBadTolerances) {
  const auto field = make_exponential_field(0.25, 2);
  for (double tol : {0.0, -1e-3, 1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    QuadratureOptions options;
    options.relative_tolerance = tol;
    EXPECT_THROW(integrate_cam(*field, Method::automatic, options), InvalidParameter) << tol;
  }
}

TEST(Quadrature, TimingCanBeSwitchedOff) {
  const auto field = make_exponential_field(0.25, 2);
  QuadratureOptions options;
  options.measure_time = false;
  EXPECT_EQ(integrate_cam(*field, Method::automatic, options).seconds, 0.0);
}

TEST(Quadrature, MethodNamesRoundTrip) {
  for (Method m : all_methods()) EXPECT_EQ(parse_method(method_name(m)), m);
  EXPECT_EQ(parse_method("auto"), Method::automatic);
  EXPECT_THROW(parse_method("simpson"), InvalidParameter);
}

TEST(Quadrature, IntegrandVanishesBeyondUnderflowInsteadOfTurningNaN) {
  for (int dim : {2, 3}) {
    const auto field = make_exponential_field(1e-6, dim);
    EXPECT_EQ(cam_integrand(*field, 1e300), 0.0);
    EXPECT_EQ(cam_integrand(*field, std::numeric_limits<double>::infinity()), 0.0);
    EXPECT_EQ(cam_integrand(*make_potential_field(dim), 1e300), 0.0);
  }
}

}  // namespace
