#pragma once
// Steady drag laws, the unsteady force and the added-mass criteria of the paper
// (Secs. III, IV and the Conclusion), for a disk of diameter D at depth h in a 2D layer
// one grain thick (thickness d). Forces in newtons, SI throughout.
#include <string_view>

#include "addedmass/theory/paper.hpp"
#include <vector>

namespace addedmass::theory {

struct Layer {
  double grain_diameter = 1e-3;   // d [m]
  double body_diameter = 15e-3;   // D [m]
  double depth = 15.5e-3;         // h [m], of the body's centre below the free surface
  double density = 1000.0;        // rho [kg/m^3], bulk density of the layer
  double gravity = 10.0;          // g [m/s^2]
  void validate() const;          // throws InvalidParameter naming the field
};

// V = pi D^2 d / 4: the volume of grains a disk of thickness d displaces.
double displaced_volume(const Layer& layer);
// rho = 2 phi rho_g / 3: the paper's bulk density of a layer of spheres of density rho_g
// at surface fraction phi (a sphere fills 2/3 of the cylinder of the same diameter and
// height d). It holds for equal spheres; a polydisperse layer of equal masses is lighter.
double layer_bulk_density(double surface_fraction, double grain_density);
// Fr = U / sqrt(g h).
double froude_number(double speed, const Layer& layer);
// rho g h D d: the force scale of Fig. 2.
double hydrostatic_force_scale(const Layer& layer);

struct DragCoefficients {
  double quasistatic = paper::kQuasistaticDrag;     // C_Dqs: F_S = C_Dqs rho g h D d at Fr << 1
  double inertial = paper::kInertialDrag;           // C_Di: F_S = C_Di rho D d U^2 / 2 at Fr >> 1
  double linear_slope = paper::kLinearSlope;        // F_S / (rho g h D d) = slope Fr + intercept ...
  double linear_intercept = paper::kLinearIntercept;
  double linear_froude_min = paper::kLinearFroudeMin;  // ... fitted on 2 <= Fr <= 6 only
  double linear_froude_max = paper::kLinearFroudeMax;
};

enum class DragModel {
  quasistatic,  // the plateau only
  inertial,     // the U^2 law only
  maximum,      // the larger of the two asymptotes (they cross at Fr_c)
  sum,          // plateau + U^2 law, a smooth interpolation
  linear,       // the paper's fit near the crossover; refuses Fr outside its range
};
std::string_view drag_model_name(DragModel model);
DragModel parse_drag_model(std::string_view name);  // throws core::InvalidParameter("drag", ...)

// Fr_c = sqrt(2 C_Dqs / C_Di), where the two asymptotes meet (~1.6 in the paper).
double crossover_froude(const DragCoefficients& coefficients);
// F_S [N] at speed U >= 0.
double steady_drag(double speed, const Layer& layer, DragModel model,
                   const DragCoefficients& coefficients = {});

// U_i until start_time, a ramp of constant acceleration to U_f, then U_f (Sec. IV).
// U(t) of Sec. IV: U_i until t_a, a ramp of constant acceleration Gamma, U_f after it. The
// one program that theory's unsteady force, dem's runs and the LAMMPS deck all follow.
struct VelocityProgram {
  double initial_speed = paper::kRampInitialSpeed;        // U_i [m/s]
  double final_speed = paper::kRampFinalSpeed;            // U_f [m/s]
  double acceleration = paper::kDefaultRampAcceleration;  // Gamma [m/s^2], magnitude, > 0
  double start_time = 0.0;     // t_a [s]
  void validate() const;
  double ramp_duration() const;  // tau = |U_f - U_i| / Gamma
  double ramp_end() const { return start_time + ramp_duration(); }
  double slope() const { return final_speed > initial_speed ? acceleration : -acceleration; }  // dU/dt on the ramp
  double speed(double t) const;
  double signed_acceleration(double t) const;  // dU/dt (0 outside the ramp)
  // 0 before the ramp (t <= t_a), 1 on it, 2 after it (t >= t_a + tau): how runs cut their
  // force records into phases.
  int phase(double t) const { return t <= start_time ? 0 : t < ramp_end() ? 1 : 2; }
};

struct ForceSample {
  double time;          // [s]
  double speed;         // U(t) [m/s]
  double acceleration;  // dU/dt [m/s^2]
  double steady;        // F_S(U(t)) [N]
  double added_mass;    // C_AM rho V dU/dt [N]
  double total;         // F = F_S + F_AM [N]
};

// F(t) = F_S(U(t)) + C_AM rho V dU/dt, sampled at n >= 2 times in [t_begin, t_end]; with a
// lag_time T > 0 the added mass is the response of the kernel (C_AM/T) exp(-t/T) instead
// (response.hpp), building up over T on the ramp and relaxing over T after it.
std::vector<ForceSample> unsteady_force(const VelocityProgram& program, const Layer& layer,
                                        double cam, DragModel model,
                                        const DragCoefficients& coefficients,
                                        double t_begin, double t_end, int samples, double lag_time = 0.0);

// The mean force over the ramp minus the mean of the two steady forces: F_AM of Sec. IV.
// For the linear law it is exactly C_AM rho V Gamma; for a curved law, the curvature of
// F_S(U) adds to it, and this returns that total as the paper's estimator would see it.
// With a lag_time T the added-mass part is the fraction 1 - (T/tau)(1 - exp(-tau/T)) of it.
double ramp_added_mass_estimate(const VelocityProgram& program, const Layer& layer, double cam,
                                DragModel model, const DragCoefficients& coefficients = {}, double lag_time = 0.0);

// The Conclusion: the added-mass force C_AM rho V Gamma exceeds the steady drag when
//   Gamma > (4 C_Dqs / (pi C_AM)) g h / D   (quasistatic regime), or
//   Gamma > (2 C_Di / (pi C_AM)) U^2 / D    (inertial regime).
struct AddedMassCriteria {
  double froude;                 // Fr at the given speed
  double crossover_froude;       // Fr_c
  bool inertial_regime;          // Fr > Fr_c
  double gamma_quasistatic;      // [m/s^2]
  double gamma_inertial;         // [m/s^2]
  double gamma_threshold;        // the one for the regime at hand
  double simple_quasistatic;     // g h / D, the order-one form
  double simple_inertial;        // U^2 / D
};
AddedMassCriteria added_mass_criteria(double speed, const Layer& layer, double cam,
                                      const DragCoefficients& coefficients = {});

}  // namespace addedmass::theory
