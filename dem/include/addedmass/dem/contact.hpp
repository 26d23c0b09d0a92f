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
// One law, every caller: the engine's pass (on SIMD lanes and on one double), the
// calibration of lambda (the same law in units where k = m_eff = 1), the two-grain
// collision and the LAMMPS deck (its coefficient text) all evaluate NormalLaw; none writes
// the formula again. The end-of-contact rule is a policy type, so a pass instantiated for
// one rule carries no test of it; NormalContact::dispatch picks the instantiation once.
#include <string>
#include <string_view>

namespace addedmass::dem {

// The lane arithmetic the law is evaluated with (one double, or the engine's SIMD vector):
// defined in dem's own sources only (dem/src/detail/lanes.hpp), so the law's fused
// arithmetic is compiled with dem's flags alone.
template <class V>
struct LaneOps;

// What happens at the end of a contact, when the damping would make f negative.
enum class EndOfContact {
  clamped,  // f = max(0, ...): no attraction; the grains part when f reaches zero
  overlap,  // the law holds until z = 0, attraction included
};
std::string_view end_of_contact_name(EndOfContact rule);
EndOfContact parse_end_of_contact(std::string_view name);  // throws InvalidParameter("rule")

// The rules as policies.
struct ClampedEnd {
  static constexpr EndOfContact rule = EndOfContact::clamped;
  template <class V>
  [[gnu::always_inline]] static V apply(const V& f) {
    return LaneOps<V>::max(f, V(0.0));
  }
};
struct OverlapEnd {
  static constexpr EndOfContact rule = EndOfContact::overlap;
  template <class V>
  [[gnu::always_inline]] static V apply(const V& f) {
    return f;
  }
};

// Elastic part: k z^(3/2), k [N / m^(3/2)].
struct HertzElastic {
  double stiffness;
};

// Damping part: lambda dz/dt, lambda [N s / m].
struct ViscousDamping {
  double coefficient;
};

// The law for one rule, evaluated on a lane type V (double, or a SIMD vector).
template <class End>
struct NormalLaw {
  HertzElastic elastic;
  ViscousDamping damping;
  static constexpr EndOfContact rule = End::rule;

  // k z^(3/2) + lambda dz/dt before the rule (its sign ends a clamped contact), from the
  // overlap, its root and its rate. The two parts are summed in one fused rounding, which
  // is why they are one expression and not two sub-models added.
  template <class V>
  [[gnu::always_inline]] V unclamped(const V& overlap, const V& root_overlap, const V& overlap_rate) const {
    using Ops = LaneOps<V>;
    return Ops::fma(V(elastic.stiffness) * overlap, root_overlap, V(damping.coefficient) * overlap_rate);
  }
  // The force along the normal (positive: repulsive) for an overlap z > 0.
  template <class V>
  [[gnu::always_inline]] V operator()(const V& overlap, const V& root_overlap, const V& overlap_rate) const {
    return End::apply(unclamped(overlap, root_overlap, overlap_rate));
  }
  // The same where `touching`, exactly zero elsewhere (whatever z and its root are there,
  // NaN included: the select, not the rule, decides).
  template <class V>
  [[gnu::always_inline]] V operator()(const typename LaneOps<V>::Mask& touching, const V& overlap, const V& root_overlap, const V& overlap_rate) const {
    return LaneOps<V>::select(touching, (*this)(overlap, root_overlap, overlap_rate), V(0.0));
  }
};

// (Always inlined: the engine's pass calls the law once per neighbour slot, and a call
// would pass its SIMD arguments through memory.)

// A law's parameters as a value (what scenes and configs hold), and the one place the
// rule is turned into a type.
struct NormalContact {
  HertzElastic elastic;
  ViscousDamping damping;
  EndOfContact rule = EndOfContact::clamped;

  // Calls f(NormalLaw<ClampedEnd>) or f(NormalLaw<OverlapEnd>).
  template <class F>
  decltype(auto) dispatch(F&& f) const {
    if (rule == EndOfContact::clamped) return f(NormalLaw<ClampedEnd>{elastic, damping});
    return f(NormalLaw<OverlapEnd>{elastic, damping});
  }
  // The force along the normal for an overlap z > 0 and its rate dz/dt (one double), by
  // the engine's own arithmetic.
  double force(double overlap, double overlap_rate) const;
  // The law as LAMMPS's pair_coeff and fix wall/gran take it for a pair of effective
  // radius R_eff: LAMMPS's Hertz force is k_N sqrt(R_eff) z^(3/2), so the paper's single k
  // is k_N = k / sqrt(R_eff); `damping velocity` is a constant lambda; `limit_damping` is
  // the clamped rule; no tangential force.
  std::string lammps_coefficients(double effective_radius) const;
};

// k = E sqrt(d) / 2: one stiffness for every pair, from the mean diameter (Sec. II).
double hertz_stiffness(double youngs_modulus, double grain_diameter);

// The Hertz contact time of an undamped collision at impact speed v:
//   t_c = 2 (5/4)^(2/5) (2/5) sqrt(pi) Gamma(2/5) / Gamma(9/10) (m_eff / k)^(2/5) v^(-1/5),
// whose prefactor is 3.2181 (the half-period of z'' = -z^(3/2) from z' = 1; Landau and
// Lifshitz, Theory of Elasticity, Sec. 9; tests/dem/collision_test.cpp checks it). The
// scenes' step t_c / step_factor has always been defined with 3.218, so the constant stays
// at four digits: a fifth would move every run's step in its last bits.
inline constexpr double kHertzContactTimePrefactor = 3.218;
double hertz_contact_time(double effective_mass, double stiffness, double speed);

}  // namespace addedmass::dem
