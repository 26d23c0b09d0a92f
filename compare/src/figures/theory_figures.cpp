#include "addedmass/compare/figures/theory_figures.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "addedmass/core/files.hpp"
#include "detail/gnuplot.hpp"
#include "addedmass/core/error.hpp"
#include "addedmass/core/format.hpp"
#include "addedmass/theory/inverse.hpp"
#include "addedmass/theory/work_precision.hpp"

namespace addedmass::compare {
namespace fs = std::filesystem;
using core::InvalidParameter;

TheoryCurve draw_theory_curve(const fs::path& out_dir, const theory::SizeRatioLaw& law, int points, const std::string& provenance) {
  if (points < 2) throw InvalidParameter("points", "must be at least 2");
  if (!std::isfinite(law.alpha0) || !std::isfinite(law.alpha1)) throw InvalidParameter("alpha0", "must be finite");
  if (!detail::gnuplot_available()) throw core::OutputError("gnuplot not found on PATH");
  core::require_writable_directory(out_dir);
  const fs::path& dir = out_dir;
  std::ostringstream data;
  data << core::csv_header("C_AM against d/D, Eq. (1) (2D cylinder) and its sphere analogue, alpha = " + core::shortest(law.alpha0) +
                             " + " + core::shortest(law.alpha1) + " d/D", provenance)
       << core::shortest_numbers << "d_over_D,alpha,cam_cylinder,cam_sphere\n";
  const double lo = std::log10(1e-3), hi = 0.0;
  for (int i = 0; i < points; ++i) {
    const double ratio = std::pow(10.0, lo + (hi - lo) * i / (points - 1));
    const double a = law.alpha(ratio);
    data << ratio << "," << a << "," << theory::cam_exponential(a, 2) << "," << theory::cam_exponential(a, 3) << "\n";
  }
  const theory::CamMinimum m2 = theory::cam_minimum(2);
  const double min_ratio = law.grain_over_body_diameter(m2.alpha);
  std::ostringstream gp;
  gp << "set datafile separator ','\nset logscale xy\nset xrange [1e-3:1]\nset yrange [0.3:20]\n"
     << "set xlabel 'd/D'\nset ylabel 'C_{AM}'\nset key top left\nset grid\n"
     << "set label 1 sprintf('minimum %.4f at d/D = %.4f', " << m2.cam << ", " << min_ratio << ") at " << std::max(min_ratio, 1.1e-3)
     << ", " << m2.cam * 0.78 << " center\n"
     << "set arrow 1 from 0.1, graph 0 to 0.1, graph 1 nohead dt 3 lc 'gray'\n"
     << "plot 'fig4_theory.csv' using 1:($1<=0.1?$3:NaN) with lines lw 2 lc 'black' title 'Eq. (1), 2D cylinder (law measured for d/D <= 0.1)', \\\n"
     << "     '' using 1:($1>=0.1?$3:NaN) with lines lw 2 dt 2 lc 'black' title 'Eq. (1), extrapolated', \\\n"
     << "     '' using 1:4 with lines lw 1.5 lc 'blue' title '3D sphere, same field', \\\n"
     << "     1 with lines dt 2 lw 1.5 lc 'dark-red' title 'potential flow, cylinder (1)', \\\n"
     << "     0.5 with lines dt 2 lw 1.5 lc 'dark-blue' title 'potential flow, sphere (1/2)'\n";
  core::write_file_atomically(dir / "data" / "fig4_theory.csv", data.str());
  detail::draw_with_gnuplot(dir / "data", "fig4_theory", gp.str(), "900,650", 11, provenance);
  return {dir / "data" / "fig4_theory.csv", dir / "fig4_theory.png", dir / "fig4_theory.svg", theory::cam_exponential(law.alpha(0.0), 2),
          m2.cam, min_ratio};
}

WorkPrecisionReport draw_work_precision(const fs::path& out_dir, bool quick, const std::string& provenance) {
  if (!detail::gnuplot_available()) throw core::OutputError("gnuplot not found on PATH");
  core::require_writable_directory(out_dir);
  const fs::path& dir = out_dir;
  auto options = theory::WorkPrecisionOptions::defaults();
  if (quick) {
    options.alphas = {1e-12, 1e-8, 1e-4, 1.0, 1e4, 1e8, 1e12};
    options.seconds_per_point = 0.0;
  }
  const auto rows = theory::work_precision_study(options);
  std::ostringstream all;
  all << core::csv_header("C_AM of the exponential field by quadrature: error against run time. variable: t = (r - R)/lambda, or the naive raw radius r/R", provenance)
      << core::shortest_numbers
      << "method,variable,dim,alpha,tolerance,converged,error_estimate,error_vs_closed,error_vs_reference,seconds,evaluations,message\n";
  for (const auto& r : rows)
    all << theory::method_name(r.method) << "," << (r.raw_radius ? "raw-r" : "t") << "," << r.dimension << "," << r.alpha << ","
        << r.tolerance << "," << (r.converged ? 1 : 0) << "," << r.error_estimate << "," << r.error_vs_closed << ","
        << r.error_vs_reference << "," << r.seconds << "," << r.evaluations << ",\"" << r.message << "\"\n";
  std::ostringstream summary;
  summary << core::csv_header("summary of work_precision.csv: worst accepted error over alpha = 1e-12 ... 1e12", provenance) << core::shortest_numbers
          << "method,variable,dim,tolerance,worst_error,median_seconds,mean_evaluations,refused,silently_wrong,points\n";
  WorkPrecisionReport report;
  report.quadratures = rows.size();
  for (const theory::WorkPrecisionSummary& s : theory::summarise_work_precision(rows, options)) {
    summary << theory::method_name(s.method) << "," << (s.raw_radius ? "raw-r" : "t") << "," << s.dimension << "," << s.tolerance << ","
            << (std::isnan(s.worst_error) ? std::string("NaN") : core::shortest(s.worst_error)) << "," << s.median_seconds << ","
            << s.mean_evaluations << "," << s.refused << "," << s.silently_wrong << "," << s.points << "\n";
    if (s.raw_radius) {
      report.silently_wrong_raw += s.silently_wrong;
    } else if (s.silently_wrong > 0) {
      std::ostringstream line;
      line << theory::method_name(s.method) << " dim " << s.dimension << " tol " << s.tolerance << ": " << s.silently_wrong
           << " accepted results beyond the tolerance";
      report.silently_wrong_in_t.push_back(line.str());
    }
  }
  std::ostringstream gp;
  gp << "set datafile separator ','\nset logscale xy\nset format y '10^{%L}'\nset format x '10^{%L}'\n"
     << "set xlabel 'time per C_{AM} [s]'\nset ylabel 'worst accepted relative error, {/Symbol a} = 10^{-12} ... 10^{12}'\n"
     << "set key bottom right font ',8'\nset grid\nset yrange [1e-17:10]\n"
     << "set autoscale xfix\nset offsets graph 0.04, graph 0.04, 0, 0\n"  // each panel's x range fitted to its own times
     << "methods = 'gauss-laguerre gsl-qag gsl-qagiu boost-gauss-kronrod boost-exp-sinh auto'\n"
     << "set multiplot layout 2,2\n";
  for (const char* variable : {"t", "raw-r"})
    for (int dim : {2, 3})
      gp << "set title '" << (dim == 2 ? "2D cylinder" : "3D sphere") << ", "
         << (std::string(variable) == "t" ? "in t = (r - R)/{/Symbol l}" : "in the raw radius r/R (naive)") << "'\n"
         << "plot for [m in methods] 'work_precision_summary.csv' using "
         << "((strcol(1) eq m && strcol(2) eq '" << variable << "' && $3 == " << dim << ") ? $6 : NaN):5 "
         << "with linespoints pt 7 ps 0.6 title m, x/x*1e-14 with lines dt 3 lc 'gray' notitle\n";
  report.csv = dir / "data" / "work_precision.csv";
  report.summary_csv = dir / "data" / "work_precision_summary.csv";
  report.png = dir / "work_precision.png";
  report.svg = dir / "work_precision.svg";
  core::write_file_atomically(report.csv, all.str());
  core::write_file_atomically(report.summary_csv, summary.str());
  detail::draw_with_gnuplot(dir / "data", "work_precision", gp.str(), "1400,1000", 10, provenance);
  return report;
}

}  // namespace addedmass::compare
