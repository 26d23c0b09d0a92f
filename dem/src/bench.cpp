#include "addedmass/dem/bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <memory>
#include <numbers>

#include "addedmass/core/error.hpp"
#include "addedmass/dem/engine.hpp"

namespace addedmass::dem {
namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

void apply_sweep(const BenchOptions& options, EngineConfig& config) {
  if (options.sweep_steps < 0 || options.sweep_steps > Engine::kMostSweepSteps)
    throw core::InvalidParameter("sweep-steps", "must lie in 0 .. " + std::to_string(Engine::kMostSweepSteps) + " (0: the default)");
  if (options.strip_grains < 0) throw core::InvalidParameter("strip-grains", "must be >= 0 (0: the default)");
  if (options.sweep_steps > 0) config.sweep_steps = options.sweep_steps;
  if (options.strip_grains > 0) config.strip_grains = static_cast<std::size_t>(options.strip_grains);
}

// The wall time of `steps` steps of an engine.
template <class AnyEngine>
double timed_steps(AnyEngine& e, long steps) {
  const auto start = std::chrono::steady_clock::now();
  e.run(steps);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
}  // namespace

namespace {
model::Scene bench_scene_3d(long grains) {
  model::Scene scene;
  scene.name = "bench3d";
  scene.dimension = 3;
  const double d = scene.grains.diameter, p = scene.grains.polydispersity;
  scene.grains.surface_fraction = 0.6;
  scene.bed.packing = 0.6;
  scene.bed.grains = grains;
  scene.bed.settle_speed = 0.005;
  scene.bed.settle_time_max = 0.5;
  scene.time.step_factor = 25.0;
  scene.container.width = 30.0 * d;
  const double height = 31.0 * d, mean_volume = std::numbers::pi * d * d * d * (1.0 + p * p) / 6.0;
  scene.container.length = std::max(40.0 * d, static_cast<double>(grains) * mean_volume / (0.6 * height * *scene.container.width));
  scene.bed.height = height;
  scene.intruder.diameter = 5.0 * d;
  scene.intruder.depth = 10.0 * d;
  scene.intruder.x0 = 0.1 * scene.container.length + scene.intruder.diameter;
  scene.motion.end = std::min(0.9, 1.0 - scene.intruder.diameter / scene.container.length);
  scene.validate();
  return scene;
}
}  // namespace

model::Scene bench_scene(long grains, int dimension) {
  if (dimension == 3) return bench_scene_3d(grains);
  model::Scene scene;
  scene.name = "bench";
  scene.bed.grains = grains;
  const double d = scene.grains.diameter, area = model::mean_grain_area(scene.grains);
  // The paper's bed's height at a surface fraction of 0.83.
  scene.container.length = std::max(40.0 * d, static_cast<double>(grains) * area / (0.83 * 60.0 * d));
  // The free surface must stand the depth and half the intruder above the floor, with two
  // grains under it: the fewest grains that fill a 40 d box so (bed.cpp's expected height).
  const double D = scene.intruder.diameter, needed = *scene.intruder.depth + D / 2 + 2 * d;
  const auto fewest = static_cast<long>(std::ceil((needed * 40.0 * d - std::numbers::pi * D * D / 4) * scene.bed.packing / area));
  if (grains < fewest)
    throw core::InvalidParameter("grains", "must be at least " + std::to_string(fewest) +
                                               " for the bench's bed: the paper's intruder (D = 15 d at depth 15.5 d) in a box 40 d long");
  scene.intruder.x0 = 0.1 * scene.container.length + scene.intruder.diameter;
  // A short box (a few thousand grains) would otherwise have the intruder's program end
  // inside the far wall.
  scene.motion.end = std::min(scene.motion.end, 1.0 - scene.intruder.diameter / scene.container.length);
  // A long bed is settled in tiles of 100 d with periodic seams (as scenes/big.toml), at
  // t_c / 5 (stable to ~t_c / 3 at rest).
  if (grains > 100'000) {
    scene.bed.tile_width = 100.0 * d;
    scene.bed.step_factor = 5.0;
    scene.bed.tile_seams = "periodic";
  }
  scene.validate();
  return scene;
}

namespace {
template <int Dim>
BenchResult bench_in(const model::Scene& scene, const model::Bed& bed, const BenchOptions& options) {
  using Engine = BasicEngine<Dim>;
  const model::Derived derived = model::derive(scene);
  EngineConfig config = engine_config(scene, derived, derived.time_step, options.threads);
  if (options.skin_diameters != 0.0) {
    core::require_positive_finite(options.skin_diameters, "skin");
    config.skin = options.skin_diameters * scene.grains.diameter;
  }
  apply_sweep(options, config);
  Engine engine(config, bed.grains, {bed.intruder});
  std::optional<Engine> frictional;
  if (options.friction > 0.0) {
    core::require_positive_finite(options.friction, "friction");
    model::Scene with_friction = scene;
    with_friction.grains.friction = with_friction.grains.wall_friction = options.friction;
    EngineConfig c = config;
    c.friction = model::scene_friction(with_friction, derived);
    frictional.emplace(c, bed.grains, std::vector<model::KinematicDisk>{bed.intruder});
  }
  config.vectorised = false;
  Engine baseline(config, bed.grains, {bed.intruder});
  for (Engine* e : {&engine, &baseline, frictional ? &*frictional : nullptr}) {
    if (!e) continue;
    e->set_disk_velocity(kIntruder, scene.motion.speed, 0.0);
    e->run(std::min(options.steps, 200L));  // warm up
  }
  const long rebuilds_before = engine.neighbour_rebuilds();
  const double rebuild_before = engine.rebuild_seconds();
  const auto timed = [&](Engine& e) { return timed_steps(e, options.steps); };
  std::vector<double> walls, baseline_walls, friction_walls;
  const int scalar_rounds = options.scalar_rounds > 0 ? std::min(options.scalar_rounds, options.rounds) : options.rounds;
  for (int r = 0; r < options.rounds; ++r) {
    walls.push_back(timed(engine));
    if (r < scalar_rounds) baseline_walls.push_back(timed(baseline));
    if (frictional) friction_walls.push_back(timed(*frictional));
  }
  // The scalar engine takes the same steps as the vectorised one, for the bitwise check.
  if (scalar_rounds < options.rounds) baseline.run(options.steps * (options.rounds - scalar_rounds));
  double total_wall = 0.0;
  for (double w : walls) total_wall += w;
  BenchResult r;
  r.seconds = median(walls);
  const double grain_steps = static_cast<double>(options.steps) * static_cast<double>(engine.size());
  r.grain_steps_per_second = grain_steps / r.seconds;
  r.scalar_grain_steps_per_second = grain_steps / median(baseline_walls);
  if (frictional) r.frictional_grain_steps_per_second = grain_steps / median(friction_walls);
  r.grains = static_cast<long>(engine.size());
  r.steps = options.steps;
  r.rounds = options.rounds;
  r.threads = options.threads;
  r.time_step = config.time_step;
  r.rebuilds = engine.neighbour_rebuilds() - rebuilds_before;
  r.rebuild_fraction = (engine.rebuild_seconds() - rebuild_before) / total_wall;
  r.mean_neighbours = engine.mean_neighbours();
  r.slots_per_grain = engine.slots_per_grain();
  r.contacts_per_grain = 2.0 * engine.grain_contacts() / static_cast<double>(engine.size());
  r.memory_bytes_per_grain = static_cast<double>(engine.memory_bytes()) / static_cast<double>(engine.size());
  r.sweep_steps = engine.config().sweep_steps;
  r.strip_grains = static_cast<long>(engine.config().strip_grains);
  // Both paths took the same steps from the same bed: their states must agree bit for bit.
  const model::GrainState a = engine.state(), b = baseline.state();
  r.paths_agree_bitwise = a.x == b.x && a.y == b.y && a.vx == b.vx && a.vy == b.vy && a.z == b.z && a.vz == b.vz;
  r.dimension = Dim;
  return r;
}
}  // namespace

BenchResult bench_engine(const model::Scene& scene, const model::Bed& bed, const BenchOptions& options) {
  if (options.steps < 1) throw core::InvalidParameter("steps", "must be > 0");
  if (options.rounds < 1) throw core::InvalidParameter("rounds", "must be at least 1");
  if (options.threads < 1) throw core::InvalidParameter("threads", "must be >= 1");
  return scene.dimension == 3 ? bench_in<3>(scene, bed, options) : bench_in<2>(scene, bed, options);
}

nlohmann::json to_json(const BenchResult& r) {
  return {{"dimension", r.dimension},
          {"grain_steps_per_second", r.grain_steps_per_second},
          {"grains", r.grains},
          {"steps", r.steps},
          {"rounds", r.rounds},
          {"threads", r.threads},
          {"seconds", r.seconds},
          {"time_step", r.time_step},
          {"simd_width", simd_width()},
          {"fused_multiply_add", fused_multiply_add()},
          {"scalar_grain_steps_per_second", r.scalar_grain_steps_per_second},
          {"speedup_over_scalar", r.grain_steps_per_second / r.scalar_grain_steps_per_second},
          {"paths_agree_bitwise", r.paths_agree_bitwise},
          {"rebuilds", r.rebuilds},
          {"rebuild_fraction", r.rebuild_fraction},
          {"ns_per_grain_step", 1e9 / r.grain_steps_per_second},
          {"mean_neighbours", r.mean_neighbours},
          {"slots_per_grain", r.slots_per_grain},
          {"contacts_per_grain", r.contacts_per_grain},
          {"memory_bytes_per_grain", r.memory_bytes_per_grain},
          {"sweep_steps", r.sweep_steps},
          {"strip_grains", r.strip_grains},
          {"frictional_grain_steps_per_second", r.frictional_grain_steps_per_second > 0.0 ? nlohmann::json(r.frictional_grain_steps_per_second) : nlohmann::json(nullptr)},
          {"friction_cost", r.frictional_grain_steps_per_second > 0.0 ? nlohmann::json(r.grain_steps_per_second / r.frictional_grain_steps_per_second) : nlohmann::json(nullptr)}};
}

RateComparison compare_rates(const model::Scene& scene, const model::Bed& bed, const model::Scene& baseline_scene, const model::Bed& baseline_bed,
                             const BenchOptions& options) {
  if (options.steps < 1) throw core::InvalidParameter("steps", "must be > 0");
  if (options.rounds < 1) throw core::InvalidParameter("rounds", "must be at least 1");
  if (options.threads < 1) throw core::InvalidParameter("threads", "must be >= 1");
  const auto engine_on = [&](const model::Scene& s, const model::Bed& b) {
    const model::Derived derived = model::derive(s);
    EngineConfig config = engine_config(s, derived, derived.time_step, options.threads);
    if (options.skin_diameters != 0.0) config.skin = options.skin_diameters * s.grains.diameter;
    apply_sweep(options, config);
    auto e = std::make_unique<Engine>(config, b.grains, std::vector<model::KinematicDisk>{b.intruder});
    e->set_disk_velocity(kIntruder, s.motion.speed, 0.0);
    return e;
  };
  auto big = engine_on(scene, bed), small = engine_on(baseline_scene, baseline_bed);
  // The same grain-steps per round on each (the baseline takes more steps), at least the asked.
  const double grains = static_cast<double>(big->size()), baseline_grains = static_cast<double>(small->size());
  const long steps = options.steps;
  const long baseline_steps = std::max(options.steps, std::lround(static_cast<double>(options.steps) * grains / baseline_grains));
  big->run(std::min(steps, 200L));
  small->run(std::min(baseline_steps, 200L));
  std::vector<double> rates, baseline_rates;
  for (int r = 0; r < options.rounds; ++r) {
    rates.push_back(grains * static_cast<double>(steps) / timed_steps(*big, steps));
    baseline_rates.push_back(baseline_grains * static_cast<double>(baseline_steps) / timed_steps(*small, baseline_steps));
  }
  RateComparison c;
  c.grain_steps_per_second = median(rates);
  c.baseline_grain_steps_per_second = median(baseline_rates);
  c.ratio = c.grain_steps_per_second / c.baseline_grain_steps_per_second;
  c.grains = static_cast<long>(big->size());
  c.baseline_grains = static_cast<long>(small->size());
  c.steps = steps;
  c.baseline_steps = baseline_steps;
  c.rounds = options.rounds;
  c.threads = options.threads;
  return c;
}

nlohmann::json to_json(const RateComparison& c) {
  return {{"grain_steps_per_second", c.grain_steps_per_second},
          {"paper_bed_grain_steps_per_second", c.baseline_grain_steps_per_second},
          {"ratio", c.ratio},
          {"grains", c.grains},
          {"paper_bed_grains", c.baseline_grains},
          {"steps", c.steps},
          {"paper_bed_steps", c.baseline_steps},
          {"rounds", c.rounds},
          {"threads", c.threads}};
}

StabilityResult stability_search(const model::Scene& scene, const model::Bed& bed, double speed, double duration, int threads) {
  core::require_positive_finite(duration, "duration");
  core::require_positive_finite(speed, "speed");
  const model::Derived derived = model::derive(scene);
  StabilityResult result;
  result.contact_time = derived.contact_time;
  result.speed = speed;
  result.duration = duration;
  for (double factor : {100.0, 50.0, 25.0, 12.0, 8.0, 6.0, 4.0, 3.0, 2.0, 1.5}) {
    const EngineConfig config = engine_config(scene, derived, derived.contact_time / factor, threads);
    StabilityTrial trial{factor, config.time_step, true, ""};
    const auto trial_in = [&](auto&& engine) {
      engine.set_disk_velocity(kIntruder, speed, 0.0);
      engine.run(std::lround(duration / config.time_step));
    };
    try {
      if (scene.dimension == 3)
        trial_in(Engine3(config, bed.grains, {bed.intruder}));
      else
        trial_in(Engine(config, bed.grains, {bed.intruder}));
    } catch (const EngineGuardTripped& e) {
      trial.stable = false;
      trial.reason = e.what();
    }
    result.trials.push_back(trial);
    if (!trial.stable) break;
    result.largest_stable_time_step = config.time_step;
  }
  return result;
}

nlohmann::json to_json(const StabilityResult& r) {
  nlohmann::json trials = nlohmann::json::array();
  for (const StabilityTrial& t : r.trials)
    trials.push_back({{"step_factor", t.step_factor}, {"time_step", t.time_step}, {"stable", t.stable}, {"reason", t.reason}});
  return {{"largest_stable_time_step", r.largest_stable_time_step}, {"contact_time", r.contact_time}, {"speed", r.speed},
          {"duration", r.duration}, {"trials", trials}};
}

}  // namespace addedmass::dem
