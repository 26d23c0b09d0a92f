#include "addedmass/dem/run.hpp"
#include "addedmass/dem/summary.hpp"

#include <omp.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <nlohmann/json.hpp>
#include <iterator>
#include <sstream>

#include "addedmass/common/files.hpp"
#include "addedmass/core/binary.hpp"
#include "addedmass/dem/field.hpp"
#include "addedmass/dem/vtk.hpp"
#include "addedmass/core/error.hpp"

#ifndef ADDEDMASS_VERSION
#define ADDEDMASS_VERSION "unknown"
#endif

namespace addedmass::dem {
namespace {
namespace fs = std::filesystem;
constexpr char kCheckpointMagic[8] = {'A', 'M', 'C', 'K', 'P', 'T', '0', '\n'};
// 2: the field sampler's sums; 3: the engine revision that wrote it (2 means revision 1).
constexpr std::uint32_t kCheckpointVersion = 3;

std::atomic<int> pending_signal{0};
extern "C" void on_signal(int signal) { pending_signal.store(signal); }

struct SignalGuard {
  void (*previous_int)(int);
  void (*previous_term)(int);
  SignalGuard() {
    pending_signal.store(0);
    previous_int = std::signal(SIGINT, on_signal);
    previous_term = std::signal(SIGTERM, on_signal);
  }
  ~SignalGuard() {
    std::signal(SIGINT, previous_int);
    std::signal(SIGTERM, previous_term);
  }
};

std::uint64_t scene_hash(const Scene& scene) {
  const std::string text = format_scene(scene, SceneText::key);
  return core::fnv1a(reinterpret_cast<const unsigned char*>(text.data()), text.size());
}

// The accumulating block.
struct Accumulator {
  double time = 0, x = 0, speed = 0, fx = 0, fy = 0, contacts = 0;
  long steps = 0;
  void add(double t, double px, double u, double f_x, double f_y, int c) {
    time += t;
    x += px;
    speed += u;
    fx += f_x;
    fy += f_y;
    contacts += c;
    ++steps;
  }
  ForceBlock mean() const {
    const double n = static_cast<double>(steps);
    return {time / n, x / n, speed / n, fx / n, fy / n, contacts / n, steps};
  }
};

struct Checkpoint {
  std::uint64_t scene = 0;
  std::int32_t engine_revision = kEngineRevision;
  long steps = 0;
  double intruder_x = 0, intruder_y = 0;
  GrainState grains;
  std::vector<ForceBlock> blocks;
  Accumulator block;
  double wall_seconds = 0;
  std::vector<RingSums> field;
  long field_samples = 0;
};

void save_checkpoint(const fs::path& file, const Checkpoint& c) {
  core::BinaryWriter w(kCheckpointMagic, kCheckpointVersion);
  w.put(c.scene);
  w.put(c.engine_revision);
  w.put(static_cast<std::int64_t>(c.steps));
  w.put(c.intruder_x);
  w.put(c.intruder_y);
  put_grains(w, c.grains);
  w.put(static_cast<std::uint64_t>(c.blocks.size()));
  for (const auto& b : c.blocks) {
    for (double v : {b.time, b.x, b.speed, b.fx, b.fy, b.contacts}) w.put(v);
    w.put(static_cast<std::int64_t>(b.steps));
  }
  for (double v : {c.block.time, c.block.x, c.block.speed, c.block.fx, c.block.fy, c.block.contacts}) w.put(v);
  w.put(static_cast<std::int64_t>(c.block.steps));
  w.put(c.wall_seconds);
  w.put(static_cast<std::uint64_t>(c.field.size()));
  for (const auto& r : c.field)
    for (double v : {r.count, r.radial_cos, r.cos_squared, r.azimuthal_sin, r.sin_squared}) w.put(v);
  w.put(static_cast<std::int64_t>(c.field_samples));
  common::write_file_atomically(file, w.finish());
}

Checkpoint load_checkpoint(const fs::path& file) {
  core::BinaryReader r(file, kCheckpointMagic, 2, kCheckpointVersion);
  Checkpoint c;
  c.scene = r.get<std::uint64_t>();
  c.engine_revision = r.version() >= 3 ? r.get<std::int32_t>() : 1;
  c.steps = r.get<std::int64_t>();
  c.intruder_x = r.get<double>();
  c.intruder_y = r.get<double>();
  c.grains = get_grains(r, file.string());
  const auto blocks = r.get<std::uint64_t>();
  if (blocks > 1'000'000'000) throw core::InvalidParameter(file.string(), "corrupted block count");
  for (std::uint64_t i = 0; i < blocks; ++i) {
    ForceBlock b;
    b.time = r.get<double>();
    b.x = r.get<double>();
    b.speed = r.get<double>();
    b.fx = r.get<double>();
    b.fy = r.get<double>();
    b.contacts = r.get<double>();
    b.steps = r.get<std::int64_t>();
    c.blocks.push_back(b);
  }
  c.block.time = r.get<double>();
  c.block.x = r.get<double>();
  c.block.speed = r.get<double>();
  c.block.fx = r.get<double>();
  c.block.fy = r.get<double>();
  c.block.contacts = r.get<double>();
  c.block.steps = r.get<std::int64_t>();
  c.wall_seconds = r.get<double>();
  const auto rings = r.get<std::uint64_t>();
  if (rings > 100'000'000) throw core::InvalidParameter(file.string(), "corrupted field size");
  for (std::uint64_t i = 0; i < rings; ++i) {
    RingSums f;
    f.count = r.get<double>();
    f.radial_cos = r.get<double>();
    f.cos_squared = r.get<double>();
    f.azimuthal_sin = r.get<double>();
    f.sin_squared = r.get<double>();
    c.field.push_back(f);
  }
  c.field_samples = r.get<std::int64_t>();
  r.expect_end();
  return c;
}

std::string blocks_csv(const std::vector<ForceBlock>& blocks, const std::string& header) {
  std::ostringstream o;
  o << header << std::setprecision(17) << "time_s,x_m,speed_m_s,fx_N,fy_N,contacts,steps\n";
  for (const auto& b : blocks)
    o << b.time << "," << b.x << "," << b.speed << "," << b.fx << "," << b.fy << "," << b.contacts << "," << b.steps << "\n";
  return o.str();
}

}  // namespace

const char* project_version() { return ADDEDMASS_VERSION; }

long read_checkpoint_steps(const fs::path& file) { return load_checkpoint(file).steps; }
int read_checkpoint_revision(const fs::path& file) { return load_checkpoint(file).engine_revision; }

double program_speed(const MotionSpec& m, double t) { return m.program == Program::constant ? m.speed : m.ramp().speed(t); }

int program_phase(const MotionSpec& m, double t) { return m.program == Program::constant ? 0 : m.ramp().phase(t); }

void require_resumable(const fs::path& out_dir, bool resume) {
  if (!resume) return;
  std::error_code ec;
  if (fs::exists(out_dir / "checkpoint.bin", ec)) return;
  if (fs::exists(out_dir / "summary.json", ec))
    throw core::InvalidParameter("resume", out_dir.string() + " holds a run that has finished (summary.json): nothing to resume");
  throw core::InvalidParameter("resume", "no checkpoint in " + out_dir.string());
}

RunResult run_scene(const Scene& scene, const Bed& bed, const RunOptions& options) {
  scene.validate();
  require_two_dimensional(scene);
  if (bed.fingerprint != bed_fingerprint(scene))
    throw core::InvalidParameter("bed", "was prepared for other grains, container or intruder than this scene's");
  const Derived derived = derive(scene);
  preflight(scene, derived);
  common::require_writable_directory(options.out_dir);
  const fs::path checkpoint_file = options.out_dir / "checkpoint.bin";
  const int threads = options.threads > 0 ? options.threads
                      : scene.threads > 0 ? scene.threads
                                          : omp_get_num_procs();

  const EngineConfig config = engine_config(scene, derived, derived.time_step, threads);

  Checkpoint state;
  state.scene = scene_hash(scene);
  state.grains = bed.grains;
  state.intruder_x = bed.intruder.x;
  state.intruder_y = bed.intruder.y;
  if (options.resume) {
    require_resumable(options.out_dir, true);
    state = load_checkpoint(checkpoint_file);
    if (state.scene != scene_hash(scene))
      throw core::InvalidParameter("resume", "the checkpoint in " + options.out_dir.string() + " belongs to another scene");
    if (state.engine_revision != kEngineRevision)
      throw core::InvalidParameter("resume", "the checkpoint in " + options.out_dir.string() + " was written by engine revision " +
                                                   std::to_string(state.engine_revision) + ", this build's is " +
                                                   std::to_string(kEngineRevision) +
                                                   ": their arithmetic differs in the last bits, and a run continued by the other "
                                                   "would be neither's. Run it again without --resume.");
  }
  KinematicDisk intruder = bed.intruder;
  intruder.x = state.intruder_x;
  intruder.y = state.intruder_y;
  Engine engine(config, state.grains, {intruder});
  engine.set_step_count(state.steps);

  const double dt = derived.time_step;
  const double end_x = scene.motion.end * scene.container.length;
  const long block_steps = scene.record.block_steps;
  std::vector<ForceBlock> blocks = state.blocks;
  Accumulator block = state.block;

  // The velocity field, sampled in the steady phase before any ramp.
  std::optional<FieldSampler> sampler;
  double field_begin = 0.0, field_end = 0.0;
  if (scene.field.enabled()) {
    sampler.emplace(scene.field, scene.intruder.diameter);
    const double D = scene.intruder.diameter;
    const double phase_end = scene.motion.program == Program::constant ? end_x : bed.intruder.x + scene.motion.initial_speed * scene.motion.ramp_start;
    field_begin = bed.intruder.x + scene.field.start * D;
    field_end = phase_end - scene.field.stop * D;
    if (!(field_end > field_begin))
      throw core::InvalidParameter("field.start", "the sampling window is empty: the steady phase is shorter than field.start + field.stop diameters");
    if (options.resume) {
      if (state.field.size() != sampler->sums().size()) throw core::InvalidParameter("resume", "the checkpoint's field does not match the scene");
      sampler->sums() = state.field;
      sampler->samples() = state.field_samples;
    }
  }

  const fs::path steps_file = options.out_dir / "forces.bin";
  std::ofstream every;
  if (scene.record.every_step) {
    // Per-step records: (t, x, U, F_x, F_y, contacts) as doubles, after a 16-byte header.
    // On resume the file is cut back to the checkpoint's step.
    const std::uintmax_t keep = 16 + static_cast<std::uintmax_t>(state.steps) * 48;
    if (options.resume && fs::exists(steps_file) && fs::file_size(steps_file) >= keep) {
      fs::resize_file(steps_file, keep);
      every.open(steps_file, std::ios::binary | std::ios::app);
    } else {
      every.open(steps_file, std::ios::binary | std::ios::trunc);
      every.write("AMSTEP0\n", 8);
      const std::uint32_t version = 1, fields = 6;
      every.write(reinterpret_cast<const char*>(&version), 4);
      every.write(reinterpret_cast<const char*>(&fields), 4);
    }
    if (!every) throw common::OutputError(steps_file.string() + ": cannot write");
  }

  SignalGuard signals;
  using clock = std::chrono::steady_clock;
  const auto started = clock::now();
  auto last_checkpoint = started, last_progress = started;
  const double wall_before = state.wall_seconds;
  const long steps_before = engine.step_count();
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const double total_time_estimate = [&] {
    // Time for the intruder to travel from x0 to end_x under the program.
    double t = 0.0, x = bed.intruder.x;
    const double h = 1e-4;
    while (x < end_x && t < 1e4) {
      x += h * program_speed(scene.motion, t + h / 2);
      t += h;
    }
    return t;
  }();

  const auto checkpoint = [&](double wall) {
    Checkpoint c;
    c.scene = state.scene;
    c.steps = engine.step_count();
    c.intruder_x = engine.disk(kIntruder).x;
    c.intruder_y = engine.disk(kIntruder).y;
    c.grains = engine.state();
    c.blocks = blocks;
    c.block = block;
    c.wall_seconds = wall;
    if (sampler) {
      c.field = sampler->sums();
      c.field_samples = sampler->samples();
    }
    if (every) every.flush();
    save_checkpoint(checkpoint_file, c);
  };

  // Snapshots every output.snapshot_interval of simulated time (a resumed run continues
  // the numbering from the step it resumes at).
  std::optional<SnapshotWriter> snapshots;
  long snapshot_every = 0;
  if (scene.output.snapshot_interval > 0.0) {
    snapshots.emplace(options.out_dir / "snapshots");
    snapshot_every = std::max(1L, std::lround(scene.output.snapshot_interval / dt));
    if (!options.resume) snapshots->write(engine.time(), engine.state(), engine.disk(kIntruder));
  }

  RunResult result;
  bool stopped = false;
  while (engine.disk(kIntruder).x < end_x) {
    const double t = engine.time();
    const double u = program_speed(scene.motion, t + 0.5 * dt);
    const double x_now = engine.disk(kIntruder).x;
    const int phase = program_phase(scene.motion, t + 0.5 * dt);
    // A block never spans two phases of the program (before, during, after the ramp), so
    // the mean force over the ramp is an exact step-weighted mean of whole blocks.
    if (block.steps > 0 && engine.step_count() > 0 && phase != program_phase(scene.motion, t - 0.5 * dt)) {
      blocks.push_back(block.mean());
      block = Accumulator{};
    }
    if (sampler && engine.step_count() % scene.field.sample_every == 0 && phase == 0 &&
        x_now >= field_begin && x_now < field_end) {
      const auto batch = static_cast<long>(static_cast<double>(scene.field.batches) * (x_now - field_begin) / (field_end - field_begin));
      sampler->add(engine.state(), x_now, engine.disk(kIntruder).y, u, std::min(batch, scene.field.batches - 1));
    }
    engine.set_disk_velocity(kIntruder, u, 0.0);
    engine.step();
    const BodyForce& f = engine.disk_force(kIntruder);
    // The force of step n acts at t_n with the intruder at x_n.
    block.add(t, x_now, u, f.fx, f.fy, f.contacts);
    if (every) {
      const double record[6] = {t, x_now, u, f.fx, f.fy, static_cast<double>(f.contacts)};
      every.write(reinterpret_cast<const char*>(record), sizeof(record));
    }
    if (block.steps == block_steps) {
      blocks.push_back(block.mean());
      block = Accumulator{};
    }
    if (snapshots && engine.step_count() % snapshot_every == 0) snapshots->write(engine.time(), engine.state(), engine.disk(kIntruder));
    if (engine.step_count() % 1000 == 0) {
      const auto now = clock::now();
      const double wall = wall_before + std::chrono::duration<double>(now - started).count();
      if (pending_signal.load() != 0 || (options.stop_after && engine.step_count() >= *options.stop_after)) {
        checkpoint(wall);
        stopped = true;
        break;
      }
      if (std::chrono::duration<double>(now - last_checkpoint).count() > scene.output.checkpoint_seconds) {
        checkpoint(wall);
        last_checkpoint = now;
      }
      const double since = std::chrono::duration<double>(now - last_progress).count();
      if (!options.quiet && (tty ? since > 0.5 : since > 30.0)) {
        last_progress = now;
        const double fraction = std::min(1.0, engine.time() / total_time_estimate);
        const double elapsed = std::chrono::duration<double>(now - started).count();
        const double rate = static_cast<double>(engine.step_count() - steps_before) * static_cast<double>(engine.size()) / elapsed;
        const double fraction_done_here = fraction - static_cast<double>(steps_before) * dt / total_time_estimate;
        const double eta = fraction_done_here > 0 ? elapsed * (1.0 - fraction) / fraction_done_here : 0.0;
        std::ostringstream line;
        line << std::fixed << std::setprecision(4) << "t = " << engine.time() << " s  " << std::setprecision(1)
             << 100.0 * fraction << "%  ETA " << std::setprecision(0) << eta << " s  " << std::scientific
             << std::setprecision(2) << rate << " grain-steps/s";
        std::cerr << (tty ? "\r" : "") << line.str() << (tty ? "   " : "\n") << std::flush;
      }
    }
  }
  if (tty && !options.quiet) std::cerr << "\n";
  const double wall = std::chrono::duration<double>(clock::now() - started).count();
  result.steps = engine.step_count();
  result.wall_seconds = wall_before + wall;
  result.completed = !stopped;
  result.grain_steps_per_second =
      static_cast<double>(engine.step_count() - steps_before) * static_cast<double>(engine.size()) / wall;
  result.rebuild_fraction = engine.rebuild_seconds() / wall;
  if (stopped) {
    result.blocks = blocks;
    if (pending_signal.load() != 0)
      std::cerr << "addedmass: stopped by signal " << pending_signal.load() << "; resume with --resume\n";
    return result;
  }
  if (block.steps > 0) blocks.push_back(block.mean());
  result.blocks = blocks;
  if (every) {
    every.close();
    if (!every) throw common::OutputError(steps_file.string() + ": write failed");
  }

  const double depth = bed.measures.intruder_depth;
  const auto froude = [&](double u) { return u / std::sqrt(scene.gravity * depth); };
  RunSummary j;
  j.version = project_version();
  j.engine_revision = kEngineRevision;
  j.simd_width = static_cast<long>(simd_width());
  j.fused_multiply_add = fused_multiply_add();
  j.scene_name = scene.name;
  j.seed = scene.bed.seed;
  j.grains = derived.grains;
  j.grain_diameter = scene.grains.diameter;
  j.grain_mass = derived.grain_mass;
  j.grain_density = derived.grain_density;
  j.density_nominal = derived.nominal_density;
  j.density_measured = bed.measures.mass_density;
  j.extra["density_note"] = kDensityNote;
  j.surface_fraction = bed.measures.surface_fraction;
  j.bed_height = bed.measures.surface_height;
  j.intruder_y0 = bed.intruder.y;
  j.intruder_depth = depth;
  j.intruder_diameter = scene.intruder.diameter;
  j.stiffness = derived.stiffness;
  j.damping = derived.damping;
  j.beta = derived.beta;
  j.contact_time = derived.contact_time;
  j.time_step = dt;
  j.steps = result.steps;
  j.wall_seconds = result.wall_seconds;
  j.threads = threads;
  j.grain_steps_per_second = result.grain_steps_per_second;
  j.neighbour_rebuilds = engine.neighbour_rebuilds();
  if (scene.motion.program == Program::constant) {
    j.froude = froude(scene.motion.speed);
  } else {
    j.froude_initial = froude(scene.motion.initial_speed);
    j.froude_final = froude(scene.motion.final_speed);
    j.ramp_duration = scene.motion.ramp_duration();
  }
  j.force_scale_nominal = derived.nominal_density * scene.gravity * depth * scene.intruder.diameter * scene.grains.diameter;
  j.extra["force_scale_note"] = kForceScaleNote;
  const std::string header = "# addedmass " + std::string(project_version()) + " force on the intruder, block averages of " +
                             std::to_string(block_steps) + " steps\n# generated by: " + common::invocation() + "\n";
  // summary.json is renamed last: a directory holding it is a finished run (the sweep cache
  // reads it so), and a kill before it leaves the checkpoint to resume from.
  std::vector<std::pair<fs::path, std::string>> files;
  files.emplace_back(options.out_dir / "scene.toml", format_scene(scene));
  files.emplace_back(options.out_dir / "forces.csv", core::seal_text(blocks_csv(blocks, header)));
  if (sampler) {
    j.field_samples = static_cast<long>(sampler->samples());
    files.emplace_back(options.out_dir / "field.csv",
                       core::seal_text(sampler->csv("# addedmass " + std::string(project_version()) + " velocity field around the intruder, sums per ring and batch (dem/field.hpp)\n# generated by: " +
                                              common::invocation() + "\n")));
  }
  files.emplace_back(options.out_dir / "summary.json", sealed_summary_text(j));
  common::write_files_atomically(files);
  std::error_code ignore;
  fs::remove(checkpoint_file, ignore);
  return result;
}

std::vector<ForceBlock> read_force_blocks(const fs::path& file) {
  std::ifstream raw(file);
  if (!raw) throw core::InvalidParameter(file.string(), "cannot open the force record");
  std::istringstream in(core::unseal_text(std::string(std::istreambuf_iterator<char>(raw), {}), file.string()));
  std::vector<ForceBlock> blocks;
  std::string line;
  bool header = false;
  long number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      if (line != "time_s,x_m,speed_m_s,fx_N,fy_N,contacts,steps")
        throw core::InvalidParameter(file.string(), "line " + std::to_string(number) + ": not a force record header");
      header = true;
      continue;
    }
    ForceBlock b;
    char c[6];
    std::istringstream s(line);
    if (!(s >> b.time >> c[0] >> b.x >> c[1] >> b.speed >> c[2] >> b.fx >> c[3] >> b.fy >> c[4] >> b.contacts >> c[5] >> b.steps))
      throw core::InvalidParameter(file.string(), "line " + std::to_string(number) + ": malformed");
    blocks.push_back(b);
  }
  if (!header) throw core::InvalidParameter(file.string(), "no force record header");
  return blocks;
}

}  // namespace addedmass::dem
