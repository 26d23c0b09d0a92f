#include "addedmass/core/enum_names.hpp"
#include "addedmass/theory/quadrature.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <array>
#include <boost/math/quadrature/exp_sinh.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/quadrature/tanh_sinh.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>

#include "addedmass/core/error.hpp"
#include "addedmass/core/format.hpp"

namespace addedmass::theory {

namespace {
constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// GSL refuses a relative tolerance below 50 machine epsilons (GSL_EBADTOL).
constexpr double kGslTolerance = 50.0 * kEpsilon;
constexpr std::size_t kGslSubintervals = 1000;
}  // namespace

namespace {
constexpr core::EnumNames<Method, 6> kMethodNames{"method",
                                                 {{{Method::gauss_laguerre, "gauss-laguerre"},
                                                   {Method::gsl_qag, "gsl-qag"},
                                                   {Method::gsl_qagiu, "gsl-qagiu"},
                                                   {Method::boost_gauss_kronrod, "boost-gauss-kronrod"},
                                                   {Method::boost_exp_sinh, "boost-exp-sinh"},
                                                   {Method::automatic, "auto"}}}};
}  // namespace

std::string_view method_name(Method method) { return kMethodNames.name(method); }

std::vector<Method> all_methods() {
  return {Method::gauss_laguerre, Method::gsl_qag, Method::gsl_qagiu, Method::boost_gauss_kronrod,
          Method::boost_exp_sinh};
}

Method parse_method(std::string_view name) { return kMethodNames.parse(name); }

double cam_integrand(const VelocityField& field, double t) {
  if (!(t < kInfinity)) return 0.0;
  const RadialAmplitudes a = field.amplitudes(t);
  const int dim = field.dimension();
  const double energy = a.radial * a.radial + (dim - 1) * a.azimuthal * a.azimuthal;
  if (energy == 0.0) return 0.0;  // far out, where the weight below may overflow
  const double q = field.length_over_radius();
  const double stretch = 1.0 + q * t;  // r / R
  return q * energy * (dim == 2 ? stretch : stretch * stretch);
}

namespace {

// ---- piecewise driver ----------------------------------------------------------------

struct Piece {
  double value = 0.0;
  double error = 0.0;
  bool ok = true;
  std::string message;
};

// The integrand, counting its evaluations.
class CountedIntegrand {
 public:
  explicit CountedIntegrand(const VelocityField& field) : field_(field) {}
  double operator()(double t) const {
    ++count_;
    return cam_integrand(field_, t);
  }
  long count() const { return count_; }

 private:
  const VelocityField& field_;
  mutable long count_ = 0;
};

// A method integrates finite pieces [a, b] and the tail [a, inf), each to relative
// tolerance tol; since the integrand is >= 0, the sum then meets it too.
class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual Piece finite(const CountedIntegrand& f, double a, double b, double tol) const = 0;
  virtual Piece tail(const CountedIntegrand& f, double a, double tol) const = 0;
};

Piece failed(std::string message) {
  Piece p;
  p.ok = false;
  p.message = std::move(message);
  return p;
}

// ---- GSL -------------------------------------------------------------------------------

template <class F>
double gsl_trampoline(double x, void* params) {
  return (*static_cast<const F*>(params))(x);
}

template <class F>
gsl_function as_gsl_function(const F& f) {
  gsl_function g;
  g.function = &gsl_trampoline<F>;
  g.params = const_cast<void*>(static_cast<const void*>(&f));
  return g;
}

struct WorkspaceDeleter {
  void operator()(gsl_integration_workspace* w) const { gsl_integration_workspace_free(w); }
};

// GSL's default error handler aborts the process; turn it off once, so that every status
// comes back as a return value and is reported as a failed quadrature.
void quiet_gsl() {
  static std::once_flag once;
  std::call_once(once, [] { gsl_set_error_handler_off(); });
}

template <class Call>
Piece run_gsl(double tol, Call call) {
  if (tol < kGslTolerance)
    return failed("GSL refuses a relative tolerance below 50 epsilon (1.1e-14)");
  quiet_gsl();
  std::unique_ptr<gsl_integration_workspace, WorkspaceDeleter> w(
      gsl_integration_workspace_alloc(kGslSubintervals));
  Piece p;
  const int status = call(w.get(), &p.value, &p.error);
  if (status != GSL_SUCCESS) {
    p.ok = false;
    p.message = std::string("GSL: ") + gsl_strerror(status);
  }
  return p;
}

class GslQag final : public Integrator {
 public:
  Piece finite(const CountedIntegrand& f, double a, double b, double tol) const override {
    gsl_function g = as_gsl_function(f);
    return run_gsl(tol, [&](gsl_integration_workspace* w, double* v, double* e) {
      return gsl_integration_qag(&g, a, b, 0.0, tol, kGslSubintervals, GSL_INTEG_GAUSS61, w, v, e);
    });
  }
  // t = a + x / (1 - x) maps [0, 1) onto [a, inf); dt = dx / (1 - x)^2.
  Piece tail(const CountedIntegrand& f, double a, double tol) const override {
    const auto mapped = [&](double x) {
      const double s = 1.0 - x;
      return f(a + x / s) / (s * s);
    };
    gsl_function g = as_gsl_function(mapped);
    return run_gsl(tol, [&](gsl_integration_workspace* w, double* v, double* e) {
      return gsl_integration_qag(&g, 0.0, 1.0, 0.0, tol, kGslSubintervals, GSL_INTEG_GAUSS61, w, v, e);
    });
  }
};

class GslQagiu final : public Integrator {
 public:
  Piece finite(const CountedIntegrand& f, double a, double b, double tol) const override {
    gsl_function g = as_gsl_function(f);
    return run_gsl(tol, [&](gsl_integration_workspace* w, double* v, double* e) {
      return gsl_integration_qags(&g, a, b, 0.0, tol, kGslSubintervals, w, v, e);
    });
  }
  Piece tail(const CountedIntegrand& f, double a, double tol) const override {
    gsl_function g = as_gsl_function(f);
    return run_gsl(tol, [&](gsl_integration_workspace* w, double* v, double* e) {
      return gsl_integration_qagiu(&g, a, 0.0, tol, kGslSubintervals, w, v, e);
    });
  }
};

// ---- Boost.Math ------------------------------------------------------------------------

// Boost's rules take the integrand by value; the counter must stay shared.
auto ref(const CountedIntegrand& f) {
  return [&f](double t) { return f(t); };
}

template <class Call>
Piece run_boost(Call call) {
  Piece p;
  try {
    p.value = call(&p.error);
  } catch (const std::exception& e) {
    return failed(std::string("Boost.Math: ") + e.what());
  }
  if (!std::isfinite(p.value)) return failed("Boost.Math: non-finite result");
  return p;
}

class BoostGaussKronrod final : public Integrator {
 public:
  static constexpr unsigned kMaxDepth = 15;
  Piece finite(const CountedIntegrand& f, double a, double b, double tol) const override {
    return run_boost([&](double* error) {
      return boost::math::quadrature::gauss_kronrod<double, 61>::integrate(ref(f), a, b, kMaxDepth, tol, error);
    });
  }
  Piece tail(const CountedIntegrand& f, double a, double tol) const override {
    return run_boost([&](double* error) {
      return boost::math::quadrature::gauss_kronrod<double, 61>::integrate(ref(f), a, kInfinity, kMaxDepth, tol, error);
    });
  }
};

class BoostExpSinh final : public Integrator {
 public:
  Piece finite(const CountedIntegrand& f, double a, double b, double tol) const override {
    // Non-const: Boost 1.74 defines integrate() without the const it declares.
    static boost::math::quadrature::tanh_sinh<double> rule;
    const auto g = [&f](double t) { return f(t); };  // by reference: the rule copies its integrand
    return run_boost([&](double* error) { return rule.integrate(g, a, b, tol, error); });
  }
  Piece tail(const CountedIntegrand& f, double a, double tol) const override {
    static boost::math::quadrature::exp_sinh<double> rule;
    const auto g = [&f](double t) { return f(t); };
    return run_boost([&](double* error) { return rule.integrate(g, a, kInfinity, tol, error); });
  }
};

// ---- Gauss-Laguerre ----------------------------------------------------------------------

// n-node rule for integral_0^inf g(t) exp(-2t) dt, from GSL's fixed-order Laguerre
// quadrature (weight (x-a)^alpha exp(-b (x-a)) with a = 0, b = 2, alpha = 0).
struct LaguerreRule {
  std::vector<double> nodes;
  std::vector<double> weights;        // for g (the polynomial factor)
  std::vector<double> scaled_weights; // weights * exp(2 t): for f = g exp(-2t) itself
};

constexpr std::array<int, 13> kLaguerreOrders = {2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64, 96, 128};

const LaguerreRule& laguerre_rule(std::size_t order_index) {
  static std::array<LaguerreRule, kLaguerreOrders.size()> rules;
  static std::array<std::once_flag, kLaguerreOrders.size()> built;
  std::call_once(built[order_index], [order_index] {
    const int n = kLaguerreOrders[order_index];
    gsl_integration_fixed_workspace* w =
        gsl_integration_fixed_alloc(gsl_integration_fixed_laguerre, n, 0.0, 2.0, 0.0, 0.0);
    LaguerreRule& rule = rules[order_index];
    const double* x = gsl_integration_fixed_nodes(w);
    const double* wt = gsl_integration_fixed_weights(w);
    for (int i = 0; i < n; ++i) {
      rule.nodes.push_back(x[i]);
      rule.weights.push_back(wt[i]);
      rule.scaled_weights.push_back(wt[i] * std::exp(2.0 * x[i]));
    }
    gsl_integration_fixed_free(w);
  });
  return rules[order_index];
}

std::size_t laguerre_index_for(int nodes) {
  for (std::size_t i = 0; i < kLaguerreOrders.size(); ++i)
    if (kLaguerreOrders[i] >= nodes) return i;
  return kLaguerreOrders.size() - 1;
}

// Sum of w_i g(a + t_i), and its rounding bound: each term carries a few ulp from the
// evaluation of g, the sum one ulp per term.
struct RuleSum {
  double value = 0.0;
  double rounding = 0.0;
};
template <class G>
RuleSum apply_rule(const std::vector<double>& nodes, const std::vector<double>& weights, const G& g, double a) {
  RuleSum s;
  double magnitude = 0.0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const double term = weights[i] * g(a + nodes[i]);
    s.value += term;
    magnitude += std::abs(term);
  }
  s.rounding = (8.0 + 2.0 * static_cast<double>(nodes.size())) * kEpsilon * magnitude;
  return s;
}

class GaussLaguerre final : public Integrator {
 public:
  // Gauss-Legendre on finite pieces (a table's body), nodes doubled to convergence.
  Piece finite(const CountedIntegrand& f, double a, double b, double tol) const override {
    double previous = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t n = 4; n <= 1024; n *= 2) {
      gsl_integration_glfixed_table* table = gsl_integration_glfixed_table_alloc(n);
      gsl_function g = as_gsl_function(f);
      const double value = gsl_integration_glfixed(&g, a, b, table);
      gsl_integration_glfixed_table_free(table);
      const double change = std::abs(value - previous);
      if (change <= tol * std::abs(value) || (value == 0.0 && previous == 0.0)) return {value, change, true, {}};
      previous = value;
    }
    return failed("Gauss-Legendre did not converge with 1024 nodes");
  }
  Piece tail(const CountedIntegrand& f, double a, double tol) const override {
    double previous = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t i = 0; i < kLaguerreOrders.size(); ++i) {
      const LaguerreRule& rule = laguerre_rule(i);
      const RuleSum s = apply_rule(rule.nodes, rule.scaled_weights, f, a);
      if (!std::isfinite(s.value)) return failed("Gauss-Laguerre: non-finite sum");
      const double change = std::abs(s.value - previous);
      if (change <= tol * std::abs(s.value)) return {s.value, change + s.rounding, true, {}};
      previous = s.value;
    }
    return failed("Gauss-Laguerre did not converge with 128 nodes");
  }
};

// ---- the exact rule for exponential fields ---------------------------------------------

// For A = (degree-k polynomial) e^-t, the integrand is a polynomial of degree
// 2k + dim - 1 times e^-2t; n nodes integrate degree 2n - 1 exactly.
int exact_laguerre_nodes(const VelocityField& field) {
  const int degree = 2 * *field.exponential_polynomial_degree() + field.dimension() - 1;
  return (degree + 2) / 2;
}

RuleSum exact_laguerre(const VelocityField& field, int nodes, long& evaluations) {
  const LaguerreRule& rule = laguerre_rule(laguerre_index_for(nodes));
  evaluations += static_cast<long>(rule.nodes.size());
  // The field's constants once, not per node: this path is tens of nanoseconds.
  const int dim = field.dimension();
  const double q = field.length_over_radius();
  const auto integrand = [&](double t) {
    const RadialAmplitudes p = field.polynomial_factors(t);
    const double stretch = 1.0 + q * t;
    const double energy = p.radial * p.radial + (dim - 1) * p.azimuthal * p.azimuthal;
    return q * energy * (dim == 2 ? stretch : stretch * stretch);
  };
  return apply_rule(rule.nodes, rule.weights, integrand, 0.0);
}

// ---- dispatch ------------------------------------------------------------------------

const Integrator& integrator_for(Method method) {
  static const GaussLaguerre gauss_laguerre;
  static const GslQag gsl_qag;
  static const GslQagiu gsl_qagiu;
  static const BoostGaussKronrod boost_gauss_kronrod;
  static const BoostExpSinh boost_exp_sinh;
  switch (method) {
    case Method::gauss_laguerre: return gauss_laguerre;
    case Method::gsl_qag: return gsl_qag;
    case Method::gsl_qagiu: return gsl_qagiu;
    case Method::boost_gauss_kronrod: return boost_gauss_kronrod;
    case Method::boost_exp_sinh: return boost_exp_sinh;
    case Method::automatic: break;
  }
  return gsl_qag;
}

QuadratureResult finish(QuadratureResult r, double tol) {
  if (r.converged) {
    r.error_estimate += 2.0 * kEpsilon * std::abs(r.cam);  // the final rounding
    if (!std::isfinite(r.cam) || !std::isfinite(r.error_estimate)) {
      r.converged = false;
      r.message = "non-finite result";
    } else if (r.error_estimate > tol * std::abs(r.cam)) {
      r.converged = false;
      r.message = "error estimate " + core::significant(r.error_estimate / std::abs(r.cam), 3) +
                  " (relative) exceeds the tolerance";
    }
  }
  return r;
}

QuadratureResult run_method(const VelocityField& field, Method method, const QuadratureOptions& options) {
  QuadratureResult r;
  r.method = method;
  const double tol = options.relative_tolerance;

  if (method == Method::gauss_laguerre && field.exponential_polynomial_degree() &&
      field.breakpoints().empty()) {
    // The exact rule, and the next larger one as an independent check.
    const int n = exact_laguerre_nodes(field);
    const RuleSum exact = exact_laguerre(field, n, r.evaluations);
    const RuleSum check = exact_laguerre(field, n + 1, r.evaluations);
    r.cam = exact.value;
    r.error_estimate = std::abs(check.value - exact.value) + exact.rounding;
    r.converged = true;
    return finish(std::move(r), tol);
  }

  const CountedIntegrand f(field);
  const Integrator& integrator = integrator_for(method);
  double start = 0.0;
  r.converged = true;
  auto add = [&](const Piece& p) {
    r.cam += p.value;
    r.error_estimate += p.error;
    if (!p.ok && r.converged) {
      r.converged = false;
      r.message = p.message;
    }
  };
  for (double point : field.breakpoints()) {
    add(integrator.finite(f, start, point, tol));
    start = point;
  }
  add(integrator.tail(f, start, tol));
  r.evaluations = f.count();
  if (r.evaluations > options.max_evaluations && r.converged) {
    r.converged = false;
    r.message = "more than " + std::to_string(options.max_evaluations) + " evaluations";
  }
  return finish(std::move(r), tol);
}

// The order in which automatic tries methods on a field without exact rule, fastest
// reliable first (from the work-precision study, `addedmass theory report`).
std::vector<Method> automatic_order(const VelocityField& field) {
  if (!field.breakpoints().empty())
    return {Method::gsl_qag, Method::boost_gauss_kronrod, Method::gsl_qagiu, Method::boost_exp_sinh};
  return {Method::boost_exp_sinh, Method::gsl_qagiu, Method::gsl_qag, Method::boost_gauss_kronrod};
}

// Gauss-Legendre with n nodes on [a, b], exact for polynomials of degree 2n - 1.
RuleSum gauss_legendre_piece(const CountedIntegrand& f, double a, double b, std::size_t n) {
  struct TableDeleter {
    void operator()(gsl_integration_glfixed_table* t) const { gsl_integration_glfixed_table_free(t); }
  };
  static std::array<std::unique_ptr<gsl_integration_glfixed_table, TableDeleter>, 16> tables;
  static std::array<std::once_flag, 16> built;
  std::call_once(built[n], [n] { tables[n].reset(gsl_integration_glfixed_table_alloc(n)); });
  RuleSum s;
  double magnitude = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double x = 0.0, w = 0.0;
    gsl_integration_glfixed_point(a, b, i, &x, &w, tables[n].get());
    const double term = w * f(x);
    s.value += term;
    magnitude += std::abs(term);
  }
  s.rounding = (8.0 + 2.0 * static_cast<double>(n)) * kEpsilon * magnitude;
  return s;
}

QuadratureResult run_automatic(const VelocityField& field, const QuadratureOptions& options) {
  if (field.exponential_polynomial_degree() && field.breakpoints().empty()) {
    QuadratureResult r;
    r.method = Method::gauss_laguerre;
    const RuleSum exact = exact_laguerre(field, exact_laguerre_nodes(field), r.evaluations);
    r.cam = exact.value;
    r.error_estimate = exact.rounding;  // exact in exact arithmetic: rounding only
    r.converged = true;
    return finish(std::move(r), options.relative_tolerance);
  }
  if (const auto degree = field.piecewise_polynomial_degree(); degree && !field.breakpoints().empty()) {
    // Exact rule on every piece up to the last knot; the tail by the first reliable method.
    const int integrand_degree = 2 * *degree + field.dimension() - 1;
    const auto nodes = static_cast<std::size_t>(integrand_degree / 2 + 1);
    const CountedIntegrand f(field);
    QuadratureResult r;
    double start = 0.0;
    for (double point : field.breakpoints()) {
      const RuleSum piece = gauss_legendre_piece(f, start, point, nodes);
      r.cam += piece.value;
      r.error_estimate += piece.rounding;
      start = point;
    }
    for (Method m : {Method::boost_exp_sinh, Method::gsl_qagiu, Method::boost_gauss_kronrod}) {
      const Piece tail = integrator_for(m).tail(f, start, options.relative_tolerance);
      if (!tail.ok) continue;
      r.cam += tail.value;
      r.error_estimate += tail.error;
      r.method = m;  // the method that took the tail
      r.converged = true;
      break;
    }
    if (!r.converged) r.message = "no method integrated the tail";
    r.evaluations = f.count();
    return finish(std::move(r), options.relative_tolerance);
  }
  QuadratureResult last;
  long evaluations = 0;
  for (Method m : automatic_order(field)) {
    last = run_method(field, m, options);
    evaluations += last.evaluations;
    if (last.converged) break;
  }
  last.evaluations = evaluations;
  return last;
}

// The exponential field seen through the raw radius: l = R, so t = r/R - 1, and the field
// is evaluated from r = R (1 + t) as a code in r would, rounding r - R.
class RawRadiusExponential final : public VelocityField {
 public:
  RawRadiusExponential(double alpha, int dimension) : dimension_(dimension), lambda_over_radius_(2.0 * alpha) {}
  std::string name() const override { return "exponential (raw r)"; }
  int dimension() const override { return dimension_; }
  double length_over_radius() const override { return 1.0; }
  RadialAmplitudes amplitudes(double t) const override {
    const double r = 1.0 + t;  // r/R
    const double decay = std::exp(-(r - 1.0) / lambda_over_radius_);
    if (decay == 0.0) return {0.0, 0.0};
    const double r_over_lambda = r / lambda_over_radius_;
    return {decay, (dimension_ == 2 ? r_over_lambda - 1.0 : 0.5 * r_over_lambda - 1.0) * decay};
  }

 private:
  int dimension_;
  double lambda_over_radius_;
};

}  // namespace

QuadratureResult integrate_cam_raw_radius(double alpha, int dimension, Method method,
                                          const QuadratureOptions& options) {
  core::require_positive_finite(alpha, "alpha");
  core::require_dimension(dimension);
  if (method == Method::automatic) throw core::InvalidParameter("method", "raw-radius quadrature takes an explicit method");
  const RawRadiusExponential field(alpha, dimension);
  const auto start = std::chrono::steady_clock::now();
  QuadratureResult r = run_method(field, method, options);
  if (options.measure_time)
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

QuadratureResult integrate_cam(const VelocityField& field, Method method, const QuadratureOptions& options) {
  const double tol = options.relative_tolerance;
  if (!std::isfinite(tol) || tol <= 0.0 || tol >= 1.0)
    throw core::InvalidParameter("tol", "must be a finite relative tolerance in (0, 1), got " + core::shortest(tol));
  if (options.max_evaluations <= 0) throw core::InvalidParameter("max-evaluations", "must be > 0");
  const auto start = options.measure_time ? std::chrono::steady_clock::now()
                                          : std::chrono::steady_clock::time_point{};
  QuadratureResult r = method == Method::automatic ? run_automatic(field, options)
                                                   : run_method(field, method, options);
  if (options.measure_time)
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace addedmass::theory
