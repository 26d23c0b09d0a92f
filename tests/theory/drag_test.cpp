// Drag laws of Sec. III, the unsteady force of Sec. IV, the Conclusion's criteria.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "addedmass/theory/closed_form.hpp"
#include "addedmass/theory/drag.hpp"
#include "addedmass/core/error.hpp"

namespace {
using namespace addedmass::theory;
namespace core = addedmass::core;
using addedmass::core::InvalidParameter;
using addedmass::core::NoSolution;

const Layer kPaper{};  // d = 1 mm, D = 15 d, h = 15.5 d, rho = 1000, g = 10

TEST(Drag, PapersFroudeNumberAtHalfAMetrePerSecond) {
  EXPECT_NEAR(froude_number(0.5, kPaper), 1.27, 0.01);  // "Fr = 1.3"
  EXPECT_NEAR(froude_number(1.0, kPaper), 2.54, 0.01);  // "Fr_i = 2.6"
  EXPECT_NEAR(froude_number(2.0, kPaper), 5.08, 0.01);  // "Fr_f = 5.1"
}

TEST(Drag, CrossoverWhereTheAsymptotesMeet) {
  const DragCoefficients c;
  const double fr = crossover_froude(c);
  EXPECT_NEAR(fr, std::sqrt(2.5), 1e-15);  // ~1.6 in the paper
  const double speed = fr * std::sqrt(kPaper.gravity * kPaper.depth);
  EXPECT_NEAR(steady_drag(speed, kPaper, DragModel::quasistatic) / steady_drag(speed, kPaper, DragModel::inertial), 1.0, 1e-14);
}

TEST(Drag, InertialLawIsPointFourFroudeSquaredInTheFigureScale) {
  const double scale = hydrostatic_force_scale(kPaper);
  for (double u : {0.5, 2.0, 5.0}) {
    const double fr = froude_number(u, kPaper);
    EXPECT_NEAR(steady_drag(u, kPaper, DragModel::inertial) / scale, 0.4 * fr * fr, 1e-12);
    // ... and C_Di rho D d U^2 / 2 in newtons.
    EXPECT_NEAR(steady_drag(u, kPaper, DragModel::inertial),
                0.8 * kPaper.density * kPaper.body_diameter * kPaper.grain_diameter * u * u / 2, 1e-15);
  }
}

TEST(Drag, LinearFitOnlyInsideItsRange) {
  const double scale = hydrostatic_force_scale(kPaper);
  const double u4 = 4.0 * std::sqrt(kPaper.gravity * kPaper.depth);
  EXPECT_NEAR(steady_drag(u4, kPaper, DragModel::linear) / scale, 3.2 * 4 - 3.3, 1e-12);
  EXPECT_THROW(steady_drag(0.5, kPaper, DragModel::linear), InvalidParameter);
  EXPECT_THROW(steady_drag(3.0, kPaper, DragModel::linear), InvalidParameter);
  // The paper's unsteady end points: F_Si ~ 5, F_Sf ~ 13 rho g h D d, ratio ~ 2.6.
  const double fi = steady_drag(1.0, kPaper, DragModel::linear) / scale;
  const double ff = steady_drag(2.0, kPaper, DragModel::linear) / scale;
  EXPECT_NEAR(fi, 5.0, 0.2);
  EXPECT_NEAR(ff, 13.0, 0.2);
  EXPECT_NEAR(ff / fi, 2.6, 0.1);
}

// Sec. III's two regimes written out by hand for the paper's layer: F = C_Dqs rho g h D d
// with C_Dqs = 1 at Fr << 1, F = C_Di rho D d U^2 / 2 with C_Di = 0.8 at Fr >> 1, crossing
// at Fr_c = (2 C_Dqs / C_Di)^(1/2) = 1.58 ("~1.6"). The maximum is the plateau below the
// crossing and the quadratic law above it; the sum tends to each law in its own regime.
TEST(Drag, SumAndMaximumFollowTheRegimesOfSectionIII) {
  const double rho = 1000, g = 10, d = 1e-3, D = 15e-3, h = 15.5e-3;
  const double plateau = 1.0 * rho * g * h * D * d;
  const auto quadratic = [&](double u) { return 0.8 * rho * D * d * u * u / 2; };
  const double crossing = std::sqrt(2.0 * 1.0 / 0.8) * std::sqrt(g * h);  // U at Fr_c
  EXPECT_NEAR(crossing / std::sqrt(g * h), 1.58, 0.01);
  for (double u : {0.05, 0.2, 0.9 * crossing}) EXPECT_NEAR(steady_drag(u, kPaper, DragModel::maximum), plateau, 1e-12 * plateau);
  for (double u : {1.1 * crossing, 2.0, 5.0}) EXPECT_NEAR(steady_drag(u, kPaper, DragModel::maximum), quadratic(u), 1e-12 * quadratic(u));
  EXPECT_NEAR(steady_drag(1e-3, kPaper, DragModel::sum) / plateau, 1.0, 1e-5);
  EXPECT_NEAR(steady_drag(100.0, kPaper, DragModel::sum) / quadratic(100.0), 1.0, 1e-3);
  // At the crossing both laws give the plateau: the sum is twice it.
  EXPECT_NEAR(steady_drag(crossing, kPaper, DragModel::sum), 2 * plateau, 1e-12 * plateau);
}

TEST(Drag, DisplacedVolumeAndPaperDensity) {
  EXPECT_NEAR(displaced_volume(kPaper), std::numbers::pi * 225e-6 * 1e-3 / 4, 1e-20);
  EXPECT_DOUBLE_EQ(layer_bulk_density(0.83, 2000.0), 2.0 * 0.83 * 2000.0 / 3.0);
  EXPECT_THROW(layer_bulk_density(1.2, 1000), InvalidParameter);
}

TEST(VelocityProgram, RampIsContinuousAndIntegratesToTheSpeedChange) {
  VelocityProgram p{1.0, 2.0, 12.5 * 10, 0.01};
  EXPECT_DOUBLE_EQ(p.ramp_duration(), 1.0 / 125.0);
  EXPECT_EQ(p.speed(0.0), 1.0);
  EXPECT_EQ(p.speed(1.0), 2.0);
  EXPECT_NEAR(p.speed(0.01 + 0.004), 1.5, 1e-12);
  EXPECT_EQ(p.signed_acceleration(0.005), 0.0);
  EXPECT_EQ(p.signed_acceleration(0.012), 125.0);
  VelocityProgram down{2.0, 1.0, 50.0, 0.0};
  EXPECT_EQ(down.signed_acceleration(0.01), -50.0);
  EXPECT_NEAR(down.speed(0.01), 1.5, 1e-12);
  EXPECT_THROW((VelocityProgram{1.0, 1.0, 5.0, 0.0}.validate()), InvalidParameter);
  EXPECT_THROW((VelocityProgram{1.0, 2.0, 0.0, 0.0}.validate()), InvalidParameter);
}

TEST(UnsteadyForce, PapersEstimatorRecoversCamRhoVGammaForTheLinearLaw) {
  const double cam = cam_exponential(0.25 + 2.0 / 15.0, 2);
  for (double gamma : {8.3, 125.0, 250.0}) {
    VelocityProgram p{1.0, 2.0, gamma, 0.0};
    const double expected = cam * kPaper.density * displaced_volume(kPaper) * gamma;
    EXPECT_NEAR(ramp_added_mass_estimate(p, kPaper, cam, DragModel::linear) / expected, 1.0, 1e-12);
  }
}

TEST(UnsteadyForce, CurvedDragBiasesThePapersEstimatorByItsCurvature) {
  // F_S = a + b U^2: <F_S>_ramp - (F_Si + F_Sf)/2 = -b (U_f - U_i)^2 / 6.
  const double cam = 1.0;
  VelocityProgram p{1.0, 2.0, 100.0, 0.0};
  const double b = 0.4 * kPaper.density * kPaper.body_diameter * kPaper.grain_diameter;  // C_Di/2 rho D d
  const double expected = cam * kPaper.density * displaced_volume(kPaper) * 100.0 - b / 6.0;
  EXPECT_NEAR(ramp_added_mass_estimate(p, kPaper, cam, DragModel::sum), expected, 1e-12);
}

TEST(UnsteadyForce, SeriesIsSteadyDragPlusAddedMassDuringTheRampOnly) {
  VelocityProgram p{1.0, 2.0, 250.0, 0.01};
  const auto series = unsteady_force(p, kPaper, 1.2, DragModel::linear, {}, 0.0, 0.03, 301);
  ASSERT_EQ(series.size(), 301u);
  for (const auto& s : series) {
    EXPECT_DOUBLE_EQ(s.total, s.steady + s.added_mass);
    if (s.time < 0.01 || s.time > 0.01 + p.ramp_duration()) EXPECT_EQ(s.added_mass, 0.0);
    else EXPECT_NEAR(s.added_mass, 1.2 * 1000 * displaced_volume(kPaper) * 250.0, 1e-15);
  }
}

TEST(Criteria, AtTheThresholdAddedMassEqualsSteadyDrag) {
  const double cam = 1.2;
  for (double u : {0.2, 3.0}) {
    const auto k = added_mass_criteria(u, kPaper, cam);
    const double added = cam * kPaper.density * displaced_volume(kPaper) * k.gamma_threshold;
    const DragModel model = k.inertial_regime ? DragModel::inertial : DragModel::quasistatic;
    EXPECT_NEAR(added / steady_drag(u, kPaper, model), 1.0, 1e-13) << u;
    EXPECT_EQ(k.inertial_regime, u > 1.0);
  }
  const auto k = added_mass_criteria(1.0, kPaper, cam);
  EXPECT_NEAR(k.simple_quasistatic, 10 * 15.5e-3 / 15e-3, 1e-12);  // g h / D
  EXPECT_NEAR(k.gamma_quasistatic, 4.0 / (std::numbers::pi * cam) * k.simple_quasistatic, 1e-12);
}

TEST(Drag, RejectsBadInput) {
  Layer bad = kPaper;
  bad.depth = -1;
  EXPECT_THROW(steady_drag(1.0, bad, DragModel::sum), InvalidParameter);
  EXPECT_THROW(steady_drag(std::nan(""), kPaper, DragModel::sum), InvalidParameter);
  EXPECT_THROW(parse_drag_model("stokes"), InvalidParameter);
  EXPECT_THROW(added_mass_criteria(1.0, kPaper, 0.0), InvalidParameter);
}

}  // namespace
