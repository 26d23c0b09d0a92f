#include "addedmass/core/format.hpp"
#include "addedmass/compare/figures/figures.hpp"
#include "addedmass/theory/response.hpp"
#include "addedmass/compare/analysis/kernel.hpp"
#include "detail/figure_parts.hpp"
#include "detail/size_point.hpp"
#include "addedmass/theory/paper.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>

#include "addedmass/core/files.hpp"
#include "addedmass/compare/analysis/estimators.hpp"
#include "addedmass/compare/analysis/field.hpp"
#include "addedmass/compare/study/sweep.hpp"
#include "addedmass/theory/closed_form.hpp"
#include "addedmass/core/error.hpp"
#include "addedmass/model/summary.hpp"

#include <boost/math/distributions/chi_squared.hpp>

namespace addedmass::compare {
namespace paper = theory::paper;
namespace fs = std::filesystem;
using core::InvalidParameter;

namespace detail {
namespace {

// The per-bed C_AM and its error from scripts/bed_spread.sh's table (seed,cam,cam_error,...).
std::pair<std::vector<double>, std::vector<double>> read_bed_spread_table(const fs::path& spread_file) {
  std::vector<double> cams, errors;
  std::istringstream lines(core::read_input_file(spread_file, "bed spread table"));
  bool header = true;
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      if (line.rfind("seed,cam,cam_error", 0) != 0) throw InvalidParameter(spread_file.string(), "expected the header seed,cam,cam_error,...");
      header = false;
      continue;
    }
    std::istringstream fields(line);
    std::string seed, cam, error;
    std::getline(fields, seed, ',');
    std::getline(fields, cam, ',');
    std::getline(fields, error, ',');
    try {
      std::size_t used_cam = 0, used_error = 0;
      cams.push_back(std::stod(cam, &used_cam));
      errors.push_back(std::stod(error, &used_error));
      if (used_cam != cam.size() || used_error != error.size()) throw std::invalid_argument("trailing characters");
    } catch (const std::exception&) {
      throw InvalidParameter(spread_file.string(), "a row that is not seed,cam,cam_error,...: \"" + line + "\"");
    }
  }
  return {cams, errors};
}



// The geometry rule's sensitivity (the size-geometry sweep): for each bed, the steady drag
// at U_i and U_f of the ramps and C_AM from its two ramps (both estimators), the drag also
// as a ratio to the rule's bed at the same D.
nlohmann::json geometry_sensitivity(const Context& c) {
  if (!c.sweeps.count("size-geometry") || usable_runs(c, "size-geometry").empty()) return nullptr;
  struct Variant {
    double ratio = 0, length = 0, height = 0;
    std::map<double, SteadyForce> steady;  // by U
    std::vector<AddedMassMeasurement> ramps;
  };
  std::map<std::string, Variant> variants;
  std::vector<std::string> order;
  for (const auto& [label, r] : records(c, "size-geometry")) {
    const bool steady = label.find("-U-") != std::string::npos;
    const std::string tag = label.substr(0, label.find(steady ? "-U-" : "-gamma-"));
    if (!variants.count(tag)) order.push_back(tag);
    Variant& v = variants[tag];
    const double D = r.scene.intruder.diameter;
    v.ratio = D / r.scene.grains.diameter;
    v.length = r.scene.container.length / D;
    v.height = r.scene.bed.height / D;
    if (steady)
      v.steady.emplace(r.scene.motion.speed, steady_force(r));
    else
      v.ramps.push_back(added_mass_force(r));
  }
  std::ostringstream csv;
  csv << csv_header(c, "The size sweep's geometry rule against other beds at the same D (the size-geometry sweep): the steady drag at U = 1 and "
                            "2 m/s, its ratio to the rule's bed, and C_AM from the Gamma = 125 and 500 m/s^2 ramps (paper's and impulse estimators); "
                            "errors one standard error")
      << core::shortest_numbers
      << "bed,D_over_d,L_over_D,H_over_D,F_S_U1_N,F_S_U1_error_N,F_S_U2_N,F_S_U2_error_N,U1_over_rule,U1_over_rule_error,U2_over_rule,U2_over_rule_error,"
         "cam_paper_estimator,cam_paper_estimator_error,cam_impulse,cam_impulse_error\n";
  nlohmann::json out = nlohmann::json::array();
  for (const std::string& tag : order) {
    const Variant& v = variants[tag];
    const std::string rule_tag = tag.substr(0, tag.find("d-") + 1) + "-rule";
    const Variant* rule = variants.count(rule_tag) ? &variants[rule_tag] : nullptr;
    csv << tag << "," << v.ratio << "," << v.length << "," << v.height;
    nlohmann::json row = {{"bed", tag}, {"D_over_d", v.ratio}, {"L_over_D", v.length}, {"H_over_D", v.height}};
    for (double u : {1.0, 2.0}) {
      if (!v.steady.count(u)) {
        csv << ",,";
        continue;
      }
      const MeanEstimate& f = v.steady.at(u).force;
      csv << "," << f.mean << "," << f.standard_error;
      row["F_S_U" + num(u)] = f.mean;
      row["F_S_U" + num(u) + "_error"] = f.standard_error;
    }
    for (double u : {1.0, 2.0}) {
      if (!rule || !v.steady.count(u) || !rule->steady.count(u)) {
        csv << ",,";
        continue;
      }
      const MeanEstimate &f = v.steady.at(u).force, &g = rule->steady.at(u).force;
      const double ratio = f.mean / g.mean;
      const double error = tag == rule_tag ? 0.0 : ratio * std::hypot(f.standard_error / f.mean, g.standard_error / g.mean);
      csv << "," << ratio << "," << error;
      // Appended, not "U" + num(u) + ...: GCC 12 warns falsely (-Wrestrict) on a literal
      // prepended to a string once inlined.
      std::string key = "U";
      key += num(u);
      key += "_over_rule";
      row[key] = ratio;
      row[key + "_error"] = error;
    }
    if (!v.ramps.empty()) {
      const AddedMassFit f = fit_added_mass(v.ramps);
      csv << "," << f.nominal.slope << "," << f.nominal.standard_error << "," << f.impulse_nominal.slope << "," << f.impulse_nominal.standard_error;
      row["cam_paper_estimator"] = f.nominal.slope;
      row["cam_paper_estimator_error"] = f.nominal.standard_error;
      row["cam"] = f.impulse_nominal.slope;
      row["cam_error"] = f.impulse_nominal.standard_error;
    } else {
      csv << ",,,,";
    }
    csv << "\n";
    out.push_back(row);
  }
  core::write_file_atomically(c.data_dir / ("size_geometry" + c.suffix + ".csv"), csv.str());
  return out;
}

// Fig. 4's ramps, each once, grouped for its fits: by D/d and bed at the nominal density, and
// at D = 15 d by density, with the inset's axes. The inset's table (STEM_runs.csv) on the way.
struct Fig4Runs {
  std::map<double, SizePoint> by_size;
  std::map<double, std::vector<AddedMassMeasurement>> by_density_15;
  // The inset's axes, fitted to its points (D = 15 d) and their error bars: gnuplot's
  // autoscale would take the fitted lines' default sampling range, x in [-10, 10].
  double inset_x_hi = 0.0, inset_y_lo = 0.0, inset_y_hi = 0.0;
};
Fig4Runs group_runs(const Context& c, const std::string& stem) {
  const auto runs = unsteady_runs(c, {"unsteady", "density", "size"});
  std::ostringstream per_run;
  per_run << csv_header(c, "Fig. 4 inset: F_AM = <F>_tau - (F_Si + F_Sf)/2 of each run against rho V Gamma, both over F_Si, and the impulse "
                      "estimator's F_AM = J / tau (analysis.hpp); rho nominal (the paper's 2 phi rho_g / 3); errors one standard error")
          << core::shortest_numbers
          << "sweep,label,D_over_d,density_nominal,density_measured,gamma,F_Si_N,F_AM_N,F_AM_error_N,rhoVGamma_nominal_N,rhoVGamma_measured_N,"
             "x_inset,y_inset,y_inset_error,F_AM_impulse_N,F_AM_impulse_error_N,y_inset_impulse,y_inset_impulse_error,bed_seed,F_AM_over_error,"
             "F_AM_impulse_over_error\n";
  // Group by D/d and bed (and, at D = 15 d, by density) for the fits; a run that two sweeps
  // share (the size sweep's D = 15 d ramps on the first bed are the unsteady sweep's) counts once.
  Fig4Runs g;
  std::set<fs::path> seen;
  for (const auto& r : runs) {
    if (!seen.insert(r.record.directory).second) continue;
    const double ratio = r.record.scene.intruder.diameter / r.record.scene.grains.diameter;
    const auto& a = r.measurement;
    const double fsi = a.initial.force.mean;
    per_run << r.sweep << "," << r.label << "," << ratio << "," << r.record.density_nominal << "," << r.record.density_measured << ","
            << a.acceleration << "," << fsi << "," << a.added_mass_force << "," << a.added_mass_force_error << "," << a.rho_v_gamma_nominal << ","
            << a.rho_v_gamma_measured << "," << a.rho_v_gamma_nominal / fsi << "," << a.added_mass_force / fsi << ","
            << a.added_mass_force_error / fsi << "," << a.impulse.added_mass_force << "," << a.impulse.added_mass_force_error << ","
            << a.impulse.added_mass_force / fsi << "," << a.impulse.added_mass_force_error / fsi << "," << r.record.scene.bed.seed << ","
            << a.added_mass_force / a.added_mass_force_error << "," << a.impulse.added_mass_force / a.impulse.added_mass_force_error << "\n";
    if (std::abs(r.record.density_nominal - 1000.0) < 1e-9 * 1000.0) {
      add_run(g.by_size[std::round(ratio * 1e6) / 1e6], r.record, a);
    }
    if (std::abs(ratio - 15.0) < 1e-9) {
      g.by_density_15[r.record.density_nominal].push_back(a);
      g.inset_x_hi = std::max(g.inset_x_hi, a.rho_v_gamma_nominal / fsi);
      for (const auto& [f, e] : {std::pair{a.added_mass_force, a.added_mass_force_error},
                                 std::pair{a.impulse.added_mass_force, a.impulse.added_mass_force_error}}) {
        g.inset_y_lo = std::min(g.inset_y_lo, (f - e) / fsi);
        g.inset_y_hi = std::max(g.inset_y_hi, (f + e) / fsi);
      }
    }
  }
  core::write_file_atomically(c.data_dir / (stem + "_runs.csv"), per_run.str());

  return g;
}


// The headline at D = 15 d: the paper's estimator's C_AM, beside the impulse's and the paper's.
void set_headline(nlohmann::json& j, const AddedMassFit& f, const SizePoint& point, const PointErrors& e) {
  j["cam"] = f.nominal.slope;
  j["cam_fit_error"] = f.nominal.standard_error;
  j["cam_error"] = e.paper;
  j["cam_half_width_95"] = f.nominal.half_width_95;
  j["cam_measured_density"] = f.measured.slope;
  j["cam_measured_density_error"] = f.measured.standard_error;
  j["cam_eq1"] = eq1_cam(1.0 / 15.0);
  j["cam_impulse"] = f.impulse_nominal.slope;
  j["cam_impulse_error"] = e.impulse;
  j["cam_paper"] = paper::kAddedMass;
  j["cam_paper_error"] = paper::kAddedMassError;
  j["density_used"] = "nominal: the paper's rho = 2 phi rho_g / 3";
  j["bed_spread"] = nullptr;
  if (point.beds.size() >= 2)
    j["bed_spread"] = {{"source", "the size sweep's beds at D = 15 d"}, {"beds", point.beds.size()}, {"between_beds", e.between_paper},
                       {"between_beds_impulse", e.between_impulse}};
}

// C_AM at each size (STEM.csv and j["points"]), the headline at D = 15 d, and the span of d/D.
nlohmann::json size_points(const Context& c, const Fig4Runs& g, const std::string& stem, double& d_over_D_lo, double& d_over_D_hi) {
  std::ostringstream cams;
  cams << csv_header(c, "Fig. 4: C_AM from the DEM (fit of F_AM = C_AM rho V Gamma through the origin over the runs at each D/d, rho = 1000) "
                   "with both densities, beside Eq. (1) with alpha = 1/4 + 2 d/D; cam_impulse: the impulse estimator on one clock (nominal rho), its window "
                   "closing relaxation_time_s = 5 T after the ramp, T (lag_time_s) the kernel (C_AM/T) exp(-t/T) fitted to the size's ramps on such windows, "
                   "F_Sf over the next 3 D of travel (at least 64 blocks); *_total_error: the fit's error and the spread between beds over sqrt(beds) in "
                   "quadrature; cpu_seconds: the runs' core time, beds not included; meets_precision_target: impulse total error <= max(0.05, 10% of C_AM); "
                   "cam_paper_common_tau: the paper's estimator over the size's ramps at Gamma = 500 m/s^2 (tau = 2 ms, at every size) on the same windows, "
                   "cam_lag_corrected: the same over 1 - (T/tau)(1 - exp(-tau/T)); runs_window_not_stationary: runs whose F_Si or F_Sf window drifts past "
                   "the stationarity test (|z| > 2.576), flagged and still fitted; cam_nominal, cam_measured: the paper's estimator over all the size's ramps "
                   "on the paper's windows; *_travel_window: the impulse on windows by travel (closing 1 D after the ramp, F_Sf the rest of the run)")
       << core::shortest_numbers << kSizePointColumns;
  nlohmann::json j;
  j["points"] = nlohmann::json::array();
  d_over_D_lo = d_over_D_hi = 1.0 / 15.0;
  for (const auto& [ratio, point] : g.by_size) {
    const MeasuredSize m = measure_size(ratio, eq1_cam(1.0 / ratio), point, cams);
    j["points"].push_back(m.json);
    d_over_D_lo = std::min(d_over_D_lo, 1.0 / ratio);
    d_over_D_hi = std::max(d_over_D_hi, 1.0 / ratio);
    if (std::abs(ratio - 15.0) < 1e-9) {
      set_headline(j, m.fit, point, m.errors);
      j["cam_impulse_one_clock"] = m.timed.cam;
      j["cam_impulse_one_clock_error"] = m.timed.cam_error;
    }
  }
  if (!j.contains("cam")) throw InvalidParameter("figure", "no run at D = 15 d with rho = 1000 kg/m^3 to give C_AM");
  j["rise_with_d_over_D"] = {{"impulse", rise_test(j["points"], "cam")}, {"paper_estimator", rise_test(j["points"], "cam_paper_estimator")},
                             {"note", "each estimator's points against Eq. (1) and against one flat C_AM (their weighted mean), chi^2 with total errors"}};
  // One bed is one realisation: where the preset has a single bed at D = 15 d and
  // scripts/bed_spread.sh has measured its C_AM on several, that spread joins the fit's error.
  const fs::path spread_file = c.data_dir / ("bed_spread" + c.suffix + ".csv");
  if (j["bed_spread"].is_null() && fs::exists(spread_file)) {
    const auto [cams, errors] = read_bed_spread_table(spread_file);
    const BedSpread b = bed_spread(cams, errors);
    j["bed_spread"] = {{"file", spread_file.string()}, {"beds", b.beds}, {"between_beds", b.between_beds}, {"mean", b.mean},
                       {"standard_error", b.standard_error}};
    j["cam_error"] = std::hypot(j["cam_fit_error"].get<double>(), b.between_beds);
  }
  j["deviation_from_paper_sigma"] = (j["cam"].get<double>() - paper::kAddedMass) / std::hypot(j["cam_error"].get<double>(), paper::kAddedMassError);
  nlohmann::json densities = nlohmann::json::array();
  for (const auto& [rho, list] : g.by_density_15) densities.push_back({{"density", rho}, {"fit", fit_json(fit_added_mass(list).nominal)}});
  j["densities_at_15d"] = densities;
  j["geometry_sensitivity"] = geometry_sensitivity(c);

  core::write_file_atomically(c.data_dir / (stem + ".csv"), cams.str());
  return j;
}

}  // namespace

// A_r and A_theta against (r - R)/D for each size, with the fit of A_r and the paper's law.
void draw_field_profiles(const Context& c, const std::string& figure, const std::string& profiles_csv, const nlohmann::json& field_points,
                         double x_max) {
  std::ostringstream gpf;
  gpf << "set datafile separator ','\nset xlabel '(r - R) / D'\nset ylabel 'amplitude'\nset grid\nset key top right font ',8'\nset xrange [0:" << x_max << "]\n"
      << "set title 'u/U = A_r cos {/Symbol q} e_r + A_{/Symbol q} sin {/Symbol q} e_{/Symbol q} around the intruder; solid: fit of A_r; "
         "dashed: the paper''s {/Symbol l}/D = 1/4 + 2 d/D' font ',10'\nplot ";
  // A_r in a full tone, A_theta in a light tone of the same hue: each size its hue, each
  // amplitude its own colour.
  const std::vector<std::pair<const char*, const char*>> tones = {
      {"#1f77b4", "#7fb8e0"}, {"#d62728", "#f08c8d"}, {"#2ca02c", "#98d98e"}, {"#ff7f0e", "#ffbf80"}, {"#9467bd", "#c9b3e0"}, {"#8c564b", "#c9a39b"}};
  for (std::size_t i = 0; i < field_points.size(); ++i) {
    const auto& p = field_points[i];
    const std::string label = num(std::round(p["d_over_D"].get<double>() * 1000) / 1000);
    const auto& [full, light] = tones[i % tones.size()];
    gpf << (i ? ", \\\n  " : "") << "'" << profiles_csv << "' index " << i << " using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '" << full
        << "' title 'A_r, d/D = " << label << "', '' index " << i << " using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '" << light << "' title 'A_{/Symbol q}, d/D = "
        << label << "', " << p["amplitude"].get<double>() << "*exp(-x/" << p["alpha"].get<double>() << ") lc rgb '" << full << "' notitle, exp(-x/"
        << p["alpha_law"].get<double>() << ") dt 2 lc rgb '" << full << "' notitle";
  }
  gpf << "\n";
  draw(c, figure, gpf.str());
}

// One sweep's measured fields: for each D, the decay length, the two C_AM it gives and the
// dilation against the shear (STEM_PART_field.csv, the profiles in STEM_PART_profiles.csv,
// drawn as STEM_PART_field), as the JSON's points.
nlohmann::json field_table(const Context& c, const std::string& sweep, const std::string& file, const std::string& what, double x_max) {
  const RunCache cache(c.cache_root);
  std::ostringstream fields, profiles;
  fields << csv_header(c, "Fig. 4: C_AM from the velocity field measured around the intruder (" + what +
                              "): Eq. (1) at the fitted lambda/D, and the quadrature of the measured A_r, A_theta; the field's dilation against its shear "
                              "rate; errors from 8 batches")
         << core::shortest_numbers
         << "d_over_D,alpha,alpha_error,alpha_law,amplitude,cam_eq1_fitted,cam_eq1_fitted_error,cam_field,cam_field_error,fit_rings,"
            "dilation_to_shear,dilation_to_shear_error,resolved\n";
  profiles << csv_header(c, "The measured amplitudes A_r(r), A_theta(r) on rings about the intruder (" + what + "), for each D (one block per D)")
           << core::shortest_numbers << "d_over_D,r_minus_R_over_D,A_r,A_r_error,A_theta,A_theta_error,count\n";
  nlohmann::json points = nlohmann::json::array();
  for (const SweepRun* run : usable_runs(c, sweep)) {
    const MeasuredField m = read_measured_field(cache.run_directory(run->scene));
    const double ratio = run->scene.grains.diameter / run->scene.intruder.diameter;
    const double alpha_law = theory::SizeRatioLaw{}.alpha(ratio);
    const bool resolved = m.resolved();
    fields << ratio << "," << m.alpha << "," << m.alpha_error << "," << alpha_law << "," << m.amplitude << "," << m.cam_eq1 << "," << m.cam_eq1_error << ","
           << m.cam_table << "," << m.cam_table_error << "," << m.fit_rings << "," << m.dilation_to_shear << "," << m.dilation_to_shear_error << "," << resolved << "\n";
    for (const auto& r : m.rings)
      profiles << ratio << "," << r.r_over_D - 0.5 << "," << r.radial << "," << r.radial_error << "," << r.azimuthal << "," << r.azimuthal_error << ","
               << r.count << "\n";
    profiles << "\n\n";
    points.push_back({{"d_over_D", ratio}, {"alpha", m.alpha}, {"amplitude", m.amplitude}, {"alpha_error", m.alpha_error}, {"alpha_law", alpha_law},
                      {"cam_eq1_fitted", m.cam_eq1}, {"cam_eq1_fitted_error", m.cam_eq1_error}, {"cam_field", m.cam_table},
                      {"cam_field_error", m.cam_table_error}, {"fit_rings", m.fit_rings}, {"dilation_to_shear", m.dilation_to_shear},
                      {"dilation_to_shear_error", m.dilation_to_shear_error}, {"resolved", resolved}});
  }
  core::write_file_atomically(c.data_dir / (file + "_field.csv"), fields.str());
  core::write_file_atomically(c.data_dir / (file + "_profiles.csv"), profiles.str());
  if (!points.empty()) draw_field_profiles(c, file + "_field", file + "_profiles.csv", points, x_max);
  return points;
}

// lambda = a D + b d over the sizes' measured decay lengths (j["lambda_law"]), beside the
// paper's a = 1/4, b = 2; absent below three sizes.
nlohmann::json lambda_law(const nlohmann::json& points) {
  std::vector<double> x, y, e;
  for (const auto& p : points) {
    if (!p["resolved"].get<bool>() || !(p["alpha_error"].get<double>() > 0.0)) continue;  // unresolved decay lengths stay out
    x.push_back(p["d_over_D"].get<double>());
    y.push_back(p["alpha"].get<double>());
    e.push_back(p["alpha_error"].get<double>());
  }
  if (x.size() < 3) return nullptr;
  const DecayLengthLaw law = fit_decay_length_law(x, y, e);
  return {{"a", law.a}, {"a_error", law.a_error}, {"b", law.b}, {"b_error", law.b_error}, {"covariance", law.covariance},
          {"chi2", law.chi2}, {"points", law.points}, {"a_paper", 0.25}, {"b_paper", 2.0}};
}

namespace {

// The measured field: on the fixed bed at a few D (j["field"], STEM_field.csv; at D = 15 d
// the headline), and where the preset has it on the size sweep's beds at every D
// (j["size_field"], STEM_size_field.csv) with the law lambda = a D + b d fitted to it.
void measured_field(const Context& c, const std::string& stem, nlohmann::json& j) {
  j["field"] = field_table(c, "field", stem, "steady runs at U = 1 m/s on the preset's bed, whole rings", 1.5);
  for (const auto& p : j["field"])
    if (std::abs(p["d_over_D"].get<double>() - 1.0 / 15.0) < 1e-9) {
      j["cam_field"] = p["cam_field"];
      j["cam_field_error"] = p["cam_field_error"];
      j["alpha_measured"] = p["alpha"];
      j["alpha_measured_error"] = p["alpha_error"];
    }
  if (!c.sweeps.count("size-field")) return;
  j["size_field"] = field_table(c, "size-field", stem + "_size", "steady runs at U = 1 m/s on the size sweep's beds, grains below the intruder", 3.0);
  j["lambda_law"] = lambda_law(j["size_field"]);
  std::ostringstream law;
  law << csv_header(c, "lambda = a D + b d fitted to the decay lengths of " + stem + "_size_field.csv (weighted by their errors, scaled by sqrt(chi^2/dof) "
                       "where that exceeds 1); the paper's law: a = 1/4, b = 2")
      << core::shortest_numbers << "a,a_error,b,b_error,covariance,chi2,points\n";
  if (const auto& l = j["lambda_law"]; !l.is_null())
    law << l["a"].get<double>() << "," << l["a_error"].get<double>() << "," << l["b"].get<double>() << "," << l["b_error"].get<double>() << ","
        << l["covariance"].get<double>() << "," << l["chi2"].get<double>() << "," << l["points"].get<long>() << "\n";
  core::write_file_atomically(c.data_dir / (stem + "_lambda_law.csv"), law.str());
}

// Eq. (1) against d/D (STEM_theory.csv).
void write_theory_curve(const Context& c, const std::string& stem) {
  std::ostringstream curve;
  curve << csv_header(c, "Fig. 4: Eq. (1), C_AM(d/D) with alpha = 1/4 + 2 d/D") << core::shortest_numbers << "d_over_D,eq1\n";
  for (int i = 0; i <= 200; ++i) {
    const double ratio = std::pow(10.0, -3.0 + 3.0 * i / 200.0);
    curve << ratio << "," << eq1_cam(ratio) << "\n";
  }
  core::write_file_atomically(c.data_dir / (stem + "_theory.csv"), curve.str());
}

// Fig. 4's axes, fitted to the data: a factor 1.6 either side of its d/D, labelled ticks on
// both log axes.
struct Fig4Axes {
  double x_lo, x_hi, y_lo, y_hi;
  std::string xtics, ytics;
};
Fig4Axes fig4_axes(const nlohmann::json& j, double d_over_D_lo, double d_over_D_hi) {
  std::ostringstream xtics, ytics;
  const double x_lo = d_over_D_lo / 1.6, x_hi = d_over_D_hi * 1.6;
  for (double t : {0.01, 0.02, 0.03, 0.05, 0.1, 0.2, 0.3, 0.5, 1.0})
    if (t >= x_lo && t <= x_hi) xtics << (xtics.tellp() > 0 ? "," : "") << "'" << num(t) << "' " << t;
  // The y range spans every point's error bar and Eq. (1) over the x range, and keeps what
  // lies under the inset (the left kInsetWidth of the x axis) below it (the lower
  // kBelowInset of the y axis).
  constexpr double kInsetWidth = 0.55, kBelowInset = 0.42;
  const auto under_inset = [&](double x) { return std::log(x / x_lo) <= kInsetWidth * std::log(x_hi / x_lo); };
  double y_lo = 0.7, y_hi = eq1_cam(x_hi), y_hi_under_inset = 0.0;
  const auto span = [&](double x, double v, double e) {
    y_lo = std::min(y_lo, std::max(v - e, 0.5 * v));
    y_hi = std::max(y_hi, v + e);
    if (under_inset(x)) y_hi_under_inset = std::max(y_hi_under_inset, v + e);
  };
  for (const auto& p : j["points"])
    for (const char* key : {"cam", "cam_paper_estimator"}) span(p["d_over_D"].get<double>(), p[key].get<double>(), p[std::string(key) + "_error"].get<double>());
  for (const char* table : {"field", "size_field"})
    if (j.contains(table))
      for (const auto& f : j[table])
        for (const char* key : {"cam_field", "cam_eq1_fitted"}) {
          const double v = f[key].get<double>(), e = f[std::string(key) + "_error"].get<double>();
          if (f["resolved"].get<bool>()) span(f["d_over_D"].get<double>(), v, e);
        }
  for (int i = 0; i <= 100; ++i) {
    const double x = x_lo * std::pow(x_hi / x_lo, i / 100.0);
    if (under_inset(x)) y_hi_under_inset = std::max(y_hi_under_inset, eq1_cam(x));
  }
  y_lo *= 0.85;
  y_hi = std::max(y_hi * 1.2, y_lo * std::pow(y_hi_under_inset / y_lo, 1.0 / kBelowInset));
  for (double t : {0.2, 0.3, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0, 5.0, 7.0, 10.0, 15.0, 20.0, 30.0})
    if (t >= y_lo && t <= y_hi) ytics << (ytics.tellp() > 0 ? "," : "") << "'" << num(t) << "' " << t;
  return {x_lo, x_hi, y_lo, y_hi, xtics.str(), ytics.str()};
}

// Fig. 4 with its inset: the paper's estimator drawn open, the impulse's filled, one colour
// a series.
void draw_fig4(const Context& c, const std::string& stem, const nlohmann::json& j, const Fig4Runs& g, const Fig4Axes& a) {
  // The data files' columns by the names their headers give them (set datafile columnheaders).
  static constexpr const char* kInsetRuns = "column(\"D_over_d\")==15 && column(\"density_nominal\")==1000";
  static constexpr const char* kInsetOtherDensities = "column(\"D_over_d\")==15 && column(\"density_nominal\")!=1000";
  const bool other_densities = g.by_density_15.size() > 1;
  // The measured field at every size where the preset has it, else on the fixed bed.
  const bool every_size = j.contains("size_field") && !j["size_field"].empty();
  const std::string field_csv = stem + (every_size ? "_size_field.csv" : "_field.csv");
  const std::string field_where = every_size ? "measured field (beds scaled to D)" : "measured field";
  std::ostringstream gp;
  gp << "set datafile separator ','\nset datafile columnheaders\nset multiplot\nset logscale xy\nset xrange [" << a.x_lo << ":" << a.x_hi << "]\nset yrange [" << a.y_lo << ":" << a.y_hi << "]\n"
     << "set xtics (" << a.xtics << ")\nset ytics (" << a.ytics << ")\nset xlabel 'd/D'\nset ylabel 'C_{AM}'\n"
     << "set key top right font ',9'\nset grid\n"
     << "set title 'C_{AM} against d/D: DEM fits over each size''s ramps, {/Symbol r} nominal (with the bed''s measured {/Symbol r}: about 10% higher, in the data)' font ',10'\n"
     << "plot '" << stem << "_theory.csv' using \"d_over_D\":\"eq1\" with lines lw 2 lc 'black' title 'Eq. (1), {/Symbol l} = D/4 + 2d', \\\n"
     << "  '" << stem << ".csv' using \"d_over_D\":\"cam_impulse\":\"cam_impulse_total_error\" with yerrorbars pt 7 ps 1.3 lc 'blue' title 'DEM, impulse estimator (window: the ramp + 5 T)', \\\n"
     << "  '' using \"d_over_D\":\"cam_nominal\":\"cam_nominal_total_error\" with yerrorbars pt 6 ps 1.3 lc 'red' title 'DEM, the paper''s estimator', \\\n"
     << "  '' using \"d_over_D\":\"cam_paper_common_tau\":\"cam_paper_common_tau_error\" with yerrorbars pt 4 ps 1.1 lc 'dark-red' title 'DEM, the paper''s estimator at tau = 2 ms', \\\n"
     << "  '' using \"d_over_D\":\"cam_lag_corrected\":\"cam_lag_corrected_error\" with yerrorbars pt 5 ps 1.1 lc 'purple' title 'the same, corrected for the lag T', \\\n"
     << "  '" << field_csv << "' using \"d_over_D\":(column(\"resolved\") > 0 ? column(\"cam_field\") : NaN):\"cam_field_error\" with yerrorbars pt 9 ps 1.3 lc 'dark-green' title '" << field_where << ", quadrature', \\\n"
     << "  '' using \"d_over_D\":(column(\"resolved\") > 0 ? column(\"cam_eq1_fitted\") : NaN):\"cam_eq1_fitted_error\" with yerrorbars pt 8 ps 1.3 lc 'dark-orange' title '" << field_where << ", Eq. (1) at its {/Symbol l}', \\\n"
     << "  '-' using 1:2:3 with yerrorbars pt 4 ps 1.3 lc 'gray40' title 'paper: 0.8 +- 0.1 at D = 15 d (drawn at 1.1 d/D)'\nd_over_D,cam,cam_error\n" << 1.1 / 15.0 << ",0.8,0.1\ne\n"
     << "unset title\nset object 1 rectangle from screen 0.08,0.48 to screen 0.53,0.92 behind fillcolor rgb 'white' fillstyle solid noborder\n"
     << "set origin 0.1,0.5\nset size 0.42,0.42\nunset logscale\n";
  if (g.inset_x_hi > 0.0 && g.inset_y_hi > g.inset_y_lo)
    gp << "set xrange [0:" << 1.05 * g.inset_x_hi << "]\nset yrange [" << g.inset_y_lo - 0.05 * (g.inset_y_hi - g.inset_y_lo) << ":" << 1.1 * g.inset_y_hi << "]\n";
  else
    gp << "set autoscale\n";
  gp << "set xtics auto\nset ytics auto\n"
     << "set xlabel '{/Symbol r} V {/Symbol G} / F_{Si}' offset 0,0.8\n"
     << "set ylabel 'F_{AM} / F_{Si}' offset 1.5,0\nset key top left font ',8'\n"
     << "plot '" << stem << "_runs.csv' using (" << kInsetRuns << " ? column(\"x_inset\") : NaN):\"y_inset_impulse\":\"y_inset_impulse_error\" with yerrorbars pt 7 lc 'blue' title 'impulse, {/Symbol r} = 10^3 kg/m^3', \\\n"
     << "  '' using (" << kInsetRuns << " ? column(\"x_inset\") : NaN):\"y_inset\":\"y_inset_error\" with yerrorbars pt 6 lc 'red' title 'paper''s, {/Symbol r} = 10^3 kg/m^3', \\\n";
  if (other_densities)
    gp << "  '' using (" << kInsetOtherDensities << " ? column(\"x_inset\") : NaN):\"y_inset\":\"y_inset_error\" with yerrorbars pt 4 lc 'dark-green' title 'paper''s, {/Symbol r} = 10^2, 10^4 kg/m^3', \\\n";
  gp << "  0.8*x dt 2 lc 'gray40' title '0.8 (paper)', " << j["cam"].get<double>() << "*x lc 'red' title 'fit, paper''s', "
     << j["cam_impulse"].get<double>() << "*x lc 'blue' title 'fit, impulse'\n";
  draw(c, stem, gp.str());
}

}  // namespace

nlohmann::json fig4(const Context& c) {
  const std::string stem = "fig4" + c.suffix;
  const Fig4Runs g = group_runs(c, stem);
  double d_over_D_lo = 0.0, d_over_D_hi = 0.0;
  nlohmann::json j = size_points(c, g, stem, d_over_D_lo, d_over_D_hi);
  measured_field(c, stem, j);
  write_theory_curve(c, stem);
  draw_fig4(c, stem, j, g, fig4_axes(j, d_over_D_lo, d_over_D_hi));
  return j;
}

}  // namespace detail
}  // namespace addedmass::compare
