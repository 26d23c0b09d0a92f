#pragma once
// The normal contact law of Sec. II of the paper: Hertzian elasticity with viscous
// damping, no tangential force.
//
//   f = k z^(3/2) + lambda dz/dt,   z = (d_i + d_j)/2 - r_ij the overlap, k = E sqrt(d) / 2.
//
// The paper prints "- lambda dz/dt"; with f the repulsive force that term would feed
// energy into every collision (its power is +lambda (dz/dt)^2), so the dissipative sign is
// meant: the damping resists approach and separation alike.
#include <cmath>
#include <string_view>

namespace addedmass::dem {

// What happens at the end of a contact, when the damping would make f negative.
enum class EndOfContact {
  clamped,  // f = max(0, ...): no attraction; the grains part when f reaches zero
  overlap,  // the law holds until z = 0, attraction included
};
std::string_view end_of_contact_name(EndOfContact rule);
EndOfContact parse_end_of_contact(std::string_view name);  // throws InvalidParameter("rule")

// Elastic part: k z^(3/2).
struct HertzElastic {
  double stiffness;  // k [N / m^(3/2)]
  double operator()(double overlap) const { return stiffness * overlap * std::sqrt(overlap); }
};

// Damping part: lambda dz/dt.
struct ViscousDamping {
  double coefficient;  // lambda [N s / m]
  double operator()(double overlap_rate) const { return coefficient * overlap_rate; }
};

struct NormalContact {
  HertzElastic elastic;
  ViscousDamping damping;
  EndOfContact rule = EndOfContact::clamped;
  // The force along the normal (positive: repulsive) for an overlap z > 0 and dz/dt.
  double force(double overlap, double overlap_rate) const {
    const double f = elastic(overlap) + damping(overlap_rate);
    return rule == EndOfContact::clamped ? std::max(f, 0.0) : f;
  }
};

// k = E sqrt(d) / 2: one stiffness for every pair, from the mean diameter (paper).
double hertz_stiffness(double youngs_modulus, double grain_diameter);

// The Hertz contact time at impact speed v: t_c = 3.218 (m_eff / k)^(2/5) v^(-1/5).
double hertz_contact_time(double effective_mass, double stiffness, double speed);

}  // namespace addedmass::dem
