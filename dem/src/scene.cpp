#include "addedmass/dem/scene.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <locale>
#include <numbers>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "addedmass/dem/calibration.hpp"
#include "addedmass/dem/engine.hpp"
#include "addedmass/core/error.hpp"
#include "addedmass/core/format.hpp"

namespace addedmass::dem {
namespace {
using core::InvalidParameter;

// Reads one table of the scene, refusing keys it was not asked for.
class Section {
 public:
  Section(const toml::table* table, std::string prefix, std::string file)
      : table_(table), prefix_(std::move(prefix)), file_(std::move(file)) {}

  InvalidParameter error(const std::string& key, const std::string& why) const {
    return InvalidParameter(file_ + ": " + prefix_ + key, why);
  }
  void number(const char* key, double& out) {
    seen_.insert(key);
    if (!table_) return;
    const toml::node* node = table_->get(key);
    if (!node) return;
    const auto v = node->value<double>();
    if (!v || node->is_boolean()) throw error(key, "must be a number");
    out = *v;
  }
  void number(const char* key, std::optional<double>& out) {
    double value = out.value_or(0.0);
    const bool present = table_ && table_->get(key);
    number(key, value);
    if (present) out = value;
  }
  void integer(const char* key, long& out) {
    seen_.insert(key);
    if (!table_) return;
    const toml::node* node = table_->get(key);
    if (!node) return;
    if (!node->is_integer()) throw error(key, "must be an integer");
    out = static_cast<long>(*node->value<int64_t>());
  }
  void integer(const char* key, std::optional<long>& out) {
    long value = out.value_or(0);
    const bool present = table_ && table_->get(key);
    integer(key, value);
    if (present) out = value;
  }
  void integer(const char* key, int& out) {
    long value = out;
    integer(key, value);
    out = static_cast<int>(value);
  }
  void seed(const char* key, std::uint64_t& out) {
    long value = static_cast<long>(out);
    integer(key, value);
    if (value < 0) throw error(key, "must be >= 0");
    out = static_cast<std::uint64_t>(value);
  }
  void boolean(const char* key, bool& out) {
    seen_.insert(key);
    if (!table_) return;
    const toml::node* node = table_->get(key);
    if (!node) return;
    if (!node->is_boolean()) throw error(key, "must be true or false");
    out = *node->value<bool>();
  }
  void text(const char* key, std::string& out) {
    seen_.insert(key);
    if (!table_) return;
    const toml::node* node = table_->get(key);
    if (!node) return;
    if (!node->is_string()) throw error(key, "must be a string");
    out = *node->value<std::string>();
  }
  bool has(const char* key) const { return table_ && table_->get(key); }
  void finish() const {
    if (!table_) return;
    for (const auto& [key, value] : *table_) {
      (void)value;
      if (!seen_.count(std::string(key.str()))) throw error(std::string(key.str()), "unknown key");
    }
  }

 private:
  const toml::table* table_;
  std::string prefix_;
  std::string file_;
  std::set<std::string> seen_;
};

void positive(double v, const std::string& key) { core::require_positive_finite(v, key); }

}  // namespace

void Scene::validate() const {
  if (dimension != 2 && dimension != 3) throw InvalidParameter("dimension", "must be 2 or 3");
  positive(gravity, "gravity");
  if (threads < 0) throw InvalidParameter("threads", "must be >= 0 (0: every core)");
  positive(grains.diameter, "grains.diameter");
  if (!std::isfinite(grains.polydispersity) || grains.polydispersity < 0.0 || grains.polydispersity >= 1.0)
    throw InvalidParameter("grains.polydispersity", "must lie in [0, 1)");
  {
    const double d = grains.diameter, p = grains.polydispersity;
    const std::size_t bound = neighbour_bound((1.0 - p) * d / 2, (1.0 + p) * d / 2, kSkinDiameters * d);
    if (bound > kMostNeighbours)
      throw InvalidParameter("grains.polydispersity", "a grain of " + core::shortest(1.0 + p) + " d among grains of " +
                                                          core::shortest(1.0 - p) + " d may have " + std::to_string(bound) +
                                                          " neighbours, more than the engine's " + std::to_string(kMostNeighbours) +
                                                          ": at most 0.67");
  }
  positive(grains.youngs_modulus, "grains.youngs_modulus");
  if (!std::isfinite(grains.restitution) || grains.restitution <= 0.0 || grains.restitution > 1.0)
    throw InvalidParameter("grains.restitution", "must lie in (0, 1]");
  positive(grains.restitution_speed, "grains.restitution_speed");
  positive(grains.bulk_density, "grains.bulk_density");
  if (!std::isfinite(grains.surface_fraction) || grains.surface_fraction <= 0.0 || grains.surface_fraction >= 1.0)
    throw InvalidParameter("grains.surface_fraction", "must lie in (0, 1)");
  if (grains.mass) positive(*grains.mass, "grains.mass");
  positive(container.length, "container.length");
  if (container.length < 4.0 * grains.diameter)
    throw InvalidParameter("container.length", "must hold at least a few grains (>= 4 d)");
  if (dimension == 2 && container.width)
    throw InvalidParameter("container.width", "is for 3D scenes only (dimension = 3)");
  if (dimension == 3) {
    if (!container.width) throw InvalidParameter("container.width", "a 3D scene needs the box's width W (walls at z = 0 and z = W)");
    positive(*container.width, "container.width");
    if (*container.width < intruder.diameter + 2.0 * grains.diameter)
      throw InvalidParameter("container.width", "must exceed the intruder's diameter by at least two grains");
    // Spheres fill at most 0.74 of a volume.
    if (grains.surface_fraction > 0.74)
      throw InvalidParameter("grains.surface_fraction", "is a volume fraction in 3D: must be <= 0.74 (a random packing: ~0.6)");
    if (bed.packing > 0.74)
      throw InvalidParameter("bed.packing", "is a volume fraction in 3D: must be <= 0.74 (a random packing: ~0.6)");
    if (field.enabled()) throw InvalidParameter("field.sample_every", "the velocity field is sampled by dem/, in 2D only");
  }
  positive(bed.height, "bed.height");
  if (bed.grains && *bed.grains <= 0) throw InvalidParameter("bed.grains", "must be > 0");
  if (!std::isfinite(bed.packing) || bed.packing <= 0.0 || bed.packing > 0.91)
    throw InvalidParameter("bed.packing", "must lie in (0, 0.91] (a disk packing fills at most 0.907)");
  positive(bed.settle_speed, "bed.settle_speed");
  positive(bed.settle_time_max, "bed.settle_time_max");
  positive(bed.step_factor, "bed.step_factor");
  positive(intruder.diameter, "intruder.diameter");
  if (intruder.diameter >= container.length / 2)
    throw InvalidParameter("intruder.diameter", "must be smaller than half the container");
  if (!std::isfinite(intruder.x0) || intruder.x0 - intruder.diameter / 2 < 0.0 ||
      intruder.x0 + intruder.diameter / 2 > container.length)
    throw InvalidParameter("intruder.x0", "the intruder must lie inside the container");
  if (intruder.depth.has_value() == intruder.y0.has_value())
    throw InvalidParameter("intruder.depth", "give exactly one of intruder.depth and intruder.y0");
  if (intruder.depth) positive(*intruder.depth, "intruder.depth");
  if (intruder.y0 && (!std::isfinite(*intruder.y0) || *intruder.y0 < intruder.diameter / 2))
    throw InvalidParameter("intruder.y0", "the intruder must lie above the floor");
  const auto& m = motion;
  if (m.program == Program::constant) positive(m.speed, "motion.speed");
  if (m.program == Program::ramp) {
    core::require_nonnegative_finite(m.initial_speed, "motion.initial_speed");
    core::require_nonnegative_finite(m.final_speed, "motion.final_speed");
    if (m.initial_speed == m.final_speed) throw InvalidParameter("motion.final_speed", "must differ from motion.initial_speed");
    if (m.initial_speed == 0.0) throw InvalidParameter("motion.initial_speed", "must be > 0: the intruder must reach the ramp");
    positive(m.acceleration, "motion.acceleration");
    core::require_nonnegative_finite(m.ramp_start, "motion.ramp_start");
  }
  if (!std::isfinite(m.end) || m.end > 1.0 || m.end * container.length <= intruder.x0)
    throw InvalidParameter("motion.end", "must be a fraction of L beyond intruder.x0 and <= 1");
  if (m.end * container.length + intruder.diameter / 2 > container.length)
    throw InvalidParameter("motion.end", "the intruder would pass through the far wall");
  if (m.program == Program::ramp) {
    // The ramp must fit in the container.
    const double travel = m.end * container.length - intruder.x0;
    const double tau = m.ramp_duration();
    const double needed = m.initial_speed * m.ramp_start + 0.5 * (m.initial_speed + m.final_speed) * tau;
    if (needed > travel) {
      std::ostringstream out;
      out << "the velocity program needs " << needed << " m before the ramp ends but the intruder travels only "
          << travel << " m: lengthen container.length or shorten motion.ramp_start";
      throw InvalidParameter("motion.acceleration", out.str());
    }
  }
  positive(time.step_factor, "time.step_factor");
  positive(time.reference_speed, "time.reference_speed");
  if (time.step) positive(*time.step, "time.step");
  if (record.block_steps <= 0) throw InvalidParameter("record.block_steps", "must be > 0");
  positive(output.checkpoint_seconds, "output.checkpoint_seconds");
  core::require_nonnegative_finite(output.snapshot_interval, "output.snapshot_interval");
  if (!std::isfinite(guards.max_overlap) || guards.max_overlap <= 0.0 || guards.max_overlap > 1.0)
    throw InvalidParameter("guards.max_overlap", "must lie in (0, 1] (a fraction of d)");
  if (field.sample_every < 0) throw InvalidParameter("field.sample_every", "must be >= 0 (0: no field)");
  if (!std::isfinite(field.radius_max) || field.radius_max <= 0.5 || field.radius_max > 100.0)
    throw InvalidParameter("field.radius_max", "must lie in (0.5, 100] (r/D of the outermost ring)");
  if (field.rings < 2 || field.rings > 10000) throw InvalidParameter("field.rings", "must lie in [2, 10000]");
  if (field.batches < 2 || field.batches > 1000) throw InvalidParameter("field.batches", "must lie in [2, 1000]");
  core::require_nonnegative_finite(field.start, "field.start");
  core::require_nonnegative_finite(field.stop, "field.stop");
}

Scene parse_scene(std::string_view text, const std::string& name) {
  toml::table doc;
  try {
    doc = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    std::ostringstream out;
    out << e.description() << " (line " << e.source().begin.line << ")";
    throw InvalidParameter(name + ": toml", out.str());
  }
  Scene s;
  Section top(&doc, "", name);
  top.text("name", s.name);
  top.integer("dimension", s.dimension);
  top.number("gravity", s.gravity);
  top.integer("threads", s.threads);
  const auto sub = [&](const char* key) {
    top.has(key);
    const toml::node* node = doc.get(key);
    if (node && !node->is_table()) throw top.error(key, "must be a table [" + std::string(key) + "]");
    return Section(node ? node->as_table() : nullptr, std::string(key) + ".", name);
  };
  // Mark the section names as known at the top level.
  for (const char* key : {"grains", "container", "bed", "intruder", "motion", "time", "record", "output", "guards", "field"}) {
    const toml::node* node = doc.get(key);
    if (node && !node->is_table()) throw top.error(key, "must be a table");
  }

  Section g = sub("grains");
  g.number("diameter", s.grains.diameter);
  g.number("polydispersity", s.grains.polydispersity);
  g.number("youngs_modulus", s.grains.youngs_modulus);
  g.number("restitution", s.grains.restitution);
  g.number("restitution_speed", s.grains.restitution_speed);
  std::string rule = std::string(end_of_contact_name(s.grains.rule));
  g.text("rule", rule);
  try {
    s.grains.rule = parse_end_of_contact(rule);
  } catch (const InvalidParameter& e) {
    throw g.error("rule", "must be \"clamped\" or \"overlap\"");
  }
  g.number("bulk_density", s.grains.bulk_density);
  g.number("surface_fraction", s.grains.surface_fraction);
  g.number("mass", s.grains.mass);
  g.finish();

  Section c = sub("container");
  c.number("length", s.container.length);
  c.number("width", s.container.width);
  c.finish();

  Section b = sub("bed");
  b.number("height", s.bed.height);
  b.integer("grains", s.bed.grains);
  b.number("packing", s.bed.packing);
  b.seed("seed", s.bed.seed);
  b.number("settle_speed", s.bed.settle_speed);
  b.number("settle_time_max", s.bed.settle_time_max);
  b.number("step_factor", s.bed.step_factor);
  b.finish();

  Section i = sub("intruder");
  i.number("diameter", s.intruder.diameter);
  i.number("x0", s.intruder.x0);
  if (i.has("y0")) s.intruder.depth.reset();
  i.number("depth", s.intruder.depth);
  i.number("y0", s.intruder.y0);
  i.finish();

  Section m = sub("motion");
  std::string program = s.motion.program == Program::constant ? "constant" : "ramp";
  m.text("program", program);
  if (program == "constant") s.motion.program = Program::constant;
  else if (program == "ramp") s.motion.program = Program::ramp;
  else throw m.error("program", "must be \"constant\" or \"ramp\"");
  m.number("speed", s.motion.speed);
  m.number("initial_speed", s.motion.initial_speed);
  m.number("final_speed", s.motion.final_speed);
  m.number("acceleration", s.motion.acceleration);
  m.number("ramp_start", s.motion.ramp_start);
  m.number("end", s.motion.end);
  m.finish();

  Section t = sub("time");
  t.number("step_factor", s.time.step_factor);
  t.number("reference_speed", s.time.reference_speed);
  t.number("step", s.time.step);
  t.finish();

  Section r = sub("record");
  r.integer("block_steps", s.record.block_steps);
  r.boolean("every_step", s.record.every_step);
  r.finish();

  Section o = sub("output");
  o.number("checkpoint_seconds", s.output.checkpoint_seconds);
  o.number("snapshot_interval", s.output.snapshot_interval);
  o.finish();

  Section gu = sub("guards");
  gu.number("max_overlap", s.guards.max_overlap);
  gu.finish();

  Section fi = sub("field");
  fi.integer("sample_every", s.field.sample_every);
  fi.number("radius_max", s.field.radius_max);
  fi.integer("rings", s.field.rings);
  fi.number("start", s.field.start);
  fi.number("stop", s.field.stop);
  fi.integer("batches", s.field.batches);
  fi.finish();

  for (const auto& [key, value] : doc) {
    (void)value;
    static const std::set<std::string> known = {"name", "dimension", "gravity", "threads", "grains", "container", "bed",
                                                "intruder", "motion", "time", "record", "output", "guards", "field"};
    if (!known.count(std::string(key.str()))) throw top.error(std::string(key.str()), "unknown key");
  }
  try {
    s.validate();
  } catch (const InvalidParameter& e) {
    throw InvalidParameter(name + ": " + e.parameter(), e.reason());
  }
  return s;
}

Scene read_scene(const std::filesystem::path& file) {
  return parse_scene(core::read_input_file(file, "scene file"), file.string());
}

namespace {
// Writes every double a stream is given in its shortest round-trip text.
class ShortestDoubles : public std::num_put<char> {
 protected:
  iter_type do_put(iter_type out, std::ios_base&, char, double value) const override {
    const std::string text = core::shortest(value);
    return std::copy(text.begin(), text.end(), out);
  }
};
}  // namespace

std::string format_scene(const Scene& s, SceneText style) {
  std::ostringstream o;
  if (style == SceneText::readable)
    o.imbue(std::locale(std::locale::classic(), new ShortestDoubles));
  else
    o << std::setprecision(17);
  o << "name = \"" << s.name << "\"\n";
  // Only for 3D: a 2D scene keeps the text (and the cache key) it had.
  if (s.dimension != 2) o << "dimension = " << s.dimension << "\n";
  o << "gravity = " << s.gravity << "\nthreads = " << s.threads << "\n\n"
    << "[grains]\ndiameter = " << s.grains.diameter << "\npolydispersity = " << s.grains.polydispersity
    << "\nyoungs_modulus = " << s.grains.youngs_modulus << "\nrestitution = " << s.grains.restitution
    << "\nrestitution_speed = " << s.grains.restitution_speed << "\nrule = \"" << end_of_contact_name(s.grains.rule)
    << "\"\nbulk_density = " << s.grains.bulk_density << "\nsurface_fraction = " << s.grains.surface_fraction << "\n";
  if (s.grains.mass) o << "mass = " << *s.grains.mass << "\n";
  o << "\n[container]\nlength = " << s.container.length << "\n";
  if (s.container.width) o << "width = " << *s.container.width << "\n";
  o << "\n[bed]\nheight = " << s.bed.height << "\n";
  if (s.bed.grains) o << "grains = " << *s.bed.grains << "\n";
  o << "packing = " << s.bed.packing << "\nseed = " << s.bed.seed << "\nsettle_speed = " << s.bed.settle_speed
    << "\nsettle_time_max = " << s.bed.settle_time_max << "\nstep_factor = " << s.bed.step_factor << "\n\n[intruder]\ndiameter = " << s.intruder.diameter
    << "\nx0 = " << s.intruder.x0 << "\n";
  if (s.intruder.depth) o << "depth = " << *s.intruder.depth << "\n";
  if (s.intruder.y0) o << "y0 = " << *s.intruder.y0 << "\n";
  o << "\n[motion]\nprogram = \"" << (s.motion.program == Program::constant ? "constant" : "ramp")
    << "\"\nspeed = " << s.motion.speed << "\ninitial_speed = " << s.motion.initial_speed
    << "\nfinal_speed = " << s.motion.final_speed << "\nacceleration = " << s.motion.acceleration
    << "\nramp_start = " << s.motion.ramp_start << "\nend = " << s.motion.end
    << "\n\n[time]\nstep_factor = " << s.time.step_factor << "\nreference_speed = " << s.time.reference_speed << "\n";
  if (s.time.step) o << "step = " << *s.time.step << "\n";
  o << "\n[record]\nblock_steps = " << s.record.block_steps << "\nevery_step = " << (s.record.every_step ? "true" : "false")
    << "\n\n[output]\ncheckpoint_seconds = " << s.output.checkpoint_seconds
    << "\nsnapshot_interval = " << s.output.snapshot_interval << "\n\n[guards]\nmax_overlap = " << s.guards.max_overlap << "\n";
  // Only when on: a scene without a field keeps the text (and the cache key) it had.
  if (s.field.enabled())
    o << "\n[field]\nsample_every = " << s.field.sample_every << "\nradius_max = " << s.field.radius_max << "\nrings = " << s.field.rings
      << "\nstart = " << s.field.start << "\nstop = " << s.field.stop << "\nbatches = " << s.field.batches << "\n";
  return o.str();
}

Derived derive(const Scene& s) {
  Derived d{};
  const double diameter = s.grains.diameter;
  d.stiffness = hertz_stiffness(s.grains.youngs_modulus, diameter);
  // rho = 2 phi rho_g / 3  =>  rho_g = 3 rho / (2 phi);  rho_g = 6.5 m / (pi d^3)  =>  m.
  const double p = s.grains.polydispersity;
  if (s.dimension == 3) {
    // Spheres: rho = phi rho_g, rho_g = m / <V>, <V> = pi <d^3> / 6 = pi d^3 (1 + p^2) / 6.
    const double mean_volume = std::numbers::pi * diameter * diameter * diameter * (1.0 + p * p) / 6.0;
    d.grain_density = s.grains.mass ? *s.grains.mass / mean_volume : s.grains.bulk_density / s.grains.surface_fraction;
    d.grain_mass = s.grains.mass ? *s.grains.mass : d.grain_density * mean_volume;
    d.nominal_density = s.grains.surface_fraction * d.grain_density;
  } else if (s.grains.mass) {
    d.grain_mass = *s.grains.mass;
    d.grain_density = 6.5 * d.grain_mass / (std::numbers::pi * diameter * diameter * diameter);
  } else {
    d.grain_density = 3.0 * s.grains.bulk_density / (2.0 * s.grains.surface_fraction);
    d.grain_mass = std::numbers::pi * diameter * diameter * diameter * d.grain_density / 6.5;
  }
  if (s.dimension != 3) d.nominal_density = 2.0 * s.grains.surface_fraction * d.grain_density / 3.0;
  d.effective_mass = 0.5 * d.grain_mass;
  const Calibration cal = calibrate_damping(s.grains.restitution, s.grains.restitution_speed, d.effective_mass,
                                            d.stiffness, s.grains.rule);
  d.damping = cal.lambda;
  d.beta = cal.beta;
  d.contact_time = hertz_contact_time(d.effective_mass, d.stiffness, s.time.reference_speed);
  d.time_step = s.time.step ? *s.time.step : d.contact_time / s.time.step_factor;
  // N from H: N pi <d^2> / 4 = phi H L, with <d^2> = d^2 (1 + p^2 / 3) for a uniform spread;
  // in 3D N pi <d^3> / 6 = phi H L W.
  const double mean_area = mean_grain_area(s.grains);
  const double mean_volume = std::numbers::pi * diameter * diameter * diameter * (1.0 + p * p) / 6.0;
  d.grains = s.bed.grains ? *s.bed.grains
             : s.dimension == 3 ? std::lround(s.bed.packing * s.bed.height * s.container.length * s.container.width.value_or(0.0) / mean_volume)
                                : std::lround(s.bed.packing * s.bed.height * s.container.length / mean_area);
  return d;
}

double mean_grain_area(const GrainSpec& g) {
  return std::numbers::pi * g.diameter * g.diameter * (1.0 + g.polydispersity * g.polydispersity / 3.0) / 4.0;
}

double intruder_volume(const Scene& s) {
  const double D = s.intruder.diameter;
  return s.dimension == 3 ? std::numbers::pi * D * D * D / 6.0 : std::numbers::pi * D * D * s.grains.diameter / 4.0;
}

double force_scale_width(const Scene& s) { return s.dimension == 3 ? s.intruder.diameter : s.grains.diameter; }

void require_two_dimensional(const Scene& s) {
  if (s.dimension != 2)
    throw InvalidParameter("dimension", "dem/ is the 2D engine: run a 3D scene on LAMMPS (addedmass dem export-lammps)");
}

void preflight(const Scene& scene, const Derived& derived) {
  const MotionSpec& m = scene.motion;
  const double top_speed = m.program == Program::constant ? m.speed : std::max(m.initial_speed, m.final_speed);
  const double d = scene.grains.diameter, k = derived.stiffness, mass = derived.grain_mass;
  const double overlap = std::pow(5.0 * mass * top_speed * top_speed / (4.0 * k), 0.4);
  const double allowed = scene.guards.max_overlap * d;
  if (overlap > allowed) {
    // z ~ k^(-2/5): the modulus that brings it under the guard.
    const double needed = scene.grains.youngs_modulus * std::pow(overlap / allowed, 2.5);
    std::ostringstream why;
    why << "grains hit by the intruder at " << core::significant(top_speed, 3) << " m/s would overlap by " << overlap / d
        << " d, above guards.max_overlap = " << core::significant(scene.guards.max_overlap, 3) << ": stiffer grains (E >= " << needed
        << " Pa), a slower program, or a larger guard";
    throw core::InvalidParameter("grains.youngs_modulus", why.str());
  }
  const double resolution = hertz_contact_time(derived.effective_mass, k, top_speed) / derived.time_step;
  if (resolution < 8.0) {
    std::ostringstream why;
    // The largest stable step measured on the paper's bed is t_c / 4 (README): 8 is twice that margin.
    why << "dt = " << core::significant(derived.time_step, 3) << " s resolves a contact at " << core::significant(top_speed, 3) << " m/s by only "
        << core::significant(resolution, 3) << " steps (8 are required: steps above t_c / 4 are unstable)";
    if (scene.time.step)
      why << ": a time.step of at most " << core::significant(derived.time_step * resolution / 8.0, 3) << " s";
    else
      why << ": set time.reference_speed = " << core::significant(top_speed, 3) << " or raise time.step_factor";
    throw core::InvalidParameter(scene.time.step ? "time.step" : "time.step_factor", why.str());
  }
}

}  // namespace addedmass::dem
