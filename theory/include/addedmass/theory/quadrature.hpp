#pragma once
// C_AM of any velocity field by numerical quadrature:
//
//   C_AM = (1/V) * integral over the outside of the body of |u/U|^2
//        = q * integral_0^inf [A_r^2 + (dim - 1) A_theta^2] (1 + q t)^(dim-1) dt,
//
// after the angular integral (pi in 2D, 4 pi / 3 in 3D) and t = (r - R) / l, q = l / R.
#include <string>
#include <string_view>
#include <vector>

#include "addedmass/theory/velocity_field.hpp"

namespace addedmass::theory {

enum class Method {
  gauss_laguerre,       // generalized Gauss-Laguerre, weight exp(-2t), nodes doubled
  gsl_qag,              // GSL QAG (61-point Gauss-Kronrod) after t = x / (1 - x)
  gsl_qagiu,            // GSL QAGIU (15-point Gauss-Kronrod on t = (1 - x) / x)
  boost_gauss_kronrod,  // Boost.Math adaptive 61-point Gauss-Kronrod
  boost_exp_sinh,       // Boost.Math exp-sinh (tanh-sinh on the finite parts)
  automatic,            // the fastest method that is reliable for the field at hand
};

std::string_view method_name(Method method);
// Throws core::InvalidParameter("method", ...) for an unknown name.
Method parse_method(std::string_view name);
std::vector<Method> all_methods();  // every method but automatic

struct QuadratureOptions {
  double relative_tolerance = 1e-10;
  // Measuring the run time costs two clock reads (~50 ns here): comparable to a 2-node
  // rule, so it can be switched off where the quadrature itself is timed.
  bool measure_time = true;
  // A cap on integrand evaluations; the quadrature fails beyond it.
  long max_evaluations = 1'000'000;
};

struct QuadratureResult {
  double cam = 0.0;
  // An estimate of |cam - exact|: the method's own estimate plus the rounding error of the
  // sum. A result is accepted only if error_estimate <= tolerance * |cam|.
  double error_estimate = 0.0;
  long evaluations = 0;
  double seconds = 0.0;  // 0 when measure_time is off
  Method method = Method::automatic;  // the method that ran (resolved for automatic)
  bool converged = false;
  std::string message;  // why it failed, when it did
};

// Never throws for a failure to converge (converged = false and a message instead);
// throws InvalidParameter for a bad tolerance.
QuadratureResult integrate_cam(const VelocityField& field, Method method,
                               const QuadratureOptions& options = {});

// The same integral for the exponential field as a naive code would write it: in the raw
// radius, x = r/R on [1, inf), with the field evaluated from r - R. Kept so that the report
// can show what the scale-free variable buys (the rounding of r - R when lambda << R, and
// rules that miss a field living in a sliver or far out). Not for use.
QuadratureResult integrate_cam_raw_radius(double alpha, int dimension, Method method,
                                          const QuadratureOptions& options = {});

// The integrand above, in t (exposed for tests and for the report).
double cam_integrand(const VelocityField& field, double t);

}  // namespace addedmass::theory
