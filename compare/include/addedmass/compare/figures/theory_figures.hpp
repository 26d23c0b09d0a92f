#pragma once
// The theory's own pictures: Fig. 4's theory curve (C_AM against d/D from Eq. (1) and its
// sphere analogue) and the work-precision diagram of every quadrature method, each as CSV
// under <out>/data/ with the command that made it and PNG and SVG under <out>/.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "addedmass/theory/closed_form.hpp"

namespace addedmass::compare {

struct TheoryCurve {
  std::filesystem::path csv, png, svg;
  double cam_at_small_ratio = 0.0;  // C_AM at d/D -> 0 (39/32 for the paper's law)
  double minimum_cam = 0.0, minimum_ratio = 0.0;
};
// d/D from 1e-3 to 1 at `points` values. Throws InvalidParameter("points", "alpha0") or
// OutputError (no gnuplot, an unwritable directory).
// `provenance`: the command that asked for it, written beside the data.
TheoryCurve draw_theory_curve(const std::filesystem::path& out_dir, const theory::SizeRatioLaw& law, int points,
                              const std::string& provenance);

struct WorkPrecisionReport {
  std::filesystem::path csv, summary_csv, png, svg;
  std::size_t quadratures = 0;
  int silently_wrong_raw = 0;                   // accepted beyond tolerance, raw radius
  std::vector<std::string> silently_wrong_in_t;  // the same in t: one line per group
};
// `quick`: every fourth decade of alpha, no repeated timing.
WorkPrecisionReport draw_work_precision(const std::filesystem::path& out_dir, bool quick, const std::string& provenance);

}  // namespace addedmass::compare
