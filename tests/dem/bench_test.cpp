// The engine's own measurements as library functions: the bench's bed, its timing of both
// paths, and the search for the largest stable step.
#include <gtest/gtest.h>

#include <cmath>

#include "addedmass/core/error.hpp"
#include "addedmass/dem/bench.hpp"

namespace {
using namespace addedmass::dem;
using namespace addedmass::model;
using addedmass::core::InvalidParameter;

TEST(Bench, SceneScalesThePapersBedAndRefusesTooFewGrains) {
  const Scene big = bench_scene(23500);
  EXPECT_NEAR(big.container.length, 0.375, 0.01);  // the paper's box at 23,500 grains
  const Scene small = bench_scene(2000);
  EXPECT_DOUBLE_EQ(small.container.length, 0.04);  // at least 40 d
  EXPECT_EQ(*small.bed.grains, 2000);
  try {
    bench_scene(500);
    ADD_FAILURE() << "500 grains cannot cover the intruder";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "grains");
  }
}

// A loose lattice above the floor, not settled: what is timed needs no rest state.
Bed loose_bed(const Scene& scene, int columns, int rows) {
  Bed bed;
  const double d = scene.grains.diameter;
  bed.intruder = {scene.intruder.x0, 0.5 * rows * 1.3 * d, 0.0, 0.0, scene.intruder.diameter / 2};
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < columns; ++c) {
      const double x = (c + 0.5 + 0.25 * (r % 2)) * 1.3 * d, y = (r + 0.6) * 1.3 * d;
      if (std::hypot(x - bed.intruder.x, y - bed.intruder.y) < bed.intruder.radius + 0.7 * d) continue;  // clear of the intruder
      bed.grains.x.push_back(x);
      bed.grains.y.push_back(y);
      bed.grains.vx.push_back(0.0);
      bed.grains.vy.push_back(0.0);
      bed.grains.radius.push_back(0.5 * d * (0.9 + 0.2 * ((r * columns + c) % 3) / 2.0));
    }
  return bed;
}

TEST(Bench, BothPathsAreTimedAndAgreeBitForBit) {
  Scene scene = bench_scene(2000);
  scene.intruder.diameter = 0.004;
  scene.intruder.x0 = 0.03;
  const Bed bed = loose_bed(scene, 28, 20);
  const BenchResult r = bench_engine(scene, bed, {60, 1, 1, 0.0});
  EXPECT_TRUE(r.paths_agree_bitwise);
  EXPECT_EQ(r.grains, static_cast<long>(bed.grains.size()));
  EXPECT_GT(r.grains, 500);
  EXPECT_EQ(r.steps, 60);
  EXPECT_GT(r.grain_steps_per_second, 0.0);
  EXPECT_GT(r.scalar_grain_steps_per_second, 0.0);
  EXPECT_DOUBLE_EQ(r.time_step, derive(scene).time_step);
  EXPECT_EQ(to_json(r)["grains"], r.grains);
  EXPECT_THROW(bench_engine(scene, bed, {0, 1, 1, 0.0}), InvalidParameter);
}

TEST(Bench, StabilitySearchStopsAtTheFirstUnstableStep) {
  Scene scene = bench_scene(2000);
  scene.intruder.diameter = 0.004;
  scene.intruder.x0 = 0.03;
  const Bed bed = loose_bed(scene, 28, 20);
  const StabilityResult r = stability_search(scene, bed, 2.0, 2e-4, 1);
  ASSERT_FALSE(r.trials.empty());
  for (std::size_t i = 1; i < r.trials.size(); ++i) {
    EXPECT_LT(r.trials[i].step_factor, r.trials[i - 1].step_factor);
    EXPECT_TRUE(r.trials[i - 1].stable);  // only the last may have tripped
  }
  // The largest stable step is the last stable trial's (none: 0).
  double largest = 0.0;
  for (const StabilityTrial& t : r.trials)
    if (t.stable) largest = t.time_step;
  EXPECT_DOUBLE_EQ(r.largest_stable_time_step, largest);
  EXPECT_GT(r.trials.size(), 3u);  // a loose bed is stable well past t_c / 25
  EXPECT_DOUBLE_EQ(r.trials.front().time_step, r.contact_time / 100.0);
  EXPECT_THROW(stability_search(scene, bed, 2.0, -1.0, 1), InvalidParameter);
}
}  // namespace
