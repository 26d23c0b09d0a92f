#pragma once
// The arithmetic a force law and the engine's pass need, for a lane type V: one double
// (the scalar path, the calibration and NormalContact::force) or a SIMD vector of doubles
// (the engine's vectorised pass, which specialises LaneOps for it in dem/src/engine.cpp).
// Every operation is the same lane by lane, so a law evaluated on either gives the same
// bits. Private to dem: its fused a * b + c depends on the build's FMA setting, and dem's
// translation units share theirs (-march=native); a public inline definition would differ
// between them and their callers', two definitions of one function in one program.
#include <algorithm>
#include <cmath>

#include "addedmass/dem/contact.hpp"

namespace addedmass::dem {

template <>
struct LaneOps<double> {
  using Mask = bool;
  [[gnu::always_inline]] static double select(bool m, double a, double b) { return m ? a : b; }
  [[gnu::always_inline]] static double max(double a, double b) { return std::max(a, b); }
  [[gnu::always_inline]] static double sqrt(double a) { return std::sqrt(a); }
  // a * b + c in one rounding where the CPU fuses (built with FMA), else in two: never
  // left to the compiler's contraction, which would differ between the paths.
  [[gnu::always_inline]] static double fma(double a, double b, double c) {
#if defined(__FMA__)
    return std::fma(a, b, c);
#else
    return a * b + c;
#endif
  }
  [[gnu::always_inline]] static bool any(bool m) { return m; }
  [[gnu::always_inline]] static double reduce_max(double a) { return a; }
  [[gnu::always_inline]] static int first(bool m) { return m ? 0 : -1; }
};

}  // namespace addedmass::dem
