#pragma once
// The settled bed of Sec. II: grains of diameters uniform in [(1-p) d, (1+p) d], all of
// mass m, placed on a loose jittered lattice around the fixed intruder, then settled
// under gravity until every grain is slower than bed.settle_speed. Saved once, reused by
// every run of the same grains, container and intruder.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "addedmass/core/binary.hpp"

#include "addedmass/dem/engine.hpp"
#include "addedmass/model/grains.hpp"
#include "addedmass/model/scene.hpp"

namespace addedmass::dem {

// A scene's engine holds its container's walls and one disk, the intruder.
inline constexpr std::size_t kIntruder = 0;

// The steps per sweep over the bed a scene's engine takes (EngineConfig::sweep_steps): a
// speed setting, chosen by `dem bench` (docs/engine.md).
inline constexpr int kSceneSweepSteps = 8;

// The engine's settings for a scene: its contact law, gravity, container and guards, at a
// given step and thread count (skin 0.2 d, sweeps of kSceneSweepSteps).
EngineConfig engine_config(const model::Scene& scene, const model::Derived& derived, double time_step, int threads);

// Where a preparation is, every simulated millisecond.
struct SettlingProgress {
  int settling = 0;         // which of the preparation's settlings (from 0)
  std::size_t grains = 0;   // in this settling
  double time = 0.0;        // simulated seconds into it
  double fraction = 0.0;    // time / bed.settle_time_max
  double rms_speed = 0.0;   // [m/s]: at rest below bed.settle_speed
  bool damped = false;      // the background damping (bed.settle_damping) on
};
using Progress = std::function<void(const SettlingProgress&)>;

// A preparation's checkpoint: the settlings it has finished and the state of the one under
// way, written atomically every `checkpoint_seconds` of wall time, after each settling, and
// on SIGINT or SIGTERM (which then stop it with PreparationStopped). A preparation given
// the checkpoint of the same bed by the same engine revision continues from it and ends in
// bitwise the same bed; any other checkpoint in the file is overwritten.
struct PrepareOptions {
  std::filesystem::path checkpoint;          // "": none, and signals are left alone
  double checkpoint_seconds = 300.0;
  std::optional<long> stop_after_pieces;     // for tests: stop after this many 1 ms pieces settled here
};
class PreparationStopped : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

model::Bed prepare_bed(const model::Scene& scene, int threads, const Progress& progress = {}, const PrepareOptions& options = {});

// How a tiled bed (bed.tile_width) is cut: `tiles` tiles of equal width, the nearest count
// to the container's length over tile_width; the intruder's block, settled in a box of its
// own, the tiles first_block..last_block that the intruder reaches within a diameter of its
// edge. What prepare_bed does and what a plan of its cost assumes.
struct TileLayout {
  long tiles = 1;
  double width = 0.0;  // [m]
  long first_block = 0, last_block = 0;
};
TileLayout tile_layout(const model::Scene& scene);  // the scene must have bed.tile_width
// Where the preparation of a bed file keeps its checkpoint: FILE.part.
std::filesystem::path preparation_checkpoint(const std::filesystem::path& bed_file);
// The scene's bed prepared with its checkpoint beside `file` (continued if one is there,
// every output.checkpoint_seconds), saved atomically to `file`, the checkpoint removed.
model::Bed prepare_and_save_bed(const model::Scene& scene, const std::filesystem::path& file, int threads, const Progress& progress = {},
                         std::optional<long> stop_after_pieces = {});
// The free surface and the derived measures of a bed at rest.
model::BedMeasures measure_bed(const model::Scene& scene, const model::GrainState& grains, const model::KinematicDisk& intruder);


// What a granular medium is, to compare two beds of one scene (one settled whole, one of
// tiles): the surface fraction in horizontal slabs (the density profile) and in vertical
// strips (where a seam between tiles would show), each grain's disk cut exactly by the bin,
// the free surface's height and roughness (the spread of its 2 d columns), and the contacts
// per grain. Strips cover the bulk from 2 d above the floor to 2 d below the surface, slabs
// the width clear of 2 d at each wall; the intruder's own column is left out of the strips.
struct BedStructure {
  double surface_height = 0.0, surface_roughness = 0.0, surface_fraction = 0.0, contacts_per_grain = 0.0;
  double slab = 0.0, strip = 0.0;                 // the bins' sizes [m]
  std::vector<double> fraction_by_height;         // from the floor up, to 2 d below the surface
  std::vector<double> fraction_by_height_error;   // its standard error, from four sections of the width
  std::vector<double> fraction_by_x;              // from x = 0, NaN in the intruder's column
  // The bulk: the strips clear of the walls (two at each end) and of the intruder.
  double bulk_fraction = 0.0, bulk_fraction_error = 0.0, strip_fraction_sd = 0.0;
};
BedStructure bed_structure(const model::Scene& scene, const model::Bed& bed, double slab, double strip);

// The threads a command uses: the count asked for (> 0), else the scene's, else every core.
int thread_count(int requested, const model::Scene& scene);

// Where a command's bed comes from: `file` if it exists, else prepared and saved there.
// A bed given explicitly (`given`) must exist. A bed read from a file must have been
// prepared for this scene (its fingerprint), else InvalidParameter("bed"); with
// `reprepare_other`, such a bed is prepared again instead (a cache, as `dem bench` keeps).
// Every check that needs no simulation (preflight) runs before any preparation.
struct BedSource {
  std::filesystem::path file;
  bool given = false;
  bool reprepare_other = false;
};
model::Bed open_or_prepare_bed(const model::Scene& scene, const BedSource& source, int threads, const Progress& progress = {});

}  // namespace addedmass::dem
