#pragma once
// The velocity field measured in a run (dem/field.hpp), projected on the paper's model
// u/U = A_r(r) cos(theta) e_r + A_theta(r) sin(theta) e_theta, and the C_AM it implies:
// once from Eq. (1) at the fitted decay length, once by quadrature of the measured
// amplitudes themselves (theory's tabulated field). This goes beyond the paper, which
// borrowed its field from experiments: it asks whether the model explains its own DEM.
#include <filesystem>
#include <vector>

#include "addedmass/dem/field.hpp"

namespace addedmass::compare {

struct RingAmplitude {
  double r_over_D = 0.0;  // ring centre
  double radial = 0.0, radial_error = 0.0;       // A_r, standard error over batches
  double azimuthal = 0.0, azimuthal_error = 0.0; // A_theta
  double count = 0.0;     // grain samples in the ring
};

struct MeasuredField {
  std::vector<RingAmplitude> rings;  // rings holding grains, pooled over batches
  // lambda / D from ln A_r = a - (r - R) / lambda, fitted over the near field: the rings
  // from the intruder's first layer of grains out to where A_r has fallen by e from the
  // first of them (at least three); error from the same fit per batch.
  double alpha = 0.0, alpha_error = 0.0;
  double amplitude = 0.0;             // exp(a): A_r extrapolated to r = R (the model: 1)
  std::size_t fit_first = 0;          // the first fitted ring (of `rings`)
  std::size_t fit_rings = 0;          // how many were fitted
  double cam_eq1 = 0.0, cam_eq1_error = 0.0;      // Eq. (1) at the fitted alpha
  double cam_table = 0.0, cam_table_error = 0.0;  // quadrature of the measured A_r, A_theta
  // The field's dilation against its shear over the fitted rings: the ratio of the angular
  // rms of div u to that of the shear rate, area-weighted (0 for Eq. (1)'s divergence-free
  // field; of order 1 around a disk pulled through grains, Seguin et al., PRE 93, 012904,
  // 2016), jackknifed over batches.
  double dilation_to_shear = 0.0, dilation_to_shear_error = 0.0;
  long batches = 0;
  int dimension = 2;                  // 2: a disk or a cylinder; 3: a sphere
  double samples = 0.0;               // grain samples in all
  // A decay length whose batches scatter by half of it or more is not resolved: reported,
  // but not drawn or fitted across sizes.
  bool resolved() const { return alpha_error < 0.5 * alpha; }
  double complete_radius = 0.0;       // r/D within which every ring lies inside the bed
};

// From a sampler's sums (rings x batches). Only rings inside `complete_radius` (r/D) enter
// the fit and the quadrature: beyond it a ring crosses the free surface or the floor, holds
// grains on part of its circle only, and the model of an unbounded medium no longer applies
// (the quadrature continues the field by an exponential tail of the fitted length instead).
// The decay is fitted from r - R = first_layer (in D; a grain diameter: the layer that
// slides with the intruder is left out) on; the quadrature takes every ring.
// Throws InvalidParameter if too few rings hold grains or A_r does not decay.
// dimension 3: a sphere's axisymmetric field (dem::sample_sphere_field), its C_AM the
// sphere's; the dilation-to-shear ratio is the plane field's and stays 0 there.
MeasuredField analyse_field(const model::FieldSums& sampler, const model::FieldSpec& spec,
                            double complete_radius = 1e300, double first_layer = 0.0, int dimension = 2);
// lambda = a D + b d fitted to decay lengths measured at several sizes: lambda/D = a + b d/D,
// weighted by the errors of lambda/D (the paper's law, ref. [8]: a = 1/4, b = 2). chi^2 over
// points - 2 degrees of freedom; where it exceeds 1 the errors are scaled by its root.
struct DecayLengthLaw {
  double a = 0.0, a_error = 0.0;  // lambda per D
  double b = 0.0, b_error = 0.0;  // lambda per d
  double covariance = 0.0;        // cov(a, b), scaled as the errors
  double chi2 = 0.0;
  long points = 0;
};
// Throws InvalidParameter if fewer than three points, sizes of unequal length, or an error
// that is not positive.
DecayLengthLaw fit_decay_length_law(const std::vector<double>& d_over_D, const std::vector<double>& alpha,
                                    const std::vector<double>& alpha_error);

// From a finished run's directory (read_force_record) and its field.csv; the complete
// radius is the smaller of the intruder's depth and its height above the floor, over D
// (the height alone when the run sampled the lower half), the first layer d/D.
// Throws InvalidParameter naming the file.
MeasuredField read_measured_field(const std::filesystem::path& run_directory);

}  // namespace addedmass::compare
