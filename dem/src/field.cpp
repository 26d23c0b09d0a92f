#include "addedmass/dem/field.hpp"

#include <algorithm>
#include <cmath>

#include "addedmass/core/error.hpp"

namespace addedmass::dem {

void sample_field(model::FieldSums& sums, const model::GrainState& g, double x, double y, double speed, long batch) {
  const model::FieldSpec& spec = sums.spec();
  core::require_positive_finite(speed, "speed");
  if (batch < 0 || batch >= spec.batches) throw core::InvalidParameter("batch", "out of range");
  const double r_max = spec.radius_max * sums.body_diameter(), r_min = 0.5 * sums.body_diameter();
  const double width = (r_max - r_min) / static_cast<double>(spec.rings);
  model::RingSums* rings = &sums.sums()[static_cast<std::size_t>(batch * spec.rings)];
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double dx = g.x[i] - x, dy = g.y[i] - y;
    if (spec.lower_half && dy >= 0.0) continue;
    const double r = std::hypot(dx, dy);
    if (!(r >= r_min && r < r_max)) continue;
    const double c = dx / r, s = dy / r;  // cos(theta), sin(theta)
    const double ux = g.vx[i] / speed, uy = g.vy[i] / speed;
    const double ur = ux * c + uy * s, ut = -ux * s + uy * c;
    model::RingSums& ring = rings[std::min(spec.rings - 1, static_cast<long>((r - r_min) / width))];
    ring.count += 1.0;
    ring.radial_cos += ur * c;
    ring.cos_squared += c * c;
    ring.azimuthal_sin += ut * s;
    ring.sin_squared += s * s;
  }
  ++sums.samples();
}

void sample_sphere_field(model::FieldSums& sums, const model::GrainState& g, double x, double y, double z, double period_z, double speed, long batch) {
  const model::FieldSpec& spec = sums.spec();
  core::require_positive_finite(speed, "speed");
  if (batch < 0 || batch >= spec.batches) throw core::InvalidParameter("batch", "out of range");
  if (g.z.size() != g.size()) throw core::InvalidParameter("grains", "a sphere's field needs the grains' z");
  const double r_max = spec.radius_max * sums.body_diameter(), r_min = 0.5 * sums.body_diameter();
  const double width = (r_max - r_min) / static_cast<double>(spec.rings);
  model::RingSums* rings = &sums.sums()[static_cast<std::size_t>(batch * spec.rings)];
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double dx = g.x[i] - x, dy = g.y[i] - y;
    double dz = g.z[i] - z;
    if (period_z > 0.0) dz -= period_z * std::round(dz / period_z);
    if (spec.lower_half && dy >= 0.0) continue;
    const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (!(r >= r_min && r < r_max)) continue;
    const double rho = std::hypot(dy, dz);                         // from the line of motion
    const double c = dx / r, s = rho / r;                          // cos(theta), sin(theta) >= 0
    const double ey = rho > 0.0 ? dy / rho : 0.0, ez = rho > 0.0 ? dz / rho : 0.0;
    const double ux = g.vx[i] / speed, uy = g.vy[i] / speed, uz = g.vz[i] / speed;
    const double ur = ux * c + (uy * ey + uz * ez) * s;            // u . e_r
    const double ut = -ux * s + (uy * ey + uz * ez) * c;           // u . e_theta
    model::RingSums& ring = rings[std::min(spec.rings - 1, static_cast<long>((r - r_min) / width))];
    ring.count += 1.0;
    ring.radial_cos += ur * c;
    ring.cos_squared += c * c;
    ring.azimuthal_sin += ut * s;
    ring.sin_squared += s * s;
  }
  ++sums.samples();
}

}  // namespace addedmass::dem
