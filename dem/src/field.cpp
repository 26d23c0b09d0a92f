#include "addedmass/dem/field.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "addedmass/core/error.hpp"

namespace addedmass::dem {

FieldSampler::FieldSampler(const FieldSpec& spec, double body_diameter) : spec_(spec), diameter_(body_diameter) {
  core::require_positive_finite(body_diameter, "intruder.diameter");
  sums_.assign(static_cast<std::size_t>(spec.rings * spec.batches), RingSums{});
}

double FieldSampler::ring_inner(long ring) const {
  return 0.5 + (spec_.radius_max - 0.5) * static_cast<double>(ring) / static_cast<double>(spec_.rings);
}
double FieldSampler::ring_outer(long ring) const { return ring_inner(ring + 1); }

void FieldSampler::add(const GrainState& g, double x, double y, double speed, long batch) {
  core::require_positive_finite(speed, "speed");
  if (batch < 0 || batch >= spec_.batches) throw core::InvalidParameter("batch", "out of range");
  const double r_max = spec_.radius_max * diameter_, r_min = 0.5 * diameter_;
  const double width = (r_max - r_min) / static_cast<double>(spec_.rings);
  RingSums* rings = &sums_[static_cast<std::size_t>(batch * spec_.rings)];
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double dx = g.x[i] - x, dy = g.y[i] - y;
    const double r = std::hypot(dx, dy);
    if (!(r >= r_min && r < r_max)) continue;
    const double c = dx / r, s = dy / r;  // cos(theta), sin(theta)
    const double ux = g.vx[i] / speed, uy = g.vy[i] / speed;
    const double ur = ux * c + uy * s, ut = -ux * s + uy * c;
    RingSums& ring = rings[std::min(spec_.rings - 1, static_cast<long>((r - r_min) / width))];
    ring.count += 1.0;
    ring.radial_cos += ur * c;
    ring.cos_squared += c * c;
    ring.azimuthal_sin += ut * s;
    ring.sin_squared += s * s;
  }
  ++samples_;
}

std::string FieldSampler::csv(const std::string& header) const {
  std::ostringstream o;
  o << header << std::setprecision(17) << "batch,ring,r_inner_over_D,r_outer_over_D,count,radial_cos,cos_squared,azimuthal_sin,sin_squared\n";
  for (long b = 0; b < spec_.batches; ++b)
    for (long k = 0; k < spec_.rings; ++k) {
      const RingSums& r = sums_[static_cast<std::size_t>(b * spec_.rings + k)];
      o << b << "," << k << "," << ring_inner(k) << "," << ring_outer(k) << "," << r.count << "," << r.radial_cos << "," << r.cos_squared << ","
        << r.azimuthal_sin << "," << r.sin_squared << "\n";
    }
  return o.str();
}

}  // namespace addedmass::dem
