#pragma once
// The response kernel measured: the added-mass force as a response to dU/dt,
//
//   -F_x(block) = F_S(U) + rho V integral K(t - s) dU/ds ds + noise,
//
// fitted in two shapes: the exponential K(t) = (C_AM / T) exp(-t / T) (theory/response.hpp),
// and an instantaneous part plus a lagged one, K(t) = C_0 delta(t) + (C_1 / T) exp(-t / T)
// with C_AM = C_0 + C_1: the force that follows the acceleration within a block (the grains in
// contact with the intruder) beside the one that builds up over T (the bed around it).
//
// F_S(U) comes through each run's measured F_Si and F_Sf by the steady law, rho is the nominal
// density, and the fit spans each run's change of speed and its relaxation (from the start of
// the change to its F_Sf window). The noise is each run's own: the steady windows' block
// variance and autocorrelation, plus the errors of F_Si and F_Sf common to all of the run's
// blocks; the fit is generalised least squares (the weights C linear, T by a search on
// log T), its covariance a sandwich of the Jacobian with the sample autocorrelation, scaled
// up by chi^2 per degree of freedom where that exceeds 1.
//
// A fitted kernel then predicts the force of runs it never saw (check_kernel): a ramp's or a
// step's force and impulse block by block, and a sine's response in phase with dU/dt, which
// the lag lowers to C_0 + C_1 / (1 + (omega T)^2), and in quadrature, C_1 omega T / (1 + (omega T)^2).
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "addedmass/compare/analysis/estimators.hpp"

namespace addedmass::compare {

enum class KernelShape {
  exponential,              // C_AM, T
  instant_and_exponential,  // C_0, C_1, T
};

// One shape's fit. For the exponential, cam_instant is 0 and cam_lagged is cam.
struct KernelParameters {
  KernelShape shape = KernelShape::exponential;
  double cam = 0.0, cam_error = 0.0;                  // C_AM, the kernel's integral
  double cam_instant = 0.0, cam_instant_error = 0.0;  // C_0
  double cam_lagged = 0.0, cam_lagged_error = 0.0;    // C_1
  double lag_time = 0.0, lag_time_error = 0.0;        // T [s]
  // Of the errors, the part from where within a step the force responds (the fit again with
  // the response one step sooner): negligible where dt << T.
  double cam_systematic = 0.0, lag_time_systematic = 0.0;
  // Of (C_0, C_1, T) for the two-part shape, of (C_AM, T) for the exponential, from the
  // noise after the chi^2 scaling (row-major).
  std::vector<double> covariance;
  double chi2 = 0.0;
  long dof = 0;
  // The paper's estimator for a ramp of duration tau [s] that this kernel predicts.
  double paper_estimator(double tau) const;
  // The added-mass force's share in phase with dU/dt and in quadrature (lagging it) for a
  // sine of angular frequency omega [rad/s], as fractions of rho V A omega.
  double in_phase(double omega) const;
  double quadrature(double omega) const;
};

struct KernelRun {
  std::string run;
  double ramp_duration = 0.0;  // tau [s]
  double rho_v_gamma = 0.0;    // rho V dU/dt on the ramp, nominal rho [N]
  long blocks = 0;             // in the fit
  // The paper's estimator F_AM / (rho V Gamma), measured, and predicted by the fitted kernels.
  double paper_cam = 0.0, paper_cam_error = 0.0, paper_cam_predicted = 0.0, paper_cam_predicted_two_part = 0.0;
};

struct KernelFit {
  KernelParameters exponential, two_part;
  // dF_S/dU between the runs' U_i and U_f [N s / m], their mean, and its spread's standard
  // error: the steady law a prediction takes for a program with a single steady window.
  double steady_slope = 0.0, steady_slope_error = 0.0;
  std::vector<KernelRun> runs;
};

// Do the records ask for a second time? The kernel of two exponentials,
//   K(t) = (C_1 / T_1) exp(-t / T_1) + (C_2 / T_2) exp(-t / T_2),  T_1 < T_2,
// which holds both one-time shapes as limits (T_1 -> 0: the instant part plus a lagged one),
// fitted to the same runs, with the same noise and errors. The drop in chi^2 from each
// one-time shape, in units of the two-time fit's chi^2 per degree of freedom, is a
// likelihood ratio: chi^2 with as many degrees of freedom as the parameters added (two from
// the exponential, one from the two-part shape), its p-value from that.
struct TwoTimeKernel {
  double cam = 0.0, cam_error = 0.0;                                // C_1 + C_2
  double cam_fast = 0.0, cam_fast_error = 0.0, lag_fast = 0.0, lag_fast_error = 0.0;  // C_1, T_1 [s]
  double cam_slow = 0.0, cam_slow_error = 0.0, lag_slow = 0.0, lag_slow_error = 0.0;  // C_2, T_2 [s]
  std::vector<double> covariance;  // of (C_1, C_2, T_1, T_2)
  double chi2 = 0.0;
  long dof = 0;
  double chi2_drop_exponential = 0.0, p_exponential = 0.0, chi2_drop_two_part = 0.0, p_two_part = 0.0;
  std::vector<double> paper_cam_predicted;  // for each of the fit's runs (0 where not a ramp)
  double paper_estimator(double tau) const;
  // Both times and both weights beyond two errors of nought: where they are not, the fit has
  // collapsed onto a one-time shape (T_1 at the search's floor) or into two near-equal
  // times with cancelling weights, and the records resolve no second time.
  bool resolved() const;
};
// Throws InvalidParameter as fit_response_kernel does.
TwoTimeKernel fit_two_time_kernel(std::span<const ForceRecord> records, const KernelFit& one_time, const WindowOptions& options = {},
                                  SteadyLaw law = SteadyLaw::linear);
nlohmann::json to_json(const TwoTimeKernel& kernel);

// Throws InvalidParameter for no records, a record that is not a ramp, or windows too short.
KernelFit fit_response_kernel(std::span<const ForceRecord> records, const WindowOptions& options = {},
                              SteadyLaw law = SteadyLaw::linear);
nlohmann::json to_json(const KernelFit& fit);

// A run the fit never saw against the kernels' predictions.
struct KernelCheck {
  std::string run, program;
  long blocks = 0;
  // Ramps: the impulse of the force beyond the steady line over the change and its
  // relaxation [N s], measured, and predicted by each shape (exponential, two-part) with
  // the error of the kernel's parameters; the blocks' chi^2 against each prediction.
  double impulse = 0.0, impulse_error = 0.0;
  double impulse_predicted[2] = {0.0, 0.0}, impulse_predicted_error[2] = {0.0, 0.0};
  double chi2[2] = {0.0, 0.0};
  long dof = 0;
  // Sines: the force's part at the sine's frequency, in phase with dU/dt and in quadrature,
  // as fractions of rho V A omega (the measured one with a constant and a drift of the
  // baseline fitted beside it, the prediction through the same projection); the
  // quadrature's error holds that of the steady slope.
  double omega = 0.0;  // [rad/s]
  double in_phase = 0.0, in_phase_error = 0.0, quadrature = 0.0, quadrature_error = 0.0;
  double in_phase_predicted[2] = {0.0, 0.0}, quadrature_predicted[2] = {0.0, 0.0};
  double in_phase_predicted_error[2] = {0.0, 0.0}, quadrature_predicted_error[2] = {0.0, 0.0};
  // Where the linear kernel cannot hold: the grains cannot pull, so where the prediction
  // asks for a total force below zero (a deceleration faster than F_S / (C_AM rho V)) the
  // intruder leaves the grains ahead; the blocks the DEM spent out of contact (no force at
  // all over the block), and the least total force each shape predicts [N].
  long blocks_without_contact = 0;
  double least_predicted_force[2] = {0.0, 0.0};
  // Block by block, for the figure: the span's middle and length [s], the force beyond the
  // steady line [N], and each shape's prediction [N].
  std::vector<double> time, duration, excess, predicted_exponential, predicted_two_part;
};
// Throws InvalidParameter for a constant-speed run or windows too short.
KernelCheck check_kernel(const KernelFit& fit, const ForceRecord& record, const WindowOptions& options = {},
                         SteadyLaw law = SteadyLaw::linear);
nlohmann::json to_json(const KernelCheck& check);
// What `compare kernel --json` prints: the fit, and under "checks" each checked run's.
nlohmann::json to_json(const KernelFit& fit, std::span<const KernelCheck> checks);

}  // namespace addedmass::compare
