#pragma once
// summary.json: what a finished run says of itself. dem's runs and the LAMMPS deck write
// it, compare reads it; this type is the one place its keys are named. The file is the
// JSON of to_json, dump(2), with "seal": the checksum of that text without the seal
// (core/checksum.hpp), so a truncated or edited summary is refused. Writing summary.json
// marks a run as finished: it is renamed into place last (dem/run.cpp).
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "addedmass/model/scene.hpp"

namespace addedmass::model {

struct RunSummary {
  // What made the run.
  std::optional<std::string> version;
  std::optional<std::string> engine;  // "lammps"; absent for dem's own runs
  std::optional<long> engine_revision, simd_width, dimension;
  std::optional<bool> fused_multiply_add;
  std::optional<std::string> scene_name;
  std::optional<std::uint64_t> seed;
  // The grains and the contact law.
  std::optional<long> grains;
  std::optional<double> grain_diameter, grain_mass, grain_density, density_nominal;
  std::optional<double> intruder_diameter, stiffness, damping, beta, contact_time, time_step;
  // The settled bed, where the writer measured it ("lammps": bed.lammps has it).
  std::optional<std::string> bed_measured_by;
  std::optional<double> density_measured, surface_fraction, bed_height, intruder_y0, intruder_depth;
  // The motion and the force scale rho g h D d (nominal density).
  std::optional<double> froude, froude_initial, froude_final, ramp_duration, force_scale_nominal;
  // The run itself.
  std::optional<long> steps, steps_computed, threads, neighbour_rebuilds, field_samples;
  // The key of the prefix a ramp was branched from (dem/run.hpp, ForkPoint); null where the
  // run integrated its own start; absent where the writer does not fork (LAMMPS).
  std::optional<std::optional<std::string>> forked_from;
  std::optional<double> wall_seconds, grain_steps_per_second;
  // Core time (RunResult::cpu_seconds); absent in summaries written before it was measured,
  // where wall_seconds x threads is the best estimate. The estimated part is absent when 0.
  std::optional<double> cpu_seconds, cpu_seconds_estimated;
  // Notes and the keys only one writer has (LAMMPS's diameter types ...), as they are: no
  // key that a reader relies on travels here.
  nlohmann::json extra = nlohmann::json::object();

  // Whatever a reader cannot do without; throws InvalidParameter(file) naming the key.
  void require_for_analysis(const std::string& file) const;
};

// The notes both writers put beside the densities and the force scale, in the scene's
// dimension (and, for the force scale, its intruder's shape).
std::string density_note(const Scene& scene);
std::string force_scale_note(const Scene& scene);

nlohmann::json to_json(const RunSummary& summary);  // without the seal
// The file's text: to_json with its seal, dump(2), and a newline.
std::string sealed_summary_text(const RunSummary& summary);
// Reads and checks summary.json: a missing file, malformed JSON, a missing or wrong seal, a
// key of the wrong type are refused with InvalidParameter naming the file.
RunSummary read_summary(const std::filesystem::path& file);
RunSummary summary_from_json(const nlohmann::json& j, const std::string& file);
// The typed keys, in the schema's order (everything else is `extra`).
std::vector<std::string> summary_keys();

// The core time a run took: its CPU time, or, in a summary written before that was
// measured, wall_seconds x threads (which overstates runs that shared their cores).
double core_seconds(const RunSummary& summary);
// The grain-steps it integrated per core-second: over the whole run where it has its CPU
// time, else grain_steps_per_second / threads of its last piece. 0 where it says neither.
double grain_steps_per_core_second(const RunSummary& summary);

}  // namespace addedmass::model
