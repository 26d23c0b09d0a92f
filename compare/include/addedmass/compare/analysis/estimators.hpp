#pragma once
// From force records to the paper's measured quantities (Secs. III and IV):
//   F_S   the steady drag over a window of a constant-speed run or phase,
//   F_AM  = <F>_tau - (F_Si + F_Sf) / 2 for a run that ramps from U_i to U_f (Sec. IV),
//   C_AM  from F_AM = C_AM rho V Gamma over a set of such runs, a fit through the origin,
// and the steady laws over a sweep in Fr = U / sqrt(g h): the plateau C_Dqs, the inertial
// C_Di, the linear fit on 2 <= Fr <= 6 and the crossover Fr_c.
//
// Drag is the force against the motion: F = -F_x of the grains on the intruder moving in +x.
// V = pi D^2 d / 4 (a disk of thickness d). rho is either the paper's nominal 2 phi rho_g / 3
// or the bed's measured N m / (H L d); every result carries both normalisations.
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "addedmass/compare/analysis/statistics.hpp"
#include "addedmass/dem/run.hpp"
#include "addedmass/model/scene.hpp"

namespace addedmass::compare {

// A finished run, read back from its directory (scene.toml, forces.csv, summary.json).
struct ForceRecord {
  std::filesystem::path directory;
  model::Scene scene;
  std::vector<model::ForceBlock> blocks;
  double density_nominal = 0.0;   // rho = 2 phi rho_g / 3 [kg/m^3]
  double density_measured = 0.0;  // N m / (H L d) of the bed
  double depth = 0.0;             // h of the intruder's centre below the free surface [m]
  double height = 0.0;            // y0 of the intruder's centre above the floor [m] (0: not recorded)
  double time_step = 0.0;         // [s]
  double wall_seconds = 0.0;
  long grains = 0;
  long steps = 0;           // the steps the record covers
  long steps_computed = 0;  // those this run integrated itself (the rest its prefix's)
};
// Throws InvalidParameter naming the file that is missing, malformed or inconsistent.
ForceRecord read_force_record(const std::filesystem::path& directory);

// Which part of a record counts as steady: the first `skip_start` intruder diameters of
// travel in a phase are a start-up transient (the sudden start sends a shock through the
// bed, the end of a ramp leaves the force relaxing), and the last `end_margin` diameters
// before the end of the run are left out (the far wall).
struct WindowOptions {
  double skip_start = 1.0;  // [D]
  double end_margin = 0.5;  // [D]
  // At most this many diameters of travel after the skipped start (0: up to the end margin):
  // the paper averaged over Delta x / D ~ 6.
  double length = 0.0;  // [D]
  // The estimators on one clock: where relaxation_time > 0, the window after a change of
  // speed starts that long after the change ends (so the impulse's window is the change
  // plus relaxation_time), and holds the F_Sf of the next baseline_length diameters of travel
  // (0: to the end margin), at least 64 whole blocks: the relaxed F_Sf near the change, not
  // the mean of a window that drifts toward the far wall. Both measured in time, because the
  // grains' response lags by a time (the kernel's T), not by a travel.
  double relaxation_time = 0.0;   // [s]
  double baseline_length = 0.0;   // [D]
};

struct SteadyForce {
  MeanEstimate force;            // drag [N] over the window's blocks
  StationarityCheck stationarity;
  double speed = 0.0;            // U [m/s]
  double froude = 0.0;           // U / sqrt(g h)
  double window_begin = 0.0, window_end = 0.0;  // [s] from the start of motion
  double force_scale_nominal = 0.0;   // rho g h D d, nominal rho [N]
  double force_scale_measured = 0.0;  // the same with the measured rho
};

// The steady drag of a constant-speed run.
SteadyForce steady_force(const ForceRecord& record, const WindowOptions& options = {});
// The steady drag over one phase of a run's program (model::program_phase): 0, the steady
// start every program has; 2, after a ramp or a step. Throws InvalidParameter for fewer
// than 8 whole blocks.
SteadyForce phase_steady_force(const ForceRecord& record, int phase, const WindowOptions& options = {});

// The impulse estimator: the force in excess of the steady drag at the current speed,
// integrated over the ramp and the relaxation after it,
//   J = integral of [F(t) - F_S(U(t))] dt,   F_AM = J / tau,   C_AM = J / (rho V dU),
// which sees an added mass however its response is spread in time, where the paper's
// <F>_tau - (F_Si + F_Sf) / 2 sees only the part that falls within the ramp, and which
// takes the steady law's curvature into account, where (F_Si + F_Sf) / 2 is the mean of
// F_S(U(t)) over the ramp only for a law linear in U. The window runs from the ramp's start
// to the start of the F_Sf window, `skip_start` diameters of travel after the ramp's end:
// the two steady windows and the impulse's partition the record, so no block counts twice,
// and the relaxation counted is exactly the transient the F_Sf window leaves out. Whether
// the force is back within noise of F_Sf by the window's end is measured (tail_excess).
enum class SteadyLaw {
  linear,     // F_S = a + b U through (U_i, F_Si) and (U_f, F_Sf): J / tau is the paper's F_AM plus the relaxation
  quadratic,  // F_S = a + b U^2 through the same two points: the paper's quasi-static plus inertial drag (Sec. III)
};
struct ImpulseMeasurement {
  double impulse = 0.0, impulse_error = 0.0;                    // J [N s]
  double added_mass_force = 0.0, added_mass_force_error = 0.0;  // J / tau [N]
  double window_begin = 0.0, window_end = 0.0;                  // [s] from the start of motion
  double relaxation = 0.0;                                      // of the window after the ramp's end [s]
  // The mean of F - F_Sf over the window's last quarter diameter of travel, and its error
  // from the steady windows' noise: within two errors of zero where the response relaxed.
  double tail_excess = 0.0, tail_excess_error = 0.0;
  bool relaxed = false;
  // dJ / dF_Si and dJ / dF_Sf [s]: how the steady forces' errors enter J (and J's
  // covariance with another run that shares the F_Si window).
  double sensitivity_initial = 0.0, sensitivity_final = 0.0;
};

struct AddedMassMeasurement {
  double acceleration = 0.0;        // Gamma [m/s^2]
  double ramp_duration = 0.0;       // tau [s]
  SteadyForce initial, final_;      // F_Si before the ramp, F_Sf after it
  double ramp_mean = 0.0;           // <F>_tau [N], step-weighted over the ramp's blocks
  double ramp_mean_error = 0.0;     // from the steady windows' noise, for a window tau long
  double added_mass_force = 0.0;    // F_AM [N]
  double added_mass_force_error = 0.0;
  double rho_v_gamma_nominal = 0.0;   // rho V Gamma [N], nominal rho
  double rho_v_gamma_measured = 0.0;  // the same with the measured rho
  long ramp_steps = 0;
  ImpulseMeasurement impulse;       // the same run through the impulse estimator
};

// The weight of F_Sf in F_S(u) = (1 - w) F_Si + w F_Sf under the law, w(U_i) = 0, w(U_f) = 1.
double final_weight(SteadyLaw law, double u, double ui, double uf);

// F_AM of a ramp run, by both estimators. Throws InvalidParameter if the record is not a
// ramp or a window holds too few blocks for an error bar.
AddedMassMeasurement added_mass_force(const ForceRecord& record, const WindowOptions& options = {},
                                      SteadyLaw law = SteadyLaw::quadratic);

// The force a ramp run is expected to feel at time t: F_S(U(t)) linear in U between the
// measured F_Si and F_Sf (the paper chose U_i, U_f where the drag grows linearly), plus
// C_AM rho V dU/dt with the program's signed acceleration, so that a decelerating ramp's
// added mass pulls the force below the steady line. `rho_v` is rho V [kg].
double ramp_force_model(const AddedMassMeasurement& measured, const model::MotionSpec& motion, double rho_v, double cam, double t);

// The ramp's noise model against a record: a ramp's mean force has the error of a window
// of the ramp's length, predicted from a steady window's amplitude and (truncated)
// autocorrelation. Checked here on a long steady record: the observed spread of the means
// of consecutive, non-overlapping runs of `window_blocks` blocks against the prediction.
// A force anticorrelated over some blocks (the intruder's stick and slip at small D) makes
// the observed spread smaller than the truncated autocorrelation predicts.
struct NoiseModelCheck {
  std::size_t window_blocks = 0, windows = 0;
  double predicted = 0.0;    // standard deviation of a window's mean, from the model [N]
  // The same from the record's autocorrelation out to the window's length, not truncated
  // at Sokal's window (sample_autocorrelation), and its ratio to the observed.
  double predicted_untruncated = 0.0, ratio_untruncated = 0.0;
  double observed = 0.0;     // the same, from the spread of the windows' means [N]
  double ratio = 0.0;        // observed / predicted
  double ratio_error = 0.0;  // sqrt(1 / (2 (windows - 1))): the ratio's error for independent windows
};
// A constant-speed run's steady window; InvalidParameter if it holds fewer than 8 windows.
NoiseModelCheck check_noise_model(const ForceRecord& record, std::size_t window_blocks, const WindowOptions& options = {});

// C_AM from F_AM = C_AM x with x = rho V Gamma: the weighted least-squares line through the
// origin (GSL), weights 1 / sigma^2. The points' error bars are trusted (each is checked
// against the scatter over seeds in the tests), so the 95% interval is +-1.96 standard
// errors; when the points scatter more than their bars say (chi^2 / (n - 1) > 1), the
// standard error is scaled up by sqrt(chi^2 / (n - 1)), never down (the Particle Data
// Group's scale factor).
struct ProportionalFit {
  double slope = 0.0;
  double standard_error = 0.0;
  double half_width_95 = 0.0;
  // The classical alternative when the error scale is not trusted: the standard error
  // scaled by sqrt(chi^2 / (n - 1)) up or down, times Student's t with n - 1 degrees of
  // freedom (Boost.Math). 0 for a single point.
  double half_width_95_student = 0.0;
  double chi2_per_dof = 0.0;  // 0 for a single point
  std::size_t points = 0;
};
ProportionalFit fit_through_origin(std::span<const double> x, std::span<const double> y,
                                   std::span<const double> y_error);
// The same with correlated errors: generalised least squares with the covariance matrix of
// y (row-major, n x n, symmetric positive definite): slope = x' C^-1 y / x' C^-1 x.
ProportionalFit fit_through_origin_correlated(std::span<const double> x, std::span<const double> y,
                                              std::span<const double> covariance);

// Runs that share their start (the same bed and the same program up to the ramp: a sweep
// in Gamma alone) have bitwise the same F_Si window, so its error is common to their F_AM:
// the fit uses the covariance (sigma_Si / 2)^2 between such runs, not independent errors.
struct AddedMassFit {
  ProportionalFit nominal;   // x = rho V Gamma with the paper's rho
  ProportionalFit measured;  // with the bed's measured rho
  // The same two fits of the impulse estimator's F_AM = J / tau; runs that share their
  // F_Si window covary by dJ/dF_Si of each times sigma_Si^2.
  ProportionalFit impulse_nominal, impulse_measured;
};
AddedMassFit fit_added_mass(std::span<const AddedMassMeasurement> runs);

// C_AM measured on several beds (one fit each, with its error): the spread between beds
// beyond what the fits' own errors explain, sigma_bed^2 = max(0, s^2 - mean(error^2))
// (s^2 the sample variance; the method of moments), which one bed's fit does not see.
struct BedSpread {
  double mean = 0.0;           // of the beds' C_AM
  double standard_error = 0.0; // s / sqrt(n)
  double between_beds = 0.0;   // sigma_bed
  std::size_t beds = 0;
};
BedSpread bed_spread(std::span<const double> cam, std::span<const double> error);

// One point of Fig. 2b: Fr and F_S / (rho g h D d), nominal rho.
struct DragPoint {
  double froude;
  double value;
  double error;
};

// The steady laws of Sec. III over a sweep in Fr.
struct SteadyLaws {
  double quasistatic = 0.0, quasistatic_error = 0.0;  // C_Dqs: weighted mean for Fr <= qs_max
  double inertial = 0.0, inertial_error = 0.0;        // C_Di: value = (C_Di / 2) Fr^2 for Fr >= inertial_min
  double slope = 0.0, slope_error = 0.0;              // value = slope Fr + intercept on [2, 6]
  double intercept = 0.0, intercept_error = 0.0;
  double crossover = 0.0, crossover_error = 0.0;      // Fr_c = sqrt(2 C_Dqs / C_Di)
  std::size_t quasistatic_points = 0, inertial_points = 0, linear_points = 0;
};
struct SteadyLawOptions {
  double quasistatic_max = 0.5;
  double inertial_min = 6.0;
  double linear_min = 2.0, linear_max = 6.0;
  // false: a regime without points is left out (its count 0, its values NaN) instead of
  // refused, for a sweep that has not reached every regime yet.
  bool require_all = true;
};
// Throws InvalidParameter if a regime has no points (two for the linear fit).
SteadyLaws fit_steady_laws(std::span<const DragPoint> points, const SteadyLawOptions& options = {});

}  // namespace addedmass::compare
