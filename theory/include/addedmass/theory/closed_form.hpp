#pragma once
#include "addedmass/theory/paper.hpp"
// Closed forms of the added-mass coefficient C_AM of a body moving at U through a granular
// medium whose flow is the exponential field of Sec. V of Seguin & Gondret, PRE 105,
// 054903 (2022):
//
//   u/U = A_r(r) cos(theta) e_r + A_theta(r) sin(theta) e_theta,   A_r = exp(-(r - R)/lambda),
//
// with A_theta the divergence-free partner of A_r: A_theta = -(1/r) d(r A_r)/dr in 2D
// (the paper's (r/lambda - 1) exp(...)) and A_theta = -(1/(2r)) d(r^2 A_r)/dr for a sphere
// ((r/(2 lambda) - 1) exp(...)). C_AM = (1/V) * integral of |u/U|^2 outside the body.
//
// Symbols: D = 2R the body's diameter, lambda the decay length of the flow, and
// alpha = lambda / D (the paper's alpha; "a" below).
//
// Both forms are templated on the real type so that they can be checked in
// Boost.Multiprecision, and rearranged so that no intermediate overflows before the
// result does (see docs in README, "Theory").
#include <cmath>

namespace addedmass::theory {

// 2D cylinder, Eq. (1) of the paper: C_AM = (1 - a + 6a^2 + 6a^3) / (4a).
//
// The textbook form overflows at a ~ 3e102 (6a^3) although C_AM ~ 1.5 a^2 is finite up to
// a ~ 1.1e154. Expanded, C_AM = 1/(4a) - 1/4 + (3/2) a (1 + a): every term is finite
// whenever the result is, and the only negative term, -1/4, is small against the sum
// (C_AM >= 1.1648), so the rounding of each term reaches the result amplified by at most
// (C + 1/2)/C < 1.5. Accurate to a few ulp for every a > 0 with a representable result.
template <class Real>
Real cam_cylinder(Real a) {
  const Real quarter = Real(1) / 4;
  const Real three_halves = Real(3) / 2;
  return (quarter / a + three_halves * a * (1 + a)) - quarter;
}

// 3D sphere, derived in README "Theory" (same field, V = pi D^3 / 6):
//   C_AM = (1 - 4a + 12a^2 + 24a^3 + 24a^4) / (8a) = 1/(8a) - 1/2 + (3/2) a (1 + 2a (1 + a)).
// At a = 1/4 it is 39/64, half the 2D value, as for potential flow (1 and 1/2).
// The minimum is ~0.569 near a ~ 0.2016: the amplification of rounding is below 2.8.
template <class Real>
Real cam_sphere(Real a) {
  const Real eighth = Real(1) / 8;
  const Real half = Real(1) / 2;
  const Real three_halves = Real(3) / 2;
  return (eighth / a + three_halves * a * (1 + 2 * a * (1 + a))) - half;
}

// The textbook (unrearranged) rational forms: reference for tests in high precision, and
// what the stable forms above replace.
template <class Real>
Real cam_cylinder_textbook(Real a) {
  return (1 - a + 6 * a * a + 6 * a * a * a) / (4 * a);
}
template <class Real>
Real cam_sphere_textbook(Real a) {
  return (1 - 4 * a + 12 * a * a + 24 * a * a * a + 24 * a * a * a * a) / (8 * a);
}

// dC_AM/da, used by the inverse (its zero is the minimum of the curve).
template <class Real>
Real cam_cylinder_derivative(Real a) {
  return Real(3) / 2 + 3 * a - Real(1) / (4 * a * a);
}
template <class Real>
Real cam_sphere_derivative(Real a) {
  return Real(3) / 2 + 6 * a + 9 * a * a - Real(1) / (8 * a * a);
}

// C_AM of the exponential field in dimension 2 or 3, validated: throws InvalidParameter
// for a non-finite or non-positive alpha or a dimension other than 2 or 3.
double cam_exponential(double alpha, int dimension);

// The size-ratio law lambda/D = alpha0 + alpha1 d/D of the paper's ref. [8] (Seguin et al.,
// measured for d/D <~ 0.1): alpha0 = 1/4, alpha1 = 2 by default.
struct SizeRatioLaw {
  double alpha0 = paper::kDecayLengthIntercept;  // alpha = alpha0 + alpha1 d/D (Sec. V, ref. [8])
  double alpha1 = paper::kDecayLengthSlope;
  // Throws InvalidParameter for a negative or non-finite d/D, or a non-positive result.
  double alpha(double grain_over_body_diameter) const;
  // d/D for a given alpha; negative when alpha < alpha0 (no grain size gives it).
  double grain_over_body_diameter(double alpha) const;
};

}  // namespace addedmass::theory
