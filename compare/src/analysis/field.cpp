#include "addedmass/compare/analysis/field.hpp"

#include <gsl/gsl_fit.h>

#include <algorithm>
#include <cmath>
#include <numbers>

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

// The rings' amplitudes pooled over batches [first_batch, last_batch), but for `left_out`.
Profile profile(const model::FieldSums& s, const model::FieldSpec& spec, long first_batch, long last_batch, double complete_radius,
                long left_out = -1) {
  Profile p;
  for (long k = 0; k < spec.rings; ++k) {
    if (s.ring_outer(k) > complete_radius) break;
    model::RingSums t;
    for (long b = first_batch; b < last_batch; ++b) {
      if (b == left_out) continue;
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

// ln A_r = a - (r/D - 1/2) / alpha over rings [first, end): alpha and exp(a).
std::pair<double, double> fit_decay(const Profile& p, std::size_t first, std::size_t end) {
  std::vector<double> x, y;
  for (std::size_t i = first; i < end && i < p.r.size(); ++i) {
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

// The angular rms of the divergence and of the shear rate of u/U = A_r cos e_r + A_theta
// sin e_theta (in U/D), summed over the fitted rings but their two ends, with the weight of their area (r dr):
// the returned pair is (sum r div^2/2, sum r gamma^2/2), over rings (first, end - 1). With e_rr = A_r' cos,
// e_thth = (A_r + A_theta)/r cos and 2 e_rth = (A_theta' - (A_r + A_theta)/r) sin,
//   div = A_r' + (A_r + A_theta)/r,  gamma^2 = (e_rr - e_thth)^2 + (2 e_rth)^2,
// the derivatives by central differences between neighbouring rings. Eq. (1)'s field has
// A_theta = -(r A_r)': no divergence.
std::pair<double, double> dilation_and_shear(const Profile& p, std::size_t first, std::size_t end) {
  double dilation = 0.0, shear = 0.0;
  end = std::min(end, p.r.size());
  for (std::size_t i = first + 1; i + 1 < end; ++i) {
    const double dr = p.r[i + 1] - p.r[i - 1], r = p.r[i];
    const double dar = (p.radial[i + 1] - p.radial[i - 1]) / dr, dat = (p.azimuthal[i + 1] - p.azimuthal[i - 1]) / dr;
    const double hoop = (p.radial[i] + p.azimuthal[i]) / r;
    const double div = dar + hoop, normal = dar - hoop, tangential = dat - hoop;
    dilation += r * 0.5 * div * div;
    shear += r * 0.5 * (normal * normal + tangential * tangential);
  }
  return {dilation, shear};
}

double dilation_ratio(const Profile& p, std::size_t first, std::size_t end) {
  const auto [dilation, shear] = dilation_and_shear(p, first, end);
  if (!(shear > 0.0)) throw InvalidParameter("field", "no shear over the fitted rings: no dilation-to-shear ratio");
  return std::sqrt(dilation / shear);
}

// The standard error of the mean of per-batch estimates (batch means); 0 for fewer than two.
double batch_error(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  double mean = 0, var = 0;
  for (double x : v) mean += x / static_cast<double>(v.size());
  for (double x : v) var += (x - mean) * (x - mean) / static_cast<double>(v.size() - 1);
  return std::sqrt(var / static_cast<double>(v.size()));
}

double table_cam(const Profile& p, double alpha, int dimension) {
  theory::FieldTable t;
  t.dimension = dimension;
  t.radius_over_diameter = p.r;
  t.radial = p.radial;
  t.azimuthal = p.azimuthal;
  t.tail = theory::FieldTable::Tail::exponential;
  t.tail_length_over_diameter = alpha;
  const auto field = theory::make_tabulated_field(t);
  return theory::integrate_cam(*field, theory::Method::automatic, {.relative_tolerance = 1e-8}).cam;
}

// The dilation-to-shear ratio over the fitted rings, jackknifed over batches: the noise of
// the rings' amplitudes adds to both rms values, a bias of order 1/samples that the
// jackknife removes, and its spread gives the error.
void dilation_of(const model::FieldSums& s, const model::FieldSpec& spec, double complete_radius, const Profile& pooled, MeasuredField& m) {
  if (m.fit_rings < 3) return;
  const std::size_t first = m.fit_first, end = m.fit_first + m.fit_rings;
  const double all = dilation_ratio(pooled, first, end);
  std::vector<double> left_out;
  for (long b = 0; b < spec.batches; ++b) {
    const Profile p = profile(s, spec, 0, spec.batches, complete_radius, b);
    if (p.r.size() != pooled.r.size()) continue;
    left_out.push_back(dilation_ratio(p, first, end));
  }
  const double k = static_cast<double>(left_out.size());
  if (k < 2) return;
  double mean = 0.0, var = 0.0;
  for (double v : left_out) mean += v / k;
  for (double v : left_out) var += (v - mean) * (v - mean);
  m.dilation_to_shear = k * all - (k - 1.0) * mean;
  m.dilation_to_shear_error = std::sqrt((k - 1.0) / k * var);
}

}  // namespace

MeasuredField analyse_field(const model::FieldSums& s, const model::FieldSpec& spec, double complete_radius, double first_layer, int dimension) {
  if (dimension != 2 && dimension != 3) throw InvalidParameter("dimension", "must be 2 (a disk or a cylinder) or 3 (a sphere)");
  MeasuredField m;
  m.dimension = dimension;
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
  // The fitted range: the near field, from the intruder (past its first layer of grains,
  // r - R >= first_layer) out to where A_r has fallen by a factor e from the first fitted
  // ring (one decay length), and no further than the noise allows. The first layer slides
  // along the intruder's surface, held by contact: where D is a few d its grains move at
  // ~U and the next layer at a third of it, a step at the body's boundary that an e-fold
  // measured from it would take for the decay. In the DEM the decay slows further out (the
  // bed is confined; the heap ahead and the free surface take up the displaced grains), and
  // a fit over every ring would describe that tail, not the decay the model means.
  std::size_t first_ring = 0;
  while (first_ring + 3 < m.rings.size() && m.rings[first_ring].r_over_D - 0.5 < first_layer) ++first_ring;
  std::size_t n = first_ring;
  const double first = m.rings[first_ring].radial;
  while (n < m.rings.size() && m.rings[n].radial >= first / std::numbers::e && m.rings[n].radial > 3.0 * m.rings[n].radial_error) ++n;
  n = std::max<std::size_t>(n, first_ring + 3);
  m.fit_first = first_ring;
  m.fit_rings = n - first_ring;
  const auto [alpha, amplitude] = fit_decay(pooled, first_ring, n);
  m.alpha = alpha;
  m.amplitude = amplitude;
  m.cam_eq1 = theory::cam_exponential(alpha, dimension);
  m.cam_table = table_cam(pooled, alpha, dimension);
  // Errors: the same estimates per batch, their scatter over batches (batch means).
  std::vector<double> alphas, tables;
  for (const auto& p : batch) {
    if (p.r.size() != pooled.r.size()) continue;  // a batch with an empty ring: skipped
    try {
      const double a = fit_decay(p, first_ring, n).first;
      alphas.push_back(a);
      tables.push_back(table_cam(p, a, dimension));
    } catch (const InvalidParameter&) {
    }
  }
  if (alphas.size() < 2) throw InvalidParameter("field", "fewer than two batches give a decay length: sample longer or in fewer batches");
  m.alpha_error = batch_error(alphas);
  m.cam_eq1_error = std::abs(dimension == 3 ? theory::cam_sphere_derivative(alpha) : theory::cam_cylinder_derivative(alpha)) * m.alpha_error;
  m.cam_table_error = batch_error(tables);
  // (The dilation's formulas are the plane field's.)
  if (dimension == 2) dilation_of(s, spec, complete_radius, pooled, m);
  return m;
}

DecayLengthLaw fit_decay_length_law(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& e) {
  if (x.size() != y.size() || x.size() != e.size()) throw InvalidParameter("field", "sizes, decay lengths and errors of unequal length");
  if (x.size() < 3) throw InvalidParameter("field", "fewer than three sizes to fit lambda = a D + b d");
  std::vector<double> w;
  for (double err : e) {
    if (!(err > 0.0) || !std::isfinite(err)) throw InvalidParameter("field", "a decay length's error is not positive");
    w.push_back(1.0 / (err * err));
  }
  DecayLengthLaw law;
  double c00 = 0, c01 = 0, c11 = 0;
  gsl_fit_wlinear(x.data(), 1, w.data(), 1, y.data(), 1, x.size(), &law.a, &law.b, &c00, &c01, &c11, &law.chi2);
  law.points = static_cast<long>(x.size());
  const double scale = std::max(1.0, law.chi2 / static_cast<double>(x.size() - 2));
  law.a_error = std::sqrt(c00 * scale);
  law.b_error = std::sqrt(c11 * scale);
  law.covariance = c01 * scale;
  return law;
}

MeasuredField read_measured_field(const fs::path& dir) {
  const ForceRecord record = read_force_record(dir);
  const model::Scene& scene = record.scene;
  if (!scene.field.enabled()) throw InvalidParameter((dir / "scene.toml").string(), "the run sampled no field ([field] sample_every = 0)");
  const model::FieldSums s = model::read_field_sums(dir / "field.csv", scene);
  if (!(record.height > 0.0)) throw InvalidParameter((dir / "summary.json").string(), "no intruder_y0");
  // Sampled below the intruder only, a half-ring stays whole down to the floor.
  const double complete = (scene.field.lower_half ? record.height : std::min(record.depth, record.height)) / scene.intruder.diameter;
  const int dimension = scene.dimension == 3 && scene.intruder.shape != "cylinder" ? 3 : 2;
  return analyse_field(s, scene.field, complete, scene.grains.diameter / scene.intruder.diameter, dimension);
}

}  // namespace addedmass::compare
