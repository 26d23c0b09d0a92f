#pragma once
// The error of every quadrature method against its run time, over tolerances and alphas:
// the data behind `addedmass theory report`.
#include <string>
#include <vector>

#include "addedmass/theory/quadrature.hpp"

namespace addedmass::theory {

// C_AM of the exponential field from the textbook rational form in 50 significant
// digits (Boost.Multiprecision cpp_dec_float_50): the reference that needs no rearranging.
// Returns |value - reference| / reference, computed in 50 digits.
double relative_error_against_reference(double value, double alpha, int dimension);

struct WorkPrecisionOptions {
  std::vector<double> alphas;      // default: 1e-12 ... 1e12, one per decade
  std::vector<double> tolerances;  // default: 1e-4 ... 1e-14, one per decade
  std::vector<int> dimensions = {2, 3};
  std::vector<Method> methods;     // default: every method and automatic
  double seconds_per_point = 2e-4; // repeat each quadrature until this much time has run
  bool include_raw_radius = true;  // also every method in the raw radius, for contrast
  static WorkPrecisionOptions defaults();
};

struct WorkPrecisionRow {
  Method method;
  bool raw_radius;            // the naive variable r/R instead of t = (r - R)/lambda
  int dimension;
  double alpha;
  double tolerance;
  bool converged;
  double cam;
  double error_estimate;      // relative, as the method reports it
  double error_vs_closed;     // relative, against the double closed form
  double error_vs_reference;  // relative, against the 50-digit reference
  double seconds;             // per quadrature
  long evaluations;
  std::string message;
};

std::vector<WorkPrecisionRow> work_precision_study(const WorkPrecisionOptions& options);

// Per method, variable, dimension and tolerance: the worst error over alpha among the
// accepted results (NaN where every one was refused), the median time, the refusals, and
// the silent failures (accepted, yet beyond the tolerance).
struct WorkPrecisionSummary {
  Method method;
  bool raw_radius;
  int dimension;
  double tolerance;
  double worst_error;
  double median_seconds;
  double mean_evaluations;
  int refused, silently_wrong, points;
};
std::vector<WorkPrecisionSummary> summarise_work_precision(const std::vector<WorkPrecisionRow>& rows, const WorkPrecisionOptions& options);

}  // namespace addedmass::theory
