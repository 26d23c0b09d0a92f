#include "addedmass/compare/analysis/kernel.hpp"

#include <Eigen/Dense>
#include <boost/math/distributions/chi_squared.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>

#include "addedmass/core/error.hpp"
#include "addedmass/model/program.hpp"
#include "addedmass/theory/response.hpp"

namespace addedmass::compare {
using core::InvalidParameter;

double KernelParameters::paper_estimator(double tau) const {
  return cam_instant + cam_lagged * theory::ramp_estimator_fraction(tau, lag_time);
}
double KernelParameters::in_phase(double omega) const {
  const double wt = omega * lag_time;
  return cam_instant + cam_lagged / (1.0 + wt * wt);
}
double KernelParameters::quadrature(double omega) const {
  const double wt = omega * lag_time;
  return cam_lagged * wt / (1.0 + wt * wt);
}

namespace {

// One run's blocks over its change of speed and the relaxation, as time spans, with the force
// beyond the steady line and the noise's covariance.
struct RunData {
  // Each block's samples are the forces at its steps' times t_n, which respond to the motion
  // through t_n (the engine's x^n is reached at t_n): the block's span is taken as
  // [t_first - dt/2, t_last + dt/2].
  std::vector<double> begin, length;  // [s]
  model::MotionSpec motion;
  double time_step = 0.0;
  Eigen::VectorXd excess;     // -F_x - F_S(U) [N]
  Eigen::MatrixXd lower;      // Cholesky factor of the working noise model (AR(1)), which weighs the fit
  Eigen::MatrixXd empirical;  // the noise's covariance from the sample autocorrelation, for the errors
  double rho_v = 0.0;
  std::vector<double> drag;  // -F_x of each block [N]
  KernelRun summary;
};

// The blocks' noise from a steady window's spread and correlation: sigma^2 phi^|i - j|, the
// AR(1) process whose integrated autocorrelation time is the window's, so that long means have
// the window's variance (a truncated sample autocorrelation need not be positive definite;
// this is), or with the window's own autocorrelation rho(0..W) for the errors (a sandwich
// needs no inverse). `baseline(i, j)` adds the steady forces' errors common to the blocks.
template <class Baseline>
Eigen::MatrixXd block_noise(double sd, double tau_int, const std::vector<double>* rho, std::size_t n, const Baseline& baseline) {
  const double phi = (2.0 * std::max(0.5, tau_int) - 1.0) / (2.0 * std::max(0.5, tau_int) + 1.0);
  const auto size = static_cast<Eigen::Index>(n);
  Eigen::MatrixXd c(size, size);
  for (Eigen::Index i = 0; i < size; ++i)
    for (Eigen::Index j = 0; j < size; ++j) {
      const auto k = static_cast<std::size_t>(std::abs(i - j));
      const double r = rho ? (k < rho->size() ? (*rho)[k] : 0.0) : std::pow(phi, static_cast<double>(k));
      c(i, j) = sd * sd * r + baseline(static_cast<std::size_t>(i), static_cast<std::size_t>(j));
    }
  return c;
}

// The noise of a run with two steady windows: their mean spread, correlation time and
// autocorrelation, and F_Si's and F_Sf's errors through each block's weight w of F_Sf.
void two_window_noise(RunData& d, const SteadyForce& initial, const SteadyForce& final_, const std::vector<double>& w, const std::string& name) {
  const MeanEstimate &a = initial.force, &b = final_.force;
  const double sd = 0.5 * (a.standard_deviation + b.standard_deviation), tau = 0.5 * (a.tau_int + b.tau_int);
  std::vector<double> rho(std::max(a.autocorrelation.size(), b.autocorrelation.size()), 0.0);
  for (std::size_t k = 0; k < rho.size(); ++k)
    rho[k] = 0.5 * ((k < a.autocorrelation.size() ? a.autocorrelation[k] : 0.0) + (k < b.autocorrelation.size() ? b.autocorrelation[k] : 0.0));
  const auto baseline = [&](std::size_t i, std::size_t j) {
    return (1 - w[i]) * (1 - w[j]) * a.standard_error * a.standard_error + w[i] * w[j] * b.standard_error * b.standard_error;
  };
  const Eigen::LLT<Eigen::MatrixXd> llt(block_noise(sd, tau, nullptr, w.size(), baseline));
  if (llt.info() != Eigen::Success) throw InvalidParameter(name, "the noise covariance of its blocks is not positive definite");
  d.lower = llt.matrixL();
  d.empirical = block_noise(sd, tau, &rho, w.size(), baseline);
}

// The block at hand's span into d.
void add_span(RunData& d, const model::ForceBlock& b) {
  const double dt = d.time_step, first = b.time - 0.5 * static_cast<double>(b.steps - 1) * dt;
  d.begin.push_back(first - 0.5 * dt);
  d.length.push_back(static_cast<double>(b.steps) * dt);
}

// A ramp or a step between two steady windows: the blocks from the change to the F_Sf
// window, F_S(U) through F_Si and F_Sf by the law.
RunData prepare_run(const ForceRecord& r, const WindowOptions& o, SteadyLaw law) {
  const auto& m = r.scene.motion;
  if (m.program != model::Program::ramp && m.program != model::Program::step && m.program != model::Program::table)
    throw InvalidParameter(r.directory.string(), "is not a ramp, step or table run: the kernel is fitted to changes between two steady speeds");
  const double ui = model::steady_start(m).speed, uf = model::final_speed(m);
  const SteadyForce initial = phase_steady_force(r, 0, o), final_ = phase_steady_force(r, 2, o);
  RunData d;
  d.motion = m;
  d.time_step = r.time_step;
  d.rho_v = r.density_nominal * model::intruder_volume(r.scene);
  std::vector<double> excess, w;
  for (const auto& b : r.blocks) {
    const int phase = model::program_phase(m, b.time + 0.5 * r.time_step);
    if (phase == 0) continue;
    if (b.time >= final_.window_begin) break;
    add_span(d, b);
    d.drag.push_back(-b.fx);
    w.push_back(phase == 2 ? 1.0 : std::clamp(final_weight(law, b.speed, ui, uf), 0.0, 1.0));
    excess.push_back(-b.fx - ((1 - w.back()) * initial.force.mean + w.back() * final_.force.mean));
  }
  if (excess.size() < 4) throw InvalidParameter(r.directory.string(), "fewer than 4 blocks between the change of speed and its F_Sf window");
  d.excess = Eigen::Map<const Eigen::VectorXd>(excess.data(), static_cast<Eigen::Index>(excess.size()));
  two_window_noise(d, initial, final_, w, r.directory.string());
  d.summary.run = r.directory.string();
  d.summary.blocks = static_cast<long>(excess.size());
  if (m.program == model::Program::ramp) {
    const AddedMassMeasurement a = added_mass_force(r, o, law);
    d.summary.ramp_duration = a.ramp_duration;
    d.summary.rho_v_gamma = a.rho_v_gamma_nominal;
    d.summary.paper_cam = a.added_mass_force / a.rho_v_gamma_nominal;
    d.summary.paper_cam_error = a.added_mass_force_error / std::abs(a.rho_v_gamma_nominal);
  }
  return d;
}

// The response g to a unit kernel weight, advanced block by block: T dg/dt = rho V dU/dt - g
// (g = 0 before the change), exact where dU/dt is constant (ramps, steps; a step's jump
// dU adds rho V dU / T at once), and over pieces of a time step where it varies (the sine),
// its rate taken at each piece's middle. T = 0 is the instantaneous response rho V dU/dt
// (a jump: rho V dU in the block that holds it).
class ResponseClock {
 public:
  ResponseClock(const RunData& d, double T, double start)
      : d_(d), T_(T), now_(start), breaks_(model::program_breaks(d.motion)), jump_(model::program_jump(d.motion)),
        piece_(model::program_rate_varies(d.motion) ? d.time_step : std::numeric_limits<double>::infinity()) {}
  // The integral of g from now to t (t >= now); the clock is then at t.
  double advance(double t) {
    double integral = 0.0;
    while (now_ < t) {
      double next = t;
      for (const double b : breaks_)
        if (b > now_ && b < next) next = b;
      if (jump_.size != 0.0 && jump_.time > now_ && jump_.time < next) next = jump_.time;
      next = std::min(next, now_ + piece_);
      if (!jumped_ && jump_.size != 0.0 && jump_.time <= now_) {
        jumped_ = true;
        if (T_ > 0.0) state_ += d_.rho_v * jump_.size / T_;
        else integral += d_.rho_v * jump_.size;
      }
      const double s = next - now_, target = d_.rho_v * model::program_acceleration(d_.motion, 0.5 * (now_ + next));
      if (T_ <= 0.0) {
        integral += target * s;
      } else {
        const double decay = std::exp(-s / T_);
        integral += target * s + (state_ - target) * T_ * (1.0 - decay);
        state_ = target + (state_ - target) * decay;
      }
      now_ = next;
    }
    return integral;
  }

 private:
  const RunData& d_;
  double T_, now_, state_ = 0.0;
  std::vector<double> breaks_;
  model::SpeedJump jump_;
  double piece_;
  bool jumped_ = false;
};

// The block means of the response to a unit weight under lag T (0: instantaneous). `delay`
// moves the blocks' spans later: a force that responds to its own step's motion, one step
// sooner than the engine's.
Eigen::VectorXd unit_response(const RunData& d, double T, double delay) {
  Eigen::VectorXd g(static_cast<Eigen::Index>(d.begin.size()));
  const std::vector<double> breaks = model::program_breaks(d.motion);
  const double start = std::min(d.begin.front() + delay, breaks.empty() ? d.begin.front() + delay : breaks.front());
  ResponseClock clock(d, T, start);
  for (std::size_t i = 0; i < d.begin.size(); ++i) {
    clock.advance(d.begin[i] + delay);
    g(static_cast<Eigen::Index>(i)) = clock.advance(d.begin[i] + delay + d.length[i]) / d.length[i];
  }
  return g;
}

// The model's columns for every run stacked, unwhitened: the instantaneous response (two-part
// shape only) and the lagged one.
Eigen::MatrixXd design(const std::vector<RunData>& runs, KernelShape shape, double T, double delay_steps) {
  Eigen::Index n = 0;
  for (const auto& d : runs) n += d.excess.size();
  const bool two = shape == KernelShape::instant_and_exponential;
  Eigen::MatrixXd G(n, two ? 2 : 1);
  Eigen::Index at = 0;
  for (const auto& d : runs) {
    const auto k = d.excess.size();
    const double delay = delay_steps * d.time_step;
    if (two) G.block(at, 0, k, 1) = unit_response(d, 0.0, delay);
    G.block(at, two ? 1 : 0, k, 1) = unit_response(d, T, delay);
    at += k;
  }
  return G;
}

// L^-1 of a stacked matrix, run by run.
Eigen::MatrixXd whiten(const std::vector<RunData>& runs, const Eigen::MatrixXd& m) {
  Eigen::MatrixXd out(m.rows(), m.cols());
  Eigen::Index at = 0;
  for (const auto& d : runs) {
    const auto k = d.excess.size();
    out.middleRows(at, k) = d.lower.triangularView<Eigen::Lower>().solve(m.middleRows(at, k));
    at += k;
  }
  return out;
}

Eigen::VectorXd stacked_excess(const std::vector<RunData>& runs) {
  Eigen::Index n = 0;
  for (const auto& d : runs) n += d.excess.size();
  Eigen::VectorXd y(n);
  Eigen::Index at = 0;
  for (const auto& d : runs) y.segment(at, d.excess.size()) = d.excess, at += d.excess.size();
  return y;
}

// chi^2 at T with the weights at their best for that T.
double profile_chi2(const std::vector<RunData>& runs, const Eigen::VectorXd& y, KernelShape shape, double T, double delay_steps,
                    Eigen::VectorXd* weights = nullptr) {
  const Eigen::MatrixXd G = whiten(runs, design(runs, shape, T, delay_steps));
  const Eigen::VectorXd c = G.colPivHouseholderQr().solve(y);
  if (weights) *weights = c;
  return (y - G * c).squaredNorm();
}

// The minimum of f on [a, b] by golden sections, `iterations` of them: the bracket's middle.
template <class F>
double golden_minimum(const F& f, double a, double b, int iterations) {
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int i = 0; i < iterations; ++i) {
    const double x1 = b - ratio * (b - a), x2 = a + ratio * (b - a);
    if (f(x1) < f(x2)) b = x2;
    else a = x1;
  }
  return 0.5 * (a + b);
}

// T minimising the profile chi^2: a grid over log T from 0.1 us to 100 ms refined by golden
// sections, or for the exponential 0 (the instantaneous response) where that fits better.
double best_lag(const std::vector<RunData>& runs, const Eigen::VectorXd& y, KernelShape shape, double delay_steps) {
  const double lo = std::log(1e-7), hi = std::log(1e-1);
  const int grid = 91;
  const auto chi2 = [&](double x) { return profile_chi2(runs, y, shape, std::exp(x), delay_steps); };
  double best = lo, best_chi2 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < grid; ++i) {
    const double x = lo + (hi - lo) * i / (grid - 1), c2 = chi2(x);
    if (c2 < best_chi2) best_chi2 = c2, best = x;
  }
  const double step = (hi - lo) / (grid - 1);
  const double T = std::exp(golden_minimum(chi2, best - step, best + step, 60));
  if (shape == KernelShape::instant_and_exponential) return T;
  return profile_chi2(runs, y, shape, 0.0, delay_steps) < profile_chi2(runs, y, shape, T, delay_steps) ? 0.0 : T;
}

// The Jacobian of the whitened model in (weights..., T) at the fit.
Eigen::MatrixXd jacobian(const std::vector<RunData>& runs, KernelShape shape, const Eigen::VectorXd& c, double T) {
  const double h = T > 0.0 ? 1e-4 * T : 1e-9, below = std::max(0.0, T - h);
  const Eigen::MatrixXd G = whiten(runs, design(runs, shape, T, 0.0));
  const Eigen::MatrixXd Gp = whiten(runs, design(runs, shape, T + h, 0.0)), Gm = whiten(runs, design(runs, shape, below, 0.0));
  Eigen::MatrixXd J(G.rows(), G.cols() + 1);
  J.leftCols(G.cols()) = G;
  J.col(G.cols()) = (Gp - Gm).rightCols(1) * c(c.size() - 1) / (T + h - below);
  return J;
}

// The sandwich: the fit weighs by the working model, its noise is the empirical one,
// (J'J)^-1 J' L^-1 S L^-T J (J'J)^-1 run by run (J whitened by L already).
Eigen::MatrixXd sandwich(const std::vector<RunData>& runs, const Eigen::MatrixXd& J) {
  const Eigen::MatrixXd bread = (J.transpose() * J).inverse();
  Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(J.cols(), J.cols());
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
  return bread * meat * bread;
}

KernelParameters fit_shape(const std::vector<RunData>& runs, KernelShape shape) {
  const Eigen::VectorXd y = whiten(runs, stacked_excess(runs));
  KernelParameters p;
  p.shape = shape;
  Eigen::VectorXd c;
  p.lag_time = best_lag(runs, y, shape, 0.0);
  p.chi2 = profile_chi2(runs, y, shape, p.lag_time, 0.0, &c);
  const auto params = c.size() + 1;
  p.dof = static_cast<long>(y.size() - params);
  Eigen::MatrixXd cov = sandwich(runs, jacobian(runs, shape, c, p.lag_time));
  if (p.dof > 0) cov *= std::max(1.0, p.chi2 / static_cast<double>(p.dof));
  p.covariance.assign(cov.data(), cov.data() + cov.size());  // symmetric: row- and column-major alike
  // Where within its step a force responds is a convention of a step's length: the same fit
  // with the force responding to its own step's motion (one step sooner) gives the
  // systematic error of that choice, added to both.
  Eigen::VectorXd shifted;
  const double lag_shifted = best_lag(runs, y, shape, 1.0);
  profile_chi2(runs, y, shape, lag_shifted, 1.0, &shifted);
  p.cam = c.sum();
  p.cam_systematic = std::abs(shifted.sum() - p.cam);
  p.lag_time_systematic = std::abs(lag_shifted - p.lag_time);
  const Eigen::Index t = params - 1;
  const double cam_variance = cov.topLeftCorner(t, t).sum();
  p.cam_error = std::hypot(std::sqrt(cam_variance), p.cam_systematic);
  p.lag_time_error = std::hypot(std::sqrt(cov(t, t)), p.lag_time_systematic);
  p.cam_lagged = c(t - 1);
  p.cam_lagged_error = std::hypot(std::sqrt(cov(t - 1, t - 1)), shifted(t - 1) - c(t - 1));
  if (shape == KernelShape::instant_and_exponential) {
    p.cam_instant = c(0);
    p.cam_instant_error = std::hypot(std::sqrt(cov(0, 0)), shifted(0) - c(0));
  }
  return p;
}

}  // namespace

KernelFit fit_response_kernel(std::span<const ForceRecord> records, const WindowOptions& o, SteadyLaw law) {
  if (records.empty()) throw InvalidParameter("runs", "at least one ramp run is needed");
  std::vector<RunData> runs;
  std::vector<double> slopes;
  for (const auto& r : records) {
    runs.push_back(prepare_run(r, o, law));
    const auto& m = r.scene.motion;
    slopes.push_back((phase_steady_force(r, 2, o).force.mean - phase_steady_force(r, 0, o).force.mean) /
                     (model::final_speed(m) - model::steady_start(m).speed));
  }
  KernelFit f;
  f.exponential = fit_shape(runs, KernelShape::exponential);
  f.two_part = fit_shape(runs, KernelShape::instant_and_exponential);
  const double n = static_cast<double>(slopes.size());
  double sum = 0.0, sum2 = 0.0;
  for (const double s : slopes) sum += s, sum2 += s * s;
  f.steady_slope = sum / n;
  f.steady_slope_error = n > 1 ? std::sqrt(std::max(0.0, (sum2 - n * f.steady_slope * f.steady_slope) / (n - 1)) / n) : 0.0;
  for (auto& d : runs) {
    if (d.summary.ramp_duration > 0.0) {
      d.summary.paper_cam_predicted = f.exponential.paper_estimator(d.summary.ramp_duration);
      d.summary.paper_cam_predicted_two_part = f.two_part.paper_estimator(d.summary.ramp_duration);
    }
    f.runs.push_back(d.summary);
  }
  return f;
}

double TwoTimeKernel::paper_estimator(double tau) const {
  return cam_fast * theory::ramp_estimator_fraction(tau, lag_fast) + cam_slow * theory::ramp_estimator_fraction(tau, lag_slow);
}

bool TwoTimeKernel::resolved() const {
  const auto beyond = [](double v, double e) { return std::abs(v) > 2.0 * e; };
  return beyond(cam_fast, cam_fast_error) && beyond(cam_slow, cam_slow_error) && beyond(lag_fast, lag_fast_error) &&
         beyond(lag_slow, lag_slow_error);
}

namespace {

// The whitened unit response of every run stacked, at lag T (`delay_steps` as in design).
Eigen::VectorXd whitened_response(const std::vector<RunData>& runs, double T, double delay_steps = 0.0) {
  return whiten(runs, design(runs, KernelShape::exponential, T, delay_steps)).col(0);
}

// chi^2 of the two weights at their best for the two responses given, and the weights.
double two_time_chi2(const Eigen::VectorXd& y, const Eigen::VectorXd& g1, const Eigen::VectorXd& g2, Eigen::Vector2d* weights = nullptr) {
  Eigen::MatrixXd G(y.size(), 2);
  G.col(0) = g1;
  G.col(1) = g2;
  const Eigen::Vector2d c = G.colPivHouseholderQr().solve(y);
  if (weights) *weights = c;
  return (y - G * c).squaredNorm();
}

// (log T_1, log T_2) minimising the profile chi^2: every pair of a grid over 1 us to 100 ms
// (ten a decade, their responses computed once), refined by golden sections on each lag in
// turn about the best pair.
std::pair<double, double> best_lags(const std::vector<RunData>& runs, const Eigen::VectorXd& y, double delay_steps) {
  const double lo = std::log(1e-6), hi = std::log(1e-1);
  const int grid = 51;
  const double step = (hi - lo) / (grid - 1);
  std::vector<Eigen::VectorXd> g;
  for (int i = 0; i < grid; ++i) g.push_back(whitened_response(runs, std::exp(lo + step * i), delay_steps));
  double best = std::numeric_limits<double>::infinity(), x1 = lo, x2 = hi;
  for (int i = 0; i < grid; ++i)
    for (int j = i + 1; j < grid; ++j)
      if (const double c2 = two_time_chi2(y, g[i], g[j]); c2 < best) best = c2, x1 = lo + step * i, x2 = lo + step * j;
  const auto refine = [&](double& x, double other, bool first) {
    const Eigen::VectorXd fixed = whitened_response(runs, std::exp(other), delay_steps);
    const auto chi2 = [&](double v) {
      const Eigen::VectorXd moving = whitened_response(runs, std::exp(v), delay_steps);
      return first ? two_time_chi2(y, moving, fixed) : two_time_chi2(y, fixed, moving);
    };
    x = golden_minimum(chi2, x - step, x + step, 30);
  };
  for (int pass = 0; pass < 3; ++pass) {
    refine(x1, x2, true);
    refine(x2, x1, false);
  }
  return x1 <= x2 ? std::pair{x1, x2} : std::pair{x2, x1};
}

// The likelihood ratio of a nested fit with `added` parameters fewer: the chi^2 drop in units
// of the larger fit's chi^2 per degree of freedom (where above 1), and its p-value.
std::pair<double, double> nested_test(double chi2_small, double chi2_large, long dof_large, int added) {
  const double scale = dof_large > 0 ? std::max(1.0, chi2_large / static_cast<double>(dof_large)) : 1.0;
  const double drop = std::max(0.0, chi2_small - chi2_large) / scale;
  return {drop, boost::math::cdf(boost::math::complement(boost::math::chi_squared(added), drop))};
}

}  // namespace

TwoTimeKernel fit_two_time_kernel(std::span<const ForceRecord> records, const KernelFit& one_time, const WindowOptions& o, SteadyLaw law) {
  if (records.empty()) throw InvalidParameter("runs", "at least one ramp run is needed");
  std::vector<RunData> runs;
  for (const auto& r : records) runs.push_back(prepare_run(r, o, law));
  const Eigen::VectorXd y = whiten(runs, stacked_excess(runs));
  const auto [x1, x2] = best_lags(runs, y, 0.0);
  TwoTimeKernel k;
  k.lag_fast = std::exp(x1);
  k.lag_slow = std::exp(x2);
  const Eigen::VectorXd g1 = whitened_response(runs, k.lag_fast), g2 = whitened_response(runs, k.lag_slow);
  Eigen::Vector2d c;
  k.chi2 = two_time_chi2(y, g1, g2, &c);
  k.dof = static_cast<long>(y.size()) - 4;
  // The Jacobian in (C_1, C_2, T_1, T_2), and the sandwich as for the one-time shapes.
  Eigen::MatrixXd J(y.size(), 4);
  J.col(0) = g1;
  J.col(1) = g2;
  for (int i = 0; i < 2; ++i) {
    const double T = i == 0 ? k.lag_fast : k.lag_slow, h = 1e-4 * T;
    J.col(2 + i) = (whitened_response(runs, T + h) - whitened_response(runs, T - h)) * c(i) / (2.0 * h);
  }
  Eigen::MatrixXd cov = sandwich(runs, J);
  if (k.dof > 0) cov *= std::max(1.0, k.chi2 / static_cast<double>(k.dof));
  k.covariance.assign(cov.data(), cov.data() + cov.size());
  k.cam_fast = c(0);
  k.cam_slow = c(1);
  k.cam = c.sum();
  // The step convention's share, as for the one-time shapes: the fit again with the force
  // responding one step sooner.
  const auto [s1, s2] = best_lags(runs, y, 1.0);
  Eigen::Vector2d cs;
  two_time_chi2(y, whitened_response(runs, std::exp(s1), 1.0), whitened_response(runs, std::exp(s2), 1.0), &cs);
  k.cam_fast_error = std::hypot(std::sqrt(cov(0, 0)), cs(0) - c(0));
  k.cam_slow_error = std::hypot(std::sqrt(cov(1, 1)), cs(1) - c(1));
  k.cam_error = std::hypot(std::sqrt(cov.topLeftCorner(2, 2).sum()), cs.sum() - c.sum());
  k.lag_fast_error = std::hypot(std::sqrt(cov(2, 2)), std::exp(s1) - k.lag_fast);
  k.lag_slow_error = std::hypot(std::sqrt(cov(3, 3)), std::exp(s2) - k.lag_slow);
  std::tie(k.chi2_drop_exponential, k.p_exponential) = nested_test(one_time.exponential.chi2, k.chi2, k.dof, 2);
  std::tie(k.chi2_drop_two_part, k.p_two_part) = nested_test(one_time.two_part.chi2, k.chi2, k.dof, 1);
  for (const auto& d : runs) k.paper_cam_predicted.push_back(d.summary.ramp_duration > 0.0 ? k.paper_estimator(d.summary.ramp_duration) : 0.0);
  return k;
}

nlohmann::json to_json(const TwoTimeKernel& k) {
  nlohmann::json cov = nlohmann::json::array();
  for (std::size_t i = 0; i < 4; ++i) cov.push_back(std::vector<double>(k.covariance.begin() + static_cast<long>(4 * i), k.covariance.begin() + static_cast<long>(4 * i + 4)));
  return {{"kernel", "two exponentials"},
          {"cam", k.cam},
          {"cam_error", k.cam_error},
          {"cam_fast", k.cam_fast},
          {"cam_fast_error", k.cam_fast_error},
          {"lag_time_fast_s", k.lag_fast},
          {"lag_time_fast_error_s", k.lag_fast_error},
          {"cam_slow", k.cam_slow},
          {"cam_slow_error", k.cam_slow_error},
          {"lag_time_slow_s", k.lag_slow},
          {"lag_time_slow_error_s", k.lag_slow_error},
          {"covariance", cov},
          {"covariance_order", {"cam_fast", "cam_slow", "lag_time_fast_s", "lag_time_slow_s"}},
          {"chi2", k.chi2},
          {"dof", k.dof},
          {"chi2_per_dof", k.dof > 0 ? k.chi2 / static_cast<double>(k.dof) : 0.0},
          {"chi2_drop_from_exponential", k.chi2_drop_exponential},
          {"p_exponential", k.p_exponential},
          {"chi2_drop_from_two_part", k.chi2_drop_two_part},
          {"p_two_part", k.p_two_part},
          {"cam_paper_predicted", k.paper_cam_predicted},
          {"resolved", k.resolved()}};
}

namespace {

// A shape's predicted block means for a run, and their derivatives in the shape's parameters
// (weights..., T) as columns, unwhitened.
struct Prediction {
  Eigen::VectorXd mean;
  Eigen::MatrixXd gradient;
};
Prediction predict(const RunData& d, const KernelParameters& p, double delay_steps = 0.0) {
  const std::vector<RunData> one{d};
  Eigen::VectorXd c(p.shape == KernelShape::instant_and_exponential ? 2 : 1);
  if (c.size() == 2) c << p.cam_instant, p.cam_lagged;
  else c << p.cam;
  const double T = p.lag_time, h = T > 0.0 ? 1e-4 * T : 1e-9, below = std::max(0.0, T - h);
  const Eigen::MatrixXd G = design(one, p.shape, T, delay_steps);
  Prediction out{G * c, Eigen::MatrixXd(G.rows(), c.size() + 1)};
  out.gradient.leftCols(c.size()) = G;
  out.gradient.col(c.size()) = (design(one, p.shape, T + h, delay_steps) - design(one, p.shape, below, delay_steps)) * c / (T + h - below);
  return out;
}

Eigen::MatrixXd covariance_of(const KernelParameters& p) {
  const auto k = static_cast<Eigen::Index>(std::lround(std::sqrt(static_cast<double>(p.covariance.size()))));
  return Eigen::Map<const Eigen::MatrixXd>(p.covariance.data(), k, k);
}

void record_block(KernelCheck& c, const RunData& d, Eigen::Index i) {
  const auto k = static_cast<std::size_t>(i);
  c.time.push_back(d.begin[k] + 0.5 * d.length[k]);
  c.duration.push_back(d.length[k]);
  c.excess.push_back(d.excess(i));
  c.blocks_without_contact += d.drag[k] == 0.0;
  // The steady line is the measured force less the excess.
  const double steady = d.drag[k] - d.excess(i);
  c.least_predicted_force[0] = std::min(c.least_predicted_force[0], steady + c.predicted_exponential[k]);
  c.least_predicted_force[1] = std::min(c.least_predicted_force[1], steady + c.predicted_two_part[k]);
}

// A ramp's or a step's blocks against each shape: chi^2 and impulse.
void check_change(const KernelFit& fit, const RunData& d, KernelCheck& c) {
  const Eigen::VectorXd len = Eigen::Map<const Eigen::VectorXd>(d.length.data(), static_cast<Eigen::Index>(d.length.size()));
  c.impulse = len.dot(d.excess);
  c.impulse_error = std::sqrt(len.dot(d.empirical * len));
  c.dof = static_cast<long>(d.excess.size());
  const KernelParameters* shapes[2] = {&fit.exponential, &fit.two_part};
  for (int s = 0; s < 2; ++s) {
    const Prediction p = predict(d, *shapes[s]);
    c.chi2[s] = d.lower.triangularView<Eigen::Lower>().solve(d.excess - p.mean).squaredNorm();
    c.impulse_predicted[s] = len.dot(p.mean);
    const Eigen::VectorXd g = p.gradient.transpose() * len;
    // The step convention's share (the response one step sooner), as in the fit.
    const double shifted = len.dot(predict(d, *shapes[s], 1.0).mean);
    c.impulse_predicted_error[s] = std::hypot(std::sqrt(g.dot(covariance_of(*shapes[s]) * g)), shifted - c.impulse_predicted[s]);
    (s == 0 ? c.predicted_exponential : c.predicted_two_part).assign(p.mean.data(), p.mean.data() + p.mean.size());
  }
}

// A sine run: its blocks after the sine's start, F_S(U) from the steady start and the fit's
// slope, projected on a constant, a drift, and the sine's two phases (each block-averaged).
void check_sine(const KernelFit& fit, const ForceRecord& r, const WindowOptions& o, KernelCheck& c) {
  const auto& m = r.scene.motion;
  const SteadyForce start = phase_steady_force(r, 0, o);
  const double end_x = m.end * r.scene.container.length - o.end_margin * r.scene.intruder.diameter;
  RunData d;
  d.motion = m;
  d.time_step = r.time_step;
  d.rho_v = r.density_nominal * model::intruder_volume(r.scene);
  std::vector<double> excess;
  for (const auto& b : r.blocks) {
    if (model::program_phase(m, b.time + 0.5 * r.time_step) == 0 || b.x > end_x) continue;
    add_span(d, b);
    d.drag.push_back(-b.fx);
    excess.push_back(-b.fx - start.force.mean - fit.steady_slope * (b.speed - m.speed));
  }
  if (excess.size() < 8) throw InvalidParameter(r.directory.string(), "fewer than 8 blocks of its sine before the far wall");
  const auto n = static_cast<Eigen::Index>(excess.size());
  d.excess = Eigen::Map<const Eigen::VectorXd>(excess.data(), n);
  const auto none = [](std::size_t, std::size_t) { return 0.0; };
  const MeanEstimate& f = start.force;
  d.lower = Eigen::LLT<Eigen::MatrixXd>(block_noise(f.standard_deviation, f.tau_int, nullptr, excess.size(), none)).matrixL();
  d.empirical = block_noise(f.standard_deviation, f.tau_int, &f.autocorrelation, excess.size(), none);
  c.omega = 2.0 * std::numbers::pi * m.frequency;
  Eigen::MatrixXd X(n, 4);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double a = c.omega * (d.begin[i] - m.sine_start), b = a + c.omega * d.length[i];
    const double mid = d.begin[i] + 0.5 * d.length[i] - m.sine_start;
    X.row(i) << 1.0, mid, (std::sin(b) - std::sin(a)) / (b - a), (std::cos(a) - std::cos(b)) / (b - a);
  }
  // Generalised least squares under the working noise, its covariance a sandwich with the
  // sample autocorrelation.
  const auto L = d.lower.triangularView<Eigen::Lower>();
  const Eigen::MatrixXd Xw = L.solve(X);
  const Eigen::MatrixXd bread = (Xw.transpose() * Xw).inverse();
  const Eigen::MatrixXd projector = bread * Xw.transpose() * L.solve(Eigen::MatrixXd::Identity(n, n));
  const Eigen::MatrixXd cov = projector * d.empirical * projector.transpose();
  const double scale = d.rho_v * m.amplitude * c.omega;
  const Eigen::VectorXd beta = projector * d.excess;
  c.in_phase = beta(2) / scale;
  c.quadrature = beta(3) / scale;
  c.in_phase_error = std::sqrt(cov(2, 2)) / scale;
  // The steady slope's error enters as A sin: the quadrature's own column.
  c.quadrature_error = std::hypot(std::sqrt(cov(3, 3)) / scale, fit.steady_slope_error * m.amplitude / scale);
  const KernelParameters* shapes[2] = {&fit.exponential, &fit.two_part};
  c.dof = static_cast<long>(n);
  for (int s = 0; s < 2; ++s) {
    const Prediction p = predict(d, *shapes[s]);
    const Eigen::VectorXd predicted = projector * p.mean;
    c.in_phase_predicted[s] = predicted(2) / scale;
    c.quadrature_predicted[s] = predicted(3) / scale;
    const Eigen::MatrixXd g = projector.middleRows(2, 2) * p.gradient / scale;  // 2 x parameters
    const Eigen::MatrixXd pc = g * covariance_of(*shapes[s]) * g.transpose();
    // The step convention's share (the response one step sooner), as in the fit: a shift of
    // omega dt in phase.
    const Eigen::VectorXd shifted = projector * predict(d, *shapes[s], 1.0).mean / scale;
    c.in_phase_predicted_error[s] = std::hypot(std::sqrt(pc(0, 0)), shifted(2) - c.in_phase_predicted[s]);
    c.quadrature_predicted_error[s] = std::hypot(std::sqrt(pc(1, 1)), shifted(3) - c.quadrature_predicted[s]);
    // The blocks against the prediction with the baseline's constant and drift fitted.
    const Eigen::VectorXd rest = d.excess - p.mean, rw = L.solve(rest);
    const Eigen::MatrixXd Xb = Xw.leftCols(2);
    c.chi2[s] = (rw - Xb * (Xb.transpose() * Xb).ldlt().solve(Xb.transpose() * rw)).squaredNorm();
    (s == 0 ? c.predicted_exponential : c.predicted_two_part).assign(p.mean.data(), p.mean.data() + p.mean.size());
  }
  c.blocks = static_cast<long>(n);
  for (Eigen::Index i = 0; i < n; ++i) record_block(c, d, i);
}

}  // namespace

KernelCheck check_kernel(const KernelFit& fit, const ForceRecord& r, const WindowOptions& o, SteadyLaw law) {
  const auto& m = r.scene.motion;
  KernelCheck c;
  c.least_predicted_force[0] = c.least_predicted_force[1] = std::numeric_limits<double>::infinity();
  c.run = r.directory.string();
  c.program = model::program_name(m.program);
  if (m.program == model::Program::sine) {
    check_sine(fit, r, o, c);
    return c;
  }
  const RunData d = prepare_run(r, o, law);
  check_change(fit, d, c);
  c.blocks = static_cast<long>(d.begin.size());
  for (Eigen::Index i = 0; i < d.excess.size(); ++i) record_block(c, d, i);
  return c;
}

namespace {
nlohmann::json parameters_json(const KernelParameters& p) {
  const bool two = p.shape == KernelShape::instant_and_exponential;
  nlohmann::json j = {{"kernel", two ? "instant+exponential" : "exponential"},
                      {"cam", p.cam},
                      {"cam_error", p.cam_error},
                      {"lag_time_s", p.lag_time},
                      {"lag_time_error_s", p.lag_time_error},
                      {"cam_step_convention_error", p.cam_systematic},
                      {"lag_time_step_convention_error_s", p.lag_time_systematic}};
  if (two) {
    j["cam_instant"] = p.cam_instant;
    j["cam_instant_error"] = p.cam_instant_error;
    j["cam_lagged"] = p.cam_lagged;
    j["cam_lagged_error"] = p.cam_lagged_error;
  }
  const auto k = static_cast<std::size_t>(two ? 3 : 2);
  nlohmann::json cov = nlohmann::json::array();
  for (std::size_t i = 0; i < k; ++i) cov.push_back(std::vector<double>(p.covariance.begin() + static_cast<long>(i * k), p.covariance.begin() + static_cast<long>((i + 1) * k)));
  j["covariance"] = cov;
  j["covariance_order"] = two ? nlohmann::json{"cam_instant", "cam_lagged", "lag_time_s"} : nlohmann::json{"cam", "lag_time_s"};
  j["chi2"] = p.chi2;
  j["dof"] = p.dof;
  j["chi2_per_dof"] = p.dof > 0 ? p.chi2 / static_cast<double>(p.dof) : 0.0;
  return j;
}
}  // namespace

nlohmann::json to_json(const KernelFit& f) {
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& r : f.runs)
    runs.push_back({{"run", r.run},
                    {"ramp_duration_s", r.ramp_duration},
                    {"rho_v_gamma_N", r.rho_v_gamma},
                    {"blocks", r.blocks},
                    {"cam_paper", r.paper_cam},
                    {"cam_paper_error", r.paper_cam_error},
                    {"cam_paper_predicted", r.paper_cam_predicted},
                    {"cam_paper_predicted_two_part", r.paper_cam_predicted_two_part}});
  nlohmann::json j = parameters_json(f.exponential);
  j["two_part"] = parameters_json(f.two_part);
  j["steady_slope_N_s_per_m"] = f.steady_slope;
  j["steady_slope_error_N_s_per_m"] = f.steady_slope_error;
  j["runs"] = runs;
  return j;
}

nlohmann::json to_json(const KernelCheck& c) {
  nlohmann::json j = {{"run", c.run}, {"program", c.program}, {"blocks", c.blocks}, {"dof", c.dof},
                      {"chi2_exponential", c.chi2[0]}, {"chi2_two_part", c.chi2[1]}};
  if (c.program == "sine") {
    j["omega_rad_s"] = c.omega;
    j["in_phase"] = c.in_phase;
    j["in_phase_error"] = c.in_phase_error;
    j["quadrature"] = c.quadrature;
    j["quadrature_error"] = c.quadrature_error;
    j["in_phase_predicted"] = {{"exponential", c.in_phase_predicted[0]}, {"two_part", c.in_phase_predicted[1]}};
    j["in_phase_predicted_error"] = {{"exponential", c.in_phase_predicted_error[0]}, {"two_part", c.in_phase_predicted_error[1]}};
    j["quadrature_predicted"] = {{"exponential", c.quadrature_predicted[0]}, {"two_part", c.quadrature_predicted[1]}};
    j["quadrature_predicted_error"] = {{"exponential", c.quadrature_predicted_error[0]}, {"two_part", c.quadrature_predicted_error[1]}};
  } else {
    j["impulse_N_s"] = c.impulse;
    j["impulse_error_N_s"] = c.impulse_error;
    j["impulse_predicted_N_s"] = {{"exponential", c.impulse_predicted[0]}, {"two_part", c.impulse_predicted[1]}};
    j["impulse_predicted_error_N_s"] = {{"exponential", c.impulse_predicted_error[0]}, {"two_part", c.impulse_predicted_error[1]}};
  }
  j["blocks_without_contact"] = c.blocks_without_contact;
  j["least_predicted_force_N"] = {{"exponential", c.least_predicted_force[0]}, {"two_part", c.least_predicted_force[1]}};
  j["blocks"] = {{"time_s", c.time},
                 {"duration_s", c.duration},
                 {"excess_N", c.excess},
                 {"predicted_exponential_N", c.predicted_exponential},
                 {"predicted_two_part_N", c.predicted_two_part}};
  return j;
}

nlohmann::json to_json(const KernelFit& fit, std::span<const KernelCheck> checks) {
  nlohmann::json j = to_json(fit);
  if (checks.empty()) return j;
  j["checks"] = nlohmann::json::array();
  for (const auto& c : checks) j["checks"].push_back(to_json(c));
  return j;
}

}  // namespace addedmass::compare
