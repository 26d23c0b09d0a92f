// The sphere's figure (paper preset): C_AM against d/D for a sphere in 3D beside the
// sphere's Eq. (1), what the periodic width does, the cylinder across the width against the
// disk, and the disk and the sphere on one figure.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "addedmass/compare/analysis/estimators.hpp"
#include "addedmass/core/error.hpp"
#include "addedmass/core/files.hpp"
#include "addedmass/core/format.hpp"
#include "detail/figure_parts.hpp"
#include "detail/size_point.hpp"

namespace addedmass::compare::detail {
namespace {
namespace fs = std::filesystem;
using core::InvalidParameter;

double size_ratio(const model::Scene& s) { return std::round(s.intruder.diameter / s.grains.diameter * 1e6) / 1e6; }

// A quantity over beds: the beds' mean and its error, the larger of the spread's s / sqrt(n)
// (the packing's realisations) and the windows' own errors propagated to the mean.
struct OverBeds {
  double mean = 0.0, error = 0.0;
  long beds = 0;
};
OverBeds over_beds(const std::vector<double>& values, const std::vector<double>& errors) {
  OverBeds o;
  o.beds = static_cast<long>(values.size());
  if (values.empty()) return o;
  double sum_squares = 0.0;
  for (double e : errors) sum_squares += e * e;
  o.mean = values.front();
  o.error = std::sqrt(sum_squares) / static_cast<double>(values.size());
  if (values.size() >= 2) {
    const BedSpread spread = bed_spread(values, errors);
    o.mean = spread.mean;
    o.error = std::max(o.error, spread.standard_error);
  }
  return o;
}

// A steady window's drag over its force scale rho g h D w (nominal rho).
std::pair<double, double> scaled(const SteadyForce& f) { return {f.force.mean / f.force_scale_nominal, f.force.standard_error / f.force_scale_nominal}; }

// A sweep's runs of one body: its ramps, and its steady drags by speed (each bed's scaled
// drag and error), told apart by the label ("-U-" for a steady run).
struct BedValues {
  std::vector<double> values, errors;
};
using SteadyBySpeed = std::map<double, BedValues>;
void add_record(const std::string& label, const ForceRecord& r, SizePoint& ramps, SteadyBySpeed& steady) {
  if (label.find("-U-") == std::string::npos) return add_run(ramps, r, added_mass_force(r));
  const auto [value, error] = scaled(steady_force(r));
  steady[r.scene.motion.speed].values.push_back(value);
  steady[r.scene.motion.speed].errors.push_back(error);
}

// Per bed, the mean of `window`'s scaled drag over the bed's ramps; then over the beds.
template <class Window>
OverBeds ramp_drag(const SizePoint& point, Window window) {
  std::vector<double> values, errors;
  for (const auto& [seed, list] : point.beds) {
    double v = 0.0, e = 0.0;
    for (const AddedMassMeasurement& a : list) {
      const auto [value, error] = scaled(window(a));
      v += value / static_cast<double>(list.size());
      e += error / static_cast<double>(list.size());
    }
    values.push_back(v);
    errors.push_back(e);
  }
  return over_beds(values, errors);
}

nlohmann::json over_beds_json(const OverBeds& o) { return {{"value", o.mean}, {"error", o.error}, {"beds", o.beds}}; }

// The sphere's C_AM at each D/d (STEM.csv and the JSON's points) beside the sphere's Eq. (1).
nlohmann::json sphere_sizes(const Context& c, const std::string& stem) {
  std::map<double, SizePoint> by_size;
  for (const auto& r : unsteady_runs(c, {"sphere-size"})) add_run(by_size[size_ratio(r.record.scene)], r.record, r.measurement);
  if (by_size.empty()) throw InvalidParameter("figure", "no finished run in the sphere-size sweep yet");
  std::ostringstream rows;
  rows << csv_header(c, "The sphere's C_AM against d/D (3D, periodic width W = 3 D): the columns of fig4_paper.csv, measured the same way (its "
                        "header says what each holds), with eq1 here the sphere's Eq. (1) in the same field, alpha = 1/4 + 2 d/D, V = pi D^3 / 6")
       << core::shortest_numbers << kSizePointColumns;
  nlohmann::json points = nlohmann::json::array();
  for (const auto& [ratio, point] : by_size) points.push_back(measure_size(ratio, eq1_sphere_cam(1.0 / ratio), point, rows).json);
  core::write_file_atomically(c.data_dir / (stem + ".csv"), rows.str());
  return points;
}

// The ramps' C_AM of one set (both estimators on one clock, T) as a row's last columns.
nlohmann::json cam_columns(double ratio, double theory_cam, const SizePoint& ramps, std::ostream& csv) {
  if (ramps.all.empty()) {
    csv << ",,,,,,,";
    return nullptr;
  }
  std::ostringstream discarded;
  const MeasuredSize m = measure_size(ratio, theory_cam, ramps, discarded);
  const auto& j = m.json;
  csv << "," << j["cam"].get<double>() << "," << j["cam_error"].get<double>() << "," << j["cam_paper_estimator"].get<double>() << ","
      << j["cam_paper_estimator_error"].get<double>() << "," << j["lag_time_s"].get<double>() << "," << j["lag_time_error_s"].get<double>() << ","
      << ramps.all.size();
  return j;
}
constexpr const char* kCamColumns = "cam_impulse,cam_impulse_error,cam_paper_estimator,cam_paper_estimator_error,lag_time_s,lag_time_error_s,ramps";

// What the periodic width does at D = 5 d (the sphere-width sweep): for each W, the steady
// drag at U = 1 and 2 m/s over rho g h D^2 across the beds, and C_AM from the ramps.
nlohmann::json width_table(const Context& c, const std::string& stem) {
  if (!c.sweeps.count("sphere-width") || usable_runs(c, "sphere-width").empty()) return nullptr;
  struct Width {
    double ratio = 0.0;
    SteadyBySpeed steady;
    SizePoint ramps;
  };
  std::map<double, Width> widths;  // by W / D
  for (const auto& [label, r] : records(c, "sphere-width")) {
    Width& w = widths[std::round(r.scene.container.width.value_or(0.0) / r.scene.intruder.diameter * 1e6) / 1e6];
    w.ratio = size_ratio(r.scene);
    add_record(label, r, w.ramps, w.steady);
  }
  std::ostringstream csv;
  csv << csv_header(c, "What the periodic width W does to a sphere of D = 5 d (the sphere-width sweep): the steady drag F_S / (rho g h D^2) at "
                       "U = 1 and 2 m/s, the beds' mean and its error (their spread or the windows' errors, the larger), and C_AM from the "
                       "Gamma = 250 and 500 m/s^2 ramps as in sphere_paper.csv (impulse on one clock, the paper's estimator, the lag T)")
      << core::shortest_numbers << "W_over_D,D_over_d,beds,F_S_U1_scaled,F_S_U1_scaled_error,F_S_U2_scaled,F_S_U2_scaled_error," << kCamColumns << "\n";
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [w_over_D, w] : widths) {
    nlohmann::json row = {{"W_over_D", w_over_D}, {"D_over_d", w.ratio}};
    csv << w_over_D << "," << w.ratio << "," << (w.steady.empty() ? 0 : w.steady.begin()->second.values.size());
    for (double u : {1.0, 2.0}) {
      if (!w.steady.count(u)) {
        csv << ",,";
        continue;
      }
      const OverBeds f = over_beds(w.steady.at(u).values, w.steady.at(u).errors);
      csv << "," << f.mean << "," << f.error;
      row["steady_U" + num(u)] = over_beds_json(f);
    }
    row["ramps"] = cam_columns(w.ratio, eq1_sphere_cam(1.0 / w.ratio), w.ramps, csv);
    csv << "\n";
    out.push_back(row);
  }
  core::write_file_atomically(c.data_dir / (stem + "_width.csv"), csv.str());
  return out;
}

// One body of the quasi-2D check as a row: F_Si and F_Sf of its ramps over rho g h D w, and
// its C_AM.
nlohmann::json body_row(const std::string& body, double ratio, const SizePoint& ramps, std::ostream& csv) {
  const OverBeds fsi = ramp_drag(ramps, [](const AddedMassMeasurement& a) { return a.initial; });
  const OverBeds fsf = ramp_drag(ramps, [](const AddedMassMeasurement& a) { return a.final_; });
  csv << body << "," << ratio << "," << fsi.beds << "," << fsi.mean << "," << fsi.error << "," << fsf.mean << "," << fsf.error;
  nlohmann::json row = {{"body", body}, {"D_over_d", ratio}, {"F_Si_scaled", over_beds_json(fsi)}, {"F_Sf_scaled", over_beds_json(fsf)}};
  row["ramps"] = cam_columns(ratio, eq1_cam(1.0 / ratio), ramps, csv);
  csv << "\n";
  return row;
}

// The quasi-2D check (the cylinder sweep): a cylinder across a periodic width of spheres
// against the 2D size sweep's disks of the same D/d on the same bed rule and ramps: the drag
// before and after the ramps over rho g h D w (w = W for the cylinder, d for the disk; both
// nominal rho = 1000 kg/m^3), C_AM by both estimators and the lag T; and the cylinder's
// steady drag at U = 1 and 2 m/s.
nlohmann::json cylinder_check(const Context& c, const std::string& stem) {
  if (!c.sweeps.count("cylinder") || usable_runs(c, "cylinder").empty()) return nullptr;
  SizePoint cylinder, disk;
  SteadyBySpeed steady;
  double ratio = 0.0;
  for (const auto& [label, r] : records(c, "cylinder")) {
    ratio = size_ratio(r.scene);
    add_record(label, r, cylinder, steady);
  }
  for (const auto& r : unsteady_runs(c, {"size"}))
    if (size_ratio(r.record.scene) == ratio) add_run(disk, r.record, r.measurement);
  std::ostringstream csv;
  csv << csv_header(c, "The quasi-2D check: a cylinder of D = 5 d across a periodic width W = 5 d of spheres (the cylinder sweep) against the 2D "
                       "size sweep's disks at D = 5 d, same bed rule (L = 150 d, H = 30 d) and ramps: F_Si and F_Sf over rho g h D w (w = W, "
                       "resp. d; nominal rho), the beds' mean and its error, and C_AM as in fig4_paper.csv (Eq. (1) of the cylinder for both)")
      << core::shortest_numbers << "body,D_over_d,beds,F_Si_scaled,F_Si_scaled_error,F_Sf_scaled,F_Sf_scaled_error," << kCamColumns << "\n";
  nlohmann::json out = {{"cylinder", body_row("cylinder", ratio, cylinder, csv)}};
  if (!disk.all.empty()) out["disk"] = body_row("disk", ratio, disk, csv);
  for (const auto& [u, list] : steady) out["cylinder_steady_U" + num(u)] = over_beds_json(over_beds(list.values, list.errors));
  core::write_file_atomically(c.data_dir / (stem + "_cylinder.csv"), csv.str());
  return out;
}

// The sphere's steady drag against Fr (the sphere-steady sweep: STEM_steady.csv and its
// laws, as Fig. 2b's), drawn beside the disk's Fig. 2b points where they are in the data.
nlohmann::json sphere_steady(const Context& c, const std::string& stem) {
  if (!c.sweeps.count("sphere-steady") || usable_runs(c, "sphere-steady").empty()) return nullptr;
  nlohmann::json j;
  j["points"] = nlohmann::json::array();
  std::vector<DragPoint> drag;
  steady_points(c, records(c, "sphere-steady"), stem + "_steady", drag, j);
  const DrawnLaws laws = steady_laws(c, drag, stem + "_steady", j);
  const std::string disk = "fig2" + c.suffix + ".csv";
  std::ostringstream gp;
  gp << "set datafile separator ','\nset datafile columnheaders\nset logscale xy\nset xrange [0.2:30]\nset xlabel 'Fr = U / (g h)^{1/2}'\n"
     << "set ylabel 'F_S / ({/Symbol r} g h D w)'\nset key top left font ',9'\nset grid\n"
     << "set title 'Steady drag: the sphere (w = D, 3D) and the disk (w = d, 2D)' font ',10'\n"
     << "plot '" << stem << "_steady.csv' using \"froude\":\"norm_nominal\":\"norm_nominal_error\" with yerrorbars pt 7 ps 1.3 lc 'blue' "
     << "title 'sphere, D = 5 d', \\\n  (x < 2 ? " << laws.cdqs << " : 1/0) dt 2 lc 'blue' title 'sphere: quasi-static C_{Dqs}', \\\n  (x > 4 ? "
     << 0.5 * laws.cdi << " * x**2 : 1/0) dt 3 lc 'blue' title 'sphere: (C_{Di}/2) Fr^2'";
  if (fs::exists(c.data_dir / disk))
    gp << ", \\\n  '" << disk << "' using \"froude\":\"norm_nominal\":\"norm_nominal_error\" with yerrorbars pt 6 ps 1.1 lc 'dark-orange' "
       << "title 'disk, D = 15 d (Fig. 2b)'";
  gp << "\n";
  draw(c, stem + "_steady", gp.str());
  return j;
}

// Eq. (1) of the disk and of the sphere against d/D (STEM_theory.csv).
void write_theories(const Context& c, const std::string& stem) {
  std::ostringstream curve;
  curve << csv_header(c, "Eq. (1) at alpha = 1/4 + 2 d/D: the disk's (cylinder, 2D) and the sphere's in the same field") << core::shortest_numbers
        << "d_over_D,eq1,eq1_sphere\n";
  for (int i = 0; i <= 200; ++i) {
    const double x = std::pow(10.0, -3.0 + 3.0 * i / 200.0);
    curve << x << "," << eq1_cam(x) << "," << eq1_sphere_cam(x) << "\n";
  }
  core::write_file_atomically(c.data_dir / (stem + "_theory.csv"), curve.str());
}

std::string point_series(const std::string& file, const std::string& key, const std::string& style, const std::string& title) {
  return "'" + file + "' using \"d_over_D\":\"" + key + "\":\"" + key + "_error\" with yerrorbars " + style + " title '" + title + "'";
}

// The sphere's C_AM against d/D with its theory; and the disk (fig4_paper.csv, where the
// same command or an earlier one drew Fig. 4) and the sphere together.
void draw_sphere(const Context& c, const std::string& stem, bool field) {
  const std::string axes =
      "set datafile separator ','\nset datafile columnheaders\nset logscale xy\nset xrange [0.008:1.3]\nset yrange [0.2:30]\n"
      "set xtics ('0.01' 0.01,'0.02' 0.02,'0.05' 0.05,'0.1' 0.1,'0.2' 0.2,'0.5' 0.5,'1' 1)\nset ytics ('0.2' 0.2,'0.5' 0.5,'1' 1,'2' 2,'5' 5,'10' 10,'20' 20)\n"
      "set xlabel 'd/D'\nset ylabel 'C_{AM}'\nset key top left font ',9'\nset grid\n";
  const std::string theory = stem + "_theory.csv", points = stem + ".csv";
  const std::string sphere_series =
      point_series(points, "cam_impulse", "pt 7 ps 1.3 lc 'blue'", "sphere, impulse estimator (ramp + 5 T)") + ", \\\n  " +
      point_series(points, "cam_lag_corrected", "pt 5 ps 1.1 lc 'purple'", "sphere, the paper''s estimator at tau = 2 ms, lag-corrected") + ", \\\n  " +
      "'" + points + "' using \"d_over_D\":\"cam_nominal\":\"cam_nominal_total_error\" with yerrorbars pt 6 ps 1.3 lc 'red' title 'sphere, the paper''s estimator'" +
      (field ? ", \\\n  '" + stem + "_field.csv' using \"d_over_D\":(column(\"resolved\") > 0 ? column(\"cam_eq1_fitted\") : NaN):\"cam_eq1_fitted_error\" "
                 "with yerrorbars pt 8 ps 1.3 lc 'dark-green' title 'sphere, Eq. (1) in 3D at the measured {/Symbol l}'"
             : std::string());
  std::ostringstream one;
  one << axes << "set title 'A sphere in 3D: C_{AM} against d/D (ramps 1 -> 2 m/s, tau = 1-8 ms)' font ',10'\n"
      << "plot '" << theory << "' using \"d_over_D\":\"eq1_sphere\" with lines lw 2 lc 'black' title 'sphere, Eq. (1) in 3D, {/Symbol l} = D/4 + 2d', \\\n"
      << "  0.5 with lines dt 2 lc 'gray40' title 'sphere, potential flow (1/2)', \\\n  " << sphere_series << "\n";
  draw(c, stem, one.str());
  const bool disk = fs::exists(c.data_dir / ("fig4" + c.suffix + ".csv"));
  std::ostringstream both;
  both << axes << "set title 'C_{AM} against d/D: the disk (2D) and the sphere (3D), each beside its Eq. (1)' font ',10'\n"
       << "plot '" << theory << "' using \"d_over_D\":\"eq1\" with lines lw 2 lc 'dark-orange' title 'disk, Eq. (1)', \\\n"
       << "  '' using \"d_over_D\":\"eq1_sphere\" with lines lw 2 lc 'black' title 'sphere, Eq. (1) in 3D', \\\n  " << sphere_series;
  if (disk)
    both << ", \\\n  " << point_series("fig4" + c.suffix + ".csv", "cam_impulse", "pt 9 ps 1.3 lc 'dark-orange'", "disk, impulse estimator") << ", \\\n  "
         << point_series("fig4" + c.suffix + ".csv", "cam_lag_corrected", "pt 8 ps 1.1 lc 'brown'", "disk, the paper''s at tau = 2 ms, lag-corrected");
  both << "\n";
  draw(c, "disk_and_sphere" + c.suffix, both.str());
}

}  // namespace

nlohmann::json sphere(const Context& c) {
  const std::string stem = "sphere" + c.suffix;
  nlohmann::json j;
  j["points"] = sphere_sizes(c, stem);
  j["rise_with_d_over_D"] = {{"impulse", rise_test(j["points"], "cam")}, {"paper_estimator", rise_test(j["points"], "cam_paper_estimator")},
                             {"note", "each estimator's points against the sphere's Eq. (1) and against one flat C_AM, chi^2 with total errors"}};
  j["width"] = width_table(c, stem);
  j["cylinder"] = cylinder_check(c, stem);
  j["steady"] = sphere_steady(c, stem);
  const bool field = c.sweeps.count("sphere-field") && !usable_runs(c, "sphere-field").empty();
  j["field"] = field ? field_table(c, "sphere-field", stem, "steady runs at U = 1 m/s on the sphere sweep's first beds, shells below the sphere", 3.0)
                     : nlohmann::json(nullptr);
  j["lambda_law"] = field ? lambda_law(j["field"]) : nlohmann::json(nullptr);
  write_theories(c, stem);
  draw_sphere(c, stem, field);
  return j;
}

}  // namespace addedmass::compare::detail
