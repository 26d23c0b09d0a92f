// `addedmass dem ...`: the DEM engine on the command line.
#include <omp.h>
#include <unistd.h>

#include <memory>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <optional>
#include <sstream>

#include "addedmass/core/files.hpp"
#include "addedmass/dem/bed.hpp"
#include "addedmass/dem/bench.hpp"
#include "addedmass/model/calibration.hpp"
#include "addedmass/dem/engine.hpp"
#include "addedmass/dem/run.hpp"
#include "addedmass/model/scene.hpp"
#include "addedmass/lammps/deck.hpp"
#include "addedmass/core/error.hpp"
#include "addedmass/core/format.hpp"
#include "command.hpp"

namespace addedmass::app {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using core::InvalidParameter;

model::Scene scene_or_default(const std::string& file) { return file.empty() ? model::Scene{} : model::read_scene(file); }

// ---- dem calibrate ---------------------------------------------------------------------

struct CalibrateCommand {
  double restitution = 0.5, speed = 1.0;
  std::string rule = "clamped", scene_file;
  bool as_json = false;

  void add(CLI::App* dem_cmd, Dispatch& dispatch) {
    CLI::App* sub = dem_cmd->add_subcommand("calibrate", "the damping lambda that gives e_n at impact speed v0 (two-body ODE)");
    sub->add_option("--e-n", restitution, "target restitution coefficient")->capture_default_str();
    sub->add_option("--v0", speed, "impact speed of the calibration [m/s]")->capture_default_str();
    sub->add_option("--rule", rule, "end of contact: clamped | overlap")->capture_default_str();
    sub->add_option("--scene", scene_file, "take the grains (d, E, mass) from this scene");
    sub->add_flag("--json", as_json, "print one JSON object");
    sub->callback([this, &dispatch] { dispatch.action = [this](std::ostream& out) { return run(out); }; });
  }

  int run(std::ostream& out) const {
    const auto end_rule = model::parse_end_of_contact(rule);
    model::Scene scene = scene_or_default(scene_file);
    const model::Derived derived = model::derive(scene);
    const auto cal = model::calibrate_damping(restitution, speed, derived.effective_mass, derived.stiffness, end_rule);
    json j = {{"lambda", cal.lambda}, {"beta", cal.beta}, {"contact_time", cal.contact_time},
              {"time_scale", cal.time_scale}, {"e_n", restitution}, {"v0", speed}, {"rule", rule},
              {"stiffness", derived.stiffness}, {"grain_mass", derived.grain_mass},
              {"hertz_contact_time", model::hertz_contact_time(derived.effective_mass, derived.stiffness, speed)}};
    // With lambda fixed, e_n depends on the speed (beta ~ v^(-1/5)), and on the pair:
    // a grain on a wall or on the intruder has m_eff = m, not m / 2.
    json table = json::array();
    for (double v : {0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0}) {
      const auto gg = model::collide(cal.lambda, v, derived.effective_mass, derived.stiffness, end_rule);
      const auto gw = model::collide(cal.lambda, v, derived.grain_mass, derived.stiffness, end_rule);
      table.push_back({{"speed", v}, {"e_n_grain_grain", gg.restitution}, {"e_n_grain_wall", gw.restitution},
                       {"contact_time_grain_grain", gg.contact_time}});
    }
    j["e_n_of_speed"] = table;
    if (as_json) {
      out << j.dump(2) << "\n";
      return 0;
    }
    out << "lambda = " << number(cal.lambda) << " N s/m  (beta = " << number(cal.beta) << ")\n"
        << "contact time at " << number(speed) << " m/s: " << number(cal.contact_time) << " s (undamped Hertz: "
        << number(j["hertz_contact_time"].get<double>()) << " s)\n"
        << "speed [m/s]   e_n grain-grain   e_n grain-wall\n";
    for (const auto& row : table)
      out << "  " << std::setw(8) << row["speed"].get<double>() << "      " << std::setw(10)
          << number(row["e_n_grain_grain"].get<double>()).substr(0, 8) << "        "
          << number(row["e_n_grain_wall"].get<double>()).substr(0, 8) << "\n";
    return 0;
  }
};

// ---- dem collide -----------------------------------------------------------------------

struct CollideCommand {
  double restitution = 0.5, speed = 1.0, test_speed = 0.0;
  std::string rule = "clamped", scene_file, lammps_dir;
  CLI::Option* test_speed_option = nullptr;
  bool as_json = false;

  void add(CLI::App* dem_cmd, Dispatch& dispatch) {
    CLI::App* sub = dem_cmd->add_subcommand("collide", "calibrate at v0, then collide two grains at --speed through the engine itself");
    sub->add_option("--e-n", restitution, "target restitution coefficient")->capture_default_str();
    sub->add_option("--v0", speed, "calibration speed [m/s]")->capture_default_str();
    test_speed_option = sub->add_option("--speed", test_speed, "impact speed of the collision [m/s] (default: v0)");
    sub->add_option("--rule", rule, "end of contact: clamped | overlap")->capture_default_str();
    sub->add_option("--scene", scene_file, "take the grains and the time step from this scene");
    sub->add_option("--lammps", lammps_dir, "also write the same collision as a LAMMPS deck (in.collision) in this directory");
    sub->add_flag("--json", as_json, "print one JSON object");
    sub->callback([this, &dispatch] { dispatch.action = [this](std::ostream& out) { return run(out); }; });
  }

  int run(std::ostream& out) const {
    const auto end_rule = model::parse_end_of_contact(rule);
    const double w = test_speed_option->count() ? test_speed : speed;
    core::require_positive_finite(w, "speed");
    model::Scene scene = scene_or_default(scene_file);
    const model::Derived derived = model::derive(scene);
    const auto cal = model::calibrate_damping(restitution, speed, derived.effective_mass, derived.stiffness, end_rule);
    const double t_c = model::hertz_contact_time(derived.effective_mass, derived.stiffness, w);
    const double dt = scene.time.step ? *scene.time.step : t_c / scene.time.step_factor;
    const auto collision = dem::collide_in_engine(
        scene.grains.diameter, derived.grain_mass,
        model::NormalContact{model::HertzElastic{derived.stiffness}, model::ViscousDamping{cal.lambda}, end_rule}, w, dt,
        scene.guards.max_overlap * scene.grains.diameter);
    const double e = collision.restitution;
    const long steps = collision.steps;
    if (!lammps_dir.empty()) {
      model::Scene with_rule = scene;
      with_rule.grains.rule = end_rule;
      lammps::write_collision_deck(with_rule, cal.lambda, w, dt, lammps_dir);
    }
    const double contact = collision.contact_time;
    json j = {{"e_n", e}, {"contact_time", contact}, {"target_e_n", restitution}, {"v0", speed}, {"speed", w},
              {"lambda", cal.lambda}, {"time_step", dt}, {"steps", steps}, {"rule", rule},
              {"ode_e_n", model::collide(cal.lambda, w, derived.effective_mass, derived.stiffness, end_rule).restitution}};
    if (as_json) {
      out << j.dump(2) << "\n";
      return 0;
    }
    out << "engine: e_n = " << number(e) << ", contact time " << number(contact) << " s ("
        << std::lround(contact / dt) << " steps of " << number(dt) << " s)\n"
        << "ODE at the same speed: e_n = " << number(j["ode_e_n"].get<double>()) << " (target " << number(restitution)
        << " at " << number(speed) << " m/s)\n";
    return 0;
  }
};

// ---- dem prepare, run ------------------------------------------------------------------

// Settling progress on stderr: in place on a terminal, every 30 s otherwise, and where each
// settling of a preparation ended (a tiled bed's stages: how long each took to rest).
dem::Progress settling_progress() {
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  auto last = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
  auto previous = std::make_shared<std::optional<dem::SettlingProgress>>();
  return [tty, last, previous](const dem::SettlingProgress& p) {
    if (*previous && (*previous)->settling != p.settling) {
      const dem::SettlingProgress& e = **previous;
      std::ostringstream line;
      line << "settling " << e.settling + 1 << " (" << e.grains << " grains) ended at t = " << std::fixed << std::setprecision(3) << e.time
           << " s, rms speed " << std::scientific << std::setprecision(2) << e.rms_speed << " m/s";
      std::cerr << (tty ? "\r" : "") << line.str() << (tty ? "   \n" : "\n") << std::flush;
    }
    *previous = p;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - *last).count() < (tty ? 0.5 : 30.0)) return;
    *last = now;
    std::ostringstream line;
    line << "settling " << p.settling + 1 << " (" << p.grains << " grains): t = " << std::fixed << std::setprecision(3) << p.time
         << " s (" << std::setprecision(0) << 100.0 * p.fraction << "% of the longest), rms speed " << std::scientific
         << std::setprecision(2) << p.rms_speed << " m/s" << (p.damped ? ", damped" : "");
    std::cerr << (tty ? "\r" : "") << line.str() << (tty ? "   " : "\n") << std::flush;
  };
}

void print_bed(std::ostream& out, const model::Bed& bed, const model::Scene& scene) {
  const auto& m = bed.measures;
  const double d = scene.grains.diameter;
  out << bed.grains.size() << " grains, free surface H = " << number(m.surface_height) << " m (" << number(m.surface_height / d)
      << " d), phi = " << number(m.surface_fraction) << ", measured density " << number(m.mass_density)
      << " kg/m^3 (nominal " << number(model::derive(scene).nominal_density) << ")\n"
      << "intruder at y0 = " << number(bed.intruder.y) << " m, depth h = " << number(m.intruder_depth) << " m ("
      << number(m.intruder_depth / d) << " d); settled " << (m.settled ? "yes" : "NO") << " after "
      << number(m.settle_time) << " s, " << m.contacts << " contacts\n";
}

struct PrepareCommand {
  std::string scene_file, bed_file;
  int threads = 0;
  void add(CLI::App* dem_cmd, Dispatch& dispatch) {
    CLI::App* sub = dem_cmd->add_subcommand("prepare", "pour and settle the scene's bed around the fixed intruder");
    sub->add_option("scene", scene_file, "scene file (TOML)")->required();
    sub->add_option("-o,--out", bed_file, "bed file to write (default: SCENE with .bed)");
    sub->add_option("--threads", threads, "threads (default: the scene's, else every core)");
    sub->callback([this, &dispatch] { dispatch.action = [this](std::ostream& out) { return run(out); }; });
  }
  int run(std::ostream& out) const {
    const model::Scene scene = model::read_scene(scene_file);
    model::preflight(scene, model::derive(scene));
    const fs::path target = bed_file.empty() ? model::default_bed_file(scene_file) : fs::path(bed_file);
    if (target.has_parent_path()) core::require_writable_directory(target.parent_path());
    const int t = dem::thread_count(threads, scene);
    const auto start = std::chrono::steady_clock::now();
    if (fs::exists(dem::preparation_checkpoint(target)))
      std::cerr << "continuing from the checkpoint " << dem::preparation_checkpoint(target).string() << " if it is this bed's\n";
    const model::Bed bed = dem::prepare_and_save_bed(scene, target, t, settling_progress());
    if (::isatty(STDERR_FILENO)) std::cerr << "\n";
    print_bed(out, bed, scene);
    out << "wrote " << target.string() << " in " << number(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count())
        << " s\n";
    return 0;
  }
};

struct RunCommand {
  std::string scene_file, bed_file, out_dir, fork_from;
  bool resume = false, prefix_only = false;
  int threads = 0;
  long stop_after = 0;
  CLI::Option* stop_option = nullptr;
  void add(CLI::App* dem_cmd, Dispatch& dispatch) {
    CLI::App* sub = dem_cmd->add_subcommand("run", "move the intruder through the settled bed and record the force on it");
    sub->add_option("scene", scene_file, "scene file (TOML)")->required();
    sub->add_option("--bed", bed_file, "settled bed (default: SCENE with .bed; prepared if missing)");
    sub->add_option("--out", out_dir, "output directory (default: SCENE without extension, + .run)");
    sub->add_flag("--resume", resume, "continue from the checkpoint in the output directory");
    sub->add_option("--threads", threads, "threads (default: the scene's, else every core)");
    sub->add_flag("--prefix-only", prefix_only, "integrate only the ramp's prefix (to its fork point) into DIR/prefix.bin");
    sub->add_option("--fork-from", fork_from, "start from the prefix in this directory (written by --prefix-only)");
    stop_option = sub->add_option("--stop-after", stop_after, "stop with a checkpoint after this many steps");
    sub->callback([this, &dispatch] { dispatch.action = [this](std::ostream& out) { return run(out); }; });
  }
  int run(std::ostream& out) const {
    const model::Scene scene = model::read_scene(scene_file);
    const fs::path bed_path = bed_file.empty() ? model::default_bed_file(scene_file) : fs::path(bed_file);
    const fs::path dir = out_dir.empty() ? fs::path(scene_file).replace_extension(".run") : fs::path(out_dir);
    core::require_writable_directory(dir);
    dem::require_resumable(dir, resume);
    model::preflight(scene, model::derive(scene));
    dem::RunOptions options;
    options.out_dir = dir;
    options.resume = resume;
    options.prefix_only = prefix_only;
    options.fork_from = fork_from;
    dem::require_fork_options(scene, options);
    const int t = dem::thread_count(threads, scene);
    if (!fs::exists(bed_path) && bed_file.empty()) std::cerr << "preparing the bed " << bed_path.string() << "\n";
    const model::Bed bed = dem::open_or_prepare_bed(scene, {bed_path, !bed_file.empty()}, t, settling_progress());
    options.threads = t;
    options.provenance = command_line();
    if (stop_option->count()) options.stop_after = stop_after;
    const dem::RunResult r = dem::run_scene(scene, bed, options);
    if (!r.completed) {
      std::cerr << "addedmass: run stopped at step " << r.steps << " with a checkpoint in " << dir.string() << "\n";
      return kExitFailure;
    }
    print_bed(out, bed, scene);
    if (prefix_only) {
      out << "the prefix: " << r.steps << " steps in " << number(r.wall_seconds) << " s\nwrote " << (dir / "prefix.bin").string() << "\n";
      return 0;
    }
    out << r.steps << " steps";
    if (r.steps_computed != r.steps) out << " (" << r.steps_computed << " computed here, the rest forked)";
    out << ", " << r.blocks.size() << " force blocks in " << number(r.wall_seconds) << " s (" << number(r.cpu_seconds) << " s of CPU, "
        << number(r.grain_steps_per_second) << " grain-steps/s, rebuilds " << number(100 * r.rebuild_fraction)
        << "% of the time)\nwrote " << (dir / "forces.csv").string() << " and " << (dir / "summary.json").string() << "\n";
    return 0;
  }
};

// ---- dem export-lammps -----------------------------------------------------------------

struct ExportLammpsCommand {
  std::string scene_file, bed_file, out_dir;
  int types = 16;
  bool as_json = false;
  void add(CLI::App* dem_cmd, Dispatch& dispatch) {
    CLI::App* sub = dem_cmd->add_subcommand("export-lammps", "write the scene and its settled bed as a LAMMPS input deck (lammps/deck.hpp)");
    sub->add_option("scene", scene_file, "scene file (TOML)")->required();
    sub->add_option("--out", out_dir, "directory for in.addedmass, data.bed, scene.toml, summary.json")->required();
    sub->add_option("--bed", bed_file, "settled bed (default: SCENE with .bed; prepared if missing)");
    sub->add_option("--types", types, "diameter types the grains are binned into for LAMMPS's per-type stiffness")->capture_default_str();
    sub->add_flag("--json", as_json, "print one JSON object");
    sub->callback([this, &dispatch] { dispatch.action = [this](std::ostream& out) { return run(out); }; });
  }
  int run(std::ostream& out) const {
    const model::Scene scene = model::read_scene(scene_file);
    if (types < 1 || types > 64) throw InvalidParameter("types", "must be between 1 and 64");
    if (scene.field.enabled())
      throw InvalidParameter("field.sample_every", "the velocity field is sampled by dem/ only: remove [field] to export the scene");
    const fs::path bed_path = bed_file.empty() ? model::default_bed_file(scene_file) : fs::path(bed_file);
    core::require_writable_directory(out_dir);
    lammps::ExportOptions options;
    options.types = types;
    options.provenance = command_line();
    model::Bed bed;
    // A 3D scene without --bed: LAMMPS pours its bed itself (in.settle); with one, dem/'s.
    if (scene.dimension == 2 || !bed_file.empty()) {
      model::preflight(scene, model::derive(scene));
      if (!fs::exists(bed_path) && bed_file.empty()) std::cerr << "preparing the bed " << bed_path.string() << "\n";
      bed = dem::open_or_prepare_bed(scene, {bed_path, !bed_file.empty()}, dem::thread_count(0, scene), settling_progress());
    }
    const lammps::ExportReport r = lammps::export_scene(scene, bed, out_dir, options);
    json j = {{"deck", r.deck.string()}, {"data", r.data.string()}, {"atoms", r.atoms},
              {"diameter_types", r.binning.diameters.size()}, {"steps", r.steps.total()},
              {"phase_steps", {r.steps.phase_steps[0], r.steps.phase_steps[1], r.steps.phase_steps[2]}},
              {"stiffness_deviation_pair", r.binning.max_pair_deviation},
              {"stiffness_deviation_wall", r.binning.max_wall_deviation},
              {"stiffness_deviation_intruder", r.binning.max_intruder_deviation}};
    if (as_json) {
      out << j.dump(2) << "\n";
      return 0;
    }
    out << "wrote " << r.deck.string() << " and " << r.data.string() << ": " << r.atoms << " atoms, "
        << r.binning.diameters.size() << " diameter types (stiffness within " << number(100 * r.binning.max_pair_deviation).substr(0, 5)
        << "% pair, " << number(100 * r.binning.max_wall_deviation).substr(0, 5) << "% wall, "
        << number(100 * r.binning.max_intruder_deviation).substr(0, 5) << "% intruder), " << r.steps.total() << " steps\n"
        << "run: cd " << out_dir << " && mpirun -np N lmp -in in.addedmass\n"
        << "then: addedmass compare " << (scene.motion.program == model::Program::ramp ? "unsteady" : "steady") << " " << out_dir << "\n";
    return 0;
  }
};

// ---- dem bench -------------------------------------------------------------------------

struct BenchCommand {
  long grains = 23500, steps = 2000;
  int threads = 0, rounds = 3, sweep_steps = 0, dimension = 2;
  long strip_grains = 0;
  double skin = 0.0, friction = 0.0;
  std::string bed_file, scene_file, baseline_bed_file;
  bool as_json = false, baseline = false;
  void add(CLI::App* dem_cmd, Dispatch& dispatch) {
    CLI::App* sub = dem_cmd->add_subcommand("bench", "grain-steps per second on a settled bed with the intruder moving");
    sub->add_option("--scene", scene_file, "time this scene's bed (--bed, else SCENE with .bed; prepared if missing) instead of a generated one");
    sub->add_option("--grains", grains, "grains in the bed (the paper's: ~23,500)")->capture_default_str();
    sub->add_option("--dimension", dimension, "2: disks (the paper's bed); 3: spheres in a box 30 d wide and 31 d deep, periodic across the motion")
        ->capture_default_str();
    sub->add_option("--steps", steps, "steps to time")->capture_default_str();
    sub->add_option("--threads", threads, "threads (default: every core)");
    sub->add_option("--skin", skin, "Verlet skin in grain diameters (default: the engine's, 0.2)");
    sub->add_option("--rounds", rounds, "timed rounds of each path (the median is reported)")->capture_default_str();
    sub->add_option("--sweep-steps", sweep_steps, "steps per sweep over the bed, 1-8 (default: the scenes', 8; beds under 10^5 grains take single steps)");
    sub->add_option("--strip-grains", strip_grains, "grains per strip of a sweep (default: the engine's)");
    sub->add_option("--bed", bed_file, "cache the settled bed in this file (made if missing)");
    sub->add_flag("--baseline", baseline,
                  "also time the paper's bed (23,465 grains) in alternating rounds: the per-grain rate's ratio (always above 10^5 grains)");
    sub->add_option("--baseline-bed", baseline_bed_file, "cache the paper's bed for --baseline in this file (made if missing)");
    sub->add_option("--friction", friction, "also time the frictional pass at this mu (grains and walls) on the same bed, in the same rounds: friction's cost");
    sub->add_flag("--json", as_json, "print one JSON object");
    sub->callback([this, &dispatch] { dispatch.action = [this](std::ostream& out) { return run(out); }; });
  }
  int run(std::ostream& out) const {
    if (grains < 10) throw InvalidParameter("grains", "must be at least 10");
    if (dimension != 2 && dimension != 3) throw InvalidParameter("dimension", "must be 2 or 3");
    if (!scene_file.empty() && dimension != 2) throw InvalidParameter("dimension", "a --scene says its own dimension");
    const auto no_baseline_in_3d = [&](int d) {
      if (baseline && d != 2)
        throw InvalidParameter("baseline", "compares a 2D bed's per-grain rate with the paper's: a 3D bed's has no such baseline");
    };
    no_baseline_in_3d(dimension);
    if (steps < 1) throw InvalidParameter("steps", "must be > 0");
    if (threads < 0) throw InvalidParameter("threads", "must be >= 0");
    if (rounds < 1) throw InvalidParameter("rounds", "must be at least 1");
    if (skin != 0.0) core::require_positive_finite(skin, "skin");
    if (sweep_steps < 0 || sweep_steps > dem::Engine::kMostSweepSteps)
      throw InvalidParameter("sweep-steps", "must lie in 1 .. " + std::to_string(dem::Engine::kMostSweepSteps));
    if (strip_grains < 0) throw InvalidParameter("strip-grains", "must be at least 1");
    if (friction != 0.0) core::require_positive_finite(friction, "friction");
    model::Scene scene;
    model::Bed bed;
    const auto started = std::chrono::steady_clock::now();
    if (!scene_file.empty()) {
      // A given scene's own bed: what `bench/lammps_vs_ours.sh` times both engines on.
      scene = model::read_scene(scene_file);
      no_baseline_in_3d(scene.dimension);
      const fs::path bed_path = bed_file.empty() ? model::default_bed_file(scene_file) : fs::path(bed_file);
      bed = dem::open_or_prepare_bed(scene, {bed_path, false, true}, dem::thread_count(threads, scene));
    } else {
      scene = dem::bench_scene(grains, dimension);
      if (bed_file.empty()) {
        model::preflight(scene, model::derive(scene));
        bed = dem::prepare_bed(scene, dem::thread_count(threads, scene));
      } else {
        bed = dem::open_or_prepare_bed(scene, {bed_file, false, true}, dem::thread_count(threads, scene));
      }
    }
    const double bed_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const int t = dem::thread_count(threads, scene);
    // The scalar path is 5x slower: on a big bed one round of it is enough for the bitwise check.
    const bool big = static_cast<long>(bed.grains.size()) > 100'000;
    const dem::BenchResult r = dem::bench_engine(scene, bed, {steps, rounds, t, skin, big ? 1 : 0, sweep_steps, strip_grains, friction});
    std::optional<dem::RateComparison> against;
    if (baseline || (big && scene.dimension == 2)) {
      const model::Scene paper = dem::bench_scene(dem::kPaperBedGrains);
      const model::Bed paper_bed = baseline_bed_file.empty() ? dem::prepare_bed(paper, t)
                                                           : dem::open_or_prepare_bed(paper, {baseline_bed_file, false, true}, t);
      against = dem::compare_rates(scene, bed, paper, paper_bed, {steps, rounds, t, skin, 0, sweep_steps, strip_grains});
    }
    const double total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (as_json) {
      nlohmann::json j = dem::to_json(r);
      j["bed_seconds"] = bed_seconds;
      j["total_seconds"] = total_seconds;
      j["against_paper_bed"] = against ? dem::to_json(*against) : nlohmann::json(nullptr);
      out << j.dump(2) << "\n";
      return r.paths_agree_bitwise ? 0 : 1;
    }
    print(out, r, against, bed_seconds);
    return r.paths_agree_bitwise ? 0 : 1;
  }
  static void print(std::ostream& out, const dem::BenchResult& r, const std::optional<dem::RateComparison>& against, double bed_seconds) {
    const double rate = r.grain_steps_per_second;
    out << r.grains << " grains, " << r.steps << " steps of " << number(r.time_step) << " s on " << r.threads << " threads (median of "
        << r.rounds << " rounds): " << number(rate) << " grain-steps/s (" << number(1e9 / rate) << " ns each), " << r.rebuilds
        << " rebuilds taking " << number(100 * r.rebuild_fraction) << "% of the time\nscalar path in the same run: "
        << number(r.scalar_grain_steps_per_second) << " grain-steps/s; vectorised (" << dem::simd_width()
        << " lanes) / scalar = " << number(rate / r.scalar_grain_steps_per_second)
        << (r.paths_agree_bitwise ? "; both paths agree bit for bit\n" : "; THE PATHS DISAGREE\n");
    out << "engine memory: " << number(r.memory_bytes_per_grain) << " bytes per grain; sweeps of " << r.sweep_steps << " steps over strips of ~"
        << r.strip_grains << " grains; the bed took " << number(bed_seconds) << " s\n";
    if (against)
      out << "per grain against the paper's bed (" << against->baseline_grains << " grains) in alternating rounds: "
          << number(against->grain_steps_per_second) << " / " << number(against->baseline_grain_steps_per_second) << " = "
          << core::significant(against->ratio, 3) << "\n";
    if (r.frictional_grain_steps_per_second > 0.0)
      out << "with friction in the same rounds: " << number(r.frictional_grain_steps_per_second) << " grain-steps/s; frictionless / frictional = "
          << core::significant(rate / r.frictional_grain_steps_per_second, 3) << "\n";
  }
};

// ---- dem structure ---------------------------------------------------------------------

// A settled bed's structure (dem::bed_structure): to compare two beds of one scene.
struct StructureCommand {
  std::string scene_file, bed_file;
  double slab = 3.0, strip = 1.0;
  bool as_json = false;
  void add(CLI::App* dem_cmd, Dispatch& dispatch) {
    CLI::App* sub = dem_cmd->add_subcommand("structure", "a settled bed's packing by height and across, its free surface and contacts");
    sub->add_option("scene", scene_file, "scene file (TOML)")->required();
    sub->add_option("--bed", bed_file, "the bed (default: SCENE with .bed)");
    sub->add_option("--slab", slab, "height of the horizontal slabs, in grain diameters")->capture_default_str();
    sub->add_option("--strip", strip, "width of the vertical strips, in grain diameters")->capture_default_str();
    sub->add_flag("--json", as_json, "print one JSON object");
    sub->callback([this, &dispatch] { dispatch.action = [this](std::ostream& out) { return run(out); }; });
  }
  int run(std::ostream& out) const {
    const model::Scene scene = model::read_scene(scene_file);
    core::require_positive_finite(slab, "slab");
    core::require_positive_finite(strip, "strip");
    const fs::path bed_path = bed_file.empty() ? model::default_bed_file(scene_file) : fs::path(bed_file);
    const model::Bed bed = dem::open_or_prepare_bed(scene, {bed_path, true}, 1);
    const double d = scene.grains.diameter;
    const dem::BedStructure b = dem::bed_structure(scene, bed, slab * d, strip * d);
    const double mean = b.bulk_fraction, sd = b.strip_fraction_sd;
    nlohmann::json j = {{"grains", bed.grains.size()},
                        {"surface_height_d", b.surface_height / d},
                        {"surface_roughness_d", b.surface_roughness / d},
                        {"surface_fraction", b.surface_fraction},
                        {"contacts_per_grain", b.contacts_per_grain},
                        {"bulk_fraction", mean},
                        {"bulk_fraction_error", b.bulk_fraction_error},
                        {"strip_fraction_sd", sd},
                        {"slab_d", slab},
                        {"strip_d", strip},
                        {"fraction_by_height", b.fraction_by_height},
                        {"fraction_by_height_error", b.fraction_by_height_error}};
    nlohmann::json across = nlohmann::json::array();
    for (double f : b.fraction_by_x) across.push_back(std::isnan(f) ? nlohmann::json(nullptr) : nlohmann::json(f));
    j["fraction_by_x"] = across;
    if (as_json) {
      out << j.dump(2) << "\n";
      return 0;
    }
    out << bed.grains.size() << " grains; free surface " << core::significant(b.surface_height / d, 4) << " d (roughness "
        << core::significant(b.surface_roughness / d, 2) << " d); packing in the bulk " << core::with_error(mean, b.bulk_fraction_error)
        << " (strips of " << core::shortest(strip) << " d, sd " << core::significant(sd, 2) << "); " << core::significant(b.contacts_per_grain, 3)
        << " contacts per grain\npacking by height (slabs of " << core::shortest(slab) << " d from the floor):";
    for (std::size_t k = 0; k < b.fraction_by_height.size(); ++k)
      out << " " << core::with_error(b.fraction_by_height[k], b.fraction_by_height_error[k]);
    out << "\n";
    return 0;
  }
};

// ---- dem stability ---------------------------------------------------------------------

// The largest stable step: the scene's run, from its settled bed, for `duration` seconds at
// dt = t_c / f for decreasing f, until a guard trips.
struct StabilityCommand {
  std::string scene_file, bed_file;
  double duration = 0.02;
  double speed = 0.0;
  CLI::Option* speed_option = nullptr;
  int threads = 0;
  bool as_json = false;
  void add(CLI::App* dem_cmd, Dispatch& dispatch) {
    CLI::App* sub = dem_cmd->add_subcommand("stability", "the largest stable time step of a scene, with the intruder moving");
    sub->add_option("scene", scene_file, "scene file (TOML)")->required();
    sub->add_option("--bed", bed_file, "settled bed (default: SCENE with .bed; prepared if missing)");
    sub->add_option("--duration", duration, "simulated seconds per trial")->capture_default_str();
    speed_option = sub->add_option("--speed", speed, "intruder speed [m/s] (default: the program's largest)");
    sub->add_option("--threads", threads, "threads (default: every core)");
    sub->add_flag("--json", as_json, "print one JSON object");
    sub->callback([this, &dispatch] { dispatch.action = [this](std::ostream& out) { return run(out); }; });
  }
  int run(std::ostream& out) const {
    const model::Scene scene = model::read_scene(scene_file);
    core::require_positive_finite(duration, "duration");
    const double u = speed_option->count() ? speed : model::top_speed(scene.motion);
    core::require_positive_finite(u, "speed");
    const fs::path bed_path = bed_file.empty() ? model::default_bed_file(scene_file) : fs::path(bed_file);
    const int t = dem::thread_count(threads, scene);
    const model::Bed bed = dem::open_or_prepare_bed(scene, {bed_path, !bed_file.empty()}, t);
    const dem::StabilityResult r = dem::stability_search(scene, bed, u, duration, t);
    if (as_json) {
      out << dem::to_json(r).dump(2) << "\n";
      return 0;
    }
    for (const dem::StabilityTrial& trial : r.trials)
      out << "dt = t_c / " << trial.step_factor << " = " << number(trial.time_step)
          << " s: " << (trial.stable ? "stable" : "unstable: " + trial.reason) << "\n";
    out << "largest stable step: " << number(r.largest_stable_time_step) << " s (t_c = " << number(r.contact_time)
        << " s, U = " << number(u) << " m/s, " << number(duration) << " s simulated)\n";
    return 0;
  }
};

}  // namespace

// ---- dem keys --------------------------------------------------------------------------

struct KeysCommand {
  void add(CLI::App* dem_cmd, Dispatch& dispatch) {
    CLI::App* sub = dem_cmd->add_subcommand("keys", "every scene key with its default and meaning, as scenes/README.md's Markdown table");
    sub->callback([&dispatch] {
      dispatch.action = [](std::ostream& out) {
        out << model::scene_keys_markdown();
        return 0;
      };
    });
  }
};

void add_dem_commands(CLI::App& app, Dispatch& dispatch) {
  CLI::App* dem_cmd = app.add_subcommand("dem", "the DEM engine, 2D and 3D: calibrate, collide, prepare, run, bench, structure, stability, export-lammps, keys");
  dem_cmd->require_subcommand(1);
  static CalibrateCommand calibrate;
  static CollideCommand collide;
  static PrepareCommand prepare;
  static RunCommand run;
  static BenchCommand bench;
  static StructureCommand structure;
  static StabilityCommand stability;
  static ExportLammpsCommand export_lammps;
  static KeysCommand keys;
  calibrate.add(dem_cmd, dispatch);
  collide.add(dem_cmd, dispatch);
  prepare.add(dem_cmd, dispatch);
  run.add(dem_cmd, dispatch);
  bench.add(dem_cmd, dispatch);
  structure.add(dem_cmd, dispatch);
  stability.add(dem_cmd, dispatch);
  export_lammps.add(dem_cmd, dispatch);
  keys.add(dem_cmd, dispatch);
}

}  // namespace addedmass::app
