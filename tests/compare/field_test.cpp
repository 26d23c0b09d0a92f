// The flow-field projection: grains placed on a synthetic exponential field give back its
// decay length and its C_AM.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "addedmass/core/random.hpp"
#include "addedmass/compare/analysis/field.hpp"
#include "addedmass/dem/bed.hpp"
#include "addedmass/dem/field.hpp"
#include "addedmass/theory/closed_form.hpp"
#include "addedmass/core/error.hpp"
#include "addedmass/theory/velocity_field.hpp"

namespace {
using namespace addedmass;

// u/U = A_r(r) cos e_r + A_theta(r) sin e_theta, r in D.
using Amplitudes = std::function<std::pair<double, double>(double)>;

// The paper's field, A_r = e^-t, t = (r/D - 1/2)/alpha.
Amplitudes exponential(double alpha) {
  return [alpha](double r) {
    const auto a = theory::make_exponential_field(alpha, 2)->amplitudes((r - 0.5) / alpha);
    return std::pair{a.radial, a.azimuthal};
  };
}

// Grains uniform over the annulus 0.5 D < r < 3 D around an intruder at (x0, y0) moving at
// `speed`, each with the field `amplitudes` plus uniform noise; with `still_above`, those
// above the intruder's centre (a free surface's grains) at rest.
model::GrainState grains_moving(const Amplitudes& amplitudes, double body, double speed, double noise, std::uint64_t seed, double x0 = 0.0,
                                double y0 = 0.0, bool still_above = false) {
  core::SplitMix64 rng(seed);
  model::GrainState g;
  const double r_in = 0.5 * body, r_out = 3.0 * body;
  for (int i = 0; i < 4000; ++i) {
    const double r = std::sqrt(r_in * r_in + (r_out * r_out - r_in * r_in) * rng.uniform());
    const double th = 2.0 * std::numbers::pi * rng.uniform();
    auto [ar, at] = amplitudes(r / body);
    if (still_above && std::sin(th) > 0.0) ar = at = 0.0;
    const double ur = ar * std::cos(th) + noise * (rng.uniform() - 0.5) * std::sqrt(12.0);
    const double ut = at * std::sin(th) + noise * (rng.uniform() - 0.5) * std::sqrt(12.0);
    g.x.push_back(x0 + r * std::cos(th));
    g.y.push_back(y0 + r * std::sin(th));
    g.vx.push_back(speed * (ur * std::cos(th) - ut * std::sin(th)));
    g.vy.push_back(speed * (ur * std::sin(th) + ut * std::cos(th)));
    g.radius.push_back(5e-4);
  }
  return g;
}

// Grains uniform over the shell 0.5 D < r < 3 D around a sphere at (x0, y0, z0) moving at
// `speed` along x, each with the sphere's exponential field plus uniform noise (in the
// meridian plane and across it), their z wrapped into a periodic width [0, width).
model::GrainState spheres_moving(double alpha, double body, double speed, double noise, std::uint64_t seed, double x0, double y0, double z0,
                                 double width) {
  core::SplitMix64 rng(seed);
  model::GrainState g;
  const auto field = theory::make_exponential_field(alpha, 3);
  const double r_in = 0.5 * body, r_out = 3.0 * body;
  const auto noisy = [&] { return noise * (rng.uniform() - 0.5) * std::sqrt(12.0); };
  for (int i = 0; i < 6000; ++i) {
    const double r = std::cbrt(std::pow(r_in, 3) + (std::pow(r_out, 3) - std::pow(r_in, 3)) * rng.uniform());
    const double c = 2.0 * rng.uniform() - 1.0, s = std::sqrt(1.0 - c * c), phi = 2.0 * std::numbers::pi * rng.uniform();
    const auto a = field->amplitudes((r / body - 0.5) / alpha);
    const double ur = a.radial * c + noisy(), ut = a.azimuthal * s + noisy(), across = noisy();
    // e_r = (c, s cos, s sin), e_theta = (-s, c cos, c sin), e_phi = (0, -sin, cos)
    g.x.push_back(x0 + r * c);
    g.y.push_back(y0 + r * s * std::cos(phi));
    g.z.push_back(std::fmod(z0 + r * s * std::sin(phi) + width, width));
    g.vx.push_back(speed * (ur * c - ut * s));
    g.vy.push_back(speed * (ur * s * std::cos(phi) + ut * c * std::cos(phi) - across * std::sin(phi)));
    g.vz.push_back(speed * (ur * s * std::sin(phi) + ut * c * std::sin(phi) + across * std::cos(phi)));
    g.radius.push_back(5e-4);
  }
  return g;
}

// The sphere's field, sampled about its line of motion across a periodic width (the
// sphere near z = 0, half its shell seen through the images), gives back the decay length
// and the sphere's C_AM of the field it was made from.
TEST(Field, ASpheresProjectionRecoversTheDecayLengthAndCamAcrossAPeriodicWidth) {
  const double body = 0.015, width = 0.1;
  for (const double alpha : {0.25, 0.45}) {
    model::FieldSpec spec;
    spec.sample_every = 1;
    model::FieldSums sampler(spec, body);
    for (long b = 0; b < spec.batches; ++b)
      for (int k = 0; k < 10; ++k)
        addedmass::dem::sample_sphere_field(sampler, spheres_moving(alpha, body, 1.5, 0.3, 100 * b + k + 1, 0.1, 0.02, 0.001, width), 0.1, 0.02,
                                            0.001, width, 1.5, b);
    const auto m = compare::analyse_field(sampler, spec, 1e300, 0.0, 3);
    EXPECT_NEAR(m.alpha / alpha, 1.0, 0.03) << alpha;
    EXPECT_NEAR(m.amplitude, 1.0, 0.05) << alpha;
    const double exact = theory::cam_exponential(alpha, 3);
    EXPECT_NEAR(m.cam_eq1 / exact, 1.0, 0.05) << alpha;
    EXPECT_NEAR(m.cam_table / exact, 1.0, 0.05) << alpha;
    const auto a = theory::make_exponential_field(alpha, 3)->amplitudes((m.rings.front().r_over_D - 0.5) / alpha);
    EXPECT_NEAR(m.rings.front().azimuthal, a.azimuthal, 5.0 * m.rings.front().azimuthal_error + 0.02);
    // Without the images the far side of the width is missed: the rings hold half the grains.
    model::FieldSums unwrapped(spec, body);
    addedmass::dem::sample_sphere_field(unwrapped, spheres_moving(alpha, body, 1.5, 0.3, 1, 0.1, 0.02, 0.001, width), 0.1, 0.02, 0.001, 0.0, 1.5, 0);
    model::FieldSums wrapped(spec, body);
    addedmass::dem::sample_sphere_field(wrapped, spheres_moving(alpha, body, 1.5, 0.3, 1, 0.1, 0.02, 0.001, width), 0.1, 0.02, 0.001, width, 1.5, 0);
    double seen = 0.0, all = 0.0;
    for (long k = 0; k < spec.rings; ++k) {
      seen += unwrapped.sums()[static_cast<std::size_t>(k)].count;
      all += wrapped.sums()[static_cast<std::size_t>(k)].count;
    }
    EXPECT_EQ(all, 6000.0);
    EXPECT_NEAR(seen / all, 0.5, 0.05);
  }
}

TEST(Field, ProjectionRecoversTheDecayLengthAndCamOfAnExponentialField) {
  const double body = 0.015;
  for (const double alpha : {0.25, 0.3833, 0.6}) {
    model::FieldSpec spec;
    spec.sample_every = 1;
    model::FieldSums sampler(spec, body);
    for (long b = 0; b < spec.batches; ++b)
      for (int k = 0; k < 10; ++k)
        addedmass::dem::sample_field(sampler, grains_moving(exponential(alpha), body, 1.5, 0.3, 100 * b + k + 1, 0.1, 0.02), 0.1, 0.02, 1.5, b);
    const auto m = compare::analyse_field(sampler, spec);
    EXPECT_NEAR(m.alpha / alpha, 1.0, 0.03) << alpha;
    EXPECT_NEAR(m.alpha, alpha, 4.0 * m.alpha_error + 0.01 * alpha) << alpha;
    EXPECT_NEAR(m.amplitude, 1.0, 0.05) << alpha;
    const double exact = theory::cam_exponential(alpha, 2);
    EXPECT_NEAR(m.cam_eq1 / exact, 1.0, 0.04) << alpha;
    EXPECT_NEAR(m.cam_table / exact, 1.0, 0.04) << alpha;
    EXPECT_GT(m.cam_table_error, 0.0);
    // The first rings: A_r and A_theta near the field's own values.
    const auto f = theory::make_exponential_field(alpha, 2);
    const auto& ring = m.rings.front();
    const auto a = f->amplitudes((ring.r_over_D - 0.5) / alpha);
    EXPECT_NEAR(ring.radial, a.radial, 5.0 * ring.radial_error + 0.02);
    EXPECT_NEAR(ring.azimuthal, a.azimuthal, 5.0 * ring.azimuthal_error + 0.02);
  }
}

TEST(Field, APotentialFlowIsNotMistakenForAnExponentialOne) {
  // A field that does not decay exponentially: (R/r)^2. The table's C_AM follows the
  // measured amplitudes (1 for potential flow), whatever the exponential fit says.
  const double body = 0.015;
  model::FieldSpec spec;
  spec.sample_every = 1;
  spec.radius_max = 8.0;
  spec.rings = 120;
  model::FieldSums sampler(spec, body);
  const auto field = theory::make_potential_field(2);
  for (long b = 0; b < spec.batches; ++b)
    for (int k = 0; k < 10; ++k) {
      core::SplitMix64 rng(1000 * b + k + 7);
      model::GrainState g;
      for (int i = 0; i < 6000; ++i) {
        const double r_in = 0.5 * body, r_out = 8.0 * body;
        const double r = std::sqrt(r_in * r_in + (r_out * r_out - r_in * r_in) * rng.uniform());
        const double th = 2.0 * std::numbers::pi * rng.uniform();
        const auto a = field->amplitudes((r - r_in) / r_in);
        const double ur = a.radial * std::cos(th), ut = a.azimuthal * std::sin(th);
        g.x.push_back(r * std::cos(th));
        g.y.push_back(r * std::sin(th));
        g.vx.push_back(ur * std::cos(th) - ut * std::sin(th));
        g.vy.push_back(ur * std::sin(th) + ut * std::cos(th));
        g.radius.push_back(5e-4);
      }
      addedmass::dem::sample_field(sampler, g, 0.0, 0.0, 1.0, b);
    }
  const auto m = compare::analyse_field(sampler, spec);
  // Truncated at 8 D the energy misses ~ (1/16)^2 / ... a few per cent, and the tail is
  // continued exponentially: within 5% of 1.
  EXPECT_NEAR(m.cam_table, 1.0, 0.05);
}

compare::MeasuredField measure(const Amplitudes& amplitudes, bool lower_half, bool scramble_above, double first_layer = 0.0) {
  const double body = 0.015;
  model::FieldSpec spec;
  spec.sample_every = 1;
  spec.lower_half = lower_half;
  model::FieldSums sampler(spec, body);
  for (long b = 0; b < spec.batches; ++b)
    for (int k = 0; k < 10; ++k) addedmass::dem::sample_field(sampler, grains_moving(amplitudes, body, 1.0, 0.3, 100 * b + k + 1, 0.0, 0.0, scramble_above), 0, 0, 1.0, b);
  return compare::analyse_field(sampler, spec, 1e300, first_layer);
}

TEST(Field, BelowTheIntruderOnlyTheLowerHalfIsSampled) {
  // Grains at rest above the intruder (a free surface) halve the whole rings' amplitudes;
  // sampling the lower half gives the field back.
  const double alpha = 0.4;
  const auto whole = measure(exponential(alpha), false, true);
  const auto lower = measure(exponential(alpha), true, true);
  EXPECT_NEAR(lower.alpha, alpha, 4.0 * lower.alpha_error + 0.02 * alpha);
  EXPECT_NEAR(lower.amplitude, 1.0, 0.05);
  EXPECT_LT(whole.amplitude, 0.6);  // half the grains do not move: A_r about halved
  EXPECT_LT(lower.samples, 0.6 * whole.samples);
}

TEST(Field, TheLayerThatSlidesWithTheIntruderIsLeftOutOfTheDecay) {
  // The grains within a grain diameter of the surface (here 0.2 D) move with the intruder,
  // the field beyond them decays from a third of U: an e-fold counted from the first ring
  // ends at the layer's edge and fits the layer alone. Fitted past the layer, the decay
  // length is the field's.
  const double alpha = 0.8, layer = 0.2;
  const Amplitudes layered = [&](double r) {
    if (r - 0.5 < layer) return std::pair{1.0, 0.0};
    return std::pair{std::exp(-(r - 0.5) / alpha) / 3.0, 0.0};
  };
  const auto past = measure(layered, false, false, layer);
  EXPECT_NEAR(past.alpha, alpha, 4.0 * past.alpha_error + 0.03 * alpha);
  EXPECT_GE(past.rings[past.fit_first].r_over_D - 0.5, layer);
  const auto from_the_surface = measure(layered, false, false, 0.0);
  EXPECT_EQ(from_the_surface.fit_first, 0u);
  EXPECT_GT(std::abs(from_the_surface.alpha / alpha - 1.0), 0.5) << from_the_surface.alpha;  // the layer's flat top, fitted
}

// The area-weighted rms of div u and of the shear rate, integrated exactly over
// r in [r0, r1] (in D) for A_r = e^-t, A_theta = 0, t = (r - 1/2)/alpha: a radial field.
double radial_field_ratio(double alpha, double r0, double r1) {
  double dilation = 0, shear = 0;
  const int n = 20000;
  for (int i = 0; i <= n; ++i) {
    const double r = r0 + (r1 - r0) * i / n, w = (i == 0 || i == n) ? 0.5 : 1.0;
    const double a = std::exp(-(r - 0.5) / alpha), da = -a / alpha;
    const double div = da + a / r, normal = da - a / r, tangential = -a / r;
    dilation += w * r * div * div;
    shear += w * r * (normal * normal + tangential * tangential);
  }
  return std::sqrt(dilation / shear);
}

TEST(Field, EquationOnesFieldHasNoDilationAndARadialFieldHasItsOwn) {
  const double alpha = 0.4;
  const auto eq1 = measure(exponential(alpha), false, false);
  ASSERT_GE(eq1.fit_rings, 4u);
  EXPECT_LT(eq1.dilation_to_shear, 0.05 + 3.0 * eq1.dilation_to_shear_error);
  EXPECT_GT(eq1.dilation_to_shear_error, 0.0);
  // The same decay with no azimuthal flow: u = A_r cos e_r has div u = (r A_r)'/r.
  const auto radial = measure([alpha](double r) { return std::pair{std::exp(-(r - 0.5) / alpha), 0.0}; }, false, false);
  const double exact = radial_field_ratio(alpha, radial.rings[1].r_over_D, radial.rings[radial.fit_rings - 2].r_over_D);
  EXPECT_NEAR(radial.dilation_to_shear, exact, 0.03 * exact + 3.0 * radial.dilation_to_shear_error);
  // and the two fields are told apart, by five times their errors.
  EXPECT_GT(radial.dilation_to_shear - eq1.dilation_to_shear, 5.0 * (radial.dilation_to_shear_error + eq1.dilation_to_shear_error))
      << radial.dilation_to_shear << " " << eq1.dilation_to_shear;
}

TEST(Field, TheDecayLengthLawIsFittedAcrossSizes) {
  // lambda/D = a + b d/D: exact points give a and b back with chi^2 ~ 0.
  const std::vector<double> x = {0.01, 0.02, 0.05, 0.1, 0.2}, e = {0.01, 0.01, 0.01, 0.02, 0.02};
  std::vector<double> y;
  for (double v : x) y.push_back(0.38 + 2.2 * v);
  const auto law = compare::fit_decay_length_law(x, y, e);
  EXPECT_NEAR(law.a, 0.38, 1e-12);
  EXPECT_NEAR(law.b, 2.2, 1e-10);
  EXPECT_LT(law.chi2, 1e-20);
  EXPECT_EQ(law.points, 5);
  EXPECT_GT(law.a_error, 0.0);
  EXPECT_LT(law.covariance, 0.0);  // x > 0: intercept and slope anticorrelated
  // Points off the line by several errors: chi^2 grows and the errors are scaled by its root.
  std::vector<double> off = y;
  off[2] += 0.05;
  off[4] -= 0.06;
  const auto loose = compare::fit_decay_length_law(x, off, e);
  EXPECT_GT(loose.chi2 / 3.0, 1.0);
  EXPECT_NEAR(loose.a_error / law.a_error, std::sqrt(loose.chi2 / 3.0), 1e-9);
  EXPECT_THROW(compare::fit_decay_length_law({0.1, 0.2}, {0.5, 0.6}, {0.01, 0.01}), core::InvalidParameter);
  EXPECT_THROW(compare::fit_decay_length_law(x, y, {0.01, 0.0, 0.01, 0.01, 0.01}), core::InvalidParameter);
}

TEST(Field, AnEmptyOrFlatFieldIsRefused) {
  model::FieldSpec spec;
  spec.sample_every = 1;
  model::FieldSums sampler(spec, 0.015);
  EXPECT_THROW(compare::analyse_field(sampler, spec), core::InvalidParameter);
  EXPECT_THROW(addedmass::dem::sample_field(sampler, model::GrainState{}, 0, 0, 0.0, 0), core::InvalidParameter);  // U = 0
  EXPECT_THROW(addedmass::dem::sample_field(sampler, model::GrainState{}, 0, 0, 1.0, spec.batches), core::InvalidParameter);
}

}  // namespace
