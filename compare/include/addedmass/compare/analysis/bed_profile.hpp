#pragma once
// The bed around a steady intruder, snapshot by snapshot (a run's VTK snapshots, scene
// [output] snapshot_interval): the heap of grains it pushes ahead, the packing in front of
// it, and the drag it felt there, against its travel. What makes the steady drag grow
// along a run: a heap that builds up, grains compacted ahead, or neither.
#include <filesystem>
#include <vector>

namespace addedmass::compare {

// One snapshot's grains (centres and radii [m]) and the intruder's centre and diameter.
struct BedSnapshot {
  double time = 0.0;  // [s]
  std::vector<double> x, y, radius;
  double intruder_x = 0.0, intruder_y = 0.0, intruder_diameter = 0.0;
};

// The free surface as columns of width `column` [m] over [0, length): in each, the top of
// its highest grain (y + r); NaN where a column holds no grain.
std::vector<double> surface_columns(const BedSnapshot& s, double length, double column);

struct BedProfileSample {
  double time = 0.0;           // [s]
  double travel_over_D = 0.0;  // the intruder's travel since the first snapshot, in D
  // The free surface above its undisturbed height (the first snapshot's median away from
  // the intruder), in D: the highest column within 3 D ahead of the intruder's centre, and
  // the heap's area over [x, x + 4 D] (the positive parts), in D^2.
  double heap_height_over_D = 0.0, heap_area_over_D2 = 0.0;
  // The grains' area fraction in the D x D box just ahead of the intruder (from its front,
  // at its height), and in the same box of the first snapshot, before the intruder came.
  double packing_ahead = 0.0, packing_before = 0.0;
  // The drag -F_x averaged over the force blocks within half a snapshot interval of travel
  // about the snapshot [N], and over rho g h D d with the nominal rho.
  double drag = 0.0, drag_over_scale = 0.0;
};

// From the first and the current snapshot (grains that left the box are those that moved).
BedProfileSample profile_snapshot(const BedSnapshot& first, const BedSnapshot& now, double length, double grain_diameter);

struct BedProfile {
  std::vector<BedProfileSample> samples;
  double undisturbed_surface = 0.0;  // [m] above the floor
  double force_scale = 0.0;          // rho g h D d, nominal rho [N]
};

// A finished run with snapshots: its scene, forces.csv and snapshots/*.vtp. Throws
// InvalidParameter naming the file when the run has fewer than two snapshots or one cannot
// be read.
BedProfile read_bed_profile(const std::filesystem::path& run_directory);

// One .vtp file of dem's SnapshotWriter: its points and radii.
BedSnapshot read_snapshot_points(const std::filesystem::path& file);

}  // namespace addedmass::compare
