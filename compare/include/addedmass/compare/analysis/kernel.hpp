#pragma once
// The response kernel measured: C_AM and the lag time T of K(t) = (C_AM / T) exp(-t / T)
// (theory/response.hpp) fitted to the force of ramp runs,
//
//   -F_x(block) = F_S(U) + rho V integral K(t - s) dU/ds ds + noise,
//
// F_S(U) through each run's measured F_Si and F_Sf by the steady law, rho the nominal density,
// over each run's ramp and relaxation (from the ramp's start to its F_Sf window). The noise
// is each run's own: the steady windows' block variance and autocorrelation, plus the errors
// of F_Si and F_Sf common to all of the run's blocks; the fit is generalised least squares
// (C_AM linear, T by a search on log T), its covariance from the Jacobian, scaled up by
// chi^2 per degree of freedom where that exceeds 1.
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "addedmass/compare/analysis/estimators.hpp"

namespace addedmass::compare {

struct KernelRun {
  std::string run;
  double ramp_duration = 0.0;  // tau [s]
  double rho_v_gamma = 0.0;    // rho V dU/dt on the ramp, nominal rho [N]
  long blocks = 0;             // in the fit
  // The paper's estimator F_AM / (rho V Gamma), measured, and predicted by the fitted kernel
  // (C_AM times 1 - (T / tau)(1 - exp(-tau / T))).
  double paper_cam = 0.0, paper_cam_error = 0.0, paper_cam_predicted = 0.0;
};

struct KernelFit {
  double cam = 0.0, cam_error = 0.0;
  double lag_time = 0.0, lag_time_error = 0.0;  // [s]
  // Of the errors, the part from where within a step the force responds (the fit again with
  // the response one step sooner): negligible where dt << T.
  double cam_systematic = 0.0, lag_time_systematic = 0.0;
  double covariance[2][2] = {{0, 0}, {0, 0}};  // of (cam, lag_time) from the noise, after the chi^2 scaling
  double chi2 = 0.0;
  long dof = 0;
  std::vector<KernelRun> runs;
};

// Throws InvalidParameter for no records, a record that is not a ramp, or windows too short.
KernelFit fit_response_kernel(std::span<const ForceRecord> records, const WindowOptions& options = {},
                              SteadyLaw law = SteadyLaw::linear);
nlohmann::json to_json(const KernelFit& fit);

}  // namespace addedmass::compare
