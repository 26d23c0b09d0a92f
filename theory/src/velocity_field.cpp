#include "addedmass/core/enum_names.hpp"
#include "addedmass/theory/velocity_field.hpp"

#include <gsl/gsl_interp.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <toml++/toml.h>

#include "addedmass/core/error.hpp"
#include "addedmass/core/format.hpp"

namespace addedmass::theory {

RadialAmplitudes VelocityField::polynomial_factors(double t) const {
  const RadialAmplitudes a = amplitudes(t);
  const double grow = std::exp(t);
  return {a.radial * grow, a.azimuthal * grow};
}

namespace {

// ---- exponential field -------------------------------------------------------------
// In t = (r - R)/lambda, with b = R/lambda = 1/q:
//   2D: A_r = e^-t, A_theta = (b + t - 1) e^-t
//   3D: A_r = e^-t, A_theta = ((b + t)/2 - 1) e^-t
class ExponentialField final : public VelocityField {
 public:
  ExponentialField(double alpha, int dimension)
      : dimension_(dimension), q_(2.0 * alpha), b_(1.0 / q_) {}
  std::string name() const override { return "exponential"; }
  int dimension() const override { return dimension_; }
  double length_over_radius() const override { return q_; }
  std::optional<int> exponential_polynomial_degree() const override { return 1; }
  RadialAmplitudes polynomial_factors(double t) const override {
    const double azimuthal = dimension_ == 2 ? (b_ - 1.0) + t : 0.5 * (b_ + t) - 1.0;
    return {1.0, azimuthal};
  }
  RadialAmplitudes amplitudes(double t) const override {
    const double decay = std::exp(-t);
    if (decay == 0.0) return {0.0, 0.0};  // beyond underflow; keeps t ~ 1e300 from giving inf*0
    const RadialAmplitudes p = polynomial_factors(t);
    return {decay, p.azimuthal * decay};
  }

 private:
  int dimension_;
  double q_;
  double b_;
};

// ---- potential flow ----------------------------------------------------------------
// l = R, so r/R = 1 + t.
class PotentialField final : public VelocityField {
 public:
  explicit PotentialField(int dimension) : dimension_(dimension) {}
  std::string name() const override { return "potential"; }
  int dimension() const override { return dimension_; }
  double length_over_radius() const override { return 1.0; }
  RadialAmplitudes amplitudes(double t) const override {
    const double inverse = 1.0 / (1.0 + t);
    if (dimension_ == 2) {
      const double a = inverse * inverse;
      return {a, a};
    }
    const double a = inverse * inverse * inverse;
    return {a, 0.5 * a};
  }

 private:
  int dimension_;
};

// ---- tabulated field ---------------------------------------------------------------
const gsl_interp_type* gsl_type(FieldTable::Interpolation kind) {
  switch (kind) {
    case FieldTable::Interpolation::linear: return gsl_interp_linear;
    case FieldTable::Interpolation::cspline: return gsl_interp_cspline;
    case FieldTable::Interpolation::akima: return gsl_interp_akima;
    case FieldTable::Interpolation::steffen: return gsl_interp_steffen;
  }
  return gsl_interp_linear;
}

struct InterpDeleter {
  void operator()(gsl_interp* p) const { gsl_interp_free(p); }
};
using InterpPtr = std::unique_ptr<gsl_interp, InterpDeleter>;

class TabulatedField final : public VelocityField {
 public:
  explicit TabulatedField(FieldTable table) : table_(std::move(table)) {
    table_.validate();
    const std::size_t n = table_.radius_over_diameter.size();
    radial_.reset(gsl_interp_alloc(gsl_type(table_.interpolation), n));
    azimuthal_.reset(gsl_interp_alloc(gsl_type(table_.interpolation), n));
    gsl_interp_init(radial_.get(), table_.radius_over_diameter.data(), table_.radial.data(), n);
    gsl_interp_init(azimuthal_.get(), table_.radius_over_diameter.data(),
                    table_.azimuthal.data(), n);
    // The field's length l: the tail's own length for an exponential tail, R for a power
    // tail (as for potential flow), the table's extent for a field that stops.
    const double first = table_.radius_over_diameter.front();
    const double last = table_.radius_over_diameter.back();
    switch (table_.tail) {
      case FieldTable::Tail::exponential: length_over_diameter_ = table_.tail_length_over_diameter; break;
      case FieldTable::Tail::power: length_over_diameter_ = 0.5; break;
      case FieldTable::Tail::zero: length_over_diameter_ = last - 0.5; break;
    }
    t_first_ = (first - 0.5) / length_over_diameter_;
    t_last_ = (last - 0.5) / length_over_diameter_;
  }
  std::string name() const override { return "table"; }
  int dimension() const override { return table_.dimension; }
  double length_over_radius() const override { return 2.0 * length_over_diameter_; }
  // Every knot: the interpolant's derivatives jump there, and between knots it is a
  // polynomial that a fixed rule integrates exactly.
  std::vector<double> breakpoints() const override {
    std::vector<double> points;
    for (double x : table_.radius_over_diameter) {
      const double t = (x - 0.5) / length_over_diameter_;
      if (t > 0.0) points.push_back(t);
    }
    return points;
  }
  std::optional<int> piecewise_polynomial_degree() const override {
    return table_.interpolation == FieldTable::Interpolation::linear ? 1 : 3;
  }
  RadialAmplitudes amplitudes(double t) const override {
    const auto& r = table_.radius_over_diameter;
    const double x = 0.5 + t * length_over_diameter_;  // r/D
    if (t <= t_first_) return {table_.radial.front(), table_.azimuthal.front()};
    if (t < t_last_) {
      return {gsl_interp_eval(radial_.get(), r.data(), table_.radial.data(), x, nullptr),
              gsl_interp_eval(azimuthal_.get(), r.data(), table_.azimuthal.data(), x, nullptr)};
    }
    double factor = 0.0;
    switch (table_.tail) {
      case FieldTable::Tail::zero: factor = t == t_last_ ? 1.0 : 0.0; break;
      case FieldTable::Tail::exponential: factor = std::exp(-(t - t_last_)); break;
      case FieldTable::Tail::power: factor = std::pow(r.back() / x, table_.tail_exponent); break;
    }
    if (!(factor > 0.0)) return {0.0, 0.0};
    return {table_.radial.back() * factor, table_.azimuthal.back() * factor};
  }

 private:
  FieldTable table_;
  InterpPtr radial_;
  InterpPtr azimuthal_;
  double length_over_diameter_ = 1.0;
  double t_first_ = 0.0;
  double t_last_ = 1.0;
};

constexpr core::EnumNames<FieldTable::Interpolation, 4> kInterpolationNames{"interpolation",
                                                                            {{{FieldTable::Interpolation::linear, "linear"},
                                                                              {FieldTable::Interpolation::cspline, "cspline"},
                                                                              {FieldTable::Interpolation::akima, "akima"},
                                                                              {FieldTable::Interpolation::steffen, "steffen"}}}};
constexpr core::EnumNames<FieldTable::Tail, 3> kTailNames{
    "tail.kind", {{{FieldTable::Tail::zero, "zero"}, {FieldTable::Tail::exponential, "exponential"}, {FieldTable::Tail::power, "power"}}}};
std::string_view interpolation_name(FieldTable::Interpolation kind) { return kInterpolationNames.name(kind); }
std::string_view tail_name(FieldTable::Tail tail) { return kTailNames.name(tail); }

}  // namespace

void FieldTable::validate() const {
  core::require_dimension(dimension, "dimension");
  const std::size_t n = radius_over_diameter.size();
  if (radial.size() != n || azimuthal.size() != n)
    throw core::InvalidParameter("A_r", "r_over_D, A_r and A_theta must have the same length (" +
                                      std::to_string(n) + ", " + std::to_string(radial.size()) +
                                      ", " + std::to_string(azimuthal.size()) + ")");
  const unsigned min_size = gsl_interp_type_min_size(gsl_type(interpolation));
  if (n < min_size)
    throw core::InvalidParameter("r_over_D", std::string(interpolation_name(interpolation)) +
                                           " interpolation needs at least " +
                                           std::to_string(min_size) + " samples, got " +
                                           std::to_string(n));
  for (std::size_t i = 0; i < n; ++i) {
    // (built by append: GCC 12 misreports "[" + std::string as overlapping memcpy)
    std::string at = "[";
    at.append(std::to_string(i)).append("]");
    if (!std::isfinite(radius_over_diameter[i]))
      throw core::InvalidParameter("r_over_D" + at, "must be finite");
    if (i == 0 && radius_over_diameter[i] < 0.5)
      throw core::InvalidParameter("r_over_D[0]", "must be >= 0.5: the field lives outside the body");
    if (i > 0 && !(radius_over_diameter[i] > radius_over_diameter[i - 1]))
      throw core::InvalidParameter("r_over_D" + at, "must be strictly increasing");
    if (!std::isfinite(radial[i])) throw core::InvalidParameter("A_r" + at, "must be finite");
    if (!std::isfinite(azimuthal[i])) throw core::InvalidParameter("A_theta" + at, "must be finite");
  }
  if (tail == Tail::exponential) core::require_positive_finite(tail_length_over_diameter, "tail.length_over_D");
  if (tail == Tail::power) {
    // The 2D integrand goes as r^(1 - 2n), the 3D one as r^(2 - 2n).
    const double needed = dimension == 2 ? 1.0 : 1.5;
    if (!std::isfinite(tail_exponent) || tail_exponent <= needed)
      throw core::InvalidParameter("tail.exponent", "must exceed " + core::shortest(needed) +
                                                  " for the kinetic energy to be finite");
  }
}

std::unique_ptr<VelocityField> make_exponential_field(double alpha, int dimension) {
  core::require_positive_finite(alpha, "alpha");
  core::require_dimension(dimension);
  return std::make_unique<ExponentialField>(alpha, dimension);
}

std::unique_ptr<VelocityField> make_potential_field(int dimension) {
  core::require_dimension(dimension);
  return std::make_unique<PotentialField>(dimension);
}

std::unique_ptr<VelocityField> make_tabulated_field(FieldTable table) {
  return std::make_unique<TabulatedField>(std::move(table));
}

namespace {

// A field file's refusals name the file and the key: "FILE: tail.kind".
core::InvalidParameter field_error(const std::string& name, const std::string& key, const std::string& why) {
  return core::InvalidParameter(name + ": " + key, why);
}

// An array of numbers under `key`, each element named in a refusal.
std::vector<double> numbers_of(const toml::table& doc, const char* key, const std::string& name) {
  const toml::array* array = doc[key].as_array();
  if (!array) throw field_error(name, key, "missing or not an array");
  std::vector<double> out;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const auto v = (*array)[i].value<double>();
    if (!v) throw field_error(name, std::string(key) + "[" + std::to_string(i) + "]", "not a number");
    out.push_back(*v);
  }
  return out;
}

FieldTable::Interpolation interpolation_of(const toml::table& doc, const std::string& name) {
  const std::string interpolation = doc["interpolation"].value_or(std::string("steffen"));
  for (const auto& kind : kInterpolationNames.all())
    if (kind.name == interpolation) return kind.value;
  throw field_error(name, "interpolation", "unknown '" + interpolation + "' (" + kInterpolationNames.choices() + ")");
}

// The [tail] table: its kind and the one parameter that kind takes.
void read_tail(const toml::table& doc, const std::string& name, FieldTable& table) {
  const toml::table* tail = doc["tail"].as_table();
  if (!tail) throw field_error(name, "tail", "missing table [tail]");
  for (const auto& [key, value] : *tail) {
    (void)value;
    const std::string k(key.str());
    if (k != "kind" && k != "length_over_D" && k != "exponent") throw field_error(name, "tail." + k, "unknown key");
  }
  const std::string kind = (*tail)["kind"].value_or(std::string());
  bool known = false;
  for (const auto& k : kTailNames.all())
    if (k.name == kind) {
      table.tail = k.value;
      known = true;
    }
  if (!known) throw field_error(name, "tail.kind", "must be one of " + kTailNames.choices());
  if (table.tail == FieldTable::Tail::exponential) {
    const auto length = (*tail)["length_over_D"].value<double>();
    if (!length) throw field_error(name, "tail.length_over_D", "missing or not a number");
    table.tail_length_over_diameter = *length;
  } else if (table.tail == FieldTable::Tail::power) {
    const auto exponent = (*tail)["exponent"].value<double>();
    if (!exponent) throw field_error(name, "tail.exponent", "missing or not a number");
    table.tail_exponent = *exponent;
  }
}

// The document, its keys known, its format and version this reader's.
toml::table field_document(std::string_view text, const std::string& name) {
  toml::table doc;
  try {
    doc = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    std::ostringstream out;
    out << e.description() << " (line " << e.source().begin.line << ")";
    throw field_error(name, "toml", out.str());
  }
  static const std::vector<std::string> known = {"format", "version", "dimension", "interpolation",
                                                 "r_over_D", "A_r", "A_theta", "tail"};
  for (const auto& [key, value] : doc) {
    (void)value;
    if (std::find(known.begin(), known.end(), std::string(key.str())) == known.end())
      throw field_error(name, std::string(key.str()), "unknown key");
  }
  if (doc["format"].value_or(std::string()) != "addedmass-field")
    throw field_error(name, "format", "must be \"addedmass-field\"");
  // toml++ converts a float to an integer on request, with undefined behaviour out of
  // range (found by fuzzing): integers are read only from integer nodes.
  if (!doc["version"].is_integer() || doc["version"].value_or(int64_t{0}) != 1) throw field_error(name, "version", "must be 1");
  return doc;
}

}  // namespace

FieldTable parse_field_table(std::string_view text, const std::string& name) {
  const toml::table doc = field_document(text, name);
  FieldTable table;
  const auto dimension = doc["dimension"].is_integer() ? doc["dimension"].value<int64_t>() : std::nullopt;
  if (!dimension) throw field_error(name, "dimension", "missing or not an integer");
  if (*dimension != 2 && *dimension != 3) throw field_error(name, "dimension", "must be 2 or 3");
  table.dimension = static_cast<int>(*dimension);
  table.radius_over_diameter = numbers_of(doc, "r_over_D", name);
  table.radial = numbers_of(doc, "A_r", name);
  table.azimuthal = numbers_of(doc, "A_theta", name);
  table.interpolation = interpolation_of(doc, name);
  read_tail(doc, name, table);
  try {
    table.validate();
  } catch (const core::InvalidParameter& e) {
    throw field_error(name, e.parameter(), e.reason());
  }
  return table;
}

FieldTable read_field_table(const std::filesystem::path& file) {
  return parse_field_table(core::read_input_file(file, "field table"), file.string());
}

std::string format_field_table(const FieldTable& table) {
  table.validate();
  std::ostringstream out;
  out << std::setprecision(17);
  out << "# addedmass tabulated velocity field: u/U = A_r cos(theta) e_r + A_theta sin(theta) e_theta\n"
      << "format = \"addedmass-field\"\nversion = 1\n"
      << "dimension = " << table.dimension << "\n"
      << "interpolation = \"" << interpolation_name(table.interpolation) << "\"\n";
  const auto array = [&](const char* key, const std::vector<double>& v) {
    out << key << " = [";
    for (std::size_t i = 0; i < v.size(); ++i) out << (i ? ", " : "") << v[i];
    out << "]\n";
  };
  array("r_over_D", table.radius_over_diameter);
  array("A_r", table.radial);
  array("A_theta", table.azimuthal);
  out << "\n[tail]\nkind = \"" << tail_name(table.tail) << "\"\n";
  if (table.tail == FieldTable::Tail::exponential)
    out << "length_over_D = " << table.tail_length_over_diameter << "\n";
  if (table.tail == FieldTable::Tail::power) out << "exponent = " << table.tail_exponent << "\n";
  return out.str();
}

FieldTable sample_field(const VelocityField& field, int samples, double extent_over_diameter) {
  if (samples < 2) throw core::InvalidParameter("samples", "must be at least 2");
  core::require_positive_finite(extent_over_diameter, "extent");
  FieldTable table;
  table.dimension = field.dimension();
  const double length_over_diameter = 0.5 * field.length_over_radius();
  for (int i = 0; i < samples; ++i) {
    const double x = 0.5 + extent_over_diameter * i / (samples - 1);
    const RadialAmplitudes a = field.amplitudes((x - 0.5) / length_over_diameter);
    table.radius_over_diameter.push_back(x);
    table.radial.push_back(a.radial);
    table.azimuthal.push_back(a.azimuthal);
  }
  table.tail = FieldTable::Tail::exponential;
  table.tail_length_over_diameter = length_over_diameter;
  return table;
}

}  // namespace addedmass::theory
