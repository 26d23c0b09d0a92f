#pragma once
// The cost of a sweep before it is run: per run (prefixes first) the steps its record will
// cover, the steps still to integrate (a branch does not integrate its prefix; a finished
// run nothing), the grain-steps, the core-hours at a measured throughput and the wall time
// on this machine; and, to size a sweep, the error of C_AM per core-hour measured on the
// committed runs at D = 15 d. Nothing is run.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "addedmass/compare/study/sweep.hpp"

namespace addedmass::compare {

// Grain-steps per core-second: given, or the median over the finished runs of this engine
// revision (model::grain_steps_per_core_second of their summaries) in the cache, else in the
// caches beside it, else measured now (dem bench on 3,000 grains, one thread, ~10 s).
struct Throughput {
  double grain_steps_per_core_second = 0.0;
  std::string source;
  long runs = 0;  // how many summaries the median is of (0: given)
};
// Throws InvalidParameter("throughput") for a given value that is not positive and finite.
Throughput measured_throughput(const RunCache& cache, std::optional<double> given);

struct PlannedRun {
  std::string label, key;
  std::string forked_from;  // the prefix key a branch continues from ("" otherwise)
  bool prefix = false;      // the shared prefix itself
  RunStatus status = RunStatus::fresh;
  double intruder_diameter_over_d = 0.0;
  long grains = 0, steps = 0, steps_to_compute = 0;
  double grain_steps = 0.0;  // grains x steps_to_compute
  double core_hours = 0.0;   // to compute, at the throughput
  std::optional<double> measured_core_hours;  // a finished run's own (model::core_seconds)
};

// A bed the sweep still has to prepare, and what that is expected to cost (PlannedBed's
// model, measured on this project's beds: docs/engine.md, "What a bed costs").
struct PlannedBed {
  std::string file, label;  // the bed file, and the first run that needs it
  long grains = 0;
  bool tiled = false;
  double settle_step = 0.0;          // [s]: t_c / bed.step_factor
  double settle_time = 0.0;          // simulated seconds of settling, all its settlings
  double settle_time_most = 0.0;     // every settling to bed.settle_time_max
  double grain_steps = 0.0, core_hours = 0.0, core_hours_most = 0.0;
};
// The expected simulated settling of a scene's bed: a bed settled whole takes one settling
// of kSettleFallTimes fall times sqrt(2 H / g) (the median of the 55 whole beds of the paper
// preset's size sweep: 2.3-5.1), and a second when its intruder's depth is missed; a tiled
// bed its patch's settling, its intruder's block's (and with periodic seams each end tile's
// outside the block), and the whole bed's relaxation: 0.5 s with mirrored seams (the D = 30 d
// beds: 0.33 and 0.47 s), 0.1 s with periodic ones (scenes/big.toml: 0.095 s).
inline constexpr double kSettleFallTimes = 3.2;
inline constexpr double kTiledRelaxation = 0.5;          // [s]
inline constexpr double kPeriodicTiledRelaxation = 0.1;  // [s]
PlannedBed plan_bed(const model::Scene& scene, const Throughput& throughput);

struct SweepPlan {
  std::string name;
  bool from_nothing = false;
  std::vector<PlannedBed> beds;  // to prepare (all of them, from nothing)
  std::vector<PlannedRun> runs;
  Throughput throughput;
  int cores = 1;
  double grain_steps = 0.0, core_hours = 0.0, wall_hours = 0.0;  // still to compute, beds included
  double bed_core_hours = 0.0, bed_core_hours_most = 0.0;        // of which the beds
  double steps_recorded = 0.0, steps_computed = 0.0;             // of the unfinished runs
};
// from_nothing: the whole sweep's cost, as if nothing in the cache were finished.
SweepPlan plan_sweep(const Sweep& sweep, const RunCache& cache, const Throughput& throughput, int cores, bool from_nothing = false);

// C_AM's error against its cost at D = 15 d, from the paper preset's finished unsteady
// sweep in `paper_cache`: the fit's standard error and the grain-steps its runs integrated
// (the cost in a unit that does not depend on the engine's speed, which has changed since
// some of them ran; their own core-hours are kept too). The error falls as 1/sqrt(cost):
// grain_steps_for(e) = grain_steps (cam_error / e)^2.
struct ErrorCost {
  double cam = 0.0, cam_error = 0.0, grain_steps = 0.0, measured_core_hours = 0.0;
  long runs = 0;
  double grain_steps_for(double error) const { return grain_steps * (cam_error / error) * (cam_error / error); }
};
std::optional<ErrorCost> error_cost_at_15d(const std::filesystem::path& paper_cache);

nlohmann::json to_json(const SweepPlan& plan);
nlohmann::json to_json(const ErrorCost& cost, const Throughput& throughput);
// For people: one line per run, the totals, the reference.
std::string plan_text(const SweepPlan& plan, const std::optional<ErrorCost>& reference);
// What `compare sweep --plan --json` prints (and the Python package returns): the plan on
// `cores` cores at the throughput given or measured, with "error_cost_at_15d" from the
// paper preset's cache (null where it has no finished ramps at D = 15 d).
nlohmann::json plan_json(const Sweep& sweep, const RunCache& cache, std::optional<double> throughput, int cores, bool from_nothing,
                         const std::filesystem::path& paper_cache);

}  // namespace addedmass::compare
