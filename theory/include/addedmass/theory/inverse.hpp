#pragma once
// From a measured C_AM back to alpha = lambda/D, for the exponential field.
//
// C_AM(alpha) is convex on alpha > 0 (second derivative 1/(2a^3) + 3 > 0 in 2D), with one
// minimum: ~1.16477 at alpha ~ 0.3190 for the cylinder, ~0.5693 at alpha ~ 0.2016 for the
// sphere. A value above the minimum has two solutions, one on each branch; the minimum
// has one; a value below it has none (the paper's DEM value 0.8 at D = 15 d is below the
// 2D minimum: no exponential field of this family explains it).
#include <vector>

#include "addedmass/theory/closed_form.hpp"

namespace addedmass::theory {

struct CamMinimum {
  double alpha;
  double cam;
};
// The minimum of C_AM(alpha), to full double precision.
CamMinimum cam_minimum(int dimension);

struct InverseSolution {
  double alpha;
  double grain_over_body_diameter;  // d/D under the size-ratio law (negative: no grain size)
  bool small_alpha_branch;          // alpha below the minimum's
};

// All solutions, in increasing alpha. Throws InvalidParameter for a non-finite or
// non-positive cam or a bad dimension, and NoSolution below the minimum (the message
// gives the minimum).
std::vector<InverseSolution> invert_cam(double cam, int dimension, const SizeRatioLaw& law = {});

}  // namespace addedmass::theory
