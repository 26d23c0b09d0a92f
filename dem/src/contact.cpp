#include "addedmass/dem/contact.hpp"

#include "addedmass/theory/error.hpp"

namespace addedmass::dem {

std::string_view end_of_contact_name(EndOfContact rule) {
  return rule == EndOfContact::clamped ? "clamped" : "overlap";
}

EndOfContact parse_end_of_contact(std::string_view name) {
  if (name == "clamped") return EndOfContact::clamped;
  if (name == "overlap") return EndOfContact::overlap;
  throw theory::InvalidParameter("rule", "must be \"clamped\" or \"overlap\", got \"" + std::string(name) + "\"");
}

double hertz_stiffness(double youngs_modulus, double grain_diameter) {
  theory::require_positive_finite(youngs_modulus, "youngs_modulus");
  theory::require_positive_finite(grain_diameter, "diameter");
  return youngs_modulus * std::sqrt(grain_diameter) / 2.0;
}

double hertz_contact_time(double effective_mass, double stiffness, double speed) {
  return 3.218 * std::pow(effective_mass / stiffness, 0.4) * std::pow(speed, -0.2);
}

}  // namespace addedmass::dem
