#include "addedmass/dem/field.hpp"

#include <algorithm>
#include <cmath>

#include "addedmass/core/error.hpp"

namespace addedmass::dem {

namespace {

// One batch's rings of a sample, from the intruder's surface to radius_max D: a grain at r
// with the cosine and sine of its angle and its radial and azimuthal speeds (in U) joins
// its ring's sums.
class Rings {
 public:
  Rings(model::FieldSums& sums, double speed, long batch) : spec_(sums.spec()) {
    core::require_positive_finite(speed, "speed");
    if (batch < 0 || batch >= spec_.batches) throw core::InvalidParameter("batch", "out of range");
    r_min_ = 0.5 * sums.body_diameter();
    r_max_ = spec_.radius_max * sums.body_diameter();
    width_ = (r_max_ - r_min_) / static_cast<double>(spec_.rings);
    rings_ = &sums.sums()[static_cast<std::size_t>(batch * spec_.rings)];
  }
  bool holds(double r) const { return r >= r_min_ && r < r_max_; }
  bool lower_half_only() const { return spec_.lower_half; }
  void add(double r, double c, double s, double ur, double ut) {
    model::RingSums& ring = rings_[std::min(spec_.rings - 1, static_cast<long>((r - r_min_) / width_))];
    ring.count += 1.0;
    ring.radial_cos += ur * c;
    ring.cos_squared += c * c;
    ring.azimuthal_sin += ut * s;
    ring.sin_squared += s * s;
  }

 private:
  const model::FieldSpec& spec_;
  double r_min_ = 0.0, r_max_ = 0.0, width_ = 0.0;
  model::RingSums* rings_ = nullptr;
};

}  // namespace

void sample_field(model::FieldSums& sums, const model::GrainState& g, double x, double y, double speed, long batch) {
  Rings rings(sums, speed, batch);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double dx = g.x[i] - x, dy = g.y[i] - y;
    if (rings.lower_half_only() && dy >= 0.0) continue;
    const double r = std::hypot(dx, dy);
    if (!rings.holds(r)) continue;
    const double c = dx / r, s = dy / r;  // cos(theta), sin(theta)
    const double ux = g.vx[i] / speed, uy = g.vy[i] / speed;
    rings.add(r, c, s, ux * c + uy * s, -ux * s + uy * c);
  }
  ++sums.samples();
}

void sample_sphere_field(model::FieldSums& sums, const model::GrainState& g, double x, double y, double z, double period_z, double speed, long batch) {
  Rings rings(sums, speed, batch);
  if (g.z.size() != g.size()) throw core::InvalidParameter("grains", "a sphere's field needs the grains' z");
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double dx = g.x[i] - x, dy = g.y[i] - y;
    double dz = g.z[i] - z;
    if (period_z > 0.0) dz -= period_z * std::round(dz / period_z);
    if (rings.lower_half_only() && dy >= 0.0) continue;
    const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (!rings.holds(r)) continue;
    const double rho = std::hypot(dy, dz);  // from the line of motion
    const double c = dx / r, s = rho / r;   // cos(theta), sin(theta) >= 0
    const double ey = rho > 0.0 ? dy / rho : 0.0, ez = rho > 0.0 ? dz / rho : 0.0;
    const double ux = g.vx[i] / speed, across = (g.vy[i] * ey + g.vz[i] * ez) / speed;  // along x, and away from the line
    rings.add(r, c, s, ux * c + across * s, -ux * s + across * c);  // u . e_r, u . e_theta
  }
  ++sums.samples();
}

}  // namespace addedmass::dem
