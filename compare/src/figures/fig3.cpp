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
#include "addedmass/compare/analysis/field.hpp"
#include "addedmass/compare/study/sweep.hpp"
#include "addedmass/theory/closed_form.hpp"
#include "addedmass/core/error.hpp"

namespace addedmass::compare {
namespace paper = theory::paper;
namespace fs = std::filesystem;
using core::InvalidParameter;

namespace detail {

nlohmann::json fig3(const Context& c) {
  const auto runs = unsteady_runs(c, {"unsteady"});
  if (runs.empty()) throw InvalidParameter("figure", "no finished run in the unsteady sweep yet");
  std::vector<AddedMassMeasurement> all;
  for (const auto& r : runs) all.push_back(r.measurement);
  const AddedMassFit fit = fit_added_mass(all);
  const std::string stem = "fig3" + c.suffix;
  std::ostringstream data, theory_data;
  data << csv_header(c, "Fig. 3: F(t)/F_Si against t - t_a for each Gamma, averaged over tau/10 (the paper's filter); F_Si of each run")
       << core::shortest_numbers << "gamma,t_minus_ta_ms,force_over_FSi\n";
  theory_data << csv_header(c, "Fig. 3: F_S(U(t)) + C_AM rho V dU/dt over F_Si, F_S linear in U between the run's F_Si and F_Sf; C_AM measured (fit "
                          "of this sweep, nominal rho) and from Eq. (1) with alpha = 1/4 + 2 d/D")
              << core::shortest_numbers << "gamma,t_minus_ta_ms,measured_cam,eq1_cam\n";
  nlohmann::json j;
  j["cam_fit"] = fit.nominal.slope;
  j["runs"] = nlohmann::json::array();
  const std::size_t columns = runs.size() > 4 ? 3 : 2;
  const std::size_t rows = (runs.size() + columns - 1) / columns;
  std::string plot = "set datafile separator ','\nset multiplot layout " + std::to_string(rows) + "," + std::to_string(columns) +
                     " title 'F/F_{Si}: DEM (points, averages over {/Symbol t}/10); F_S(U(t)) + C_{AM} {/Symbol r} V dU/dt with the fitted C_{AM} = " +
                     num(std::round(fit.nominal.slope * 100) / 100) + " (solid) and with Eq. (1) (dotted)'\nset grid\nset key top left font ',9'\n";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& r = runs[k];
    const auto& m = r.record.scene.motion;
    const auto& a = r.measurement;
    const double fsi = a.initial.force.mean;
    const double tau = a.ramp_duration, bin = tau / 10.0;
    // From the start of the steady window before the ramp (the sudden start is not shown)
    // to well after the ramp.
    const double t_lo = std::max(a.initial.window_begin - m.ramp_start, -2.0 * tau - 0.002), t_hi = 3.0 * tau + 0.004;
    std::map<long, std::pair<double, int>> bins;
    for (const auto& b : r.record.blocks) {
      const double t = b.time - m.ramp_start;
      if (t < t_lo || t > t_hi) continue;
      auto& [sum, n] = bins[std::lround(std::floor(t / bin))];
      sum += -b.fx;
      ++n;
    }
    for (const auto& [i, sn] : bins) data << m.acceleration << "," << (static_cast<double>(i) + 0.5) * bin * 1e3 << "," << sn.first / sn.second / fsi << "\n";
    data << "\n\n";
    const double D = r.record.scene.intruder.diameter, d = r.record.scene.grains.diameter;
    const double volume = model::intruder_volume(r.record.scene);
    for (int i = 0; i <= 400; ++i) {
      const double t = t_lo + (t_hi - t_lo) * i / 400.0;
      theory_data << m.acceleration << "," << t * 1e3 << ","
                  << ramp_force_model(a, m, r.record.density_nominal * volume, fit.nominal.slope, m.ramp_start + t) / fsi << ","
                  << ramp_force_model(a, m, r.record.density_nominal * volume, eq1_cam(d / D), m.ramp_start + t) / fsi << "\n";
    }
    theory_data << "\n\n";
    const std::string index = std::to_string(k);
    plot += "set xlabel 't - t_a [ms]'\nset ylabel 'F / F_{Si}'\nset xrange [" + num(t_lo * 1e3) + ":" + num(t_hi * 1e3) + "]\n";
    plot += "plot '" + stem + ".csv' index " + index + " using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', " +
            num(m.acceleration) + "), '" + stem + "_theory.csv' index " + index + " using 2:3 with lines lw 2 lc 'red' notitle, '' index " + index +
            " using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, " + num(a.final_.force.mean / fsi) +
            " dt 2 lc 'gray50' notitle\n";
    j["runs"].push_back({{"gamma", m.acceleration}, {"F_Si", fsi}, {"F_Sf_over_F_Si", a.final_.force.mean / fsi},
                         {"F_Si_norm", fsi / a.initial.force_scale_nominal}, {"F_Sf_norm", a.final_.force.mean / a.final_.force_scale_nominal}});
  }
  core::write_file_atomically(c.data_dir / (stem + ".csv"), data.str());
  core::write_file_atomically(c.data_dir / (stem + "_theory.csv"), theory_data.str());
  draw(c, stem, plot, "1100,800");
  return j;
}

}  // namespace detail
}  // namespace addedmass::compare
