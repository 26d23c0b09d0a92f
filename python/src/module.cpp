// addedmass._core: the libraries as Python sees them. A thin layer, no second
// implementation: every number comes from theory/, dem/ or compare/, and every refusal is
// theirs (core::InvalidParameter -> ValueError naming the parameter). The Python modules
// beside it (python/addedmass/) give these functions their NumPy and pandas faces.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <omp.h>

#include <cmath>
#include <exception>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "addedmass/compare/analysis/estimators.hpp"
#include "addedmass/compare/analysis/field.hpp"
#include "addedmass/compare/analysis/kernel.hpp"
#include "addedmass/compare/analysis/report.hpp"
#include "addedmass/compare/study/launcher.hpp"
#include "addedmass/compare/study/plan.hpp"
#include "addedmass/compare/study/sweep.hpp"
#include "addedmass/core/files.hpp"
#include "addedmass/model/summary.hpp"
#include "addedmass/core/checksum.hpp"
#include "addedmass/core/error.hpp"
#include "addedmass/dem/bed.hpp"
#include "addedmass/dem/run.hpp"
#include "addedmass/model/scene.hpp"
#include "addedmass/theory/closed_form.hpp"
#include "addedmass/theory/drag.hpp"
#include "addedmass/theory/inverse.hpp"
#include "addedmass/theory/quadrature.hpp"
#include "addedmass/theory/velocity_field.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;
using namespace addedmass;

namespace {

// JSON from the libraries' writers, as Python objects (full precision: dump() writes each
// double in its shortest round-trip form).
py::object to_python(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

// A field given by a Python callable f(r_over_D) -> (A_r, A_theta), in the scale-free
// variable t = (r - R) / l with l = length_over_diameter * D. The callable runs with the
// GIL held (the quadrature calls it from this thread); an exception it raises is kept and
// re-raised once the quadrature returns, never thrown through GSL's C frames.
class PythonField final : public theory::VelocityField {
 public:
  PythonField(py::function f, int dimension, double length_over_diameter)
      : f_(std::move(f)), dimension_(dimension), length_over_diameter_(length_over_diameter) {}
  std::string name() const override { return "python"; }
  int dimension() const override { return dimension_; }
  double length_over_radius() const override { return 2.0 * length_over_diameter_; }
  theory::RadialAmplitudes amplitudes(double t) const override {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (error_) return {nan, nan};
    try {
      const py::tuple a = f_(0.5 + length_over_diameter_ * t);
      if (a.size() != 2) throw core::InvalidParameter("field", "the callable must return (A_r, A_theta)");
      return {a[0].cast<double>(), a[1].cast<double>()};
    } catch (...) {
      error_ = std::current_exception();
      return {nan, nan};
    }
  }
  void rethrow() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  py::function f_;
  int dimension_;
  double length_over_diameter_;
  mutable std::exception_ptr error_;
};

py::dict quadrature_dict(const theory::QuadratureResult& r) {
  py::dict d;
  d["cam"] = r.cam;
  d["error_estimate"] = r.error_estimate;
  d["evaluations"] = r.evaluations;
  d["seconds"] = r.seconds;
  d["method"] = std::string(theory::method_name(r.method));
  d["converged"] = r.converged;
  d["message"] = r.message;
  return d;
}

theory::QuadratureOptions quadrature_options(double tolerance) {
  theory::QuadratureOptions o;
  o.relative_tolerance = tolerance;
  return o;
}

void require_dimension(int dim) {
  if (dim != 2 && dim != 3) throw core::InvalidParameter("dim", "must be 2 (cylinder) or 3 (sphere), got " + std::to_string(dim));
}

theory::FieldTable::Interpolation parse_interpolation(const std::string& s) {
  using I = theory::FieldTable::Interpolation;
  if (s == "linear") return I::linear;
  if (s == "cspline") return I::cspline;
  if (s == "akima") return I::akima;
  if (s == "steffen") return I::steffen;
  throw core::InvalidParameter("interpolation", "must be linear, cspline, akima or steffen, got \"" + s + "\"");
}

theory::FieldTable::Tail parse_tail(const std::string& s) {
  using T = theory::FieldTable::Tail;
  if (s == "zero") return T::zero;
  if (s == "exponential") return T::exponential;
  if (s == "power") return T::power;
  throw core::InvalidParameter("tail", "must be zero, exponential or power, got \"" + s + "\"");
}

theory::Layer make_layer(double grain_diameter, double body_diameter, double depth, double density, double gravity) {
  theory::Layer l{grain_diameter, body_diameter, depth, density, gravity};
  l.validate();
  return l;
}

// The analysis windows, checked as the CLI's --skip, --end-margin, --relaxation-time and
// --baseline-length are.
compare::WindowOptions window_options(double skip, double end_margin, double relaxation_time = 0.0, double baseline_length = 0.0) {
  core::require_nonnegative_finite(skip, "skip");
  core::require_nonnegative_finite(end_margin, "end_margin");
  core::require_nonnegative_finite(relaxation_time, "relaxation_time");
  core::require_nonnegative_finite(baseline_length, "baseline_length");
  if (baseline_length > 0.0 && relaxation_time == 0.0)
    throw core::InvalidParameter("baseline_length", "applies on one clock only: give relaxation_time too");
  compare::WindowOptions w;
  w.skip_start = skip;
  w.end_margin = end_margin;
  w.relaxation_time = relaxation_time;
  w.baseline_length = baseline_length;
  return w;
}

py::array_t<double> column(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// The columns as one N x dim array, a grain per row.
py::array_t<double> rows(const std::vector<const std::vector<double>*>& columns) {
  const auto n = static_cast<py::ssize_t>(columns.front()->size()), dim = static_cast<py::ssize_t>(columns.size());
  py::array_t<double> a({n, dim});
  auto view = a.mutable_unchecked<2>();
  for (py::ssize_t j = 0; j < dim; ++j)
    for (py::ssize_t i = 0; i < n; ++i) view(i, j) = (*columns[static_cast<std::size_t>(j)])[static_cast<std::size_t>(i)];
  return a;
}

py::dict bed_dict(const model::Bed& bed) {
  const model::GrainState& g = bed.grains;
  const bool spheres = !g.z.empty();
  py::dict grains;
  grains["x"] = column(g.x);
  grains["y"] = column(g.y);
  grains["vx"] = column(g.vx);
  grains["vy"] = column(g.vy);
  if (spheres) {
    grains["z"] = column(g.z);
    grains["vz"] = column(g.vz);
  }
  // The same as rows of (x, y[, z]) and (vx, vy[, vz]).
  grains["position"] = spheres ? rows({&g.x, &g.y, &g.z}) : rows({&g.x, &g.y});
  grains["velocity"] = spheres ? rows({&g.vx, &g.vy, &g.vz}) : rows({&g.vx, &g.vy});
  grains["radius"] = column(g.radius);
  py::dict m;
  m["surface_height"] = bed.measures.surface_height;
  m["surface_fraction"] = bed.measures.surface_fraction;
  m["mass_density"] = bed.measures.mass_density;
  m["intruder_depth"] = bed.measures.intruder_depth;
  m["settle_time"] = bed.measures.settle_time;
  m["settled"] = bed.measures.settled;
  m["contacts"] = bed.measures.contacts;
  py::dict d;
  d["grains"] = grains;
  d["measures"] = m;
  d["intruder"] = py::dict(py::arg("x") = bed.intruder.x, py::arg("y") = bed.intruder.y, py::arg("radius") = bed.intruder.radius);
  if (spheres) d["intruder"]["z"] = bed.intruder.z;
  d["fingerprint"] = bed.fingerprint;
  return d;
}

// theory: Eq. (1) and the size-ratio law, and the C_AM integral of any field.
void register_closed_forms_and_quadrature(py::module_& t) {
  t.def("cam_exponential", py::vectorize(+[](double alpha, int dim) { return theory::cam_exponential(alpha, dim); }), py::arg("alpha"), py::arg("dim"));
  t.def("alpha_of_d_over_D", py::vectorize(+[](double x, double a0, double a1) { return theory::SizeRatioLaw{a0, a1}.alpha(x); }), py::arg("d_over_D"),
        py::arg("alpha0"), py::arg("alpha1"));
  t.def(
      "integrate_exponential",
      [](double alpha, int dim, const std::string& method, double tol) {
        const auto field = theory::make_exponential_field(alpha, dim);
        return quadrature_dict(theory::integrate_cam(*field, theory::parse_method(method), quadrature_options(tol)));
      },
      py::arg("alpha"), py::arg("dim"), py::arg("method"), py::arg("tol"));
  t.def(
      "integrate_potential",
      [](int dim, const std::string& method, double tol) {
        require_dimension(dim);
        const auto field = theory::make_potential_field(dim);
        return quadrature_dict(theory::integrate_cam(*field, theory::parse_method(method), quadrature_options(tol)));
      },
      py::arg("dim"), py::arg("method"), py::arg("tol"));
  t.def(
      "integrate_callable",
      [](py::function f, int dim, double length_over_diameter, const std::string& method, double tol) {
        require_dimension(dim);
        core::require_positive_finite(length_over_diameter, "length_over_diameter");
        const PythonField field(std::move(f), dim, length_over_diameter);
        const auto r = theory::integrate_cam(field, theory::parse_method(method), quadrature_options(tol));
        field.rethrow();
        return quadrature_dict(r);
      },
      py::arg("field"), py::arg("dim"), py::arg("length_over_diameter"), py::arg("method"), py::arg("tol"));
  t.def(
      "integrate_table",
      [](std::vector<double> r, std::vector<double> a_r, std::vector<double> a_theta, int dim, const std::string& interpolation, const std::string& tail,
         double tail_length, double tail_exponent, const std::string& method, double tol) {
        theory::FieldTable table;
        table.dimension = dim;
        table.radius_over_diameter = std::move(r);
        table.radial = std::move(a_r);
        table.azimuthal = std::move(a_theta);
        table.interpolation = parse_interpolation(interpolation);
        table.tail = parse_tail(tail);
        table.tail_length_over_diameter = tail_length;
        table.tail_exponent = tail_exponent;
        table.validate();
        const auto field = theory::make_tabulated_field(std::move(table));
        return quadrature_dict(theory::integrate_cam(*field, theory::parse_method(method), quadrature_options(tol)));
      },
      py::arg("r_over_D"), py::arg("A_r"), py::arg("A_theta"), py::arg("dim"), py::arg("interpolation"), py::arg("tail"), py::arg("tail_length_over_D"),
      py::arg("tail_exponent"), py::arg("method"), py::arg("tol"));
}

// theory: the inverse of Eq. (1), the Conclusion's criteria and the displaced volume.
void register_inverse_and_criteria(py::module_& t) {
  t.def(
      "invert",
      [](double cam, int dim, double alpha0, double alpha1) {
        require_dimension(dim);
        if (!std::isfinite(alpha0)) throw core::InvalidParameter("alpha0", "must be finite");
        if (!std::isfinite(alpha1) || alpha1 == 0.0) throw core::InvalidParameter("alpha1", "must be finite and non-zero");
        const theory::SizeRatioLaw law{alpha0, alpha1};
        const auto solutions = theory::invert_cam(cam, dim, law);
        const theory::CamMinimum minimum = theory::cam_minimum(dim);
        // The keys of `addedmass theory invert --json`.
        py::list alphas, d_over_D, branches;
        for (const auto& s : solutions) {
          alphas.append(s.alpha);
          d_over_D.append(s.grain_over_body_diameter >= 0.0 ? py::object(py::float_(s.grain_over_body_diameter)) : py::object(py::none()));
          branches.append(s.small_alpha_branch ? "small-alpha" : "large-alpha");
        }
        py::dict d;
        d["cam"] = cam;
        d["dim"] = dim;
        d["alphas"] = alphas;
        d["d_over_D"] = d_over_D;
        d["branches"] = branches;
        d["minimum"] = py::dict(py::arg("alpha") = minimum.alpha, py::arg("cam") = minimum.cam);
        d["law"] = py::dict(py::arg("alpha0") = alpha0, py::arg("alpha1") = alpha1);
        return d;
      },
      py::arg("cam"), py::arg("dim"), py::arg("alpha0"), py::arg("alpha1"));
  t.def(
      "criteria",
      [](double speed, double d, double D, double h, double rho, double g, double cam) {
        const theory::Layer layer = make_layer(d, D, h, rho, g);
        core::require_nonnegative_finite(speed, "speed");
        core::require_positive_finite(cam, "cam");
        const auto k = theory::added_mass_criteria(speed, layer, cam);
        // The keys of `addedmass theory criteria --json`.
        py::dict out;
        out["speed"] = speed;
        out["froude"] = k.froude;
        out["crossover_froude"] = k.crossover_froude;
        out["regime"] = k.inertial_regime ? "inertial" : "quasistatic";
        out["cam"] = cam;
        out["gamma_quasistatic"] = k.gamma_quasistatic;
        out["gamma_inertial"] = k.gamma_inertial;
        out["gamma_threshold"] = k.gamma_threshold;
        out["g_h_over_D"] = k.simple_quasistatic;
        out["U2_over_D"] = k.simple_inertial;
        return out;
      },
      py::arg("speed"), py::arg("grain_diameter"), py::arg("body_diameter"), py::arg("depth"), py::arg("density"), py::arg("gravity"), py::arg("cam"));
  t.def("displaced_volume", [](double d, double D) { return theory::displaced_volume(make_layer(d, D, 15.5e-3, 1000.0, 10.0)); }, py::arg("grain_diameter"),
        py::arg("body_diameter"));
}

// theory: the steady drag laws and the unsteady force of a ramp.
void register_drag(py::module_& t) {
  t.def(
      "steady_drag",
      [](py::array_t<double> speed, double d, double D, double h, double rho, double g, const std::string& model) {
        const theory::Layer layer = make_layer(d, D, h, rho, g);
        const theory::DragModel drag = theory::parse_drag_model(model);
        return py::vectorize([&](double u) {
          core::require_nonnegative_finite(u, "speed");
          return theory::steady_drag(u, layer, drag);
        })(speed);
      },
      py::arg("speed"), py::arg("grain_diameter"), py::arg("body_diameter"), py::arg("depth"), py::arg("density"), py::arg("gravity"), py::arg("model"));
  t.def(
      "unsteady_force",
      [](double u_i, double u_f, double gamma, double t_a, double d, double D, double h, double rho, double g, double cam, const std::string& model,
         double t_begin, double t_end, int samples, double lag_time) {
        const theory::Layer layer = make_layer(d, D, h, rho, g);
        const theory::VelocityProgram program{u_i, u_f, gamma, t_a};
        program.validate();
        const auto rows = theory::unsteady_force(program, layer, cam, theory::parse_drag_model(model), {}, t_begin, t_end, samples, lag_time);
        std::vector<double> time, speed, acceleration, steady, added, total;
        for (const auto& s : rows) {
          time.push_back(s.time);
          speed.push_back(s.speed);
          acceleration.push_back(s.acceleration);
          steady.push_back(s.steady);
          added.push_back(s.added_mass);
          total.push_back(s.total);
        }
        py::dict d_out;
        d_out["t_s"] = column(time);
        d_out["U_m_s"] = column(speed);
        d_out["dUdt_m_s2"] = column(acceleration);
        d_out["F_S_N"] = column(steady);
        d_out["F_AM_N"] = column(added);
        d_out["F_N"] = column(total);
        d_out["F_AM_ramp_estimate_N"] = theory::ramp_added_mass_estimate(program, layer, cam, theory::parse_drag_model(model), {}, lag_time);
        return d_out;
      },
      py::arg("initial_speed"), py::arg("final_speed"), py::arg("acceleration"), py::arg("ramp_start"), py::arg("grain_diameter"), py::arg("body_diameter"),
      py::arg("depth"), py::arg("density"), py::arg("gravity"), py::arg("cam"), py::arg("model"), py::arg("t_begin"), py::arg("t_end"), py::arg("samples"), py::arg("lag_time"));
}

// dem: scenes, read from text or a file, and what they derive.
void register_scene(py::module_& d) {
  py::class_<model::Scene>(d, "Scene")
      .def_property_readonly("text", [](const model::Scene& s) { return model::format_scene(s); })
      .def_property_readonly("name", [](const model::Scene& s) { return s.name; })
      .def_property_readonly("dimension", [](const model::Scene& s) { return s.dimension; })
      .def_property_readonly("planned_steps", [](const model::Scene& s) { return model::planned_steps(s); })
      .def_property_readonly("derived", [](const model::Scene& s) {
        const model::Derived x = model::derive(s);
        py::dict out;
        out["stiffness"] = x.stiffness;
        out["grain_mass"] = x.grain_mass;
        out["grain_density"] = x.grain_density;
        out["nominal_density"] = x.nominal_density;
        out["damping"] = x.damping;
        out["beta"] = x.beta;
        out["contact_time"] = x.contact_time;
        out["time_step"] = x.time_step;
        out["grains"] = x.grains;
        return out;
      });
  d.def("parse_scene", [](const std::string& text, const std::string& name) { return model::parse_scene(text, name); }, py::arg("text"), py::arg("name"));
  d.def("read_scene", [](const fs::path& file) { return model::read_scene(file); }, py::arg("file"));
  d.def("scene_keys_markdown", &model::scene_keys_markdown);
}

// dem: a bed prepared and a run made, the GIL released while they work.
void register_beds_and_runs(py::module_& d) {
  py::class_<model::Bed>(d, "Bed").def_property_readonly("state", &bed_dict).def_property_readonly("grains", [](const model::Bed& b) { return b.grains.size(); });
  d.def(
      "prepare",
      [](const model::Scene& scene, const std::optional<fs::path>& file, int threads, const std::function<void(double, double)>& progress) {
        py::gil_scoped_release release;
        const dem::Progress p =
            progress ? dem::Progress([progress](const dem::SettlingProgress& s) { progress(s.time, s.fraction); }) : dem::Progress{};
        if (file) return dem::open_or_prepare_bed(scene, {*file, false}, threads, p);
        return dem::prepare_bed(scene, dem::thread_count(threads, scene), p);
      },
      py::arg("scene"), py::arg("file"), py::arg("threads"), py::arg("progress"));
  d.def(
      "run",
      [](const model::Scene& scene, const model::Bed& bed, const fs::path& out_dir, int threads, bool resume, std::optional<long> stop_after,
         const std::function<void(long, double)>& progress) {
        dem::RunOptions o;
        o.out_dir = out_dir;
        o.threads = threads;
        o.resume = resume;
        o.stop_after = stop_after;
        o.quiet = true;
        o.provenance = "the Python package: addedmass.dem.run(...)";
        if (progress) o.progress = progress;
        dem::require_resumable(out_dir, resume);
        dem::RunResult r;
        {
          // The run installs its own SIGINT handler: Ctrl-C stops it with a checkpoint.
          py::gil_scoped_release release;
          r = dem::run_scene(scene, bed, o);
        }
        py::dict out;
        out["completed"] = r.completed;
        out["steps"] = r.steps;
        out["steps_computed"] = r.steps_computed;
        out["wall_seconds"] = r.wall_seconds;
        out["cpu_seconds"] = r.cpu_seconds;
        out["grain_steps_per_second"] = r.grain_steps_per_second;
        return out;
      },
      py::arg("scene"), py::arg("bed"), py::arg("out_dir"), py::arg("threads"), py::arg("resume"), py::arg("stop_after"), py::arg("progress"));
}

// compare: the estimators on run directories, each the command line's JSON.
// The Python package's steady_law= text as the library's law.
compare::SteadyLaw steady_law(const std::string& name) {
  if (name == "linear") return compare::SteadyLaw::linear;
  if (name == "quadratic") return compare::SteadyLaw::quadratic;
  throw core::InvalidParameter("steady_law", "must be quadratic or linear, got \"" + name + "\"");
}

void register_compare(py::module_& c) {
  c.def("check_seal", [](const fs::path& file) { return core::unseal_text(core::read_input_file(file, "record"), file.string()); }, py::arg("file"));
  c.def(
      "steady",
      [](const fs::path& run, double skip, double end_margin) {
        const compare::WindowOptions w = window_options(skip, end_margin);
        nlohmann::json j = compare::to_json(compare::steady_force(compare::read_force_record(run), w));
        j["run"] = run.string();
        return to_python(j);
      },
      py::arg("run"), py::arg("skip"), py::arg("end_margin"));
  c.def(
      "unsteady",
      [](const std::vector<fs::path>& runs, double skip, double end_margin, double relaxation_time, double baseline_length, const std::string& law_name) {
        const compare::WindowOptions w = window_options(skip, end_margin, relaxation_time, baseline_length);
        if (runs.empty()) throw core::InvalidParameter("runs", "at least one ramp run is needed");
        const auto law = steady_law(law_name);
        std::vector<compare::AddedMassMeasurement> all;
        nlohmann::json list = nlohmann::json::array();
        for (const auto& dir : runs) {
          all.push_back(compare::added_mass_force(compare::read_force_record(dir), w, law));
          nlohmann::json run = compare::to_json(all.back());
          run["run"] = dir.string();
          list.push_back(run);
        }
        // The object of `addedmass compare unsteady --json`.
        nlohmann::json j = compare::unsteady_fits(all, law);
        j["runs"] = list;
        return to_python(j);
      },
      py::arg("runs"), py::arg("skip"), py::arg("end_margin"), py::arg("relaxation_time"), py::arg("baseline_length"), py::arg("steady_law"));
  c.def("field", [](const fs::path& run) { return to_python(compare::to_json(compare::read_measured_field(run))); }, py::arg("run"));
  c.def(
      "kernel",
      [](const std::vector<fs::path>& runs, const std::vector<fs::path>& checks, double skip, double end_margin, double relaxation_time,
         double baseline_length, const std::string& law_name, bool two_times) {
        const compare::WindowOptions w = window_options(skip, end_margin, relaxation_time, baseline_length);
        std::vector<compare::ForceRecord> records, checked;
        for (const auto& dir : runs) records.push_back(compare::read_force_record(dir));
        for (const auto& dir : checks) checked.push_back(compare::read_force_record(dir));
        const auto law = steady_law(law_name);
        const compare::KernelFit fit = compare::fit_response_kernel(records, w, law);
        std::vector<compare::KernelCheck> results;
        for (const auto& r : checked) results.push_back(compare::check_kernel(fit, r, w, law));
        nlohmann::json j = compare::to_json(fit, results);  // what `compare kernel --json [--two-times]` prints
        if (two_times) j["two_times"] = compare::to_json(compare::fit_two_time_kernel(records, fit, w, law));
        return to_python(j);
      },
      py::arg("runs"), py::arg("checks"), py::arg("skip"), py::arg("end_margin"), py::arg("relaxation_time"), py::arg("baseline_length"),
      py::arg("steady_law"), py::arg("two_times"));
  c.def("read_summary", [](const fs::path& file) { return to_python(model::to_json(model::read_summary(file))); }, py::arg("file"));
  c.def(
      "sweep_plan",
      [](const fs::path& sweep_file, const std::optional<fs::path>& cache, bool from_nothing, std::optional<double> throughput,
         const fs::path& reference) {
        const compare::Sweep sweep = compare::read_sweep(sweep_file);
        const fs::path root = cache ? *cache : compare::default_cache(sweep_file);
        core::require_writable_directory(root);
        return to_python(compare::plan_json(sweep, compare::RunCache(root), throughput, omp_get_num_procs(), from_nothing, reference));
      },
      py::arg("sweep_file"), py::arg("cache"), py::arg("from_nothing"), py::arg("throughput"), py::arg("reference"));
  c.def(
      "sweep",
      [](const fs::path& sweep_file, const std::optional<fs::path>& cache) {
        const compare::Sweep sweep = compare::read_sweep(sweep_file);
        const fs::path root = cache ? *cache : compare::default_cache(sweep_file);
        core::require_writable_directory(root);
        compare::InProcessLauncher in_process;
        compare::SweepOptions options;
        options.quiet = true;
        options.launcher = &in_process;
        py::gil_scoped_release release;
        compare::run_sweep(sweep, compare::RunCache(root), options);
        return root;
      },
      py::arg("sweep_file"), py::arg("cache"));
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "addedmass's libraries (theory, dem, compare) for the Python package; use the addedmass package, not this module";
  // Refusals keep their parameter's name: InvalidParameter is a std::invalid_argument, which
  // pybind11 raises as ValueError with the library's message ("grains.diameter: ...").
  py::register_exception<core::NoSolution>(m, "NoSolution", PyExc_ValueError);
  // A bed's preparation stopped by Ctrl-C with its checkpoint saved: the same call continues it.
  py::register_exception<dem::PreparationStopped>(m, "PreparationStopped", PyExc_KeyboardInterrupt);

  py::module_ theory_module = m.def_submodule("theory");
  register_closed_forms_and_quadrature(theory_module);
  register_inverse_and_criteria(theory_module);
  register_drag(theory_module);
  py::module_ dem_module = m.def_submodule("dem");
  register_scene(dem_module);
  register_beds_and_runs(dem_module);
  py::module_ compare_module = m.def_submodule("compare");
  register_compare(compare_module);
}
