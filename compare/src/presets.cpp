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
using detail::num;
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

}  // namespace addedmass::compare
