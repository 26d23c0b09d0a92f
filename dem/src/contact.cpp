#include "addedmass/dem/contact.hpp"

#include <cmath>

#include "detail/lanes.hpp"

#include "addedmass/core/error.hpp"
#include "addedmass/core/format.hpp"

namespace addedmass::dem {

std::string_view end_of_contact_name(EndOfContact rule) {
  return rule == EndOfContact::clamped ? "clamped" : "overlap";
}

EndOfContact parse_end_of_contact(std::string_view name) {
  if (name == "clamped") return EndOfContact::clamped;
  if (name == "overlap") return EndOfContact::overlap;
  throw core::InvalidParameter("rule", "must be \"clamped\" or \"overlap\", got \"" + std::string(name) + "\"");
}

double hertz_stiffness(double youngs_modulus, double grain_diameter) {
  core::require_positive_finite(youngs_modulus, "youngs_modulus");
  core::require_positive_finite(grain_diameter, "diameter");
  return youngs_modulus * std::sqrt(grain_diameter) / 2.0;
}

double hertz_contact_time(double effective_mass, double stiffness, double speed) {
  return kHertzContactTimePrefactor * std::pow(effective_mass / stiffness, 0.4) * std::pow(speed, -0.2);
}

double NormalContact::force(double overlap, double overlap_rate) const {
  return dispatch([&](const auto& law) { return law(overlap, std::sqrt(overlap), overlap_rate); });
}

std::string NormalContact::lammps_coefficients(double effective_radius) const {
  core::require_positive_finite(effective_radius, "effective_radius");
  return "hertz " + core::shortest(elastic.stiffness / std::sqrt(effective_radius)) + " " + core::shortest(damping.coefficient) +
         " tangential linear_nohistory 0 0 damping velocity" + (rule == EndOfContact::clamped ? " limit_damping" : "");
}

}  // namespace addedmass::dem
