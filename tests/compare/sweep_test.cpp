// Sweep files: the merge of a run's keys over the base, the cache key, and bad sweeps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "addedmass/compare/figures/figures.hpp"
#include "addedmass/compare/study/plan.hpp"
#include "addedmass/compare/study/sweep.hpp"
#include "addedmass/dem/bed.hpp"
#include "addedmass/dem/run.hpp"
#include "addedmass/model/grains.hpp"
#include "addedmass/model/summary.hpp"
#include "addedmass/core/error.hpp"

namespace {
using namespace addedmass;
namespace fs = std::filesystem;

const char* kSweep = R"(
name = "demo"
[base]
name = "base"
[base.motion]
program = "ramp"
acceleration = 100.0
[base.container]
length = 0.3
[[run]]
label = "slow"
[[run]]
label = "fast"
set = { motion = { acceleration = 400.0 }, record = { block_steps = 50 } }
)";

TEST(Sweep, RunKeysAreMergedOverTheBaseKeyByKey) {
  const auto sweep = compare::parse_sweep(kSweep, "demo.toml", ".");
  ASSERT_EQ(sweep.runs.size(), 2u);
  EXPECT_EQ(sweep.name, "demo");
  EXPECT_EQ(sweep.runs[0].label, "slow");
  EXPECT_EQ(sweep.runs[0].scene.motion.acceleration, 100.0);
  EXPECT_EQ(sweep.runs[1].scene.motion.acceleration, 400.0);
  // The rest of [motion] is the base's, not the default's.
  EXPECT_EQ(sweep.runs[1].scene.motion.program, model::Program::ramp);
  EXPECT_EQ(sweep.runs[1].scene.container.length, 0.3);
  EXPECT_EQ(sweep.runs[1].scene.record.block_steps, 50);
  EXPECT_EQ(sweep.runs[1].scene.name, "demo/fast");
}

TEST(Sweep, TheCacheKeyIsThePhysicsNotTheNameOrThreads) {
  const auto sweep = compare::parse_sweep(kSweep, "demo.toml", ".");
  model::Scene a = sweep.runs[0].scene, b = a;
  b.name = "other";
  b.threads = 2;
  b.output.checkpoint_seconds = 10;
  EXPECT_EQ(compare::run_key(a), compare::run_key(b));
  b.motion.acceleration = 101.0;
  EXPECT_NE(compare::run_key(a), compare::run_key(b));
  EXPECT_NE(compare::run_key(sweep.runs[0].scene), compare::run_key(sweep.runs[1].scene));
  EXPECT_EQ(compare::run_key(a).size(), 16u);
}

TEST(Sweep, BaseSceneFromAFileRelativeToTheSweep) {
  const fs::path dir = fs::temp_directory_path() / ("addedmass_sweep_" + std::to_string(::getpid()));
  fs::create_directories(dir / "scenes");
  std::ofstream(dir / "scenes" / "base.toml") << "[intruder]\ndiameter = 0.01\n";
  std::ofstream(dir / "s.toml") << "base = \"scenes/base.toml\"\n[[run]]\nlabel = \"a\"\nset = { motion = { speed = 0.2 } }\n";
  const auto sweep = compare::read_sweep(dir / "s.toml");
  EXPECT_EQ(sweep.runs[0].scene.intruder.diameter, 0.01);
  EXPECT_EQ(sweep.runs[0].scene.motion.speed, 0.2);
  // The cache: a fresh run, its directory and its bed named by keys.
  const compare::RunCache cache(dir / "cache");
  EXPECT_EQ(cache.status(sweep.runs[0].scene), compare::RunStatus::fresh);
  const auto lines = compare::sweep_commands(sweep, cache, "addedmass");
  ASSERT_EQ(lines.size(), 2u);  // prepare the bed, then the run
  EXPECT_NE(lines[0].find("dem' 'prepare"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find("dem' 'run"), std::string::npos) << lines[1];
  EXPECT_TRUE(fs::exists(cache.run_directory(sweep.runs[0].scene) / "scene.toml"));
  EXPECT_NE(lines[1].find("' > '"), std::string::npos) << lines[1];  // a fresh run starts its log
  // With a checkpoint the run resumes, and its log goes on where it stopped.
  std::ofstream(cache.run_directory(sweep.runs[0].scene) / "checkpoint.bin") << "cut";
  EXPECT_EQ(cache.status(sweep.runs[0].scene), compare::RunStatus::resumable);
  const auto resumed = compare::sweep_commands(sweep, cache, "addedmass");
  ASSERT_EQ(resumed.size(), 2u);
  EXPECT_NE(resumed[1].find("'--resume' >> '"), std::string::npos) << resumed[1];
  std::ofstream(cache.run_directory(sweep.runs[0].scene) / "summary.json") << "{}";
  EXPECT_EQ(cache.status(sweep.runs[0].scene), compare::RunStatus::finished);
  EXPECT_TRUE(compare::sweep_commands(sweep, cache, "addedmass").empty());  // a finished run is never redone
  fs::remove_all(dir);
}

void expect_bad(const std::string& text, const std::string& named) {
  try {
    compare::parse_sweep(text, "bad.toml", ".");
    ADD_FAILURE() << "accepted: " << text;
  } catch (const core::InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find(named), std::string::npos) << e.what();
  }
}

TEST(Sweep, BadSweepsAreRefusedNamingTheKey) {
  expect_bad("name = \"x\"\n", "run");                                          // no runs
  expect_bad("name = \"x\"\n[[run]]\nlabel = \"a\n", "(line 3)");                 // not TOML: the line named
  expect_bad("colour = 1\n[[run]]\nlabel = \"a\"\n", "colour");                 // unknown top-level key
  expect_bad("[[run]]\nlabel = \"a\"\nspeed = 2\n", "run[0].speed");            // unknown run key
  expect_bad("[[run]]\nset = {}\n", "run[0].label");                            // no label
  expect_bad("[[run]]\nlabel = \"a\"\n[[run]]\nlabel = \"a\"\n", "appears twice");
  expect_bad("[[run]]\nlabel = \"a\"\nset = { motion = { sped = 2 } }\n", "motion.sped");  // unknown scene key
  expect_bad("[[run]]\nlabel = \"a\"\nset = { motion = { speed = -1.0 } }\n", "motion.speed");
  expect_bad("[[run]\nlabel = \"a\"\n", "bad.toml");                             // not TOML
  expect_bad("base = \"/nonexistent.toml\"\n[[run]]\nlabel = \"a\"\n", "/nonexistent.toml");
}

}  // namespace

// Every run of every figure preset passes the pre-run checks: the refusals of extreme
// scenes (model::preflight) touch none of the project's own sweeps.
TEST(Sweep, EveryPresetRunPassesThePreflight) {
  int runs = 0;
  for (const auto preset : {addedmass::compare::Preset::quick, addedmass::compare::Preset::paper})
    for (const auto figure : {addedmass::compare::Figure::fig2, addedmass::compare::Figure::fig3, addedmass::compare::Figure::fig4,
                              addedmass::compare::Figure::precision, addedmass::compare::Figure::sphere}) {
      std::vector<std::string> names;
      try {
        names = addedmass::compare::sweeps_for(figure, preset);
      } catch (const addedmass::core::InvalidParameter&) {
        continue;  // a figure the preset does not draw
      }
      for (const auto& name : names) {
        const auto sweep = addedmass::compare::parse_sweep(addedmass::compare::preset_sweep_text(name, preset), name, ".");
        for (const auto& run : sweep.runs) {
          EXPECT_NO_THROW(addedmass::model::preflight(run.scene, addedmass::model::derive(run.scene))) << name << " " << run.label;
          ++runs;
        }
      }
    }
  EXPECT_GT(runs, 40);
}

// The committed paper-preset runs sit in directories named by their cache key: each run's
// scene.toml, read back, must give that key again, or a figure would rerun every run.
TEST(Sweep, CommittedRunsKeepTheirCacheKeys) {
  const std::filesystem::path runs = std::filesystem::path(ADDEDMASS_SOURCE_DIR) / "figures/runs/paper";
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(runs)) {
    // (A ramp's shared prefix, "prefix-KEY", is a checkpoint, not a run: git ignores them,
    // but for the D = 100 d one's scene and log, kept beside the run that forked from it.)
    if (!std::filesystem::exists(entry.path() / "scene.toml") || entry.path().filename().string().rfind("prefix-", 0) == 0) continue;
    const addedmass::model::Scene scene = addedmass::model::read_scene(entry.path() / "scene.toml");
    EXPECT_EQ(addedmass::compare::run_key(scene), entry.path().filename().string()) << entry.path();
    ++checked;
  }
  EXPECT_GE(checked, 30);
}

namespace {
std::vector<std::string> record_lines(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  return lines;
}
}  // namespace

// A program that links the libraries runs its sweeps in its own process (the default
// launcher); the command line's child processes give the same record, bit for bit.
TEST(Sweep, InProcessAndChildProcessLaunchersGiveTheSameRecord) {
  const char* text = R"(
name = "tiny"
[base]
[base.container]
length = 0.03
[base.bed]
height = 0.012
settle_time_max = 0.3
[base.intruder]
diameter = 0.004
x0 = 0.006
depth = 0.004
[base.motion]
end = 0.5
[base.time]
step_factor = 25
[base.record]
block_steps = 1000
[[run]]
label = "steady"
)";
  const auto sweep = compare::parse_sweep(text, "tiny.toml", ".");
  const fs::path root = fs::temp_directory_path() / ("addedmass_launchers_" + std::to_string(::getpid()));
  fs::remove_all(root);
  compare::SweepOptions quiet;
  quiet.quiet = true;
  const auto in_process = compare::run_sweep(sweep, compare::RunCache(root / "a"), quiet);
  compare::ChildProcessLauncher children(ADDEDMASS_EXE);
  quiet.launcher = &children;
  const auto child = compare::run_sweep(sweep, compare::RunCache(root / "b"), quiet);
  ASSERT_EQ(in_process.size(), 1u);
  ASSERT_EQ(child.size(), 1u);
  EXPECT_TRUE(fs::exists(in_process[0] / "summary.json"));
  const auto a = record_lines(in_process[0] / "forces.csv"), b = record_lines(child[0] / "forces.csv");
  EXPECT_GT(a.size(), 5u);
  EXPECT_EQ(a, b);
  fs::remove_all(root);
}

// Two ramps that share their start: the bed, the physics, U_i and t_a.
const char* const kTinyRamps = R"(
name = "tiny-ramps"
[base]
[base.container]
length = 0.03
[base.bed]
height = 0.012
settle_time_max = 0.3
[base.intruder]
diameter = 0.004
x0 = 0.006
depth = 0.004
[base.motion]
program = "ramp"
initial_speed = 0.5
final_speed = 1.0
ramp_start = 0.008
end = 0.55
[base.time]
step_factor = 25
[base.record]
block_steps = 500
[[run]]
label = "gamma-100"
set = { motion = { acceleration = 100.0 } }
[[run]]
label = "gamma-400"
set = { motion = { acceleration = 400.0 } }
)";

// The commands for a scheduler: the bed, the prefix, then the branches, one thread each.
void expect_the_prefix_listed_first(const compare::Sweep& sweep, const compare::RunCache& forked) {
  const auto commands = compare::sweep_commands(sweep, forked, ADDEDMASS_EXE);
  ASSERT_EQ(commands.size(), 4u);  // the bed, the prefix, two branches
  // One thread each, the bed's line too: lines run side by side must not oversubscribe.
  EXPECT_NE(commands[0].find("'prepare'"), std::string::npos) << commands[0];
  for (const auto& line : commands) EXPECT_NE(line.find("'--threads' '1'"), std::string::npos) << line;
  EXPECT_NE(commands[1].find("--prefix-only"), std::string::npos) << commands[1];
  for (std::size_t i : {2u, 3u}) EXPECT_NE(commands[i].find("--fork-from"), std::string::npos) << commands[i];

}

// The plan before the runs: the prefix once, each branch its steps after the fork, and the
// bed the branches share, once, before them, its cost in the totals.
compare::SweepPlan expect_the_plan_before_the_runs(const compare::Sweep& sweep, const compare::RunCache& forked, const compare::SweepWork& work) {
  const compare::Throughput given = compare::measured_throughput(forked, 1e8);
  const compare::SweepPlan plan = compare::plan_sweep(sweep, forked, given, 2);
  if (plan.runs.size() != 3u || plan.beds.size() != 1u) {
    ADD_FAILURE() << "the plan has " << plan.runs.size() << " runs and " << plan.beds.size() << " beds, not 3 and 1";
    return plan;
  }
  EXPECT_TRUE(plan.runs[0].prefix);
  EXPECT_EQ(plan.runs[0].steps_to_compute, work.prefixes[0].fork.steps);
  for (std::size_t i : {1u, 2u}) {
    EXPECT_EQ(plan.runs[i].forked_from, work.prefixes[0].fork.key);
    EXPECT_EQ(plan.runs[i].steps_to_compute, plan.runs[i].steps - work.prefixes[0].fork.steps);
  }
  const compare::PlannedBed& bed = plan.beds[0];
  EXPECT_EQ(bed.file, forked.bed_file(sweep.runs[0].scene).string());
  EXPECT_FALSE(bed.tiled);
  EXPECT_NEAR(bed.grain_steps, static_cast<double>(bed.grains) * bed.settle_time / bed.settle_step, 1e-9 * bed.grain_steps);
  EXPECT_GT(bed.core_hours_most, bed.core_hours);
  double run_grain_steps = 0.0;
  for (const auto& r : plan.runs) run_grain_steps += r.grain_steps;
  EXPECT_NEAR(plan.grain_steps, run_grain_steps + bed.grain_steps, 1e-9 * plan.grain_steps);
  EXPECT_NEAR(plan.bed_core_hours, bed.core_hours, 1e-15);
  EXPECT_NEAR(plan.core_hours, plan.grain_steps / 1e8 / 3600.0, 1e-12 * plan.core_hours);
  EXPECT_NEAR(plan.wall_hours, plan.core_hours / 2.0, 1e-12 * plan.core_hours);
  EXPECT_THROW(compare::measured_throughput(forked, -1.0), core::InvalidParameter);

  return plan;
}

// Each branch writes the record its run alone, from step 0, writes.
void expect_branches_as_unforked_runs(const compare::Sweep& sweep, const compare::RunCache& forked, const compare::SweepWork& work,
                                      const compare::SweepPlan& plan, const fs::path& root) {
  compare::SweepOptions quiet;
  quiet.quiet = true;
  compare::ChildProcessLauncher children(ADDEDMASS_EXE);
  quiet.launcher = &children;
  const auto branches = compare::run_sweep(sweep, forked, quiet);
  EXPECT_TRUE(fs::exists(forked.prefix_directory(work.prefixes[0].fork) / "prefix.bin"));
  // The prefix is finished for its own bed, and not for a bed prepared otherwise.
  const std::uint64_t bed_print = model::bed_fingerprint(sweep.runs[0].scene);
  EXPECT_EQ(forked.prefix_status(work.prefixes[0].fork, bed_print), compare::RunStatus::finished);
  EXPECT_EQ(forked.prefix_status(work.prefixes[0].fork, bed_print ^ 1), compare::RunStatus::fresh);
  quiet.launcher = nullptr;
  for (std::size_t i = 0; i < sweep.runs.size(); ++i) {
    compare::Sweep alone{sweep.name, {sweep.runs[i]}};
    const compare::RunCache unforked(root / ("alone-" + std::to_string(i)));
    EXPECT_TRUE(compare::sweep_work(alone, unforked).prefixes.empty());  // one run: nothing to share
    const auto dirs = compare::run_sweep(alone, unforked, quiet);
    const auto a = record_lines(branches[i] / "forces.csv"), b = record_lines(dirs[0] / "forces.csv");
    EXPECT_GT(a.size(), 5u);
    EXPECT_EQ(a, b) << sweep.runs[i].label;
    const auto summary = model::read_summary(branches[i] / "summary.json");
    EXPECT_EQ(summary.forked_from, std::optional<std::string>{work.prefixes[0].fork.key});
    EXPECT_EQ(*summary.steps - *summary.steps_computed, work.prefixes[0].fork.steps);
    EXPECT_EQ(*summary.steps, plan.runs[i + 1].steps) << "the plan's steps are the run's";
  }
}

// The bed settled for as long as the plan expected; once run, nothing is left to compute;
// a third ramp alone branches from the prefix that is already there.
void expect_the_plan_after_the_runs(const compare::Sweep& sweep, const compare::RunCache& forked, const compare::PlannedBed& bed) {
  const compare::Throughput given = compare::measured_throughput(forked, 1e8);
  // Within the spread of the measured
  // beds the model is the median of (2.3-5.1 fall times: a factor 1.6 either way).
  const model::Bed settled = model::load_bed(forked.bed_file(sweep.runs[0].scene));
  EXPECT_GT(settled.measures.settle_time, bed.settle_time / 2.0);
  EXPECT_LT(settled.measures.settle_time, bed.settle_time * 2.0);
  std::printf("the bed settled for %.3f s, %.3f s expected\n", settled.measures.settle_time, bed.settle_time);
  // Once run: nothing left to compute, the runs' own cost listed, the throughput theirs.
  const compare::SweepPlan after = compare::plan_sweep(sweep, forked, compare::measured_throughput(forked, std::nullopt), 2);
  EXPECT_EQ(after.grain_steps, 0.0);
  EXPECT_TRUE(after.beds.empty());
  EXPECT_EQ(compare::plan_sweep(sweep, forked, given, 2, true).beds.size(), 1u) << "from nothing, the bed is costed";
  EXPECT_EQ(after.throughput.runs, 2);
  for (const auto& r : after.runs) EXPECT_TRUE(r.prefix || r.measured_core_hours) << r.label;
  // A third ramp alone branches from the prefix that is already there.
  compare::Sweep third{sweep.name, {sweep.runs[0]}};
  third.runs[0].scene.motion.acceleration = 200.0;
  const auto later = compare::sweep_work(third, forked);
  ASSERT_EQ(later.prefixes.size(), 1u);
  EXPECT_EQ(later.prefixes[0].status, compare::RunStatus::finished);
  EXPECT_TRUE(later.runs[0].fork.has_value());
}

// Ramps sharing their start: the sweep integrates the prefix once (a child process with
// --prefix-only), the branches continue from it (--fork-from), and each record is the one its
// run alone, from step 0, writes. The commands for a scheduler list the prefix first.
TEST(Sweep, ForkedRampsGiveTheRecordsOfUnforkedOnes) {
  const auto sweep = compare::parse_sweep(kTinyRamps, "tiny-ramps.toml", ".");
  const fs::path root = fs::temp_directory_path() / ("addedmass_forks_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const compare::RunCache forked(root / "forked");
  const auto work = compare::sweep_work(sweep, forked);
  ASSERT_EQ(work.prefixes.size(), 1u);
  ASSERT_EQ(work.runs.size(), 2u);
  expect_the_prefix_listed_first(sweep, forked);
  const compare::SweepPlan plan = expect_the_plan_before_the_runs(sweep, forked, work);
  ASSERT_EQ(plan.runs.size(), 3u);
  ASSERT_EQ(plan.beds.size(), 1u);
  expect_branches_as_unforked_runs(sweep, forked, work, plan, root);
  expect_the_plan_after_the_runs(sweep, forked, plan.beds[0]);
  fs::remove_all(root);
}

// The presets are data rendered by one writer: what it renders is the text of the sweep
// files committed beside the figures (their runs, and so their cache keys, unchanged).
TEST(Sweep, PresetsRenderTheCommittedSweepFiles) {
  int compared = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(ADDEDMASS_SOURCE_DIR) / "figures/data")) {
    const std::string file = entry.path().filename().string();
    const auto suffix = file.find(".sweep.toml");
    // bed_spread, kernel and heap are the scripts' own sweeps (scripts/bed_spread.sh, kernel_*.sh, heap.sh), not a preset's.
    if (suffix == std::string::npos || file.rfind("bed_spread", 0) == 0 || file.rfind("kernel", 0) == 0 || file.rfind("heap", 0) == 0) continue;
    const auto underscore = file.rfind('_', suffix);
    const std::string sweep = file.substr(0, underscore), preset = file.substr(underscore + 1, suffix - underscore - 1);
    std::ifstream in(entry.path());
    std::string committed, line;
    while (std::getline(in, line))
      if (line.rfind("# generated by", 0) != 0) committed += line + "\n";
    EXPECT_EQ(compare::preset_sweep_text(sweep, compare::parse_preset(preset)), committed) << file;
    ++compared;
  }
  EXPECT_GE(compared, 11);
}

// The size sweep is the paper's D = 15 d bed scaled to D: at D = 15 d its first bed's ramps
// are the unsteady sweep's own runs (the same cache keys), at D = 30 d every length doubles,
// and below D = 7.5 d the floors in grains (L >= 150 d, H >= 30 d) set the bed.
TEST(Sweep, TheSizeSweepIsThePaperBedScaledToD) {
  const auto text = [](const std::string& name) { return compare::preset_sweep_text(name, compare::Preset::paper); };
  const auto size = compare::parse_sweep(text("size"), "size", ".");
  const auto unsteady = compare::parse_sweep(text("unsteady"), "unsteady", ".");
  const auto find = [](const compare::Sweep& s, const std::string& label) -> const model::Scene& {
    for (const auto& r : s.runs)
      if (r.label == label) return r.scene;
    throw std::runtime_error("no run " + label);
  };
  for (const char* g : {"125", "250", "500"})
    EXPECT_EQ(compare::run_key(find(size, std::string("D-15d-seed-1-gamma-") + g)), compare::run_key(find(unsteady, std::string("gamma-") + g))) << g;
  const model::Scene& paper = find(unsteady, "gamma-125");
  const model::Scene& twice = find(size, "D-30d-seed-2-gamma-125");
  EXPECT_NEAR(twice.container.length, 2 * paper.container.length, 1e-12);
  EXPECT_NEAR(twice.bed.height, 2 * paper.bed.height, 1e-12);
  EXPECT_NEAR(twice.intruder.x0, 2 * paper.intruder.x0, 1e-12);
  EXPECT_NEAR(*twice.intruder.depth, 2 * *paper.intruder.depth, 1e-12);
  EXPECT_NEAR(twice.motion.ramp_start, 2 * paper.motion.ramp_start, 1e-12);
  EXPECT_EQ(twice.bed.seed, 2u);
  const model::Scene& smallest = find(size, "D-1d-seed-6-gamma-1000");
  EXPECT_NEAR(smallest.container.length, 150 * smallest.grains.diameter, 1e-12);
  EXPECT_NEAR(smallest.bed.height, 30 * smallest.grains.diameter, 1e-12);
  EXPECT_NEAR(smallest.intruder.diameter, smallest.grains.diameter, 1e-15);
  // Every size of the paper's range, 1 <= D/d <= 100.
  std::set<double> ratios;
  for (const auto& r : size.runs) ratios.insert(r.scene.intruder.diameter / r.scene.grains.diameter);
  EXPECT_EQ(ratios.size(), 11u);
  EXPECT_NEAR(*ratios.begin(), 1.0, 1e-9);
  EXPECT_NEAR(*ratios.rbegin(), 100.0, 1e-9);
}

// The field at every size is sampled on the size sweep's first bed of each D (the same bed,
// prepared once for both), below the intruder, with rings that span 10 d where D is small.
TEST(Sweep, TheSizeFieldSweepSamplesEverySizeOnTheSizeSweepsBeds) {
  const auto text = [](const std::string& name) { return compare::preset_sweep_text(name, compare::Preset::paper); };
  const auto size = compare::parse_sweep(text("size"), "size", ".");
  const auto field = compare::parse_sweep(text("size-field"), "size-field", ".");
  std::map<double, std::uint64_t> first_beds;
  for (const auto& r : size.runs)
    if (r.scene.bed.seed == 1) first_beds[r.scene.intruder.diameter / r.scene.grains.diameter] = model::bed_fingerprint(r.scene);
  ASSERT_EQ(first_beds.size(), 11u);
  ASSERT_EQ(field.runs.size(), 11u);
  for (const auto& r : field.runs) {
    const double ratio = r.scene.intruder.diameter / r.scene.grains.diameter;
    ASSERT_TRUE(first_beds.count(ratio)) << r.label;
    EXPECT_EQ(model::bed_fingerprint(r.scene), first_beds[ratio]) << r.label;
    EXPECT_TRUE(r.scene.field.enabled()) << r.label;
    EXPECT_TRUE(r.scene.field.lower_half) << r.label;
    EXPECT_GE((r.scene.field.radius_max - 0.5) * ratio, std::min(10.0, 2.5 * ratio) - 1e-9) << r.label;
    EXPECT_EQ(r.scene.motion.program, model::Program::constant) << r.label;
  }
}

// The sphere's sweeps: every size in a periodic 3D box of at least 3 D across, 15 D long and
// 3 D deep, ending 3 D short of the far wall; the width sweep's W = 3 D runs are the size
// sweep's own (one cache key each); the cylinder runs on the 2D size sweep's D = 5 d bed
// rule and program, across a width of 5 d.
TEST(Sweep, TheSphereSweepsShareTheirRunsAndScaleWithD) {
  const auto parsed = [](const std::string& name) { return compare::parse_sweep(compare::preset_sweep_text(name, compare::Preset::paper), name, "."); };
  const auto size = parsed("sphere-size"), width = parsed("sphere-width"), cylinder = parsed("cylinder"), disks = parsed("size");
  std::map<std::string, std::string> size_keys;  // label -> key
  std::set<double> ratios;
  for (const auto& r : size.runs) {
    const model::Scene& s = r.scene;
    const double D = s.intruder.diameter;
    ratios.insert(D / s.grains.diameter);
    EXPECT_EQ(s.dimension, 3) << r.label;
    EXPECT_EQ(s.container.sides, "periodic") << r.label;
    EXPECT_GE(*s.container.width, 3 * D - 1e-12) << r.label;
    EXPECT_GE(s.container.length, 15 * D - 1e-12) << r.label;
    EXPECT_GE(s.bed.height, 3 * D - 1e-12) << r.label;
    EXPECT_GE((1.0 - s.motion.end) * s.container.length, 3 * D - 1e-12) << r.label;
    EXPECT_EQ(s.motion.program, model::Program::ramp) << r.label;
    size_keys[r.label] = compare::run_key(s);
  }
  EXPECT_EQ(ratios, (std::set<double>{2, 3, 5, 7.5, 10}));
  int shared = 0;
  for (const auto& r : width.runs) {
    if (r.label.find("-W-3D-") == std::string::npos || r.label.find("gamma") == std::string::npos) continue;
    const std::string seed_and_ramp = r.label.substr(r.label.find("seed"));
    ASSERT_TRUE(size_keys.count("D-5d-" + seed_and_ramp)) << r.label;
    EXPECT_EQ(compare::run_key(r.scene), size_keys["D-5d-" + seed_and_ramp]) << r.label;
    ++shared;
  }
  EXPECT_EQ(shared, 6);
  int matched = 0;
  for (const auto& r : cylinder.runs) {
    EXPECT_EQ(r.scene.intruder.shape, "cylinder") << r.label;
    EXPECT_NEAR(*r.scene.container.width, 5 * r.scene.grains.diameter, 1e-15) << r.label;
    for (const auto& d : disks.runs)
      if (d.label == r.label) {  // D-5d-seed-N-gamma-G: the same ramp on the disk's bed rule
        EXPECT_EQ(d.scene.dimension, 2);
        EXPECT_DOUBLE_EQ(r.scene.container.length, d.scene.container.length) << r.label;
        EXPECT_DOUBLE_EQ(r.scene.bed.height, d.scene.bed.height) << r.label;
        EXPECT_DOUBLE_EQ(r.scene.intruder.diameter, d.scene.intruder.diameter) << r.label;
        EXPECT_DOUBLE_EQ(*r.scene.intruder.depth, *d.scene.intruder.depth) << r.label;
        EXPECT_DOUBLE_EQ(r.scene.motion.ramp_start, d.scene.motion.ramp_start) << r.label;
        EXPECT_DOUBLE_EQ(r.scene.motion.acceleration, d.scene.motion.acceleration) << r.label;
        EXPECT_DOUBLE_EQ(r.scene.motion.end, d.scene.motion.end) << r.label;
        ++matched;
      }
  }
  EXPECT_EQ(matched, 12);  // four beds, three ramps
}

TEST(Sweep, ATiledBedIsPlannedOverTheEnginesTileLayout) {
  const auto size = compare::parse_sweep(compare::preset_sweep_text("size", compare::Preset::paper), "size", ".");
  const model::Scene* biggest = nullptr;
  for (const auto& r : size.runs)
    if (r.label == "D-100d-seed-1-gamma-500") biggest = &r.scene;
  ASSERT_NE(biggest, nullptr);
  // L = 2.5 m in tiles of 0.1 m; the intruder (x0 = 0.25 m, D = 0.1 m) reaches 0.10-0.40 m
  // within a diameter of its edge. The reach's left end, 0.25 - 0.15 m, falls on the seam
  // at 0.1 m and rounds just below it: the block is tiles 0 to 4 (its settling has five
  // tiles' grains, less the intruder's, 201,940 of 1,042,884).
  const dem::TileLayout layout = dem::tile_layout(*biggest);
  EXPECT_EQ(layout.tiles, 25);
  EXPECT_NEAR(layout.width, 0.1, 1e-15);
  EXPECT_EQ(layout.first_block, 0);
  EXPECT_EQ(layout.last_block, 4);
  // Against the left wall the block starts with the first tile; a tile count rounds to the
  // nearest, its width then what makes them fill the container.
  model::Scene left = *biggest;
  left.intruder.x0 = 0.12;
  left.container.length = 2.46;
  const dem::TileLayout l = dem::tile_layout(left);
  EXPECT_EQ(l.tiles, 25);
  EXPECT_NEAR(l.width, 2.46 / 25, 1e-15);
  EXPECT_EQ(l.first_block, 0);
  EXPECT_EQ(l.last_block, 2);  // 0.27 m / 0.0984 m: the third tile
  // The plan, with periodic seams (D = 100 d's): the patch (a tile's grains), the block
  // (five tiles' grains) and the far tile for one settling each of 3.2 fall times, the
  // whole bed for kPeriodicTiledRelaxation; with mirrored seams no end tile, and the whole
  // bed for kTiledRelaxation.
  ASSERT_EQ(biggest->bed.tile_seams, "periodic");
  const compare::PlannedBed bed = compare::plan_bed(*biggest, compare::Throughput{1e8, "given", 0});
  EXPECT_TRUE(bed.tiled);
  const double n = static_cast<double>(bed.grains), one = compare::kSettleFallTimes * std::sqrt(2.0 * biggest->bed.height / biggest->gravity);
  EXPECT_NEAR(bed.grain_steps * bed.settle_step, (2 * n / 25 + 5 * n / 25) * one + n * compare::kPeriodicTiledRelaxation, 1e-9 * n);
  EXPECT_NEAR(bed.settle_time, 3 * one + compare::kPeriodicTiledRelaxation, 1e-12);
  model::Scene mirrored = *biggest;
  mirrored.bed.tile_seams = "mirrored";
  const compare::PlannedBed m = compare::plan_bed(mirrored, compare::Throughput{1e8, "given", 0});
  EXPECT_NEAR(m.grain_steps * m.settle_step, (n / 25 + 5 * n / 25) * one + n * compare::kTiledRelaxation, 1e-9 * n);
  EXPECT_NEAR(m.settle_time, 2 * one + compare::kTiledRelaxation, 1e-12);
  model::Scene whole = *biggest;
  whole.bed.tile_width.reset();
  EXPECT_THROW(dem::tile_layout(whole), addedmass::core::InvalidParameter);
}
