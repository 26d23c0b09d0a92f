// `addedmass theory ...`: the theory module on the command line.
#include <algorithm>
#include <cmath>
#include <limits>
#include <filesystem>
#include <numeric>

#include "addedmass/core/files.hpp"
#include "addedmass/compare/figures/theory_figures.hpp"
#include "addedmass/theory/closed_form.hpp"
#include "addedmass/theory/drag.hpp"
#include "addedmass/theory/response.hpp"
#include "addedmass/core/error.hpp"
#include "addedmass/theory/inverse.hpp"
#include "addedmass/theory/quadrature.hpp"
#include "addedmass/theory/velocity_field.hpp"
#include "addedmass/theory/work_precision.hpp"
#include "addedmass/model/program.hpp"
#include "addedmass/model/scene.hpp"
#include "command.hpp"

namespace addedmass::app {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using core::InvalidParameter;

// ---- shared options ------------------------------------------------------------------

// alpha = lambda/D given directly, or from d/D through the size-ratio law.
struct AlphaOptions {
  double alpha = 0.0;
  double grain_over_body = 0.0;
  theory::SizeRatioLaw law;
  CLI::Option* alpha_option = nullptr;
  CLI::Option* ratio_option = nullptr;

  void add(CLI::App* sub) {
    alpha_option = sub->add_option("--alpha", alpha, "alpha = lambda/D, the flow's decay length over D");
    ratio_option = sub->add_option("--d-over-D", grain_over_body,
                                   "grain over body diameter d/D; alpha = alpha0 + alpha1 d/D");
    alpha_option->excludes(ratio_option);
    sub->add_option("--alpha0", law.alpha0, "size-ratio law intercept (paper: 1/4)")->capture_default_str();
    sub->add_option("--alpha1", law.alpha1, "size-ratio law slope (paper: 2)")->capture_default_str();
  }
  bool given() const { return alpha_option->count() > 0 || ratio_option->count() > 0; }
  double resolve() const {
    if (alpha_option->count()) {
      core::require_positive_finite(alpha, "alpha");
      return alpha;
    }
    if (!ratio_option->count()) throw InvalidParameter("alpha", "give --alpha or --d-over-D");
    if (!std::isfinite(law.alpha0)) throw InvalidParameter("alpha0", "must be finite");
    if (!std::isfinite(law.alpha1)) throw InvalidParameter("alpha1", "must be finite");
    return law.alpha(grain_over_body);
  }
};

struct LayerOptions {
  theory::Layer layer;
  void add(CLI::App* sub) {
    sub->add_option("--body-diameter", layer.body_diameter, "D, the intruder's diameter [m]")->capture_default_str();
    sub->add_option("--grain-diameter", layer.grain_diameter, "d, the mean grain diameter [m]")->capture_default_str();
    sub->add_option("--depth", layer.depth, "h, the intruder's depth below the free surface [m]")->capture_default_str();
    sub->add_option("--density", layer.density, "rho, the layer's bulk density [kg/m^3]")->capture_default_str();
    sub->add_option("--gravity", layer.gravity, "g [m/s^2]")->capture_default_str();
  }
};

struct DragOptions {
  theory::DragCoefficients coefficients;
  void add(CLI::App* sub) {
    sub->add_option("--cd-quasistatic", coefficients.quasistatic, "C_Dqs (paper: 1)")->capture_default_str();
    sub->add_option("--cd-inertial", coefficients.inertial, "C_Di (paper: 0.8)")->capture_default_str();
  }
};

// C_AM given, or from Eq. (1) with alpha given or from the layer's d/D.
struct CamOptions {
  double cam = 0.0;
  CLI::Option* cam_option = nullptr;
  AlphaOptions alpha;
  void add(CLI::App* sub) {
    cam_option = sub->add_option("--cam", cam, "C_AM (default: Eq. (1) with the size-ratio law at the layer's d/D)");
    alpha.add(sub);
    cam_option->excludes(alpha.alpha_option)->excludes(alpha.ratio_option);
  }
  double resolve(const theory::Layer& layer) const {
    if (cam_option->count()) {
      core::require_positive_finite(cam, "cam");
      return cam;
    }
    if (alpha.given()) return theory::cam_exponential(alpha.resolve(), 2);
    return theory::cam_exponential(alpha.law.alpha(layer.grain_diameter / layer.body_diameter), 2);
  }
};

void require_dimension_option(int dim) { core::require_dimension(dim, "dim"); }

// ---- theory cam ------------------------------------------------------------------------

struct CamCommand {
  AlphaOptions alpha;
  int dim = 2;
  std::vector<std::string> field = {"exponential"};
  std::string method = "auto";
  double tol = 1e-10;
  bool as_json = false;

  void add(CLI::App* theory_cmd, Dispatch& dispatch) {
    CLI::App* sub = theory_cmd->add_subcommand("cam", "C_AM of a velocity field, by quadrature (and in closed form for the exponential field)");
    alpha.add(sub);
    sub->add_option("--dim", dim, "2 (cylinder) or 3 (sphere)")->capture_default_str();
    sub->add_option("--field", field, "exponential | potential | table FILE")->expected(1, 2)->capture_default_str();
    sub->add_option("--method", method,
                    "gauss-laguerre | gsl-qag | gsl-qagiu | boost-gauss-kronrod | boost-exp-sinh | auto | closed-form")
        ->capture_default_str();
    sub->add_option("--tol", tol, "requested relative tolerance")->capture_default_str();
    sub->add_flag("--json", as_json, "print one JSON object");
    sub->callback([this, &dispatch] { dispatch.action = [this](std::ostream& out) { return run(out); }; });
  }

  int run(std::ostream& out) const {
    require_dimension_option(dim);
    const std::string& kind = field.front();
    std::unique_ptr<theory::VelocityField> velocity;
    std::optional<double> alpha_value;
    json j;
    if (kind == "exponential") {
      if (field.size() != 1) throw InvalidParameter("field", "exponential takes no file");
      alpha_value = alpha.resolve();
      velocity = theory::make_exponential_field(*alpha_value, dim);
    } else if (kind == "potential") {
      if (field.size() != 1) throw InvalidParameter("field", "potential takes no file");
      if (alpha.given()) throw InvalidParameter("alpha", "potential flow has no decay length");
      velocity = theory::make_potential_field(dim);
    } else if (kind == "table") {
      if (field.size() != 2) throw InvalidParameter("field", "give the table's file: --field table FILE");
      if (alpha.given()) throw InvalidParameter("alpha", "a tabulated field carries its own lengths");
      theory::FieldTable table = theory::read_field_table(field[1]);
      if (table.dimension != dim)
        throw InvalidParameter("dim", "the table " + field[1] + " is for dimension " +
                                          std::to_string(table.dimension));
      velocity = theory::make_tabulated_field(std::move(table));
      j["table"] = field[1];
    } else {
      throw InvalidParameter("field", "unknown field '" + kind + "' (exponential, potential, table FILE)");
    }
    if (!std::isfinite(tol) || tol <= 0.0 || tol >= 1.0)
      throw InvalidParameter("tol", "must be a relative tolerance in (0, 1), got " + number(tol));

    j["field"] = kind;
    j["dim"] = dim;
    j["tolerance"] = tol;
    if (alpha_value) {
      j["alpha"] = *alpha_value;
      if (alpha.ratio_option->count()) j["d_over_D"] = alpha.grain_over_body;
      j["closed_form"] = theory::cam_exponential(*alpha_value, dim);
    } else {
      j["alpha"] = nullptr;
    }

    if (method == "closed-form") {
      if (!alpha_value) throw InvalidParameter("method", "closed-form exists for the exponential field only");
      j["cam"] = j["closed_form"];
      j["method"] = "closed-form";
      j["error_estimate"] = std::abs(*alpha_value) * 0.0 + 4.0 * std::numeric_limits<double>::epsilon() * j["cam"].get<double>();
      j["evaluations"] = 0;
      j["seconds"] = 0.0;
      j["converged"] = true;
    } else {
      theory::QuadratureOptions options;
      options.relative_tolerance = tol;
      const theory::QuadratureResult r = theory::integrate_cam(*velocity, theory::parse_method(method), options);
      if (!r.converged) {
        std::cerr << "addedmass: error: " << theory::method_name(r.method)
                  << " did not meet the tolerance " << tol << " for C_AM: " << r.message << "\n";
        return kExitFailure;
      }
      j["cam"] = r.cam;
      j["method"] = std::string(theory::method_name(r.method));
      j["requested_method"] = method;
      j["error_estimate"] = r.error_estimate;
      j["evaluations"] = r.evaluations;
      j["seconds"] = r.seconds;
      j["converged"] = true;
    }
    if (as_json) {
      out << j.dump(2) << "\n";
    } else {
      out << "C_AM = " << number(j["cam"].get<double>()) << "  (" << kind << " field, dim "
          << dim;
      if (alpha_value) out << ", alpha = " << number(*alpha_value);
      out << ")\n  method " << j["method"].get<std::string>() << ", error estimate "
          << number(j["error_estimate"].get<double>()) << ", " << j["evaluations"].get<long>()
          << " evaluations, " << number(j["seconds"].get<double>()) << " s\n";
      if (alpha_value) out << "  closed form " << number(j["closed_form"].get<double>()) << "\n";
    }
    return 0;
  }
};

// ---- theory invert ---------------------------------------------------------------------

struct InvertCommand {
  double cam = 0.0;
  int dim = 2;
  theory::SizeRatioLaw law;
  bool as_json = false;

  void add(CLI::App* theory_cmd, Dispatch& dispatch) {
    CLI::App* sub = theory_cmd->add_subcommand("invert", "alpha (and d/D under the size-ratio law) from a measured C_AM");
    sub->add_option("--cam", cam, "the measured C_AM")->required();
    sub->add_option("--dim", dim, "2 (cylinder) or 3 (sphere)")->capture_default_str();
    sub->add_option("--alpha0", law.alpha0, "size-ratio law intercept")->capture_default_str();
    sub->add_option("--alpha1", law.alpha1, "size-ratio law slope")->capture_default_str();
    sub->add_flag("--json", as_json, "print one JSON object");
    sub->callback([this, &dispatch] { dispatch.action = [this](std::ostream& out) { return run(out); }; });
  }

  int run(std::ostream& out) const {
    require_dimension_option(dim);
    if (!std::isfinite(law.alpha0)) throw InvalidParameter("alpha0", "must be finite");
    if (!std::isfinite(law.alpha1) || law.alpha1 == 0.0) throw InvalidParameter("alpha1", "must be finite and non-zero");
    const auto solutions = theory::invert_cam(cam, dim, law);
    const theory::CamMinimum minimum = theory::cam_minimum(dim);
    json j;
    j["cam"] = cam;
    j["dim"] = dim;
    j["alphas"] = json::array();
    j["d_over_D"] = json::array();
    j["branches"] = json::array();
    for (const auto& s : solutions) {
      j["alphas"].push_back(s.alpha);
      // No grain size gives alpha < alpha0 under the law: null rather than a negative d/D.
      j["d_over_D"].push_back(s.grain_over_body_diameter >= 0.0 ? json(s.grain_over_body_diameter) : json(nullptr));
      j["branches"].push_back(s.small_alpha_branch ? "small-alpha" : "large-alpha");
    }
    j["minimum"] = {{"alpha", minimum.alpha}, {"cam", minimum.cam}};
    j["law"] = {{"alpha0", law.alpha0}, {"alpha1", law.alpha1}};
    if (as_json) {
      out << j.dump(2) << "\n";
      return 0;
    }
    out << "C_AM = " << number(cam) << " (dim " << dim << "): " << solutions.size()
        << (solutions.size() == 1 ? " solution" : " solutions") << "\n";
    for (const auto& s : solutions) {
      out << "  alpha = " << number(s.alpha) << "  ("
          << (s.small_alpha_branch ? "small-alpha" : "large-alpha") << " branch), d/D = ";
      if (s.grain_over_body_diameter >= 0.0) out << number(s.grain_over_body_diameter) << "\n";
      else out << "none (alpha below alpha0 = " << core::shortest(law.alpha0) << ")\n";
    }
    out << "  minimum of the curve: C_AM = " << number(minimum.cam) << " at alpha = " << number(minimum.alpha) << "\n";
    return 0;
  }
};

// ---- theory criteria -------------------------------------------------------------------

struct CriteriaCommand {
  LayerOptions layer;
  DragOptions drag;
  CamOptions cam;
  double speed = 0.5;
  double gamma = 0.0;
  double lag_time = 0.0, speed_change = 0.0;
  CLI::Option* gamma_option = nullptr;
  CLI::Option* lag_option = nullptr;
  bool as_json = false;

  void add(CLI::App* theory_cmd, Dispatch& dispatch) {
    CLI::App* sub = theory_cmd->add_subcommand("criteria", "when the added-mass force beats the steady drag (the Conclusion's thresholds)");
    sub->add_option("--speed", speed, "U [m/s]")->capture_default_str();
    gamma_option = sub->add_option("--gamma", gamma, "an acceleration to test [m/s^2]");
    lag_option = sub->add_option("--lag-time", lag_time,
                                 "T [s] of the grains' response (compare kernel): the added mass of a change Delta U then peaks at "
                                 "C_AM rho V Gamma (1 - exp(-Delta U / (Gamma T))), never above C_AM rho V Delta U / T");
    sub->add_option("--delta-u", speed_change, "Delta U [m/s], the change of speed the acceleration makes (with --lag-time)");
    layer.add(sub);
    drag.add(sub);
    cam.add(sub);
    sub->add_flag("--json", as_json, "print one JSON object");
    sub->callback([this, &dispatch] { dispatch.action = [this](std::ostream& out) { return run(out); }; });
  }

  int run(std::ostream& out) const {
    layer.layer.validate();
    const double c = cam.resolve(layer.layer);
    const auto k = theory::added_mass_criteria(speed, layer.layer, c, drag.coefficients);
    json j = {{"speed", speed}, {"froude", k.froude}, {"crossover_froude", k.crossover_froude},
              {"regime", k.inertial_regime ? "inertial" : "quasistatic"}, {"cam", c},
              {"gamma_quasistatic", k.gamma_quasistatic}, {"gamma_inertial", k.gamma_inertial},
              {"gamma_threshold", k.gamma_threshold}, {"g_h_over_D", k.simple_quasistatic},
              {"U2_over_D", k.simple_inertial}};
    double ratio = 0.0;
    if (gamma_option->count()) {
      core::require_positive_finite(gamma, "gamma");
      const double added = c * layer.layer.density * theory::displaced_volume(layer.layer) * gamma;
      const auto model = k.inertial_regime ? theory::DragModel::inertial : theory::DragModel::quasistatic;
      ratio = added / theory::steady_drag(speed, layer.layer, model, drag.coefficients);
      j["gamma"] = gamma;
      j["added_mass_over_steady"] = ratio;
    }
    const bool lagged = lag_option->count() > 0;
    double lagged_threshold = 0.0;
    if (lagged) {
      if (!(lag_time >= 0.0) || !std::isfinite(lag_time)) throw core::InvalidParameter("lag-time", "must be finite and >= 0");
      core::require_positive_finite(speed_change, "delta-u");
      lagged_threshold = theory::lagged_gamma_threshold(k.gamma_threshold, speed_change, lag_time);
      j["lag_time_s"] = lag_time;
      j["delta_u"] = speed_change;
      j["gamma_threshold_lagged"] = std::isfinite(lagged_threshold) ? json(lagged_threshold) : json(nullptr);
      j["delta_u_least"] = k.gamma_threshold * lag_time;  // below it no Gamma lets the added mass dominate
      if (gamma_option->count()) j["added_mass_over_steady_lagged"] = ratio * theory::ramp_peak_fraction(speed_change / gamma, lag_time);
    }
    if (as_json) {
      out << j.dump(2) << "\n";
      return 0;
    }
    out << "Fr = " << number(k.froude) << " (crossover Fr_c = " << number(k.crossover_froude)
        << "): " << (k.inertial_regime ? "inertial" : "quasistatic") << " regime, C_AM = " << number(c) << "\n"
        << "  added mass beats steady drag for Gamma > " << number(k.gamma_threshold) << " m/s^2\n"
        << "  quasistatic threshold (4 C_Dqs / (pi C_AM)) g h / D = " << number(k.gamma_quasistatic)
        << " m/s^2   (g h / D = " << number(k.simple_quasistatic) << ")\n"
        << "  inertial threshold (2 C_Di / (pi C_AM)) U^2 / D = " << number(k.gamma_inertial)
        << " m/s^2   (U^2 / D = " << number(k.simple_inertial) << ")\n";
    if (gamma_option->count())
      out << "  at Gamma = " << number(gamma) << " m/s^2: F_AM / F_S = " << number(ratio) << "\n";
    if (lagged) {
      out << "  with the lag T = " << number(lag_time) << " s over Delta U = " << number(speed_change) << " m/s: ";
      if (std::isfinite(lagged_threshold)) out << "added mass beats steady drag for Gamma > " << number(lagged_threshold) << " m/s^2";
      else out << "never (Delta U / T is not past the threshold: Delta U must exceed " << number(k.gamma_threshold * lag_time) << " m/s)";
      out << "\n";
      if (gamma_option->count())
        out << "  at Gamma = " << number(gamma) << " m/s^2 its peak F_AM / F_S = "
            << number(ratio * theory::ramp_peak_fraction(speed_change / gamma, lag_time)) << "\n";
    }
    return 0;
  }
};

// ---- theory force ----------------------------------------------------------------------

struct ForceCommand {
  LayerOptions layer;
  DragOptions drag;
  CamOptions cam;
  theory::VelocityProgram program;
  std::string drag_model = "linear";
  int samples = 201;
  double t_begin = 0.0, t_end = 0.0;
  CLI::Option* begin_option = nullptr;
  CLI::Option* end_option = nullptr;
  std::string csv;
  bool as_json = false;
  double lag_time = 0.0, cam_instant = 0.0;
  std::string program_file;

  void add(CLI::App* theory_cmd, Dispatch& dispatch) {
    CLI::App* sub = theory_cmd->add_subcommand(
        "force", "F(t) = F_S(U(t)) + rho V integral K(t - s) dU/ds ds for a ramp U_i -> Gamma -> U_f, or any scene's program (--program)");
    CLI::Option* ui = sub->add_option("--u-initial", program.initial_speed, "U_i [m/s]")->capture_default_str();
    CLI::Option* uf = sub->add_option("--u-final", program.final_speed, "U_f [m/s]")->capture_default_str();
    CLI::Option* g = sub->add_option("--gamma", program.acceleration, "Gamma, the ramp's acceleration [m/s^2]")->capture_default_str();
    CLI::Option* ta = sub->add_option("--t-accel", program.start_time, "t_a, the start of the ramp [s]")->capture_default_str();
    sub->add_option("--program", program_file,
                    "the motion of a scene file (.toml: any program) or of a table (.csv: time_s,speed_m_s, linear between rows) "
                    "instead of the ramp's options")
        ->excludes(ui)
        ->excludes(g)
        ->excludes(uf)
        ->excludes(ta);
    sub->add_option("--cam-instant", cam_instant,
                    "C_0: the part of C_AM that follows dU/dt at once, the rest (C_AM - C_0) lagging by T (compare kernel's two-part kernel)")
        ->capture_default_str();
    sub->add_option("--drag", drag_model, "steady drag law: quasistatic | inertial | max | sum | linear")->capture_default_str();
    sub->add_option("--samples", samples, "number of samples of F(t)")->capture_default_str();
    sub->add_option("--lag-time", lag_time,
                    "T [s] of the response kernel (C_AM/T) exp(-t/T): the added mass builds up and relaxes over T (0: Eq. (4)'s instant force)")
        ->capture_default_str();
    begin_option = sub->add_option("--t-begin", t_begin, "first sample time [s] (default: t_a - tau)");
    end_option = sub->add_option("--t-end", t_end, "last sample time [s] (default: t_a + 2 tau)");
    sub->add_option("--csv", csv, "write the samples to this CSV file");
    layer.add(sub);
    drag.add(sub);
    cam.add(sub);
    sub->add_flag("--json", as_json, "print one JSON object (samples included)");
    sub->callback([this, &dispatch] { dispatch.action = [this](std::ostream& out) { return run(out); }; });
  }

  int run(std::ostream& out) const {
    layer.layer.validate();
    if (!(lag_time >= 0.0) || !std::isfinite(lag_time)) throw core::InvalidParameter("lag-time", "must be finite and >= 0");
    if (!program_file.empty()) return run_program(out);
    if (cam_instant != 0.0) throw core::InvalidParameter("cam-instant", "is for --program: the ramp's closed form has one kernel");
    program.validate();
    const auto model = theory::parse_drag_model(drag_model);
    const double c = cam.resolve(layer.layer);
    const double tau = program.ramp_duration();
    const double begin = begin_option->count() ? t_begin : program.start_time - tau;
    const double end = end_option->count() ? t_end : program.start_time + 2.0 * tau;
    const auto series = theory::unsteady_force(program, layer.layer, c, model, drag.coefficients, begin, end, samples, lag_time);
    const double f_si = theory::steady_drag(program.initial_speed, layer.layer, model, drag.coefficients);
    const double f_sf = theory::steady_drag(program.final_speed, layer.layer, model, drag.coefficients);
    const double mass = c * layer.layer.density * theory::displaced_volume(layer.layer);
    const double fraction = theory::ramp_estimator_fraction(tau, lag_time);
    const double f_am = theory::ramp_added_mass_estimate(program, layer.layer, c, model, drag.coefficients, lag_time);

    std::ostringstream table;
    table << std::setprecision(17) << "# " << command_line() << "\n"
          << "time_s,speed_m_s,acceleration_m_s2,steady_N,added_mass_N,total_N\n";
    for (const auto& s : series)
      table << s.time << "," << s.speed << "," << s.acceleration << "," << s.steady << ","
            << s.added_mass << "," << s.total << "\n";
    if (!csv.empty()) core::write_file_atomically(csv, table.str());

    json j = {{"cam", c}, {"drag", drag_model}, {"tau", tau}, {"gamma", program.acceleration}, {"lag_time_s", lag_time},
              {"paper_estimator_fraction", fraction},
              {"F_Si", f_si}, {"F_Sf", f_sf}, {"F_AM", f_am}, {"C_AM_rho_V_Gamma", mass * program.acceleration},
              {"F_Si_over_scale", f_si / theory::hydrostatic_force_scale(layer.layer)},
              {"F_Sf_over_scale", f_sf / theory::hydrostatic_force_scale(layer.layer)},
              {"froude_initial", theory::froude_number(program.initial_speed, layer.layer)},
              {"froude_final", theory::froude_number(program.final_speed, layer.layer)}};
    if (as_json) {
      json rows = json::array();
      for (const auto& s : series)
        rows.push_back({{"t", s.time}, {"U", s.speed}, {"dUdt", s.acceleration}, {"F_S", s.steady},
                        {"F_AM", s.added_mass}, {"F", s.total}});
      j["samples"] = rows;
      out << j.dump(2) << "\n";
      return 0;
    }
    out << "tau = " << number(tau) << " s, C_AM = " << number(c) << ", drag law " << drag_model << "\n"
        << "F_Si = " << number(f_si) << " N, F_Sf = " << number(f_sf) << " N ("
        << number(f_sf / f_si) << " F_Si)\n"
        << "F_AM = <F>_tau - (F_Si + F_Sf)/2 = " << number(f_am) << " N (C_AM rho V Gamma = "
        << number(mass * program.acceleration) << " N)\n";
    if (csv.empty()) out << table.str();
    else out << "samples written to " << csv << "\n";
    return 0;
  }

  // The motion of a scene or a table.
  model::MotionSpec motion_of_file() const {
    if (std::filesystem::path(program_file).extension() == ".csv") {
      const model::MotionTable rows = model::read_motion_table_file(program_file);
      model::Scene scene;
      scene.motion.program = model::Program::table;
      scene.motion.table_time = rows.time;
      scene.motion.table_speed = rows.speed;
      scene.validate();  // the rows' checks, named
      return scene.motion;
    }
    return model::read_scene(program_file).motion;
  }

  // The times the response is integrated over, from the program's start (the response has
  // a past) to the window's end: the window's samples, the program's breaks (so that a
  // piecewise-linear U is exact), a sine every 1/64 of its period, and a step's jump as two
  // samples at its time (U_i, then U_f). `shown` marks the window's rows.
  struct Grid {
    std::vector<double> t, u;
    std::vector<bool> shown;
  };
  Grid program_grid(const model::MotionSpec& m, double begin, double end) const {
    std::vector<std::pair<double, bool>> times;
    for (int i = 0; i < samples; ++i) times.emplace_back(begin + (end - begin) * i / (samples - 1), true);
    for (const double b : model::program_breaks(m))
      if (b < end) times.emplace_back(b, b >= begin);
    if (m.program == model::Program::sine)
      for (double t = m.sine_start; t < end; t += 1.0 / (64.0 * m.frequency)) times.emplace_back(t, false);
    times.emplace_back(std::min(0.0, begin), begin <= 0.0);
    std::sort(times.begin(), times.end());
    Grid g;
    for (const auto& [t, shown] : times) {
      g.t.push_back(t);
      g.u.push_back(model::program_speed(m, t));
      g.shown.push_back(shown);
    }
    const model::SpeedJump jump = model::program_jump(m);
    if (jump.size != 0.0 && jump.time < end) {
      const auto at = std::lower_bound(g.t.begin(), g.t.end(), jump.time) - g.t.begin();
      g.t.insert(g.t.begin() + at, jump.time);
      g.u.insert(g.u.begin() + at, m.initial_speed);
      g.shown.insert(g.shown.begin() + at, false);
      for (auto k = static_cast<std::size_t>(at) + 1; k < g.t.size() && g.t[k] == jump.time; ++k) g.u[k] = m.final_speed;
    }
    return g;
  }

  // Any program: the response through theory's kernel over the grid, C_0 of it at once.
  int run_program(std::ostream& out) const {
    const model::MotionSpec m = motion_of_file();
    const auto model = theory::parse_drag_model(drag_model);
    const double c = cam.resolve(layer.layer);
    if (!(cam_instant >= 0.0 && cam_instant <= c)) throw core::InvalidParameter("cam-instant", "must lie in [0, C_AM]");
    const std::vector<double> breaks = model::program_breaks(m);
    const double last = breaks.empty() ? 0.0 : breaks.back();
    const double begin = begin_option->count() ? t_begin : 0.0;
    const double end = end_option->count() ? t_end : last + std::max(10.0 * lag_time, 0.2 * std::max(last, 1e-3));
    if (!(end > begin) || !std::isfinite(begin) || !std::isfinite(end)) throw core::InvalidParameter("t-end", "must be finite and after --t-begin");
    if (samples < 2) throw core::InvalidParameter("samples", "must be at least 2");
    const Grid grid = program_grid(m, begin, end);
    const std::vector<double>& t = grid.t;
    const std::vector<double>& u = grid.u;
    const double mass = layer.layer.density * theory::displaced_volume(layer.layer);
    // Without a lag the whole of C_AM follows dU/dt at once.
    const double instant = lag_time == 0.0 ? c : cam_instant;
    const auto lagged = theory::added_mass_response(t, u, mass, {c - instant, lag_time});
    std::ostringstream table;
    table << std::setprecision(17) << "# " << command_line() << "\n" << "time_s,speed_m_s,acceleration_m_s2,steady_N,added_mass_N,total_N\n";
    json rows = json::array();
    // Over the window: the lagged part by the trapezoid rule, the instant one exactly, C_0 rho V
    // times the window's change of U (a step's jump included).
    double impulse = instant * mass * (model::program_speed(m, end) - model::program_speed(m, begin));
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (i > 0 && t[i - 1] >= begin) impulse += 0.5 * (t[i] - t[i - 1]) * (lagged[i] + lagged[i - 1]);
      if (!grid.shown[i]) continue;
      const double a = model::program_acceleration(m, t[i]), steady = theory::steady_drag(u[i], layer.layer, model, drag.coefficients);
      const double added = lagged[i] + instant * mass * a;
      table << t[i] << "," << u[i] << "," << a << "," << steady << "," << added << "," << steady + added << "\n";
      rows.push_back({{"t", t[i]}, {"U", u[i]}, {"dUdt", a}, {"F_S", steady}, {"F_AM", added}, {"F", steady + added}});
    }
    if (!csv.empty()) core::write_file_atomically(csv, table.str());
    json j = {{"program", model::program_name(m.program)}, {"cam", c}, {"cam_instant", cam_instant}, {"lag_time_s", lag_time},
              {"drag", drag_model}, {"added_mass_impulse_N_s", impulse}, {"t_begin", begin}, {"t_end", end}};
    if (as_json) {
      j["samples"] = rows;
      out << j.dump(2) << "\n";
      return 0;
    }
    out << model::program_name(m.program) << " program from " << program_file << ", C_AM = " << number(c) << " (C_0 = " << number(cam_instant)
        << "), T = " << number(lag_time) << " s, drag law " << drag_model << "\n"
        << "added-mass impulse over [" << number(begin) << ", " << number(end) << "] s: " << number(impulse) << " N s\n";
    if (csv.empty()) out << table.str();
    else out << "samples written to " << csv << "\n";
    return 0;
  }
};

// ---- figures ---------------------------------------------------------------------------


// Fig. 4's theory: C_AM(d/D) from Eq. (1) with alpha = 1/4 + 2 d/D, and the sphere's.
struct CurveCommand {
  std::string out_dir = "figures";
  theory::SizeRatioLaw law;
  int points = 241;

  void add(CLI::App* theory_cmd, Dispatch& dispatch) {
    CLI::App* sub = theory_cmd->add_subcommand("curve", "the theory curve of Fig. 4: C_AM against d/D from Eq. (1), as CSV and picture");
    sub->add_option("--out", out_dir, "figures directory")->capture_default_str();
    sub->add_option("--points", points, "number of d/D values")->capture_default_str();
    sub->add_option("--alpha0", law.alpha0, "size-ratio law intercept")->capture_default_str();
    sub->add_option("--alpha1", law.alpha1, "size-ratio law slope")->capture_default_str();
    sub->callback([this, &dispatch] { dispatch.action = [this](std::ostream& out) { return run(out); }; });
  }

  int run(std::ostream& out) const {
    const compare::TheoryCurve c = compare::draw_theory_curve(out_dir, law, points, command_line());
    out << "wrote " << c.csv.string() << ", " << c.png.string() << ", " << c.svg.string() << "\n"
        << "C_AM at d/D -> 0: " << number(c.cam_at_small_ratio) << " (39/32 for the paper's law)"
        << "; minimum " << number(c.minimum_cam) << " at d/D = " << number(c.minimum_ratio) << "\n";
    return 0;
  }
};

struct ReportCommand {
  std::string out_dir = "figures";
  bool quick = false;

  void add(CLI::App* theory_cmd, Dispatch& dispatch) {
    CLI::App* sub = theory_cmd->add_subcommand("report", "error against run time of every quadrature method (a work-precision diagram)");
    sub->add_option("--out", out_dir, "figures directory")->capture_default_str();
    sub->add_flag("--quick", quick, "a coarse grid (every fourth decade of alpha, short timing)");
    sub->callback([this, &dispatch] { dispatch.action = [this](std::ostream& out) { return run(out); }; });
  }

  int run(std::ostream& out) const {
    const compare::WorkPrecisionReport r = compare::draw_work_precision(out_dir, quick, command_line());
    out << "wrote " << r.csv.string() << " (" << r.quadratures << " quadratures), " << r.summary_csv.string() << ", " << r.png.string()
        << ", " << r.svg.string() << "\n";
    if (r.silently_wrong_in_t.empty()) {
      out << "in t: no accepted result was beyond its tolerance\n";
    } else {
      out << "in t: accepted results beyond tolerance:\n";
      for (const auto& line : r.silently_wrong_in_t) out << "  " << line << "\n";
    }
    out << "in the raw radius: " << r.silently_wrong_raw << " accepted results beyond their tolerance (silently wrong)\n";
    return 0;
  }
};

}  // namespace

void add_theory_commands(CLI::App& app, Dispatch& dispatch) {
  CLI::App* theory_cmd = app.add_subcommand("theory", "C_AM in closed form and by quadrature, its inverse, drag laws and criteria");
  theory_cmd->require_subcommand(1);
  // The commands live as long as the program: their options are bound to their members.
  static CamCommand cam;
  static InvertCommand invert;
  static CriteriaCommand criteria;
  static ForceCommand force;
  static CurveCommand curve;
  static ReportCommand report;
  cam.add(theory_cmd, dispatch);
  invert.add(theory_cmd, dispatch);
  criteria.add(theory_cmd, dispatch);
  force.add(theory_cmd, dispatch);
  curve.add(theory_cmd, dispatch);
  report.add(theory_cmd, dispatch);
}

}  // namespace addedmass::app
