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
#include "addedmass/dem/scene.hpp"

namespace addedmass::dem {

struct ForceBlock {
  double time = 0.0;      // mean time of the block's steps [s], from the start of motion
  double x = 0.0;         // mean intruder position [m]
  double speed = 0.0;     // mean intruder speed [m/s]
  double fx = 0.0;        // mean force of the grains on the intruder [N]
  double fy = 0.0;
  double contacts = 0.0;  // mean number of grains touching the intruder
  long steps = 0;
};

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
};

struct RunResult {
  std::vector<ForceBlock> blocks;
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

// The intruder's speed at time t after the start of motion.
double program_speed(const MotionSpec& motion, double t);
// Which phase of the program the time t is in: 0 before the ramp (or a constant
// program), 1 on the ramp, 2 after it. A step belongs to the phase of its midpoint, where
// its speed is taken; force blocks never span two phases.
int program_phase(const MotionSpec& motion, double t);

// The intruder's march under its program, the one loop that the run, its plan
// (planned_steps), its progress estimate and the LAMMPS deck's step plan all follow: the
// step from t_n = n dt moves the intruder by dt U(t_n + dt / 2), belongs to the phase of
// that midpoint, and the run ends before the first step that starts at x >= end L.
struct ProgramStep {
  long index;       // n
  double time;      // t_n = n dt [s]
  double position;  // x at t_n [m]
  double speed;     // U(t_n + dt / 2) [m/s]
  int phase;        // program_phase at the midpoint
};
class ProgramMarch {
 public:
  ProgramMarch(const MotionSpec& motion, double end_x, double time_step, long first_step, double first_position)
      : motion_(motion), end_x_(end_x), dt_(time_step), n_(first_step), x_(first_position) {}
  bool done() const { return !(x_ < end_x_); }
  // The step at hand; then the march is at the next one. Throws InvalidParameter("motion")
  // where the intruder stands still or backs away before its end (the run would not end).
  ProgramStep next();

 private:
  const MotionSpec& motion_;
  double end_x_, dt_;
  long n_;
  double x_;
};
// A march over the whole of the scene's run from x0 (the bed's intruder position).
ProgramMarch march_of(const Scene& scene, double x0, double time_step);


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
std::optional<ForkPoint> fork_point(const Scene& scene);
// The scene's fork point, after checking options.prefix_only and options.fork_from against it
// (InvalidParameter naming them): before any bed is prepared.
std::optional<ForkPoint> require_fork_options(const Scene& scene, const RunOptions& options);

// The steps a run of the scene takes from its bed to its end (the intruder moved by the
// run's own arithmetic): for plans, before anything is run.
long planned_steps(const Scene& scene);

// With `resume`, throws InvalidParameter("resume") unless out_dir holds a checkpoint, saying
// whether the run there has finished instead: checked before any bed is prepared.
void require_resumable(const std::filesystem::path& out_dir, bool resume);
RunResult run_scene(const Scene& scene, const Bed& bed, const RunOptions& options);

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

// Reads forces.csv back (for tests and compare).
std::vector<ForceBlock> read_force_blocks(const std::filesystem::path& file);


}  // namespace addedmass::dem
