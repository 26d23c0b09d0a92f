#include "detail/size_point.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <boost/math/distributions/chi_squared.hpp>

#include "addedmass/compare/analysis/kernel.hpp"
#include "addedmass/model/summary.hpp"
#include "addedmass/theory/response.hpp"

namespace addedmass::compare::detail {
namespace fs = std::filesystem;

// A run's core time from its summary (model::core_seconds): what it integrated itself, and
// its shared prefix (at the run's own rate) once per point.
namespace {
void add_cost(SizePoint& point, const fs::path& run_directory) {
  const model::RunSummary summary = model::read_summary(run_directory / "summary.json");
  const double seconds = model::core_seconds(summary);
  point.cpu_seconds += seconds;
  const double steps = static_cast<double>(summary.steps.value_or(0));
  const double computed = static_cast<double>(summary.steps_computed.value_or(summary.steps.value_or(0)));
  const std::optional<std::string> prefix = summary.forked_from.value_or(std::nullopt);
  if (prefix && computed > 0 && point.prefixes.insert(*prefix).second)
    point.cpu_seconds += seconds * (steps - computed) / computed;
}

}  // namespace

void add_run(SizePoint& point, const ForceRecord& record, const AddedMassMeasurement& measurement) {
  point.beds[record.scene.bed.seed].push_back(measurement);
  point.all.push_back(measurement);
  point.records.push_back(record);
  add_cost(point, record.directory);
}

// (p from Boost.Math.)
nlohmann::json rise_test(const nlohmann::json& points, const std::string& key) {
  if (points.size() < 2) return nullptr;
  double sw = 0.0, swv = 0.0;
  for (const auto& p : points) {
    const double e = p[key + "_error"].get<double>();
    sw += 1.0 / (e * e);
    swv += p[key].get<double>() / (e * e);
  }
  const double flat = swv / sw;
  double chi2_eq1 = 0.0, chi2_flat = 0.0;
  for (const auto& p : points) {
    const double v = p[key].get<double>(), e = p[key + "_error"].get<double>();
    chi2_eq1 += std::pow((v - p["eq1"].get<double>()) / e, 2);
    chi2_flat += std::pow((v - flat) / e, 2);
  }
  const auto n = static_cast<double>(points.size());
  const auto sf = [](double chi2, double dof) { return boost::math::cdf(boost::math::complement(boost::math::chi_squared(dof), chi2)); };
  return {{"points", points.size()},     {"chi2_eq1", chi2_eq1},   {"dof_eq1", n},          {"p_eq1", sf(chi2_eq1, n)},
          {"flat_cam", flat},            {"flat_cam_error", std::sqrt(1.0 / sw)}, {"chi2_flat", chi2_flat}, {"dof_flat", n - 1.0},
          {"p_flat", sf(chi2_flat, n - 1.0)}};
}

nlohmann::json fit_json(const ProportionalFit& f) {
  return {{"cam", f.slope}, {"cam_error", f.standard_error}, {"half_width_95", f.half_width_95}, {"half_width_95_student", f.half_width_95_student}, {"chi2_per_dof", f.chi2_per_dof}, {"runs", f.points}};
}

namespace {

// A size's errors: where it has several beds, the spread between their fits (beyond what
// the fits' own errors explain, sigma_bed) joins each estimator's error in quadrature,
// divided by sqrt(beds): one bed is one realisation of the packing, and the pooled fit
// averages over the point's beds.
PointErrors point_errors(const SizePoint& point, const AddedMassFit& f) {
  PointErrors e;
  if (point.beds.size() >= 2) {
    std::vector<double> cam_paper, error_paper, cam_impulse, error_impulse;
    for (const auto& [seed, list] : point.beds) {
      const AddedMassFit bed = fit_added_mass(list);
      cam_paper.push_back(bed.nominal.slope);
      error_paper.push_back(bed.nominal.standard_error);
      cam_impulse.push_back(bed.impulse_nominal.slope);
      error_impulse.push_back(bed.impulse_nominal.standard_error);
    }
    e.between_paper = bed_spread(cam_paper, error_paper).between_beds;
    e.between_impulse = bed_spread(cam_impulse, error_impulse).between_beds;
  }
  const double beds = static_cast<double>(point.beds.size());
  e.impulse = std::hypot(f.impulse_nominal.standard_error, e.between_impulse / std::sqrt(beds));
  e.paper = std::hypot(f.nominal.standard_error, e.between_paper / std::sqrt(beds));
  return e;
}

// The impulse estimator on one clock: each ramp's window closes kImpulseLagTimes lag times
// after the ramp, T the kernel's, fitted again on windows of that length until it settles;
// F_Sf over the next kBaselineDiameters diameters (at least 64 blocks). The same rule at
// every size. kImpulseLagTimes is where the cumulative impulse has converged at every size
// (the `convergence` of each point: C_AM against the window's length in T).
constexpr double kImpulseLagTimes = 5.0, kBaselineDiameters = 3.0;
// Of a size's ramps: those whose impulse window ends relaxed, and those whose F_Si or F_Sf
// window drifts past the stationarity test (|z| > 2.576: flagged, still in the fits).
long runs_relaxed(const std::vector<AddedMassMeasurement>& list) {
  return std::count_if(list.begin(), list.end(), [](const AddedMassMeasurement& m) { return m.impulse.relaxed; });
}
long runs_not_stationary(const std::vector<AddedMassMeasurement>& list) {
  return std::count_if(list.begin(), list.end(), [](const AddedMassMeasurement& m) { return !m.initial.stationarity.stationary || !m.final_.stationarity.stationary; });
}
WindowOptions timed_windows(double relaxation_time) {
  WindowOptions o;
  o.relaxation_time = relaxation_time;
  o.baseline_length = kBaselineDiameters;
  return o;
}
// The point's ramps measured again on one clock, their impulse fit and its errors.
SizePoint remeasured(const SizePoint& point, const WindowOptions& o) {
  SizePoint again;
  for (const ForceRecord& r : point.records) {
    const AddedMassMeasurement a = added_mass_force(r, o);
    again.beds[r.scene.bed.seed].push_back(a);
    again.all.push_back(a);
  }
  return again;
}
TimedImpulse timed_impulse(const SizePoint& point) {
  TimedImpulse t;
  // The first guess from the windows by travel (WindowOptions' defaults).
  KernelFit kernel = fit_response_kernel(point.records);
  double lag_time = kernel.exponential.lag_time;
  for (int pass = 0; pass < 3; ++pass) {
    kernel = fit_response_kernel(point.records, timed_windows(kImpulseLagTimes * lag_time));
    const bool settled = std::abs(kernel.exponential.lag_time - lag_time) <= 0.1 * kernel.exponential.lag_time_error;
    lag_time = kernel.exponential.lag_time;
    if (settled) break;
  }
  t.lag_time = lag_time;
  t.lag_time_error = kernel.exponential.lag_time_error;
  t.relaxation_time = kImpulseLagTimes * lag_time;
  for (const double n : {1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0}) {
    const SizePoint again = remeasured(point, timed_windows(n * lag_time));
    const AddedMassFit f = fit_added_mass(again.all);
    const PointErrors e = point_errors(again, f);
    t.convergence.push_back({{"lag_times", n}, {"cam", f.impulse_nominal.slope}, {"cam_error", e.impulse}});
    if (n != kImpulseLagTimes) continue;
    t.cam = f.impulse_nominal.slope;
    t.cam_error = e.impulse;
    t.cam_fit_error = f.impulse_nominal.standard_error;
    t.between_beds = e.between_impulse;
    t.measured = again.all;
    t.fit = f;
    t.relaxed = runs_relaxed(again.all);
    t.not_stationary = runs_not_stationary(again.all);
  }
  return t;
}

// The paper's estimator on one clock: every size's ramps at Gamma = 500 m/s^2 (tau = 2 ms,
// which every size has), measured on the timed windows, and the same corrected for the
// size's lag time T: C_paper(tau) / (1 - (T / tau)(1 - exp(-tau / T))), T's error included.
constexpr double kCommonAcceleration = 500.0;
struct OneClock {
  double common_tau = 1.0 / kCommonAcceleration;
  double cam_paper = 0.0, cam_paper_error = 0.0, cam_corrected = 0.0, cam_corrected_error = 0.0;
  bool has_common = false;
};
OneClock one_clock(const TimedImpulse& timed) {
  OneClock o;
  std::vector<AddedMassMeasurement> common;
  for (const auto& a : timed.measured)
    if (std::abs(a.acceleration - kCommonAcceleration) < 1e-9 * kCommonAcceleration) common.push_back(a);
  if (common.empty()) return o;
  const AddedMassFit f = fit_added_mass(common);
  o.has_common = true;
  o.cam_paper = f.nominal.slope;
  o.cam_paper_error = f.nominal.standard_error;
  const double T = timed.lag_time;
  const auto fraction = [&](double lag) { return theory::ramp_estimator_fraction(o.common_tau, std::max(0.0, lag)); };
  const double h = std::max(1e-9, 1e-3 * T), share = fraction(T);
  const double slope = (fraction(T + h) - fraction(T - h)) / (2.0 * h);
  o.cam_corrected = o.cam_paper / share;
  o.cam_corrected_error = std::hypot(o.cam_paper_error / share, o.cam_corrected * slope / share * timed.lag_time_error);
  return o;
}

// One size's row of STEM.csv and its point: both estimators, the impulse's as the point
// (cam, cam_error: total errors), the paper's beside it; and each fit in full.
nlohmann::json size_point(double ratio, double theory_cam, const SizePoint& point, const AddedMassFit& f, const PointErrors& e,
                          const TimedImpulse& timed, std::ostream& cams) {
  // The precision target: a total error of at most max(0.05, 10% of C_AM).
  const auto target_of = [](double cam) { return std::max(0.05, 0.1 * std::abs(cam)); };
  const double target = target_of(timed.cam);
  const OneClock clock = one_clock(timed);
  const bool corrected_meets = clock.has_common && clock.cam_corrected_error <= target_of(clock.cam_corrected);
  const auto or_nan = [&](double v) { return clock.has_common ? v : std::numeric_limits<double>::quiet_NaN(); };
  cams << 1.0 / ratio << "," << f.nominal.slope << "," << f.nominal.standard_error << "," << f.nominal.half_width_95 << "," << f.measured.slope << ","
       << f.measured.standard_error << "," << f.nominal.points << "," << f.nominal.chi2_per_dof << "," << theory_cam << "," << timed.cam << ","
       << timed.cam_fit_error << "," << point.beds.size() << "," << e.paper << "," << timed.cam_error << "," << point.cpu_seconds << ","
       << (timed.cam_error <= target ? 1 : 0) << "," << timed.lag_time << "," << timed.lag_time_error << "," << or_nan(clock.cam_paper) << ","
       << or_nan(clock.cam_paper_error) << "," << or_nan(clock.cam_corrected) << "," << or_nan(clock.cam_corrected_error) << "," << (corrected_meets ? 1 : 0)
       << "," << timed.not_stationary << "," << timed.relaxation_time << "," << timed.relaxed << "," << f.impulse_nominal.slope << "," << e.impulse << ","
       << runs_not_stationary(point.all) << "," << kBaselineDiameters << "\n";
  const auto maybe = [&](double v) { return clock.has_common ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return nlohmann::json(
      {{"D_over_d", ratio},
       {"d_over_D", 1.0 / ratio},
       {"eq1", theory_cam},
       // The impulse estimator on one clock: the point.
       {"cam", timed.cam},
       {"cam_error", timed.cam_error},
       {"cam_fit_error", timed.cam_fit_error},
       {"cam_between_beds", timed.between_beds},
       {"lag_time_s", timed.lag_time},
       {"lag_time_error_s", timed.lag_time_error},
       {"relaxation_time_s", timed.relaxation_time},
       {"relaxation_lag_times", kImpulseLagTimes},
       {"baseline_diameters", kBaselineDiameters},
       {"impulse_convergence", timed.convergence},
       {"runs_relaxed", timed.relaxed},
       // Whose F_Si or F_Sf window drifts past the stationarity test (|z| > 2.576): flagged, still in the fits.
       {"runs_window_not_stationary", timed.not_stationary},
       {"precision_target", target},
       {"meets_precision_target", timed.cam_error <= target},
       {"impulse_nominal", fit_json(timed.fit.impulse_nominal)},
       {"impulse_measured", fit_json(timed.fit.impulse_measured)},
       // The paper's estimator at the common tau, and corrected for the lag.
       {"common_tau_s", clock.common_tau},
       {"cam_paper_common_tau", maybe(clock.cam_paper)},
       {"cam_paper_common_tau_error", maybe(clock.cam_paper_error)},
       {"cam_lag_corrected", maybe(clock.cam_corrected)},
       {"cam_lag_corrected_error", maybe(clock.cam_corrected_error)},
       {"lag_corrected_meets_precision_target", corrected_meets},
       // The two estimators on one clock against each other: within max(0.05, 10%) of the impulse's.
       {"lag_corrected_minus_impulse", maybe(clock.cam_corrected - timed.cam)},
       {"lag_corrected_agrees_with_impulse", clock.has_common && std::abs(clock.cam_corrected - timed.cam) <= target},
       // The paper's estimator over all the size's ramps, on the paper's windows (by travel).
       {"cam_paper_estimator", f.nominal.slope},
       {"cam_paper_estimator_error", e.paper},
       {"cam_paper_estimator_between_beds", e.between_paper},
       {"nominal", fit_json(f.nominal)},
       {"measured", fit_json(f.measured)},
       // The impulse estimator on the windows by travel (its window closing 1 D after the
       // ramp, F_Sf the mean of the rest of the run), as before the estimators shared a clock.
       {"cam_impulse_travel_window", f.impulse_nominal.slope},
       {"cam_impulse_travel_window_error", e.impulse},
       {"runs_relaxed_travel_window", runs_relaxed(point.all)},
       {"runs_window_not_stationary_travel_window", runs_not_stationary(point.all)},
       {"runs", point.all.size()},
       {"beds", point.beds.size()},
       {"cpu_seconds", point.cpu_seconds},
       {"cpu_seconds_note", "core-seconds the runs took to integrate what they record (a shared prefix counted once): their CPU time, or wall time x threads where a summary predates measuring it; beds not included"}});
}
}  // namespace

const char* const kSizePointColumns =
    "d_over_D,cam_nominal,cam_nominal_error,cam_nominal_half_width_95,cam_measured,cam_measured_error,runs,chi2_per_dof,eq1,cam_impulse,cam_impulse_error,"
    "beds,cam_nominal_total_error,cam_impulse_total_error,cpu_seconds,meets_precision_target,lag_time_s,lag_time_error_s,"
    "cam_paper_common_tau,cam_paper_common_tau_error,cam_lag_corrected,cam_lag_corrected_error,lag_corrected_meets_precision_target,"
    "runs_window_not_stationary,relaxation_time_s,runs_relaxed,cam_impulse_travel_window,cam_impulse_travel_window_total_error,"
    "runs_window_not_stationary_travel_window,baseline_diameters\n";

MeasuredSize measure_size(double ratio, double theory_cam, const SizePoint& point, std::ostream& rows) {
  MeasuredSize m;
  m.fit = fit_added_mass(point.all);
  m.errors = point_errors(point, m.fit);
  m.timed = timed_impulse(point);
  m.json = size_point(ratio, theory_cam, point, m.fit, m.errors, m.timed, rows);
  return m;
}

}  // namespace addedmass::compare::detail
