#include "addedmass/compare/analysis/kernel.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "addedmass/core/error.hpp"
#include "addedmass/model/program.hpp"
#include "addedmass/theory/response.hpp"

namespace addedmass::compare {
using core::InvalidParameter;

namespace {

// One run's part of the fit: its blocks over the ramp and the relaxation, as time spans
// with their acceleration, the force beyond the steady line, and the noise's covariance.
struct RunData {
  // Each block's samples are the forces at its steps' times t_n, which respond to the motion
  // through t_n (the engine's x^n is reached at t_n): the block's span is taken as
  // [t_first - dt/2, t_last + dt/2], and the ramp's dU/dt acts over [t_a, t_a + tau].
  std::vector<double> begin, length;  // [s]
  double ramp_begin = 0.0, ramp_end = 0.0, slope = 0.0, time_step = 0.0;
  Eigen::VectorXd excess;                           // -F_x - F_S(U) [N]
  Eigen::MatrixXd lower;      // Cholesky factor of the working noise model (AR(1)), which weighs the fit
  Eigen::MatrixXd empirical;  // the noise's covariance from the sample autocorrelation, for the errors
  double rho_v = 0.0;
  KernelRun summary;
};

// The blocks' noise: sigma^2 phi^|i - j|, the AR(1) process whose integrated autocorrelation
// time is the steady windows' (their mean), so that long means have the windows' variance
// (a truncated sample autocorrelation need not be positive definite; this is), plus the
// baseline's errors, common to every block through its weights.
Eigen::MatrixXd noise_covariance(const AddedMassMeasurement& a, const std::vector<double>& w) {
  const auto n = static_cast<Eigen::Index>(w.size());
  const double sd = 0.5 * (a.initial.force.standard_deviation + a.final_.force.standard_deviation);
  const double tau = std::max(0.5, 0.5 * (a.initial.force.tau_int + a.final_.force.tau_int));
  const double phi = (2.0 * tau - 1.0) / (2.0 * tau + 1.0);
  Eigen::MatrixXd c(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
      c(i, j) = sd * sd * std::pow(phi, static_cast<double>(std::abs(i - j))) +
                (1 - w[ui]) * (1 - w[uj]) * std::pow(a.initial.force.standard_error, 2) + w[ui] * w[uj] * std::pow(a.final_.force.standard_error, 2);
    }
  return c;
}

// The same noise with the steady windows' own autocorrelation rho(0..W) (their mean), for the
// parameters' errors: a sandwich needs no inverse, so a truncated sample autocorrelation
// serves as it is.
Eigen::MatrixXd empirical_covariance(const AddedMassMeasurement& a, const std::vector<double>& w) {
  const auto n = static_cast<Eigen::Index>(w.size());
  const double sd = 0.5 * (a.initial.force.standard_deviation + a.final_.force.standard_deviation);
  const auto& ri = a.initial.force.autocorrelation;
  const auto& rf = a.final_.force.autocorrelation;
  Eigen::MatrixXd c(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      const auto k = static_cast<std::size_t>(std::abs(i - j));
      const double rho = 0.5 * ((k < ri.size() ? ri[k] : 0.0) + (k < rf.size() ? rf[k] : 0.0));
      const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
      c(i, j) = sd * sd * rho + (1 - w[ui]) * (1 - w[uj]) * std::pow(a.initial.force.standard_error, 2) +
                w[ui] * w[uj] * std::pow(a.final_.force.standard_error, 2);
    }
  return c;
}

RunData prepare_run(const ForceRecord& r, const WindowOptions& o, SteadyLaw law) {
  const AddedMassMeasurement a = added_mass_force(r, o, law);
  const auto& m = r.scene.motion;
  const double dt = r.time_step;
  RunData d;
  d.rho_v = r.density_nominal * model::intruder_volume(r.scene);
  std::vector<double> excess, w;
  for (const auto& b : r.blocks) {
    const int phase = model::program_phase(m, b.time + 0.5 * dt);
    if (phase == 0) continue;
    if (b.time >= a.final_.window_begin) break;
    const double first = b.time - 0.5 * static_cast<double>(b.steps - 1) * dt;
    d.begin.push_back(first - 0.5 * dt);
    d.length.push_back(static_cast<double>(b.steps) * dt);
    w.push_back(phase == 2 ? 1.0 : std::clamp(final_weight(law, b.speed, m.initial_speed, m.final_speed), 0.0, 1.0));
    excess.push_back(-b.fx - ((1 - w.back()) * a.initial.force.mean + w.back() * a.final_.force.mean));
  }
  if (excess.size() < 4) throw InvalidParameter(r.directory.string(), "fewer than 4 blocks between the ramp's start and its F_Sf window");
  d.excess = Eigen::Map<const Eigen::VectorXd>(excess.data(), static_cast<Eigen::Index>(excess.size()));
  const Eigen::LLT<Eigen::MatrixXd> llt(noise_covariance(a, w));
  if (llt.info() != Eigen::Success) throw InvalidParameter(r.directory.string(), "the noise covariance of its blocks is not positive definite");
  d.lower = llt.matrixL();
  d.empirical = empirical_covariance(a, w);
  d.ramp_begin = m.ramp_start;
  d.ramp_end = m.ramp_start + a.ramp_duration;
  d.slope = m.ramp().slope();
  d.time_step = dt;
  d.summary.run = r.directory.string();
  d.summary.ramp_duration = a.ramp_duration;
  d.summary.rho_v_gamma = a.rho_v_gamma_nominal;
  d.summary.blocks = static_cast<long>(excess.size());
  d.summary.paper_cam = a.added_mass_force / a.rho_v_gamma_nominal;
  d.summary.paper_cam_error = a.added_mass_force_error / std::abs(a.rho_v_gamma_nominal);
  return d;
}

// The block means of the response to a unit C_AM under lag T: exact for the ramp's constant
// dU/dt (T dg/dt = rho V dU/dt - g, g = 0 before the ramp). `delay` moves the blocks' spans
// later: a force that responds to its own step's motion, one step sooner than the engine's.
Eigen::VectorXd unit_response(const RunData& d, double T, double delay) {
  Eigen::VectorXd g(static_cast<Eigen::Index>(d.begin.size()));
  double state = 0.0;
  for (std::size_t i = 0; i < d.begin.size(); ++i) {
    const double t0 = d.begin[i] + delay, t1 = t0 + d.length[i];
    // The block cut where dU/dt changes: constant on each piece.
    double cuts[4] = {t0, std::clamp(d.ramp_begin, t0, t1), std::clamp(d.ramp_end, t0, t1), t1};
    double integral = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double s = cuts[k + 1] - cuts[k];
      if (s <= 0.0) continue;
      const double mid = 0.5 * (cuts[k] + cuts[k + 1]);
      const double target = (mid > d.ramp_begin && mid < d.ramp_end) ? d.rho_v * d.slope : 0.0;
      if (T <= 0.0) {
        integral += target * s;
        state = target;
        continue;
      }
      const double decay = std::exp(-s / T);
      integral += target * s + (state - target) * T * (1.0 - decay);
      state = target + (state - target) * decay;
    }
    g(static_cast<Eigen::Index>(i)) = integral / d.length[i];
  }
  return g;
}

// Whitened, every run stacked: y~ = L^-1 excess, g~ = L^-1 g(T).
struct Whitened {
  Eigen::VectorXd y, g;
};
Whitened whiten(const std::vector<RunData>& runs, double T, double delay_steps) {
  Eigen::Index n = 0;
  for (const auto& d : runs) n += d.excess.size();
  Whitened out{Eigen::VectorXd(n), Eigen::VectorXd(n)};
  Eigen::Index at = 0;
  for (const auto& d : runs) {
    const auto k = d.excess.size();
    const auto L = d.lower.triangularView<Eigen::Lower>();
    out.y.segment(at, k) = L.solve(d.excess);
    out.g.segment(at, k) = L.solve(unit_response(d, T, delay_steps * d.time_step));
    at += k;
  }
  return out;
}

// chi^2 at T with C_AM at its best for that T.
double profile_chi2(const std::vector<RunData>& runs, double T, double delay_steps, double* cam = nullptr) {
  const Whitened w = whiten(runs, T, delay_steps);
  const double gg = w.g.squaredNorm(), c = gg > 0.0 ? w.g.dot(w.y) / gg : 0.0;
  if (cam) *cam = c;
  return (w.y - c * w.g).squaredNorm();
}

// T minimising the profile chi^2: 0 (the instantaneous response), or a grid over log T from
// 0.1 us to 100 ms refined by golden sections.
double best_lag(const std::vector<RunData>& runs, double delay_steps) {
  const double lo = std::log(1e-7), hi = std::log(1e-1);
  const int grid = 91;
  double best = lo, best_chi2 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < grid; ++i) {
    const double x = lo + (hi - lo) * i / (grid - 1), c2 = profile_chi2(runs, std::exp(x), delay_steps);
    if (c2 < best_chi2) best_chi2 = c2, best = x;
  }
  const double step = (hi - lo) / (grid - 1), ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = best - step, b = best + step;
  for (int i = 0; i < 60; ++i) {
    const double x1 = b - ratio * (b - a), x2 = a + ratio * (b - a);
    if (profile_chi2(runs, std::exp(x1), delay_steps) < profile_chi2(runs, std::exp(x2), delay_steps)) b = x2;
    else a = x1;
  }
  const double T = std::exp(0.5 * (a + b));
  return profile_chi2(runs, 0.0, delay_steps) < profile_chi2(runs, T, delay_steps) ? 0.0 : T;
}

}  // namespace

KernelFit fit_response_kernel(std::span<const ForceRecord> records, const WindowOptions& o, SteadyLaw law) {
  if (records.empty()) throw InvalidParameter("runs", "at least one ramp run is needed");
  std::vector<RunData> runs;
  for (const auto& r : records) runs.push_back(prepare_run(r, o, law));
  KernelFit f;
  f.lag_time = best_lag(runs, 0.0);
  f.chi2 = profile_chi2(runs, f.lag_time, 0.0, &f.cam);
  long n = 0;
  for (const auto& d : runs) n += static_cast<long>(d.excess.size());
  f.dof = n - 2;
  // Gauss-Newton covariance in the whitened space: the columns d/dC and d/dT of the model.
  const double h = f.lag_time > 0.0 ? 1e-4 * f.lag_time : 1e-9;
  const Whitened w0 = whiten(runs, f.lag_time, 0.0), wp = whiten(runs, f.lag_time + h, 0.0),
                 wm = whiten(runs, std::max(0.0, f.lag_time - h), 0.0);
  Eigen::MatrixXd J(w0.g.size(), 2);
  J.col(0) = w0.g;
  J.col(1) = f.cam * (wp.g - wm.g) / (f.lag_time + h - std::max(0.0, f.lag_time - h));
  // The sandwich: the fit weighs by the working model, its noise is the empirical one,
  // (J'J)^-1 J' L^-1 S L^-T J (J'J)^-1 run by run (J whitened by L already).
  const Eigen::Matrix2d bread = (J.transpose() * J).inverse();
  Eigen::Matrix2d meat = Eigen::Matrix2d::Zero();
  Eigen::Index at = 0;
  for (const auto& d : runs) {
    const auto k = d.excess.size();
    const auto L = d.lower.triangularView<Eigen::Lower>();
    const Eigen::MatrixXd half = L.solve(d.empirical);                       // L^-1 S
    const Eigen::MatrixXd whitened = L.solve(half.transpose()).transpose();  // L^-1 S L^-T
    const Eigen::MatrixXd Jr = J.middleRows(at, k);
    meat += Jr.transpose() * whitened * Jr;
    at += k;
  }
  Eigen::Matrix2d cov = bread * meat * bread;
  if (f.dof > 0) cov *= std::max(1.0, f.chi2 / static_cast<double>(f.dof));
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) f.covariance[i][j] = cov(i, j);
  // Where within its step a force responds is a convention of a step's length: the same fit
  // with the force responding to its own step's motion (one step sooner) gives the
  // systematic error of that choice, added to both.
  double cam_shifted = 0.0;
  const double lag_shifted = best_lag(runs, 1.0);
  profile_chi2(runs, lag_shifted, 1.0, &cam_shifted);
  f.cam_systematic = std::abs(cam_shifted - f.cam);
  f.lag_time_systematic = std::abs(lag_shifted - f.lag_time);
  f.cam_error = std::hypot(std::sqrt(cov(0, 0)), f.cam_systematic);
  f.lag_time_error = std::hypot(std::sqrt(cov(1, 1)), f.lag_time_systematic);
  for (auto& d : runs) {
    d.summary.paper_cam_predicted = f.cam * theory::ramp_estimator_fraction(d.summary.ramp_duration, f.lag_time);
    f.runs.push_back(d.summary);
  }
  return f;
}

nlohmann::json to_json(const KernelFit& f) {
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& r : f.runs)
    runs.push_back({{"run", r.run}, {"ramp_duration_s", r.ramp_duration}, {"rho_v_gamma_N", r.rho_v_gamma}, {"blocks", r.blocks},
                    {"cam_paper", r.paper_cam}, {"cam_paper_error", r.paper_cam_error}, {"cam_paper_predicted", r.paper_cam_predicted}});
  return {{"kernel", "exponential"},
          {"cam", f.cam},
          {"cam_error", f.cam_error},
          {"lag_time_s", f.lag_time},
          {"lag_time_error_s", f.lag_time_error},
          {"cam_step_convention_error", f.cam_systematic},
          {"lag_time_step_convention_error_s", f.lag_time_systematic},
          {"covariance", {{f.covariance[0][0], f.covariance[0][1]}, {f.covariance[1][0], f.covariance[1][1]}}},
          {"covariance_order", {"cam", "lag_time_s"}},
          {"chi2", f.chi2},
          {"dof", f.dof},
          {"chi2_per_dof", f.dof > 0 ? f.chi2 / static_cast<double>(f.dof) : 0.0},
          {"runs", runs}};
}

}  // namespace addedmass::compare
