#pragma once
// Snapshots for ParaView: VTK XML PolyData (.vtp) of the grains (radius and velocity as
// point data; show them with the Glyph filter, scale by radius) and of the intruder in a
// file of its own, with .pvd files that index them by simulated time.
#include <filesystem>
#include <string>
#include <vector>

#include "addedmass/dem/engine.hpp"

namespace addedmass::dem {

class SnapshotWriter {
 public:
  explicit SnapshotWriter(std::filesystem::path directory);
  // Writes grains_NNNNNN.vtp and intruder_NNNNNN.vtp and rewrites the two .pvd indexes.
  void write(double time, const model::GrainState& grains, const model::KinematicDisk& intruder);
  int count() const { return static_cast<int>(times_.size()); }

 private:
  std::filesystem::path directory_;
  std::vector<double> times_;
};

// One .vtp document (exposed for tests); z and vz empty in 2D (written as 0).
std::string polydata(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& radius,
                     const std::vector<double>& vx, const std::vector<double>& vy, const std::vector<double>& z = {},
                     const std::vector<double>& vz = {});

}  // namespace addedmass::dem
