// A 3D scene on dem/ from the bed to the record: spheres poured in a box periodic across the
// motion come to rest inside it at a random packing, the bed file keeps every coordinate,
// and a run stopped and resumed writes bitwise the record of one that was not.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

#include "addedmass/core/error.hpp"
#include "addedmass/dem/bed.hpp"
#include "addedmass/dem/run.hpp"
#include "addedmass/model/grains.hpp"
#include "addedmass/model/scene.hpp"

namespace {
using namespace addedmass;
namespace fs = std::filesystem;

model::Scene small_3d(const std::string& shape = "") {
  model::Scene s = model::parse_scene(R"(
name = "small-3d"
dimension = 3
[grains]
surface_fraction = 0.6
[container]
length = 0.016
width = 0.007
[bed]
height = 0.007
packing = 0.6
settle_time_max = 0.3
settle_speed = 0.01
[intruder]
diameter = 0.003
x0 = 0.004
depth = 0.0035
[motion]
speed = 0.5
end = 0.6
[time]
step_factor = 25
[record]
block_steps = 200
)", "small-3d");
  s.intruder.shape = shape;
  s.validate();
  return s;
}

const model::Bed& small_bed() {
  static const model::Bed bed = dem::prepare_bed(small_3d(), 1);
  return bed;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

TEST(Bed3D, PouredSpheresRestInsideTheirPeriodicBoxAtARandomPacking) {
  const model::Scene scene = small_3d();
  const model::Bed& bed = small_bed();
  const model::GrainState& g = bed.grains;
  ASSERT_EQ(static_cast<long>(g.size()), model::derive(scene).grains);
  ASSERT_EQ(g.z.size(), g.size());
  EXPECT_TRUE(bed.measures.settled);
  // Frictionless spheres poured and settled: between random loose and random close packing
  // (the surface measured at the highest grain of each column: a little below the bulk).
  EXPECT_GT(bed.measures.surface_fraction, 0.55);
  EXPECT_LT(bed.measures.surface_fraction, 0.66);
  const double d = scene.grains.diameter, W = *scene.container.width, L = scene.container.length;
  double deepest = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_GE(g.z[i], 0.0) << i;
    EXPECT_LT(g.z[i], W) << i;
    deepest = std::max({deepest, g.radius[i] - g.y[i], g.radius[i] - g.x[i], g.x[i] + g.radius[i] - L});
    for (std::size_t j = i + 1; j < g.size(); ++j) {
      double dz = g.z[i] - g.z[j];
      dz -= W * std::round(dz / W);  // the nearest image across the periodic width
      const double dist = std::sqrt((g.x[i] - g.x[j]) * (g.x[i] - g.x[j]) + (g.y[i] - g.y[j]) * (g.y[i] - g.y[j]) + dz * dz);
      deepest = std::max(deepest, g.radius[i] + g.radius[j] - dist);
    }
    const double to_intruder = std::sqrt((g.x[i] - bed.intruder.x) * (g.x[i] - bed.intruder.x) + (g.y[i] - bed.intruder.y) * (g.y[i] - bed.intruder.y) +
                                         (g.z[i] - bed.intruder.z) * (g.z[i] - bed.intruder.z));
    deepest = std::max(deepest, g.radius[i] + bed.intruder.radius - to_intruder);
  }
  // At rest under gravity the overlaps are the weight's, a fraction of a percent of d.
  EXPECT_LT(deepest, 0.01 * d);
  EXPECT_GT(deepest, 0.0);
  EXPECT_DOUBLE_EQ(bed.intruder.z, W / 2);
  EXPECT_NEAR(bed.measures.intruder_depth, 0.0035, 0.25 * d);

  const fs::path file = fs::temp_directory_path() / ("addedmass_bed3d_" + std::to_string(::getpid()) + ".bed");
  model::save_bed(file, bed);
  const model::Bed back = model::load_bed(file);
  EXPECT_EQ(back.grains.z, g.z);
  EXPECT_EQ(back.grains.x, g.x);
  EXPECT_EQ(back.intruder.z, bed.intruder.z);
  EXPECT_EQ(back.fingerprint, bed.fingerprint);
  fs::remove(file);
}

TEST(Run3D, AResumedRunWritesBitwiseTheRecordOfAnUninterruptedOne) {
  const model::Scene scene = small_3d();
  const fs::path base = fs::temp_directory_path() / ("addedmass_run3d_" + std::to_string(::getpid()));
  dem::RunOptions straight{base / "straight", false, 1, std::nullopt, true, false, {}, {}, {}};
  const dem::RunResult a = dem::run_scene(scene, small_bed(), straight);
  ASSERT_TRUE(a.completed);
  ASSERT_GT(a.blocks.size(), 5u);
  dem::RunOptions first{base / "resumed", false, 2, 3000, true, false, {}, {}, {}};
  EXPECT_FALSE(dem::run_scene(scene, small_bed(), first).completed);
  dem::RunOptions second{base / "resumed", true, 1, std::nullopt, true, false, {}, {}, {}};
  ASSERT_TRUE(dem::run_scene(scene, small_bed(), second).completed);
  EXPECT_EQ(read_text(base / "straight" / "forces.csv"), read_text(base / "resumed" / "forces.csv"));
  // The drag opposes the motion; the summary says the run was 3D.
  double mean = 0.0;
  for (const auto& block : a.blocks) mean += block.fx / static_cast<double>(a.blocks.size());
  EXPECT_LT(mean, 0.0);
  EXPECT_NE(read_text(base / "straight" / "summary.json").find("\"dimension\": 3"), std::string::npos);
  fs::remove_all(base);
}

TEST(Run3D, ABedForASphereIsNotACylindersAndACylinderIsRefusedBetweenWalls) {
  const model::Scene cylinder = small_3d("cylinder");
  EXPECT_NE(model::bed_fingerprint(cylinder), model::bed_fingerprint(small_3d()));
  const fs::path out = fs::temp_directory_path() / ("addedmass_run3d_other_" + std::to_string(::getpid()));
  dem::RunOptions options{out, false, 1, std::nullopt, true, false, {}, {}, {}};
  try {
    dem::run_scene(cylinder, small_bed(), options);
    ADD_FAILURE() << "a sphere's bed was taken for a cylinder's";
  } catch (const core::InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "bed");
  }
  EXPECT_FALSE(fs::exists(out / "forces.csv"));
  model::Scene walls = cylinder;
  walls.container.sides = "walls";
  try {
    walls.validate();
    ADD_FAILURE() << "a cylinder between walls was accepted";
  } catch (const core::InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "intruder.shape");
  }
  fs::remove_all(out);
}

}  // namespace
