#include "addedmass/theory/closed_form.hpp"

#include <cmath>

#include "addedmass/core/error.hpp"
#include "addedmass/core/format.hpp"

namespace addedmass::theory {

double cam_exponential(double alpha, int dimension) {
  core::require_positive_finite(alpha, "alpha");
  core::require_dimension(dimension);
  const double cam = dimension == 2 ? cam_cylinder(alpha) : cam_sphere(alpha);
  if (!std::isfinite(cam))
    throw core::InvalidParameter("alpha", "C_AM overflows a double at alpha = " + core::shortest(alpha));
  return cam;
}

double SizeRatioLaw::alpha(double grain_over_body_diameter) const {
  core::require_nonnegative_finite(grain_over_body_diameter, "d-over-D");
  const double value = alpha0 + alpha1 * grain_over_body_diameter;
  if (!std::isfinite(value) || value <= 0.0)
    throw core::InvalidParameter("d-over-D", "the size-ratio law gives alpha <= 0");
  return value;
}

double SizeRatioLaw::grain_over_body_diameter(double alpha) const {
  return (alpha - alpha0) / alpha1;
}

}  // namespace addedmass::theory
