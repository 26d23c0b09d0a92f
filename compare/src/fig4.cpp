#include "addedmass/compare/figures.hpp"
#include "figure_parts.hpp"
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

#include "addedmass/common/files.hpp"
#include "addedmass/compare/analysis.hpp"
#include "addedmass/compare/field.hpp"
#include "addedmass/compare/sweep.hpp"
#include "addedmass/theory/closed_form.hpp"
#include "addedmass/core/error.hpp"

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


nlohmann::json fit_json(const ProportionalFit& f) {
  return {{"cam", f.slope}, {"cam_error", f.standard_error}, {"half_width_95", f.half_width_95}, {"half_width_95_student", f.half_width_95_student}, {"chi2_per_dof", f.chi2_per_dof}, {"runs", f.points}};
}

}  // namespace

nlohmann::json fig4(const Context& c) {
  const auto runs = unsteady_runs(c, {"unsteady", "density", "size"});
  const std::string stem = "fig4" + c.suffix;
  std::ostringstream per_run;
  per_run << common::csv_header("Fig. 4 inset: F_AM = <F>_tau - (F_Si + F_Sf)/2 of each run against rho V Gamma, both over F_Si, and the impulse "
                      "estimator's F_AM = J / tau (analysis.hpp); rho nominal (the paper's 2 phi rho_g / 3); errors one standard error")
          << std::setprecision(10)
          << "sweep,label,D_over_d,density_nominal,density_measured,gamma,F_Si_N,F_AM_N,F_AM_error_N,rhoVGamma_nominal_N,rhoVGamma_measured_N,"
             "x_inset,y_inset,y_inset_error,F_AM_impulse_N,F_AM_impulse_error_N,y_inset_impulse,y_inset_impulse_error\n";
  // Group by D/d (and, at D = 15 d, by density) for the fits.
  std::map<double, std::vector<AddedMassMeasurement>> by_size;
  std::map<double, std::vector<AddedMassMeasurement>> by_density_15;
  for (const auto& r : runs) {
    const double ratio = r.record.scene.intruder.diameter / r.record.scene.grains.diameter;
    const auto& a = r.measurement;
    const double fsi = a.initial.force.mean;
    per_run << r.sweep << "," << r.label << "," << ratio << "," << r.record.density_nominal << "," << r.record.density_measured << ","
            << a.acceleration << "," << fsi << "," << a.added_mass_force << "," << a.added_mass_force_error << "," << a.rho_v_gamma_nominal << ","
            << a.rho_v_gamma_measured << "," << a.rho_v_gamma_nominal / fsi << "," << a.added_mass_force / fsi << ","
            << a.added_mass_force_error / fsi << "," << a.impulse.added_mass_force << "," << a.impulse.added_mass_force_error << ","
            << a.impulse.added_mass_force / fsi << "," << a.impulse.added_mass_force_error / fsi << "\n";
    if (std::abs(r.record.density_nominal - 1000.0) < 1e-9 * 1000.0) by_size[std::round(ratio * 1e6) / 1e6].push_back(a);
    if (std::abs(ratio - 15.0) < 1e-9) by_density_15[r.record.density_nominal].push_back(a);
  }
  common::write_file_atomically(c.data_dir / (stem + "_runs.csv"), per_run.str());

  std::ostringstream cams;
  cams << common::csv_header("Fig. 4: C_AM from the DEM (fit of F_AM = C_AM rho V Gamma through the origin over the runs at each D/d, rho = 1000) "
                   "with both densities, beside Eq. (1) with alpha = 1/4 + 2 d/D; cam_impulse: the impulse estimator's fit, nominal rho")
       << std::setprecision(10)
       << "d_over_D,cam_nominal,cam_nominal_error,cam_nominal_half_width_95,cam_measured,cam_measured_error,runs,chi2_per_dof,eq1,cam_impulse,cam_impulse_error\n";
  nlohmann::json j;
  j["points"] = nlohmann::json::array();
  double d_over_D_lo = 1.0 / 15.0, d_over_D_hi = 1.0 / 15.0;  // the data's span, for the axes
  for (const auto& [ratio, list] : by_size) {
    const AddedMassFit f = fit_added_mass(list);
    cams << 1.0 / ratio << "," << f.nominal.slope << "," << f.nominal.standard_error << "," << f.nominal.half_width_95 << "," << f.measured.slope << ","
         << f.measured.standard_error << "," << f.nominal.points << "," << f.nominal.chi2_per_dof << "," << eq1_cam(1.0 / ratio) << ","
         << f.impulse_nominal.slope << "," << f.impulse_nominal.standard_error << "\n";
    d_over_D_lo = std::min(d_over_D_lo, 1.0 / ratio);
    d_over_D_hi = std::max(d_over_D_hi, 1.0 / ratio);
    // Both estimators: the paper's (nominal, measured) and the impulse's (analysis.hpp).
    j["points"].push_back({{"d_over_D", 1.0 / ratio},
                           {"nominal", fit_json(f.nominal)},
                           {"measured", fit_json(f.measured)},
                           {"impulse_nominal", fit_json(f.impulse_nominal)},
                           {"impulse_measured", fit_json(f.impulse_measured)},
                           {"eq1", eq1_cam(1.0 / ratio)}});
    if (std::abs(ratio - 15.0) < 1e-9) {
      j["cam"] = f.nominal.slope;
      j["cam_error"] = f.nominal.standard_error;
      j["cam_half_width_95"] = f.nominal.half_width_95;
      j["cam_measured_density"] = f.measured.slope;
      j["cam_measured_density_error"] = f.measured.standard_error;
      j["cam_eq1"] = eq1_cam(1.0 / 15.0);
      j["cam_impulse"] = f.impulse_nominal.slope;
      j["cam_impulse_error"] = f.impulse_nominal.standard_error;
      j["cam_paper"] = paper::kAddedMass;
      j["cam_paper_error"] = paper::kAddedMassError;
      j["deviation_from_paper_sigma"] = (f.nominal.slope - paper::kAddedMass) / std::hypot(f.nominal.standard_error, paper::kAddedMassError);
      j["density_used"] = "nominal: the paper's rho = 2 phi rho_g / 3";
    }
  }
  if (!j.contains("cam")) throw InvalidParameter("figure", "no run at D = 15 d with rho = 1000 kg/m^3 to give C_AM");
  // One bed is one realisation: where scripts/bed_spread.sh has measured this preset's C_AM
  // on several beds, the spread between them joins the fit's error in quadrature.
  j["cam_fit_error"] = j["cam_error"];
  j["bed_spread"] = nullptr;
  const fs::path spread_file = c.data_dir / ("bed_spread" + c.suffix + ".csv");
  if (fs::exists(spread_file)) {
    const auto [cams, errors] = read_bed_spread_table(spread_file);
    const BedSpread b = bed_spread(cams, errors);
    j["bed_spread"] = {{"file", spread_file.string()}, {"beds", b.beds}, {"between_beds", b.between_beds}, {"mean", b.mean},
                       {"standard_error", b.standard_error}};
    j["cam_error"] = std::hypot(j["cam_fit_error"].get<double>(), b.between_beds);
    j["deviation_from_paper_sigma"] = (j["cam"].get<double>() - paper::kAddedMass) / std::hypot(j["cam_error"].get<double>(), paper::kAddedMassError);
  }
  nlohmann::json densities = nlohmann::json::array();
  for (const auto& [rho, list] : by_density_15) densities.push_back({{"density", rho}, {"fit", fit_json(fit_added_mass(list).nominal)}});
  j["densities_at_15d"] = densities;
  common::write_file_atomically(c.data_dir / (stem + ".csv"), cams.str());

  // The measured field: for each D, the decay length and the two C_AM it gives.
  const RunCache cache(c.cache_root);
  std::ostringstream fields, profiles;
  fields << common::csv_header("Fig. 4: C_AM from the velocity field measured around the intruder (steady runs at U = 1 m/s): Eq. (1) at the fitted "
                     "lambda/D, and the quadrature of the measured A_r, A_theta; errors from 8 batches")
         << std::setprecision(10) << "d_over_D,alpha,alpha_error,amplitude,cam_eq1_fitted,cam_eq1_fitted_error,cam_field,cam_field_error,fit_rings\n";
  profiles << common::csv_header("The measured amplitudes A_r(r), A_theta(r) on rings about the intruder, for each D (one block per D)") << std::setprecision(10)
           << "d_over_D,r_minus_R_over_D,A_r,A_r_error,A_theta,A_theta_error,count\n";
  nlohmann::json field_points = nlohmann::json::array();
  for (const SweepRun* run : usable_runs(c, "field")) {
    const MeasuredField m = read_measured_field(cache.run_directory(run->scene));
    const double ratio = run->scene.grains.diameter / run->scene.intruder.diameter;
    fields << ratio << "," << m.alpha << "," << m.alpha_error << "," << m.amplitude << "," << m.cam_eq1 << "," << m.cam_eq1_error << "," << m.cam_table << ","
           << m.cam_table_error << "," << m.fit_rings << "\n";
    for (const auto& r : m.rings)
      profiles << ratio << "," << r.r_over_D - 0.5 << "," << r.radial << "," << r.radial_error << "," << r.azimuthal << "," << r.azimuthal_error << ","
               << r.count << "\n";
    profiles << "\n\n";
    field_points.push_back({{"d_over_D", ratio}, {"alpha", m.alpha}, {"amplitude", m.amplitude}, {"alpha_error", m.alpha_error}, {"alpha_law", theory::SizeRatioLaw{}.alpha(ratio)},
                            {"cam_eq1_fitted", m.cam_eq1}, {"cam_eq1_fitted_error", m.cam_eq1_error}, {"cam_field", m.cam_table},
                            {"cam_field_error", m.cam_table_error}});
    if (std::abs(ratio - 1.0 / 15.0) < 1e-9) {
      j["cam_field"] = m.cam_table;
      j["cam_field_error"] = m.cam_table_error;
      j["alpha_measured"] = m.alpha;
      j["alpha_measured_error"] = m.alpha_error;
    }
  }
  j["field"] = field_points;
  common::write_file_atomically(c.data_dir / (stem + "_field.csv"), fields.str());
  common::write_file_atomically(c.data_dir / (stem + "_profiles.csv"), profiles.str());
  std::ostringstream gpf;
  if (!field_points.empty()) {
  gpf << "set datafile separator ','\nset xlabel '(r - R) / D'\nset ylabel 'amplitude'\nset grid\nset key top right\nset xrange [0:1.5]\n"
      << "set title 'u/U = A_r cos {/Symbol q} e_r + A_{/Symbol q} sin {/Symbol q} e_{/Symbol q} around the intruder; solid: fit of A_r; "
         "dashed: the paper''s {/Symbol l}/D = 1/4 + 2 d/D' font ',10'\nplot ";
  for (std::size_t i = 0; i < field_points.size(); ++i) {
    const auto& p = field_points[i];
    const std::string label = num(std::round(p["d_over_D"].get<double>() * 1000) / 1000);
    gpf << (i ? ", \\\n  " : "") << "'" << stem << "_profiles.csv' index " << i << " using 2:3:4 with yerrorbars pt 7 ps 0.6 lc " << i + 1
        << " title 'A_r, d/D = " << label << "', '' index " << i << " using 2:5:6 with yerrorbars pt 6 ps 0.6 lc " << i + 1 << " title 'A_{/Symbol q}, d/D = "
        << label << "', " << p["amplitude"].get<double>() << "*exp(-x/" << p["alpha"].get<double>() << ") lc " << i + 1 << " notitle, exp(-x/"
        << p["alpha_law"].get<double>() << ") dt 2 lc " << i + 1 << " notitle";
  }
  gpf << "\n";
  draw(c, stem + "_field", gpf.str());
  }

  std::ostringstream curve;
  curve << common::csv_header("Fig. 4: Eq. (1), C_AM(d/D) with alpha = 1/4 + 2 d/D") << std::setprecision(10) << "d_over_D,eq1\n";
  for (int i = 0; i <= 200; ++i) {
    const double ratio = std::pow(10.0, -3.0 + 3.0 * i / 200.0);
    curve << ratio << "," << eq1_cam(ratio) << "\n";
  }
  common::write_file_atomically(c.data_dir / (stem + "_theory.csv"), curve.str());
  // Axes fitted to the data: a factor 1.6 either side of its d/D, labelled ticks on both
  // log axes; the paper's estimator drawn open, the impulse's filled, one colour a series.
  std::ostringstream xtics, ytics;
  const double x_lo = d_over_D_lo / 1.6, x_hi = std::min(1.0, d_over_D_hi * 1.6);
  for (double t : {0.01, 0.02, 0.03, 0.05, 0.1, 0.2, 0.3, 0.5, 1.0})
    if (t >= x_lo && t <= x_hi) xtics << (xtics.tellp() > 0 ? "," : "") << "'" << num(t) << "' " << t;
  for (double t : {0.3, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0, 5.0}) ytics << (ytics.tellp() > 0 ? "," : "") << "'" << num(t) << "' " << t;
  const bool other_densities = by_density_15.size() > 1;
  std::ostringstream gp;
  gp << "set datafile separator ','\nset multiplot\nset logscale xy\nset xrange [" << x_lo << ":" << x_hi << "]\nset yrange [0.3:5]\n"
     << "set xtics (" << xtics.str() << ")\nset ytics (" << ytics.str() << ")\nset xlabel 'd/D'\nset ylabel 'C_{AM}'\n"
     << "set key top right font ',9'\nset grid\n"
     << "set title 'C_{AM} against d/D: DEM fits over each size''s ramps, {/Symbol r} nominal (with the bed''s measured {/Symbol r}: about 10% higher, in the data)' font ',10'\n"
     << "plot '" << stem << "_theory.csv' using 1:2 with lines lw 2 lc 'black' title 'Eq. (1), {/Symbol l} = D/4 + 2d', \\\n"
     << "  '" << stem << ".csv' using 1:10:11 with yerrorbars pt 7 ps 1.3 lc 'blue' title 'DEM, impulse estimator', \\\n"
     << "  '' using 1:2:3 with yerrorbars pt 6 ps 1.3 lc 'red' title 'DEM, the paper''s estimator', \\\n"
     << "  '" << stem << "_field.csv' using 1:7:8 with yerrorbars pt 9 ps 1.3 lc 'dark-green' title 'measured field, quadrature', \\\n"
     << "  '' using 1:5:6 with yerrorbars pt 8 ps 1.3 lc 'dark-orange' title 'measured field, Eq. (1) at its {/Symbol l}', \\\n"
     << "  '-' using 1:2:3 with yerrorbars pt 4 ps 1.3 lc 'gray40' title 'paper: 0.8 +- 0.1 at D = 15 d (drawn at 1.1 d/D)'\n" << 1.1 / 15.0 << ",0.8,0.1\ne\n"
     << "unset title\nset origin 0.1,0.5\nset size 0.42,0.42\nunset logscale\nset autoscale\nset xtics auto\nset ytics auto\n"
     << "set xlabel '{/Symbol r} V {/Symbol G} / F_{Si}' offset 0,0.8\n"
     << "set ylabel 'F_{AM} / F_{Si}' offset 1.5,0\nset key top left font ',8'\n"
     << "plot '" << stem << "_runs.csv' using ($3==15 && $4==1000 ? $12 : NaN):17:18 with yerrorbars pt 7 lc 'blue' title 'impulse, {/Symbol r} = 10^3 kg/m^3', \\\n"
     << "  '' using ($3==15 && $4==1000 ? $12 : NaN):13:14 with yerrorbars pt 6 lc 'red' title 'paper''s, {/Symbol r} = 10^3 kg/m^3', \\\n";
  if (other_densities)
    gp << "  '' using ($3==15 && $4!=1000 ? $12 : NaN):13:14 with yerrorbars pt 4 lc 'dark-green' title 'paper''s, {/Symbol r} = 10^2, 10^4 kg/m^3', \\\n";
  gp << "  0.8*x dt 2 lc 'gray40' title '0.8 (paper)', " << j["cam"].get<double>() << "*x lc 'red' title 'fit, paper''s', "
     << j["cam_impulse"].get<double>() << "*x lc 'blue' title 'fit, impulse'\n";
  draw(c, stem, gp.str());
  return j;
}

}  // namespace detail
}  // namespace addedmass::compare
