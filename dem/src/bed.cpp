#include "addedmass/dem/bed.hpp"

#include <omp.h>

#include <algorithm>
#include <numeric>
#include <cmath>
#include <limits>
#include <numbers>

#include "addedmass/core/files.hpp"
#include "addedmass/core/random.hpp"
#include "addedmass/core/binary.hpp"
#include "addedmass/core/error.hpp"
#include "detail/bed_parts.hpp"

namespace addedmass::dem {
namespace {

double initial_intruder_height(const model::Scene& scene, const model::Derived& derived) {
  if (scene.intruder.y0) return *scene.intruder.y0;
  if (scene.dimension == 3) {
    const double d = scene.grains.diameter, p = scene.grains.polydispersity, W = *scene.container.width, D = scene.intruder.diameter;
    const double volume = static_cast<double>(derived.grains) * std::numbers::pi * d * d * d * (1.0 + p * p) / 6.0;
    const double body = scene.intruder.shape == "cylinder" ? std::numbers::pi * D * D * W / 4.0 : std::numbers::pi * D * D * D / 6.0;
    return (volume / scene.bed.packing + body) / (scene.container.length * W) - *scene.intruder.depth;
  }
  // The free surface expected from N and the packing, then the depth below it. N times
  // mean_grain_area, multiplied in the order every bed so far was made with: the other
  // order rounds differently and would move every bed's bits.
  const double d = scene.grains.diameter, p = scene.grains.polydispersity;
  const double area = static_cast<double>(derived.grains) * std::numbers::pi * d * d * (1.0 + p * p / 3.0) / 4.0;
  const double intruder_area = std::numbers::pi * scene.intruder.diameter * scene.intruder.diameter / 4.0;
  const double height = (area / scene.bed.packing + intruder_area) / scene.container.length;
  return height - *scene.intruder.depth;
}
}  // namespace

EngineConfig engine_config(const model::Scene& scene, const model::Derived& derived, double time_step, int threads) {
  EngineConfig config;
  config.time_step = time_step;
  config.grain_mass = derived.grain_mass;
  config.contact = model::NormalContact{model::HertzElastic{derived.stiffness}, model::ViscousDamping{derived.damping}, scene.grains.rule};
  config.gravity = scene.gravity;
  config.walls = container_walls(scene.container.length);
  if (scene.dimension == 3) {
    // Across the motion: periodic, or walls at z = 0 and z = W.
    if (scene.container.sides == "periodic")
      config.period_z = *scene.container.width;
    else
      config.walls.insert(config.walls.end(), {{PlaneWall::Axis::z, 0.0, true}, {PlaneWall::Axis::z, *scene.container.width, false}});
  }
  config.skin = model::kSkinDiameters * scene.grains.diameter;
  config.max_overlap = scene.guards.max_overlap * scene.grains.diameter;
  config.threads = threads;
  config.sweep_steps = kSceneSweepSteps;
  config.friction = model::scene_friction(scene, derived);
  return config;
}




namespace {
// N m, or the sum of the grains' masses where they differ.
double total_mass(const model::Scene& scene, const model::GrainState& g) {
  const std::vector<double> masses = model::grain_masses(scene, g.radius);
  if (masses.empty()) return static_cast<double>(g.size()) * model::derive(scene).grain_mass;
  return std::accumulate(masses.begin(), masses.end(), 0.0);
}

// 3D: the free surface over columns 2 d x 2 d in x-z (those clear of the end walls), the
// volume fraction below it, N m / (H L W).
model::BedMeasures measure_bed3(const model::Scene& scene, const model::GrainState& g, const model::KinematicDisk& intruder) {
  model::BedMeasures m;
  const double d = scene.grains.diameter, length = scene.container.length, width = *scene.container.width, column = 2.0 * d;
  const auto along = static_cast<std::size_t>(length / column), across = std::max<std::size_t>(1, static_cast<std::size_t>(width / column));
  std::vector<double> top(along * across, 0.0);
  double volume = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const auto cx = std::min(along - 1, static_cast<std::size_t>(std::max(0.0, g.x[i]) / column));
    const auto cz = std::min(across - 1, static_cast<std::size_t>(std::max(0.0, g.z[i]) / column));
    top[cx * across + cz] = std::max(top[cx * across + cz], g.y[i] + g.radius[i]);
    volume += 4.0 / 3.0 * std::numbers::pi * g.radius[i] * g.radius[i] * g.radius[i];
  }
  double sum = 0.0;
  int used = 0;
  for (std::size_t cx = 2; cx + 2 < along; ++cx)
    for (std::size_t cz = 0; cz < across; ++cz) {
      sum += top[cx * across + cz];
      ++used;
    }
  m.surface_height = used ? sum / used : 0.0;
  // As in 2D, over the whole box below the surface, the intruder's place included.
  const double held = m.surface_height * length * width;
  m.surface_fraction = volume / held;
  m.mass_density = total_mass(scene, g) / held;
  m.intruder_depth = m.surface_height - intruder.y;
  return m;
}
}  // namespace

model::BedMeasures measure_bed(const model::Scene& scene, const model::GrainState& g, const model::KinematicDisk& intruder) {
  if (scene.dimension == 3) return measure_bed3(scene, g, intruder);
  model::BedMeasures m;
  const double d = scene.grains.diameter, length = scene.container.length;
  // The free surface: the top of the highest grain in columns 2 d wide, averaged over the
  // columns clear of the walls.
  const double width = 2.0 * d;
  const auto columns = static_cast<std::size_t>(length / width);
  std::vector<double> top(columns, 0.0);
  double area = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const auto c = std::min(columns - 1, static_cast<std::size_t>(std::max(0.0, g.x[i]) / width));
    top[c] = std::max(top[c], g.y[i] + g.radius[i]);
    area += std::numbers::pi * g.radius[i] * g.radius[i];
  }
  double sum = 0.0;
  int used = 0;
  for (std::size_t c = 2; c + 2 < columns; ++c) {
    sum += top[c];
    ++used;
  }
  m.surface_height = used ? sum / used : 0.0;
  const double held = m.surface_height * length;
  m.surface_fraction = area / held;
  m.mass_density = total_mass(scene, g) / (held * d);
  m.intruder_depth = m.surface_height - intruder.y;
  return m;
}

namespace {

// Appends a grain at rest.
void add_at_rest(model::GrainState& g, double x, double y, double radius) {
  g.x.push_back(x);
  g.y.push_back(y);
  g.vx.push_back(0.0);
  g.vy.push_back(0.0);
  g.radius.push_back(radius);
}

// A loose jittered triangular lattice of n grains in [0, length] (rows staggered by half a
// spacing, spacing 2% above the largest diameter, surface fraction ~0.6), clear of the
// intruder if there is one: the grains fall to the ~0.83 of the settled bed, and no two
// start in contact.
model::GrainState lattice(const model::Scene& scene, std::size_t n, double length, const model::KinematicDisk* intruder, core::SplitMix64& rng) {
  const double d = scene.grains.diameter, p = scene.grains.polydispersity;
  model::GrainState g;
  const double spacing = 1.02 * (1.0 + p) * d;
  const double row_height = spacing * std::sqrt(3.0) / 2.0;
  const auto per_row = static_cast<std::size_t>((length - 1.5 * spacing) / spacing) + 1;
  const double jitter = 0.005 * d;
  for (std::size_t row = 0; g.size() < n; ++row) {
    const double shift = (row % 2 == 0) ? 0.5 : 1.0;
    for (std::size_t c = 0; c < per_row && g.size() < n; ++c) {
      const double x = spacing * (shift + static_cast<double>(c)) + jitter * (2.0 * rng.uniform() - 1.0);
      const double y = spacing * 0.5 + row_height * static_cast<double>(row) + jitter * (2.0 * rng.uniform() - 1.0);
      if (intruder) {
        const double dx = x - intruder->x, dy = y - intruder->y;
        if (std::hypot(dx, dy) < intruder->radius + spacing) continue;
      }
      add_at_rest(g, x, y, 0.5 * d * (1.0 - p + 2.0 * p * rng.uniform()));
    }
  }
  return g;
}

// 3D: a loose jittered cubic lattice of n spheres, spacing 2% above the largest diameter
// (across z: the width divided evenly, so that a periodic width keeps the spacing across
// its sides too), clear of the intruder (a sphere, or a cylinder along z).
model::GrainState lattice3(const model::Scene& scene, std::size_t n, const model::KinematicDisk& intruder, core::SplitMix64& rng) {
  const double d = scene.grains.diameter, p = scene.grains.polydispersity, length = scene.container.length, width = *scene.container.width;
  const double spacing = 1.02 * (1.0 + p) * d;
  const auto per_row = static_cast<std::size_t>((length - 1.5 * spacing) / spacing) + 1;
  const bool periodic = scene.container.sides == "periodic";
  const auto per_column = std::max<std::size_t>(1, static_cast<std::size_t>(periodic ? width / spacing : (width - 1.5 * spacing) / spacing + 1));
  const double spacing_z = periodic ? width / static_cast<double>(per_column) : spacing;
  const double jitter = 0.005 * d;
  model::GrainState g;
  for (std::size_t layer = 0; g.size() < n; ++layer)
    for (std::size_t c = 0; c < per_row && g.size() < n; ++c)
      for (std::size_t k = 0; k < per_column && g.size() < n; ++k) {
        const double x = spacing * (0.5 + static_cast<double>(c)) + jitter * (2.0 * rng.uniform() - 1.0);
        const double y = spacing * (0.5 + static_cast<double>(layer)) + jitter * (2.0 * rng.uniform() - 1.0);
        const double z = spacing_z * (0.5 + static_cast<double>(k)) + jitter * (2.0 * rng.uniform() - 1.0);
        const double dx = x - intruder.x, dy = y - intruder.y, dz = intruder.along_z ? 0.0 : z - intruder.z;
        if (std::sqrt(dx * dx + dy * dy + dz * dz) < intruder.radius + spacing) continue;
        g.x.push_back(x);
        g.y.push_back(y);
        g.z.push_back(z);
        g.vx.push_back(0.0);
        g.vy.push_back(0.0);
        g.vz.push_back(0.0);
        g.radius.push_back(0.5 * d * (1.0 - p + 2.0 * p * rng.uniform()));
      }
  return g;
}

using detail::PreparationLog;
using detail::Settled;

constexpr double kTiledRelaxLeast = 0.01;
// A damped bed must also meet the rest criterion undamped, over this long: an out-of-balance
// packing that the damping holds slow accelerates once released, and shows it within it.
// Met on the mean kinetic energy of the check's 1 ms samples, not by every sample: a deep
// bed at rest creeps at about bed.settle_speed (a bed settled whole stops at the first
// sample below it), and one sample above it would put the damping back for good (the
// D = 30 d beds' last settling hovered at 7-10e-4 m/s for 0.5 s that way).
constexpr double kUndampedCheck = 0.02;

// Grains in the box [0, length] (floor and side walls) with the disks fixed, run at the
// settling step until their rms speed is below bed.settle_speed, and for at least
// `least` seconds. With bed.settle_damping, every grain's velocity also decays as
// exp(-t / tau) from `damp_from` on (applied between steps, twenty times per tau): contact
// damping acts on relative velocities and hardly touches the bed's long elastic modes,
// which in a deep bed outlive the settling by tenths of a second. Velocities are zeroed at
// the end: a bed is at rest. The log skips a settling its checkpoint holds finished, or
// continues it from where it stopped, and saves it between its 1 ms chunks.
template <int Dim>
Settled settle_in(const model::Scene& scene, const model::Derived& derived, const model::GrainState& g, std::vector<PlaneWall> walls,
                  const std::vector<model::KinematicDisk>& disks, double least, double damp_from, int threads, const Progress& progress,
                  PreparationLog& log, const detail::SettlingBounds& bounds) {
  EngineConfig config = engine_config(scene, derived, derived.contact_time / scene.bed.step_factor, threads);
  config.walls = std::move(walls);
  config.period_x = bounds.period_x;
  config.period_z = bounds.period_z;
  config.held = bounds.held;
  config.grain_masses = model::grain_masses(scene, g.radius);
  const auto& resumed = log.under_way();
  BasicEngine<Dim> engine(config, resumed ? resumed->grains : g, disks);
  if (resumed) engine.set_step_count(resumed->steps), engine.set_contact_history(resumed->history);
  const long chunk = std::max(1L, std::lround(1e-3 / config.time_step));
  const double tau = scene.bed.settle_damping.value_or(0.0);
  const long piece = tau > 0.0 ? std::clamp(std::lround(tau / 20.0 / config.time_step), 1L, chunk) : chunk;
  detail::RestCheck check = resumed ? resumed->check : detail::RestCheck{};
  double& released_at = check.released_at;
  double& check_sum = check.check_sum;
  long& check_samples = check.check_samples;
  Settled out;
  while (engine.time() < scene.bed.settle_time_max) {
    const bool damped = tau > 0.0 && released_at < 0.0 && engine.time() >= damp_from;
    // A periodic box wraps (and rounds) at its rebuilds: one at each chunk's start, where a
    // resumed settling's engine is made, keeps the two bitwise the same.
    if (bounds.period_x > 0.0 || bounds.period_z > 0.0) engine.rebuild_before_next_step();
    for (long done = 0; done < chunk; done += piece) {
      const long steps = std::min(piece, chunk - done);
      engine.run(steps);
      if (damped) engine.scale_velocities(std::exp(-static_cast<double>(steps) * config.time_step / tau));
    }
    // At rest when the rms speed is below settle_speed: a few rattlers at the surface would
    // keep the fastest grain above it long after the bed itself is still.
    const double rms = std::sqrt(2.0 * engine.kinetic_energy() / (derived.grain_mass * static_cast<double>(g.size())));
    if (progress) progress({log.settling(), g.size(), engine.time(), engine.time() / scene.bed.settle_time_max, rms, damped});
    const bool slow = engine.time() > least && rms < scene.bed.settle_speed;
    if (tau <= 0.0) {
      if (slow) {
        out.settled = true;
        break;
      }
    } else if (released_at < 0.0) {
      if (slow && engine.time() >= damp_from) {  // released: the check begins
        released_at = engine.time();
        check_sum = 0.0;
        check_samples = 0;
      }
    } else {
      check_sum += rms * rms;
      ++check_samples;
      if (engine.time() - released_at >= kUndampedCheck - 0.5 * config.time_step) {
        if (engine.time() > least && std::sqrt(check_sum / static_cast<double>(check_samples)) < scene.bed.settle_speed) {
          out.settled = true;
          break;
        }
        released_at = -1.0;  // moving once released: damp on
      }
    }
    log.piece_done(engine, check);
  }
  out.grains = engine.state();
  std::fill(out.grains.vx.begin(), out.grains.vx.end(), 0.0);
  std::fill(out.grains.vy.begin(), out.grains.vy.end(), 0.0);
  std::fill(out.grains.vz.begin(), out.grains.vz.end(), 0.0);
  // A periodic width wraps its grains at rebuilds only: the bed keeps them in [0, W), as a
  // run's engine would wrap them at once.
  if (const double width = config.period_z; width > 0.0)
    for (double& z : out.grains.z) {
      z = std::fmod(z, width);
      if (z < 0.0) z += width;
      if (!(z < width)) z = 0.0;
    }
  out.history = engine.contact_history();
  std::fill(out.history.spins.begin(), out.history.spins.end(), 0.0);
  out.time = engine.time();
  out.contacts = engine.grain_contacts();
  log.end(out);
  return out;
}

Settled settle_state(const model::Scene& scene, const model::Derived& derived, const model::GrainState& g, std::vector<PlaneWall> walls,
                     const std::vector<model::KinematicDisk>& disks, double least, double damp_from, int threads,
                     const Progress& progress, PreparationLog& log, const detail::SettlingBounds& bounds = {}) {
  if (auto done = log.begin(detail::settling_input_hash(g, walls, disks, least, damp_from, bounds))) return *done;
  if (scene.dimension == 3) return settle_in<3>(scene, derived, g, std::move(walls), disks, least, damp_from, threads, progress, log, bounds);
  return settle_in<2>(scene, derived, g, std::move(walls), disks, least, damp_from, threads, progress, log, bounds);
}

model::KinematicDisk intruder_at(const model::Scene& scene, double x, double y0) {
  model::KinematicDisk intruder;
  intruder.radius = scene.intruder.diameter / 2.0;
  intruder.x = x;
  intruder.y = y0;
  if (scene.dimension == 3) {
    intruder.z = *scene.container.width / 2.0;
    intruder.along_z = scene.intruder.shape == "cylinder";
  }
  if (intruder.y < intruder.radius)
    throw core::InvalidParameter("intruder.depth", "places the intruder below the floor: the bed is too shallow");
  return intruder;
}

// Settle at least as long as the top row needs to fall to the floor's level of the bed.
double fall_time(const model::Scene& scene, const model::GrainState& g) {
  const double top = g.y.empty() ? 0.0 : *std::max_element(g.y.begin(), g.y.end());
  return std::sqrt(2.0 * std::max(top, scene.grains.diameter) / scene.gravity);
}

model::Bed finished_bed(const model::Scene& scene, const Settled& s, const model::KinematicDisk& intruder) {
  model::Bed bed;
  bed.grains = s.grains;
  bed.history = s.history;
  bed.intruder = intruder;
  bed.measures = measure_bed(scene, bed.grains, intruder);
  bed.measures.settle_time = s.time;
  bed.measures.settled = s.settled;
  bed.measures.contacts = s.contacts;
  bed.fingerprint = model::bed_fingerprint(scene);
  return bed;
}

// One settling of the whole bed from the lattice, with the intruder fixed at height y0.
model::Bed settle(const model::Scene& scene, const model::Derived& derived, double y0, int threads, const Progress& progress, PreparationLog& log) {
  core::SplitMix64 rng(scene.bed.seed);
  const model::KinematicDisk intruder = intruder_at(scene, scene.intruder.x0, y0);
  const auto grains = static_cast<std::size_t>(derived.grains);
  if (scene.dimension == 3) {
    const model::GrainState g = lattice3(scene, grains, intruder, rng);
    const double fall = fall_time(scene, g);
    const EngineConfig box = engine_config(scene, derived, derived.time_step, threads);
    detail::SettlingBounds bounds;
    bounds.period_z = box.period_z;
    return finished_bed(scene, settle_state(scene, derived, g, box.walls, {intruder}, fall, fall, threads, progress, log, bounds), intruder);
  }
  const model::GrainState g = lattice(scene, grains, scene.container.length, &intruder, rng);
  const double fall = fall_time(scene, g);
  return finished_bed(scene, settle_state(scene, derived, g, container_walls(scene.container.length), {intruder}, fall, fall, threads, progress, log),
                      intruder);
}

// The surface of a settled patch: the top of the highest grain in columns 2 d wide, over
// the columns clear of its walls (as measure_bed).
double patch_surface(const model::Scene& scene, const model::GrainState& g, double width) {
  model::Scene patch = scene;
  patch.container.length = width;
  return measure_bed(patch, g, model::KinematicDisk{}).surface_height;
}

// The grains of `g` whose centres lie in [lo, hi) and that the intruder does not overlap:
// an intruder's block as it starts to settle.
model::GrainState block_about(const model::GrainState& g, double lo, double hi, const model::KinematicDisk& intruder) {
  model::GrainState out;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g.x[i] < lo || g.x[i] >= hi) continue;
    if (std::hypot(g.x[i] - intruder.x, g.y[i] - intruder.y) < intruder.radius + g.radius[i]) continue;
    add_at_rest(out, g.x[i], g.y[i], g.radius[i]);
  }
  return out;
}

// How far the settled block of [lo, hi) puts the intruder from the depth asked. The depth is
// the whole bed's: its surface the block's over the block's width, the patch's elsewhere
// (the block sits lower by the gaps the intruder left).
double block_depth_miss(const model::Scene& scene, const model::GrainState& block, double lo, double hi, double patch_surface_height,
                        const model::KinematicDisk& intruder) {
  const double length = scene.container.length, block_width = hi - lo;
  model::Scene block_scene = scene;
  block_scene.container.length = block_width;
  model::GrainState shifted = block;
  for (double& x : shifted.x) x -= lo;
  const double surface = (measure_bed(block_scene, shifted, model::KinematicDisk{}).surface_height * block_width +
                          patch_surface_height * (length - block_width)) / length;
  return (surface - intruder.y) - *scene.intruder.depth;
}

// A bed of tiles (bed.tile_width): the container cut into T tiles of about that width, one
// patch of grains settled in a box of one tile's width from its own lattice, laid side by
// side mirrored every other tile (A A' A A' ...), so that at every seam a grain that leaned
// on the patch's wall meets its own mirror image at the same height, head on: the seam
// carries the wall's load (the patch's walls push as the image does) and nothing slides.
// The tiles about the intruder are then settled in a box of their own with it in place, and
// the whole bed relaxed to the same rest criterion (docs/engine.md, "Beds of a million
// grains"). The patch holds the grains that bring its surface to the whole bed's.
model::Bed prepare_tiled(const model::Scene& scene, const model::Derived& derived, int threads, const Progress& progress, PreparationLog& log) {
  const double length = scene.container.length, radius = scene.intruder.diameter / 2.0;
  const TileLayout layout = tile_layout(scene);
  const long tiles = layout.tiles;
  const double width = layout.width;
  const double area = model::mean_grain_area(scene.grains);
  const double intruder_area = std::numbers::pi * radius * radius;
  const double surface = (static_cast<double>(derived.grains) * area / scene.bed.packing + intruder_area) / length;
  const long plain = std::lround(scene.bed.packing * surface * width / area);

  core::SplitMix64 rng(scene.bed.seed ^ 0x7469'6c65'7321ULL);  // "tiles!": the patch's own seed
  const model::GrainState lattice_grains = lattice(scene, static_cast<std::size_t>(plain), width, nullptr, rng);
  const double fall = fall_time(scene, lattice_grains);
  // The patch's side walls push as a grain's mirror image would: laid beside its mirror
  // image, a grain that leaned on the wall then meets its image with the wall's own force.
  std::vector<PlaneWall> patch_walls = container_walls(width);
  for (PlaneWall& wall : patch_walls)
    if (wall.axis == PlaneWall::Axis::x) wall.overlap_factor = 2.0;
  const Settled patch = settle_state(scene, derived, lattice_grains, patch_walls, {}, fall, fall, threads, progress, log);
  model::GrainState tiled;
  for (long t = 0; t < tiles; ++t) {
    const double offset = width * static_cast<double>(t);
    const bool mirror = t % 2 == 1;
    for (std::size_t i = 0; i < patch.grains.size(); ++i) {
      add_at_rest(tiled, offset + (mirror ? width - patch.grains.x[i] : patch.grains.x[i]), patch.grains.y[i],
                  patch.grains.radius[i]);
    }
  }
  const double patch_surface_height = patch_surface(scene, patch.grains, width);

  // The tiles the intruder reaches within a diameter of its edge (the "intruder's
  // block"): there the grains it overlaps are taken out, and the gaps this leaves about it
  // let the grains above it fall, which shakes the whole bed. So the block is settled first
  // in a box of its own (mirror walls where it meets other tiles, the container's wall
  // where it ends the bed), where that costs its own grains only, and put back: the whole
  // bed then relaxes its seams, not the intruder's fall.
  const long first = layout.first_block, last = layout.last_block;
  const double block_lo = width * static_cast<double>(first), block_hi = width * static_cast<double>(last + 1);
  std::vector<PlaneWall> block_walls = {{PlaneWall::Axis::y, 0.0, true},
                                        {PlaneWall::Axis::x, block_lo, true, first > 0 ? 2.0 : 1.0},
                                        {PlaneWall::Axis::x, block_hi, false, last + 1 < tiles ? 2.0 : 1.0}};

  // The intruder at the depth below the patch's surface; as prepare_bed does, put in again
  // (up to twice) if the relaxed block misses the depth by more than a quarter grain.
  double y0 = scene.intruder.y0 ? *scene.intruder.y0 : patch_surface_height - *scene.intruder.depth;
  model::KinematicDisk intruder;
  Settled block;
  for (int attempt = 0; attempt < 3; ++attempt) {
    intruder = intruder_at(scene, scene.intruder.x0, y0);
    block = settle_state(scene, derived, block_about(tiled, block_lo, block_hi, intruder), block_walls, {intruder}, kTiledRelaxLeast,
                         0.0, threads, progress, log);
    if (!scene.intruder.depth || scene.intruder.y0) break;
    const double miss = block_depth_miss(scene, block.grains, block_lo, block_hi, patch_surface_height, intruder);
    if (std::abs(miss) <= 0.25 * scene.grains.diameter) break;
    y0 += miss;
  }

  // The whole bed: the other tiles as they were, the block as it settled, relaxed together
  // to the same criterion, and for at least 10 ms (several times the time sound takes
  // across a tile).
  model::GrainState all;
  for (std::size_t i = 0; i < tiled.size(); ++i) {
    if (tiled.x[i] >= block_lo && tiled.x[i] < block_hi) continue;
    add_at_rest(all, tiled.x[i], tiled.y[i], tiled.radius[i]);
  }
  for (std::size_t i = 0; i < block.grains.size(); ++i) {
    add_at_rest(all, block.grains.x[i], block.grains.y[i], block.grains.radius[i]);
  }
  Settled whole = settle_state(scene, derived, all, container_walls(length), {intruder}, kTiledRelaxLeast, 0.0, threads, progress, log);
  whole.settled = patch.settled && block.settled && whole.settled;
  whole.time += patch.time + block.time;
  return finished_bed(scene, whole, intruder);
}

// The grains of `g` whose centres lie in [lo, hi).
model::GrainState grains_between(const model::GrainState& g, double lo, double hi) {
  model::GrainState out;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g.x[i] >= lo && g.x[i] < hi) add_at_rest(out, g.x[i], g.y[i], g.radius[i]);
  return out;
}

// A bed of tiles with periodic seams (bed.tile_seams = "periodic"): the patch settled with
// a periodic x (floor only) and laid in plain copies A A A ..., so that every seam is a line
// through the bulk with its ~500 contacts per 400 d, where a mirrored seam is two walls'
// layers that interlock once shaken and sink every tile (docs/engine.md). The grains whose
// disks cross the container's walls are taken out; the regions that then differ from the
// copies (the intruder's block, and each end tile outside it, where the wall's layer must
// form) are settled one by one in boxes of their own, each against the container's wall
// where it ends the bed and elsewhere against its neighbour's edge, held in place
// (EngineConfig::held): the grains it will meet in the whole bed. The whole bed is then
// relaxed together.
// A bed of periodic tiles: one patch settled with a periodic x and laid in plain copies, so
// that every seam is a line through the bulk; the grains cut at the container's walls
// poured back onto the end tiles; the intruder's block, then the end tiles, settled against
// their neighbours' edges held in place; then the whole bed.
class PeriodicTiling {
 public:
  PeriodicTiling(const model::Scene& scene, const model::Derived& derived, int threads, const Progress& progress, PreparationLog& log)
      : scene_(scene), derived_(derived), threads_(threads), progress_(progress), log_(log), layout_(tile_layout(scene)),
        length_(scene.container.length), d_(scene.grains.diameter) {}

  model::Bed prepare() {
    const Settled patch = settle_patch();
    const double patch_surface_height = patch_surface(scene_, patch.grains, layout_.width);
    lay_copies(patch);
    settled_time_ = patch.time;
    all_settled_ = patch.settled;
    const model::KinematicDisk intruder = settle_intruder_block(patch_surface_height);
    // The end tiles outside the block, where the wall's layer forms.
    const long tiles = layout_.tiles;
    const double width = layout_.width;
    if (layout_.first_block > 0) put_back(0.0, width, settle_region(0.0, width, grains_between(bed_, 0.0, width), nullptr));
    if (layout_.last_block + 1 < tiles) {
      const double lo = width * static_cast<double>(tiles - 1);
      put_back(lo, length_, settle_region(lo, length_, grains_between(bed_, lo, length_ + 1.0), nullptr));
    }
    Settled whole = settle_state(scene_, derived_, bed_, container_walls(length_), {intruder}, kTiledRelaxLeast, 0.0, threads_, progress_, log_);
    whole.settled = all_settled_ && whole.settled;
    whole.time += settled_time_;
    return finished_bed(scene_, whole, intruder);
  }

 private:
  // The patch: one tile's grains on a lattice, settled with a periodic x and wrapped into
  // [0, W) (the engine wraps only at its rebuilds).
  Settled settle_patch() {
    const double width = layout_.width, radius = scene_.intruder.diameter / 2.0;
    const double area = model::mean_grain_area(scene_.grains);
    const double surface = (static_cast<double>(derived_.grains) * area / scene_.bed.packing + std::numbers::pi * radius * radius) / length_;
    const long plain = std::lround(scene_.bed.packing * surface * width / area);
    core::SplitMix64 rng(scene_.bed.seed ^ 0x7065'7269'6f64ULL);  // "period": the patch's own seed
    const model::GrainState lattice_grains = lattice(scene_, static_cast<std::size_t>(plain), width, nullptr, rng);
    const double fall = fall_time(scene_, lattice_grains);
    detail::SettlingBounds periodic;
    periodic.period_x = width;
    Settled patch = settle_state(scene_, derived_, lattice_grains, {{PlaneWall::Axis::y, 0.0, true}}, {}, fall, fall, threads_, progress_, log_,
                                 periodic);
    for (double& x : patch.grains.x) {
      x = std::fmod(x, width);
      if (x < 0.0) x += width;
    }
    return patch;
  }

  // The patch's copies side by side; the grains across a container wall are kept aside.
  void lay_copies(const Settled& patch) {
    for (long t = 0; t < layout_.tiles; ++t) {
      const double offset = layout_.width * static_cast<double>(t);
      for (std::size_t i = 0; i < patch.grains.size(); ++i) {
        const double x = offset + patch.grains.x[i], r = patch.grains.radius[i];
        if (x - r < 0.0 || x + r > length_) {  // across the container's wall
          (x - r < 0.0 ? cut_left_ : cut_right_).push_back(r);
          continue;
        }
        add_at_rest(bed_, x, patch.grains.y[i], r);
      }
    }
  }

  // The grains taken out at a wall are poured back onto the region that ends there, in rows
  // a grain above its top, so that the bed keeps its grains, its size distribution and its
  // surface: they fall for sqrt(2 h / g), undamped. Returns that time.
  double pour(model::GrainState& region, double lo, double hi, const std::vector<double>& radii) const {
    if (radii.empty()) return 0.0;
    double top = 0.0;
    for (std::size_t i = 0; i < region.size(); ++i) top = std::max(top, region.y[i] + region.radius[i]);
    const double spacing = 1.02 * (1.0 + scene_.grains.polydispersity) * d_;
    const auto per_row = std::max<std::size_t>(1, static_cast<std::size_t>((hi - lo) / spacing) - 1);
    double highest = top;
    for (std::size_t k = 0; k < radii.size(); ++k) {
      const double x = lo + spacing * (1.0 + static_cast<double>(k % per_row) + 0.5 * static_cast<double>((k / per_row) % 2));
      const double y = top + spacing * (1.0 + static_cast<double>(k / per_row));
      add_at_rest(region, x, y, radii[k]);
      highest = std::max(highest, y);
    }
    return std::sqrt(2.0 * (highest - top + spacing) / scene_.gravity);
  }

  // Settles the grains of [lo, hi) in a box of their own: the container's wall where the
  // region ends the bed, its neighbours' edge held elsewhere (three grains deep: no grain of
  // the region reaches past it), the intruder in place if given.
  Settled settle_region(double lo, double hi, model::GrainState region, const model::KinematicDisk* intruder) const {
    const double band = 3.0 * d_;
    std::vector<PlaneWall> walls = {{PlaneWall::Axis::y, 0.0, true}};
    detail::SettlingBounds bounds;
    const bool left_wall = lo <= 0.0, right_wall = hi >= length_ - 1e-12 * length_;
    std::vector<double> poured;
    if (left_wall) poured.insert(poured.end(), cut_left_.begin(), cut_left_.end());
    if (right_wall) poured.insert(poured.end(), cut_right_.begin(), cut_right_.end());
    const double fall_of_poured = pour(region, lo, hi, poured);
    if (left_wall) walls.push_back({PlaneWall::Axis::x, 0.0, true});
    if (right_wall) walls.push_back({PlaneWall::Axis::x, length_, false});
    for (std::size_t i = 0; i < bed_.size(); ++i) {
      const bool held = (!left_wall && bed_.x[i] >= lo - band && bed_.x[i] < lo) || (!right_wall && bed_.x[i] >= hi && bed_.x[i] < hi + band);
      if (held) add_at_rest(bounds.held, bed_.x[i], bed_.y[i], bed_.radius[i]);
    }
    std::vector<model::KinematicDisk> disks;
    if (intruder) disks.push_back(*intruder);
    const double least = std::max(kTiledRelaxLeast, fall_of_poured);
    return settle_state(scene_, derived_, region, walls, disks, least, fall_of_poured, threads_, progress_, log_, bounds);
  }

  // The region's settled grains in place of its old ones.
  void put_back(double lo, double hi, const Settled& s) {
    model::GrainState next;
    for (std::size_t i = 0; i < bed_.size(); ++i)
      if (bed_.x[i] < lo || bed_.x[i] >= hi) add_at_rest(next, bed_.x[i], bed_.y[i], bed_.radius[i]);
    for (std::size_t i = 0; i < s.grains.size(); ++i) add_at_rest(next, s.grains.x[i], s.grains.y[i], s.grains.radius[i]);
    bed_ = std::move(next);
    settled_time_ += s.time;
    all_settled_ = all_settled_ && s.settled;
  }

  // The intruder's block, with the intruder at the depth below the patch's surface, put in
  // again (up to twice) if the settled block misses the depth by more than a quarter grain.
  model::KinematicDisk settle_intruder_block(double patch_surface_height) {
    const long first = layout_.first_block, last = layout_.last_block, tiles = layout_.tiles;
    const double width = layout_.width;
    const double block_lo = width * static_cast<double>(first), block_hi = last + 1 < tiles ? width * static_cast<double>(last + 1) : length_;
    double y0 = scene_.intruder.y0 ? *scene_.intruder.y0 : patch_surface_height - *scene_.intruder.depth;
    model::KinematicDisk intruder;
    Settled block;
    for (int attempt = 0; attempt < 3; ++attempt) {
      intruder = intruder_at(scene_, scene_.intruder.x0, y0);
      block = settle_region(block_lo, block_hi, block_about(bed_, block_lo, block_hi, intruder), &intruder);
      if (!scene_.intruder.depth || scene_.intruder.y0) break;
      const double miss = block_depth_miss(scene_, block.grains, block_lo, block_hi, patch_surface_height, intruder);
      if (std::abs(miss) <= 0.25 * d_) break;
      y0 += miss;
    }
    put_back(block_lo, block_hi, block);
    return intruder;
  }

  const model::Scene& scene_;
  const model::Derived& derived_;
  const int threads_;
  const Progress& progress_;
  PreparationLog& log_;
  const TileLayout layout_;
  const double length_, d_;
  model::GrainState bed_;
  std::vector<double> cut_left_, cut_right_;  // the radii of the grains across each wall
  double settled_time_ = 0.0;
  bool all_settled_ = true;
};

model::Bed prepare_tiled_periodic(const model::Scene& scene, const model::Derived& derived, int threads, const Progress& progress, PreparationLog& log) {
  return PeriodicTiling(scene, derived, threads, progress, log).prepare();
}

}  // namespace

TileLayout tile_layout(const model::Scene& scene) {
  if (!scene.bed.tile_width) throw core::InvalidParameter("bed.tile_width", "is not set: the bed is settled whole, not in tiles");
  TileLayout layout;
  const double length = scene.container.length, radius = scene.intruder.diameter / 2.0;
  layout.tiles = std::max(1L, std::lround(length / *scene.bed.tile_width));
  layout.width = length / static_cast<double>(layout.tiles);
  const auto tile_of = [&](double x) { return std::clamp(static_cast<long>(std::floor(x / layout.width)), 0L, layout.tiles - 1); };
  layout.first_block = tile_of(scene.intruder.x0 - 3.0 * radius);
  layout.last_block = tile_of(scene.intruder.x0 + 3.0 * radius);
  return layout;
}

model::Bed prepare_bed(const model::Scene& scene, int threads, const Progress& progress, const PrepareOptions& options) {
  scene.validate();
  const model::Derived derived = model::derive(scene);
  if (options.checkpoint_seconds <= 0.0 || !std::isfinite(options.checkpoint_seconds))
    throw core::InvalidParameter("output.checkpoint_seconds", "must be positive and finite");
  PreparationLog log(model::bed_fingerprint(scene), options);
  if (scene.bed.tile_width)
    return scene.bed.tile_seams == "periodic" ? prepare_tiled_periodic(scene, derived, threads, progress, log)
                                              : prepare_tiled(scene, derived, threads, progress, log);
  double y0 = initial_intruder_height(scene, derived);
  // The intruder is placed before the grains settle, from the expected free surface. When
  // the depth is asked for and the bed settles more than a quarter grain off it, settle
  // again (same seed) with the intruder at the measured surface minus the depth.
  model::Bed bed = settle(scene, derived, y0, threads, progress, log);
  for (int attempt = 1; attempt < 3 && scene.intruder.depth; ++attempt) {
    const double miss = bed.measures.intruder_depth - *scene.intruder.depth;
    if (std::abs(miss) <= 0.25 * scene.grains.diameter) break;
    y0 += miss;
    bed = settle(scene, derived, y0, threads, progress, log);
  }
  return bed;
}

namespace {
// The area of a disk (centre c, radius r) between the lines t = a and t = b.
double disk_area_between(double c, double r, double a, double b) {
  const double lo = std::max(a, c - r), hi = std::min(b, c + r);
  if (!(hi > lo)) return 0.0;
  const auto primitive = [&](double t) {
    const double u = std::clamp((t - c) / r, -1.0, 1.0);
    return r * r * (u * std::sqrt(1.0 - u * u) + std::asin(u));
  };
  return primitive(hi) - primitive(lo);
}
}  // namespace

namespace {

// The surface's roughness: the spread of the column tops measure_bed averages.
double surface_roughness(const model::Scene& scene, const model::GrainState& g, double surface_height) {
  const double width = 2.0 * scene.grains.diameter;
  const auto columns = static_cast<std::size_t>(scene.container.length / width);
  std::vector<double> top(columns, 0.0);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const auto c = std::min(columns - 1, static_cast<std::size_t>(std::max(0.0, g.x[i]) / width));
    top[c] = std::max(top[c], g.y[i] + g.radius[i]);
  }
  double sum2 = 0.0;
  int used = 0;
  for (std::size_t c = 2; c + 2 < columns; ++c) {
    sum2 += (top[c] - surface_height) * (top[c] - surface_height);
    ++used;
  }
  return used > 1 ? std::sqrt(sum2 / (used - 1)) : 0.0;
}

// Slabs: horizontal, over x in [2 d, L - 2 d], grains cut exactly in y (a grain straddling
// the x limits counts by its centre); the packing in each, and its error from the spread
// between four sections across.
void packing_by_height(const model::Scene& scene, const model::GrainState& g, BedStructure& out) {
  const double d = scene.grains.diameter, length = scene.container.length, slab = out.slab;
  const double x_lo = 2.0 * d, x_hi = length - 2.0 * d;
  const auto slabs = static_cast<std::size_t>(std::max(0.0, std::floor((out.surface_height - 2.0 * d) / slab)));
  constexpr std::size_t kSections = 4;
  std::vector<std::vector<double>> by_section(kSections, std::vector<double>(slabs, 0.0));
  const double section = (x_hi - x_lo) / static_cast<double>(kSections);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double r = g.radius[i];
    if (!(g.x[i] >= x_lo && g.x[i] < x_hi)) continue;
    auto& sums = by_section[std::min(kSections - 1, static_cast<std::size_t>((g.x[i] - x_lo) / section))];
    const auto first = static_cast<std::size_t>(std::max(0.0, (g.y[i] - r) / slab));
    for (std::size_t k = first; k < slabs && static_cast<double>(k) * slab < g.y[i] + r; ++k)
      sums[k] += disk_area_between(g.y[i], r, static_cast<double>(k) * slab, static_cast<double>(k + 1) * slab);
  }
  out.fraction_by_height.assign(slabs, 0.0);
  out.fraction_by_height_error.assign(slabs, 0.0);
  for (std::size_t k = 0; k < slabs; ++k) {
    double sum = 0.0, sum2 = 0.0;
    for (const auto& sums : by_section) {
      const double f = sums[k] / (slab * section);
      sum += f;
      sum2 += f * f;
    }
    const double n = static_cast<double>(kSections), mean = sum / n;
    out.fraction_by_height[k] = mean;
    out.fraction_by_height_error[k] = std::sqrt(std::max(0.0, (sum2 - n * mean * mean) / (n - 1.0)) / n);
  }
}

// Vertical strips between y = 2 d and 2 d below the surface, grains cut exactly in x; the
// bulk packing is the mean over the strips two or more from either wall.
void packing_across(const model::Scene& scene, const model::Bed& bed, BedStructure& out) {
  const model::GrainState& g = bed.grains;
  const double d = scene.grains.diameter, length = scene.container.length, strip = out.strip;
  const double y_lo = 2.0 * d, y_hi = out.surface_height - 2.0 * d;
  const auto strips = static_cast<std::size_t>(std::floor(length / strip));
  out.fraction_by_x.assign(strips, 0.0);
  const double cx = bed.intruder.x, reach = bed.intruder.radius + 2.0 * d;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double r = g.radius[i];
    if (!(g.y[i] >= y_lo && g.y[i] < y_hi)) continue;
    const auto first = static_cast<std::size_t>(std::max(0.0, (g.x[i] - r) / strip));
    for (std::size_t k = first; k < strips && static_cast<double>(k) * strip < g.x[i] + r; ++k)
      out.fraction_by_x[k] += disk_area_between(g.x[i], r, static_cast<double>(k) * strip, static_cast<double>(k + 1) * strip);
  }
  for (std::size_t k = 0; k < strips; ++k) {
    const double a = static_cast<double>(k) * strip, b = a + strip;
    // The intruder's column holds the intruder, not grains.
    out.fraction_by_x[k] = (b > cx - reach && a < cx + reach) ? std::numeric_limits<double>::quiet_NaN()
                                                               : out.fraction_by_x[k] / (strip * (y_hi - y_lo));
  }
  double sum = 0.0, sum_sq = 0.0;
  int bulk = 0;
  for (std::size_t k = 2; k + 2 < strips; ++k)
    if (!std::isnan(out.fraction_by_x[k])) {
      sum += out.fraction_by_x[k];
      sum_sq += out.fraction_by_x[k] * out.fraction_by_x[k];
      ++bulk;
    }
  if (bulk > 1) {
    out.bulk_fraction = sum / bulk;
    out.strip_fraction_sd = std::sqrt(std::max(0.0, (sum_sq - bulk * out.bulk_fraction * out.bulk_fraction) / (bulk - 1)));
    out.bulk_fraction_error = out.strip_fraction_sd / std::sqrt(static_cast<double>(bulk));
  }
}

}  // namespace

BedStructure bed_structure(const model::Scene& scene, const model::Bed& bed, double slab, double strip) {
  core::require_positive_finite(slab, "slab");
  core::require_positive_finite(strip, "strip");
  BedStructure out;
  out.slab = slab;
  out.strip = strip;
  out.surface_height = bed.measures.surface_height;
  out.surface_fraction = bed.measures.surface_fraction;
  out.contacts_per_grain = bed.grains.size() ? 2.0 * bed.measures.contacts / static_cast<double>(bed.grains.size()) : 0.0;
  out.surface_roughness = surface_roughness(scene, bed.grains, out.surface_height);
  packing_by_height(scene, bed.grains, out);
  packing_across(scene, bed, out);
  return out;
}



int thread_count(int requested, const model::Scene& scene) {
  if (requested < 0) throw core::InvalidParameter("threads", "must be >= 0");
  return requested > 0 ? requested : scene.threads > 0 ? scene.threads : omp_get_num_procs();
}


model::Bed open_or_prepare_bed(const model::Scene& scene, const BedSource& source, int threads, const Progress& progress) {
  scene.validate();
  model::preflight(scene, model::derive(scene));
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(source.file, ec)) throw core::InvalidParameter("bed", source.file.string() + " is a directory, not a bed file");
  if (fs::exists(source.file, ec)) {
    model::Bed bed = model::load_bed(source.file);
    if (bed.fingerprint == model::bed_fingerprint(scene)) return bed;
    if (!source.reprepare_other)
      throw core::InvalidParameter("bed", source.file.string() + " was prepared for other grains, container or intruder than this scene's");
  } else if (source.given) {
    throw core::InvalidParameter("bed", source.file.string() + " does not exist");
  }
  if (source.file.has_parent_path()) core::require_writable_directory(source.file.parent_path());
  return prepare_and_save_bed(scene, source.file, threads, progress);
}

model::Bed prepare_and_save_bed(const model::Scene& scene, const std::filesystem::path& file, int threads, const Progress& progress,
                         std::optional<long> stop_after_pieces) {
  PrepareOptions options;
  options.checkpoint = preparation_checkpoint(file);
  options.checkpoint_seconds = scene.output.checkpoint_seconds;
  options.stop_after_pieces = stop_after_pieces;
  model::Bed bed = prepare_bed(scene, threads, progress, options);
  model::save_bed(file, bed);
  std::error_code ec;
  std::filesystem::remove(options.checkpoint, ec);
  return bed;
}

}  // namespace addedmass::dem
