#pragma once
// The grains' velocity field around the intruder, sampled during a run (scene [field]).
//
// Each sample takes every grain within radius_max D of the intruder's centre: its offset
// (r, theta), theta from the direction of motion +x, and its lab-frame velocity over the
// intruder's speed U, split into u_r = u . e_r and u_theta = u . e_theta. The paper's model
// (Sec. V) is u/U = A_r(r) cos(theta) e_r + A_theta(r) sin(theta) e_theta; on each ring the
// least-squares amplitudes are A_r = sum u_r cos(theta) / sum cos^2(theta) and
// A_theta = sum u_theta sin(theta) / sum sin^2(theta), so the sampler keeps those four sums
// and the count per ring and batch. compare/ turns them into A_r(r), A_theta(r), lambda
// and a C_AM.
#include <string>
#include <vector>

#include "addedmass/dem/engine.hpp"
#include "addedmass/dem/scene.hpp"

namespace addedmass::dem {

struct RingSums {
  double count = 0, radial_cos = 0, cos_squared = 0, azimuthal_sin = 0, sin_squared = 0;
};

class FieldSampler {
 public:
  FieldSampler(const FieldSpec& spec, double body_diameter);
  // Adds one sample of the grains (in any order) around an intruder at (x, y) moving at
  // speed U > 0 along +x, into the given batch.
  void add(const GrainState& grains, double x, double y, double speed, long batch);
  long samples() const { return samples_; }
  // rings x batches sums, batch-major.
  const std::vector<RingSums>& sums() const { return sums_; }
  std::vector<RingSums>& sums() { return sums_; }
  long& samples() { return samples_; }
  double ring_inner(long ring) const;  // r/D
  double ring_outer(long ring) const;
  // The sums as CSV: batch, ring, r_inner_over_D, r_outer_over_D, and the five sums.
  std::string csv(const std::string& header) const;

 private:
  FieldSpec spec_;
  double diameter_;
  std::vector<RingSums> sums_;
  long samples_ = 0;
};

}  // namespace addedmass::dem
