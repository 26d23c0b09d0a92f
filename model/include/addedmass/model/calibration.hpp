#pragma once
// The damping coefficient lambda that gives a target restitution coefficient, from the
// two-body collision ODE m_eff z'' = -f(z, z'), z(0) = 0, z'(0) = v0.
//
// In the units t* = (m_eff v0^2 / k)^(2/5) / v0 and z* = v0 t*, the ODE is
//   zeta'' = -(zeta^(3/2) + beta zeta'),   beta = lambda t* / m_eff,
// so e_n is a function of beta and the end-of-contact rule only. With lambda fixed,
// beta ~ v^(-1/5): e_n rises with the impact speed.
#include <vector>

#include "addedmass/model/contact_law.hpp"

namespace addedmass::model {

struct Collision {
  double restitution;   // e_n = -(separation speed) / (approach speed)
  double contact_time;  // [s], or in units of t* for collide_dimensionless
};

// The dimensionless collision for damping beta >= 0 (GSL odeiv2, 8th-order Runge-Kutta,
// the end of contact located to 1e-12).
Collision collide_dimensionless(double beta, EndOfContact rule);

struct Calibration {
  double lambda;        // [N s / m]
  double beta;          // lambda t* / m_eff
  double contact_time;  // [s] at the calibration speed
  double time_scale;    // t* [s]
};

// lambda for e_n at impact speed v0 between bodies of effective mass m_eff with stiffness
// k. Throws InvalidParameter for e_n outside (0, 1], or a non-positive size.
Calibration calibrate_damping(double restitution, double speed, double effective_mass,
                              double stiffness, EndOfContact rule);

// e_n and the contact time of a collision at speed v with a given lambda.
Collision collide(double lambda, double speed, double effective_mass, double stiffness,
                  EndOfContact rule);

}  // namespace addedmass::model
