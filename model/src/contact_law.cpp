#include "addedmass/model/contact_law.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "addedmass/core/enum_names.hpp"
#include "addedmass/core/error.hpp"

namespace addedmass::model {

namespace {
constexpr core::EnumNames<EndOfContact, 2> kRuleNames{"rule", {{{EndOfContact::clamped, "clamped"}, {EndOfContact::overlap, "overlap"}}}};
}  // namespace

std::string_view end_of_contact_name(EndOfContact rule) { return kRuleNames.name(rule); }
EndOfContact parse_end_of_contact(std::string_view name) { return kRuleNames.parse(name); }

// std::fma whatever the build's flags: one rounding, the value an FMA engine computes.
double NormalContact::unclamped(double overlap, double root_overlap, double overlap_rate) const {
  return std::fma(elastic.stiffness * overlap, root_overlap, damping.coefficient * overlap_rate);
}

double NormalContact::force(double overlap, double overlap_rate) const {
  const double f = unclamped(overlap, std::sqrt(overlap), overlap_rate);
  return rule == EndOfContact::clamped ? std::max(f, 0.0) : f;
}

double hertz_stiffness(double youngs_modulus, double grain_diameter) {
  core::require_positive_finite(youngs_modulus, "youngs_modulus");
  core::require_positive_finite(grain_diameter, "diameter");
  return youngs_modulus * std::sqrt(grain_diameter) / 2.0;
}

double hertz_sphere_stiffness(double youngs_modulus, double poisson_ratio, double diameter_i, double diameter_j) {
  core::require_positive_finite(youngs_modulus, "youngs_modulus");
  if (!(poisson_ratio >= 0.0 && poisson_ratio < 0.5)) throw core::InvalidParameter("poisson_ratio", "must be in [0, 0.5)");
  core::require_positive_finite(diameter_i, "diameter");
  if (!(diameter_j > 0.0)) throw core::InvalidParameter("diameter", "must be positive (infinity for a wall)");
  const double effective_modulus = youngs_modulus / (2.0 * (1.0 - poisson_ratio * poisson_ratio));
  const double effective_radius = std::isinf(diameter_j) ? 0.5 * diameter_i : diameter_i * diameter_j / (2.0 * (diameter_i + diameter_j));
  return 4.0 / 3.0 * effective_modulus * std::sqrt(effective_radius);
}

double hertz_contact_time(double effective_mass, double stiffness, double speed) {
  return kHertzContactTimePrefactor * std::pow(effective_mass / stiffness, 0.4) * std::pow(speed, -0.2);
}

}  // namespace addedmass::model
