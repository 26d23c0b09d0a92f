#include "addedmass/compare/analysis/estimators.hpp"
#include "addedmass/model/program.hpp"
#include "addedmass/model/summary.hpp"

#include <gsl/gsl_fit.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>

#include "addedmass/core/binary.hpp"
#include "addedmass/lammps/deck.hpp"
#include "addedmass/core/error.hpp"
#include "addedmass/core/format.hpp"

namespace addedmass::compare {
namespace fs = std::filesystem;
using core::InvalidParameter;

ForceRecord read_force_record(const fs::path& directory) {
  ForceRecord r;
  r.directory = directory;
  const fs::path summary_file = directory / "summary.json";
  if (!fs::exists(summary_file))
    throw InvalidParameter(summary_file.string(), "missing: the run in " + directory.string() + " has not finished");
  r.scene = model::read_scene(directory / "scene.toml");
  const model::RunSummary summary = model::read_summary(summary_file);
  summary.require_for_analysis(summary_file.string());
  // dem/'s record, or one written by the LAMMPS deck `dem export-lammps` made.
  static const model::RecordReader* const kReaders[] = {&model::dem_record_reader(), &lammps::record_reader()};
  model::EngineRecord engine_record = model::read_engine_record(directory, summary, kReaders);
  r.blocks = std::move(engine_record.blocks);
  const std::string record_file = engine_record.file.string();
  r.density_nominal = *summary.density_nominal;
  if (engine_record.bed) {
    r.density_measured = engine_record.bed->density_measured;
    r.depth = engine_record.bed->intruder_depth;
    r.height = engine_record.bed->intruder_y0;
  } else {
    r.density_measured = *summary.density_measured;
    r.depth = *summary.intruder_depth;
    // Only the field analysis needs the height: a record without it is still a record.
    if (summary.intruder_y0) r.height = *summary.intruder_y0;
  }
  r.time_step = *summary.time_step;
  r.wall_seconds = *summary.wall_seconds;
  r.grains = *summary.grains;
  r.steps = summary.steps.value_or(0);
  r.steps_computed = summary.steps_computed.value_or(r.steps);
  if (!(r.density_nominal > 0 && r.density_measured > 0 && r.depth > 0 && r.height >= 0 && r.time_step > 0))
    throw InvalidParameter(summary_file.string(), "densities, depth and time step must be positive");
  if (r.blocks.empty()) throw InvalidParameter(record_file, "holds no force blocks");
  for (std::size_t i = 0; i < r.blocks.size(); ++i) {
    const auto& b = r.blocks[i];
    if (!(std::isfinite(b.time) && std::isfinite(b.x) && std::isfinite(b.speed) && std::isfinite(b.fx) && b.steps > 0) ||
        (i > 0 && !(b.time > r.blocks[i - 1].time)))
      throw InvalidParameter(record_file, "block " + std::to_string(i) + " is malformed or out of order");
  }
  return r;
}

double final_weight(SteadyLaw law, double u, double ui, double uf) {
  if (law == SteadyLaw::linear) return (u - ui) / (uf - ui);
  return (u * u - ui * ui) / (uf * uf - ui * ui);
}

namespace {

double force_scale(const ForceRecord& r, double density) { return model::force_scale(r.scene, density, r.depth); }

// The drag samples of one phase's steady window, and the window's bounds.
struct Window {
  std::vector<double> drag;
  double begin = 0.0, end = 0.0, speed = 0.0;
};

Window steady_window(const ForceRecord& r, int phase, const WindowOptions& o, const char* what) {
  const double D = r.scene.intruder.diameter;
  const double end_x = r.scene.motion.end * r.scene.container.length - o.end_margin * D;
  const double dt = r.time_step;
  double phase_x0 = 0.0, first_x = 0.0;
  bool seen = false;
  // On one clock (WindowOptions::relaxation_time), after a change of speed only.
  const bool timed = phase == 2 && o.relaxation_time > 0.0;
  const double change_end = timed ? model::change_end_time(r.scene.motion) : 0.0;
  // Enough blocks for the noise model's autocorrelation as well as the mean: a baseline of
  // a few diameters is a few blocks at small D, and an error bar from them weighs its run
  // by chance.
  constexpr std::size_t kLeastBaselineBlocks = 64;
  Window w;
  for (const auto& b : r.blocks) {
    if (model::program_phase(r.scene.motion, b.time + 0.5 * dt) != phase) continue;
    if (!seen) {
      phase_x0 = b.x;
      seen = true;
    }
    // Only whole blocks: the one cut short at a phase boundary or at the end is left out,
    // so that every sample averages the same number of steps.
    if (b.steps != r.scene.record.block_steps) continue;
    if (b.x > end_x) continue;
    if (timed) {
      // The block's first step after the relaxation.
      if (b.time - 0.5 * static_cast<double>(b.steps - 1) * dt < change_end + o.relaxation_time) continue;
      if (w.drag.empty()) first_x = b.x;
      if (o.baseline_length > 0.0 && w.drag.size() >= kLeastBaselineBlocks && b.x > first_x + o.baseline_length * D) continue;
    } else {
      if (b.x < phase_x0 + o.skip_start * D) continue;
      if (o.length > 0.0 && b.x > phase_x0 + (o.skip_start + o.length) * D) continue;
    }
    if (w.drag.empty()) w.begin = b.time;
    w.end = b.time;
    w.drag.push_back(-b.fx);
    w.speed = b.speed;
  }
  if (w.drag.size() < 8)
    throw InvalidParameter(r.directory.string(), std::string("the steady window ") + what + " holds " + std::to_string(w.drag.size()) +
                                                     " whole force blocks, fewer than 8: make the blocks shorter, the phase longer, "
                                                     "or the skipped transient (skip_start) shorter");
  return w;
}

SteadyForce steady_from(const ForceRecord& r, const Window& w) {
  SteadyForce s;
  s.force = estimate_mean(w.drag);
  s.stationarity = check_stationarity(w.drag);
  s.speed = w.speed;
  s.froude = w.speed / std::sqrt(r.scene.gravity * r.depth);
  s.window_begin = w.begin;
  s.window_end = w.end;
  s.force_scale_nominal = force_scale(r, r.density_nominal);
  s.force_scale_measured = force_scale(r, r.density_measured);
  return s;
}

// The noise of the mean of k consecutive blocks, from the steady windows' amplitude and
// autocorrelation (the ramp's own model): k -> standard error of that mean [N].
struct BlockNoise {
  double variance = 0.0;
  std::vector<double> autocorrelation;
  double of_mean(std::size_t k) const { return std::sqrt(window_mean_variance(variance, autocorrelation, std::max<std::size_t>(1, k))); }
};


ImpulseMeasurement impulse_of(const ForceRecord& r, const AddedMassMeasurement& a, const Window& final_window, SteadyLaw law,
                              const BlockNoise& noise, const WindowOptions& o) {
  const auto& m = r.scene.motion;
  const double dt = r.time_step, D = r.scene.intruder.diameter;
  const double ui = m.initial_speed, uf = m.final_speed;
  const double ramp_begin = m.ramp_start, ramp_end = m.ramp_start + a.ramp_duration;
  ImpulseMeasurement out;
  double integral = 0.0, weight_i = 0.0, weight_f = 0.0, length = 0.0;
  long blocks = 0;
  struct Tail {
    double x, time, excess, seconds;
  };
  std::vector<Tail> after;  // the window's blocks after the ramp, for the tail check
  for (const auto& b : r.blocks) {
    // b.time is a block's mean time; its steps span +-(steps - 1) dt / 2 about it.
    if (b.time < ramp_begin) continue;
    // The F_Sf window's first block ends the impulse's window.
    if (b.time >= final_window.begin) break;
    const double seconds = static_cast<double>(b.steps) * dt;
    const double w = model::program_phase(m, b.time + 0.5 * dt) == 2 ? 1.0 : final_weight(law, b.speed, ui, uf);
    const double steady = (1.0 - w) * a.initial.force.mean + w * a.final_.force.mean;
    integral += seconds * (-b.fx - steady);
    weight_i += seconds * (1.0 - w);
    weight_f += seconds * w;
    length += seconds;
    if (blocks++ == 0) out.window_begin = b.time - 0.5 * static_cast<double>(b.steps - 1) * dt;
    out.window_end = b.time + 0.5 * static_cast<double>(b.steps + 1) * dt;
    if (b.time > ramp_end) after.push_back({b.x, b.time, -b.fx - a.final_.force.mean, seconds});
  }
  out.relaxation = std::max(0.0, out.window_end - ramp_end);
  out.impulse = integral;
  out.sensitivity_initial = -weight_i;
  out.sensitivity_final = -weight_f;
  // J's noise: the window's length times the error of its mean force, and the steady
  // forces' errors through the law's weights.
  const double mean_error = noise.of_mean(static_cast<std::size_t>(blocks));
  out.impulse_error = std::sqrt(std::pow(length * mean_error, 2) + std::pow(weight_i * a.initial.force.standard_error, 2) +
                                std::pow(weight_f * a.final_.force.standard_error, 2));
  out.added_mass_force = out.impulse / a.ramp_duration;
  out.added_mass_force_error = out.impulse_error / a.ramp_duration;
  // The last quarter diameter of travel before the F_Sf window; on one clock, the last
  // fifth of the relaxation time.
  double sum = 0.0, seconds = 0.0;
  std::size_t tail_blocks = 0;
  if (!after.empty()) {
    const bool timed = o.relaxation_time > 0.0;
    const double from = timed ? after.back().time - 0.2 * o.relaxation_time : after.back().x - 0.25 * D;
    for (const Tail& t : after)
      if ((timed ? t.time : t.x) >= from) {
        sum += t.excess * t.seconds;
        seconds += t.seconds;
        ++tail_blocks;
      }
  }
  if (tail_blocks > 0) {
    out.tail_excess = sum / seconds;
    out.tail_excess_error = std::hypot(noise.of_mean(tail_blocks), a.final_.force.standard_error);
    out.relaxed = std::abs(out.tail_excess) <= 2.0 * out.tail_excess_error;
  }
  return out;
}

}  // namespace

SteadyForce steady_force(const ForceRecord& r, const WindowOptions& o) {
  if (r.scene.motion.program != model::Program::constant)
    throw InvalidParameter(r.directory.string(), "is a ramp run: its steady forces come with its F_AM (compare unsteady)");
  return steady_from(r, steady_window(r, 0, o, "of the run"));
}

SteadyForce phase_steady_force(const ForceRecord& r, int phase, const WindowOptions& o) {
  return steady_from(r, steady_window(r, phase, o, phase == 0 ? "of the steady start" : "after the change of speed"));
}

NoiseModelCheck check_noise_model(const ForceRecord& r, std::size_t k, const WindowOptions& o) {
  if (k < 1) throw InvalidParameter("window_blocks", "must be at least 1");
  if (r.scene.motion.program != model::Program::constant)
    throw InvalidParameter(r.directory.string(), "is a ramp run: the noise model is checked on a constant-speed run");
  const Window w = steady_window(r, 0, o, "of the run");
  const MeanEstimate all = estimate_mean(w.drag);
  NoiseModelCheck c;
  c.window_blocks = k;
  c.windows = w.drag.size() / k;
  if (c.windows < 8)
    throw InvalidParameter("window_blocks", "leaves " + std::to_string(c.windows) + " windows of " + std::to_string(k) + " blocks in the steady window of " +
                                                r.directory.string() + ", fewer than 8");
  c.predicted = std::sqrt(window_mean_variance(all.standard_deviation * all.standard_deviation, all.autocorrelation, k));
  std::vector<double> means;
  for (std::size_t m = 0; m < c.windows; ++m) {
    double sum = 0.0;
    for (std::size_t i = m * k; i < (m + 1) * k; ++i) sum += w.drag[i];
    means.push_back(sum / static_cast<double>(k));
  }
  double mean = 0.0, variance = 0.0;
  for (double x : means) mean += x / static_cast<double>(means.size());
  for (double x : means) variance += (x - mean) * (x - mean) / static_cast<double>(means.size() - 1);
  c.observed = std::sqrt(variance);
  c.ratio = c.observed / c.predicted;
  c.predicted_untruncated =
      std::sqrt(window_mean_variance(all.standard_deviation * all.standard_deviation, sample_autocorrelation(w.drag, k), k));
  c.ratio_untruncated = c.observed / c.predicted_untruncated;
  c.ratio_error = std::sqrt(1.0 / (2.0 * static_cast<double>(c.windows - 1)));
  return c;
}

double ramp_force_model(const AddedMassMeasurement& measured, const model::MotionSpec& motion, double rho_v, double cam, double t) {
  const theory::VelocityProgram program = motion.ramp();
  const double u = program.speed(t);
  const double w = final_weight(SteadyLaw::linear, u, program.initial_speed, program.final_speed);
  const double steady = (1.0 - w) * measured.initial.force.mean + w * measured.final_.force.mean;
  return steady + cam * rho_v * program.signed_acceleration(t);
}

AddedMassMeasurement added_mass_force(const ForceRecord& r, const WindowOptions& o, SteadyLaw law) {
  const auto& m = r.scene.motion;
  if (m.program != model::Program::ramp) throw InvalidParameter(r.directory.string(), "is not a ramp run (motion.program = \"ramp\")");
  AddedMassMeasurement a;
  a.acceleration = m.acceleration;
  a.ramp_duration = m.ramp_duration();
  const Window wi = steady_window(r, 0, o, "before the ramp");
  const Window wf = steady_window(r, 2, o, "after the ramp");
  a.initial = steady_from(r, wi);
  a.final_ = steady_from(r, wf);

  double sum = 0.0;
  long steps = 0;
  for (const auto& b : r.blocks)
    if (model::program_phase(m, b.time + 0.5 * r.time_step) == 1) {
      sum += -b.fx * static_cast<double>(b.steps);
      steps += b.steps;
    }
  if (steps == 0) throw InvalidParameter(r.directory.string(), "no step of the record lies on the ramp");
  a.ramp_steps = steps;
  a.ramp_mean = sum / static_cast<double>(steps);
  // The ramp is too short for its own error bar: its noise is the steady windows', at the
  // mean of their amplitudes, for a window of the ramp's length.
  const double sigma = 0.5 * (a.initial.force.standard_deviation + a.final_.force.standard_deviation);
  const auto& ri = a.initial.force.autocorrelation;
  const auto& rf = a.final_.force.autocorrelation;
  std::vector<double> rho(std::max(ri.size(), rf.size()), 0.0);
  for (std::size_t k = 0; k < rho.size(); ++k)
    rho[k] = 0.5 * ((k < ri.size() ? ri[k] : 0.0) + (k < rf.size() ? rf[k] : 0.0));
  const auto blocks = static_cast<std::size_t>(
      std::max(1L, std::lround(static_cast<double>(steps) / static_cast<double>(r.scene.record.block_steps))));
  const BlockNoise noise{sigma * sigma, rho};
  a.ramp_mean_error = noise.of_mean(blocks);
  a.added_mass_force = a.ramp_mean - 0.5 * (a.initial.force.mean + a.final_.force.mean);
  a.added_mass_force_error = std::sqrt(a.ramp_mean_error * a.ramp_mean_error +
                                       0.25 * (std::pow(a.initial.force.standard_error, 2) + std::pow(a.final_.force.standard_error, 2)));
  const double volume = model::intruder_volume(r.scene);
  // dU/dt with its sign: a decelerating ramp's F_AM is negative, and so is rho V dU/dt.
  a.rho_v_gamma_nominal = r.density_nominal * volume * m.ramp().slope();
  a.rho_v_gamma_measured = r.density_measured * volume * m.ramp().slope();
  a.impulse = impulse_of(r, a, wf, law, noise, o);
  return a;
}

namespace {
// From the error the bars give to the reported ones: the scale factor sqrt(chi^2/(n-1))
// applied up only, +-1.96 of the result, and the Student-t interval scaled both ways.
void scale_by_scatter(ProportionalFit& f, double chi2) {
  if (f.points > 1) {
    const double dof = static_cast<double>(f.points - 1);
    f.chi2_per_dof = chi2 / dof;
    f.half_width_95_student = student_t_quantile(0.975, dof) * f.standard_error * std::sqrt(f.chi2_per_dof);
    f.standard_error *= std::sqrt(std::max(1.0, f.chi2_per_dof));
  }
  f.half_width_95 = 1.959963984540054 * f.standard_error;
}
}  // namespace

ProportionalFit fit_through_origin(std::span<const double> x, std::span<const double> y, std::span<const double> e) {
  const std::size_t n = x.size();
  if (n == 0 || y.size() != n || e.size() != n) throw InvalidParameter("points", "a fit needs at least one point, with x, y and errors alike");
  std::vector<double> w(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) throw InvalidParameter("points", "point " + std::to_string(i) + " is not finite");
    core::require_positive_finite(e[i], "error");
    w[i] = 1.0 / (e[i] * e[i]);
  }
  ProportionalFit f;
  double cov = 0.0, chi2 = 0.0;
  gsl_fit_wmul(x.data(), 1, w.data(), 1, y.data(), 1, n, &f.slope, &cov, &chi2);
  f.points = n;
  f.standard_error = std::sqrt(cov);
  scale_by_scatter(f, chi2);
  return f;
}

ProportionalFit fit_through_origin_correlated(std::span<const double> x, std::span<const double> y, std::span<const double> covariance) {
  const std::size_t n = x.size();
  if (n == 0 || y.size() != n || covariance.size() != n * n)
    throw InvalidParameter("points", "a fit needs at least one point, with x, y and an n x n covariance");
  Eigen::Map<const Eigen::VectorXd> vx(x.data(), static_cast<Eigen::Index>(n)), vy(y.data(), static_cast<Eigen::Index>(n));
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> c(covariance.data(), static_cast<Eigen::Index>(n),
                                                                                                     static_cast<Eigen::Index>(n));
  if (!vx.allFinite() || !vy.allFinite() || !c.allFinite()) throw InvalidParameter("points", "a point or covariance is not finite");
  const Eigen::LLT<Eigen::MatrixXd> llt(c);
  if (llt.info() != Eigen::Success) throw InvalidParameter("covariance", "is not positive definite");
  const Eigen::VectorXd cx = llt.solve(vx.eval()), cy = llt.solve(vy.eval());
  const double information = vx.dot(cx);
  if (!(information > 0.0)) throw InvalidParameter("points", "every x is zero: no slope to fit");
  ProportionalFit f;
  f.points = n;
  f.slope = vx.dot(cy) / information;
  f.standard_error = std::sqrt(1.0 / information);
  const Eigen::VectorXd r = vy - f.slope * vx;
  scale_by_scatter(f, r.dot(llt.solve(r)));
  return f;
}

BedSpread bed_spread(std::span<const double> cam, std::span<const double> error) {
  if (cam.size() != error.size()) throw InvalidParameter("beds", "as many errors as values are needed");
  if (cam.size() < 2) throw InvalidParameter("beds", "a spread needs at least two beds");
  for (std::size_t i = 0; i < cam.size(); ++i) {
    if (!std::isfinite(cam[i])) throw InvalidParameter("cam", "a bed's C_AM is not finite");
    core::require_positive_finite(error[i], "cam_error");
  }
  const double n = static_cast<double>(cam.size());
  double mean = 0.0, noise = 0.0;
  for (std::size_t i = 0; i < cam.size(); ++i) {
    mean += cam[i] / n;
    noise += error[i] * error[i] / n;
  }
  double variance = 0.0;
  for (double c : cam) variance += (c - mean) * (c - mean) / (n - 1.0);
  BedSpread b;
  b.mean = mean;
  b.standard_error = std::sqrt(variance / n);
  b.between_beds = std::sqrt(std::max(0.0, variance - noise));
  b.beds = cam.size();
  return b;
}

AddedMassFit fit_added_mass(std::span<const AddedMassMeasurement> runs) {
  const std::size_t n = runs.size();
  std::vector<double> xn, xm, y, cov(n * n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& a = runs[k];
    xn.push_back(a.rho_v_gamma_nominal);
    xm.push_back(a.rho_v_gamma_measured);
    y.push_back(a.added_mass_force);
    core::require_positive_finite(a.added_mass_force_error, "added_mass_force_error");
    cov[k * n + k] = a.added_mass_force_error * a.added_mass_force_error;
    for (std::size_t l = 0; l < k; ++l) {
      const auto& b = runs[l];
      const bool shared_start = a.initial.force.mean == b.initial.force.mean && a.initial.force.standard_error == b.initial.force.standard_error &&
                                a.initial.window_begin == b.initial.window_begin && a.initial.window_end == b.initial.window_end;
      if (shared_start) cov[k * n + l] = cov[l * n + k] = 0.25 * a.initial.force.standard_error * a.initial.force.standard_error;
    }
  }
  // The impulse estimator's F_AM = J / tau: a run's J depends on F_Si through
  // dJ/dF_Si, so runs that share the F_Si window covary by the product of theirs.
  std::vector<double> yi, cov_i(n * n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& a = runs[k];
    yi.push_back(a.impulse.added_mass_force);
    core::require_positive_finite(a.impulse.added_mass_force_error, "impulse.added_mass_force_error");
    cov_i[k * n + k] = a.impulse.added_mass_force_error * a.impulse.added_mass_force_error;
    for (std::size_t l = 0; l < k; ++l) {
      if (cov[k * n + l] == 0.0) continue;  // not the same F_Si window
      const auto& b = runs[l];
      cov_i[k * n + l] = cov_i[l * n + k] = a.impulse.sensitivity_initial / a.ramp_duration * b.impulse.sensitivity_initial /
                                            b.ramp_duration * std::pow(a.initial.force.standard_error, 2);
    }
  }
  return {fit_through_origin_correlated(xn, y, cov), fit_through_origin_correlated(xm, y, cov),
          fit_through_origin_correlated(xn, yi, cov_i), fit_through_origin_correlated(xm, yi, cov_i)};
}

SteadyLaws fit_steady_laws(std::span<const DragPoint> points, const SteadyLawOptions& o) {
  for (const auto& p : points) {
    core::require_positive_finite(p.froude, "froude");
    core::require_positive_finite(p.error, "error");
    if (!std::isfinite(p.value)) throw InvalidParameter("value", "a drag point is not finite");
  }
  SteadyLaws s;
  // Plateau: the weighted mean.
  double sw = 0.0, swy = 0.0;
  for (const auto& p : points)
    if (p.froude <= o.quasistatic_max) {
      sw += 1.0 / (p.error * p.error);
      swy += p.value / (p.error * p.error);
      ++s.quasistatic_points;
    }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (s.quasistatic_points == 0 && o.require_all)
    throw InvalidParameter("points", "no point with Fr <= " + core::shortest(o.quasistatic_max) + " for C_Dqs");
  s.quasistatic = s.quasistatic_points ? swy / sw : nan;
  s.quasistatic_error = s.quasistatic_points ? 1.0 / std::sqrt(sw) : nan;
  // Inertial: value = (C_Di / 2) Fr^2.
  std::vector<double> x, y, e;
  for (const auto& p : points)
    if (p.froude >= o.inertial_min) {
      x.push_back(p.froude * p.froude / 2.0);
      y.push_back(p.value);
      e.push_back(p.error);
    }
  if (x.empty() && o.require_all) throw InvalidParameter("points", "no point with Fr >= " + core::shortest(o.inertial_min) + " for C_Di");
  if (x.empty()) {
    s.inertial = s.inertial_error = nan;
  } else {
    const ProportionalFit fi = fit_through_origin(x, y, e);
    s.inertial = fi.slope;
    s.inertial_error = fi.standard_error;
    s.inertial_points = fi.points;
  }
  // Linear near the crossover: weighted least squares in Eigen, scaled like the fit above.
  std::vector<const DragPoint*> lin;
  for (const auto& p : points)
    if (p.froude >= o.linear_min && p.froude <= o.linear_max) lin.push_back(&p);
  if (lin.size() < 2 && o.require_all) throw InvalidParameter("points", "fewer than two points on the linear range for the fit");
  if (lin.size() < 2) {
    s.slope = s.intercept = s.slope_error = s.intercept_error = nan;
    s.crossover = std::sqrt(2.0 * s.quasistatic / s.inertial);
    s.crossover_error = 0.5 * s.crossover * std::hypot(s.quasistatic_error / s.quasistatic, s.inertial_error / s.inertial);
    return s;
  }
  const auto n = static_cast<Eigen::Index>(lin.size());
  Eigen::MatrixXd a(n, 2);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double w = 1.0 / lin[i]->error;
    a(i, 0) = lin[i]->froude * w;
    a(i, 1) = w;
    b(i) = lin[i]->value * w;
  }
  const Eigen::Vector2d c = a.colPivHouseholderQr().solve(b);
  Eigen::Matrix2d cov = (a.transpose() * a).inverse();
  if (n > 2) cov *= std::max(1.0, (a * c - b).squaredNorm() / static_cast<double>(n - 2));
  s.slope = c(0);
  s.intercept = c(1);
  s.slope_error = std::sqrt(cov(0, 0));
  s.intercept_error = std::sqrt(cov(1, 1));
  s.linear_points = lin.size();
  s.crossover = std::sqrt(2.0 * s.quasistatic / s.inertial);
  // Fr_c^2 = 2 C_Dqs / C_Di: relative errors add in quadrature, halved by the root.
  s.crossover_error = 0.5 * s.crossover * std::hypot(s.quasistatic_error / s.quasistatic, s.inertial_error / s.inertial);
  return s;
}

}  // namespace addedmass::compare
