#pragma once
// A run: the intruder moved through a settled bed by the scene's velocity program, the
// force on it recorded. Checkpoints are written atomically every
// output.checkpoint_seconds of wall time and on SIGINT/SIGTERM; a resumed run gives
// bitwise the same records as one that never stopped.
//
// Files in the output directory:
//   scene.toml      the scene, every key written
//   forces.csv      block averages: time_s, x_m, speed_m_s, fx_N, fy_N, contacts, steps
//   forces.bin      every step, if record.every_step (see README "Record formats")
//   summary.json    every scene parameter and derived quantity, the seed, the version
//   checkpoint.bin  the state to resume from
#include <filesystem>
#include <optional>
#include <functional>
#include <string>
#include <vector>

#include "addedmass/dem/bed.hpp"
#include "addedmass/model/program.hpp"
#include "addedmass/model/records.hpp"
#include "addedmass/model/scene.hpp"

namespace addedmass::dem {


struct RunOptions {
  std::filesystem::path out_dir;
  bool resume = false;
  int threads = 0;                   // 0: the scene's (0 there: every core)
  std::optional<long> stop_after;    // stop (with a checkpoint) after this many steps: for tests
  bool quiet = false;                // no progress on stderr
  // Integrate only the scene's prefix, to its fork point, and leave it in out_dir as
  // prefix.bin (a checkpoint known by the prefix's key) for the branches to start from.
  bool prefix_only = false;
  // A prefix's directory (prefix.bin) to start from instead of the bed's step 0; it must be
  // this scene's prefix (the same key) and of this engine revision.
  std::filesystem::path fork_from;
  // Called every 1000 steps with the step count and the fraction of the travel done (the
  // Python package's progress bar); it does not change the run.
  std::function<void(long steps, double fraction)> progress;
  // EngineConfig::sweep_min_grains instead of the engine's: a speed setting (the tests set
  // 0, for sweeps of several steps on a tiny bed).
  std::optional<std::size_t> sweep_min_grains;
  // The command that asked for the run, written at the head of its records.
  std::string provenance = "addedmass";
};

struct RunResult {
  std::vector<model::ForceBlock> blocks;
  long steps = 0;            // the steps the record covers
  long steps_computed = 0;   // the ones integrated by this run (and its resumptions), not its prefix
  double wall_seconds = 0.0;
  // The process's CPU time over the same steps, all threads: the core time the run really
  // took, which wall time x threads overstates when the cores are shared.
  // cpu_seconds_estimated is the part of it that is wall time x threads instead, for the
  // pieces a checkpoint of format 5 or older carried (it did not record CPU time).
  double cpu_seconds = 0.0, cpu_seconds_estimated = 0.0;
  bool completed = false;  // the intruder reached its end; false: stopped (signal, stop_after)
  double grain_steps_per_second = 0.0;
  double rebuild_fraction = 0.0;
};

// Runs that share their start. A ramp's record before the ramp depends on the bed, the
// physics and U_i, t_a only: runs that differ in Gamma, U_f or where they end agree bit for
// bit up to the ramp's first step. That prefix is integrated once (prefix_only), and each
// branch continues from it (fork_from), giving the same record as a run from step 0.
struct ForkPoint {
  long steps = 0;   // the prefix's steps: the first step whose midpoint is past t_a
  std::string key;  // 16 hex digits: the hash of the scene's key text without what the
                    // branches may differ in (motion.acceleration, final_speed, end)
};
// The fork point of a ramp scene, or none: a constant program, a ramp at t_a = 0, a run
// that ends before its ramp, or one that writes snapshots (their numbering is the run's own).
std::optional<ForkPoint> fork_point(const model::Scene& scene);
// The scene's fork point, after checking options.prefix_only and options.fork_from against it
// (InvalidParameter naming them): before any bed is prepared.
std::optional<ForkPoint> require_fork_options(const model::Scene& scene, const RunOptions& options);

// With `resume`, throws InvalidParameter("resume") unless out_dir holds a checkpoint, saying
// whether the run there has finished instead: checked before any bed is prepared.
void require_resumable(const std::filesystem::path& out_dir, bool resume);
RunResult run_scene(const model::Scene& scene, const model::Bed& bed, const RunOptions& options);

// What a checkpoint says of itself, beside the state it carries.
struct CheckpointInfo {
  long steps = 0;
  // The engine revision (kEngineRevision) that wrote it: one of another revision is not resumed.
  int engine_revision = 0;
  // The fingerprint of the bed it was computed on (0: not recorded, format 4 and older): one
  // computed on another bed is not resumed, nor branched from.
  std::uint64_t bed = 0;
  // The run's time so far (a branch's from its fork): wall, CPU, and the wall time of the
  // pieces whose CPU time was not recorded (format 5 and older: all of it).
  double wall_seconds = 0.0, cpu_seconds = 0.0, unmeasured_wall_seconds = 0.0;
};
// Reads a checkpoint whole (for tools, the run cache and the fuzz targets). Throws
// InvalidParameter naming the file if it is truncated, corrupted or of an unknown format.
CheckpointInfo read_checkpoint_info(const std::filesystem::path& file);



}  // namespace addedmass::dem
