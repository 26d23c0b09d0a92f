#include "addedmass/theory/work_precision.hpp"

#include <algorithm>
#include <limits>

#include <boost/multiprecision/cpp_dec_float.hpp>
#include <chrono>
#include <cmath>

#include "addedmass/theory/closed_form.hpp"

namespace addedmass::theory {

double relative_error_against_reference(double value, double alpha, int dimension) {
  using boost::multiprecision::cpp_dec_float_50;
  const cpp_dec_float_50 a(alpha);
  const cpp_dec_float_50 reference =
      dimension == 2 ? cam_cylinder_textbook(a) : cam_sphere_textbook(a);
  const cpp_dec_float_50 error = abs(cpp_dec_float_50(value) - reference) / reference;
  return error.convert_to<double>();
}

WorkPrecisionOptions WorkPrecisionOptions::defaults() {
  WorkPrecisionOptions o;
  for (int e = -12; e <= 12; ++e) o.alphas.push_back(std::pow(10.0, e));
  for (int e = -4; e >= -14; --e) o.tolerances.push_back(std::pow(10.0, e));
  o.methods = all_methods();
  o.methods.push_back(Method::automatic);
  return o;
}

std::vector<WorkPrecisionRow> work_precision_study(const WorkPrecisionOptions& options) {
  using clock = std::chrono::steady_clock;
  std::vector<WorkPrecisionRow> rows;
  for (int dim : options.dimensions) {
    for (double alpha : options.alphas) {
      const auto field = make_exponential_field(alpha, dim);
      const double closed = cam_exponential(alpha, dim);
      for (bool raw : {false, true}) {
      if (raw && !options.include_raw_radius) continue;
      for (Method method : options.methods) {
        if (raw && method == Method::automatic) continue;
        for (double tol : options.tolerances) {
          QuadratureOptions q;
          q.relative_tolerance = tol;
          q.measure_time = false;
          QuadratureResult r;
          long repetitions = 0;
          const auto start = clock::now();
          double elapsed = 0.0;
          do {
            r = raw ? integrate_cam_raw_radius(alpha, dim, method, q) : integrate_cam(*field, method, q);
            ++repetitions;
            elapsed = std::chrono::duration<double>(clock::now() - start).count();
          } while (elapsed < options.seconds_per_point);
          WorkPrecisionRow row{method, raw, dim, alpha, tol, r.converged, r.cam,
                               r.error_estimate / std::abs(r.cam),
                               std::abs(r.cam - closed) / closed,
                               relative_error_against_reference(r.cam, alpha, dim),
                               elapsed / static_cast<double>(repetitions), r.evaluations,
                               r.message};
          rows.push_back(row);
        }
      }
      }
    }
  }
  return rows;
}

std::vector<WorkPrecisionSummary> summarise_work_precision(const std::vector<WorkPrecisionRow>& rows, const WorkPrecisionOptions& options) {
  // Methods (and variables) in the order the study first meets them, then dimensions and
  // tolerances in the options' order.
  std::vector<std::pair<Method, bool>> methods;
  for (const WorkPrecisionRow& r : rows)
    if (std::find(methods.begin(), methods.end(), std::make_pair(r.method, r.raw_radius)) == methods.end())
      methods.emplace_back(r.method, r.raw_radius);
  std::vector<WorkPrecisionSummary> out;
  for (const auto& [method, raw] : methods)
    for (int dim : options.dimensions)
      for (double tol : options.tolerances) {
        WorkPrecisionSummary s{method, raw, dim, tol, 0.0, 0.0, 0.0, 0, 0, 0};
        std::vector<double> seconds;
        for (const WorkPrecisionRow& r : rows) {
          if (r.method != method || r.raw_radius != raw || r.dimension != dim || r.tolerance != tol) continue;
          ++s.points;
          seconds.push_back(r.seconds);
          s.mean_evaluations += static_cast<double>(r.evaluations);
          if (!r.converged) {
            ++s.refused;
            continue;
          }
          s.worst_error = std::max(s.worst_error, std::max(r.error_vs_reference, 1e-17));
          if (r.error_vs_reference > tol) ++s.silently_wrong;
        }
        if (s.points == 0) continue;
        std::nth_element(seconds.begin(), seconds.begin() + static_cast<std::ptrdiff_t>(seconds.size() / 2), seconds.end());
        s.median_seconds = seconds[seconds.size() / 2];
        s.mean_evaluations /= s.points;
        if (s.refused == s.points) s.worst_error = std::numeric_limits<double>::quiet_NaN();
        out.push_back(s);
      }
  return out;
}

}  // namespace addedmass::theory
