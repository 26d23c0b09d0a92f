// F_S, F_AM and C_AM from synthetic force records with a planted answer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <deque>
#include <functional>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <numbers>

#include "addedmass/core/random.hpp"
#include "addedmass/compare/analysis/estimators.hpp"
#include "addedmass/compare/analysis/kernel.hpp"
#include "addedmass/dem/bed.hpp"
#include "addedmass/core/binary.hpp"
#include "addedmass/core/error.hpp"
#include "addedmass/model/program.hpp"
#include "addedmass/theory/response.hpp"

namespace {
using namespace addedmass;
namespace fs = std::filesystem;

constexpr double kDensityNominal = 1000.0, kDensityMeasured = 915.0, kDepth = 0.0155;

struct Normal {
  core::SplitMix64 rng;
  explicit Normal(std::uint64_t seed) : rng(seed) {}
  double operator()() {
    const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
};

double volume(const model::Scene& s) { return std::numbers::pi * std::pow(s.intruder.diameter, 2) * s.grains.diameter / 4.0; }

// A steady drag linear in U (as the paper's fit near the crossover), so that the mean of
// F_S(U(t)) over the ramp is exactly (F_Si + F_Sf) / 2 and F_AM has no curvature term.
double steady_drag(double u) { return 0.002 + 0.01 * u; }

// What a synthetic record plants besides the added mass: the steady law, and a response
// that lags the acceleration by an exponential kernel of `response_time` (0: instantaneous).
struct Plant {
  std::function<double(double)> drag = steady_drag;
  double response_time = 0.0;  // [s]
  // The part of C_AM that follows dU/dt at once (the kernel C_0 delta(t) + (C_1 / T) exp(-t / T)).
  double instant_fraction = 0.0;
  // The part of the lagged response that lags by a second time instead (two exponentials).
  double second_fraction = 0.0, second_response_time = 0.0;  // [s]
  // The grains cannot pull: the force on the intruder is never below zero.
  bool no_tension = false;
  // > 0: the noise is AR(1) minus itself `anticorrelation_lag` steps earlier, a force that
  // gives back what it took (the variance of long windows' means far below AR(1)'s).
  long anticorrelation_lag = 0;
};

// A record as the engine writes it: steps of dt, blocks of block_steps cut at the phase
// boundaries, the drag plus C_AM rho V dU/dt (through the response's kernel) plus AR(1)
// noise per step (correlation time ~ 1 / (1 - phi) steps).
compare::ForceRecord synthetic(const model::Scene& scene, double cam, double sigma, std::uint64_t seed, double creep = 0.0, double phi = 0.99,
                               const Plant& plant = {}) {
  compare::ForceRecord r;
  r.scene = scene;
  r.density_nominal = kDensityNominal;
  r.density_measured = kDensityMeasured;
  r.depth = kDepth;
  r.time_step = 1e-5;
  r.directory = "synthetic";
  const double dt = r.time_step;
  Normal normal(seed);
  double noise = normal() * sigma / std::sqrt(1 - phi * phi);
  double x = scene.intruder.x0;
  const double end = scene.motion.end * scene.container.length;
  model::ForceBlock block;
  const auto flush = [&] {
    const double n = static_cast<double>(block.steps);
    block.time /= n;
    block.x /= n;
    block.speed /= n;
    block.fx /= n;
    r.blocks.push_back(block);
    block = {};
  };
  double response = 0.0, second_response = 0.0;  // the added-mass force through the kernel [N]
  std::deque<double> past;  // the noise's last anticorrelation_lag values
  for (long step = 0; x < end; ++step) {
    const double t = static_cast<double>(step) * dt;
    if (block.steps > 0 && step > 0 && model::program_phase(scene.motion, t + dt / 2) != model::program_phase(scene.motion, t - dt / 2)) flush();
    const double u = model::program_speed(scene.motion, t + dt / 2);
    // dU/dt over the step: the program's, or a step program's jump spread over its one step.
    const double rate = scene.motion.program == model::Program::step ? (u - model::program_speed(scene.motion, t - dt / 2)) / dt
                                                                     : model::program_acceleration(scene.motion, t + dt / 2);
    const double force = cam * kDensityNominal * volume(scene) * rate;
    const double lagged = (1.0 - plant.instant_fraction) * (1.0 - plant.second_fraction) * force;
    const double lagged_second = (1.0 - plant.instant_fraction) * plant.second_fraction * force;
    // dg/dt = (lagged - g) / T, exactly over a step with `lagged` held: the kernel's
    // integral is 1, so g's integral is the planted C_AM rho V dU however long T.
    response = plant.response_time > 0.0 ? lagged + (response - lagged) * std::exp(-dt / plant.response_time) : lagged;
    if (plant.second_fraction > 0.0)
      second_response = lagged_second + (second_response - lagged_second) * std::exp(-dt / plant.second_response_time);
    const double instant = plant.instant_fraction * force;
    double heard = noise;
    if (plant.anticorrelation_lag > 0) {
      past.push_back(noise);
      heard = (past.size() > static_cast<std::size_t>(plant.anticorrelation_lag) ? noise - past.front() : noise) / std::sqrt(2.0);
      if (past.size() > static_cast<std::size_t>(plant.anticorrelation_lag)) past.pop_front();
    }
    const double drag = plant.drag(u) * (1.0 + creep * (x - scene.intruder.x0) / (end - scene.intruder.x0)) + response + second_response + instant + heard;
    const double felt = plant.no_tension ? std::max(0.0, drag) : drag;
    block.time += t;
    block.x += x;
    block.speed += u;
    block.fx += -felt;
    ++block.steps;
    if (block.steps == scene.record.block_steps) flush();
    noise = phi * noise + sigma * normal();
    x += dt * u;
  }
  if (block.steps > 0) flush();
  return r;
}

model::Scene ramp_scene(double gamma) {
  model::Scene s;
  s.container.length = 0.75;
  s.motion.program = model::Program::ramp;
  s.motion.acceleration = gamma;
  s.motion.ramp_start = 0.05;
  s.record.block_steps = 20;
  return s;
}

TEST(AddedMass, NoiseFreeRecordGivesThePlantedForceExactly) {
  for (const double gamma : {25.0, 125.0, 500.0}) {
    const model::Scene s = ramp_scene(gamma);
    // A whisper of noise: the estimators need a non-zero variance.
    const auto a = compare::added_mass_force(synthetic(s, 0.8, 1e-12, 1), {});
    const double planted = 0.8 * kDensityNominal * volume(s) * gamma;
    EXPECT_NEAR(a.added_mass_force / planted, 1.0, 1e-6) << gamma;
    EXPECT_NEAR(a.initial.force.mean, steady_drag(1.0), 1e-9);
    EXPECT_NEAR(a.final_.force.mean, steady_drag(2.0), 1e-9);
    EXPECT_NEAR(a.ramp_duration, 1.0 / gamma, 1e-15);
    EXPECT_NEAR(a.rho_v_gamma_measured / a.rho_v_gamma_nominal, kDensityMeasured / kDensityNominal, 1e-15);
  }
}

// A decelerating ramp (U_f < U_i, which scenes accept) pushes back less while it slows: F_AM
// and rho V dU/dt are both negative, and C_AM comes out positive, by both estimators.
TEST(AddedMass, ADeceleratingRampGivesThePlantedPositiveCoefficient) {
  for (const double gamma : {125.0, 500.0}) {
    model::Scene s = ramp_scene(gamma);
    s.motion.initial_speed = 2.0;
    s.motion.final_speed = 1.0;
    // The drag planted is linear in U: the impulse's baseline weighs F_Si and F_Sf by that law.
    const auto a = compare::added_mass_force(synthetic(s, 0.8, 1e-12, 1), {}, compare::SteadyLaw::linear);
    const double planted = -0.8 * kDensityNominal * volume(s) * gamma;
    EXPECT_NEAR(a.added_mass_force / planted, 1.0, 1e-6) << gamma;
    EXPECT_LT(a.rho_v_gamma_nominal, 0.0);
    EXPECT_NEAR(a.impulse.added_mass_force / planted, 1.0, 1e-3) << gamma;
    const std::vector<compare::AddedMassMeasurement> one{a};
    const auto fit = compare::fit_added_mass(one);
    EXPECT_NEAR(fit.nominal.slope, 0.8, 1e-5) << gamma;
  }
}

// The kernel's fit recovers a planted lag and C_AM from ramps of several durations, and the
// paper's estimator it predicts for each ramp is the one measured. Its error bars cover at
// the stated rate where the blocks' noise is white; under noise correlated over ~5 blocks
// they are too small by about 1.4 (docs/comparison.md), so there only the values are held.
std::vector<compare::ForceRecord> lagged_ramps(double phi, std::uint64_t seed, const Plant& plant) {
  std::vector<compare::ForceRecord> records;
  // The same noise amplitude per block whatever phi: sigma per step scaled.
  const double sigma = 2e-4 * std::sqrt((1 - phi * phi) / (1 - 0.99 * 0.99));
  for (const double gamma : {62.5, 125.0, 250.0, 500.0})
    records.push_back(synthetic(ramp_scene(gamma), 0.8, sigma, seed + static_cast<std::uint64_t>(gamma), 0.0, phi, plant));
  return records;
}
std::vector<compare::ForceRecord> lagged_ramps(double phi, std::uint64_t seed, double lag) {
  Plant plant;
  plant.response_time = lag;
  return lagged_ramps(phi, seed, plant);
}

TEST(Kernel, RecoversThePlantedLagAndAddedMassUnderCorrelatedNoise) {
  for (int rep = 0; rep < 6; ++rep) {
    const compare::KernelFit fit = compare::fit_response_kernel(lagged_ramps(0.99, 7000 * rep, 1e-3));
    EXPECT_NEAR(fit.exponential.cam, 0.8, 0.06) << rep;
    EXPECT_NEAR(fit.exponential.lag_time, 1e-3, 1.2e-4) << rep;
    for (const auto& run : fit.runs) EXPECT_NEAR(run.paper_cam_predicted, run.paper_cam, 4.0 * run.paper_cam_error) << run.ramp_duration;
  }
}

// Under white noise the two-sigma intervals cover in ~95% of seeds: at least 17 of 20 (the
// chance of fewer, for honest bars, is 1.6%); and they are not loose: one-sigma intervals
// cover ~68%, so all 20 covering (a chance of 4e-4) would mean bars far too wide.
TEST(Kernel, ItsErrorBarsCoverUnderWhiteNoise) {
  int cam_two = 0, lag_two = 0, cam_one = 0;
  for (int rep = 0; rep < 20; ++rep) {
    const compare::KernelFit fit = compare::fit_response_kernel(lagged_ramps(0.0, 9000 * rep, 1e-3));
    cam_two += std::abs(fit.exponential.cam - 0.8) <= 2.0 * fit.exponential.cam_error;
    lag_two += std::abs(fit.exponential.lag_time - 1e-3) <= 2.0 * fit.exponential.lag_time_error;
    cam_one += std::abs(fit.exponential.cam - 0.8) <= fit.exponential.cam_error;
  }
  EXPECT_GE(cam_two, 17);
  EXPECT_GE(lag_two, 17);
  EXPECT_LE(cam_one, 19);
}

TEST(Kernel, AnInstantResponseFitsALagShorterThanABlock) {
  const compare::KernelFit fit = compare::fit_response_kernel(lagged_ramps(0.0, 5, 0.0));
  EXPECT_LT(fit.exponential.lag_time, 20 * 1e-5);  // a block is 20 steps of 1e-5 s
  EXPECT_NEAR(fit.exponential.cam, 0.8, 2.0 * fit.exponential.cam_error);
  EXPECT_LT(fit.exponential.cam_error, 0.03);
}

// An instantaneous part beside the lagged one: the two-part kernel finds both, the single
// exponential misses it (its chi^2 worse by far more than one parameter's worth), and where
// there is none the two-part fit's C_0 is nought within its error.
TEST(Kernel, TheTwoPartFitSeparatesAnInstantPartFromALaggedOne) {
  Plant plant;
  plant.response_time = 1e-3;
  plant.instant_fraction = 0.4;
  const compare::KernelFit fit = compare::fit_response_kernel(lagged_ramps(0.0, 41, plant));
  const auto& two = fit.two_part;
  EXPECT_NEAR(two.cam_instant, 0.32, 3.0 * two.cam_instant_error);
  EXPECT_NEAR(two.cam_lagged, 0.48, 3.0 * two.cam_lagged_error);
  EXPECT_NEAR(two.lag_time, 1e-3, 3.0 * two.lag_time_error);
  EXPECT_NEAR(two.cam, 0.8, 3.0 * two.cam_error);
  EXPECT_LT(two.cam_instant_error, 0.05);
  EXPECT_GT(fit.exponential.chi2 - two.chi2, 25.0);
  for (const auto& run : fit.runs) EXPECT_NEAR(run.paper_cam_predicted_two_part, run.paper_cam, 4.0 * run.paper_cam_error) << run.ramp_duration;
  // Without one, C_0 is nought within its error: the part of it that the step convention
  // leaves (C_1 dt / T, for the synthetic force answering a step sooner) included.
  const compare::KernelFit none = compare::fit_response_kernel(lagged_ramps(0.0, 43, 1e-3));
  EXPECT_NEAR(none.two_part.cam_instant, 0.0, 3.0 * none.two_part.cam_instant_error);
  EXPECT_LT(none.two_part.cam_instant_error, 0.02);
}

// Two lag times: the two-exponential kernel finds both weights and both times, and the
// records ask for it (the one-time shapes' chi^2 worse by far more than the parameters
// added); where one time was planted, the second is not asked for beyond the two-part shape.
TEST(Kernel, TwoTimesAreFoundWhereTwoWerePlantedAndNotAskedForWhereOne) {
  Plant plant;
  plant.response_time = 2e-4;
  plant.second_fraction = 0.6;
  plant.second_response_time = 3e-3;
  const auto records = lagged_ramps(0.0, 61, plant);
  const compare::KernelFit one = compare::fit_response_kernel(records);
  const compare::TwoTimeKernel two = compare::fit_two_time_kernel(records, one);
  EXPECT_NEAR(two.cam_fast, 0.32, 3.0 * two.cam_fast_error);
  EXPECT_NEAR(two.cam_slow, 0.48, 3.0 * two.cam_slow_error);
  EXPECT_NEAR(two.lag_fast, 2e-4, 3.0 * two.lag_fast_error);
  EXPECT_NEAR(two.lag_slow, 3e-3, 3.0 * two.lag_slow_error);
  EXPECT_NEAR(two.cam, 0.8, 3.0 * two.cam_error);
  EXPECT_LT(two.lag_slow_error, 1e-3);
  EXPECT_LT(two.p_exponential, 1e-6);
  EXPECT_LT(two.p_two_part, 1e-3);
  EXPECT_TRUE(two.resolved());
  ASSERT_EQ(two.paper_cam_predicted.size(), one.runs.size());
  for (std::size_t i = 0; i < one.runs.size(); ++i)
    EXPECT_NEAR(two.paper_cam_predicted[i], one.runs[i].paper_cam, 4.0 * one.runs[i].paper_cam_error) << one.runs[i].ramp_duration;
  const auto single = lagged_ramps(0.0, 67, 1e-3);
  const compare::KernelFit single_fit = compare::fit_response_kernel(single);
  const compare::TwoTimeKernel not_asked = compare::fit_two_time_kernel(single, single_fit);
  // Against the two-part shape: the synthetic force answers a step sooner than the model,
  // an instant share C dt / T = 0.008 that the exponential alone misses at this noise (its
  // p-value falls to 1e-3-1e-6 over seeds), the two-part shape holds.
  EXPECT_GT(not_asked.p_two_part, 0.01);
  EXPECT_FALSE(not_asked.resolved());
  EXPECT_NEAR(not_asked.cam, 0.8, 3.0 * not_asked.cam_error);
}

// A step (U_i to U_f in one time step) is fitted as well as ramps: its jump's response is the
// kernel itself.
TEST(Kernel, AStepsResponseIsTheKernelItself) {
  Plant plant;
  plant.response_time = 1e-3;
  model::Scene step = ramp_scene(125.0);
  step.motion.program = model::Program::step;
  std::vector<compare::ForceRecord> records{synthetic(step, 0.8, 2e-4 * std::sqrt(1 - 0.99 * 0.99), 17, 0.0, 0.0, plant)};
  const compare::KernelFit fit = compare::fit_response_kernel(records);
  EXPECT_NEAR(fit.exponential.cam, 0.8, 3.0 * fit.exponential.cam_error);
  EXPECT_NEAR(fit.exponential.lag_time, 1e-3, 3.0 * fit.exponential.lag_time_error);
  EXPECT_LT(fit.exponential.lag_time_error, 2e-4);
}

// The prediction block by block is the theory's response (theory/response.hpp, its own
// integration of T dg/dt = rho V dU/dt - g from sampled U) averaged over each block, for a
// deceleration and for a sine; and on records planted with the kernel, the measured
// impulse, in-phase and quadrature parts are the predicted ones within their errors, and
// those the closed forms C_0 + C_1 / (1 + (omega T)^2), C_1 omega T / (1 + (omega T)^2).
model::Scene sine_scene(double frequency) {
  model::Scene s = ramp_scene(125.0);
  s.motion.program = model::Program::sine;
  s.motion.speed = 1.5;
  s.motion.amplitude = 0.5;
  s.motion.frequency = frequency;
  s.motion.sine_start = 0.05;
  return s;
}

// theory's response at the blocks: each block's mean from samples of the program 5 us apart
// (and at its breaks, where U is piecewise linear), over the 30 ms before the block.
std::vector<double> theory_blocks(const compare::KernelCheck& c, const model::MotionSpec& m, double rho_v, double cam, double lag) {
  std::vector<double> out;
  for (std::size_t i = 0; i < c.time.size(); ++i) {
    const double lo = c.time[i] - 0.5 * c.duration[i], hi = c.time[i] + 0.5 * c.duration[i], from = std::max(0.0, lo - 0.03);
    std::vector<double> t;
    for (int k = 0; k <= 6000; ++k) t.push_back(from + (lo - from) * k / 6000.0);
    for (int k = 1; k <= 400; ++k) t.push_back(lo + (hi - lo) * k / 400.0);
    for (const double b : model::program_breaks(m))
      if (b > from && b < hi) t.push_back(b);
    std::sort(t.begin(), t.end());
    std::vector<double> u;
    for (const double tk : t) u.push_back(model::program_speed(m, tk));
    const auto g = theory::added_mass_response(t, u, rho_v, {cam, lag});
    double sum = 0.0;  // the trapezoid rule over [lo, hi]
    for (std::size_t k = 1; k < t.size(); ++k)
      if (t[k - 1] >= lo - 1e-15 && t[k] <= hi + 1e-15) sum += 0.5 * (g[k] + g[k - 1]) * (t[k] - t[k - 1]);
    out.push_back(sum / (hi - lo));
  }
  return out;
}

TEST(Kernel, PredictsDecelerationsAndSinesItNeverSaw) {
  Plant plant;
  plant.response_time = 1e-3;
  plant.instant_fraction = 0.4;
  const compare::KernelFit fit = compare::fit_response_kernel(lagged_ramps(0.0, 61, plant));
  model::Scene decel = ramp_scene(250.0);
  decel.motion.initial_speed = 2.0;
  decel.motion.final_speed = 1.0;
  const double sigma = 2e-4 * std::sqrt(1 - 0.99 * 0.99);
  const compare::KernelCheck d = compare::check_kernel(fit, synthetic(decel, 0.8, sigma, 63, 0.0, 0.0, plant));
  const double rho_v = kDensityNominal * volume(decel);
  EXPECT_NEAR(d.impulse, -0.8 * rho_v, 3.0 * std::hypot(d.impulse_error, d.impulse_predicted_error[1]));
  EXPECT_NEAR(d.impulse_predicted[1], d.impulse, 3.0 * std::hypot(d.impulse_error, d.impulse_predicted_error[1]));
  EXPECT_NEAR(d.impulse_predicted[1] / (-fit.two_part.cam * rho_v), 1.0, 0.02);  // relaxed by the window's end
  const auto lagged = theory_blocks(d, decel.motion, rho_v, fit.exponential.cam, fit.exponential.lag_time);
  for (std::size_t i = 0; i < lagged.size(); ++i) EXPECT_NEAR(d.predicted_exponential[i], lagged[i], 2e-3 * rho_v * 250.0) << d.time[i];
  for (const double f : {20.0, 150.0}) {
    const model::Scene sine = sine_scene(f);
    const compare::KernelCheck c = compare::check_kernel(fit, synthetic(sine, 0.8, sigma, 67, 0.0, 0.0, plant));
    const double omega = 2.0 * std::numbers::pi * f;
    EXPECT_NEAR(c.omega, omega, 1e-9);
    EXPECT_NEAR(c.in_phase_predicted[1], fit.two_part.in_phase(omega), 0.01 * fit.two_part.cam) << f;
    EXPECT_NEAR(c.quadrature_predicted[1], fit.two_part.quadrature(omega), 0.01 * fit.two_part.cam) << f;
    // The closed forms are the sine's steady state; the record starts from rest, and its
    // transient (of a few T) shifts the projection over a run of ~0.3 s by ~T / 0.3 s.
    const double wt = omega * 1e-3;
    EXPECT_NEAR(c.in_phase, 0.32 + 0.48 / (1 + wt * wt), 0.01) << f;
    EXPECT_NEAR(c.quadrature, 0.48 * wt / (1 + wt * wt), 0.01) << f;
    EXPECT_NEAR(c.in_phase, c.in_phase_predicted[1], 3.0 * std::hypot(c.in_phase_error, c.in_phase_predicted_error[1])) << f;
    EXPECT_NEAR(c.quadrature, c.quadrature_predicted[1], 3.0 * std::hypot(c.quadrature_error, c.quadrature_predicted_error[1])) << f;
    const auto g = theory_blocks(c, sine.motion, rho_v, fit.exponential.cam, fit.exponential.lag_time);
    const double scale = rho_v * 0.5 * omega;
    for (std::size_t i = 0; i < g.size(); ++i) EXPECT_NEAR(c.predicted_exponential[i], g[i], 2e-3 * scale) << f << " " << c.time[i];
  }
}

// A deceleration faster than F_S / (C_AM rho V) would need the grains to pull: the check says
// so (the least total force predicted below zero), and counts the blocks a force that cannot
// pull spent at zero; a gentle one needs neither.
TEST(Kernel, ADecelerationThatWouldNeedAPullIsFlagged) {
  const compare::KernelFit fit = compare::fit_response_kernel(lagged_ramps(0.0, 71, 1e-3));
  Plant plant;
  plant.response_time = 1e-3;
  plant.no_tension = true;
  const double sigma = 2e-4 * std::sqrt(1 - 0.99 * 0.99);
  model::Scene fast = ramp_scene(2000.0), gentle = ramp_scene(62.5);
  for (model::Scene* s : {&fast, &gentle}) s->motion.initial_speed = 2.0, s->motion.final_speed = 1.0;
  const compare::KernelCheck f = compare::check_kernel(fit, synthetic(fast, 0.8, sigma, 73, 0.0, 0.0, plant));
  EXPECT_LT(f.least_predicted_force[0], 0.0);
  EXPECT_GT(f.blocks_without_contact, 0);
  const compare::KernelCheck g = compare::check_kernel(fit, synthetic(gentle, 0.8, sigma, 79, 0.0, 0.0, plant));
  EXPECT_GT(g.least_predicted_force[0], 0.0);
  EXPECT_EQ(g.blocks_without_contact, 0);
  EXPECT_NEAR(g.impulse, g.impulse_predicted[0], 3.0 * std::hypot(g.impulse_error, g.impulse_predicted_error[0]));
}

TEST(Kernel, RefusesNoRunsAndConstantSpeedRuns) {
  EXPECT_THROW(compare::fit_response_kernel({}), addedmass::core::InvalidParameter);
  model::Scene constant;
  constant.container.length = 0.75;
  std::vector<compare::ForceRecord> records{synthetic(constant, 0.8, 1e-4, 1)};
  EXPECT_THROW(compare::fit_response_kernel(records), addedmass::core::InvalidParameter);
}

// Four accelerations, as in a sweep; repeated over seeds, the fit's 95% interval covers the
// planted C_AM in about 95% of them (200 repetitions: the coverage to +-1.5%).
TEST(AddedMass, FitRecoversThePlantedCoefficientWithAnHonestInterval) {
  const double planted = 0.8;
  int covered = 0;
  double sum = 0.0;
  const int repetitions = 200;
  for (int rep = 0; rep < repetitions; ++rep) {
    std::vector<compare::AddedMassMeasurement> runs;
    for (const double gamma : {62.5, 125.0, 250.0, 500.0})
      runs.push_back(compare::added_mass_force(synthetic(ramp_scene(gamma), planted, 2e-4, 1000 * rep + static_cast<int>(gamma)), {}));
    const auto fit = compare::fit_added_mass(runs);
    sum += fit.nominal.slope;
    if (std::abs(fit.nominal.slope - planted) <= fit.nominal.half_width_95) ++covered;
    EXPECT_NEAR(fit.measured.slope, fit.nominal.slope * kDensityNominal / kDensityMeasured, 1e-12);
  }
  const double coverage = static_cast<double>(covered) / repetitions;
  EXPECT_GT(coverage, 0.90);
  EXPECT_LE(coverage, 0.995);
  EXPECT_NEAR(sum / repetitions, planted, 0.02);
}

// The impulse estimator against the paper's on noise-free records with a planted answer.
// With an instantaneous response and a drag linear in U the two agree with the plant.
TEST(Impulse, InstantResponseAndLinearDragGiveThePlantedForceByBothEstimators) {
  for (const double gamma : {125.0, 500.0}) {
    const model::Scene s = ramp_scene(gamma);
    const auto a = compare::added_mass_force(synthetic(s, 0.8, 1e-12, 1), {}, compare::SteadyLaw::linear);
    const double planted = 0.8 * kDensityNominal * volume(s) * gamma;
    EXPECT_NEAR(a.added_mass_force / planted, 1.0, 1e-6) << gamma;
    EXPECT_NEAR(a.impulse.added_mass_force / planted, 1.0, 1e-6) << gamma;
    EXPECT_NEAR(a.impulse.impulse, 0.8 * kDensityNominal * volume(s) * 1.0, 1e-6 * planted * a.ramp_duration);
    EXPECT_TRUE(a.impulse.relaxed);
    // The window: the ramp, then skip_start = 1 D of travel at U_f = 2 m/s.
    EXPECT_NEAR(a.impulse.window_begin, s.motion.ramp_start, 2e-5);
    EXPECT_NEAR(a.impulse.relaxation, s.intruder.diameter / 2.0, 1e-3 * s.intruder.diameter / 2.0 + 4e-4);
  }
}

// A convex drag F_S = a + b U^2: the mean of F_S(U(t)) over a linear ramp is
// a + b (U_i^2 + U_i U_f + U_f^2) / 3, below (F_Si + F_Sf) / 2 by b dU^2 / 6, which the
// paper's estimator takes from F_AM; the impulse estimator with the quadratic law does not.
TEST(Impulse, ConvexDragBiasesThePaperEstimatorByItsCurvatureAndNotTheImpulse) {
  const double a0 = 0.002, b = 0.004;
  Plant plant;
  plant.drag = [&](double u) { return a0 + b * u * u; };
  for (const double gamma : {125.0, 500.0}) {
    const model::Scene s = ramp_scene(gamma);
    const auto a = compare::added_mass_force(synthetic(s, 0.8, 1e-12, 1, 0.0, 0.99, plant), {});
    const double planted = 0.8 * kDensityNominal * volume(s) * gamma;
    const double du = s.motion.final_speed - s.motion.initial_speed;
    EXPECT_NEAR(a.added_mass_force - planted, -b * du * du / 6.0, 1e-3 * b * du * du / 6.0) << gamma;
    EXPECT_NEAR(a.impulse.added_mass_force / planted, 1.0, 1e-4) << gamma;
  }
}

// A response that lags the acceleration by an exponential kernel of time T: the paper's
// estimator sees the part within the ramp, 1 - (T / tau)(1 - exp(-tau / T)) of it; the
// impulse's window holds the relaxation too (1 D of travel at U_f, 7.5 ms here, against
// T <= 0.75 ms: e^-10 of it is left out).
TEST(Impulse, DelayedResponseIsSeenWholeByTheImpulseAndInPartByThePaperEstimator) {
  const double gamma = 500.0;
  const model::Scene s = ramp_scene(gamma);
  const double tau = 1.0 / gamma, relaxation = s.intruder.diameter / s.motion.final_speed;
  for (const double lag : {0.05 * relaxation, 0.1 * relaxation}) {
    Plant plant;
    plant.response_time = lag;
    const auto a = compare::added_mass_force(synthetic(s, 0.8, 1e-12, 1, 0.0, 0.99, plant), {}, compare::SteadyLaw::linear);
    const double planted = 0.8 * kDensityNominal * volume(s) * gamma;
    // The record's steps: the kernel acts from the ramp's first step, q = exp(-dt / T) per
    // step over N = tau / dt, the sum of 1 - q^n: 1 - q (1 - q^N) / ((1 - q) N) of it seen
    // (the continuous fraction plus (1 - q^N) / 2N).
    const double q = std::exp(-a.ramp_duration / static_cast<double>(a.ramp_steps) / lag);
    const double seen = 1.0 - q * (1.0 - std::pow(q, static_cast<double>(a.ramp_steps))) / ((1.0 - q) * static_cast<double>(a.ramp_steps));
    EXPECT_NEAR(seen, 1.0 - lag / tau * (1.0 - std::exp(-tau / lag)), 0.6 / static_cast<double>(a.ramp_steps));
    EXPECT_NEAR(a.added_mass_force / planted, seen, 1e-4) << lag;
    EXPECT_LT(seen, 0.85);
    EXPECT_NEAR(a.impulse.added_mass_force / planted, 1.0, 1e-3) << lag;
    // With the force's noise, the tail is within it.
    const auto noisy = compare::added_mass_force(synthetic(s, 0.8, 2e-4, 11, 0.0, 0.99, plant), {}, compare::SteadyLaw::linear);
    EXPECT_TRUE(noisy.impulse.relaxed) << noisy.impulse.tail_excess << " +- " << noisy.impulse.tail_excess_error;
  }
  // A response as slow as the window is cut, and the tail check says so.
  Plant slow;
  slow.response_time = relaxation;
  const auto cut = compare::added_mass_force(synthetic(s, 0.8, 2e-4, 11, 0.0, 0.99, slow), {}, compare::SteadyLaw::linear);
  EXPECT_FALSE(cut.impulse.relaxed) << cut.impulse.tail_excess << " +- " << cut.impulse.tail_excess_error;
}

// On one clock: a response as slow as the window by travel, which cuts it, is seen whole by
// a window that closes 6 T after the ramp (all but the share e^-6 of the impulse); and on a
// drag that creeps toward the far wall, F_Sf is the drag near the ramp, over the next 3 D,
// where the window by travel takes the mean of the rest of the run.
TEST(Impulse, OnOneClockTheWindowHoldsTheRelaxationAndTheBaselineIsNearTheRamp) {
  const double gamma = 500.0;
  const model::Scene s = ramp_scene(gamma);
  const double D = s.intruder.diameter, uf = s.motion.final_speed, tau = 1.0 / gamma;
  Plant slow;
  slow.response_time = D / uf;
  compare::WindowOptions clock;
  clock.relaxation_time = 6.0 * slow.response_time;
  clock.baseline_length = 3.0;
  const auto record = synthetic(s, 0.8, 1e-12, 3, 0.0, 0.99, slow);
  const double planted = 0.8 * kDensityNominal * volume(s) * gamma;
  const auto by_travel = compare::added_mass_force(record, {}, compare::SteadyLaw::linear);
  const auto timed = compare::added_mass_force(record, clock, compare::SteadyLaw::linear);
  // The F_Sf window: its first block starts after the relaxation, and it holds 3 D of travel
  // (more than the 64 blocks' least); the impulse's window ends where it starts.
  const double ramp_end = s.motion.ramp_start + tau;
  const double block = static_cast<double>(s.record.block_steps) * record.time_step;
  EXPECT_GE(timed.final_.window_begin - 0.5 * block, ramp_end + clock.relaxation_time - record.time_step);
  EXPECT_LT(timed.final_.window_begin - 0.5 * block, ramp_end + clock.relaxation_time + block);
  EXPECT_NEAR((timed.final_.window_end - timed.final_.window_begin) * uf, 3.0 * D, 0.05 * D);
  EXPECT_NEAR(timed.impulse.window_end, timed.final_.window_begin - 0.5 * block, record.time_step);
  // Left out: the response after 6 T, and the share of it in the F_Sf window (its mean over
  // 6-9 T), which the baseline takes away over the whole window.
  const double T = slow.response_time, after_ramp = 1.0 - std::exp(-tau / T);
  const double missing = (T / tau) * after_ramp * std::exp(-6.0), in_baseline = after_ramp * std::exp(-6.0) * (1.0 - std::exp(-3.0)) / 3.0 * (tau + 6.0 * T) / tau;
  EXPECT_NEAR(timed.impulse.added_mass_force / planted, 1.0 - missing - in_baseline, 2e-4);
  EXPECT_LT(by_travel.impulse.added_mass_force / planted, 0.8);
  // With the force's noise (correlated over about one block, as in the DEM's records), the
  // timed window's tail is within it about as often as two errors promise; the travel's,
  // cut short, almost never.
  int timed_relaxed = 0, travel_relaxed = 0;
  const int seeds = 100;
  for (int seed = 0; seed < seeds; ++seed) {
    const auto noisy = synthetic(s, 0.8, 1e-3, 100 + seed, 0.0, 0.9, slow);
    timed_relaxed += compare::added_mass_force(noisy, clock, compare::SteadyLaw::linear).impulse.relaxed;
    travel_relaxed += compare::added_mass_force(noisy, {}, compare::SteadyLaw::linear).impulse.relaxed;
  }
  EXPECT_GE(timed_relaxed, 85);
  EXPECT_LE(travel_relaxed, 5);
  // No change of speed, no clock: the start's window is the one by travel.
  EXPECT_EQ(timed.initial.window_begin, by_travel.initial.window_begin);

  const double creep = 0.05;
  const auto creeping = synthetic(s, 0.8, 1e-12, 3, creep, 0.99, slow);
  const auto near = compare::added_mass_force(creeping, clock, compare::SteadyLaw::linear);
  const auto mean_of_the_rest = compare::added_mass_force(creeping, {}, compare::SteadyLaw::linear);
  const double travel = s.motion.end * s.container.length - s.intruder.x0;
  const auto drag_at = [&](double t) { return steady_drag(uf) * (1.0 + creep * (s.motion.ramp_start * 1.0 + 1.5 * tau + (t - ramp_end) * uf) / travel); };
  // The creep is linear in x: the window's mean is the drag at its middle.
  EXPECT_NEAR(near.final_.force.mean, drag_at(0.5 * (near.final_.window_begin + near.final_.window_end)), 1e-3 * steady_drag(uf));
  EXPECT_GT(mean_of_the_rest.final_.force.mean - near.final_.force.mean, 0.3 * creep * steady_drag(uf));
}

// The impulse's error bar against its scatter over seeds, and the fit's coverage.
TEST(Impulse, ErrorBarMatchesTheScatterOverSeedsAndTheFitCoversThePlant) {
  const model::Scene s = ramp_scene(250.0);
  std::vector<double> values;
  double mean_error = 0.0;
  const int seeds = 300;
  for (int seed = 0; seed < seeds; ++seed) {
    const auto a = compare::added_mass_force(synthetic(s, 0.8, 2e-4, 77 + seed), {});
    values.push_back(a.impulse.added_mass_force);
    mean_error += a.impulse.added_mass_force_error / seeds;
  }
  double m = 0.0, v = 0.0;
  for (double x : values) m += x / values.size();
  for (double x : values) v += (x - m) * (x - m) / (values.size() - 1);
  EXPECT_NEAR(mean_error / std::sqrt(v), 1.0, 0.15);

  int covered = 0;
  const int repetitions = 100;
  for (int rep = 0; rep < repetitions; ++rep) {
    std::vector<compare::AddedMassMeasurement> runs;
    for (const double gamma : {62.5, 125.0, 250.0, 500.0})
      runs.push_back(compare::added_mass_force(synthetic(ramp_scene(gamma), 0.8, 2e-4, 5000 + 1000 * rep + static_cast<int>(gamma)), {},
                                               compare::SteadyLaw::linear));
    const auto fit = compare::fit_added_mass(runs);
    if (std::abs(fit.impulse_nominal.slope - 0.8) <= fit.impulse_nominal.half_width_95) ++covered;
  }
  EXPECT_GT(covered, 88);
  EXPECT_LE(covered, 100);
}

// The noise check on steady records: AR(1) noise is what the model assumes, and the
// spread of window means matches it; a force that gives back what it took over 50 blocks
// (beyond Sokal's window) makes long windows' means steadier than the truncated
// autocorrelation says, and the untruncated one sees it.
TEST(NoiseModel, HoldsForAR1NoiseAndSeesAnticorrelationBeyondTheTruncation) {
  model::Scene s;
  s.container.length = 0.75;
  s.record.block_steps = 20;
  const auto ar1 = compare::check_noise_model(synthetic(s, 0.0, 2e-4, 3), 100);
  EXPECT_GE(ar1.windows, 25u);
  EXPECT_NEAR(ar1.ratio, 1.0, 3 * ar1.ratio_error);
  EXPECT_NEAR(ar1.ratio_untruncated, 1.0, 3 * ar1.ratio_error);
  // Over a window of k steps the given-back noise telescopes to its last and first lag
  // steps: the window mean's variance is lag / k of AR(1)'s, a ratio of ~0.35 at k = 8 lag.
  Plant giving_back;
  giving_back.anticorrelation_lag = 1000;  // steps: 50 blocks
  model::Scene long_run = s;
  long_run.container.length = 4.0;
  const auto anti = compare::check_noise_model(synthetic(long_run, 0.0, 2e-4, 3, 0.0, 0.99, giving_back), 400);
  EXPECT_GE(anti.windows, 35u);
  EXPECT_LT(anti.ratio, 1.0 - 3 * anti.ratio_error);
  EXPECT_NEAR(anti.ratio_untruncated, 1.0, 3 * anti.ratio_error);
  EXPECT_THROW(compare::check_noise_model(synthetic(s, 0.0, 2e-4, 3), 0), core::InvalidParameter);
  EXPECT_THROW(compare::check_noise_model(synthetic(s, 0.0, 2e-4, 3), 1000), core::InvalidParameter);
  EXPECT_THROW(compare::check_noise_model(synthetic(ramp_scene(125.0), 0.8, 2e-4, 3), 10), core::InvalidParameter);
}

TEST(AddedMass, ErrorBarOfOneRunMatchesItsScatterOverSeeds) {
  // The F_AM error bar of a single run (built from the steady windows' noise) against the
  // spread of F_AM over many seeds of the same run.
  const model::Scene s = ramp_scene(250.0);
  std::vector<double> values;
  double mean_error = 0.0;
  for (int seed = 0; seed < 300; ++seed) {
    const auto a = compare::added_mass_force(synthetic(s, 0.8, 2e-4, 77 + seed), {});
    values.push_back(a.added_mass_force);
    mean_error += a.added_mass_force_error / 300.0;
  }
  double m = 0.0, v = 0.0;
  for (double x : values) m += x / values.size();
  for (double x : values) v += (x - m) * (x - m) / (values.size() - 1);
  EXPECT_NEAR(mean_error / std::sqrt(v), 1.0, 0.15);
}

TEST(BedSpread, RecoversAPlantedSpreadBetweenBeds) {
  // Beds whose true C_AM scatter by sigma_bed = 0.13 about 0.95, each measured with a fit
  // error of 0.06: over many sets of 40 beds the estimate of sigma_bed comes back, and with
  // no spread planted it stays near zero.
  Normal normal(41);
  for (const double planted : {0.0, 0.13}) {
    double mean_estimate = 0.0;
    const int sets = 200;
    for (int set = 0; set < sets; ++set) {
      std::vector<double> cam, error(40, 0.06);
      for (int bed = 0; bed < 40; ++bed) cam.push_back(0.95 + planted * normal() + 0.06 * normal());
      const compare::BedSpread b = compare::bed_spread(cam, error);
      EXPECT_EQ(b.beds, 40u);
      mean_estimate += b.between_beds / sets;
    }
    EXPECT_NEAR(mean_estimate, planted, planted > 0 ? 0.01 : 0.03) << planted;
  }
  // Exact: values 1 and 2 with errors 0.5: s^2 = 0.5, mean error^2 = 0.25.
  const std::vector<double> two = {1.0, 2.0}, half = {0.5, 0.5};
  const compare::BedSpread b = compare::bed_spread(two, half);
  EXPECT_DOUBLE_EQ(b.mean, 1.5);
  EXPECT_DOUBLE_EQ(b.between_beds, 0.5);
  EXPECT_DOUBLE_EQ(b.standard_error, 0.5);
  const std::vector<double> one = {1.0}, one_error = {0.1}, bad_error = {0.1, 0.0};
  EXPECT_THROW(compare::bed_spread(one, one_error), core::InvalidParameter);
  EXPECT_THROW(compare::bed_spread(two, bad_error), core::InvalidParameter);
}

TEST(SteadyForce, MeanDragWithinItsErrorAndNormalisedBothWays) {
  model::Scene s;
  s.motion.speed = 0.5;
  s.record.block_steps = 20;
  const auto r = synthetic(s, 0.0, 2e-4, 5);
  const auto f = compare::steady_force(r);
  EXPECT_NEAR(f.force.mean, steady_drag(0.5), 3.0 * f.force.standard_error);
  EXPECT_GT(f.force.tau_int, 1.0);  // the noise is correlated over several blocks
  EXPECT_NEAR(f.froude, 0.5 / std::sqrt(10.0 * kDepth), 1e-12);
  EXPECT_NEAR(f.force_scale_nominal, kDensityNominal * 10.0 * kDepth * 0.015 * 0.001, 1e-15);
  EXPECT_NEAR(f.force_scale_measured / f.force_scale_nominal, kDensityMeasured / kDensityNominal, 1e-15);
  // The window skips one D of travel at the start and half a D before the end.
  EXPECT_GE(f.window_begin, 0.015 / 0.5 - 1e-9);
  EXPECT_THROW(compare::added_mass_force(r), core::InvalidParameter);
}

// A window of 6 D (the paper's Delta x / D ~ 6) holds the blocks of the 6 D of travel after
// the skipped start, and no more: under a drag that creeps up along the run its mean is
// the creep's at the window's middle, below the whole run's.
TEST(SteadyForce, AWindowLengthHoldsThatMuchTravelAfterTheSkip) {
  model::Scene s;
  s.motion.speed = 0.5;
  s.record.block_steps = 20;
  const double creep = 0.2;
  const auto r = synthetic(s, 0.0, 1e-6, 5, creep);
  const double D = s.intruder.diameter, u = 0.5;
  compare::WindowOptions six;
  six.length = 6.0;
  const auto whole = compare::steady_force(r), first = compare::steady_force(r, six);
  EXPECT_NEAR(first.window_begin * u, 1.0 * D, 0.05 * D);
  EXPECT_NEAR(first.window_end * u, 7.0 * D, 0.05 * D);
  EXPECT_GT(whole.window_end, 2.0 * first.window_end);
  const double end = s.motion.end * s.container.length, travel = end - s.intruder.x0;
  EXPECT_NEAR(first.force.mean, steady_drag(u) * (1.0 + creep * 4.0 * D / travel), 1e-3 * steady_drag(u));
  EXPECT_LT(first.force.mean, whole.force.mean);
}

// The stationarity check at 2.58 sigma: rare false alarms on a stationary record, and the
// 5-8% creep that trial runs showed caught nearly always (300 seeds each).
TEST(SteadyForce, StationarityCheckRarelyFalseAlarmsAndCatchesACreep) {
  model::Scene s;
  s.motion.speed = 0.5;
  s.record.block_steps = 20;
  int false_alarms = 0, caught = 0;
  double spread_sum = 0.0, error_sum = 0.0;
  std::vector<double> means;
  for (int seed = 0; seed < 300; ++seed) {
    const auto f = compare::steady_force(synthetic(s, 0.0, 2e-4, 300 + seed));
    if (!f.stationarity.stationary) ++false_alarms;
    means.push_back(f.force.mean);
    error_sum += f.force.standard_error;
    // +6% along the run, with noise at the level of a whole run's error of ~0.5%.
    const auto g = compare::steady_force(synthetic(s, 0.0, 5e-5, 900 + seed, 0.06));
    if (!g.stationarity.stationary && g.stationarity.difference > 0) ++caught;
  }
  EXPECT_LT(false_alarms, 12);  // 1% expected: 3 of 300
  EXPECT_GT(caught, 270);
  // And the steady error bar is the scatter of the mean over seeds.
  double m = 0.0;
  for (double x : means) m += x / means.size();
  for (double x : means) spread_sum += (x - m) * (x - m) / (means.size() - 1);
  EXPECT_NEAR(error_sum / 300 / std::sqrt(spread_sum), 1.0, 0.1);
}

TEST(SteadyLaws, RecoversThePapersLawsFromPointsOnThem) {
  std::vector<compare::DragPoint> points;
  for (const double fr : {0.1, 0.2, 0.4}) points.push_back({fr, 1.0, 0.05});
  for (const double fr : {2.0, 3.0, 4.0, 5.0, 5.9}) points.push_back({fr, 3.2 * fr - 3.3, 0.2});
  for (const double fr : {8.0, 10.0, 14.0}) points.push_back({fr, 0.4 * fr * fr, 1.0});
  const auto laws = compare::fit_steady_laws(points);
  EXPECT_NEAR(laws.quasistatic, 1.0, 1e-12);
  EXPECT_NEAR(laws.inertial, 0.8, 1e-12);
  EXPECT_NEAR(laws.slope, 3.2, 1e-10);
  EXPECT_NEAR(laws.intercept, -3.3, 1e-10);
  EXPECT_NEAR(laws.crossover, std::sqrt(2.0 / 0.8), 1e-12);
  EXPECT_EQ(laws.linear_points, 5u);
  EXPECT_GT(laws.crossover_error, 0.0);
  // No point on the plateau: refused.
  std::vector<compare::DragPoint> no_plateau(points.begin() + 3, points.end());
  EXPECT_THROW(compare::fit_steady_laws(no_plateau), core::InvalidParameter);
  // Unless asked to fit what is there: the other regimes as before, the plateau NaN.
  compare::SteadyLawOptions partial;
  partial.require_all = false;
  const auto some = compare::fit_steady_laws(no_plateau, partial);
  EXPECT_TRUE(std::isnan(some.quasistatic));
  EXPECT_EQ(some.quasistatic_points, 0u);
  EXPECT_NEAR(some.inertial, 0.8, 1e-12);
  EXPECT_NEAR(some.slope, 3.2, 1e-10);
}

TEST(Fit, ThroughTheOriginWeightsAndScalesItsError) {
  const std::vector<double> x = {1, 2, 3, 4}, y = {2.1, 3.9, 6.2, 7.8}, e = {0.1, 0.1, 0.1, 0.1};
  const auto f = compare::fit_through_origin(x, y, e);
  // Unweighted through-origin slope: sum xy / sum x^2.
  EXPECT_NEAR(f.slope, (2.1 + 7.8 + 18.6 + 31.2) / 30.0, 1e-12);
  EXPECT_NEAR(f.half_width_95, 1.96 * f.standard_error, 1e-3 * f.standard_error);
  // The scatter exceeds the bars of 0.1: the error is scaled up by sqrt(chi^2 / 3).
  double chi2 = 0.0;
  for (int i = 0; i < 4; ++i) chi2 += std::pow((y[i] - f.slope * x[i]) / 0.1, 2);
  EXPECT_NEAR(f.chi2_per_dof, chi2 / 3.0, 1e-9);
  EXPECT_NEAR(f.standard_error, 0.1 / std::sqrt(30.0) * std::sqrt(chi2 / 3.0), 1e-12);
  EXPECT_NEAR(f.half_width_95_student, 3.182446305284263 * 0.1 / std::sqrt(30.0) * std::sqrt(chi2 / 3.0), 1e-9);  // t(0.975, 3)
  const std::vector<double> bad_error = {0.1, 0.0, 0.1, 0.1};
  EXPECT_THROW(compare::fit_through_origin(x, y, bad_error), core::InvalidParameter);
}

// ---- records on disk --------------------------------------------------------------------

fs::path write_run(const compare::ForceRecord& r, const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("addedmass_record_" + name + "_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "scene.toml") << model::format_scene(r.scene);
  std::ostringstream csv;
  csv << "# synthetic\ntime_s,x_m,speed_m_s,fx_N,fy_N,contacts,steps\n" << std::setprecision(17);
  for (const auto& b : r.blocks) csv << b.time << "," << b.x << "," << b.speed << "," << b.fx << "," << b.fy << "," << b.contacts << "," << b.steps << "\n";
  std::ofstream(dir / "forces.csv") << core::seal_text(csv.str());
  nlohmann::json j = {{"density_nominal", r.density_nominal}, {"density_measured", r.density_measured}, {"intruder_depth", r.depth},
                      {"time_step", r.time_step}, {"wall_seconds", 1.0}, {"grains", 100}};
  j["seal"] = core::text_checksum(j.dump(2));
  std::ofstream(dir / "summary.json") << j.dump(2);
  return dir;
}

TEST(Records, ReadBackFromDiskGiveTheSameAnswer) {
  const auto r = synthetic(ramp_scene(250.0), 0.8, 2e-4, 11);
  const fs::path dir = write_run(r, "roundtrip");
  const auto a = compare::added_mass_force(compare::read_force_record(dir));
  const auto b = compare::added_mass_force(r);
  EXPECT_NEAR(a.added_mass_force, b.added_mass_force, 1e-14);
  EXPECT_NEAR(a.added_mass_force_error, b.added_mass_force_error, 1e-14);
  fs::remove_all(dir);
}

void expect_refused(const fs::path& dir, const std::string& file) {
  try {
    compare::read_force_record(dir);
    ADD_FAILURE() << "accepted a broken record";
  } catch (const core::InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
}

TEST(Records, MissingOrCorruptedFilesAreRefusedNamingTheFile) {
  const auto r = synthetic(ramp_scene(250.0), 0.8, 2e-4, 11);
  fs::path dir = write_run(r, "missing");
  fs::remove(dir / "summary.json");
  expect_refused(dir, "summary.json");
  fs::remove_all(dir);

  dir = write_run(r, "badcsv");
  std::ofstream(dir / "forces.csv", std::ios::app) << "1.0,2.0,garbage\n";
  expect_refused(dir, "forces.csv");
  fs::remove_all(dir);

  dir = write_run(r, "badjson");
  std::ofstream(dir / "summary.json") << "{\"density_nominal\": 1000";
  expect_refused(dir, "summary.json");
  fs::remove_all(dir);

  dir = write_run(r, "nodensity");
  std::ofstream(dir / "summary.json") << "{\"time_step\": 1e-5}";
  expect_refused(dir, "summary.json");
  fs::remove_all(dir);

  // Seals: a record cut short, a number changed in either file, another seal version.
  const auto edit = [](const fs::path& file, const std::string& from, const std::string& to) {
    std::ifstream in(file);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    in.close();
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    std::ofstream(file) << text;
  };
  dir = write_run(r, "truncated");
  {
    const auto size = fs::file_size(dir / "forces.csv");
    fs::resize_file(dir / "forces.csv", size - 200);
  }
  expect_refused(dir, "forces.csv");
  fs::remove_all(dir);
  dir = write_run(r, "edited");
  edit(dir / "forces.csv", "\n0.", "\n1.");
  expect_refused(dir, "forces.csv");
  fs::remove_all(dir);
  dir = write_run(r, "editedjson");
  edit(dir / "summary.json", "\"grains\": 100", "\"grains\": 101");
  expect_refused(dir, "summary.json");
  fs::remove_all(dir);
  dir = write_run(r, "version");
  edit(dir / "forces.csv", "# addedmass-seal 1", "# addedmass-seal 2");
  expect_refused(dir, "forces.csv");
  fs::remove_all(dir);

  dir = write_run(r, "order");
  {
    std::ofstream(dir / "forces.csv") << core::seal_text("time_s,x_m,speed_m_s,fx_N,fy_N,contacts,steps\n0.2,0.1,1,-1,0,3,20\n0.1,0.1,1,-1,0,3,20\n");
  }
  expect_refused(dir, "forces.csv");
  fs::remove_all(dir);
}

}  // namespace

namespace {
TEST(Fit, CorrelatedFitReducesToTheWeightedOneForADiagonalCovariance) {
  const std::vector<double> x = {1, 2, 3, 4}, y = {2.1, 3.9, 6.2, 7.8}, e = {0.1, 0.2, 0.1, 0.3};
  std::vector<double> cov(16, 0.0);
  for (int i = 0; i < 4; ++i) cov[i * 4 + i] = e[i] * e[i];
  const auto a = compare::fit_through_origin(x, y, e);
  const auto b = compare::fit_through_origin_correlated(x, y, cov);
  EXPECT_NEAR(a.slope, b.slope, 1e-12);
  EXPECT_NEAR(a.standard_error, b.standard_error, 1e-12);
  EXPECT_NEAR(a.chi2_per_dof, b.chi2_per_dof, 1e-9);
  cov[1] = cov[4] = 1.0;  // |rho| > 1: not a covariance
  EXPECT_THROW(compare::fit_through_origin_correlated(x, y, cov), core::InvalidParameter);
}

// Two runs that share their start: the fit's variance is 1 / (x' C^-1 x) with the common
// (sigma_Si / 2)^2 off the diagonal; runs with different starts are independent.
TEST(AddedMass, SharedStartEntersTheFitAsACovariance) {
  compare::AddedMassMeasurement a, b;
  a.rho_v_gamma_nominal = a.rho_v_gamma_measured = 1.0;
  b.rho_v_gamma_nominal = b.rho_v_gamma_measured = 2.0;
  a.added_mass_force = 0.8;
  b.added_mass_force = 1.6;
  a.added_mass_force_error = 0.1;
  b.added_mass_force_error = 0.2;
  a.initial.force.mean = b.initial.force.mean = 0.5;
  a.initial.force.standard_error = b.initial.force.standard_error = 0.12;
  a.ramp_duration = 0.01;
  b.ramp_duration = 0.005;
  a.impulse.added_mass_force = 0.8;
  b.impulse.added_mass_force = 1.6;
  a.impulse.added_mass_force_error = 0.1;
  b.impulse.added_mass_force_error = 0.2;
  a.impulse.sensitivity_initial = -0.003;
  b.impulse.sensitivity_initial = -0.001;
  const std::vector<compare::AddedMassMeasurement> shared = {a, b};
  const double c = 0.25 * 0.12 * 0.12, det = 0.01 * 0.04 - c * c;
  // x' C^-1 x for x = (1, 2), C = [[0.01, c], [c, 0.04]].
  const double information = (1.0 * 0.04 - 2.0 * 1.0 * 2.0 * c + 4.0 * 0.01) / det;
  const auto fit = compare::fit_added_mass(shared);
  EXPECT_NEAR(fit.nominal.slope, 0.8, 1e-12);
  EXPECT_NEAR(fit.nominal.standard_error, 1.0 / std::sqrt(information), 1e-12);
  // The impulse's F_AM covaries through dJ/dF_Si / tau of each run: -0.3 and -0.2 here.
  const double ci = 0.3 * 0.2 * 0.12 * 0.12, det_i = 0.01 * 0.04 - ci * ci;
  EXPECT_NEAR(fit.impulse_nominal.slope, 0.8, 1e-12);
  EXPECT_NEAR(fit.impulse_nominal.standard_error, 1.0 / std::sqrt((0.04 - 4.0 * ci + 4.0 * 0.01) / det_i), 1e-12);
  b.initial.force.mean = 0.51;  // another start: independent
  const std::vector<compare::AddedMassMeasurement> apart = {a, b};
  EXPECT_NEAR(compare::fit_added_mass(apart).nominal.standard_error, 1.0 / std::sqrt(1.0 / 0.01 + 4.0 / 0.04), 1e-12);
}

// A Gamma sweep from one bed: every run has the same record up to the ramp, so the same
// F_Si. Over seeds of the shared start, the fit's interval still covers the planted C_AM
// about 95% of the time, because the fit knows the F_Si error is common.
TEST(AddedMass, RunsSharingTheirStartAreFittedWithTheirCommonError) {
  const double planted = 0.8;
  int covered = 0;
  const int repetitions = 1000;
  bool saw_shared = false;
  std::vector<double> slopes;
  double error_sum = 0.0;
  for (int rep = 0; rep < repetitions; ++rep) {
    std::vector<compare::AddedMassMeasurement> runs;
    compare::AddedMassMeasurement first;
    for (const double gamma : {62.5, 125.0, 250.0, 500.0}) {
      // A short noise correlation (~0.5 block) and a start of 40 ms of steady window (200
      // blocks, where the error bar is unbiased), so that the start's error is a good part
      // of F_AM's.
      model::Scene s = ramp_scene(gamma);
      s.motion.ramp_start = 0.055;
      auto a = compare::added_mass_force(synthetic(s, planted, 1e-3, 1000 * rep + static_cast<int>(gamma), 0.0, 0.9), {});
      if (runs.empty()) {
        first = a;
      } else {
        // The same start: F_Si of the first run, and F_AM shifted by the same amount.
        a.added_mass_force -= 0.5 * (first.initial.force.mean - a.initial.force.mean);
        a.initial = first.initial;
        saw_shared = true;
      }
      runs.push_back(a);
    }
    const auto fit = compare::fit_added_mass(runs);
    if (std::abs(fit.nominal.slope - planted) <= fit.nominal.half_width_95) ++covered;
    slopes.push_back(fit.nominal.slope);
    error_sum += fit.nominal.standard_error;
  }
  EXPECT_TRUE(saw_shared);
  // The fit's error is the scatter of its slope over seeds. (Before the scale factor it is
  // ~7% smaller, independent runs or not: the weights 1 / sigma^2 come from estimated
  // errors, and the mean of 1 / sigma^2 exceeds 1 / mean(sigma)^2.)
  double m = 0.0, v = 0.0;
  for (double x : slopes) m += x / slopes.size();
  for (double x : slopes) v += (x - m) * (x - m) / (slopes.size() - 1);
  EXPECT_NEAR(error_sum / repetitions / std::sqrt(v), 1.0, 0.05);
  const double coverage = static_cast<double>(covered) / repetitions;
  EXPECT_GT(coverage, 0.90);
  EXPECT_LE(coverage, 0.995);
}
}  // namespace

namespace {

TEST(RampForceModel, AddsTheAddedMassWithTheSignOfTheAcceleration) {
  // F_S linear in U between the steady forces at U = 1 and 2 m/s, written out, plus
  // C_AM rho V dU/dt: up on an accelerating ramp, down on a decelerating one.
  const double fi = 0.4, ff = 1.1, rho_v = 2e-4, cam = 0.9, gamma = 250.0, t_a = 0.05;
  for (const bool accelerating : {true, false}) {
    compare::AddedMassMeasurement m;
    m.initial.force.mean = accelerating ? fi : ff;
    m.final_.force.mean = accelerating ? ff : fi;
    model::MotionSpec motion;
    motion.program = model::Program::ramp;
    motion.initial_speed = accelerating ? 1.0 : 2.0;
    motion.final_speed = accelerating ? 2.0 : 1.0;
    motion.acceleration = gamma;
    motion.ramp_start = t_a;
    const double tau = 1.0 / gamma, mid = t_a + tau / 2;
    const double steady_mid = (fi + ff) / 2, added = cam * rho_v * gamma;
    EXPECT_NEAR(compare::ramp_force_model(m, motion, rho_v, cam, mid), steady_mid + (accelerating ? added : -added), 1e-15);
    EXPECT_NEAR(compare::ramp_force_model(m, motion, rho_v, cam, t_a - 1e-3), m.initial.force.mean, 1e-15);
    EXPECT_NEAR(compare::ramp_force_model(m, motion, rho_v, cam, t_a + tau + 1e-3), m.final_.force.mean, 1e-15);
  }
}

}  // namespace
