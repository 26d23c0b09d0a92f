#include "addedmass/model/summary.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <variant>

#include "addedmass/core/checksum.hpp"
#include "addedmass/core/error.hpp"

namespace addedmass::model {
namespace {
using Member = std::variant<std::optional<std::string> RunSummary::*, std::optional<long> RunSummary::*,
                            std::optional<bool> RunSummary::*, std::optional<std::uint64_t> RunSummary::*,
                            std::optional<double> RunSummary::*, std::optional<std::optional<std::string>> RunSummary::*>;
struct Field {
  const char* key;
  Member member;
};
// Every typed key once; the rest travels in `extra`.
const Field kFields[] = {
    {"version", &RunSummary::version},
    {"engine", &RunSummary::engine},
    {"engine_revision", &RunSummary::engine_revision},
    {"simd_width", &RunSummary::simd_width},
    {"dimension", &RunSummary::dimension},
    {"fused_multiply_add", &RunSummary::fused_multiply_add},
    {"scene_name", &RunSummary::scene_name},
    {"seed", &RunSummary::seed},
    {"grains", &RunSummary::grains},
    {"grain_diameter", &RunSummary::grain_diameter},
    {"grain_mass", &RunSummary::grain_mass},
    {"grain_density", &RunSummary::grain_density},
    {"density_nominal", &RunSummary::density_nominal},
    {"intruder_diameter", &RunSummary::intruder_diameter},
    {"stiffness", &RunSummary::stiffness},
    {"damping", &RunSummary::damping},
    {"beta", &RunSummary::beta},
    {"contact_time", &RunSummary::contact_time},
    {"time_step", &RunSummary::time_step},
    {"bed_measured_by", &RunSummary::bed_measured_by},
    {"density_measured", &RunSummary::density_measured},
    {"surface_fraction", &RunSummary::surface_fraction},
    {"bed_height", &RunSummary::bed_height},
    {"intruder_y0", &RunSummary::intruder_y0},
    {"intruder_depth", &RunSummary::intruder_depth},
    {"froude", &RunSummary::froude},
    {"froude_initial", &RunSummary::froude_initial},
    {"froude_final", &RunSummary::froude_final},
    {"ramp_duration", &RunSummary::ramp_duration},
    {"force_scale_nominal", &RunSummary::force_scale_nominal},
    {"steps", &RunSummary::steps},
    {"steps_computed", &RunSummary::steps_computed},
    {"forked_from", &RunSummary::forked_from},
    {"threads", &RunSummary::threads},
    {"neighbour_rebuilds", &RunSummary::neighbour_rebuilds},
    {"field_samples", &RunSummary::field_samples},
    {"wall_seconds", &RunSummary::wall_seconds},
    {"grain_steps_per_second", &RunSummary::grain_steps_per_second},
    {"cpu_seconds", &RunSummary::cpu_seconds},
    {"cpu_seconds_estimated", &RunSummary::cpu_seconds_estimated},
};
}  // namespace

nlohmann::json to_json(const RunSummary& s) {
  nlohmann::json j = s.extra.is_object() ? s.extra : nlohmann::json::object();
  for (const Field& f : kFields)
    std::visit(
        [&](auto member) {
          using T = typename std::remove_reference_t<decltype(s.*member)>::value_type;
          if (!(s.*member).has_value()) return;
          if constexpr (std::is_same_v<T, std::optional<std::string>>)
            j[f.key] = *(s.*member) ? nlohmann::json(**(s.*member)) : nlohmann::json(nullptr);
          else
            j[f.key] = *(s.*member);
        },
        f.member);
  return j;
}

std::string sealed_summary_text(const RunSummary& s) {
  nlohmann::json j = to_json(s);
  j["seal"] = core::text_checksum(j.dump(2));  // of the summary without it
  return j.dump(2) + "\n";
}

std::vector<std::string> summary_keys() {
  std::vector<std::string> keys;
  for (const Field& f : kFields) keys.emplace_back(f.key);
  return keys;
}

RunSummary summary_from_json(const nlohmann::json& j, const std::string& file) {
  if (!j.is_object()) throw core::InvalidParameter(file, "not a JSON object");
  RunSummary s;
  s.extra = nlohmann::json::object();
  for (const auto& item : j.items()) {
    // (Not a structured binding: clang 14 cannot capture one in the lambda below.)
    const std::string key = item.key();
    const nlohmann::json& value = item.value();
    if (key == "seal") continue;
    const Field* field = nullptr;
    for (const Field& f : kFields)
      if (key == f.key) field = &f;
    if (!field) {
      s.extra[key] = value;
      continue;
    }
    std::visit(
        [&](auto member) {
          using T = typename std::remove_reference_t<decltype(s.*member)>::value_type;
          if constexpr (std::is_same_v<T, std::optional<std::string>>) {
            if (!value.is_string() && !value.is_null()) throw core::InvalidParameter(file, "\"" + key + "\" is neither text nor null");
            s.*member = value.is_null() ? T{} : T{value.get<std::string>()};
          } else {
            bool ok;
            if constexpr (std::is_same_v<T, std::string>)
              ok = value.is_string();
            else if constexpr (std::is_same_v<T, bool>)
              ok = value.is_boolean();
            else if constexpr (std::is_same_v<T, double>)
              ok = value.is_number() && std::isfinite(value.get<double>());
            else
              ok = value.is_number_integer();
            if (!ok) throw core::InvalidParameter(file, "\"" + key + "\" is not of its kind (or not finite)");
            s.*member = value.get<T>();
          }
        },
        field->member);
  }
  return s;
}

RunSummary read_summary(const std::filesystem::path& file) {
  const std::string name = file.string();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(core::read_input_file(file, "run summary"));
  } catch (const nlohmann::json::exception& e) {
    throw core::InvalidParameter(name, std::string("malformed JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("seal") || !j["seal"].is_string())
    throw core::InvalidParameter(name, "no seal: not written whole by addedmass");
  const std::string seal = j["seal"].get<std::string>();
  j.erase("seal");
  if (core::text_checksum(j.dump(2)) != seal)
    throw core::InvalidParameter(name, "checksum mismatch: the summary is corrupted or was edited");
  return summary_from_json(j, name);
}

double core_seconds(const RunSummary& s) {
  if (s.cpu_seconds) return *s.cpu_seconds;
  return s.wall_seconds.value_or(0.0) * static_cast<double>(std::max(1L, s.threads.value_or(1)));
}

double grain_steps_per_core_second(const RunSummary& s) {
  if (s.cpu_seconds && *s.cpu_seconds > 0.0 && s.grains && s.steps_computed)
    return static_cast<double>(*s.grains) * static_cast<double>(*s.steps_computed) / *s.cpu_seconds;
  if (s.grain_steps_per_second && s.threads && *s.threads > 0) return *s.grain_steps_per_second / static_cast<double>(*s.threads);
  return 0.0;
}

void RunSummary::require_for_analysis(const std::string& file) const {
  const auto need = [&](const auto& value, const char* key) {
    if (!value) throw core::InvalidParameter(file, std::string("no number \"") + key + "\"");
  };
  need(density_nominal, "density_nominal");
  need(time_step, "time_step");
  need(wall_seconds, "wall_seconds");
  need(grains, "grains");
  if (bed_measured_by.value_or("") != "lammps") {
    need(density_measured, "density_measured");
    need(intruder_depth, "intruder_depth");
  }
}

std::string density_note(const Scene& scene) {
  if (scene.dimension == 3)
    return "density_nominal is phi rho_g with rho_g = m / <V> (phi by volume); density_measured is N m / (H L W) of this bed";
  return "density_nominal is the paper's rho = 2 phi rho_g / 3; density_measured is N m / (H L d) of this bed";
}

std::string force_scale_note(const Scene& scene) {
  const char* width = scene.dimension == 2 ? "d" : scene.intruder.shape == "cylinder" ? "W" : "D";
  return std::string("rho g h D ") + width + " with the nominal density";
}

}  // namespace addedmass::model
