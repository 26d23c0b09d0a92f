#pragma once
// The grains' response in time: an added-mass force that lags the acceleration.
//
//   F(t) = F_S(U(t)) + rho V integral_{-inf}^{t} K(t - s) dU/ds ds,   C_AM = integral_0^inf K,
//
// with the first-order kernel K(t) = (C_AM / T) exp(-t / T): the force of Eq. (4) when T -> 0,
// and for T > 0 a response that builds up over T after the acceleration starts and relaxes
// over T after it stops, its impulse still C_AM rho V (U_f - U_i). The paper's estimator (the
// mean force over a ramp of duration tau minus the mean steady force) then recovers the
// fraction 1 - (T / tau)(1 - exp(-tau / T)) of C_AM.
#include <span>
#include <vector>

namespace addedmass::theory {

struct VelocityProgram;  // drag.hpp

struct ResponseKernel {
  double cam = 0.8;       // C_AM, the kernel's integral
  double lag_time = 0.0;  // T [s]; 0: the instantaneous response C_AM delta(t)
  void validate() const;  // throws InvalidParameter("cam", "lag_time")
};

// The added-mass part rho V integral K(t - s) dU/ds ds at each time of a program given as
// samples (time_s ascending, speed_m_s) and linear between them, at rest in the past (U
// constant before the first sample). A jump between two samples at the same time is a step:
// its response is rho V C_AM (Delta U / T) exp(-(t - t0) / T) (for T = 0 an impulse, which
// samples cannot carry: the force is then C_AM rho V dU/dt, 0 at the jump). Exact for
// piecewise-linear U: the response g obeys T dg/dt = C_AM rho V dU/dt - g.
// Throws InvalidParameter("time_s") for times not ascending or not finite, and
// ("displaced_mass") for rho V not positive.
std::vector<double> added_mass_response(std::span<const double> time_s, std::span<const double> speed_m_s, double displaced_mass,
                                        const ResponseKernel& kernel);

// The same for the ramp program U_i -> Gamma -> U_f in closed form at time t: 0 before t_a,
// C_AM rho V dU/dt (1 - exp(-(t - t_a)/T)) on the ramp, and that decaying as exp(-(t - t_b)/T)
// after its end t_b (C_AM rho V dU/dt on the ramp alone for T = 0).
double ramp_response(const VelocityProgram& program, double displaced_mass, const ResponseKernel& kernel, double t);

// The fraction of C_AM the paper's estimator sees for a ramp of duration tau under a kernel
// of lag T: 1 - (T / tau)(1 - exp(-tau / T)) (1 at T = 0).
double ramp_estimator_fraction(double ramp_duration, double lag_time);

// Under a lag T the added-mass force of a ramp of Gamma and duration tau peaks at its end,
// at the fraction 1 - exp(-tau / T) of C_AM rho V Gamma (1 at T = 0): however sudden the
// change Delta U, the force stays below C_AM rho V Delta U / T.
double ramp_peak_fraction(double ramp_duration, double lag_time);
// The smallest Gamma at which a ramp of Delta U [m/s] under the lag T [s] drives an
// added-mass peak C_AM rho V Gamma (1 - exp(-Delta U / (Gamma T))) past the one that
// gamma_threshold [m/s^2] gives without a lag; infinity where Delta U / T is not past it
// (no acceleration, however large, then lets the added mass dominate).
double lagged_gamma_threshold(double gamma_threshold, double speed_change, double lag_time);

}  // namespace addedmass::theory
