// The bed around the intruder from snapshots: a lattice bed with a heap and a compacted box
// of known size gives them back; dem's snapshots read back as written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "addedmass/compare/analysis/bed_profile.hpp"
#include "addedmass/core/error.hpp"
#include "addedmass/dem/vtk.hpp"

namespace {
using namespace addedmass;

constexpr double d = 1e-3, D = 10 * d, L = 0.3, H = 0.05;

// A square lattice of grains of diameter d (centres at (i + 1/2) d, (j + 1/2) d) filling
// [0, L] x [0, H], but for the intruder's disk at (x, y).
compare::BedSnapshot lattice(double x, double y) {
  compare::BedSnapshot s;
  for (int i = 0; i < static_cast<int>(std::lround(L / d)); ++i)
    for (int j = 0; j < static_cast<int>(std::lround(H / d)); ++j) {
      const double gx = (i + 0.5) * d, gy = (j + 0.5) * d;
      if (std::hypot(gx - x, gy - y) < 0.5 * D) continue;
      s.x.push_back(gx);
      s.y.push_back(gy);
      s.radius.push_back(0.5 * d);
    }
  s.intruder_x = x;
  s.intruder_y = y;
  s.intruder_diameter = D;
  return s;
}

TEST(BedProfile, TheSurfaceIsTheTopOfEachColumnsHighestGrain) {
  compare::BedSnapshot s = lattice(0.05, 0.035);
  s.x.push_back(0.1005);  // one grain on top, in column 50 of width 2 d
  s.y.push_back(H + 0.5 * d);
  s.radius.push_back(0.5 * d);
  const auto top = compare::surface_columns(s, L, 2 * d);
  ASSERT_EQ(top.size(), 150u);
  EXPECT_NEAR(top[10], H, 1e-12);
  EXPECT_NEAR(top[50], H + d, 1e-12);
  EXPECT_THROW(compare::surface_columns(s, L, 0.0), core::InvalidParameter);
}

TEST(BedProfile, AHeapAndACompactedBoxAheadAreMeasured) {
  const double y = 0.035;
  const compare::BedSnapshot first = lattice(0.05, y);
  compare::BedSnapshot now = lattice(0.05 + 3 * D, y);
  now.time = 0.1;
  // A heap one grain high over the 2 D ahead of the intruder's centre...
  const double x = now.intruder_x;
  for (int i = 0; i < 20; ++i) {
    now.x.push_back(x + (i + 0.5) * d);
    now.y.push_back(H + 0.5 * d);
    now.radius.push_back(0.5 * d);
  }
  // ... and ten more grains in the D x D box ahead of its front: 110 for 100.
  for (int i = 0; i < 10; ++i) {
    now.x.push_back(x + 0.5 * D + (i + 0.25) * d);
    now.y.push_back(y + 0.1 * d);
    now.radius.push_back(0.5 * d);
  }
  const auto p = compare::profile_snapshot(first, now, L, d);
  EXPECT_NEAR(p.travel_over_D, 3.0, 1e-12);
  EXPECT_NEAR(p.heap_height_over_D, d / D, 1e-12);
  EXPECT_NEAR(p.heap_area_over_D2, 2 * D * d / (D * D), 1e-12);
  const double lattice_packing = std::numbers::pi / 4;
  EXPECT_NEAR(p.packing_before, lattice_packing, 1e-12);
  EXPECT_NEAR(p.packing_ahead, 1.1 * lattice_packing, 1e-12);
  // Without the heap and the extra grains, nothing has changed.
  const auto flat = compare::profile_snapshot(first, lattice(0.05 + 3 * D, y), L, d);
  EXPECT_NEAR(flat.heap_height_over_D, 0.0, 1e-12);
  EXPECT_NEAR(flat.heap_area_over_D2, 0.0, 1e-12);
  EXPECT_NEAR(flat.packing_ahead, flat.packing_before, 1e-12);
}

TEST(BedProfile, DemsSnapshotsReadBackAsWritten) {
  const auto dir = std::filesystem::temp_directory_path() / "addedmass_bed_profile_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  model::GrainState g;
  g.x = {0.001, 0.0025, 0.1234567891};
  g.y = {0.002, 0.0031, 0.0456};
  g.vx = {0.0, 1.0, -0.5};
  g.vy = {0.0, 0.25, 0.0};
  g.radius = {5e-4, 4.5e-4, 5.5e-4};
  model::KinematicDisk body;
  body.x = 0.05;
  body.y = 0.03;
  body.radius = 0.0075;
  dem::SnapshotWriter(dir).write(0.125, g, body);
  const auto s = compare::read_snapshot_points(dir / "grains_000000.vtp");
  ASSERT_EQ(s.x.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.x[i], g.x[i], 1e-9 * std::abs(g.x[i]));
    EXPECT_NEAR(s.y[i], g.y[i], 1e-9 * std::abs(g.y[i]));
    EXPECT_NEAR(s.radius[i], g.radius[i], 1e-9 * g.radius[i]);
  }
  // A run directory without snapshots, or a damaged snapshot, is refused by name.
  EXPECT_THROW(compare::read_bed_profile(dir), core::InvalidParameter);
  std::ofstream(dir / "broken.vtp") << "<VTKFile><PolyData>";
  EXPECT_THROW(compare::read_snapshot_points(dir / "broken.vtp"), core::InvalidParameter);
  std::filesystem::remove_all(dir);
}

}  // namespace
