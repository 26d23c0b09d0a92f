#include "addedmass/compare/analysis/bed_profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <string>

#include "addedmass/compare/analysis/estimators.hpp"
#include "addedmass/core/error.hpp"
#include "addedmass/core/files.hpp"
#include "addedmass/model/scene.hpp"

namespace addedmass::compare {
namespace fs = std::filesystem;
using core::InvalidParameter;

namespace {

// The numbers of the DataArray that `marker` names (Name="...") or that follows it (<Points>)
// in a .vtp document.
std::vector<double> data_array_after(const std::string& text, const std::string& marker, const fs::path& file) {
  const std::size_t at = text.find(marker);
  if (at == std::string::npos) throw InvalidParameter(file.string(), "no " + marker + " in the snapshot");
  // A Name="..." marker sits in the DataArray's own tag; any other precedes the tag.
  const bool in_tag = marker.rfind("Name=", 0) == 0;
  const std::size_t open = text.find('>', in_tag ? at : text.find("<DataArray", at));
  const std::size_t close = text.find("</DataArray>", open);
  if (open == std::string::npos || close == std::string::npos) throw InvalidParameter(file.string(), "a DataArray is not closed");
  std::vector<double> v;
  const char* p = text.c_str() + open + 1;
  const char* end = text.c_str() + close;
  while (p < end) {
    char* next = nullptr;
    const double value = std::strtod(p, &next);
    if (next == p) break;
    v.push_back(value);
    p = next;
  }
  return v;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The grains' area fraction in [x0, x0 + D] x [y - D/2, y + D/2], counting each grain whose
// centre lies inside (the grains cut by the edges balance those that stick out).
double box_packing(const BedSnapshot& s, double x0, double y, double D) {
  double area = 0.0;
  for (std::size_t i = 0; i < s.x.size(); ++i)
    if (s.x[i] >= x0 && s.x[i] < x0 + D && std::abs(s.y[i] - y) < 0.5 * D) area += std::numbers::pi * s.radius[i] * s.radius[i];
  return area / (D * D);
}

// The undisturbed free surface: the median column of the first snapshot more than 2 D from
// the intruder and 2 d from the walls.
double undisturbed_surface(const BedSnapshot& first, double length, double column, double d) {
  const std::vector<double> h = surface_columns(first, length, column);
  std::vector<double> far;
  for (std::size_t k = 0; k < h.size(); ++k) {
    const double xc = (static_cast<double>(k) + 0.5) * column;
    if (std::isfinite(h[k]) && std::abs(xc - first.intruder_x) > 2.0 * first.intruder_diameter && xc > 2 * d && xc < length - 2 * d) far.push_back(h[k]);
  }
  return median(far);
}

// (time, file) of each DataSet a .pvd index lists.
std::vector<std::pair<double, std::string>> pvd_entries(const fs::path& pvd) {
  const std::string text = core::read_input_file(pvd, "snapshot index");
  std::vector<std::pair<double, std::string>> entries;
  for (std::size_t at = text.find("<DataSet"); at != std::string::npos; at = text.find("<DataSet", at + 1)) {
    const std::size_t t = text.find("timestep=\"", at), f = text.find("file=\"", at);
    if (t == std::string::npos || f == std::string::npos) throw InvalidParameter(pvd.string(), "a DataSet without timestep or file");
    const std::size_t f_end = text.find('"', f + 6);
    entries.emplace_back(std::strtod(text.c_str() + t + 10, nullptr), text.substr(f + 6, f_end - f - 6));
  }
  return entries;
}

// The mean drag over the blocks whose intruder position lies within `half_width` of x.
double drag_near(const std::vector<model::ForceBlock>& blocks, double x, double half_width) {
  double sum = 0.0;
  long n = 0;
  for (const auto& b : blocks)
    if (std::abs(b.x - x) <= half_width) {
      sum += -b.fx;
      ++n;
    }
  return n ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
}

// One snapshot against the first, whose undisturbed surface is given.
BedProfileSample profile_against(const BedSnapshot& first, double surface, const BedSnapshot& now, double length, double d) {
  const double D = now.intruder_diameter, column = 2.0 * d;
  core::require_positive_finite(D, "intruder diameter");
  if (!std::isfinite(surface)) throw InvalidParameter("snapshot", "no free surface away from the intruder in the first snapshot");
  BedProfileSample p;
  p.time = now.time;
  p.travel_over_D = (now.intruder_x - first.intruder_x) / D;
  const std::vector<double> h = surface_columns(now, length, column);
  p.heap_height_over_D = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < h.size(); ++k) {
    const double xc = (static_cast<double>(k) + 0.5) * column, rise = (h[k] - surface) / D;
    if (!std::isfinite(h[k]) || xc < now.intruder_x) continue;
    if (xc <= now.intruder_x + 3.0 * D) p.heap_height_over_D = std::max(p.heap_height_over_D, rise);
    if (xc <= now.intruder_x + 4.0 * D) p.heap_area_over_D2 += std::max(0.0, rise) * column / D;
  }
  if (!std::isfinite(p.heap_height_over_D)) p.heap_height_over_D = std::numeric_limits<double>::quiet_NaN();
  const double box = now.intruder_x + 0.5 * D;
  p.packing_ahead = box_packing(now, box, now.intruder_y, D);
  p.packing_before = box_packing(first, box, now.intruder_y, D);
  return p;
}

}  // namespace

std::vector<double> surface_columns(const BedSnapshot& s, double length, double column) {
  core::require_positive_finite(length, "length");
  core::require_positive_finite(column, "column");
  const auto n = static_cast<std::size_t>(std::ceil(length / column));
  std::vector<double> top(n, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (!(s.x[i] >= 0.0 && s.x[i] < length)) continue;
    const auto k = std::min(n - 1, static_cast<std::size_t>(s.x[i] / column));
    const double h = s.y[i] + s.radius[i];
    if (!(top[k] >= h)) top[k] = h;
  }
  return top;
}

BedProfileSample profile_snapshot(const BedSnapshot& first, const BedSnapshot& now, double length, double d) {
  core::require_positive_finite(d, "grain diameter");
  return profile_against(first, undisturbed_surface(first, length, 2.0 * d, d), now, length, d);
}

BedSnapshot read_snapshot_points(const fs::path& file) {
  const std::string text = core::read_input_file(file, "snapshot");
  BedSnapshot s;
  s.radius = data_array_after(text, "Name=\"radius\"", file);
  const std::vector<double> points = data_array_after(text, "<Points>", file);
  if (points.size() != 3 * s.radius.size()) throw InvalidParameter(file.string(), "the points and the radii are not as many");
  for (std::size_t i = 0; i < s.radius.size(); ++i) {
    s.x.push_back(points[3 * i]);
    s.y.push_back(points[3 * i + 1]);
  }
  return s;
}

BedProfile read_bed_profile(const fs::path& dir) {
  const ForceRecord record = read_force_record(dir);
  const fs::path snapshots = dir / "snapshots";
  const auto grains = pvd_entries(snapshots / "grains.pvd");
  const auto intruders = pvd_entries(snapshots / "intruder.pvd");
  if (grains.size() < 2 || grains.size() != intruders.size())
    throw InvalidParameter((snapshots / "grains.pvd").string(), "fewer than two snapshots, or grains and intruder not as many");
  BedProfile profile;
  profile.force_scale = model::force_scale(record.scene, record.density_nominal, record.depth);
  const double length = record.scene.container.length, d = record.scene.grains.diameter;
  std::vector<BedSnapshot> shots;
  for (std::size_t k = 0; k < grains.size(); ++k) {
    BedSnapshot s = read_snapshot_points(snapshots / grains[k].second);
    const BedSnapshot body = read_snapshot_points(snapshots / intruders[k].second);
    if (body.x.size() != 1) throw InvalidParameter((snapshots / intruders[k].second).string(), "not one intruder");
    s.time = grains[k].first;
    s.intruder_x = body.x[0];
    s.intruder_y = body.y[0];
    s.intruder_diameter = 2.0 * body.radius[0];
    shots.push_back(std::move(s));
  }
  const double spacing = (shots.back().intruder_x - shots.front().intruder_x) / static_cast<double>(shots.size() - 1);
  profile.undisturbed_surface = undisturbed_surface(shots.front(), length, 2.0 * d, d);
  for (const BedSnapshot& s : shots) {
    BedProfileSample p = profile_against(shots.front(), profile.undisturbed_surface, s, length, d);
    p.drag = drag_near(record.blocks, s.intruder_x, 0.5 * spacing);
    p.drag_over_scale = p.drag / profile.force_scale;
    profile.samples.push_back(p);
  }
  return profile;
}

}  // namespace addedmass::compare
