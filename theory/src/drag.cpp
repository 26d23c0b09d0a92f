#include "addedmass/core/enum_names.hpp"
#include "addedmass/theory/drag.hpp"

#include "addedmass/theory/response.hpp"

#include <algorithm>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <numbers>
#include <sstream>

#include "addedmass/core/error.hpp"

namespace addedmass::theory {

void Layer::validate() const {
  core::require_positive_finite(grain_diameter, "grain-diameter");
  core::require_positive_finite(body_diameter, "body-diameter");
  core::require_positive_finite(depth, "depth");
  core::require_positive_finite(density, "density");
  core::require_positive_finite(gravity, "gravity");
}

double displaced_volume(const Layer& layer) {
  return std::numbers::pi * layer.body_diameter * layer.body_diameter * layer.grain_diameter / 4.0;
}

double layer_bulk_density(double surface_fraction, double grain_density) {
  core::require_positive_finite(surface_fraction, "phi");
  if (surface_fraction > 1.0) throw core::InvalidParameter("phi", "a surface fraction cannot exceed 1");
  core::require_positive_finite(grain_density, "grain-density");
  return 2.0 * surface_fraction * grain_density / 3.0;
}

double froude_number(double speed, const Layer& layer) {
  return speed / std::sqrt(layer.gravity * layer.depth);
}

double hydrostatic_force_scale(const Layer& layer) {
  return layer.density * layer.gravity * layer.depth * layer.body_diameter * layer.grain_diameter;
}

namespace {
constexpr core::EnumNames<DragModel, 5> kDragModelNames{"drag",
                                                       {{{DragModel::quasistatic, "quasistatic"},
                                                         {DragModel::inertial, "inertial"},
                                                         {DragModel::maximum, "max"},
                                                         {DragModel::sum, "sum"},
                                                         {DragModel::linear, "linear"}}}};
}  // namespace

std::string_view drag_model_name(DragModel model) { return kDragModelNames.name(model); }
DragModel parse_drag_model(std::string_view name) { return kDragModelNames.parse(name); }

double crossover_froude(const DragCoefficients& c) {
  return std::sqrt(2.0 * c.quasistatic / c.inertial);
}

namespace {
void validate(const DragCoefficients& c) {
  core::require_positive_finite(c.quasistatic, "cd-quasistatic");
  core::require_positive_finite(c.inertial, "cd-inertial");
  if (!std::isfinite(c.linear_slope) || !std::isfinite(c.linear_intercept))
    throw core::InvalidParameter("linear-fit", "slope and intercept must be finite");
}

void require_in_linear_range(double froude, const DragCoefficients& c) {
  if (froude < c.linear_froude_min || froude > c.linear_froude_max) {
    std::ostringstream out;
    out << "Fr = " << froude << " is outside the range [" << c.linear_froude_min << ", "
        << c.linear_froude_max << "] of the linear fit; choose another --drag model";
    throw core::InvalidParameter("drag", out.str());
  }
}
}  // namespace

double steady_drag(double speed, const Layer& layer, DragModel model,
                   const DragCoefficients& c) {
  core::require_nonnegative_finite(speed, "speed");
  layer.validate();
  validate(c);
  const double scale = hydrostatic_force_scale(layer);
  const double froude = froude_number(speed, layer);
  const double quasistatic = c.quasistatic * scale;
  // C_Di rho D d U^2 / 2 = (C_Di / 2) Fr^2 rho g h D d.
  const double inertial = 0.5 * c.inertial * froude * froude * scale;
  switch (model) {
    case DragModel::quasistatic: return quasistatic;
    case DragModel::inertial: return inertial;
    case DragModel::maximum: return std::max(quasistatic, inertial);
    case DragModel::sum: return quasistatic + inertial;
    case DragModel::linear:
      require_in_linear_range(froude, c);
      return (c.linear_slope * froude + c.linear_intercept) * scale;
  }
  return 0.0;
}

void VelocityProgram::validate() const {
  core::require_nonnegative_finite(initial_speed, "u-initial");
  core::require_nonnegative_finite(final_speed, "u-final");
  core::require_positive_finite(acceleration, "gamma");
  if (!std::isfinite(start_time)) throw core::InvalidParameter("t-accel", "must be finite");
  if (initial_speed == final_speed)
    throw core::InvalidParameter("u-final", "must differ from u-initial for a ramp");
}

double VelocityProgram::ramp_duration() const {
  return std::abs(final_speed - initial_speed) / acceleration;
}

double VelocityProgram::speed(double t) const {
  if (t <= start_time) return initial_speed;
  if (t >= ramp_end()) return final_speed;
  // One rounding for U_i + Gamma (t - t_a), on every machine (std::fma is exact where the
  // CPU has no FMA): dem's records have always been made with the fused form.
  return std::fma(slope(), t - start_time, initial_speed);
}

double VelocityProgram::signed_acceleration(double t) const {
  if (t < start_time || t > ramp_end()) return 0.0;
  return slope();
}

std::vector<ForceSample> unsteady_force(const VelocityProgram& program, const Layer& layer,
                                        double cam, DragModel model,
                                        const DragCoefficients& coefficients, double t_begin,
                                        double t_end, int samples, double lag_time) {
  program.validate();
  layer.validate();
  core::require_positive_finite(cam, "cam");
  if (!std::isfinite(t_begin)) throw core::InvalidParameter("t-begin", "must be finite");
  if (!std::isfinite(t_end) || t_end <= t_begin)
    throw core::InvalidParameter("t-end", "must be finite and after t-begin");
  if (samples < 2) throw core::InvalidParameter("samples", "must be at least 2");
  const double mass = cam * layer.density * displaced_volume(layer);
  const ResponseKernel kernel{cam, lag_time};
  kernel.validate();
  std::vector<ForceSample> out;
  out.reserve(static_cast<std::size_t>(samples));
  for (int i = 0; i < samples; ++i) {
    const double t = t_begin + (t_end - t_begin) * i / (samples - 1);
    ForceSample s{};
    s.time = t;
    s.speed = program.speed(t);
    s.acceleration = program.signed_acceleration(t);
    s.steady = steady_drag(s.speed, layer, model, coefficients);
    s.added_mass = lag_time > 0.0 ? ramp_response(program, layer.density * displaced_volume(layer), kernel, t) : mass * s.acceleration;
    s.total = s.steady + s.added_mass;
    out.push_back(s);
  }
  return out;
}

double ramp_added_mass_estimate(const VelocityProgram& program, const Layer& layer, double cam,
                                DragModel model, const DragCoefficients& coefficients, double lag_time) {
  program.validate();
  layer.validate();
  core::require_positive_finite(cam, "cam");
  const double u_lo = std::min(program.initial_speed, program.final_speed);
  const double u_hi = std::max(program.initial_speed, program.final_speed);
  const auto drag = [&](double u) { return steady_drag(u, layer, model, coefficients); };
  // <F_S(U(t))>_tau = (1/(U_f - U_i)) * integral of F_S dU, since U is linear in t.
  const double mean_steady =
      boost::math::quadrature::gauss_kronrod<double, 31>::integrate(drag, u_lo, u_hi, 15, 1e-13) /
      (u_hi - u_lo);
  const double signed_gamma = program.final_speed > program.initial_speed
                                  ? program.acceleration
                                  : -program.acceleration;
  const double fraction = ramp_estimator_fraction(program.ramp_duration(), lag_time);
  const double mean_force = mean_steady + fraction * cam * layer.density * displaced_volume(layer) * signed_gamma;
  return mean_force - 0.5 * (drag(program.initial_speed) + drag(program.final_speed));
}

AddedMassCriteria added_mass_criteria(double speed, const Layer& layer, double cam,
                                      const DragCoefficients& c) {
  core::require_nonnegative_finite(speed, "speed");
  layer.validate();
  core::require_positive_finite(cam, "cam");
  validate(c);
  AddedMassCriteria out{};
  out.froude = froude_number(speed, layer);
  out.crossover_froude = crossover_froude(c);
  out.inertial_regime = out.froude > out.crossover_froude;
  const double pi = std::numbers::pi;
  out.simple_quasistatic = layer.gravity * layer.depth / layer.body_diameter;
  out.simple_inertial = speed * speed / layer.body_diameter;
  out.gamma_quasistatic = 4.0 * c.quasistatic / (pi * cam) * out.simple_quasistatic;
  out.gamma_inertial = 2.0 * c.inertial / (pi * cam) * out.simple_inertial;
  out.gamma_threshold = out.inertial_regime ? out.gamma_inertial : out.gamma_quasistatic;
  return out;
}

}  // namespace addedmass::theory
