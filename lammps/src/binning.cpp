#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <numbers>
#include <sstream>

#include "addedmass/core/files.hpp"
#include "addedmass/core/error.hpp"
#include "addedmass/core/format.hpp"
#include "addedmass/core/random.hpp"
#include "addedmass/model/summary.hpp"
#include "addedmass/lammps/deck.hpp"
#include "detail/deck_parts.hpp"

namespace addedmass::lammps {
namespace fs = std::filesystem;
using core::InvalidParameter;
using namespace detail;

namespace detail {
// Every number in a deck round-trips, in the shortest text that reads back to the same
// double (0.2, not 0.20000000000000001).
std::string round_trip(double v) { return core::shortest(v); }

double reduced_radius(double ri, double rj) { return ri * rj / (ri + rj); }

// |sqrt(R / R_bin) - 1| at both ends of the range R can take.
double deviation(double r_lo, double r_hi, double r_bin) {
  return std::max(std::abs(std::sqrt(r_lo / r_bin) - 1.0), std::abs(std::sqrt(r_hi / r_bin) - 1.0));
}
}  // namespace detail

int Binning::type_of(double diameter) const {
  if (diameters.size() == 1 || width <= 0.0) return 1;
  const auto i = static_cast<long>(std::floor((diameter - lower) / width));
  return static_cast<int>(std::clamp<long>(i, 0, static_cast<long>(diameters.size()) - 1)) + 1;
}

Binning bin_diameters(const std::vector<double>& radii, int types, double intruder_diameter) {
  if (types < 1 || types > 64) throw InvalidParameter("types", "must be between 1 and 64");
  if (radii.empty()) throw InvalidParameter("bed", "holds no grains");
  const auto [lo, hi] = std::minmax_element(radii.begin(), radii.end());
  const double d_lo = 2.0 * *lo, d_hi = 2.0 * *hi;
  Binning b;
  b.lower = d_lo;
  // Equal diameters need one type; otherwise the bins cover [d_min, d_max] exactly, the
  // largest grain falling in the last bin.
  const int n = d_hi > d_lo ? types : 1;
  b.width = (d_hi - d_lo) / n;
  for (int i = 0; i < n; ++i) b.diameters.push_back(d_lo + (i + 0.5) * b.width);
  const double R = intruder_diameter / 2;
  for (int i = 0; i < n; ++i) {
    const double ri_lo = (d_lo + i * b.width) / 2, ri_hi = (d_lo + (i + 1) * b.width) / 2, ri = b.diameters[i] / 2;
    b.max_wall_deviation = std::max(b.max_wall_deviation, deviation(ri_lo, ri_hi, ri));
    b.max_intruder_deviation = std::max(b.max_intruder_deviation,
                                        deviation(reduced_radius(ri_lo, R), reduced_radius(ri_hi, R), reduced_radius(ri, R)));
    for (int j = 0; j < n; ++j) {
      const double rj_lo = (d_lo + j * b.width) / 2, rj_hi = (d_lo + (j + 1) * b.width) / 2, rj = b.diameters[j] / 2;
      // R_eff grows with both radii: its extremes are at the bins' corners.
      b.max_pair_deviation = std::max(b.max_pair_deviation, deviation(reduced_radius(ri_lo, rj_lo), reduced_radius(ri_hi, rj_hi),
                                                                      reduced_radius(ri, rj)));
    }
  }
  return b;
}


}  // namespace addedmass::lammps
