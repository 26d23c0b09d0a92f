#include "addedmass/theory/inverse.hpp"

#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "addedmass/core/error.hpp"

namespace addedmass::theory {
namespace {

double cam_of(double alpha, int dimension) {
  return dimension == 2 ? cam_cylinder(alpha) : cam_sphere(alpha);
}

// Root of f on [lo, hi] (f(lo), f(hi) of opposite signs) to full precision.
template <class F>
double bracketed_root(F f, double lo, double hi) {
  const double f_lo = f(lo);
  const double f_hi = f(hi);
  if (f_lo == 0.0) return lo;
  if (f_hi == 0.0) return hi;
  std::uintmax_t iterations = 200;
  const auto [a, b] = boost::math::tools::toms748_solve(
      f, lo, hi, f_lo, f_hi, boost::math::tools::eps_tolerance<double>(52), iterations);
  if (iterations >= 200) throw std::runtime_error("inverse of C_AM: root finder did not converge");
  // Of the two ends of the final bracket, the one with the smaller residual.
  return std::abs(f(a)) <= std::abs(f(b)) ? a : b;
}

// A root of C(alpha) = cam on one branch, [lo, hi] spanning up to hundreds of decades.
// In u = log(alpha) each branch is nearly linear (C ~ 1/(4a) or (3/2) a^2), so the
// bracketing solver converges in a few steps; exp(u) then carries |u| ulp of error, which
// Newton steps in alpha itself remove (near the root the residual is rounding noise, so
// a bracketing polish can stall; Newton from this close converges in one or two steps).
template <class F, class G>
double branch_root(F residual, G derivative, double lo, double hi) {
  const auto in_log = [&](double u) { return residual(std::exp(u)); };
  double a = std::exp(bracketed_root(in_log, std::log(lo), std::log(hi)));
  // Newton in log(alpha): derivative(a) is a dC/da, finite where dC/da overflows (a ~ 1e-300).
  for (int step = 0; step < 3; ++step) {
    const double slope = derivative(a);
    if (slope == 0.0 || !std::isfinite(slope)) break;
    const double next = a * (1.0 - residual(a) / slope);
    if (!(next >= lo && next <= hi)) break;
    a = next;
  }
  // The best of a and its neighbours.
  double best = a;
  for (double candidate : {std::nextafter(a, 0.0), std::nextafter(a, hi)})
    if (std::abs(residual(candidate)) < std::abs(residual(best))) best = candidate;
  return best;
}

}  // namespace

CamMinimum cam_minimum(int dimension) {
  core::require_dimension(dimension);
  // C_AM' is increasing on alpha > 0 and changes sign inside [0.1, 1] in both dimensions.
  const auto derivative = [dimension](double a) {
    return dimension == 2 ? cam_cylinder_derivative(a) : cam_sphere_derivative(a);
  };
  const double alpha = bracketed_root(derivative, 0.1, 1.0);
  return {alpha, cam_of(alpha, dimension)};
}

std::vector<InverseSolution> invert_cam(double cam, int dimension, const SizeRatioLaw& law) {
  core::require_positive_finite(cam, "cam");
  core::require_dimension(dimension);
  const CamMinimum minimum = cam_minimum(dimension);
  const auto residual = [&](double a) { return cam_of(a, dimension) - cam; };
  const auto solution = [&](double alpha, bool small_branch) {
    return InverseSolution{alpha, law.grain_over_body_diameter(alpha), small_branch};
  };

  const double at_minimum = residual(minimum.alpha);
  if (at_minimum > 0.0) {
    std::ostringstream out;
    out.precision(10);
    out << "C_AM = " << cam << " is below the minimum " << minimum.cam << " of the "
        << (dimension == 2 ? "2D" : "3D") << " exponential-field curve (at alpha = "
        << minimum.alpha << "): no decay length gives it";
    throw core::NoSolution(out.str());
  }
  if (at_minimum == 0.0) return {solution(minimum.alpha, false)};

  // Brackets from the dominant terms: C >= 1/(4a) - 1/4 and C >= (3/2) a^2 - 1/4 in 2D,
  // C >= 1/(8a) - 1/2 and C >= 3 a^3 - 1/2 in 3D. Asking for 2C + 1 leaves a margin that
  // rounding cannot eat (at C = 1e300 a "+1" alone would vanish).
  const double target = std::min(2.0 * cam + 1.0, std::numeric_limits<double>::max());
  const double lo = dimension == 2 ? 0.25 / target : 0.125 / target;
  const double hi = std::max(2.0 * minimum.alpha, dimension == 2 ? std::sqrt(target / 1.5)
                                                                 : std::cbrt(target / 3.0));
  // a dC/da, expanded so that no term overflows before the result.
  const auto slope = [dimension](double a) {
    return dimension == 2 ? (1.5 * a * (1.0 + 2.0 * a)) - 0.25 / a
                          : (1.5 * a * (1.0 + a * (4.0 + 6.0 * a))) - 0.125 / a;
  };
  return {solution(branch_root(residual, slope, lo, minimum.alpha), true),
          solution(branch_root(residual, slope, minimum.alpha, hi), false)};
}

}  // namespace addedmass::theory
