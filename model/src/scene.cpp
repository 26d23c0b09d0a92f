#include "addedmass/model/scene.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <locale>
#include <numbers>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "addedmass/model/calibration.hpp"
#include "addedmass/model/program.hpp"
#include "addedmass/model/grains.hpp"
#include "addedmass/core/enum_names.hpp"
#include "addedmass/core/error.hpp"
#include "addedmass/core/format.hpp"

namespace addedmass::model {

namespace {
constexpr core::EnumNames<Program, 5> kProgramNames{
    "motion.program",
    {{{Program::constant, "constant"}, {Program::ramp, "ramp"}, {Program::step, "step"}, {Program::sine, "sine"}, {Program::table, "table"}}}};
}  // namespace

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
  void numbers(const char* key, std::vector<double>& out) {
    seen_.insert(key);
    if (!table_) return;
    const toml::node* node = table_->get(key);
    if (!node) return;
    const toml::array* array = node->as_array();
    if (!array) throw error(key, "must be an array of numbers");
    out.clear();
    for (const toml::node& item : *array) {
      const auto v = item.value<double>();
      if (!v || item.is_boolean()) throw error(key, "must be an array of numbers");
      out.push_back(*v);
    }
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

// Reads one value of the kind a key's member has.
void read_value(Section& section, const char* key, const SceneValue& value) {
  std::visit(
      [&](auto* member) {
        using T = std::remove_pointer_t<decltype(member)>;
        if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::optional<double>>) {
          section.number(key, *member);
        } else if constexpr (std::is_same_v<T, long> || std::is_same_v<T, std::optional<long>> || std::is_same_v<T, int>) {
          section.integer(key, *member);
        } else if constexpr (std::is_same_v<T, std::uint64_t>) {
          section.seed(key, *member);
        } else if constexpr (std::is_same_v<T, bool>) {
          section.boolean(key, *member);
        } else if constexpr (std::is_same_v<T, std::string>) {
          section.text(key, *member);
        } else if constexpr (std::is_same_v<T, EndOfContact>) {
          std::string rule(end_of_contact_name(*member));
          section.text(key, rule);
          try {
            *member = parse_end_of_contact(rule);
          } catch (const InvalidParameter&) {
            throw section.error(key, "must be \"clamped\" or \"overlap\"");
          }
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
          section.numbers(key, *member);
        } else {
          static_assert(std::is_same_v<T, Program>);
          std::string program = program_name(*member);
          section.text(key, program);
          try {
            *member = kProgramNames.parse(program);
          } catch (const InvalidParameter&) {
            throw section.error(key, "must be one of " + kProgramNames.choices());
          }
        }
      },
      value);
}

// Writes a key's value as TOML (numbers through the stream, whose facet or precision the
// caller chose).
void write_value(std::ostream& o, const SceneValue& value) {
  std::visit(
      [&](auto* member) {
        using T = std::remove_pointer_t<decltype(member)>;
        if constexpr (std::is_same_v<T, std::optional<double>> || std::is_same_v<T, std::optional<long>>)
          o << **member;
        else if constexpr (std::is_same_v<T, bool>)
          o << (*member ? "true" : "false");
        else if constexpr (std::is_same_v<T, std::string>)
          o << '"' << *member << '"';
        else if constexpr (std::is_same_v<T, EndOfContact>)
          o << '"' << end_of_contact_name(*member) << '"';
        else if constexpr (std::is_same_v<T, Program>)
          o << '"' << program_name(*member) << '"';
        else if constexpr (std::is_same_v<T, std::vector<double>>) {
          o << '[';
          for (std::size_t i = 0; i < member->size(); ++i) o << (i ? ", " : "") << (*member)[i];
          o << ']';
        }
        else
          o << *member;
      },
      value);
}

SceneValue member_of(const Scene& s, const SceneKey& key) { return key.member(const_cast<Scene&>(s)); }

// [motion] table = "FILE.csv": its rows into table_time and table_speed, in the document,
// before the keys are read (the file's name is not kept: the numbers are the scene).
void read_motion_table(toml::table& doc, const std::string& name) {
  toml::table* motion = doc["motion"].as_table();
  if (!motion || !motion->get("table")) return;
  const std::string key = name + ": motion.table";
  const auto file = motion->get("table")->value<std::string>();
  if (!file) throw InvalidParameter(key, "must be a string: the name of a CSV file with columns time_s,speed_m_s");
  if (motion->get("table_time") || motion->get("table_speed"))
    throw InvalidParameter(key, "give the table either as a file or as table_time and table_speed, not both");
  const MotionTable rows = read_motion_table_file(*file);
  toml::array times, speeds;
  for (const double t : rows.time) times.push_back(t);
  for (const double u : rows.speed) speeds.push_back(u);
  motion->erase("table");
  motion->insert("table_time", std::move(times));
  motion->insert("table_speed", std::move(speeds));
}

}  // namespace

MotionTable read_motion_table_file(const std::filesystem::path& file) {
  const std::string text = core::read_input_file(file, "motion table");
  std::istringstream in(text);
  std::string line;
  MotionTable rows;
  bool header = false;
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::string where = file.string() + " line " + std::to_string(number);
    if (!header) {
      if (line != "time_s,speed_m_s") throw InvalidParameter(where, "the header must be time_s,speed_m_s");
      header = true;
      continue;
    }
    const auto comma = line.find(',');
    double t = 0.0, u = 0.0;
    std::size_t used_t = 0, used_u = 0;
    try {
      if (comma == std::string::npos) throw std::invalid_argument("no comma");
      t = std::stod(line.substr(0, comma), &used_t);
      u = std::stod(line.substr(comma + 1), &used_u);
    } catch (const std::exception&) {
      throw InvalidParameter(where, "must be two numbers, time_s,speed_m_s");
    }
    if (used_t != comma || used_u != line.size() - comma - 1) throw InvalidParameter(where, "must be two numbers, time_s,speed_m_s");
    rows.time.push_back(t);
    rows.speed.push_back(u);
  }
  if (!header) throw InvalidParameter(file.string(), "is empty: a motion table needs the header time_s,speed_m_s and its rows");
  return rows;
}

std::string SceneKey::path() const { return section[0] == '\0' ? std::string(name) : std::string(section) + "." + name; }

std::string program_name(Program program) { return std::string(kProgramNames.name(program)); }

namespace {
// The table program's rows: at least two, times finite, >= 0 and rising, speeds finite and
// > 0 (the intruder must reach its end), and some change of speed.
void validate_table(const MotionSpec& m) {
  const auto& t = m.table_time;
  const auto& u = m.table_speed;
  if (t.size() != u.size()) throw InvalidParameter("motion.table_speed", "must have as many rows as motion.table_time");
  if (t.size() < 2) throw InvalidParameter("motion.table_time", "a table program needs at least two rows");
  for (std::size_t k = 0; k < t.size(); ++k) {
    const std::string row = " (row " + std::to_string(k + 1) + ")";
    if (!std::isfinite(t[k]) || t[k] < 0.0) throw InvalidParameter("motion.table_time", "must be finite and >= 0" + row);
    if (k > 0 && !(t[k] > t[k - 1])) throw InvalidParameter("motion.table_time", "must rise from row to row" + row);
    if (!std::isfinite(u[k]) || !(u[k] > 0.0)) throw InvalidParameter("motion.table_speed", "must be finite and > 0: the intruder must not stop" + row);
  }
  if (std::all_of(u.begin(), u.end(), [&](double v) { return v == u.front(); }))
    throw InvalidParameter("motion.table_speed", "one speed throughout: that is the constant program");
}
}  // namespace

void Scene::validate() const {
  for (const SceneKey& key : scene_keys())
    if (key.check) key.check(*this, key.path());
  // What one key's range cannot say: keys that depend on each other.
  if (container.length < 4.0 * grains.diameter)
    throw InvalidParameter("container.length", "must hold at least a few grains (>= 4 d)");
  if (dimension == 2 && container.width)
    throw InvalidParameter("container.width", "is for 3D scenes only (dimension = 3)");
  if (dimension == 3) {
    if (!container.width) throw InvalidParameter("container.width", "a 3D scene needs the box's width W across the motion");
    // A cylinder spans the width, which need only hold a few grains; a sphere needs room to pass.
    if (intruder.shape == "cylinder" && *container.width < 4.0 * grains.diameter)
      throw InvalidParameter("container.width", "must hold at least a few grains (>= 4 d) beside a cylinder across it");
    if (intruder.shape != "cylinder" && *container.width < intruder.diameter + 2.0 * grains.diameter)
      throw InvalidParameter("container.width", "must exceed the sphere's diameter by at least two grains");
    // Spheres fill at most 0.74 of a volume.
    if (grains.surface_fraction > 0.74)
      throw InvalidParameter("grains.surface_fraction", "is a volume fraction in 3D: must be <= 0.74 (a random packing: ~0.6)");
    if (bed.packing > 0.74)
      throw InvalidParameter("bed.packing", "is a volume fraction in 3D: must be <= 0.74 (a random packing: ~0.6)");
    if (intruder.shape == "cylinder" && container.sides != "periodic")
      throw InvalidParameter("intruder.shape", "a cylinder spans a periodic width: container.sides = \"periodic\"");
    // LAMMPS pours a 3D bed itself (lammps/pour3d): dem/'s ways of settling do not reach it.
    if (bed.tile_width) throw InvalidParameter("bed.tile_width", "is dem/'s bed preparation, in 2D only");
    if (bed.settle_damping) throw InvalidParameter("bed.settle_damping", "is dem/'s bed preparation, in 2D only");
  }
  if (intruder.diameter >= container.length / 2)
    throw InvalidParameter("intruder.diameter", "must be smaller than half the container");
  if (intruder.x0 - intruder.diameter / 2 < 0.0 || intruder.x0 + intruder.diameter / 2 > container.length)
    throw InvalidParameter("intruder.x0", "the intruder must lie inside the container");
  if (intruder.depth.has_value() == intruder.y0.has_value())
    throw InvalidParameter("intruder.depth", "give exactly one of intruder.depth and intruder.y0");
  if (intruder.y0 && *intruder.y0 < intruder.diameter / 2)
    throw InvalidParameter("intruder.y0", "the intruder must lie above the floor");
  const auto& m = motion;
  if (m.program == Program::constant) core::require_positive_finite(m.speed, "motion.speed");
  if (m.program == Program::ramp || m.program == Program::step) {
    if (m.initial_speed == m.final_speed) throw InvalidParameter("motion.final_speed", "must differ from motion.initial_speed");
    if (m.initial_speed == 0.0) throw InvalidParameter("motion.initial_speed", "must be > 0: the intruder must reach the ramp");
  }
  if (m.program == Program::ramp) core::require_positive_finite(m.acceleration, "motion.acceleration");
  if (m.program == Program::step && !(m.final_speed > 0.0))
    throw InvalidParameter("motion.final_speed", "must be > 0 after a step: the intruder must reach its end");
  if (m.program == Program::sine) {
    core::require_positive_finite(m.speed, "motion.speed");
    core::require_positive_finite(m.frequency, "motion.frequency");
    if (!(m.amplitude >= 0.0 && m.amplitude < m.speed))
      throw InvalidParameter("motion.amplitude", "must lie in [0, motion.speed): the intruder must not stop or back away");
    if (!(m.sine_start >= 0.0 && std::isfinite(m.sine_start))) throw InvalidParameter("motion.sine_start", "must be finite and >= 0");
  }
  if (m.program == Program::table) validate_table(m);
  if (m.end * container.length <= intruder.x0)
    throw InvalidParameter("motion.end", "must be a fraction of L beyond intruder.x0 and <= 1");
  if (m.end * container.length + intruder.diameter / 2 > container.length)
    throw InvalidParameter("motion.end", "the intruder would pass through the far wall");
  if (m.program == Program::ramp) {
    // The ramp must fit in the container.
    const double travel = m.end * container.length - intruder.x0;
    const double tau = m.ramp_duration();
    const double needed = m.initial_speed * m.ramp_start + 0.5 * (m.initial_speed + m.final_speed) * tau;
    if (needed > travel)
      throw InvalidParameter("motion.acceleration", "the velocity program needs " + core::significant(needed) +
                                                        " m before the ramp ends but the intruder travels only " +
                                                        core::significant(travel) +
                                                        " m: lengthen container.length or shorten motion.ramp_start");
  }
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
  read_motion_table(doc, name);
  Scene s;
  Section top(&doc, "", name);
  const auto keys = scene_keys();
  std::set<std::string> sections;
  for (const SceneKey& k : keys)
    if (k.section[0] != '\0') sections.insert(k.section);
  for (const std::string& section : sections) {
    const toml::node* node = doc.get(section);
    if (node && !node->is_table()) throw top.error(section, "must be a table [" + section + "]");
  }
  // Giving intruder.y0 replaces the default depth (a scene gives one of the two).
  if (const toml::node* intruder = doc.get("intruder"); intruder && intruder->is_table() && intruder->as_table()->get("y0"))
    s.intruder.depth.reset();
  for (std::size_t i = 0; i < keys.size();) {
    const char* section_name = keys[i].section;
    const toml::node* node = section_name[0] == '\0' ? nullptr : doc.get(section_name);
    Section section = section_name[0] == '\0' ? Section(&doc, "", name)
                                              : Section(node ? node->as_table() : nullptr, std::string(section_name) + ".", name);
    for (; i < keys.size() && std::string_view(keys[i].section) == section_name; ++i) read_value(section, keys[i].name, keys[i].member(s));
    if (section_name[0] != '\0') section.finish();
  }
  for (const auto& [key, value] : doc) {
    (void)value;
    const std::string k(key.str());
    const bool top_key = std::any_of(keys.begin(), keys.end(), [&](const SceneKey& e) { return e.section[0] == '\0' && k == e.name; });
    if (!top_key && !sections.count(k)) throw top.error(k, "unknown key");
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
  const char* section = "";
  for (const SceneKey& key : scene_keys()) {
    if (key.written && !key.written(s)) continue;
    if (std::string_view(key.section) != section) {
      section = key.section;
      o << "\n[" << section << "]\n";
    }
    o << key.name << " = ";
    write_value(o, member_of(s, key));
    o << "\n";
  }
  return o.str();
}

Derived derive(const Scene& s) {
  Derived d{};
  const double diameter = s.grains.diameter;
  // Disks: the paper's k = E sqrt(d) / 2; spheres: Hertz's for a pair of mean spheres.
  d.stiffness = s.dimension == 3 ? hertz_sphere_stiffness(s.grains.youngs_modulus, s.grains.poisson_ratio, diameter, diameter)
                                 : hertz_stiffness(s.grains.youngs_modulus, diameter);
  // rho = 2 phi rho_g / 3  =>  rho_g = 3 rho / (2 phi);  rho_g = 6.5 m / (pi d^3)  =>  m (theory/paper.hpp says
  // where the 6.5 comes from, and why it is not 6).
  const double p = s.grains.polydispersity;
  if (s.dimension == 3) {
    // Spheres: rho = phi rho_g, rho_g = m / <V>, <V> = pi <d^3> / 6 = pi d^3 (1 + p^2) / 6.
    const double mean_volume = std::numbers::pi * diameter * diameter * diameter * (1.0 + p * p) / 6.0;
    d.grain_density = s.grains.mass ? *s.grains.mass / mean_volume : s.grains.bulk_density / s.grains.surface_fraction;
    d.grain_mass = s.grains.mass ? *s.grains.mass : d.grain_density * mean_volume;
    d.nominal_density = s.grains.surface_fraction * d.grain_density;
  } else if (s.grains.mass) {
    d.grain_mass = *s.grains.mass;
    d.grain_density = theory::paper::kGrainDensityFactor * d.grain_mass / (std::numbers::pi * diameter * diameter * diameter);
  } else {
    d.grain_density = 3.0 * s.grains.bulk_density / (2.0 * s.grains.surface_fraction);
    d.grain_mass = std::numbers::pi * diameter * diameter * diameter * d.grain_density / theory::paper::kGrainDensityFactor;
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

namespace {
bool cylinder_across_width(const Scene& s) { return s.dimension == 3 && s.intruder.shape == "cylinder"; }
}  // namespace

std::vector<double> grain_masses(const Scene& s, const std::vector<double>& radii) {
  if (s.grains.equal != "density") return {};
  // <d^n> of diameters uniform in [(1 - p) d, (1 + p) d]: d^2 (1 + p^2 / 3), d^3 (1 + p^2).
  const double p = s.grains.polydispersity, r = 0.5 * s.grains.diameter;
  const bool spheres = s.dimension == 3;
  const double mean_power = spheres ? r * r * r * (1.0 + p * p) : r * r * (1.0 + p * p / 3.0);
  const double m = derive(s).grain_mass;
  std::vector<double> masses;
  masses.reserve(radii.size());
  for (double ri : radii) masses.push_back(m * (spheres ? ri * ri * ri : ri * ri) / mean_power);
  return masses;
}

double intruder_volume(const Scene& s) {
  const double D = s.intruder.diameter;
  if (cylinder_across_width(s)) return std::numbers::pi * D * D * s.container.width.value_or(0.0) / 4.0;
  return s.dimension == 3 ? std::numbers::pi * D * D * D / 6.0 : std::numbers::pi * D * D * s.grains.diameter / 4.0;
}

double force_scale_width(const Scene& s) {
  if (cylinder_across_width(s)) return s.container.width.value_or(0.0);
  return s.dimension == 3 ? s.intruder.diameter : s.grains.diameter;
}

double force_scale(const Scene& s, double density, double depth) {
  theory::Layer layer;
  layer.grain_diameter = force_scale_width(s);
  layer.body_diameter = s.intruder.diameter;
  layer.depth = depth;
  layer.density = density;
  layer.gravity = s.gravity;
  return theory::hydrostatic_force_scale(layer);
}

void preflight(const Scene& scene, const Derived& derived) {
  const MotionSpec& m = scene.motion;
  const double top_speed = model::top_speed(m);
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

}  // namespace addedmass::model
