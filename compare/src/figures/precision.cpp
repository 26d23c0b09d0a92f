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
namespace {

// One setting of the study: the steady drag at two speeds and C_AM, with what each cost
// in grain-steps (grains x steps integrated): a machine's own measure of run time, which
// a wall clock on a shared machine is not.
struct Setting {
  std::string study, tag;
  double parameter = 0.0;
  std::map<std::string, std::pair<MeanEstimate, double>> steady;  // "U-0.5" -> (F_S / rho g h D d, grain-steps)
  std::optional<ProportionalFit> cam;
  double cam_cost = 0.0;     // the ramps' own steps
  double prefix_cost = 0.0;  // their shared prefix, counted once
  std::vector<std::string> excluded;  // runs that gave no F_AM, and why
};

std::vector<Setting> settings_of(const Context& c, const std::string& sweep, const std::string& study) {
  const RunCache cache(c.cache_root);
  std::map<std::string, Setting> by_tag;
  std::map<std::string, std::vector<AddedMassMeasurement>> ramps;
  std::vector<std::string> order;
  for (const auto& run : c.sweeps.at(sweep).runs) {
    const auto cut = run.label.find("-U-") != std::string::npos ? run.label.find("-U-") : run.label.find("-gamma-");
    const std::string tag = run.label.substr(0, cut), what = run.label.substr(cut + 1);
    if (!by_tag.count(tag)) {
      order.push_back(tag);
      Setting s;
      s.study = study;
      s.tag = tag;
      s.parameter = std::stod(tag.substr(tag.find('-') + 1));
      by_tag[tag] = s;
    }
    const ForceRecord r = read_force_record(cache.run_directory(run.scene));
    const double grains = static_cast<double>(r.grains);
    if (r.scene.motion.program == model::Program::constant) {
      const SteadyForce f = steady_force(r);
      MeanEstimate m = f.force;
      m.mean /= f.force_scale_nominal;
      m.standard_error /= f.force_scale_nominal;
      by_tag[tag].steady[what] = {m, grains * static_cast<double>(r.steps_computed)};
    } else {
      // A short container can leave no steady window after a slow ramp: that run is left
      // out of its setting's C_AM (and named in the output), not the whole study.
      try {
        ramps[tag].push_back(added_mass_force(r));
        by_tag[tag].cam_cost += grains * static_cast<double>(r.steps_computed);
        by_tag[tag].prefix_cost = std::max(by_tag[tag].prefix_cost, grains * static_cast<double>(r.steps - r.steps_computed));
      } catch (const InvalidParameter& e) {
        by_tag[tag].excluded.push_back(run.label + ": " + e.what());
      }
    }
  }
  std::vector<Setting> out;
  for (const auto& tag : order) {
    Setting s = by_tag[tag];
    if (ramps.count(tag)) s.cam = fit_added_mass(ramps[tag]).nominal;
    out.push_back(s);
  }
  return out;
}

// The precision study's rows: the CSV table and the JSON, a row a quantity and setting.
// Tolerances: the paper's error bar on C_AM (0.1); for the steady drag, which the paper
// gives without one, 5% (a whole run's scatter in trial runs).
struct PrecisionRows {
  static constexpr double cam_tolerance = 0.1, drag_tolerance = 0.05;
  std::ostringstream table;
  nlohmann::json j;
  explicit PrecisionRows(const Context& c) {
    table << csv_header(c, "Error against run time (quick bed, D = 15 d): the deviation of F_S/(rho g h D d) at U = 0.5 and 1.5 m/s (Fr ~ 1.3, 3.8) "
                      "and of C_AM (fit over Gamma = 62.5..500 m/s^2) from the reference setting of each study, with its error bar (the two "
                      "runs' errors combined, as independent realisations), against the cost of the runs in grain-steps (grains x steps integrated, a shared prefix once; "
                      "~1e8 a core-second here). Tolerance: 0.1 on "
                      "C_AM (the paper's error bar), 5% on F_S")
          << core::shortest_numbers
          << "study,setting,quantity,value,error,reference,deviation,deviation_error,relative_deviation,grain_steps,within_tolerance,"
             "consistent_with_reference\n";
    j["rows"] = nlohmann::json::array();
    j["recommended"] = nlohmann::json::object();
  }
  void emit(const std::string& study, const std::string& setting, const std::string& quantity, double value, double error, double ref, double ref_error,
            double cost, double tolerance, bool relative) {
    const double dev = value - ref, dev_err = std::hypot(error, ref_error);
    const double scaled = relative ? dev / ref : dev;
    const bool within = std::abs(scaled) <= tolerance;
    // Whether the two settings are told apart at all: the deviation within two of its
    // standard errors (a setting against itself, the reference row, is consistent).
    const bool consistent = !(dev_err > 0.0) || std::abs(dev) < 2.0 * dev_err;
    table << study << "," << setting << "," << quantity << "," << value << "," << error << "," << ref << "," << dev << "," << dev_err << "," << dev / ref
          << "," << cost << "," << (within ? 1 : 0) << "," << (consistent ? 1 : 0) << "\n";
    j["rows"].push_back({{"study", study}, {"setting", setting}, {"quantity", quantity}, {"value", value}, {"error", error}, {"deviation", dev},
                         {"deviation_error", dev_err}, {"grain_steps", cost}, {"within_tolerance", within}, {"consistent", consistent}});
  }
  // Each setting of a study against its reference (the steady drag's and C_AM's).
  void study(std::vector<Setting>& v, const Setting& ref_steady, const Setting* ref_cam) {
    for (const auto& s : v) {
      for (const auto& [what, mw] : s.steady) {
        const auto it = ref_steady.steady.find(what);
        if (it == ref_steady.steady.end()) continue;
        emit(s.study, s.tag, "F_S " + what, mw.first.mean, mw.first.standard_error, it->second.first.mean, it->second.first.standard_error,
             mw.second, drag_tolerance, true);
      }
      if (s.cam && ref_cam && ref_cam->cam)
        emit(s.study, s.tag, "C_AM", s.cam->slope, s.cam->standard_error, ref_cam->cam->slope, ref_cam->cam->standard_error, s.cam_cost + s.prefix_cost,
             cam_tolerance, false);
    }
  }
};

// The three studies' settings, the quick preset's own (t_c / 25, E = 1e9 Pa, L = 200 d: the
// step study's "step-25" runs) shared with the stiffness and length studies.
struct PrecisionStudies {
  std::vector<Setting> step, stiffness, length;
  Setting quick_e;
  Setting& find(std::vector<Setting>& v, double p) {
    for (auto& s : v)
      if (std::abs(s.parameter - p) < 1e-9 * std::abs(p)) return s;
    throw InvalidParameter("figure", "the precision study lacks a setting");
  }
};
PrecisionStudies precision_studies(const Context& c) {
  PrecisionStudies st;
  st.step = settings_of(c, "precision-step", "step_factor");
  st.stiffness = settings_of(c, "precision-stiffness", "youngs_modulus");
  st.length = settings_of(c, "precision-length", "container_length");
  Setting quick = st.find(st.step, 25.0);
  Setting quick_l = quick;
  st.quick_e = quick;
  st.quick_e.study = "youngs_modulus";
  st.quick_e.parameter = 1e9;
  st.quick_e.tag = "E-1e9";
  quick_l.study = "container_length";
  quick_l.parameter = 0.2;
  quick_l.tag = "L-0.2";
  st.stiffness.push_back(st.quick_e);
  st.length.insert(st.length.begin() + 1, quick_l);
  return st;
}

// The averaging window: the first k D of the quick run's steady window at U = 0.5 m/s
// against its whole window.
void window_rows(const Context& c, PrecisionRows& rows) {
  const RunCache cache(c.cache_root);
  for (const auto& run : c.sweeps.at("precision-step").runs) {
    if (run.label != "step-25-U-0.5") continue;
    const ForceRecord r = read_force_record(cache.run_directory(run.scene));
    const SteadyForce whole = steady_force(r);
    const double D = r.scene.intruder.diameter, scale = whole.force_scale_nominal;
    std::vector<double> drag;
    double x_begin = 0.0;
    for (const auto& b : r.blocks) {
      if (b.time < whole.window_begin || b.time > whole.window_end || b.steps != r.scene.record.block_steps) continue;
      if (drag.empty()) x_begin = b.x;
      drag.push_back(-b.fx / scale);
      for (double k : {1.0, 2.0, 4.0}) {
        if (std::abs(b.x - x_begin - k * D) < 0.5 * r.time_step * b.speed * static_cast<double>(b.steps)) {
          const MeanEstimate m = estimate_mean(drag);
          const double cost = static_cast<double>(r.grains) * static_cast<double>(drag.size() * r.scene.record.block_steps);
          rows.emit("window", num(k) + "D", "F_S U-0.5", m.mean, m.standard_error, whole.force.mean / scale, whole.force.standard_error / scale, cost,
               PrecisionRows::drag_tolerance, true);
        }
      }
    }
  }
}

// The deviations against the cost, one series per study, named for people, each point
// labelled with its setting.
void draw_precision(const Context& c, const std::string& stem) {
  const std::vector<std::pair<std::string, std::string>> studies = {{"step_factor", "time step: dt = t_c / setting"},
                                                                    {"youngs_modulus", "stiffness: Young's modulus E [Pa]"},
                                                                    {"container_length", "container length L [m]"},
                                                                    {"window", "averaging window (F_S at U = 0.5 m/s)"}};
  const auto series = [&](bool drag) {
    std::ostringstream p;
    for (std::size_t i = 0; i < studies.size(); ++i) {
      if (!drag && studies[i].first == "window") continue;
      const std::string pick = "strcol(1) eq '" + studies[i].first + "' && " + (drag ? "strcol(3)[1:3] eq 'F_S'" : "strcol(3) eq 'C_AM'");
      const std::string y = drag ? "$9" : "$7", e = drag ? "($8/$6)" : "8";
      p << (p.tellp() > 0 ? ", \\\n  " : "") << "'" << stem << ".csv' using ($10):((" << pick << ") ? " << y << " : NaN):" << e
        << " with yerrorbars pt 7 lc " << i + 1 << " title \"" << studies[i].second << "\" noenhanced, '' using ($10):((" << pick << ") ? " << y
        << " : NaN):(strcol(2)) with labels offset 0,0.9 font ',7' tc lt " << i + 1 << " notitle noenhanced";
    }
    return p.str();
  };
  std::ostringstream gp;
  gp << "set datafile separator ','\nset multiplot layout 1,2\nset logscale x\nset grid\nset key top right font ',9'\n"
     << "set xlabel 'cost of the runs [grain-steps; about 1e8 a core-second]'\nset ylabel 'deviation of F_S from the reference [relative]'\n"
     << "set yrange [-0.4:0.4]\nplot " << series(true) << ", \\\n  0.05 dt 2 lc 'gray40' title '5%', -0.05 dt 2 lc 'gray40' notitle\n"
     << "set ylabel 'deviation of C_{AM} from the reference'\nset yrange [-0.6:0.6]\nplot " << series(false)
     << ", \\\n  0.1 dt 2 lc 'gray40' title 'paper: +-0.1', -0.1 dt 2 lc 'gray40' notitle\n";
  draw(c, stem, gp.str(), "1200,550");
}

}  // namespace

nlohmann::json precision(const Context& c) {
  // The reference of each study: the finest step, the paper's stiffness, the longest
  // container.
  PrecisionStudies st = precision_studies(c);
  PrecisionRows rows(c);
  for (const auto* v : {&st.step, &st.stiffness, &st.length})
    for (const auto& setting : *v)
      for (const auto& why : setting.excluded) rows.j["excluded"].push_back(why);
  rows.study(st.step, st.find(st.step, 400.0), &st.find(st.step, 200.0));
  rows.study(st.stiffness, st.quick_e, &st.quick_e);
  rows.study(st.length, st.find(st.length, 0.375), &st.find(st.length, 0.375));
  window_rows(c, rows);
  const std::string stem = "precision" + c.suffix;
  core::write_file_atomically(c.data_dir / (stem + ".csv"), rows.table.str());
  draw_precision(c, stem);
  return rows.j;
}


}  // namespace detail
}  // namespace addedmass::compare
