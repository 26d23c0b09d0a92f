#include "addedmass/compare/study/plan.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "addedmass/compare/analysis/estimators.hpp"
#include "addedmass/compare/figures/figures.hpp"
#include "addedmass/core/error.hpp"
#include "addedmass/core/format.hpp"
#include "addedmass/dem/bench.hpp"
#include "addedmass/dem/run.hpp"
#include "addedmass/model/summary.hpp"
#include "../figures/detail/figure_parts.hpp"

namespace addedmass::compare {
namespace fs = std::filesystem;
using core::InvalidParameter;

namespace {

// dem's own finished runs in a cache: (grain-steps per core-second, core-hours, summary).
std::vector<model::RunSummary> finished_summaries(const fs::path& root) {
  std::vector<model::RunSummary> out;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return out;
  for (const auto& entry : fs::directory_iterator(root, ec)) {
    const fs::path file = entry.path() / "summary.json";
    if (!fs::is_regular_file(file, ec)) continue;
    try {
      model::RunSummary s = model::read_summary(file);
      // This engine's revision only: revision 1 ran the scalar pass, at a fifth of the speed.
      if (!s.engine && s.engine_revision == dem::kEngineRevision && model::grain_steps_per_core_second(s) > 0.0)
        out.push_back(std::move(s));
    } catch (const InvalidParameter&) {
    }
  }
  return out;
}

double core_hours_of(const model::RunSummary& s) { return model::core_seconds(s) / 3600.0; }

}  // namespace

Throughput measured_throughput(const RunCache& cache, std::optional<double> given) {
  if (given) {
    if (!std::isfinite(*given) || *given <= 0.0) throw InvalidParameter("throughput", "must be a positive number of grain-steps per core-second");
    return {*given, "given", 0};
  }
  std::vector<double> rates;
  std::string source = cache.root().string();
  const auto collect = [&](const fs::path& root) {
    for (const auto& s : finished_summaries(root)) rates.push_back(model::grain_steps_per_core_second(s));
  };
  collect(cache.root());
  if (rates.empty()) {
    // The caches beside this one (figures/runs/*): the committed runs.
    std::error_code ec;
    const fs::path parent = cache.root().parent_path().empty() ? fs::path(".") : cache.root().parent_path();
    if (fs::is_directory(parent, ec))
      for (const auto& entry : fs::directory_iterator(parent, ec))
        if (entry.is_directory(ec) && entry.path() != cache.root()) collect(entry.path());
    source = parent.string() + "/*";
  }
  if (rates.empty()) {
    // Nothing run by this engine yet: measure it, on one core, on a settled bed of 3,000
    // grains (about 10 s, most of it settling the bed).
    const model::Scene scene = dem::bench_scene(3000);
    const dem::BenchResult r = dem::bench_engine(scene, dem::prepare_bed(scene, 1), {2000, 3, 1, 0.0});
    return {r.grain_steps_per_second, "measured now: dem bench on 3,000 grains, one thread", 0};
  }
  std::nth_element(rates.begin(), rates.begin() + static_cast<long>(rates.size() / 2), rates.end());
  return {rates[rates.size() / 2], "the median of " + std::to_string(rates.size()) + " finished runs' summaries in " + source,
          static_cast<long>(rates.size())};
}

PlannedBed plan_bed(const model::Scene& scene, const Throughput& throughput) {
  const model::Derived derived = model::derive(scene);
  PlannedBed b;
  b.grains = derived.grains;
  b.tiled = scene.bed.tile_width.has_value();
  b.settle_step = derived.contact_time / scene.bed.step_factor;
  const double n = static_cast<double>(derived.grains), most = scene.bed.settle_time_max;
  const double one = kSettleFallTimes * std::sqrt(2.0 * scene.bed.height / scene.gravity);
  double grain_seconds = 0.0, grain_seconds_most = 0.0;  // grains x simulated seconds
  if (!b.tiled) {
    b.settle_time = one;
    b.settle_time_most = 3.0 * most;  // the depth retried twice
    grain_seconds = n * one;
    grain_seconds_most = n * b.settle_time_most;
  } else {
    // dem's tile layout: the patch one tile, the block its tiles; the whole bed's
    // relaxation as measured on the D = 30 d beds (kTiledRelaxation).
    const dem::TileLayout layout = dem::tile_layout(scene);
    const double tiles = static_cast<double>(layout.tiles);
    const double block_tiles = static_cast<double>(layout.last_block - layout.first_block + 1);
    const double patch = n / tiles, block = n * block_tiles / tiles;
    if (scene.bed.tile_seams == "periodic") {
      // Each end tile outside the block settles too, against its wall.
      const double ends = static_cast<double>((layout.first_block > 0) + (layout.last_block + 1 < layout.tiles));
      b.settle_time = (2.0 + ends) * one + kPeriodicTiledRelaxation;
      b.settle_time_most = (5.0 + ends) * most;
      grain_seconds = (patch * (1.0 + ends) + block) * one + n * kPeriodicTiledRelaxation;
      grain_seconds_most = (patch * (1.0 + ends) + 3.0 * block + n) * most;
    } else {
      b.settle_time = 2.0 * one + kTiledRelaxation;
      b.settle_time_most = 5.0 * most;  // the patch, the block three times, the whole
      grain_seconds = (patch + block) * one + n * kTiledRelaxation;
      grain_seconds_most = (patch + 3.0 * block + n) * most;
    }
  }
  const double per_core_hour = throughput.grain_steps_per_core_second * 3600.0;
  b.grain_steps = grain_seconds / b.settle_step;
  b.core_hours = b.grain_steps / per_core_hour;
  b.core_hours_most = grain_seconds_most / b.settle_step / per_core_hour;
  return b;
}

namespace {

// A sweep's plan, filled part by part: the prefixes, the beds, the runs still to compute,
// the finished ones with what they cost.
struct Planner {
  const Sweep& sweep;
  const RunCache& cache;
  const Throughput& throughput;
  const bool from_nothing;
  const SweepWork work;
  SweepPlan plan;

  Planner(const Sweep& s, const RunCache& c, const Throughput& t, bool nothing)
      : sweep(s), cache(c), throughput(t), from_nothing(nothing), work(sweep_work(s, c, nothing)) {}

  static PlannedRun base(const SweepRun& run) {
    PlannedRun p;
    p.label = run.scene.name.empty() ? run.label : run.scene.name;
    p.key = run_key(run.scene);
    p.intruder_diameter_over_d = run.scene.intruder.diameter / run.scene.grains.diameter;
    p.grains = model::derive(run.scene).grains;
    return p;
  }
  static long checkpoint_steps(const fs::path& file) {
    try {
      return dem::read_checkpoint_info(file).steps;
    } catch (const InvalidParameter&) {
      return 0L;
    }
  }
  void cost(PlannedRun& p) {
    p.grain_steps = static_cast<double>(p.grains) * static_cast<double>(p.steps_to_compute);
    p.core_hours = p.grain_steps / throughput.grain_steps_per_core_second / 3600.0;
    plan.grain_steps += p.grain_steps;
    plan.core_hours += p.core_hours;
    plan.steps_computed += static_cast<double>(p.steps_to_compute);
  }
  void add_prefixes() {
    for (const auto& prefix : work.prefixes) {
      PlannedRun p = base(prefix.run);
      p.label = "prefix of " + p.label;
      p.key = "prefix-" + prefix.fork.key;
      p.prefix = true;
      p.status = prefix.status;
      p.steps = prefix.fork.steps;
      p.steps_to_compute = prefix.status == RunStatus::finished  ? 0
                           : prefix.status == RunStatus::resumable ? p.steps - checkpoint_steps(cache.prefix_directory(prefix.fork) / "checkpoint.bin")
                                                                   : p.steps;
      cost(p);
      plan.runs.push_back(p);
    }
  }
  // The beds first: each once, whatever runs share it.
  void add_beds() {
    std::set<fs::path> planned;
    const auto plan_bed_of = [&](const SweepRun& run) {
      const fs::path file = cache.bed_file(run.scene);
      std::error_code ec;
      if ((!from_nothing && fs::exists(file, ec)) || !planned.insert(file).second) return;
      PlannedBed b = plan_bed(run.scene, throughput);
      b.file = file.string();
      b.label = run.scene.name.empty() ? run.label : run.scene.name;
      plan.bed_core_hours += b.core_hours;
      plan.bed_core_hours_most += b.core_hours_most;
      plan.grain_steps += b.grain_steps;
      plan.core_hours += b.core_hours;
      plan.beds.push_back(std::move(b));
    };
    if (from_nothing)
      for (const auto& run : sweep.runs) plan_bed_of(run);
    else
      for (const auto& run : work.runs) plan_bed_of(run.run);
  }
  // The runs still to compute (from their fork or checkpoint); returns their keys.
  std::set<std::string> add_pending_runs() {
    std::set<std::string> pending;
    for (const auto& run : work.runs) {
      PlannedRun p = base(run.run);
      pending.insert(p.key);
      p.status = run.status;
      p.steps = model::planned_steps(run.run.scene);
      long done = 0;
      if (run.fork) {
        p.forked_from = run.fork->key;
        done = run.fork->steps;
      }
      if (run.status == RunStatus::resumable) done = checkpoint_steps(cache.run_directory(run.run.scene) / "checkpoint.bin");
      p.steps_to_compute = std::max(0L, p.steps - done);
      plan.steps_recorded += static_cast<double>(p.steps);
      cost(p);
      plan.runs.push_back(p);
    }
    return pending;
  }
  // The finished ones, with what they cost.
  void add_finished_runs(std::set<std::string> listed) {
    for (const auto& run : sweep.runs) {
      PlannedRun p = base(run);
      if (from_nothing || listed.count(p.key) || cache.status(run.scene) != RunStatus::finished) continue;
      listed.insert(p.key);
      p.status = RunStatus::finished;
      try {
        const model::RunSummary s = model::read_summary(cache.run_directory(run.scene) / "summary.json");
        p.steps = s.steps.value_or(0);
        p.measured_core_hours = core_hours_of(s);
      } catch (const InvalidParameter&) {
      }
      plan.runs.push_back(p);
    }
  }
};

}  // namespace

SweepPlan plan_sweep(const Sweep& sweep, const RunCache& cache, const Throughput& throughput, int cores, bool from_nothing) {
  if (cores < 1) throw InvalidParameter("cores", "must be at least 1");
  Planner planner(sweep, cache, throughput, from_nothing);
  SweepPlan& plan = planner.plan;
  plan.name = sweep.name;
  plan.from_nothing = from_nothing;
  plan.throughput = throughput;
  plan.cores = cores;
  planner.add_prefixes();
  planner.add_beds();
  planner.add_finished_runs(planner.add_pending_runs());
  plan.wall_hours = plan.core_hours / static_cast<double>(cores);
  return plan;
}

std::optional<ErrorCost> error_cost_at_15d(const fs::path& paper_cache) {
  std::error_code ec;
  if (!fs::is_directory(paper_cache, ec)) return std::nullopt;
  FigureOptions o;
  o.preset = Preset::paper;
  o.cache = paper_cache;
  o.out_dir = paper_cache.parent_path();
  o.available_only = true;
  const detail::Context c = detail::prepare({Figure::fig3}, o);
  const RunCache cache(paper_cache);
  ErrorCost cost;
  std::vector<AddedMassMeasurement> measurements;
  for (const auto& run : c.sweeps.at("unsteady").runs) {
    if (cache.status(run.scene) != RunStatus::finished) return std::nullopt;
    const fs::path dir = cache.run_directory(run.scene);
    measurements.push_back(added_mass_force(read_force_record(dir)));
    const model::RunSummary s = model::read_summary(dir / "summary.json");
    cost.measured_core_hours += core_hours_of(s);
    cost.grain_steps += static_cast<double>(s.grains.value_or(0)) * static_cast<double>(s.steps.value_or(0));
    ++cost.runs;
  }
  const AddedMassFit fit = fit_added_mass(measurements);
  cost.cam = fit.nominal.slope;
  cost.cam_error = fit.nominal.standard_error;
  return cost;
}

nlohmann::json to_json(const ErrorCost& c, const Throughput& t) {
  const double per_hour = t.grain_steps_per_core_second * 3600.0;
  return {{"D_over_d", 15.0},
          {"cam", c.cam},
          {"cam_error", c.cam_error},
          {"grain_steps", c.grain_steps},
          {"core_hours", c.grain_steps / per_hour},
          {"measured_core_hours", c.measured_core_hours},
          {"runs", c.runs},
          {"error_times_sqrt_core_hours", c.cam_error * std::sqrt(c.grain_steps / per_hour)},
          {"core_hours_for_error_0.05", c.grain_steps_for(0.05) / per_hour},
          {"core_hours_for_error_0.1", c.grain_steps_for(0.1) / per_hour}};
}

namespace {
const char* status_name(RunStatus s) { return s == RunStatus::finished ? "finished" : s == RunStatus::resumable ? "resumable" : "fresh"; }

// The figure point a run belongs to: its sweep and its intruder's size.
std::string point_of(const PlannedRun& r) {
  const std::string sweep = r.label.rfind("prefix of ", 0) == 0 ? r.label.substr(10) : r.label;
  return sweep.substr(0, sweep.find('/')) + " D/d=" + core::shortest(r.intruder_diameter_over_d);
}
}  // namespace

nlohmann::json to_json(const SweepPlan& plan) {
  nlohmann::json j;
  j["sweep"] = plan.name;
  j["from_nothing"] = plan.from_nothing;
  j["throughput_grain_steps_per_core_second"] = plan.throughput.grain_steps_per_core_second;
  j["throughput_source"] = plan.throughput.source;
  j["cores"] = plan.cores;
  j["grain_steps"] = plan.grain_steps;
  j["core_hours"] = plan.core_hours;
  j["wall_hours"] = plan.wall_hours;
  j["steps_recorded"] = plan.steps_recorded;
  j["steps_computed"] = plan.steps_computed;
  j["bed_core_hours"] = plan.bed_core_hours;
  j["bed_core_hours_most"] = plan.bed_core_hours_most;
  j["beds"] = nlohmann::json::array();
  for (const auto& b : plan.beds)
    j["beds"].push_back({{"bed", b.file}, {"first_run", b.label}, {"grains", b.grains}, {"tiled", b.tiled},
                         {"settle_step", b.settle_step}, {"settle_time", b.settle_time}, {"settle_time_most", b.settle_time_most},
                         {"grain_steps", b.grain_steps}, {"core_hours", b.core_hours}, {"core_hours_most", b.core_hours_most}});
  j["runs"] = nlohmann::json::array();
  std::map<std::string, std::pair<double, long>> points;
  for (const auto& r : plan.runs) {
    nlohmann::json e = {{"run", r.label},   {"key", r.key},   {"status", status_name(r.status)}, {"prefix", r.prefix},
                        {"grains", r.grains}, {"steps", r.steps}, {"steps_to_compute", r.steps_to_compute},
                        {"grain_steps", r.grain_steps}, {"core_hours", r.core_hours}, {"D_over_d", r.intruder_diameter_over_d}};
    e["forked_from"] = r.forked_from.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.forked_from);
    e["measured_core_hours"] = r.measured_core_hours ? nlohmann::json(*r.measured_core_hours) : nlohmann::json(nullptr);
    j["runs"].push_back(e);
    auto& p = points[point_of(r)];
    p.first += r.core_hours;
    if (!r.prefix) ++p.second;
  }
  j["points"] = nlohmann::json::array();
  for (const auto& [name, p] : points) j["points"].push_back({{"point", name}, {"core_hours", p.first}, {"runs", p.second}});
  return j;
}

std::string plan_text(const SweepPlan& plan, const std::optional<ErrorCost>& reference) {
  std::ostringstream o;
  const auto hours = [](double h) { return h < 1.0 ? core::significant(60.0 * h, 2) + " min" : core::significant(h, 2) + " h"; };
  o << (plan.from_nothing ? "cost from nothing of " : "plan of ") << plan.name << " at " << core::significant(plan.throughput.grain_steps_per_core_second, 2)
    << " grain-steps per core-second (" << plan.throughput.source << "), " << plan.cores << " cores\n";
  for (const auto& b : plan.beds)
    o << "  bed of " << b.label << " (" << (b.tiled ? "tiled" : "settled whole") << "): " << b.grains << " grains x "
      << core::significant(b.settle_time, 2) << " s of settling at " << core::significant(b.settle_step, 2) << " s = "
      << core::significant(b.grain_steps, 2) << " grain-steps, about " << hours(b.core_hours) << " of a core (at most "
      << hours(b.core_hours_most) << ")\n";
  for (const auto& r : plan.runs) {
    o << "  " << r.label << " [" << status_name(r.status) << "]: ";
    if (r.status == RunStatus::finished && !r.prefix) {
      o << r.steps << " steps";
      if (r.measured_core_hours) o << ", took " << hours(*r.measured_core_hours) << " of a core";
      o << "\n";
      continue;
    }
    o << r.grains << " grains x " << r.steps_to_compute << " steps";
    if (r.steps_to_compute != r.steps) o << " (of " << r.steps << (r.forked_from.empty() ? "" : ", the rest forked") << ")";
    o << " = " << core::significant(r.grain_steps, 2) << " grain-steps, " << hours(r.core_hours) << " of a core\n";
  }
  std::map<std::string, double> points;
  for (const auto& r : plan.runs) points[point_of(r)] += r.core_hours;
  o << "per figure point (core time " << (plan.from_nothing ? "from nothing" : "still to compute") << "):";
  for (const auto& [name, h] : points) o << "  " << name << ": " << hours(h) << ";";
  o << "\ntotal: " << core::significant(plan.grain_steps, 2) << " grain-steps, " << hours(plan.core_hours) << " of a core, "
    << hours(plan.wall_hours) << " of wall time on " << plan.cores << " cores";
  if (!plan.beds.empty())
    o << " (" << plan.beds.size() << (plan.beds.size() == 1 ? " bed: " : " beds: ") << hours(plan.bed_core_hours) << " of a core, at most "
      << hours(plan.bed_core_hours_most) << ")";
  if (plan.steps_recorded > 0.0)
    o << "; the unfinished runs integrate " << core::significant(plan.steps_computed / plan.steps_recorded, 2) << " of the steps they record";
  o << "\n";
  const double per_hour = plan.throughput.grain_steps_per_core_second * 3600.0;
  if (reference)
    o << "error per cost at D = 15 d (the paper preset's " << reference->runs << " committed ramps): C_AM = "
      << core::with_error(reference->cam, reference->cam_error) << " (the fit's error, one bed) for " << core::significant(reference->grain_steps, 2)
      << " grain-steps, " << hours(reference->grain_steps / per_hour) << " of a core at this throughput; the error falls as "
      << "1/sqrt(cost): +-0.05 takes " << hours(reference->grain_steps_for(0.05) / per_hour) << " of a core, +-0.1 "
      << hours(reference->grain_steps_for(0.1) / per_hour) << "\n";
  else
    o << "error per cost at D = 15 d: the paper preset's committed ramps are not in figures/runs/paper here\n";
  return o.str();
}

nlohmann::json plan_json(const Sweep& sweep, const RunCache& cache, std::optional<double> throughput, int cores, bool from_nothing,
                         const fs::path& paper_cache) {
  const Throughput t = measured_throughput(cache, throughput);
  nlohmann::json j = to_json(plan_sweep(sweep, cache, t, cores, from_nothing));
  const auto reference = error_cost_at_15d(paper_cache);
  j["error_cost_at_15d"] = reference ? to_json(*reference, t) : nlohmann::json(nullptr);
  return j;
}

}  // namespace addedmass::compare
