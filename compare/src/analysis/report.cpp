#include "addedmass/compare/analysis/report.hpp"

#include <cmath>

namespace addedmass::compare {

nlohmann::json to_json(const MeanEstimate& m) {
  return {{"mean", m.mean},
          {"standard_error", m.standard_error},
          {"half_width_95", m.half_width_95},
          {"standard_deviation", m.standard_deviation},
          {"tau_int_blocks", m.tau_int},
          {"effective_samples", m.effective_samples},
          {"samples", m.samples},
          {"reliable", m.reliable}};
}

nlohmann::json to_json(const SteadyForce& s) {
  return {{"force", to_json(s.force)},
          {"speed", s.speed},
          {"froude", s.froude},
          {"window", {s.window_begin, s.window_end}},
          {"normalised_nominal", s.force.mean / s.force_scale_nominal},
          {"normalised_nominal_error", s.force.standard_error / s.force_scale_nominal},
          {"normalised_measured", s.force.mean / s.force_scale_measured},
          {"stationary", s.stationarity.stationary},
          {"drift", s.stationarity.difference},
          {"drift_z", s.stationarity.z}};
}

nlohmann::json to_json(const ImpulseMeasurement& im) {
  return {{"impulse", im.impulse},
          {"impulse_error", im.impulse_error},
          {"added_mass_force", im.added_mass_force},
          {"added_mass_force_error", im.added_mass_force_error},
          {"window", {im.window_begin, im.window_end}},
          {"relaxation", im.relaxation},
          {"tail_excess", im.tail_excess},
          {"tail_excess_error", im.tail_excess_error},
          {"relaxed", im.relaxed}};
}

nlohmann::json to_json(const AddedMassMeasurement& a) {
  return {{"acceleration", a.acceleration},
          {"initial", to_json(a.initial)},
          {"final", to_json(a.final_)},
          {"ramp_mean", a.ramp_mean},
          {"ramp_mean_error", a.ramp_mean_error},
          {"added_mass_force", a.added_mass_force},
          {"added_mass_force_error", a.added_mass_force_error},
          {"rho_v_gamma_nominal", a.rho_v_gamma_nominal},
          {"rho_v_gamma_measured", a.rho_v_gamma_measured},
          {"impulse", to_json(a.impulse)}};
}

nlohmann::json to_json(const ProportionalFit& f) {
  return {{"cam", f.slope},
          {"cam_error", f.standard_error},
          {"half_width_95", f.half_width_95},
          {"half_width_95_student", f.half_width_95_student},
          {"chi2_per_dof", f.chi2_per_dof},
          {"runs", f.points}};
}

nlohmann::json to_json(const MeasuredField& m) {
  nlohmann::json j = {{"alpha", m.alpha},         {"alpha_error", m.alpha_error},     {"amplitude", m.amplitude},
                      {"fit_rings", m.fit_rings}, {"cam_eq1_fitted", m.cam_eq1},      {"cam_eq1_fitted_error", m.cam_eq1_error},
                      {"cam_field", m.cam_table}, {"cam_field_error", m.cam_table_error}, {"batches", m.batches},
                      {"samples", m.samples},     {"complete_radius_over_D", m.complete_radius},
                      {"dilation_to_shear", m.dilation_to_shear}, {"dilation_to_shear_error", m.dilation_to_shear_error},
                      {"resolved", m.resolved()}};
  j["rings"] = nlohmann::json::array();
  for (const auto& r : m.rings)
    j["rings"].push_back({{"r_over_D", r.r_over_D}, {"A_r", r.radial}, {"A_r_error", r.radial_error}, {"A_theta", r.azimuthal},
                          {"A_theta_error", r.azimuthal_error}, {"count", r.count}});
  return j;
}

nlohmann::json to_json(const BedProfile& p) {
  nlohmann::json j = {{"undisturbed_surface_m", p.undisturbed_surface}, {"force_scale_nominal_N", p.force_scale}};
  j["snapshots"] = nlohmann::json::array();
  const auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  for (const auto& s : p.samples)
    j["snapshots"].push_back({{"time_s", s.time}, {"travel_over_D", s.travel_over_D}, {"heap_height_over_D", number(s.heap_height_over_D)},
                              {"heap_area_over_D2", s.heap_area_over_D2}, {"packing_ahead", s.packing_ahead}, {"packing_before", s.packing_before},
                              {"drag_N", number(s.drag)}, {"drag_over_scale", number(s.drag_over_scale)}});
  return j;
}

nlohmann::json unsteady_fits(std::span<const AddedMassMeasurement> runs, SteadyLaw law) {
  const AddedMassFit fit = fit_added_mass(runs);
  nlohmann::json j;
  j["fit_nominal"] = to_json(fit.nominal);
  j["fit_measured"] = to_json(fit.measured);
  j["cam"] = fit.nominal.slope;
  j["cam_error"] = fit.nominal.standard_error;
  j["impulse_fit_nominal"] = to_json(fit.impulse_nominal);
  j["impulse_fit_measured"] = to_json(fit.impulse_measured);
  j["steady_law"] = law == SteadyLaw::linear ? "linear" : "quadratic";
  j["density_used"] = "nominal: the paper's rho = 2 phi rho_g / 3 (fit_measured uses the bed's N m / (H L d))";
  return j;
}

nlohmann::json to_json(const SteadyLaws& l) {
  const auto value = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"C_Dqs", value(l.quasistatic)}, {"C_Dqs_error", value(l.quasistatic_error)}, {"C_Dqs_points", l.quasistatic_points},
          {"C_Di", value(l.inertial)},     {"C_Di_error", value(l.inertial_error)},       {"C_Di_points", l.inertial_points},
          {"slope", value(l.slope)},       {"slope_error", value(l.slope_error)},         {"intercept", value(l.intercept)},
          {"intercept_error", value(l.intercept_error)}, {"linear_points", l.linear_points}, {"Fr_c", value(l.crossover)},
          {"Fr_c_error", value(l.crossover_error)}};
}

}  // namespace addedmass::compare
