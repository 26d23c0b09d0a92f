// A bed of tiles (bed.tile_width), with or without a background damping while it settles
// (bed.settle_damping), is the same granular medium as one settled whole: the same packing
// and density profile, the same free surface and the same steady drag at U = 0.5 m/s, each
// within the error bars of the two beds; a seam between tiles is no less packed than a
// wall; and a damped bed is at rest undamped.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "addedmass/compare/analysis/estimators.hpp"
#include "addedmass/dem/bed.hpp"
#include "addedmass/dem/run.hpp"
#include "addedmass/model/scene.hpp"

namespace {
using namespace addedmass;
namespace fs = std::filesystem;

// A medium bed: L = 120 d, H = 30 d (3,750 grains), D = 10 d at the paper's depth ratio;
// tiles of 30 d.
model::Scene medium(bool tiled, bool damped = false, bool periodic = false) {
  std::string text = R"(
[container]
length = 0.12
[bed]
height = 0.03
[intruder]
diameter = 0.01
x0 = 0.012
depth = 0.010333
[motion]
speed = 0.5
end = 0.75
[time]
step_factor = 25
[record]
block_steps = 200
)";
  model::Scene s = model::parse_scene(text, "medium");
  if (tiled) s.bed.tile_width = 0.03;
  if (damped) s.bed.settle_damping = 0.002;
  if (periodic) s.bed.tile_seams = "periodic";
  return s;
}

struct Bulk {
  double mean = 0.0, deviation = 0.0, error = 0.0;
};
Bulk bulk(const dem::BedStructure& b) { return {b.bulk_fraction, b.strip_fraction_sd, b.bulk_fraction_error}; }

// Hands the tiled bed it prepared to `tiled_bed` when given one.
void expect_the_same_medium(const model::Scene& tiled_scene, model::Bed* tiled_bed = nullptr) {
  const model::Scene whole_scene = medium(false);
  ASSERT_NE(model::bed_fingerprint(whole_scene), model::bed_fingerprint(tiled_scene));
  const model::Bed whole = dem::prepare_bed(whole_scene, 2), tiled = dem::prepare_bed(tiled_scene, 2);
  ASSERT_TRUE(whole.measures.settled);
  ASSERT_TRUE(tiled.measures.settled);
  // The same grains, but for those the intruder displaced when it was put in (~20 here).
  EXPECT_NEAR(static_cast<double>(tiled.grains.size()), static_cast<double>(whole.grains.size()), 0.01 * whole.grains.size());
  const double d = whole_scene.grains.diameter;
  EXPECT_NEAR(tiled.measures.intruder_depth, *tiled_scene.intruder.depth, 0.25 * d);

  const double strip = 1.0 * d, slab = 3.0 * d;
  const dem::BedStructure a = dem::bed_structure(whole_scene, whole, slab, strip), b = dem::bed_structure(tiled_scene, tiled, slab, strip);
  const Bulk bulk_a = bulk(a), bulk_b = bulk(b);
  std::cout << "bulk packing: whole " << bulk_a.mean << " +- " << bulk_a.error << ", tiled " << bulk_b.mean << " +- " << bulk_b.error
            << " (strips of 1 d: sd " << bulk_a.deviation << ", " << bulk_b.deviation << ")\n";
  EXPECT_LT(std::abs(bulk_a.mean - bulk_b.mean), 3.0 * std::hypot(bulk_a.error, bulk_b.error));
  // The free surface: its height (the error of a mean over the 2 d columns) and roughness.
  const double columns = whole_scene.container.length / (2.0 * d) - 4.0;
  const double surface_error = std::hypot(a.surface_roughness, b.surface_roughness) / std::sqrt(columns);
  std::cout << "surface: whole " << a.surface_height / d << " d (rough " << a.surface_roughness / d << " d), tiled "
            << b.surface_height / d << " d (rough " << b.surface_roughness / d << " d)\n";
  EXPECT_LT(std::abs(a.surface_height - b.surface_height), 3.0 * surface_error);
  EXPECT_LT(std::abs(a.surface_roughness - b.surface_roughness), 0.5 * d);
  // The density profile, slab by slab.
  ASSERT_EQ(a.fraction_by_height.size(), b.fraction_by_height.size());
  for (std::size_t k = 0; k < a.fraction_by_height.size(); ++k) {
    std::cout << "slab " << k << ": " << a.fraction_by_height[k] << " +- " << a.fraction_by_height_error[k] << " | "
              << b.fraction_by_height[k] << " +- " << b.fraction_by_height_error[k] << "\n";
    EXPECT_LT(std::abs(a.fraction_by_height[k] - b.fraction_by_height[k]),
              3.0 * std::hypot(a.fraction_by_height_error[k], b.fraction_by_height_error[k]) + 1e-3)
        << "slab " << k;
  }
  // A seam may keep the layer its patch's wall ordered (1 d wide, packing ~0.78-0.80 against
  // the bulk's 0.85, measured): no seam is less packed than the whole bed's own walls are.
  const std::size_t strips = a.fraction_by_x.size();
  const double wall = std::min({a.fraction_by_x[0], a.fraction_by_x[1], a.fraction_by_x[strips - 2], a.fraction_by_x[strips - 1]});
  std::cout << "the whole bed's wall strips: " << a.fraction_by_x[0] << ", " << a.fraction_by_x[1] << ", " << a.fraction_by_x[strips - 2]
            << ", " << a.fraction_by_x[strips - 1] << "\n";
  const double tile = tiled_scene.container.length / std::round(tiled_scene.container.length / *tiled_scene.bed.tile_width);
  for (double seam = tile; seam < tiled_scene.container.length - 0.5 * tile; seam += tile) {
    const auto k = static_cast<std::size_t>(std::lround(seam / strip));
    for (std::size_t s : {k - 1, k}) {
      if (std::isnan(b.fraction_by_x[s])) continue;
      std::cout << "seam at " << seam / d << " d, strip " << s << ": " << b.fraction_by_x[s] << "\n";
      EXPECT_GT(b.fraction_by_x[s], wall - 3.0 * bulk_a.deviation) << "strip " << s;
    }
  }
  EXPECT_NEAR(a.contacts_per_grain, b.contacts_per_grain, 0.05 * a.contacts_per_grain);

  // The steady drag at U = 0.5 m/s through each.
  const fs::path base = fs::temp_directory_path() / ("addedmass_tiled_" + std::to_string(::getpid()));
  double force[2], error[2];
  for (int i = 0; i < 2; ++i) {
    dem::RunOptions o;
    o.out_dir = base / (i == 0 ? "whole" : "tiled");
    o.threads = 2;
    o.quiet = true;
    ASSERT_TRUE(dem::run_scene(i == 0 ? whole_scene : tiled_scene, i == 0 ? whole : tiled, o).completed);
    const compare::SteadyForce f = compare::steady_force(compare::read_force_record(o.out_dir));
    force[i] = f.force.mean;
    error[i] = f.force.standard_error;
  }
  std::cout << "F_S: whole " << force[0] << " +- " << error[0] << " N, tiled " << force[1] << " +- " << error[1] << " N\n";
  EXPECT_LT(std::abs(force[0] - force[1]), 3.0 * std::hypot(error[0], error[1]));
  fs::remove_all(base);
  if (tiled_bed) *tiled_bed = tiled;
}

// The fastest rms speed of the scene's prepared bed over 20 ms left alone (no background
// damping, the intruder held).
double fastest_undamped(const model::Scene& scene, const model::Bed& bed) {
  const model::Derived derived = model::derive(scene);
  const dem::EngineConfig config = dem::engine_config(scene, derived, derived.contact_time / scene.bed.step_factor, 2);
  dem::Engine engine(config, bed.grains, {bed.intruder});
  double fastest = 0.0;
  for (int k = 0; k < 20; ++k) {
    engine.run(std::lround(1e-3 / config.time_step));
    fastest = std::max(fastest, std::sqrt(2.0 * engine.kinetic_energy() / (derived.grain_mass * static_cast<double>(engine.size()))));
  }
  return fastest;
}

TEST(TiledBed, IsTheSameMediumAsABedSettledWhole) { expect_the_same_medium(medium(true)); }

TEST(TiledBed, DampedWhileSettlingIsTheSameMediumAndAtRestUndamped) {
  const model::Scene damped = medium(true, true);
  ASSERT_NE(model::bed_fingerprint(damped), model::bed_fingerprint(medium(true)));
  model::Bed bed;
  expect_the_same_medium(damped, &bed);
  if (HasFatalFailure()) return;
  // At rest without the damping, as the preparation checked before it stopped: 20 ms of the
  // bed on its own, the intruder held, stay below the criterion. (A bed settled undamped is
  // only below it at the instant it stops, and may creep back above it.)
  const double damped_speed = fastest_undamped(damped, bed);
  std::cout << "rms speed over 20 ms undamped: at most " << damped_speed << " m/s\n";
  EXPECT_LT(damped_speed, damped.bed.settle_speed);
}

// Periodic seams (bed.tile_seams = "periodic"): the patch settled with a periodic x and laid
// in plain copies, the block (the first tile) and the far tile settled against their
// neighbours' edges, held. The same medium, at rest undamped, and its seams are the bulk's:
// each seam's strips packed as the bulk is, not as a wall's layer.
TEST(TiledBed, WithPeriodicSeamsIsTheSameMediumAndAtRestUndamped) {
  const model::Scene periodic = medium(true, true, true);
  ASSERT_NE(model::bed_fingerprint(periodic), model::bed_fingerprint(medium(true, true)));
  model::Bed bed;
  expect_the_same_medium(periodic, &bed);
  if (HasFatalFailure()) return;
  const double speed = fastest_undamped(periodic, bed);
  std::cout << "rms speed over 20 ms undamped: at most " << speed << " m/s\n";
  EXPECT_LT(speed, periodic.bed.settle_speed);
  const double d = periodic.grains.diameter;
  const dem::BedStructure b = dem::bed_structure(periodic, bed, 3.0 * d, 1.0 * d);
  for (double seam = 0.03; seam < 0.1; seam += 0.03) {
    const auto k = static_cast<std::size_t>(std::lround(seam / d));
    for (std::size_t s : {k - 1, k}) {
      if (std::isnan(b.fraction_by_x[s])) continue;
      EXPECT_GT(b.fraction_by_x[s], b.bulk_fraction - 3.0 * b.strip_fraction_sd) << "strip " << s;
    }
  }
}

}  // namespace
