#pragma once
// Measurements of the engine itself, for `dem bench` and `dem stability`: its speed on a
// settled bed (the vectorised pass timed against the scalar path in the same run, in
// alternating rounds, so that a noisy machine slows both alike) and the largest step at
// which a scene stays stable.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "addedmass/dem/bed.hpp"
#include "addedmass/model/scene.hpp"

namespace addedmass::dem {

// The paper's bed (H = 60 d, D = 15 d at h = 15.5 d) with the container's length scaled to
// the grain count, at least 40 d (10^6 grains: L = 16,000 d, a bed far longer than the
// caches hold); above 10^5 grains settled in tiles of 100 d with periodic seams at t_c / 5
// (bed.tile_width, bed.tile_seams, bed.step_factor). Throws InvalidParameter("grains") for
// a count too small to cover the intruder at its depth in a 40 d box.
// dimension 3: spheres in a box 30 d wide (periodic) and 31 d deep, a sphere of D = 5 d at
// a depth of 10 d, the length from the count (at least 40 d).
model::Scene bench_scene(long grains, int dimension = 2);
inline constexpr long kPaperBedGrains = 23465;

struct BenchOptions {
  long steps = 2000;
  int rounds = 3;
  int threads = 1;
  double skin_diameters = 0.0;  // 0: the engine's (model::kSkinDiameters)
  int scalar_rounds = 0;        // rounds of the scalar path (0: `rounds`); it is 5x slower
  int sweep_steps = 0;          // steps per sweep over the bed (0: the scenes' engine_config's)
  long strip_grains = 0;        // grains per strip of a sweep (0: the engine's)
  // > 0: also the frictional pass (this mu between grains and at the walls, the scene's
  // tangential law) on the same bed, in the same alternating rounds: friction's cost.
  double friction = 0.0;
};

struct BenchResult {
  int dimension = 2;
  double grain_steps_per_second = 0.0, scalar_grain_steps_per_second = 0.0;
  double seconds = 0.0;  // the median round of the vectorised pass
  long grains = 0, steps = 0, rounds = 0, rebuilds = 0;
  int threads = 0;
  double time_step = 0.0, rebuild_fraction = 0.0;
  double mean_neighbours = 0.0, slots_per_grain = 0.0, contacts_per_grain = 0.0;
  bool paths_agree_bitwise = false;  // both paths end in the same state, bit for bit
  double memory_bytes_per_grain = 0.0;  // the engine's heap over its grains
  int sweep_steps = 1;                  // the engine's steps per sweep
  long strip_grains = 0;                // and grains per strip
  double frictional_grain_steps_per_second = 0.0;  // with BenchOptions::friction (else 0)
};
BenchResult bench_engine(const model::Scene& scene, const model::Bed& bed, const BenchOptions& options);
nlohmann::json to_json(const BenchResult& result);

// The per-grain rate on a bed against the paper's bed, timed in alternating rounds in one
// run (the vectorised pass only), so that a noisy machine slows both alike.
struct RateComparison {
  double grain_steps_per_second = 0.0, baseline_grain_steps_per_second = 0.0;
  double ratio = 0.0;  // the first over the baseline: 1 when the bed's size costs nothing per grain
  long grains = 0, baseline_grains = 0, steps = 0, baseline_steps = 0;
  int rounds = 0, threads = 0;
};
RateComparison compare_rates(const model::Scene& scene, const model::Bed& bed, const model::Scene& baseline_scene, const model::Bed& baseline_bed,
                             const BenchOptions& options);
nlohmann::json to_json(const RateComparison& comparison);

struct StabilityTrial {
  double step_factor = 0.0, time_step = 0.0;
  bool stable = false;
  std::string reason;  // the guard's message where unstable
};
struct StabilityResult {
  double largest_stable_time_step = 0.0, contact_time = 0.0, speed = 0.0, duration = 0.0;
  std::vector<StabilityTrial> trials;  // t_c / 100, t_c / 50, ... until the first unstable one
};
// The scene's run from its bed for `duration` simulated seconds at intruder speed `speed`,
// at dt = t_c / f for decreasing f, until a guard trips.
StabilityResult stability_search(const model::Scene& scene, const model::Bed& bed, double speed, double duration, int threads);
nlohmann::json to_json(const StabilityResult& result);

}  // namespace addedmass::dem
