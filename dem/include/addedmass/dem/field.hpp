#pragma once
// The grains' velocity field around the intruder, sampled during a run (scene [field]) into
// the sums of field.csv (model/records.hpp, which says what they are).
#include "addedmass/model/grains.hpp"
#include "addedmass/model/records.hpp"

namespace addedmass::dem {

// Adds one sample of the grains (in any order) around an intruder at (x, y) moving at
// speed U > 0 along +x, into the given batch of `sums`.
void sample_field(model::FieldSums& sums, const model::GrainState& grains, double x, double y, double speed, long batch);

// The same around a sphere at (x, y, z), axisymmetric about its line of motion: theta from
// +x in each grain's meridian plane, e_theta toward increasing theta, so that potential
// flow gives A_r = (R/r)^3 and A_theta = (R/r)^3 / 2. Across a periodic width (period_z > 0)
// a grain counts at its nearest image in z. lower_half: grains below y only.
void sample_sphere_field(model::FieldSums& sums, const model::GrainState& grains, double x, double y, double z, double period_z, double speed,
                         long batch);

}  // namespace addedmass::dem
