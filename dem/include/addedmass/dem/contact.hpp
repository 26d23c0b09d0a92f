#pragma once
// The engine's evaluation of the normal contact law (model/contact_law.hpp), on a lane
// type: one double (the scalar path) or the engine's SIMD vector. The end-of-contact rule
// is a policy type, so a pass instantiated for one rule carries no test of it;
// dispatch_law picks the instantiation once.
#include "addedmass/model/contact_law.hpp"

namespace addedmass::dem {

// The lane arithmetic the law is evaluated with (one double, or the engine's SIMD vector):
// defined in dem's own sources only (dem/src/detail/lanes.hpp), so the law's fused
// arithmetic is compiled with dem's flags alone.
template <class V>
struct LaneOps;

// The rules as policies.
struct ClampedEnd {
  static constexpr model::EndOfContact rule = model::EndOfContact::clamped;
  template <class V>
  [[gnu::always_inline]] static V apply(const V& f) {
    return LaneOps<V>::max(f, V(0.0));
  }
};
struct OverlapEnd {
  static constexpr model::EndOfContact rule = model::EndOfContact::overlap;
  template <class V>
  [[gnu::always_inline]] static V apply(const V& f) {
    return f;
  }
};

// The law for one rule, evaluated on a lane type V (double, or a SIMD vector).
template <class End>
struct NormalLaw {
  model::HertzElastic elastic;
  model::ViscousDamping damping;
  static constexpr model::EndOfContact rule = End::rule;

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

// Calls f(NormalLaw<ClampedEnd>) or f(NormalLaw<OverlapEnd>) for the law's parameters.
template <class F>
decltype(auto) dispatch_law(const model::NormalContact& contact, F&& f) {
  if (contact.rule == model::EndOfContact::clamped) return f(NormalLaw<ClampedEnd>{contact.elastic, contact.damping});
  return f(NormalLaw<OverlapEnd>{contact.elastic, contact.damping});
}

}  // namespace addedmass::dem
