#pragma once
// Sweeps: a base scene and the runs that vary it, run into a cache keyed by the scene.
//
// A sweep file (TOML):
//   name = "fig4-quick"
//   base = "../scenes/quick-unsteady.toml"   # relative to the sweep file; or a [base] table
//   [[run]]
//   label = "gamma-250"
//   set = { motion = { acceleration = 250.0 } }   # merged over the base, key by key
//
// Ramps that agree up to their start (dem::fork_point) share that prefix: it is integrated
// once into the cache's "prefix-KEY" directory, and each branch continues from it, with
// bitwise the record it would have from step 0. A prefix is made when two unfinished runs
// share it, or used when it is already there.
//
// The cache holds one directory per distinct scene, named by a hash of the scene's physics
// (everything but its name, thread count and checkpoint interval: they do not change a
// result), and one settled bed per distinct bed fingerprint. A run whose summary.json
// exists is finished and is never redone; one with a checkpoint resumes.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "addedmass/compare/study/launcher.hpp"
#include "addedmass/dem/run.hpp"
#include "addedmass/model/scene.hpp"

namespace addedmass::compare {

struct SweepRun {
  std::string label;
  model::Scene scene;
};

struct Sweep {
  std::string name;
  std::vector<SweepRun> runs;
};

// Throws InvalidParameter naming the file and the key for a malformed sweep, an unknown
// scene key or an out-of-range value in any run.
Sweep read_sweep(const std::filesystem::path& file);
// Where a sweep file's runs go unless told otherwise: the file without its extension, + .runs.
std::filesystem::path default_cache(const std::filesystem::path& sweep_file);
Sweep parse_sweep(std::string_view text, const std::string& source, const std::filesystem::path& base_directory);

// The cache key of a scene: 16 hex digits.
std::string run_key(const model::Scene& scene);

enum class RunStatus { finished, resumable, fresh };

class RunCache {
 public:
  explicit RunCache(std::filesystem::path root);
  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path run_directory(const model::Scene& scene) const;
  std::filesystem::path bed_file(const model::Scene& scene) const;
  RunStatus status(const model::Scene& scene) const;
  // A ramp's prefix (dem::ForkPoint), shared by the runs that agree up to its start:
  // "prefix-KEY", finished when its prefix.bin is of this engine revision and was computed
  // on the bed of fingerprint `bed` (the branches' bed).
  std::filesystem::path prefix_directory(const dem::ForkPoint& fork) const;
  RunStatus prefix_status(const dem::ForkPoint& fork, std::uint64_t bed) const;

 private:
  std::filesystem::path root_;
};

struct SweepOptions {
  int jobs = 1;     // runs at once (where the launcher can); each gets cores / jobs threads
  bool quiet = false;
  RunLauncher* launcher = nullptr;  // how the runs are carried out (nullptr: in this process)
};

// The cache's index of its runs by name, labels.csv beside the key-named directories:
// "run,key" lines ("steady/U-0.5,060c9d740cd9d8a1"), the sweep's runs merged into those
// already listed, sorted. Written by run_sweep and by the figures for their sweeps.
void write_label_index(const Sweep& sweep, const RunCache& cache);

// What a sweep has still to compute: its prefixes (finished ones included, which are
// only branched from), then its unfinished runs, each distinct scene once, in the sweep's
// order; a run that starts fresh from a prefix has its fork point.
struct SweepWork {
  struct Prefix {
    dem::ForkPoint fork;
    SweepRun run;  // the first of its branches: the scene it is integrated with
    RunStatus status = RunStatus::fresh;
  };
  struct Run {
    SweepRun run;
    RunStatus status = RunStatus::fresh;
    std::optional<dem::ForkPoint> fork;  // set when it branches from a prefix
  };
  std::vector<Prefix> prefixes;
  std::vector<Run> runs;
};
// from_nothing: as if the cache were empty (what the sweep costs from scratch).
SweepWork sweep_work(const Sweep& sweep, const RunCache& cache, bool from_nothing = false);

// The shell commands that run the sweep's unfinished runs independently (prepare the beds
// first, then the prefixes, then the runs in any order or at once): for a scheduler elsewhere. The scene files
// are written into the cache by this call.
std::vector<std::string> sweep_commands(const Sweep& sweep, const RunCache& cache, const std::string& executable);

// Runs every unfinished run of the sweep (beds first) through the launcher, its log in the
// run directory's run.log. Returns the run
// directories in the sweep's order. Throws OutputError if a run failed, naming its log.
std::vector<std::filesystem::path> run_sweep(const Sweep& sweep, const RunCache& cache, const SweepOptions& options);

}  // namespace addedmass::compare
