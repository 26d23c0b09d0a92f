#include "addedmass/compare/analysis/field.hpp"

#include <iterator>
#include <sstream>

#include "addedmass/core/binary.hpp"

#include <gsl/gsl_fit.h>

#include <cmath>
#include <numbers>
#include <fstream>
#include <sstream>

#include "addedmass/compare/analysis/estimators.hpp"
#include "addedmass/compare/analysis/statistics.hpp"
#include "addedmass/model/scene.hpp"
#include "addedmass/theory/closed_form.hpp"
#include "addedmass/core/error.hpp"
#include "addedmass/theory/quadrature.hpp"
#include "addedmass/theory/velocity_field.hpp"

namespace addedmass::compare {
namespace fs = std::filesystem;
using core::InvalidParameter;

namespace {

struct Profile {
  std::vector<double> r, radial, azimuthal, count;
};

Profile profile(const model::FieldSums& s, const model::FieldSpec& spec, long first_batch, long last_batch, double complete_radius) {
  Profile p;
  for (long k = 0; k < spec.rings; ++k) {
    if (s.ring_outer(k) > complete_radius) break;
    model::RingSums t;
    for (long b = first_batch; b < last_batch; ++b) {
      const auto& r = s.sums()[static_cast<std::size_t>(b * spec.rings + k)];
      t.count += r.count;
      t.radial_cos += r.radial_cos;
      t.cos_squared += r.cos_squared;
      t.azimuthal_sin += r.azimuthal_sin;
      t.sin_squared += r.sin_squared;
    }
    if (t.count < 10 || t.cos_squared <= 0 || t.sin_squared <= 0) continue;
    p.r.push_back(0.5 * (s.ring_inner(k) + s.ring_outer(k)));
    p.radial.push_back(t.radial_cos / t.cos_squared);
    p.azimuthal.push_back(t.azimuthal_sin / t.sin_squared);
    p.count.push_back(t.count);
  }
  return p;
}

// ln A_r = a - (r/D - 1/2) / alpha over rings [0, n): alpha and exp(a).
std::pair<double, double> fit_decay(const Profile& p, std::size_t n) {
  std::vector<double> x, y;
  for (std::size_t i = 0; i < n && i < p.r.size(); ++i) {
    if (!(p.radial[i] > 0.0)) continue;
    x.push_back(p.r[i] - 0.5);
    y.push_back(std::log(p.radial[i]));
  }
  if (x.size() < 3) throw InvalidParameter("field", "fewer than three rings with A_r > 0 to fit the decay length");
  double c0 = 0, c1 = 0, cov00 = 0, cov01 = 0, cov11 = 0, sumsq = 0;
  gsl_fit_linear(x.data(), 1, y.data(), 1, x.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
  if (!(c1 < 0.0)) throw InvalidParameter("field", "A_r does not decay with r: no decay length");
  return {-1.0 / c1, std::exp(c0)};
}

// The standard error of the mean of per-batch estimates (batch means); 0 for fewer than two.
double batch_error(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  double mean = 0, var = 0;
  for (double x : v) mean += x / static_cast<double>(v.size());
  for (double x : v) var += (x - mean) * (x - mean) / static_cast<double>(v.size() - 1);
  return std::sqrt(var / static_cast<double>(v.size()));
}

double table_cam(const Profile& p, double alpha) {
  theory::FieldTable t;
  t.dimension = 2;
  t.radius_over_diameter = p.r;
  t.radial = p.radial;
  t.azimuthal = p.azimuthal;
  t.tail = theory::FieldTable::Tail::exponential;
  t.tail_length_over_diameter = alpha;
  const auto field = theory::make_tabulated_field(t);
  return theory::integrate_cam(*field, theory::Method::automatic, {.relative_tolerance = 1e-8}).cam;
}

}  // namespace

MeasuredField analyse_field(const model::FieldSums& s, const model::FieldSpec& spec, double complete_radius) {
  MeasuredField m;
  m.batches = spec.batches;
  m.complete_radius = std::min(complete_radius, spec.radius_max);
  const Profile pooled = profile(s, spec, 0, spec.batches, complete_radius);
  if (pooled.r.size() < 4) throw InvalidParameter("field", "fewer than four rings hold grains");
  // Per-batch profiles on the same rings, for the error bars.
  std::vector<Profile> batch;
  for (long b = 0; b < spec.batches; ++b) batch.push_back(profile(s, spec, b, b + 1, complete_radius));
  for (std::size_t i = 0; i < pooled.r.size(); ++i) {
    RingAmplitude a;
    a.r_over_D = pooled.r[i];
    a.radial = pooled.radial[i];
    a.azimuthal = pooled.azimuthal[i];
    a.count = pooled.count[i];
    m.samples += a.count;
    std::vector<double> ar, at;
    for (const auto& p : batch)
      for (std::size_t j = 0; j < p.r.size(); ++j)
        if (p.r[j] == pooled.r[i]) {
          ar.push_back(p.radial[j]);
          at.push_back(p.azimuthal[j]);
        }
    a.radial_error = batch_error(ar);
    a.azimuthal_error = batch_error(at);
    m.rings.push_back(a);
  }
  // The fitted range: the near field, from the intruder out to where A_r has fallen by a
  // factor e from its first ring (one decay length), and no further than the noise allows.
  // In the DEM the decay slows further out (the bed is confined; the heap ahead and the free
  // surface take up the displaced grains), and a fit over every ring would describe that
  // tail, not the decay the model means.
  std::size_t n = 0;
  const double first = m.rings.front().radial;
  while (n < m.rings.size() && m.rings[n].radial >= first / std::numbers::e && m.rings[n].radial > 3.0 * m.rings[n].radial_error) ++n;
  n = std::max<std::size_t>(n, 3);
  m.fit_rings = n;
  const auto [alpha, amplitude] = fit_decay(pooled, n);
  m.alpha = alpha;
  m.amplitude = amplitude;
  m.cam_eq1 = theory::cam_exponential(alpha, 2);
  m.cam_table = table_cam(pooled, alpha);
  // Errors: the same estimates per batch, their scatter over batches (batch means).
  std::vector<double> alphas, tables;
  for (const auto& p : batch) {
    if (p.r.size() != pooled.r.size()) continue;  // a batch with an empty ring: skipped
    try {
      const double a = fit_decay(p, n).first;
      alphas.push_back(a);
      tables.push_back(table_cam(p, a));
    } catch (const InvalidParameter&) {
    }
  }
  if (alphas.size() < 2) throw InvalidParameter("field", "fewer than two batches give a decay length: sample longer or in fewer batches");
  m.alpha_error = batch_error(alphas);
  m.cam_eq1_error = std::abs(theory::cam_cylinder_derivative(alpha)) * m.alpha_error;
  m.cam_table_error = batch_error(tables);
  return m;
}

MeasuredField read_measured_field(const fs::path& dir) {
  const ForceRecord record = read_force_record(dir);
  const model::Scene& scene = record.scene;
  if (!scene.field.enabled()) throw InvalidParameter((dir / "scene.toml").string(), "the run sampled no field ([field] sample_every = 0)");
  const model::FieldSums s = model::read_field_sums(dir / "field.csv", scene);
  if (!(record.height > 0.0)) throw InvalidParameter((dir / "summary.json").string(), "no intruder_y0");
  const double complete = std::min(record.depth, record.height) / scene.intruder.diameter;
  return analyse_field(s, scene.field, complete);
}

}  // namespace addedmass::compare
