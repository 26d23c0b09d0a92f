#include "addedmass/compare/figures.hpp"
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

Preset parse_preset(std::string_view name) {
  if (name == "quick") return Preset::quick;
  if (name == "paper") return Preset::paper;
  throw InvalidParameter("preset", "must be \"quick\" or \"paper\", got \"" + std::string(name) + "\"");
}
std::string_view preset_name(Preset p) { return p == Preset::quick ? "quick" : "paper"; }

Figure parse_figure(std::string_view name) {
  if (name == "fig2") return Figure::fig2;
  if (name == "fig3") return Figure::fig3;
  if (name == "fig4") return Figure::fig4;
  if (name == "precision") return Figure::precision;
  throw InvalidParameter("figure", "must be fig2, fig3, fig4, precision or all, got \"" + std::string(name) + "\"");
}
std::string_view figure_name(Figure f) {
  switch (f) {
    case Figure::fig2: return "fig2";
    case Figure::fig3: return "fig3";
    case Figure::fig4: return "fig4";
    case Figure::precision: return "precision";
  }
  return "";
}

std::vector<std::string> sweeps_for(Figure figure, Preset preset) {
  switch (figure) {
    case Figure::fig2: return {"steady"};
    case Figure::fig3: return {"unsteady"};
    case Figure::fig4:
      if (preset == Preset::quick) return {"unsteady", "field"};
      return {"unsteady", "density", "size", "field"};
    case Figure::precision:
      if (preset == Preset::quick) return {"precision-step", "precision-stiffness", "precision-length"};
      throw InvalidParameter("preset", "the error-against-run-time study runs with the quick preset only");
  }
  return {};
}

namespace {

std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(15) << v;
  return s.str();
}

// The geometry and numerics every run of a preset shares.
std::string base_text(Preset preset) {
  if (preset == Preset::quick)
    // The paper's intruder (D = 15 d at h = 15.5 d) in a bed of L = 200 d, H = 40 d, the
    // run ending 50 d (3.3 D) short of the far wall, whose heap raises the force within
    // ~3 D of it; dt = t_c / 25.
    return "[base.container]\nlength = 0.2\n[base.bed]\nheight = 0.04\n[base.intruder]\nx0 = 0.015\n"
           "[base.time]\nstep_factor = 25\n[base.record]\nblock_steps = 200\n";
  // The paper's bed (L = 375 d, H = 60 d, D = 15 d at h = 15.5 d, x0 = 0.1 L), dt = t_c / 25
  // (figures/precision_quick.png: the step that keeps F_S and C_AM within their error bars).
  return "[base.time]\nstep_factor = 25\n[base.record]\nblock_steps = 500\n";
}

std::string run_entry(const std::string& label, const std::string& set) {
  return "[[run]]\nlabel = \"" + label + "\"\nset = { " + set + " }\n";
}

}  // namespace

std::string preset_sweep_text(const std::string& sweep, Preset preset) {
  const bool quick = preset == Preset::quick;
  std::string text = "# The " + std::string(preset_name(preset)) + " preset's " + sweep + " sweep (addedmass figure).\n";
  text += "name = \"" + std::string(preset_name(preset)) + "-" + sweep + "\"\n";
  text += base_text(preset);
  const double end = quick ? 0.75 : 0.9;
  if (sweep == "steady") {
    text += "[base.motion]\nprogram = \"constant\"\nend = " + num(end) + "\n";
    // Slow runs travel less: the plateau needs Fr < 0.5 but not the whole container.
    const std::vector<std::pair<double, double>> speeds =
        quick ? std::vector<std::pair<double, double>>{{0.18, 0.35}, {0.5, 0.6}, {1.0, end}, {1.5, end}, {2.0, end}, {3.0, end}, {4.0, end}}
              : std::vector<std::pair<double, double>>{{0.05, 0.25}, {0.15, 0.4}, {0.3, 0.6}, {0.5, end}, {1.0, end}, {1.5, end},
                                                       {2.0, end}, {3.0, end}, {4.0, end}, {6.0, end}};
    for (const auto& [u, e] : speeds) text += run_entry("U-" + num(u), "motion = { speed = " + num(u) + ", end = " + num(e) + " }");
    return text;
  }
  const std::string ramp = "[base.motion]\nprogram = \"ramp\"\ninitial_speed = 1.0\nfinal_speed = 2.0\nramp_start = " +
                           num(quick ? 0.045 : 0.06) + "\nend = " + num(quick ? end : 0.85) + "\n";
  if (sweep == "unsteady") {
    text += ramp;
    const std::vector<double> gammas = quick ? std::vector<double>{62.5, 125, 250, 500} : std::vector<double>{8.3, 15.625, 31.25, 62.5, 125, 250, 375, 500};
    for (double g : gammas) text += run_entry("gamma-" + num(g), "motion = { acceleration = " + num(g) + " }");
    return text;
  }
  if (!quick && sweep == "density") {
    text += ramp;
    for (double rho : {100.0, 10000.0})
      for (double g : {62.5, 250.0})
        text += run_entry("rho-" + num(rho) + "-gamma-" + num(g),
                          "grains = { bulk_density = " + num(rho) + " }, motion = { acceleration = " + num(g) + " }");
    return text;
  }
  if (!quick && sweep == "size") {
    text += ramp;
    // The depth scales with D (h = 15.5 D / 15, the paper's ratio); bed and container stay.
    for (double ratio : {5.0, 10.0, 30.0})
      for (double g : {125.0, 500.0}) {
        const double D = ratio * 1e-3;
        text += run_entry("D-" + num(ratio) + "d-gamma-" + num(g),
                          "intruder = { diameter = " + num(D) + ", depth = " + num(15.5 / 15.0 * D) + " }, motion = { acceleration = " +
                              num(g) + " }");
      }
    return text;
  }
  if (sweep == "field") {
    // Steady runs at U = 1 m/s (U_i of the ramps) that sample the grains' velocity field:
    // every 100 steps (~0.05 ms) from 2 D of travel to 1 D before the end, on 50 rings out
    // to 3 D, in 8 batches.
    text += "[base.motion]\nprogram = \"constant\"\nspeed = 1.0\nend = " + num(end) + "\n[base.field]\nsample_every = 100\n";
    if (quick) return text + run_entry("D-15d", "");
    for (double ratio : {5.0, 10.0, 15.0, 30.0}) {
      const double D = ratio * 1e-3;
      text += run_entry("D-" + num(ratio) + "d", "intruder = { diameter = " + num(D) + ", depth = " + num(15.5 / 15.0 * D) + " }");
    }
    return text;
  }
  if (quick && sweep.rfind("precision-", 0) == 0) {
    // Error against run time (the evidence behind the quick preset): the steady drag at
    // Fr ~ 1.3 and ~ 3.8 and C_AM from the four accelerations, as one setting varies.
    // `last` is where the runs end, as a fraction of L (50 d short of the far wall); the run
    // at U = 0.5 m/s ends earlier, at x = 0.6 L of the quick bed, as in the steady sweep.
    const auto steady_pair = [&](const std::string& tag, const std::string& set, double last = 0.75, double slow_last = 0.6) {
      std::string t;
      for (double u : {0.5, 1.5})
        t += run_entry(tag + "-U-" + num(u), "motion = { program = \"constant\", speed = " + num(u) + ", end = " + num(u < 1 ? slow_last : last) + " }" + set);
      for (double g : {62.5, 125.0, 250.0, 500.0})
        t += run_entry(tag + "-gamma-" + num(g), "motion = { program = \"ramp\", initial_speed = 1.0, final_speed = 2.0, ramp_start = 0.045, end = " +
                                                     num(last) + ", acceleration = " + num(g) + " }" + set);
      return t;
    };
    if (sweep == "precision-step") {
      for (double f : {12.5, 25.0, 50.0, 100.0, 200.0}) text += steady_pair("step-" + num(f), ", time = { step_factor = " + num(f) + " }");
      // The finest step for the steady drag only: its ramps would cost as much as all the
      // others together.
      text += run_entry("step-400-U-0.5", "motion = { program = \"constant\", speed = 0.5, end = 0.6 }, time = { step_factor = 400 }");
      text += run_entry("step-400-U-1.5", "motion = { program = \"constant\", speed = 1.5, end = " + num(end) + " }, time = { step_factor = 400 }");
      return text;
    }
    if (sweep == "precision-stiffness") {
      for (double e : {1e7, 1e8}) text += steady_pair("E-" + num(e), ", grains = { youngs_modulus = " + num(e) + " }");
      return text;
    }
    if (sweep == "precision-length") {
      // The run always ends 50 d short of the far wall; the slow run travels as far as in
      // the quick bed (105 mm) when the container allows.
      for (double l : {0.15, 0.375}) {
        const double last = (l - 0.05) / l;
        text += steady_pair("L-" + num(l), ", container = { length = " + num(l) + " }", last, std::min(last, 0.12 / l));
      }
      return text;
    }
  }
  throw InvalidParameter("sweep", "the " + std::string(preset_name(preset)) + " preset has no sweep \"" + sweep + "\"");
}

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

struct Context {
  FigureOptions options;
  fs::path data_dir, cache_root;
  std::map<std::string, Sweep> sweeps;
  std::string suffix;  // "_quick" or "_paper"
  std::shared_ptr<std::set<std::string>> missing = std::make_shared<std::set<std::string>>();  // runs not finished (available_only)
};

// The runs of a sweep to draw from: all of them, or with available_only those finished.
std::vector<const SweepRun*> usable_runs(const Context& c, const std::string& sweep) {
  const RunCache cache(c.cache_root);
  std::vector<const SweepRun*> out;
  for (const auto& run : c.sweeps.at(sweep).runs) {
    if (c.options.available_only && cache.status(run.scene) != RunStatus::finished) {
      c.missing->insert(sweep + "/" + run.label);
      continue;
    }
    out.push_back(&run);
  }
  return out;
}

Context prepare(const std::vector<Figure>& figures, const FigureOptions& o) {
  Context c;
  c.options = o;
  c.data_dir = o.out_dir / "data";
  c.cache_root = o.cache.empty() ? o.out_dir / "runs" / std::string(preset_name(o.preset)) : o.cache;
  c.suffix = "_" + std::string(preset_name(o.preset));
  for (Figure f : figures)
    for (const auto& name : sweeps_for(f, o.preset)) {
      if (c.sweeps.count(name)) continue;
      const std::string text = preset_sweep_text(name, o.preset);
      c.sweeps[name] = parse_sweep(text, name + c.suffix + ".sweep.toml", ".");
    }
  return c;
}

void write_sweep_files(const Context& c) {
  for (const auto& [name, sweep] : c.sweeps)
    common::write_file_atomically(c.data_dir / (name + c.suffix + ".sweep.toml"),
                                  "# generated by: " + common::invocation() + "\n" + preset_sweep_text(name, c.options.preset));
}


// Runs a gnuplot script that draws `stem`.png and `stem`.svg under the figures directory.
void draw(const Context& c, const std::string& stem, const std::string& plot, const std::string& size = "900,650") {
  common::draw_with_gnuplot(c.data_dir, stem, plot, size);
}

std::vector<std::pair<std::string, ForceRecord>> records(const Context& c, const std::string& sweep) {
  const RunCache cache(c.cache_root);
  std::vector<std::pair<std::string, ForceRecord>> out;
  for (const SweepRun* run : usable_runs(c, sweep)) out.emplace_back(run->label, read_force_record(cache.run_directory(run->scene)));
  if (out.empty()) throw InvalidParameter("figure", "no finished run in the " + sweep + " sweep yet");
  return out;
}

nlohmann::json fig2(const Context& c) {
  const auto runs = records(c, "steady");
  std::ostringstream points;
  points << common::csv_header("Fig. 2b: steady drag against Fr = U / sqrt(g h); normalised by rho g h D d with the paper's nominal rho "
                     "(and, in norm_measured, the bed's measured rho); errors are one standard error, correlation included")
         << std::setprecision(10)
         << "label,speed_m_s,froude,force_N,force_error_N,norm_nominal,norm_nominal_error,norm_measured,tau_int_blocks,effective_samples,"
            "stationary,drift_sigma\n";
  std::vector<DragPoint> drag;
  nlohmann::json j;
  j["points"] = nlohmann::json::array();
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
  const std::string stem = "fig2" + c.suffix;
  common::write_file_atomically(c.data_dir / (stem + ".csv"), points.str());
  // The laws, where the sweep reaches each regime.
  std::ostringstream laws;
  laws << common::csv_header("Fig. 2b: the steady laws fitted to the points (Sec. III); paper: C_Dqs ~ 1, C_Di ~ 0.8, 3.2 Fr - 3.3, Fr_c ~ 1.6")
       << std::setprecision(10) << "quantity,value,error,points,paper\n";
  double cdqs = paper::kQuasistaticDrag, cdi = paper::kInertialDrag, slope = paper::kLinearSlope, intercept = paper::kLinearIntercept;
  try {
    SteadyLawOptions partial;
    partial.require_all = false;  // a sweep may not reach every regime yet: NaN rows then
    const SteadyLaws l = fit_steady_laws(drag, partial);
    const auto or_paper = [](double v, double paper) { return std::isfinite(v) ? v : paper; };
    cdqs = or_paper(l.quasistatic, 1.0);
    cdi = or_paper(l.inertial, paper::kInertialDrag);
    slope = or_paper(l.slope, paper::kLinearSlope);
    intercept = or_paper(l.intercept, paper::kLinearIntercept);
    laws << "C_Dqs," << l.quasistatic << "," << l.quasistatic_error << "," << l.quasistatic_points << ",1\n"
         << "C_Di," << l.inertial << "," << l.inertial_error << "," << l.inertial_points << "," << paper::kInertialDrag << "\n"
         << "linear_slope," << l.slope << "," << l.slope_error << "," << l.linear_points << "," << paper::kLinearSlope << "\n"
         << "linear_intercept," << l.intercept << "," << l.intercept_error << "," << l.linear_points << "," << paper::kLinearIntercept << "\n"
         << "Fr_c," << l.crossover << "," << l.crossover_error << ",," << std::sqrt(2.0 * paper::kQuasistaticDrag / paper::kInertialDrag) << "\n";
    const auto value = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    j["laws"] = {{"C_Dqs", value(l.quasistatic)}, {"C_Dqs_error", value(l.quasistatic_error)}, {"C_Di", value(l.inertial)}, {"C_Di_error", value(l.inertial_error)},
                 {"slope", value(l.slope)}, {"slope_error", value(l.slope_error)}, {"intercept", value(l.intercept)},
                 {"intercept_error", value(l.intercept_error)}, {"Fr_c", value(l.crossover)}, {"Fr_c_error", value(l.crossover_error)}};
  } catch (const InvalidParameter& e) {
    laws << "# not fitted: " << e.what() << "\n";
    j["laws"] = nullptr;
  }
  common::write_file_atomically(c.data_dir / (stem + "_laws.csv"), laws.str());
  double inset_max = 1.0;
  for (const auto& p : drag)
    if (p.froude >= 1.5 && p.froude <= 6.5) inset_max = std::max(inset_max, p.value + p.error);
  double froude_min = 0.2;
  for (const auto& p : drag) froude_min = std::min(froude_min, 0.7 * p.froude);
  std::ostringstream gp;
  gp << "set datafile separator ','\nset multiplot\nset logscale xy\nset xrange [" << froude_min << ":20]\nset yrange [0.3:200]\n"
     << "set xlabel 'Fr = U / (g h)^{1/2}'\nset ylabel 'F_S / ({/Symbol r} g h D d)   ({/Symbol r} nominal)'\nset key top left\nset grid\n"
     << "plot '" << stem << ".csv' using 3:6:7 with yerrorbars pt 7 lc 'black' title 'DEM (this project)', \\\n"
     << "  1 dt 2 lc 'gray40' title 'paper: plateau 1', 0.4*x**2 dt 2 lc 'gray40' title 'paper: 0.4 Fr^2', \\\n"
     << "  (x <= 0.5 ? " << cdqs << " : 1/0) lc 'blue' title sprintf('fit: plateau %.2f (Fr <= 0.5)', " << cdqs << "), " << cdi / 2 << "*x**2 lc 'red' title sprintf('fit: %.2f Fr^2', "
     << cdi / 2 << ")\n"
     << "set origin 0.55,0.1\nset size 0.42,0.42\nunset logscale\nset xrange [1.5:6.5]\nset yrange [0:" << 1.15 * inset_max << "]\nunset xlabel\nunset ylabel\nset key off\n"
     << "plot '" << stem << ".csv' using 3:6:7 with yerrorbars pt 7 lc 'black', 3.2*x-3.3 dt 2 lc 'gray40', " << slope << "*x+(" << intercept
     << ") lc 'dark-green'\n";
  draw(c, stem, gp.str());

  if (fig2a) {
    const SteadyForce s = steady_force(*fig2a);
    const double D = fig2a->scene.intruder.diameter, x0 = fig2a->scene.intruder.x0, scale = s.force_scale_nominal;
    std::ostringstream a;
    a << common::csv_header("Fig. 2a: force against x/D at U = 0.5 m/s, blocks of " + std::to_string(fig2a->scene.record.block_steps) +
                  " steps (the finest record), and averages over Delta x / D = 0.2 (the paper's 1e5 steps); nominal rho. "
                  "mean over the steady window: " + num(s.force.mean / scale) + " +- " + num(s.force.standard_error / scale))
      << std::setprecision(10) << "x_over_D,block,average_0.2D\n";
    double sum = 0.0;
    int n = 0;
    double bin = 0.0;
    for (const auto& b : fig2a->blocks) {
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
    common::write_file_atomically(c.data_dir / ("fig2a" + c.suffix + ".csv"), a.str());
    std::ostringstream gpa;
    gpa << "set datafile separator ','\nset yrange [0:" << 6.0 * s.force.mean / scale << "]\nset xlabel 'x / D'\nset ylabel 'F / ({/Symbol r} g h D d)'\nset key top left\nset grid\n"
        << "plot 'fig2a" << c.suffix << ".csv' using 1:2 with lines lc 'gray70' title 'blocks of " << fig2a->scene.record.block_steps
        << " steps', '' using 1:3 with linespoints pt 7 ps 0.5 lc 'black' title '{/Symbol D}x/D = 0.2', " << s.force.mean / scale
        << " dt 2 lw 2 lc 'red' title sprintf('F_S = %.2f (steady window)', " << s.force.mean / scale << ")\n";
    draw(c, "fig2a" + c.suffix, gpa.str());
  }
  return j;
}

// F_S(U) between the measured F_Si and F_Sf, linear in U (the paper chose U_i, U_f in the
// range where the drag grows linearly), plus C_AM rho V dU/dt.
double theory_force(const AddedMassMeasurement& a, const dem::MotionSpec& m, double volume, double density, double cam, double t) {
  const double u = dem::program_speed(m, t);
  const double fs = a.initial.force.mean + (a.final_.force.mean - a.initial.force.mean) * (u - m.initial_speed) / (m.final_speed - m.initial_speed);
  const bool ramp = t > m.ramp_start && t < m.ramp_start + a.ramp_duration;
  return fs + (ramp ? cam * density * volume * m.acceleration : 0.0);
}

double eq1_cam(double d_over_D) { return theory::cam_exponential(theory::SizeRatioLaw{}.alpha(d_over_D), 2); }

struct UnsteadyRun {
  std::string sweep, label;
  ForceRecord record;
  AddedMassMeasurement measurement;
};

std::vector<UnsteadyRun> unsteady_runs(const Context& c, const std::vector<std::string>& sweeps) {
  std::vector<UnsteadyRun> out;
  for (const auto& name : sweeps) {
    if (!c.sweeps.count(name)) continue;
    if (usable_runs(c, name).empty()) continue;  // (available_only: nothing of this sweep yet)
    for (auto& [label, r] : records(c, name)) {
      UnsteadyRun u{name, label, r, added_mass_force(r)};
      out.push_back(std::move(u));
    }
  }
  return out;
}

nlohmann::json fig3(const Context& c) {
  const auto runs = unsteady_runs(c, {"unsteady"});
  if (runs.empty()) throw InvalidParameter("figure", "no finished run in the unsteady sweep yet");
  std::vector<AddedMassMeasurement> all;
  for (const auto& r : runs) all.push_back(r.measurement);
  const AddedMassFit fit = fit_added_mass(all);
  const std::string stem = "fig3" + c.suffix;
  std::ostringstream data, theory_data;
  data << common::csv_header("Fig. 3: F(t)/F_Si against t - t_a for each Gamma, averaged over tau/10 (the paper's filter); F_Si of each run")
       << std::setprecision(10) << "gamma,t_minus_ta_ms,force_over_FSi\n";
  theory_data << common::csv_header("Fig. 3: F_S(U(t)) + C_AM rho V dU/dt over F_Si, F_S linear in U between the run's F_Si and F_Sf; C_AM measured (fit "
                          "of this sweep, nominal rho) and from Eq. (1) with alpha = 1/4 + 2 d/D")
              << std::setprecision(10) << "gamma,t_minus_ta_ms,measured_cam,eq1_cam\n";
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
    const double volume = dem::intruder_volume(r.record.scene);
    for (int i = 0; i <= 400; ++i) {
      const double t = t_lo + (t_hi - t_lo) * i / 400.0;
      theory_data << m.acceleration << "," << t * 1e3 << ","
                  << theory_force(a, m, volume, r.record.density_nominal, fit.nominal.slope, m.ramp_start + t) / fsi << ","
                  << theory_force(a, m, volume, r.record.density_nominal, eq1_cam(d / D), m.ramp_start + t) / fsi << "\n";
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
  common::write_file_atomically(c.data_dir / (stem + ".csv"), data.str());
  common::write_file_atomically(c.data_dir / (stem + "_theory.csv"), theory_data.str());
  draw(c, stem, plot, "1100,800");
  return j;
}

nlohmann::json fit_json(const ProportionalFit& f) {
  return {{"cam", f.slope}, {"cam_error", f.standard_error}, {"half_width_95", f.half_width_95}, {"half_width_95_student", f.half_width_95_student}, {"chi2_per_dof", f.chi2_per_dof}, {"runs", f.points}};
}

nlohmann::json fig4(const Context& c) {
  const auto runs = unsteady_runs(c, {"unsteady", "density", "size"});
  const std::string stem = "fig4" + c.suffix;
  std::ostringstream per_run;
  per_run << common::csv_header("Fig. 4 inset: F_AM = <F>_tau - (F_Si + F_Sf)/2 of each run against rho V Gamma, both over F_Si; rho nominal "
                      "(the paper's 2 phi rho_g / 3); errors one standard error")
          << std::setprecision(10)
          << "sweep,label,D_over_d,density_nominal,density_measured,gamma,F_Si_N,F_AM_N,F_AM_error_N,rhoVGamma_nominal_N,rhoVGamma_measured_N,"
             "x_inset,y_inset,y_inset_error\n";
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
            << a.added_mass_force_error / fsi << "\n";
    if (std::abs(r.record.density_nominal - 1000.0) < 1e-9 * 1000.0) by_size[std::round(ratio * 1e6) / 1e6].push_back(a);
    if (std::abs(ratio - 15.0) < 1e-9) by_density_15[r.record.density_nominal].push_back(a);
  }
  common::write_file_atomically(c.data_dir / (stem + "_runs.csv"), per_run.str());

  std::ostringstream cams;
  cams << common::csv_header("Fig. 4: C_AM from the DEM (fit of F_AM = C_AM rho V Gamma through the origin over the runs at each D/d, rho = 1000) "
                   "with both densities, beside Eq. (1) with alpha = 1/4 + 2 d/D")
       << std::setprecision(10) << "d_over_D,cam_nominal,cam_nominal_error,cam_nominal_half_width_95,cam_measured,cam_measured_error,runs,chi2_per_dof,eq1\n";
  nlohmann::json j;
  j["points"] = nlohmann::json::array();
  for (const auto& [ratio, list] : by_size) {
    const AddedMassFit f = fit_added_mass(list);
    cams << 1.0 / ratio << "," << f.nominal.slope << "," << f.nominal.standard_error << "," << f.nominal.half_width_95 << "," << f.measured.slope << ","
         << f.measured.standard_error << "," << f.nominal.points << "," << f.nominal.chi2_per_dof << "," << eq1_cam(1.0 / ratio) << "\n";
    j["points"].push_back({{"d_over_D", 1.0 / ratio}, {"nominal", fit_json(f.nominal)}, {"measured", fit_json(f.measured)}, {"eq1", eq1_cam(1.0 / ratio)}});
    if (std::abs(ratio - 15.0) < 1e-9) {
      j["cam"] = f.nominal.slope;
      j["cam_error"] = f.nominal.standard_error;
      j["cam_half_width_95"] = f.nominal.half_width_95;
      j["cam_measured_density"] = f.measured.slope;
      j["cam_measured_density_error"] = f.measured.standard_error;
      j["cam_eq1"] = eq1_cam(1.0 / 15.0);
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
  std::ostringstream gp;
  gp << "set datafile separator ','\nset multiplot\nset logscale xy\nset xrange [1e-3:1]\nset yrange [0.3:20]\nset xlabel 'd/D'\nset ylabel 'C_{AM}'\n"
     << "set key bottom right\nset grid\n"
     << "plot '" << stem << "_theory.csv' using 1:2 with lines lw 2 lc 'black' title 'Eq. (1), {/Symbol a} = 1/4 + 2 d/D', \\\n"
     << "  '" << stem << ".csv' using 1:2:3 with yerrorbars pt 13 ps 1.5 lc 'red' title 'DEM, {/Symbol r} nominal', \\\n"
     << "  '' using 1:5:6 with yerrorbars pt 12 ps 1.2 lc 'blue' title 'DEM, {/Symbol r} measured', \\\n"
     << "  '" << stem << "_field.csv' using 1:7:8 with yerrorbars pt 9 ps 1.3 lc 'dark-green' title 'measured field, quadrature', \\\n"
     << "  '' using 1:5:6 with yerrorbars pt 8 ps 1.3 lc 'dark-green' title 'measured field, Eq. (1) at its {/Symbol l}', \\\n"
     << "  '-' using 1:2:3 with yerrorbars pt 6 lc 'gray40' title 'paper: 0.8 +- 0.1 at D = 15 d (drawn at 1.1 d/D)'\n" << 1.1 / 15.0 << ",0.8,0.1\ne\n"
     << "set origin 0.1,0.5\nset size 0.45,0.45\nunset logscale\nset autoscale\nset xlabel '{/Symbol r} V {/Symbol G} / F_{Si}' offset 0,0.8\n"
     << "set ylabel 'F_{AM} / F_{Si}' offset 1.5,0\nset key top left font ',8'\n"
     << "plot '" << stem << "_runs.csv' using ($3==15 && $4==1000 ? $12 : NaN):13:14 with yerrorbars pt 4 lc 'black' title '{/Symbol r} = 10^3', \\\n"
     << "  '' using ($3==15 && $4!=1000 ? $12 : NaN):13:14 with yerrorbars pt 2 lc 'dark-green' title '{/Symbol r} = 10^2, 10^4', \\\n"
     << "  0.8*x dt 2 lc 'gray40' title '0.8 (paper)', " << j["cam"].get<double>() << "*x lc 'red' title 'fit'\n";
  draw(c, stem, gp.str());
  return j;
}

// One setting of the study: the steady drag at two speeds and C_AM, with the wall time
// each cost.
struct Setting {
  std::string study, tag;
  double parameter = 0.0;
  std::map<std::string, std::pair<MeanEstimate, double>> steady;  // "U-0.5" -> (F_S / rho g h D d, wall s)
  std::optional<ProportionalFit> cam;
  double cam_wall = 0.0;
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
    if (r.scene.motion.program == dem::Program::constant) {
      const SteadyForce f = steady_force(r);
      MeanEstimate m = f.force;
      m.mean /= f.force_scale_nominal;
      m.standard_error /= f.force_scale_nominal;
      by_tag[tag].steady[what] = {m, r.wall_seconds};
    } else {
      // A short container can leave no steady window after a slow ramp: that run is left
      // out of its setting's C_AM (and named in the output), not the whole study.
      try {
        ramps[tag].push_back(added_mass_force(r));
        by_tag[tag].cam_wall += r.wall_seconds;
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

nlohmann::json precision(const Context& c) {
  // The reference of each study: the finest step, the paper's stiffness, the longest
  // container. The quick preset's own settings (t_c / 25, E = 1e9 Pa, L = 200 d) are the
  // step study's "step-25" runs, shared with the stiffness and length studies.
  std::vector<Setting> step = settings_of(c, "precision-step", "step_factor");
  std::vector<Setting> stiffness = settings_of(c, "precision-stiffness", "youngs_modulus");
  std::vector<Setting> length = settings_of(c, "precision-length", "container_length");
  const auto find = [](std::vector<Setting>& v, double p) -> Setting& {
    for (auto& s : v)
      if (std::abs(s.parameter - p) < 1e-9 * std::abs(p)) return s;
    throw InvalidParameter("figure", "the precision study lacks a setting");
  };
  Setting quick = find(step, 25.0);
  Setting quick_e = quick, quick_l = quick;
  quick_e.study = "youngs_modulus";
  quick_e.parameter = 1e9;
  quick_e.tag = "E-1e9";
  quick_l.study = "container_length";
  quick_l.parameter = 0.2;
  quick_l.tag = "L-0.2";
  stiffness.push_back(quick_e);
  length.insert(length.begin() + 1, quick_l);

  // Tolerances: the paper's error bar on C_AM (0.1); for the steady drag, which the paper
  // gives without one, 5% (a whole run's scatter in trial runs).
  const double cam_tolerance = 0.1, drag_tolerance = 0.05;
  std::ostringstream table;
  table << common::csv_header("Error against run time (quick bed, D = 15 d): the deviation of F_S/(rho g h D d) at U = 0.5 and 1.5 m/s (Fr ~ 1.3, 3.8) "
                    "and of C_AM (fit over Gamma = 62.5..500 m/s^2) from the reference setting of each study, with its error bar (the two "
                    "runs' errors combined, as independent realisations), against the wall time of the runs on one core. Tolerance: 0.1 on "
                    "C_AM (the paper's error bar), 5% on F_S")
        << std::setprecision(8)
        << "study,setting,quantity,value,error,reference,deviation,deviation_error,relative_deviation,wall_seconds,within_tolerance,"
           "consistent_with_reference\n";
  nlohmann::json j;
  j["rows"] = nlohmann::json::array();
  j["recommended"] = nlohmann::json::object();
  const auto emit = [&](const std::string& study, const std::string& setting, const std::string& quantity, double value, double error,
                        double ref, double ref_error, double wall, double tolerance, bool relative) {
    const double dev = value - ref, dev_err = std::hypot(error, ref_error);
    const double scaled = relative ? dev / ref : dev;
    const bool within = std::abs(scaled) <= tolerance;
    // Whether the two settings are told apart at all: the deviation within two of its
    // standard errors (a setting against itself, the reference row, is consistent).
    const bool consistent = !(dev_err > 0.0) || std::abs(dev) < 2.0 * dev_err;
    table << study << "," << setting << "," << quantity << "," << value << "," << error << "," << ref << "," << dev << "," << dev_err << "," << dev / ref
          << "," << wall << "," << (within ? 1 : 0) << "," << (consistent ? 1 : 0) << "\n";
    j["rows"].push_back({{"study", study}, {"setting", setting}, {"quantity", quantity}, {"value", value}, {"error", error}, {"deviation", dev},
                         {"deviation_error", dev_err}, {"wall_seconds", wall}, {"within_tolerance", within}, {"consistent", consistent}});
  };
  const auto study_rows = [&](std::vector<Setting>& v, const Setting& ref_steady, const Setting* ref_cam) {
    for (const auto& s : v) {
      for (const auto& [what, mw] : s.steady) {
        const auto it = ref_steady.steady.find(what);
        if (it == ref_steady.steady.end()) continue;
        emit(s.study, s.tag, "F_S " + what, mw.first.mean, mw.first.standard_error, it->second.first.mean, it->second.first.standard_error,
             mw.second, drag_tolerance, true);
      }
      if (s.cam && ref_cam && ref_cam->cam)
        emit(s.study, s.tag, "C_AM", s.cam->slope, s.cam->standard_error, ref_cam->cam->slope, ref_cam->cam->standard_error, s.cam_wall,
             cam_tolerance, false);
    }
  };
  for (const auto* v : {&step, &stiffness, &length})
    for (const auto& st : *v)
      for (const auto& why : st.excluded) j["excluded"].push_back(why);
  study_rows(step, find(step, 400.0), &find(step, 200.0));
  study_rows(stiffness, quick_e, &quick_e);
  study_rows(length, find(length, 0.375), &find(length, 0.375));

  // The averaging window: the first k D of the quick run's steady window at U = 0.5 m/s
  // against its whole window.
  {
    const RunCache cache(c.cache_root);
    for (const auto& run : c.sweeps.at("precision-step").runs) {
      if (run.label != "step-25-U-0.5") continue;
      const ForceRecord r = read_force_record(cache.run_directory(run.scene));
      const SteadyForce whole = steady_force(r);
      const double D = r.scene.intruder.diameter, scale = whole.force_scale_nominal;
      std::vector<double> drag;
      double x_begin = 0.0;
      long steps_total = 0;
      for (const auto& b : r.blocks) steps_total += b.steps;
      for (const auto& b : r.blocks) {
        if (b.time < whole.window_begin || b.time > whole.window_end || b.steps != r.scene.record.block_steps) continue;
        if (drag.empty()) x_begin = b.x;
        drag.push_back(-b.fx / scale);
        for (double k : {1.0, 2.0, 4.0}) {
          if (std::abs(b.x - x_begin - k * D) < 0.5 * r.time_step * b.speed * static_cast<double>(b.steps)) {
            const MeanEstimate m = estimate_mean(drag);
            const double wall = r.wall_seconds * static_cast<double>(drag.size() * r.scene.record.block_steps) / static_cast<double>(steps_total);
            emit("window", num(k) + "D", "F_S U-0.5", m.mean, m.standard_error, whole.force.mean / scale, whole.force.standard_error / scale, wall,
                 drag_tolerance, true);
          }
        }
      }
    }
  }
  const std::string stem = "precision" + c.suffix;
  common::write_file_atomically(c.data_dir / (stem + ".csv"), table.str());
  std::ostringstream gp;
  gp << "set datafile separator ','\nset multiplot layout 1,2\nset logscale x\nset grid\nset key top right font ',9'\n"
     << "set xlabel 'wall time of the runs on one core [s]'\nset ylabel 'deviation of F_S from the reference [relative]'\n"
     << "set yrange [-0.4:0.4]\n"
     << "plot for [s in 'step_factor youngs_modulus container_length window'] '" << stem
     << ".csv' using ($10):((strcol(1) eq s && strcol(3)[1:3] eq 'F_S') ? $9 : NaN):($8/$6) with yerrorbars pt 7 title s noenhanced, \\\n"
     << "  0.05 dt 2 lc 'gray40' title '5%', -0.05 dt 2 lc 'gray40' notitle\n"
     << "set ylabel 'deviation of C_{AM} from the reference'\nset yrange [-0.6:0.6]\n"
     << "plot for [s in 'step_factor youngs_modulus container_length'] '" << stem
     << ".csv' using ($10):((strcol(1) eq s && strcol(3) eq 'C_AM') ? $7 : NaN):8 with yerrorbars pt 7 title s noenhanced, \\\n"
     << "  0.1 dt 2 lc 'gray40' title 'paper: +-0.1', -0.1 dt 2 lc 'gray40' notitle\n";
  draw(c, stem, gp.str(), "1200,550");
  return j;
}

}  // namespace

// Every run the figures need, once, so that `jobs` runs overlap across sweeps and a bed
// shared by two sweeps is prepared once.
Sweep combined_sweep(const Context& c) {
  Sweep all;
  all.name = "figures";
  std::set<std::string> keys;
  for (const auto& [name, sweep] : c.sweeps)
    for (const auto& run : sweep.runs)
      if (keys.insert(run_key(run.scene)).second) all.runs.push_back(run);
  return all;
}

std::vector<std::string> figure_commands(const std::vector<Figure>& figures, const FigureOptions& o) {
  Context c = prepare(figures, o);
  write_sweep_files(c);
  const std::string exe = o.executable.empty() ? this_executable() : o.executable;
  return sweep_commands(combined_sweep(c), RunCache(c.cache_root), exe);
}

nlohmann::json make_figures(const std::vector<Figure>& figures, const FigureOptions& o) {
  if (!common::gnuplot_available()) throw common::OutputError("gnuplot not found on PATH");
  Context c = prepare(figures, o);
  common::require_writable_directory(c.data_dir);
  common::require_writable_directory(c.cache_root);
  write_sweep_files(c);
  const Sweep all = combined_sweep(c);
  SweepOptions so;
  so.jobs = o.jobs;
  so.quiet = o.quiet;
  so.launcher = o.launcher;
  if (!o.available_only) run_sweep(all, RunCache(c.cache_root), so);
  for (const auto& [name, sweep] : c.sweeps) usable_runs(c, name);  // (available_only: notes every missing run)
  nlohmann::json out;
  out["preset"] = preset_name(o.preset);
  for (Figure f : figures) {
    const std::string name(figure_name(f));
    const auto draw_one = [&] { return f == Figure::fig2 ? fig2(c) : f == Figure::fig3 ? fig3(c) : f == Figure::fig4 ? fig4(c) : precision(c); };
    if (!o.available_only) {
      out[name] = draw_one();
      continue;
    }
    try {
      out[name] = draw_one();
    } catch (const InvalidParameter& e) {
      out[name] = {{"skipped", e.what()}};
    }
  }
  if (o.available_only) out["missing_runs"] = *c.missing;
  return out;
}

}  // namespace addedmass::compare
