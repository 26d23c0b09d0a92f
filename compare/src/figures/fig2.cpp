#include "addedmass/core/format.hpp"
#include "addedmass/compare/figures/figures.hpp"
#include "detail/figure_parts.hpp"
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
#include "addedmass/compare/analysis/report.hpp"
#include "addedmass/compare/analysis/field.hpp"
#include "addedmass/compare/study/sweep.hpp"
#include "addedmass/theory/closed_form.hpp"
#include "addedmass/core/error.hpp"

namespace addedmass::compare {
namespace paper = theory::paper;
namespace fs = std::filesystem;
using core::InvalidParameter;

namespace detail {

// Fig. 2b's points (STEM.csv, j["points"]); returns the run at U = 0.5 m/s, for Fig. 2a.
const ForceRecord* steady_points(const Context& c, const std::vector<std::pair<std::string, ForceRecord>>& runs, const std::string& stem, std::vector<DragPoint>& drag,
                                 nlohmann::json& j) {
  std::ostringstream points;
  points << csv_header(c, "Fig. 2b: steady drag against Fr = U / sqrt(g h); normalised by rho g h D d with the paper's nominal rho "
                     "(and, in norm_measured, the bed's measured rho); errors are one standard error, correlation included")
         << core::shortest_numbers
         << "label,speed_m_s,froude,force_N,force_error_N,norm_nominal,norm_nominal_error,norm_measured,tau_int_blocks,effective_samples,"
            "stationary,drift_sigma\n";
  const ForceRecord* fig2a = nullptr;
  for (const auto& [label, r] : runs) {
    const SteadyForce s = steady_force(r);
    const double norm = s.force.mean / s.force_scale_nominal, err = s.force.standard_error / s.force_scale_nominal;
    points << label << "," << s.speed << "," << s.froude << "," << s.force.mean << "," << s.force.standard_error << "," << norm << "," << err
           << "," << s.force.mean / s.force_scale_measured << "," << s.force.tau_int << "," << s.force.effective_samples << ","
           << (s.stationarity.stationary ? 1 : 0) << "," << s.stationarity.z << "\n";
    drag.push_back({s.froude, norm, err});
    j["points"].push_back({{"label", label}, {"froude", s.froude}, {"norm", norm}, {"norm_error", err}, {"stationary", s.stationarity.stationary}});
    if (std::abs(r.scene.motion.speed - 0.5) < 1e-12) fig2a = &r;
  }
  core::write_file_atomically(c.data_dir / (stem + ".csv"), points.str());
  return fig2a;
}

// The laws fitted to the points, where the sweep reaches each regime (STEM_laws.csv, j["laws"]).
DrawnLaws steady_laws(const Context& c, const std::vector<DragPoint>& drag, const std::string& stem, nlohmann::json& j) {
  std::ostringstream laws;
  laws << csv_header(c, "Fig. 2b: the steady laws fitted to the points (Sec. III); paper: C_Dqs ~ 1, C_Di ~ 0.8, 3.2 Fr - 3.3, Fr_c ~ 1.6")
       << core::shortest_numbers << "quantity,value,error,points,paper\n";
  DrawnLaws d;
  try {
    SteadyLawOptions partial;
    partial.require_all = false;  // a sweep may not reach every regime yet: NaN rows then
    const SteadyLaws l = fit_steady_laws(drag, partial);
    const auto or_paper = [](double v, double paper) { return std::isfinite(v) ? v : paper; };
    d.cdqs = or_paper(l.quasistatic, 1.0);
    d.cdi = or_paper(l.inertial, paper::kInertialDrag);
    d.slope = or_paper(l.slope, paper::kLinearSlope);
    d.intercept = or_paper(l.intercept, paper::kLinearIntercept);
    laws << "C_Dqs," << l.quasistatic << "," << l.quasistatic_error << "," << l.quasistatic_points << ",1\n"
         << "C_Di," << l.inertial << "," << l.inertial_error << "," << l.inertial_points << "," << paper::kInertialDrag << "\n"
         << "linear_slope," << l.slope << "," << l.slope_error << "," << l.linear_points << "," << paper::kLinearSlope << "\n"
         << "linear_intercept," << l.intercept << "," << l.intercept_error << "," << l.linear_points << "," << paper::kLinearIntercept << "\n"
         << "Fr_c," << l.crossover << "," << l.crossover_error << ",," << std::sqrt(2.0 * paper::kQuasistaticDrag / paper::kInertialDrag) << "\n";
    j["laws"] = to_json(l);
  } catch (const InvalidParameter& e) {
    laws << "# not fitted: " << e.what() << "\n";
    j["laws"] = nullptr;
  }
  core::write_file_atomically(c.data_dir / (stem + "_laws.csv"), laws.str());
  return d;
}

namespace {

// Fig. 2b: the points and laws on log axes, the linear range in an inset.
void draw_fig2b(const Context& c, const std::vector<DragPoint>& drag, const std::string& stem, const DrawnLaws& d) {
  double inset_max = 1.0;
  for (const auto& p : drag)
    if (p.froude >= 1.5 && p.froude <= 6.5) inset_max = std::max(inset_max, p.value + p.error);
  double froude_min = 0.2;
  for (const auto& p : drag) froude_min = std::min(froude_min, 0.7 * p.froude);
  std::ostringstream gp;
  gp << "set datafile separator ','\nset datafile columnheaders\nset multiplot\nset logscale xy\nset xrange [" << froude_min << ":20]\nset yrange [0.3:200]\n"
     << "set xlabel 'Fr = U / (g h)^{1/2}'\nset ylabel 'F_S / ({/Symbol r} g h D d)   ({/Symbol r} nominal)'\nset key top left\nset grid\n"
     << "plot '" << stem << ".csv' using \"froude\":\"norm_nominal\":\"norm_nominal_error\" with yerrorbars pt 7 lc 'black' title 'DEM (this project)', \\\n"
     << "  1 dt 2 lw 2 lc 'gray40' title 'paper: plateau 1', 0.4*x**2 dt 3 lw 2 lc 'gray20' title 'paper: 0.4 Fr^2', \\\n"
     << "  (x <= 0.5 ? " << d.cdqs << " : 1/0) lc 'blue' title sprintf('fit: plateau %.2f (Fr <= 0.5)', " << d.cdqs << "), " << d.cdi / 2 << "*x**2 lc 'red' title sprintf('fit: %.2f Fr^2', "
     << d.cdi / 2 << ")\n"
     // The inset on a white ground, so that the main plot's lines do not run through it.
     // (placed where the main plot has no points: right of the plateau, left of the U^2 law)
     << "set object 1 rectangle from screen 0.11,0.43 to screen 0.55,0.79 behind fillcolor rgb 'white' fillstyle solid noborder\n"
     << "set origin 0.12,0.43\nset size 0.42,0.36\nunset logscale\nset xrange [1.5:6.5]\nset yrange [0:" << 1.15 * inset_max << "]\n"
     << "set xlabel 'Fr' offset 0,0.3 font ',9'\nset ylabel 'F_S / ({/Symbol r} g h D d)' offset 0.5,0 font ',9'\nset key bottom right font ',8'\n"
     << "plot '" << stem << ".csv' using \"froude\":\"norm_nominal\":\"norm_nominal_error\" with yerrorbars pt 7 lc 'black' notitle, 3.2*x-3.3 dt 2 lw 2 lc 'gray40' title 'paper: 3.2 Fr - 3.3', "
     << d.slope << "*x+(" << d.intercept << ") lc 'dark-green' title sprintf('fit: %.2f Fr %+.2f (2 <= Fr <= 6)', " << d.slope << ", " << d.intercept << ")\n";
  draw(c, stem, gp.str());

}

// Fig. 2a: the force along the run at U = 0.5 m/s, block by block and over Delta x / D = 0.2.
void fig2a(const Context& c, const ForceRecord& run) {
  const SteadyForce s = steady_force(run);
  const double D = run.scene.intruder.diameter, x0 = run.scene.intruder.x0, scale = s.force_scale_nominal;
  std::ostringstream a;
  a << csv_header(c, "Fig. 2a: force against x/D at U = 0.5 m/s, blocks of " + std::to_string(run.scene.record.block_steps) +
                " steps (the finest record), and averages over Delta x / D = 0.2 (the paper's 1e5 steps); nominal rho. "
                "mean over the steady window: " + num(s.force.mean / scale) + " +- " + num(s.force.standard_error / scale))
    << core::shortest_numbers << "x_over_D,block,average_0.2D\n";
  double sum = 0.0;
  int n = 0;
  double bin = 0.0;
  for (const auto& b : run.blocks) {
    const double xd = (b.x - x0) / D;
    const double value = -b.fx / scale;
    if (std::floor(xd / 0.2) != bin && n > 0) {
      a << (bin + 0.5) * 0.2 << ",," << sum / n << "\n";
      sum = 0.0;
      n = 0;
    }
    bin = std::floor(xd / 0.2);
    sum += value;
    ++n;
    a << xd << "," << value << ",\n";
  }
  core::write_file_atomically(c.data_dir / ("fig2a" + c.suffix + ".csv"), a.str());
  std::ostringstream gpa;
  gpa << "set datafile separator ','\nset datafile columnheaders\nset yrange [0:" << 6.0 * s.force.mean / scale << "]\nset xlabel 'x / D'\nset ylabel 'F / ({/Symbol r} g h D d)'\nset key top left\nset grid\n"
      << "set title 'the force on the intruder at U = " << num(run.scene.motion.speed) << " m/s (Fr = " << num(std::round(s.froude * 100) / 100)
      << "), D = " << num(D / run.scene.grains.diameter) << " d' font ',10'\n"
      << "plot 'fig2a" << c.suffix << ".csv' using \"x_over_D\":\"block\" with lines lc 'gray70' title 'blocks of " << run.scene.record.block_steps
      << " steps', '' using \"x_over_D\":\"average_0.2D\" with linespoints pt 7 ps 0.5 lc 'black' title '{/Symbol D}x/D = 0.2', " << s.force.mean / scale
      << " dt 2 lw 2 lc 'red' title sprintf('F_S = %.2f (steady window)', " << s.force.mean / scale << ")\n";
  draw(c, "fig2a" + c.suffix, gpa.str());
}

}  // namespace

nlohmann::json fig2(const Context& c) {
  const auto runs = records(c, "steady");
  const std::string stem = "fig2" + c.suffix;
  std::vector<DragPoint> drag;
  nlohmann::json j;
  j["points"] = nlohmann::json::array();
  const ForceRecord* at_half_metre_per_second = steady_points(c, runs, stem, drag, j);
  draw_fig2b(c, drag, stem, steady_laws(c, drag, stem, j));
  if (at_half_metre_per_second) fig2a(c, *at_half_metre_per_second);
  return j;
}

}  // namespace detail
}  // namespace addedmass::compare
