#pragma once
// Measurements of the engine itself, for `dem bench` and `dem stability`: its speed on a
// settled bed (the vectorised pass timed against the scalar path in the same run, in
// alternating rounds, so that a noisy machine slows both alike) and the largest step at
// which a scene stays stable.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "addedmass/dem/bed.hpp"
#include "addedmass/dem/scene.hpp"

namespace addedmass::dem {

// The paper's bed (H = 60 d, D = 15 d at h = 15.5 d) with the container's length scaled to
// the grain count, at least 40 d. Throws InvalidParameter("grains") for a count too small
// to cover the intruder at its depth in that box.
Scene bench_scene(long grains);

struct BenchOptions {
  long steps = 2000;
  int rounds = 3;
  int threads = 1;
  double skin_diameters = 0.0;  // 0: the engine's (kSkinDiameters)
};

struct BenchResult {
  double grain_steps_per_second = 0.0, scalar_grain_steps_per_second = 0.0;
  double seconds = 0.0;  // the median round of the vectorised pass
  long grains = 0, steps = 0, rounds = 0, rebuilds = 0;
  int threads = 0;
  double time_step = 0.0, rebuild_fraction = 0.0;
  double mean_neighbours = 0.0, slots_per_grain = 0.0, contacts_per_grain = 0.0;
  bool paths_agree_bitwise = false;  // both paths end in the same state, bit for bit
};
BenchResult bench_engine(const Scene& scene, const Bed& bed, const BenchOptions& options);
nlohmann::json to_json(const BenchResult& result);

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
StabilityResult stability_search(const Scene& scene, const Bed& bed, double speed, double duration, int threads);
nlohmann::json to_json(const StabilityResult& result);

}  // namespace addedmass::dem
