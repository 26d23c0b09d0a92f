#pragma once
// The normal contact law of Sec. II of the paper: Hertzian elasticity with viscous
// damping, no tangential force.
//
//   f = k z^(3/2) + lambda dz/dt,   z = (d_i + d_j)/2 - r_ij the overlap, k = E sqrt(d) / 2.
//
// The paper prints "- lambda dz/dt"; with f the repulsive force that term would feed
// energy into every collision (its power is +lambda (dz/dt)^2), so the dissipative sign is
// meant: the damping resists approach and separation alike.
//
// This header holds the law's parameters and its value on one double, fused as
// fma(k z, sqrt(z), lambda dz/dt) in one rounding on every build: what the calibration of
// lambda and the tests use. The engine evaluates the same expression on its SIMD lanes in
// its own translation units (dem/contact.hpp); built with FMA, its bits are these.
#include <string_view>

namespace addedmass::model {

// What happens at the end of a contact, when the damping would make f negative.
enum class EndOfContact {
  clamped,  // f = max(0, ...): no attraction; the grains part when f reaches zero
  overlap,  // the law holds until z = 0, attraction included
};
std::string_view end_of_contact_name(EndOfContact rule);
EndOfContact parse_end_of_contact(std::string_view name);  // throws InvalidParameter("rule")

// Elastic part: k z^(3/2), k [N / m^(3/2)].
struct HertzElastic {
  double stiffness;
};

// Damping part: lambda dz/dt, lambda [N s / m].
struct ViscousDamping {
  double coefficient;
};

// A law's parameters as a value (what scenes, configs and decks hold).
struct NormalContact {
  HertzElastic elastic;
  ViscousDamping damping;
  EndOfContact rule = EndOfContact::clamped;

  // k z^(3/2) + lambda dz/dt before the rule, from the overlap z >= 0, its root and its rate.
  double unclamped(double overlap, double root_overlap, double overlap_rate) const;
  // The force along the normal (positive: repulsive) for an overlap z > 0 and its rate dz/dt,
  // the rule applied.
  double force(double overlap, double overlap_rate) const;
};

// k = E sqrt(d) / 2: one stiffness for every pair, from the mean diameter (Sec. II).
double hertz_stiffness(double youngs_modulus, double grain_diameter);

// Spheres in 3D: Hertz's law for two elastic spheres of diameters d_i, d_j of one material,
//   k = (4/3) E* sqrt(R*),   E* = E / (2 (1 - nu^2)),   R* = d_i d_j / (2 (d_i + d_j)),
// so k = E sqrt(d) / (3 (1 - nu^2)) for a pair of equal spheres (against the paper's disks'
// E sqrt(d) / 2, a convention of the 2D law); a sphere on a flat wall is d_j -> infinity,
// R* = d_i / 2 (Johnson, Contact Mechanics, Sec. 4.2). Throws InvalidParameter naming
// youngs_modulus, poisson_ratio (outside [0, 0.5)) or diameter.
double hertz_sphere_stiffness(double youngs_modulus, double poisson_ratio, double diameter_i, double diameter_j);

// The Hertz contact time of an undamped collision at impact speed v:
//   t_c = 2 (5/4)^(2/5) (2/5) sqrt(pi) Gamma(2/5) / Gamma(9/10) (m_eff / k)^(2/5) v^(-1/5),
// whose prefactor is 3.2181 (the half-period of z'' = -z^(3/2) from z' = 1; Landau and
// Lifshitz, Theory of Elasticity, Sec. 9; tests/dem/collision_test.cpp checks it). The
// scenes' step t_c / step_factor has always been defined with 3.218, so the constant stays
// at four digits: a fifth would move every run's step in its last bits.
inline constexpr double kHertzContactTimePrefactor = 3.218;
double hertz_contact_time(double effective_mass, double stiffness, double speed);

}  // namespace addedmass::model
