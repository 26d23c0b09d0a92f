// The flow-field projection: grains placed on a synthetic exponential field give back its
// decay length and its C_AM.
#include <gtest/gtest.h>

#include <cmath>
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

// Grains uniform over the annulus 0.5 D < r < 3 D around an intruder at (x0, y0), each
// moving with the paper's field u/U = A_r cos e_r + A_theta sin e_theta plus noise.
model::GrainState grains_on_field(double alpha, double body, double speed, double noise, std::uint64_t seed, double x0, double y0) {
  const auto field = theory::make_exponential_field(alpha, 2);
  core::SplitMix64 rng(seed);
  model::GrainState g;
  const double r_in = 0.5 * body, r_out = 3.0 * body;
  for (int i = 0; i < 4000; ++i) {
    const double r = std::sqrt(r_in * r_in + (r_out * r_out - r_in * r_in) * rng.uniform());
    const double th = 2.0 * std::numbers::pi * rng.uniform();
    const auto a = field->amplitudes((r - r_in) / (alpha * body));
    const double ur = a.radial * std::cos(th) + noise * (rng.uniform() - 0.5) * std::sqrt(12.0);
    const double ut = a.azimuthal * std::sin(th) + noise * (rng.uniform() - 0.5) * std::sqrt(12.0);
    g.x.push_back(x0 + r * std::cos(th));
    g.y.push_back(y0 + r * std::sin(th));
    g.vx.push_back(speed * (ur * std::cos(th) - ut * std::sin(th)));
    g.vy.push_back(speed * (ur * std::sin(th) + ut * std::cos(th)));
    g.radius.push_back(5e-4);
  }
  return g;
}

TEST(Field, ProjectionRecoversTheDecayLengthAndCamOfAnExponentialField) {
  const double body = 0.015;
  for (const double alpha : {0.25, 0.3833, 0.6}) {
    model::FieldSpec spec;
    spec.sample_every = 1;
    model::FieldSums sampler(spec, body);
    for (long b = 0; b < spec.batches; ++b)
      for (int k = 0; k < 10; ++k)
        addedmass::dem::sample_field(sampler, grains_on_field(alpha, body, 1.5, 0.3, 100 * b + k + 1, 0.1, 0.02), 0.1, 0.02, 1.5, b);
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

TEST(Field, AnEmptyOrFlatFieldIsRefused) {
  model::FieldSpec spec;
  spec.sample_every = 1;
  model::FieldSums sampler(spec, 0.015);
  EXPECT_THROW(compare::analyse_field(sampler, spec), core::InvalidParameter);
  EXPECT_THROW(addedmass::dem::sample_field(sampler, model::GrainState{}, 0, 0, 0.0, 0), core::InvalidParameter);  // U = 0
  EXPECT_THROW(addedmass::dem::sample_field(sampler, model::GrainState{}, 0, 0, 1.0, spec.batches), core::InvalidParameter);
}

}  // namespace
