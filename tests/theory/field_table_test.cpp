// The tabulated field: reproducing the exponential field from its samples, converging
// with the grid, reading and writing its file, refusing bad ones.
#include <gtest/gtest.h>

#include <cmath>

#include "addedmass/theory/closed_form.hpp"
#include "addedmass/core/error.hpp"
#include "addedmass/theory/quadrature.hpp"
#include "addedmass/theory/velocity_field.hpp"

namespace {
using namespace addedmass::theory;
namespace core = addedmass::core;
using addedmass::core::InvalidParameter;
using addedmass::core::NoSolution;

double table_cam(double alpha, int dim, int samples, FieldTable::Interpolation interpolation, Method method) {
  const auto exact = make_exponential_field(alpha, dim);
  FieldTable table = sample_field(*exact, samples, 30.0 * alpha);  // 30 decay lengths
  table.interpolation = interpolation;
  const auto field = make_tabulated_field(table);
  QuadratureOptions options;
  options.relative_tolerance = 1e-12;
  const QuadratureResult r = integrate_cam(*field, method, options);
  EXPECT_TRUE(r.converged) << method_name(method) << ": " << r.message;
  return r.cam;
}

TEST(FieldTable, SampledExponentialFieldReproducesTheClosedForm) {
  for (int dim : {2, 3}) {
    for (double alpha : {0.05, 0.25, 1.0}) {
      const double exact = cam_exponential(alpha, dim);
      // The methods integrate the same interpolant: they agree to quadrature accuracy ...
      const double reference = table_cam(alpha, dim, 2001, FieldTable::Interpolation::cspline, Method::automatic);
      for (Method m : {Method::gsl_qag, Method::boost_gauss_kronrod, Method::gauss_laguerre})
        EXPECT_NEAR(table_cam(alpha, dim, 2001, FieldTable::Interpolation::cspline, m) / reference, 1.0, 1e-11)
            << "dim " << dim << " alpha " << alpha << " " << method_name(m);
      // ... and the interpolant is the field to within the spline's error at h = 0.015 lambda:
      // O(h^3), from the natural end condition A'' = 0 at r = R (see the order test below).
      EXPECT_NEAR(reference / exact, 1.0, 5e-7) << "dim " << dim << " alpha " << alpha;
      EXPECT_NEAR(table_cam(alpha, dim, 2001, FieldTable::Interpolation::akima, Method::automatic) / exact, 1.0, 1e-8)
          << "dim " << dim << " alpha " << alpha;
    }
  }
}

TEST(FieldTable, ErrorFallsWithTheGridAtTheInterpolantsOrder) {
  // alpha = 0.05 in 3D: A''(R) != 0 in the energy (at alpha = 1/4 in 2D the end errors of
  // A_r and A_theta happen to cancel, which would hide the spline's order).
  const double exact = cam_exponential(0.05, 3);
  const auto ratio = [&](FieldTable::Interpolation kind) {
    const auto error = [&](int n) { return std::abs(table_cam(0.05, 3, n, kind, Method::automatic) / exact - 1.0); };
    return error(401) / error(801);
  };
  // Doubling the number of intervals divides the error by 2^order.
  EXPECT_NEAR(ratio(FieldTable::Interpolation::linear), 4.0, 0.2);    // second order
  EXPECT_NEAR(ratio(FieldTable::Interpolation::cspline), 8.0, 0.5);   // third: the natural end
  EXPECT_NEAR(ratio(FieldTable::Interpolation::steffen), 8.0, 0.5);   // third
  EXPECT_NEAR(ratio(FieldTable::Interpolation::akima), 16.0, 1.0);    // fourth
}

TEST(FieldTable, PotentialFlowTableWithPowerTailConvergesToOne) {
  const auto error = [](int samples) {
    FieldTable table = sample_field(*make_potential_field(2), samples, 10.0);
    table.tail = FieldTable::Tail::power;
    table.tail_exponent = 2.0;  // (R/r)^2 continues exactly
    table.interpolation = FieldTable::Interpolation::cspline;
    const QuadratureResult r = integrate_cam(*make_tabulated_field(table), Method::automatic);
    EXPECT_TRUE(r.converged) << r.message;
    return std::abs(r.cam - 1.0);
  };
  // Third order, not fourth: the natural spline sets A'' = 0 at r = R, where (R/r)^2 curves
  // most (A''/A = 6/R^2), and that end error integrates to O(h^3).
  const double coarse = error(1001), fine = error(2001);
  EXPECT_NEAR(coarse / fine, 8.0, 0.5);
  EXPECT_LT(fine, 1e-6);
}

TEST(FieldTable, FileRoundTripKeepsEverySample) {
  const FieldTable table = sample_field(*make_exponential_field(0.3, 3), 50, 5.0);
  const FieldTable back = parse_field_table(format_field_table(table), "round-trip");
  EXPECT_EQ(back.dimension, 3);
  EXPECT_EQ(back.radius_over_diameter, table.radius_over_diameter);
  EXPECT_EQ(back.radial, table.radial);
  EXPECT_EQ(back.azimuthal, table.azimuthal);
  EXPECT_EQ(back.tail, FieldTable::Tail::exponential);
  EXPECT_EQ(back.tail_length_over_diameter, table.tail_length_over_diameter);
}

// Each malformed file is refused, and the message names what is wrong.
void expect_refused(const std::string& text, const std::string& key) {
  try {
    parse_field_table(text, "bad.toml");
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

const std::string kGood =
    "format = \"addedmass-field\"\nversion = 1\ndimension = 2\n"
    "r_over_D = [0.5, 0.6, 0.7, 0.8]\nA_r = [1, 0.5, 0.25, 0.125]\nA_theta = [1, 0.8, 0.4, 0.2]\n"
    "[tail]\nkind = \"exponential\"\nlength_over_D = 0.15\n";

TEST(FieldTable, ReadsEveryEntryOfAWellFormedFile) {
  const FieldTable t = parse_field_table(kGood, "good.toml");
  EXPECT_EQ(t.dimension, 2);
  EXPECT_EQ(t.radius_over_diameter, (std::vector<double>{0.5, 0.6, 0.7, 0.8}));
  EXPECT_EQ(t.radial, (std::vector<double>{1, 0.5, 0.25, 0.125}));
  EXPECT_EQ(t.azimuthal, (std::vector<double>{1, 0.8, 0.4, 0.2}));
  EXPECT_EQ(t.tail, FieldTable::Tail::exponential);
  EXPECT_EQ(t.tail_length_over_diameter, 0.15);
}

TEST(FieldTable, RefusesMalformedFilesNamingTheKey) {
  auto replace = [](std::string s, const std::string& from, const std::string& to) {
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  expect_refused(kGood + "colour = 3\n", "tail.colour");
  expect_refused("speed = 1\n" + kGood, "speed");
  expect_refused(replace(kGood, "0.6, 0.7", "0.7, 0.6"), "r_over_D[2]");
  expect_refused(replace(kGood, "[0.5,", "[0.4,"), "r_over_D[0]");
  expect_refused(replace(kGood, "0.125]", "0.125, 1]"), "A_r");
  expect_refused(replace(kGood, "0.125]", "nan]"), "A_r[3]");
  expect_refused(replace(kGood, "dimension = 2", "dimension = 4"), "dimension");
  expect_refused(replace(kGood, "version = 1", "version = 7"), "version");
  // Floats where integers belong, even far out of range (found by fuzzing: undefined
  // behaviour in the conversion before).
  expect_refused(replace(kGood, "version = 1", "version = 1.0"), "version");
  expect_refused(replace(kGood, "version = 1", "version = 2.5e95"), "version");
  expect_refused(replace(kGood, "dimension = 2", "dimension = 3e300"), "dimension");
  expect_refused(replace(kGood, "\"exponential\"", "\"gaussian\""), "tail.kind");
  expect_refused(replace(kGood, "length_over_D = 0.15", "length_over_D = -1"), "tail.length_over_D");
  expect_refused(replace(kGood, "[tail]\nkind = \"exponential\"\nlength_over_D = 0.15\n", ""), "tail");
  expect_refused(replace(kGood, "A_r = [1,", "A_r = [\"x\","), "A_r[0]");
  expect_refused("r_over_D = [0.5,", "toml");
  expect_refused(replace(replace(kGood, "\"exponential\"", "\"power\""), "length_over_D = 0.15", "exponent = 1"),
                 "tail.exponent");
}

TEST(FieldTable, MissingFileIsRefusedNamingIt) {
  EXPECT_THROW(read_field_table("/nonexistent/field.toml"), InvalidParameter);
}

}  // namespace
