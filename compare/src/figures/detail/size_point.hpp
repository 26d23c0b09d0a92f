#pragma once
// One size of a figure of C_AM against d/D (Fig. 4 for the disk, the sphere's figure),
// private to compare/: the ramps of one D/d grouped by bed, both estimators on one clock
// with the lag time T, their errors with the spread between beds, and the point's CSV row
// and JSON.

#include <filesystem>
#include <map>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "addedmass/compare/analysis/estimators.hpp"

namespace addedmass::compare::detail {

// One size: its runs by bed (seed), all of them, and their cost.
struct SizePoint {
  std::map<long, std::vector<AddedMassMeasurement>> beds;
  std::vector<AddedMassMeasurement> all;
  std::vector<ForceRecord> records;  // the same runs' records, for the response kernel
  double cpu_seconds = 0.0;
  std::set<std::string> prefixes;  // forked_from keys already counted
};
// A ramp joins its size: its measurement, its record and its core time.
void add_run(SizePoint& point, const ForceRecord& record, const AddedMassMeasurement& measurement);

nlohmann::json fit_json(const ProportionalFit& f);

// Does C_AM rise with d/D? The points of one estimator against their theory p["eq1"] (no
// free parameter) and against one flat C_AM (their weighted mean, one parameter), by chi^2
// with each point's total error. Null where there are fewer than two points.
nlohmann::json rise_test(const nlohmann::json& points, const std::string& key);

// A size's errors: the fits' errors with the spread between beds (sigma_bed / sqrt(beds)).
struct PointErrors {
  double between_paper = 0.0, between_impulse = 0.0, paper = 0.0, impulse = 0.0;
};

// The impulse estimator on one clock, with the lag time T of the size's response kernel.
struct TimedImpulse {
  double lag_time = 0.0, lag_time_error = 0.0, relaxation_time = 0.0;
  double cam = 0.0, cam_error = 0.0, cam_fit_error = 0.0, between_beds = 0.0;
  long relaxed = 0, not_stationary = 0;
  nlohmann::json convergence = nlohmann::json::array();
  std::vector<AddedMassMeasurement> measured;  // the ramps on the timed windows
  AddedMassFit fit;                            // their fits
};

// One size measured: the fits over its ramps (the paper's windows), their errors, and the
// impulse on one clock.
struct MeasuredSize {
  AddedMassFit fit;
  PointErrors errors;
  TimedImpulse timed;
  nlohmann::json json;  // the point (its "eq1": the theory it is set beside)
};
// The size's row of its figure's CSV (the columns kSizePointColumns names) goes to `rows`.
MeasuredSize measure_size(double ratio, double theory_cam, const SizePoint& point, std::ostream& rows);
extern const char* const kSizePointColumns;

}  // namespace addedmass::compare::detail
