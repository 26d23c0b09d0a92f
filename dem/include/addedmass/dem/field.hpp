#pragma once
// The grains' velocity field around the intruder, sampled during a run (scene [field]) into
// the sums of field.csv (model/records.hpp, which says what they are).
#include "addedmass/model/grains.hpp"
#include "addedmass/model/records.hpp"

namespace addedmass::dem {

// Adds one sample of the grains (in any order) around an intruder at (x, y) moving at
// speed U > 0 along +x, into the given batch of `sums`.
void sample_field(model::FieldSums& sums, const model::GrainState& grains, double x, double y, double speed, long batch);

}  // namespace addedmass::dem
