#include "addedmass/dem/bed.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "addedmass/common/files.hpp"
#include "addedmass/core/random.hpp"
#include "addedmass/core/binary.hpp"
#include "addedmass/core/error.hpp"

namespace addedmass::dem {
namespace {
constexpr char kBedMagic[8] = {'A', 'M', 'B', 'E', 'D', '0', '0', '\n'};
constexpr std::uint32_t kBedVersion = 1;
// Changes whenever prepare_bed would settle the same scene differently, so that a bed (or
// a cached test bed) made by another preparation is not taken for this one's.
constexpr double kPreparationVersion = 2;

double initial_intruder_height(const Scene& scene, const Derived& derived) {
  if (scene.intruder.y0) return *scene.intruder.y0;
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

EngineConfig engine_config(const Scene& scene, const Derived& derived, double time_step, int threads) {
  EngineConfig config;
  config.time_step = time_step;
  config.grain_mass = derived.grain_mass;
  config.contact = NormalContact{HertzElastic{derived.stiffness}, ViscousDamping{derived.damping}, scene.grains.rule};
  config.gravity = scene.gravity;
  config.walls = container_walls(scene.container.length);
  config.skin = kSkinDiameters * scene.grains.diameter;
  config.max_overlap = scene.guards.max_overlap * scene.grains.diameter;
  config.threads = threads;
  return config;
}

void put_grains(core::BinaryWriter& w, const GrainState& g) {
  w.put_vector(g.x);
  w.put_vector(g.y);
  w.put_vector(g.vx);
  w.put_vector(g.vy);
  w.put_vector(g.radius);
}

GrainState get_grains(core::BinaryReader& r, const std::string& file) {
  GrainState g;
  g.x = r.get_vector();
  g.y = r.get_vector();
  g.vx = r.get_vector();
  g.vy = r.get_vector();
  g.radius = r.get_vector();
  const std::size_t n = g.x.size();
  if (g.y.size() != n || g.vx.size() != n || g.vy.size() != n || g.radius.size() != n)
    throw core::InvalidParameter(file, "grain arrays of different lengths");
  return g;
}

std::uint64_t bed_fingerprint(const Scene& s) {
  const double keys[] = {s.grains.diameter, s.grains.polydispersity, s.grains.youngs_modulus, s.grains.restitution,
                         s.grains.restitution_speed, s.grains.bulk_density, s.grains.surface_fraction,
                         s.grains.mass.value_or(-1.0), static_cast<double>(s.grains.rule == EndOfContact::clamped),
                         s.container.length, s.bed.height, static_cast<double>(s.bed.grains.value_or(-1)), s.bed.packing,
                         static_cast<double>(s.bed.seed), s.bed.settle_speed, s.bed.settle_time_max, s.bed.step_factor,
                         s.intruder.diameter, s.intruder.x0, s.intruder.depth.value_or(-1.0), s.intruder.y0.value_or(-1.0),
                         s.gravity, kPreparationVersion};
  return core::fnv1a(reinterpret_cast<const unsigned char*>(keys), sizeof(keys));
}

BedMeasures measure_bed(const Scene& scene, const GrainState& g, const KinematicDisk& intruder) {
  BedMeasures m;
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
  const Derived derived = derive(scene);
  m.mass_density = static_cast<double>(g.size()) * derived.grain_mass / (held * d);
  m.intruder_depth = m.surface_height - intruder.y;
  return m;
}

namespace {

// One settling from the lattice, with the intruder fixed at height y0.
Bed settle(const Scene& scene, const Derived& derived, double y0, int threads, const Progress& progress) {
  const double d = scene.grains.diameter, p = scene.grains.polydispersity, length = scene.container.length;
  core::SplitMix64 rng(scene.bed.seed);
  const auto n = static_cast<std::size_t>(derived.grains);

  KinematicDisk intruder;
  intruder.radius = scene.intruder.diameter / 2.0;
  intruder.x = scene.intruder.x0;
  intruder.y = y0;
  if (intruder.y < intruder.radius)
    throw core::InvalidParameter("intruder.depth", "places the intruder below the floor: the bed is too shallow");

  // A loose jittered triangular lattice (rows staggered by half a spacing, spacing 2% above
  // the largest diameter, surface fraction ~0.6), clear of the intruder: the grains fall
  // less than 20 d to the ~0.83 of the settled bed, and no two start in contact.
  GrainState g;
  const double spacing = 1.02 * (1.0 + p) * d;
  const double row_height = spacing * std::sqrt(3.0) / 2.0;
  const auto per_row = static_cast<std::size_t>((length - 1.5 * spacing) / spacing) + 1;
  const double jitter = 0.005 * d;
  for (std::size_t row = 0; g.size() < n; ++row) {
    const double shift = (row % 2 == 0) ? 0.5 : 1.0;
    for (std::size_t c = 0; c < per_row && g.size() < n; ++c) {
      const double x = spacing * (shift + static_cast<double>(c)) + jitter * (2.0 * rng.uniform() - 1.0);
      const double y = spacing * 0.5 + row_height * static_cast<double>(row) + jitter * (2.0 * rng.uniform() - 1.0);
      const double dx = x - intruder.x, dy = y - intruder.y;
      if (std::hypot(dx, dy) < intruder.radius + spacing) continue;
      g.x.push_back(x);
      g.y.push_back(y);
      g.vx.push_back(0.0);
      g.vy.push_back(0.0);
      g.radius.push_back(0.5 * d * (1.0 - p + 2.0 * p * rng.uniform()));
    }
  }

  const EngineConfig config = engine_config(scene, derived, derived.contact_time / scene.bed.step_factor, threads);
  Engine engine(config, g, {intruder});

  // Settle at least as long as the top row needs to fall to the expected surface.
  const double top = g.y.empty() ? 0.0 : *std::max_element(g.y.begin(), g.y.end());
  const double fall = std::sqrt(2.0 * std::max(top, d) / scene.gravity);
  const long chunk = std::max(1L, std::lround(1e-3 / config.time_step));
  bool settled = false;
  while (engine.time() < scene.bed.settle_time_max) {
    engine.run(chunk);
    if (progress) progress(engine.time(), engine.time() / scene.bed.settle_time_max);
    // At rest when the rms speed is below settle_speed: a few rattlers at the surface would
    // keep the fastest grain above it long after the bed itself is still.
    const double rms = std::sqrt(2.0 * engine.kinetic_energy() / (derived.grain_mass * static_cast<double>(n)));
    if (engine.time() > fall && rms < scene.bed.settle_speed) {
      settled = true;
      break;
    }
  }
  Bed bed;
  bed.grains = engine.state();
  std::fill(bed.grains.vx.begin(), bed.grains.vx.end(), 0.0);
  std::fill(bed.grains.vy.begin(), bed.grains.vy.end(), 0.0);
  bed.intruder = intruder;
  bed.measures = measure_bed(scene, bed.grains, intruder);
  bed.measures.settle_time = engine.time();
  bed.measures.settled = settled;
  bed.measures.contacts = engine.grain_contacts();
  bed.fingerprint = bed_fingerprint(scene);
  return bed;
}

}  // namespace

Bed prepare_bed(const Scene& scene, int threads, const Progress& progress) {
  require_two_dimensional(scene);
  scene.validate();
  const Derived derived = derive(scene);
  double y0 = initial_intruder_height(scene, derived);
  // The intruder is placed before the grains settle, from the expected free surface. When
  // the depth is asked for and the bed settles more than a quarter grain off it, settle
  // again (same seed) with the intruder at the measured surface minus the depth.
  Bed bed = settle(scene, derived, y0, threads, progress);
  for (int attempt = 1; attempt < 3 && scene.intruder.depth; ++attempt) {
    const double miss = bed.measures.intruder_depth - *scene.intruder.depth;
    if (std::abs(miss) <= 0.25 * scene.grains.diameter) break;
    y0 += miss;
    bed = settle(scene, derived, y0, threads, progress);
  }
  return bed;
}

void save_bed(const std::filesystem::path& file, const Bed& bed) {
  core::BinaryWriter w(kBedMagic, kBedVersion);
  w.put(bed.fingerprint);
  put_grains(w, bed.grains);
  w.put(bed.intruder.x);
  w.put(bed.intruder.y);
  w.put(bed.intruder.radius);
  const BedMeasures& m = bed.measures;
  for (double v : {m.surface_height, m.surface_fraction, m.mass_density, m.intruder_depth, m.settle_time}) w.put(v);
  w.put(static_cast<std::uint8_t>(m.settled));
  w.put(static_cast<std::int32_t>(m.contacts));
  common::write_file_atomically(file, w.finish());
}

Bed load_bed(const std::filesystem::path& file) {
  core::BinaryReader r(file, kBedMagic, kBedVersion);
  Bed bed;
  bed.fingerprint = r.get<std::uint64_t>();
  bed.grains = get_grains(r, file.string());
  bed.intruder.x = r.get<double>();
  bed.intruder.y = r.get<double>();
  bed.intruder.radius = r.get<double>();
  BedMeasures& m = bed.measures;
  m.surface_height = r.get<double>();
  m.surface_fraction = r.get<double>();
  m.mass_density = r.get<double>();
  m.intruder_depth = r.get<double>();
  m.settle_time = r.get<double>();
  m.settled = r.get<std::uint8_t>() != 0;
  m.contacts = r.get<std::int32_t>();
  r.expect_end();
  return bed;
}

int thread_count(int requested, const Scene& scene) {
  if (requested < 0) throw core::InvalidParameter("threads", "must be >= 0");
  return requested > 0 ? requested : scene.threads > 0 ? scene.threads : omp_get_num_procs();
}

std::filesystem::path default_bed_file(const std::filesystem::path& scene_file) {
  return std::filesystem::path(scene_file).replace_extension(".bed");
}

Bed open_or_prepare_bed(const Scene& scene, const BedSource& source, int threads, const Progress& progress) {
  scene.validate();
  require_two_dimensional(scene);
  preflight(scene, derive(scene));
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(source.file, ec)) throw core::InvalidParameter("bed", source.file.string() + " is a directory, not a bed file");
  if (fs::exists(source.file, ec)) {
    Bed bed = load_bed(source.file);
    if (bed.fingerprint == bed_fingerprint(scene)) return bed;
    if (!source.reprepare_other)
      throw core::InvalidParameter("bed", source.file.string() + " was prepared for other grains, container or intruder than this scene's");
  } else if (source.given) {
    throw core::InvalidParameter("bed", source.file.string() + " does not exist");
  }
  if (source.file.has_parent_path()) common::require_writable_directory(source.file.parent_path());
  Bed bed = prepare_bed(scene, threads, progress);
  save_bed(source.file, bed);
  return bed;
}

}  // namespace addedmass::dem
