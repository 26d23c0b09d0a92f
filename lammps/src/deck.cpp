#include "addedmass/lammps/deck.hpp"
#include "addedmass/dem/summary.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "addedmass/common/files.hpp"
#include "addedmass/core/binary.hpp"
#include "addedmass/core/error.hpp"
#include "addedmass/core/format.hpp"
#include "addedmass/core/random.hpp"

namespace addedmass::lammps {
namespace fs = std::filesystem;
using core::InvalidParameter;

namespace {

constexpr const char* kForceMagic = "# addedmass lammps force record 1";
constexpr const char* kCollisionMagic = "# addedmass lammps collision 1";

// Every number in a deck round-trips, in the shortest text that reads back to the same
// double (0.2, not 0.20000000000000001).
std::string round_trip(double v) { return core::shortest(v); }

double reduced_radius(double ri, double rj) { return ri * rj / (ri + rj); }

// |sqrt(R / R_bin) - 1| at both ends of the range R can take.
double deviation(double r_lo, double r_hi, double r_bin) {
  return std::max(std::abs(std::sqrt(r_lo / r_bin) - 1.0), std::abs(std::sqrt(r_hi / r_bin) - 1.0));
}

// The speed of the program at time t, as a LAMMPS expression in t (dem/run.cpp's
// program_speed).
std::string speed_expression(const dem::MotionSpec& m, const std::string& t) {
  if (m.program == dem::Program::constant) return round_trip(m.speed);
  // LAMMPS 2021 has no ternary(): the phases are selected by logical factors of 1 or 0,
  // which multiply and add exactly.
  const theory::VelocityProgram p = m.ramp();
  const double ta = p.start_time, tb = p.ramp_end();
  return "(" + t + "<=" + round_trip(ta) + ")*" + round_trip(p.initial_speed) + "+(" + t + ">" + round_trip(ta) + ")*(" + t + "<" +
         round_trip(tb) + ")*(" + round_trip(p.initial_speed) + "+" + round_trip(p.slope()) + "*(" + t + "-" + round_trip(ta) + "))+(" +
         t + ">=" + round_trip(tb) + ")*" + round_trip(p.final_speed);
}

}  // namespace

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

StepPlan plan_steps(const dem::Scene& scene, double intruder_x0, double dt) {
  // The loop of dem/run.cpp: the step from t_n = n dt moves the intruder by dt u(t_n + dt/2)
  // and belongs to the phase of its midpoint; the run ends when x reaches end L.
  StepPlan plan;
  const double end_x = scene.motion.end * scene.container.length;
  double x = intruder_x0;
  long n = 0;
  while (x < end_x) {
    const double t = static_cast<double>(n) * dt;
    const double u = dem::program_speed(scene.motion, t + 0.5 * dt);
    ++plan.phase_steps[static_cast<std::size_t>(dem::program_phase(scene.motion, t + 0.5 * dt))];
    x += dt * u;
    ++n;
    if (n > 4'000'000'000L) throw InvalidParameter("motion", "the intruder does not reach motion.end in 4e9 steps");
  }
  return plan;
}

namespace {

// What the decks of a scene share.
struct Setup {
  const dem::Scene& scene;
  dem::Derived derived;
  Binning binning;
  double intruder_mass;
  double r_max;
};

// The grains and the intruder as a read_data file; positions z = 0 in 2D.
std::string data_file(const Setup& s, const std::string& title, const std::vector<double>& x, const std::vector<double>& y,
                      const std::vector<double>& z, const std::vector<double>& radius, const std::vector<double>& vx,
                      const std::vector<double>& vy, const std::array<double, 3>& intruder, double top) {
  const dem::Scene& scene = s.scene;
  const bool three = scene.dimension == 3;
  const double d = scene.grains.diameter, L = scene.container.length, D = scene.intruder.diameter;
  const std::size_t n = x.size();
  const int intruder_type = static_cast<int>(s.binning.diameters.size()) + 1;
  std::ostringstream data;
  data << "LAMMPS data file: addedmass " << dem::project_version() << " " << title << " of scene \"" << scene.name << "\"\n\n"
       << n + 1 << " atoms\n" << intruder_type << " atom types\n\n"
       << "0 " << round_trip(L) << " xlo xhi\n0 " << round_trip(top + 2 * d) << " ylo yhi\n";
  if (three)
    data << "0 " << round_trip(*scene.container.width) << " zlo zhi\n\nAtoms # sphere\n\n";
  else
    data << round_trip(-s.r_max) << " " << round_trip(s.r_max) << " zlo zhi\n\nAtoms # sphere\n\n";
  // read_data's density gives a mass from the sphere volume; the deck sets m exactly.
  const auto density_for = [&](double r, double mass) { return mass / (4.0 / 3.0 * std::numbers::pi * r * r * r); };
  for (std::size_t i = 0; i < n; ++i)
    data << i + 1 << " " << s.binning.type_of(2 * radius[i]) << " " << round_trip(2 * radius[i]) << " "
         << round_trip(density_for(radius[i], s.derived.grain_mass)) << " " << round_trip(x[i]) << " " << round_trip(y[i]) << " " << round_trip(z[i]) << "\n";
  data << n + 1 << " " << intruder_type << " " << round_trip(D) << " " << round_trip(density_for(D / 2, s.intruder_mass)) << " "
       << round_trip(intruder[0]) << " " << round_trip(intruder[1]) << " " << round_trip(intruder[2]) << "\n\nVelocities\n\n";
  for (std::size_t i = 0; i < n; ++i) data << i + 1 << " " << round_trip(vx[i]) << " " << round_trip(vy[i]) << " 0 0 0 0\n";
  data << n + 1 << " 0 0 0 0 0 0\n";
  return data.str();
}

std::string deck_header(const Setup& s, double dt, const std::string& what) {
  std::ostringstream in;
  const auto n_types = s.binning.diameters.size();
  in << "# addedmass " << dem::project_version() << ": scene \"" << s.scene.name << "\" as a LAMMPS deck: " << what << "\n"
     << "# generated by: " << common::invocation() << "\n"
     << "# The mapping of the paper's contact law is in lammps/deck.hpp. Here: k = " << round_trip(s.derived.stiffness)
     << " N/m^1.5, lambda = " << round_trip(s.derived.damping) << " N s/m, m = " << round_trip(s.derived.grain_mass) << " kg, dt = " << round_trip(dt)
     << " s;\n# " << n_types << " diameter types: the effective k of a grain pair is within " << std::setprecision(3)
     << 100 * s.binning.max_pair_deviation << "%, grain-wall " << 100 * s.binning.max_wall_deviation << "%, grain-intruder "
     << 100 * s.binning.max_intruder_deviation << "% of k.\n"
     << "# dem/'s guard on overlaps (guards.max_overlap) has no LAMMPS counterpart here.\n\n";
  return in.str();
}

// From `units` to the walls: the system, read from `data`.
std::string system_commands(const Setup& s, const std::string& data, double dt) {
  const dem::Scene& scene = s.scene;
  const bool three = scene.dimension == 3;
  const int n_types = static_cast<int>(s.binning.diameters.size()), intruder_type = n_types + 1;
  const double d = scene.grains.diameter, D = scene.intruder.diameter;
  const dem::NormalContact law{dem::HertzElastic{s.derived.stiffness}, dem::ViscousDamping{s.derived.damping}, scene.grains.rule};
  std::ostringstream in;
  in << "units           si\ndimension       " << scene.dimension << "\natom_style      sphere\natom_modify     map array\n"
     << "boundary        f fm " << (three ? "f" : "p") << "\n"
     << "# per-type neighbour cutoffs and ghost layers: the intruder is many grains wide\n"
     << "neighbor        " << round_trip(0.2 * d) << " multi\nneigh_modify    delay 0 every 1 check yes\n"
     << "comm_modify     mode multi vel yes\nread_data       " << data << "\n\n"
     << "group           grains type <> 1 " << n_types << "\ngroup           intruder type " << intruder_type << "\n"
     << "set             group grains mass " << round_trip(s.derived.grain_mass) << "\n"
     << "set             group intruder mass " << round_trip(s.intruder_mass) << "\n\n"
     << "# k_N = k / sqrt(R_eff) at the diameter types' centres\npair_style      granular\n";
  for (int i = 1; i <= intruder_type; ++i)
    for (int j = i; j <= intruder_type; ++j) {
      const double ri = (i == intruder_type ? D : s.binning.diameters[static_cast<std::size_t>(i - 1)]) / 2;
      const double rj = (j == intruder_type ? D : s.binning.diameters[static_cast<std::size_t>(j - 1)]) / 2;
      in << "pair_coeff      " << i << " " << j << " " << law.lammps_coefficients(reduced_radius(ri, rj)) << "\n";
    }
  in << "timestep        " << round_trip(dt) << "\n\n"
     << "fix             integrate grains nve\n"
     << "fix             gravity grains gravity " << round_trip(scene.gravity) << " vector 0 -1 0\n";
  if (!three) in << "fix             plane all enforce2d\n";
  in << "# the walls, R_eff = R_i: one stiffness per diameter type\n";
  for (int t = 1; t <= n_types; ++t) {
    const std::string model = law.lammps_coefficients(s.binning.diameters[static_cast<std::size_t>(t - 1)] / 2);
    in << "group           type" << t << " type " << t << "\n"
       << "fix             sides" << t << " type" << t << " wall/gran granular " << model << " xplane 0 " << round_trip(scene.container.length) << "\n"
       << "fix             floor" << t << " type" << t << " wall/gran granular " << model << " yplane 0 NULL\n";
    if (three)
      in << "fix             faces" << t << " type" << t << " wall/gran granular " << model << " zplane 0 " << round_trip(*scene.container.width) << "\n";
  }
  return in.str();
}

// From the intruder's program to the end mark of forces.lammps.
std::string program_and_record(const Setup& s, const StepPlan& plan, double dt) {
  const dem::Scene& scene = s.scene;
  const long block = scene.record.block_steps;
  std::ostringstream in;
  // Step s moves the intruder at the program's speed at the midpoint of [t_(s-1), t_s].
  in << "\n# the velocity program at the midpoint of each step, as dem/ moves the intruder\n"
     << "variable        tmid equal (step-1)*" << round_trip(dt) << "+" << round_trip(0.5 * dt) << "\n"
     << "variable        u equal " << speed_expression(scene.motion, "v_tmid") << "\n"
     // A NULL component of fix move is integrated from the forces: y (and z in 3D) are held.
     << "variable        zero equal 0\n"
     << "fix             program intruder move variable NULL v_zero " << (scene.dimension == 3 ? "v_zero" : "NULL")
     << " v_u v_zero " << (scene.dimension == 3 ? "v_zero" : "NULL") << "\n\n"
     << "# the record: running means over steps 0..s of t, x, U, F_x, F_y and the grains touching\n"
     << "variable        t equal step*" << round_trip(dt) << "\n"
     << "variable        x equal xcm(intruder,x)\nvariable        speed equal vcm(intruder,x)\n"
     << "variable        fx equal fcm(intruder,x)\nvariable        fy equal fcm(intruder,y)\n"
     << "compute         touching all contact/atom\ncompute         contacts intruder reduce sum c_touching\n"
     << "fix             record all ave/time 1 1 1 v_t v_x v_speed v_fx v_fy c_contacts ave running\n";
  if (scene.record.every_step)
    in << "fix             every all ave/time 1 1 1 v_t v_x v_speed v_fx v_fy c_contacts file forces_every.lammps format %.17g\n";
  if (scene.output.snapshot_interval > 0.0) {
    const long every = std::max(1L, std::lround(scene.output.snapshot_interval / dt));
    in << "shell           mkdir snapshots\n"
       << "dump            snapshots all custom " << every << " snapshots/dump.*.txt id type radius x y z vx vy vz\n";
  }
  in << "thermo          " << std::max(1L, plan.total() / 100) << "\n"
     << "thermo_style    custom step atoms ke v_x v_speed v_fx\nthermo_modify   lost error\n\n"
     << "print           \"" << kForceMagic << "\" file forces.lammps screen no\n"
     << "print           \"# block_steps " << block << " time_step " << round_trip(dt) << " steps " << plan.total()
     << "\" append forces.lammps screen no\n"
     << "print           \"# step phase t_s x_m speed_m_s fx_N fy_N contacts: running means over steps 0..step\" append forces.lammps screen no\n";
  const auto line = [](int phase) {
    return "print '$(step) " + std::to_string(phase) +
           " $(f_record[1]:%.17g) $(f_record[2]:%.17g) $(f_record[3]:%.17g) $(f_record[4]:%.17g) $(f_record[5]:%.17g) "
           "$(f_record[6]:%.17g)' append forces.lammps screen no";
  };
  in << "run             0 post no\n" << line(-1) << "\n";
  for (int phase = 0; phase < 3; ++phase) {
    const long steps = plan.phase_steps[static_cast<std::size_t>(phase)];
    if (steps == 0) continue;
    const long whole = steps / block * block, rest = steps - whole;
    in << "# phase " << phase << ": " << steps << " steps\n";
    if (whole > 0) in << "run             " << whole << " pre no post no every " << block << " \"" << line(phase) << "\"\n";
    if (rest > 0) in << "run             " << rest << " pre no post no\n" << line(phase) << "\n";
  }
  in << "print           \"# complete\" append forces.lammps screen no\n";
  return in.str();
}

dem::RunSummary summary(const Setup& s, const StepPlan& plan, double dt, long grains) {
  const dem::Scene& scene = s.scene;
  dem::RunSummary j;
  j.version = dem::project_version();
  j.engine = "lammps";
  j.dimension = scene.dimension;
  j.scene_name = scene.name;
  j.seed = scene.bed.seed;
  j.grains = grains;
  j.grain_diameter = scene.grains.diameter;
  j.grain_mass = s.derived.grain_mass;
  j.grain_density = s.derived.grain_density;
  j.density_nominal = s.derived.nominal_density;
  j.intruder_diameter = scene.intruder.diameter;
  j.stiffness = s.derived.stiffness;
  j.damping = s.derived.damping;
  j.beta = s.derived.beta;
  j.contact_time = s.derived.contact_time;
  j.time_step = dt;
  j.steps = plan.total();
  j.wall_seconds = 0.0;
  j.extra["wall_seconds_note"] = "not measured: LAMMPS's log.lammps has the loop time";
  j.extra["diameter_types"] = s.binning.diameters.size();
  j.extra["stiffness_deviation_pair"] = s.binning.max_pair_deviation;
  j.extra["stiffness_deviation_wall"] = s.binning.max_wall_deviation;
  j.extra["stiffness_deviation_intruder"] = s.binning.max_intruder_deviation;
  if (scene.motion.program == dem::Program::ramp) j.ramp_duration = scene.motion.ramp_duration();
  return j;
}

void write_outputs(const fs::path& out_dir, const std::vector<std::pair<std::string, std::string>>& files) {
  // A stale record from an earlier export must not be read as this one's.
  std::error_code ignore;
  for (const char* stale : {"forces.lammps", "forces.csv", "bed.lammps"}) fs::remove(out_dir / stale, ignore);
  for (const auto& [name, text] : files) common::write_file_atomically(out_dir / name, text);
}

}  // namespace

ExportReport export_scene(const dem::Scene& scene, const dem::Bed& bed, const fs::path& out_dir, const ExportOptions& options) {
  scene.validate();
  if (scene.dimension == 3) return export_scene_3d(scene, out_dir, options);
  if (bed.fingerprint != dem::bed_fingerprint(scene))
    throw InvalidParameter("bed", "was prepared for other grains, container or intruder than this scene's");
  if (scene.field.enabled())
    throw InvalidParameter("field.sample_every", "the velocity field is sampled by dem/ only: remove [field] to export the scene");
  const dem::Derived derived = dem::derive(scene);
  dem::preflight(scene, derived);
  const double d = scene.grains.diameter, D = scene.intruder.diameter;
  Setup s{scene, derived, bin_diameters(bed.grains.radius, options.types, D), derived.grain_mass * (D / d) * (D / d), 0.0};
  const double dt = derived.time_step;
  const StepPlan plan = plan_steps(scene, bed.intruder.x, dt);
  const long n = static_cast<long>(bed.grains.size());
  common::require_writable_directory(out_dir);

  double top = bed.intruder.y + D / 2;
  for (std::size_t i = 0; i < bed.grains.size(); ++i) {
    top = std::max(top, bed.grains.y[i] + bed.grains.radius[i]);
    s.r_max = std::max(s.r_max, bed.grains.radius[i]);
  }
  const std::string data = data_file(s, "bed", bed.grains.x, bed.grains.y, std::vector<double>(bed.grains.size(), 0.0),
                                     bed.grains.radius, bed.grains.vx, bed.grains.vy, {bed.intruder.x, bed.intruder.y, 0.0}, top);
  const std::string deck = deck_header(s, dt, "the settled bed of dem/, then the intruder's program") +
                           "# run in this directory: lmp -in in.addedmass   (or: mpirun -np N lmp -in in.addedmass)\n"
                           "# then: addedmass compare steady|unsteady <this directory>\n\n" +
                           system_commands(s, "data.bed", dt) + program_and_record(s, plan, dt);

  dem::RunSummary j = summary(s, plan, dt, n);
  const double depth = bed.measures.intruder_depth;
  j.density_measured = bed.measures.mass_density;
  j.extra["density_note"] = dem::kDensityNote;
  j.surface_fraction = bed.measures.surface_fraction;
  j.bed_height = bed.measures.surface_height;
  j.intruder_y0 = bed.intruder.y;
  j.intruder_depth = depth;
  j.force_scale_nominal = derived.nominal_density * scene.gravity * depth * D * d;
  j.extra["force_scale_note"] = dem::kForceScaleNote;

  ExportReport report;
  report.binning = s.binning;
  report.steps = plan;
  report.atoms = n + 1;
  report.deck = out_dir / "in.addedmass";
  report.data = out_dir / "data.bed";
  write_outputs(out_dir, {{"data.bed", data}, {"scene.toml", dem::format_scene(scene)}, {"summary.json", dem::sealed_summary_text(j)},
                          {"in.addedmass", deck}});
  return report;
}

ExportReport export_scene_3d(const dem::Scene& scene, const fs::path& out_dir, const ExportOptions& options) {
  scene.validate();
  if (scene.dimension != 3) throw InvalidParameter("dimension", "export_scene_3d takes a 3D scene");
  const dem::Derived derived = dem::derive(scene);
  dem::preflight(scene, derived);
  const double d = scene.grains.diameter, D = scene.intruder.diameter, L = scene.container.length, W = *scene.container.width;
  const double p = scene.grains.polydispersity;
  const long n = derived.grains;
  if (n < 10 || n > 50'000'000) throw InvalidParameter("bed.height", "gives " + std::to_string(n) + " grains: between 10 and 5e7 are exported");

  // The grains: diameters uniform in [(1 - p) d, (1 + p) d], on a loose jittered cubic
  // lattice from the floor up, clear of the intruder, which is fixed while they settle.
  core::SplitMix64 rng(scene.bed.seed);
  std::vector<double> radius(static_cast<std::size_t>(n));
  double total_volume = 0.0;
  for (double& r : radius) {
    r = 0.5 * d * (1.0 - p + 2.0 * p * rng.uniform());
    total_volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  const double intruder_volume = dem::intruder_volume(scene);
  // The intruder's centre: depth h below the surface the packing gives, or y0.
  const double y0 = scene.intruder.y0 ? *scene.intruder.y0
                                      : (total_volume / scene.bed.packing + intruder_volume) / (L * W) - *scene.intruder.depth;
  if (y0 < D / 2) throw InvalidParameter("intruder.depth", "places the intruder below the floor: the bed is too shallow");
  const std::array<double, 3> intruder{scene.intruder.x0, y0, W / 2};
  const double a = 1.21 * (1.0 + p) * d, jitter = 0.2 * (a - (1.0 + p) * d);
  const auto columns_x = static_cast<long>(std::floor(L / a)), columns_z = static_cast<long>(std::floor(W / a));
  if (columns_x < 1 || columns_z < 1) throw InvalidParameter("container.width", "holds no column of grains");
  std::vector<double> x, y, z;
  for (long layer = 0; static_cast<long>(x.size()) < n; ++layer) {
    if (layer > 10'000'000) throw InvalidParameter("bed.height", "the lattice does not fit the grains");
    for (long i = 0; i < columns_x && static_cast<long>(x.size()) < n; ++i)
      for (long k = 0; k < columns_z && static_cast<long>(x.size()) < n; ++k) {
        const double px = (static_cast<double>(i) + 0.5) * a + jitter * (2 * rng.uniform() - 1);
        const double py = (static_cast<double>(layer) + 0.5) * a + jitter * (2 * rng.uniform() - 1);
        const double pz = (static_cast<double>(k) + 0.5) * a + jitter * (2 * rng.uniform() - 1);
        const double dx = px - intruder[0], dy = py - intruder[1], dz = pz - intruder[2];
        if (std::sqrt(dx * dx + dy * dy + dz * dz) < D / 2 + a) continue;
        x.push_back(px);
        y.push_back(py);
        z.push_back(pz);
      }
  }
  double top = y0 + D / 2;
  for (std::size_t i = 0; i < x.size(); ++i) top = std::max(top, y[i] + radius[i]);
  Setup s{scene, derived, bin_diameters(radius, options.types, D), derived.grain_mass * std::pow(D / d, 3), 0.5 * (1.0 + p) * d};
  const std::vector<double> zeros(x.size(), 0.0);
  const std::string lattice = data_file(s, "loose lattice", x, y, z, radius, zeros, zeros, intruder, top);

  // Settling: a coarser step (only the rest state matters), until every grain is slower
  // than bed.settle_speed or bed.settle_time_max has passed.
  const double dt_settle = derived.contact_time / scene.bed.step_factor;
  const long settle_steps = std::max(1000L, static_cast<long>(std::ceil(scene.bed.settle_time_max / dt_settle)));
  // The grains start at rest: the test for rest begins once the highest has had time to
  // fall to the floor and bounce, twice its free-fall time.
  const long fall_steps = std::min(settle_steps, static_cast<long>(std::ceil(2.0 * std::sqrt(2.0 * top / scene.gravity) / dt_settle)));
  std::ostringstream settle;
  settle << deck_header(s, dt_settle, "pouring and settling the bed (run by in.addedmass when settled.data is missing)")
         << system_commands(s, "data.lattice", dt_settle)
         << "\n# the intruder is not integrated: it stays where it is while the grains settle\n"
         << "variable        speed2 atom vx*vx+vy*vy+vz*vz\ncompute         fastest grains reduce max v_speed2\n"
         << "variable        fastest equal sqrt(c_fastest)\n"
         << "thermo          10000\nthermo_style    custom step atoms ke v_fastest\n"
         << "run             " << fall_steps << "\n"
         << "fix             settled all halt 1000 v_fastest < " << round_trip(scene.bed.settle_speed) << " error continue\n"
         << "run             " << settle_steps << " upto\nunfix           settled\n"
         << "variable        settle_time equal step*" << round_trip(dt_settle) << "\n"
         << "print           \"settled after $(v_settle_time) s of simulated time\"\n"
         << "write_data      settled.data\nclear\n";

  const double dt = derived.time_step;
  const StepPlan plan = plan_steps(scene, intruder[0], dt);
  std::ostringstream run;
  run << deck_header(s, dt, "the bed poured and settled here (in.settle), then the intruder's program")
      << "# run in this directory: lmp -in in.addedmass   (or: mpirun -np N lmp -in in.addedmass)\n"
      << "# It settles the bed first (in.settle) unless settled.data is here: runs of one bed share it.\n"
      << "# then: addedmass compare steady|unsteady <this directory>\n\n"
      << "if              \"$(is_file(settled.data)) == 0\" then \"include in.settle\"\n"
      << system_commands(s, "settled.data", dt)
      // The settled bed's measures, for compare: all grains have the same mass, so the
      // group's centre of mass is their mean height.
      << "\nprint           \"# addedmass lammps bed 1\" file bed.lammps screen no\n"
      << "print           \"grains $(count(grains))\" append bed.lammps screen no\n"
      << "print           \"mean_height $(xcm(grains,y):%.17g)\" append bed.lammps screen no\n"
      << "print           \"# complete\" append bed.lammps screen no\n"
      << program_and_record(s, plan, dt);

  dem::RunSummary j = summary(s, plan, dt, n);
  j.bed_measured_by = "lammps";
  j.intruder_y0 = y0;
  j.extra["grain_volume_total"] = total_volume;
  j.extra["container_width"] = W;
  j.extra["density_note"] = "density_nominal is phi rho_g with rho_g = m / <V>; the measured density and the depth come from bed.lammps, "
                      "written when LAMMPS has settled the bed";

  ExportReport report;
  report.binning = s.binning;
  report.steps = plan;
  report.atoms = n + 1;
  report.deck = out_dir / "in.addedmass";
  report.data = out_dir / "data.lattice";
  common::require_writable_directory(out_dir);
  write_outputs(out_dir, {{"data.lattice", lattice}, {"in.settle", settle.str()}, {"scene.toml", dem::format_scene(scene)},
                          {"summary.json", dem::sealed_summary_text(j)}, {"in.addedmass", run.str()}});
  return report;
}

BedMeasures3D read_bed_measures(const fs::path& directory) {
  const fs::path file = directory / "bed.lammps", summary_file = directory / "summary.json";
  std::ifstream in(file);
  if (!in) throw InvalidParameter(file.string(), "missing: LAMMPS has not settled this run's bed yet (in.settle)");
  std::string line;
  std::getline(in, line);
  if (line != "# addedmass lammps bed 1") throw InvalidParameter(file.string(), "line 1: not an addedmass LAMMPS bed record");
  std::map<std::string, double> values;
  bool complete = false;
  while (std::getline(in, line)) {
    if (line == "# complete") {
      complete = true;
      continue;
    }
    std::istringstream s(line);
    std::string key;
    double v = 0;
    if (!(s >> key >> v) || !std::isfinite(v)) throw InvalidParameter(file.string(), "malformed line: " + line);
    values[key] = v;
  }
  for (const char* key : {"grains", "mean_height"})
    if (!values.count(key)) throw InvalidParameter(file.string(), std::string("no ") + key);
  if (!complete) throw InvalidParameter(file.string(), "the settling has not finished (no end mark)");
  nlohmann::json j;
  try {
    std::ifstream sin(summary_file);
    j = nlohmann::json::parse(sin);
  } catch (const nlohmann::json::exception& e) {
    throw InvalidParameter(summary_file.string(), std::string("malformed JSON: ") + e.what());
  }
  const dem::Scene scene = dem::read_scene(directory / "scene.toml");
  if (scene.dimension != 3) throw InvalidParameter(file.string(), "belongs to a 3D scene, and scene.toml is not one");
  const auto number = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_number()) throw InvalidParameter(summary_file.string(), std::string("no number \"") + key + "\"");
    return j[key].get<double>();
  };
  BedMeasures3D m;
  m.grains = static_cast<long>(values["grains"]);
  m.mean_height = values["mean_height"];
  m.intruder_y0 = number("intruder_y0");
  if (m.grains != static_cast<long>(number("grains")))
    throw InvalidParameter(file.string(), "holds another number of grains than the export (grains lost?)");
  // A bed uniformly filled from 0 to H around the intruder's hole: its grains' mean height
  // ybar solves A H^2 / 2 - V y0 = ybar (A H - V), A = L W, V the intruder's volume.
  const double A = scene.container.length * *scene.container.width, V = dem::intruder_volume(scene), ybar = m.mean_height;
  const double discriminant = ybar * ybar - 2.0 * V * (ybar - m.intruder_y0) / A;
  if (!(discriminant >= 0.0)) throw InvalidParameter(file.string(), "a mean height no bed of this box can have");
  m.surface_height = ybar + std::sqrt(discriminant);
  const double grain_volume = number("grain_volume_total");
  m.volume_fraction = grain_volume / (A * m.surface_height - V);
  m.mass_density = static_cast<double>(m.grains) * dem::derive(scene).grain_mass / (A * m.surface_height);
  m.intruder_depth = m.surface_height - m.intruder_y0;
  if (!(m.intruder_depth > 0.0)) throw InvalidParameter(file.string(), "the settled bed does not cover the intruder");
  return m;
}

std::vector<dem::ForceBlock> read_force_file(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InvalidParameter(file.string(), "cannot open the LAMMPS force record (has the deck been run?)");
  std::string text;
  std::getline(in, text);
  if (text != kForceMagic) throw InvalidParameter(file.string(), "line 1: not an addedmass LAMMPS force record");
  struct Row {
    long step;
    int phase;
    double v[6];
  };
  std::vector<Row> rows;
  bool complete = false;
  long number = 1;
  while (std::getline(in, text)) {
    ++number;
    if (text.empty()) continue;
    if (text[0] == '#') {
      if (text == "# complete") complete = true;
      continue;
    }
    if (complete) throw InvalidParameter(file.string(), "line " + std::to_string(number) + ": data after the end mark");
    Row r{};
    std::istringstream s(text);
    if (!(s >> r.step >> r.phase) || r.phase < -1 || r.phase > 2)
      throw InvalidParameter(file.string(), "line " + std::to_string(number) + ": malformed");
    for (double& v : r.v)
      if (!(s >> v) || !std::isfinite(v)) throw InvalidParameter(file.string(), "line " + std::to_string(number) + ": malformed");
    std::string extra;
    if (s >> extra) throw InvalidParameter(file.string(), "line " + std::to_string(number) + ": malformed");
    if (rows.empty() ? (r.step != 0 || r.phase != -1) : (r.step <= rows.back().step || r.phase < rows.back().phase))
      throw InvalidParameter(file.string(), "line " + std::to_string(number) + ": out of order");
    rows.push_back(r);
  }
  if (!complete) throw InvalidParameter(file.string(), "the LAMMPS run has not finished (no end mark)");
  if (rows.size() < 2) throw InvalidParameter(file.string(), "holds no force blocks");
  // Running means over steps 0..s give the sums; a block is the difference of two.
  std::vector<dem::ForceBlock> blocks;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const Row &a = rows[i - 1], &b = rows[i];
    const double na = static_cast<double>(a.step + 1), nb = static_cast<double>(b.step + 1), steps = nb - na;
    const auto mean = [&](int c) { return (b.v[c] * nb - a.v[c] * na) / steps; };
    dem::ForceBlock block;
    block.time = mean(0);
    block.x = mean(1);
    block.speed = mean(2);
    block.fx = mean(3);
    block.fy = mean(4);
    block.contacts = mean(5);
    block.steps = b.step - a.step;
    blocks.push_back(block);
  }
  return blocks;
}

void write_collision_deck(const dem::Scene& scene, double lambda, double speed, double time_step, const fs::path& out_dir) {
  core::require_positive_finite(lambda, "lambda");
  core::require_positive_finite(speed, "speed");
  core::require_positive_finite(time_step, "time_step");
  const dem::Derived derived = dem::derive(scene);
  const double r = scene.grains.diameter / 2, m = derived.grain_mass;
  const double t_c = dem::hertz_contact_time(derived.effective_mass, derived.stiffness, speed);
  // Three undamped contact times (the damped contact is shorter) and the gap: the grains
  // have parted well before the end.
  const long steps = static_cast<long>(std::ceil((3.0 * t_c + 2e-9 / speed) / time_step)) + 10;
  common::require_writable_directory(out_dir);
  std::ostringstream data;
  data << "LAMMPS data file: addedmass head-on collision\n\n2 atoms\n1 atom types\n\n"
       << round_trip(-10 * r) << " " << round_trip(10 * r) << " xlo xhi\n" << round_trip(-10 * r) << " " << round_trip(10 * r) << " ylo yhi\n"
       << round_trip(-r) << " " << round_trip(r) << " zlo zhi\n\nAtoms # sphere\n\n"
       << "1 1 " << round_trip(2 * r) << " 1000 " << round_trip(-r - 1e-9) << " 0 0\n"
       << "2 1 " << round_trip(2 * r) << " 1000 " << round_trip(r + 1e-9) << " 0 0\n\nVelocities\n\n"
       << "1 " << round_trip(0.5 * speed) << " 0 0 0 0 0\n2 " << round_trip(-0.5 * speed) << " 0 0 0 0 0\n";
  std::ostringstream in;
  in << "# addedmass " << dem::project_version() << ": a head-on collision of two grains, for e_n\n"
     << "units si\ndimension 2\natom_style sphere\natom_modify map array\nboundary f f p\ncomm_modify vel yes\n"
     << "read_data data.collision\nset group all mass " << round_trip(m) << "\npair_style granular\n"
     << "pair_coeff 1 1 " << dem::NormalContact{dem::HertzElastic{derived.stiffness}, dem::ViscousDamping{lambda}, scene.grains.rule}.lammps_coefficients(reduced_radius(r, r)) << "\n"
     << "neighbor " << round_trip(0.2 * scene.grains.diameter) << " bin\nneigh_modify delay 0 every 1 check yes\n"
     << "timestep " << round_trip(time_step) << "\nfix integrate all nve\nfix plane all enforce2d\n"
     << "variable v1 equal vx[1]\nvariable v2 equal vx[2]\nthermo " << steps << "\n"
     << "print \"" << kCollisionMagic << "\" file collision.lammps screen no\n"
     << "run 0 post no\nprint '$(step) $(v_v1:%.17g) $(v_v2:%.17g)' append collision.lammps screen no\n"
     << "run " << steps << " post no\nprint '$(step) $(v_v1:%.17g) $(v_v2:%.17g)' append collision.lammps screen no\n";
  common::write_file_atomically(out_dir / "data.collision", data.str());
  common::write_file_atomically(out_dir / "in.collision", in.str());
}

Collision read_collision(const fs::path& file) {
  std::ifstream in(file);
  std::string magic;
  std::getline(in, magic);
  if (!in || magic != kCollisionMagic) throw InvalidParameter(file.string(), "not an addedmass LAMMPS collision record");
  long s0 = 0, s1 = 0;
  double a0 = 0, b0 = 0, a1 = 0, b1 = 0;
  if (!(in >> s0 >> a0 >> b0 >> s1 >> a1 >> b1) || !(b0 < a0)) throw InvalidParameter(file.string(), "malformed");
  Collision c;
  c.restitution = (b1 - a1) / (a0 - b0);
  c.steps = s1 - s0;
  return c;
}

}  // namespace addedmass::lammps
