#include "addedmass/compare/study/sweep.hpp"
#include "addedmass/dem/run.hpp"

#include <fcntl.h>
#include <omp.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "addedmass/core/files.hpp"
#include "addedmass/dem/bed.hpp"
#include "addedmass/core/binary.hpp"
#include "addedmass/core/checksum.hpp"
#include "addedmass/core/error.hpp"

namespace addedmass::compare {
namespace fs = std::filesystem;
using core::InvalidParameter;

namespace {

void merge(toml::table& into, const toml::table& from) {
  for (const auto& [key, node] : from) {
    if (const toml::table* sub = node.as_table()) {
      toml::node* existing = into.get(key);
      if (existing && existing->is_table()) {
        merge(*existing->as_table(), *sub);
        continue;
      }
    }
    into.insert_or_assign(key, node);
  }
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

InvalidParameter not_toml(const std::string& file, const toml::parse_error& e) {
  return InvalidParameter(file, "not valid TOML: " + std::string(e.description()) + " (line " + std::to_string(e.source().begin.line) + ")");
}

// A checkpoint this engine can go on from on this bed: its revision, and its bed (0: a
// checkpoint too old to say).
bool continues_on(const dem::CheckpointInfo& c, std::uint64_t bed) {
  return c.engine_revision == dem::kEngineRevision && (c.bed == 0 || c.bed == bed);
}

}  // namespace

Sweep parse_sweep(std::string_view text, const std::string& source, const fs::path& base_directory) {
  toml::table doc;
  try {
    doc = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw not_toml(source, e);
  }
  for (const auto& [key, node] : doc)
    if (key != "name" && key != "base" && key != "run") throw InvalidParameter(std::string(key.str()), "unknown key in the sweep " + source);
  Sweep sweep;
  sweep.name = doc["name"].value_or(std::string("sweep"));
  toml::table base;
  if (const toml::node* b = doc.get("base")) {
    if (const auto* path = b->as_string()) {
      const fs::path file = base_directory / path->get();
      const std::string content = core::read_input_file(file, "base scene");
      try {
        base = toml::parse(content, file.string());
      } catch (const toml::parse_error& e) {
        throw not_toml(file.string(), e);
      }
    } else if (const auto* table = b->as_table()) {
      base = *table;
    } else {
      throw InvalidParameter("base", "must be a scene file name or a table");
    }
  }
  const toml::array* runs = doc["run"].as_array();
  if (!runs || runs->empty()) throw InvalidParameter("run", "the sweep " + source + " lists no [[run]]");
  std::set<std::string> labels;
  for (std::size_t i = 0; i < runs->size(); ++i) {
    const toml::table* run = (*runs)[i].as_table();
    const std::string where = "run[" + std::to_string(i) + "]";
    if (!run) throw InvalidParameter(where, "must be a table");
    for (const auto& [key, node] : *run)
      if (key != "label" && key != "set") throw InvalidParameter(where + "." + std::string(key.str()), "unknown key in the sweep " + source);
    const auto label = (*run)["label"].value<std::string>();
    if (!label || label->empty()) throw InvalidParameter(where + ".label", "every run needs a label");
    if (!labels.insert(*label).second) throw InvalidParameter(where + ".label", "\"" + *label + "\" appears twice");
    toml::table scene_table = base;
    if (const toml::node* set = run->get("set")) {
      if (!set->is_table()) throw InvalidParameter(where + ".set", "must be a table of scene keys");
      merge(scene_table, *set->as_table());
    }
    std::ostringstream scene_text;
    scene_text << scene_table;
    SweepRun r;
    r.label = *label;
    r.scene = model::parse_scene(scene_text.str(), source + " (run \"" + *label + "\")");
    r.scene.name = sweep.name + "/" + *label;
    sweep.runs.push_back(std::move(r));
  }
  return sweep;
}

fs::path default_cache(const fs::path& sweep_file) { return fs::path(sweep_file).replace_extension(".runs"); }

Sweep read_sweep(const fs::path& file) {
  return parse_sweep(core::read_input_file(file, "sweep file"), file.string(), file.parent_path());
}

std::string run_key(const model::Scene& scene) {
  model::Scene physics = scene;
  physics.name = "";
  physics.threads = 0;
  physics.output.checkpoint_seconds = model::OutputSpec{}.checkpoint_seconds;
  const std::string text = model::format_scene(physics, model::SceneText::key);
  return core::hex16(core::fnv1a(reinterpret_cast<const unsigned char*>(text.data()), text.size()));
}

void write_label_index(const Sweep& sweep, const RunCache& cache) {
  const fs::path file = cache.root() / "labels.csv";
  std::set<std::string> lines;
  if (fs::exists(file)) {
    std::istringstream in(core::read_input_file(file, "label index"));
    for (std::string line; std::getline(in, line);)
      if (!line.empty() && line[0] != '#' && line != "run,key") lines.insert(line);
  }
  for (const auto& run : sweep.runs) lines.insert(run.scene.name + "," + run_key(run.scene));
  std::string text = "# the cache's runs by name: sweep/label, then the directory (the run's cache key)\nrun,key\n";
  for (const auto& line : lines) text += line + "\n";
  core::write_file_atomically(file, text);
}

RunCache::RunCache(fs::path root) : root_(std::move(root)) {}

fs::path RunCache::run_directory(const model::Scene& scene) const { return root_ / run_key(scene); }

fs::path RunCache::bed_file(const model::Scene& scene) const { return root_ / "beds" / (core::hex16(model::bed_fingerprint(scene)) + ".bed"); }

RunStatus RunCache::status(const model::Scene& scene) const {
  const fs::path dir = run_directory(scene);
  if (fs::exists(dir / "summary.json")) return RunStatus::finished;
  if (fs::exists(dir / "checkpoint.bin")) {
    // A checkpoint of another engine revision cannot be continued bit for bit: its run starts
    // again. One that cannot be read is left to `dem run --resume` to name.
    // Nor one computed on another bed (the scene's bed prepared otherwise since).
    try {
      if (!continues_on(dem::read_checkpoint_info(dir / "checkpoint.bin"), model::bed_fingerprint(scene))) return RunStatus::fresh;
    } catch (const InvalidParameter&) {
    }
    return RunStatus::resumable;
  }
  return RunStatus::fresh;
}

fs::path RunCache::prefix_directory(const dem::ForkPoint& fork) const { return root_ / ("prefix-" + fork.key); }

RunStatus RunCache::prefix_status(const dem::ForkPoint& fork, std::uint64_t bed) const {
  const fs::path dir = prefix_directory(fork);
  for (const char* name : {"prefix.bin", "checkpoint.bin"}) {
    if (!fs::exists(dir / name)) continue;
    try {
      if (!continues_on(dem::read_checkpoint_info(dir / name), bed)) return RunStatus::fresh;
    } catch (const InvalidParameter&) {
      return RunStatus::fresh;
    }
    return std::string(name) == "prefix.bin" ? RunStatus::finished : RunStatus::resumable;
  }
  return RunStatus::fresh;
}

SweepWork sweep_work(const Sweep& sweep, const RunCache& cache, bool from_nothing) {
  SweepWork work;
  std::set<std::string> keys;
  std::map<std::string, int> sharing;  // fresh runs per prefix key
  std::vector<std::optional<dem::ForkPoint>> forks;
  for (const auto& run : sweep.runs) {
    const RunStatus status = from_nothing ? RunStatus::fresh : cache.status(run.scene);
    if (status == RunStatus::finished || !keys.insert(run_key(run.scene)).second) continue;
    work.runs.push_back({run, status, std::nullopt});
    forks.push_back(status == RunStatus::fresh ? dem::fork_point(run.scene) : std::nullopt);
    if (forks.back()) ++sharing[forks.back()->key];
  }
  std::set<std::string> made;
  for (std::size_t i = 0; i < work.runs.size(); ++i) {
    const auto& fork = forks[i];
    if (!fork) continue;
    const RunStatus status = from_nothing ? RunStatus::fresh : cache.prefix_status(*fork, model::bed_fingerprint(work.runs[i].run.scene));
    // One fresh run alone gains nothing from a prefix it would integrate itself.
    if (status == RunStatus::fresh && sharing[fork->key] < 2) continue;
    work.runs[i].fork = fork;
    if (made.insert(fork->key).second) work.prefixes.push_back({*fork, work.runs[i].run, status});
  }
  return work;
}

namespace {

// The scene a cached run uses: the physics of the sweep's scene, with its label as name.
fs::path write_scene(const SweepRun& run, const RunCache& cache) {
  const fs::path dir = cache.run_directory(run.scene);
  const fs::path file = dir / "scene.toml";
  if (!fs::exists(file)) core::write_file_atomically(file, model::format_scene(run.scene));
  return file;
}

RunRequest run_request(const SweepWork::Run& run, const RunCache& cache, int threads) {
  const fs::path dir = cache.run_directory(run.run.scene);
  RunRequest r{run.run.label, dir / "scene.toml", cache.bed_file(run.run.scene), dir, dir / "run.log", threads,
               run.status == RunStatus::resumable, false, {}};
  if (run.fork) r.fork_from = cache.prefix_directory(*run.fork);
  return r;
}

// A prefix is integrated with the scene of its first branch, written into its directory.
RunRequest prefix_request(const SweepWork::Prefix& prefix, const RunCache& cache, int threads) {
  const fs::path dir = cache.prefix_directory(prefix.fork);
  const fs::path scene_file = dir / "scene.toml";
  if (!fs::exists(scene_file)) core::write_file_atomically(scene_file, model::format_scene(prefix.run.scene));
  RunRequest r{"prefix of " + prefix.run.label, scene_file, cache.bed_file(prefix.run.scene), dir, dir / "run.log", threads,
               prefix.status == RunStatus::resumable, true, {}};
  return r;
}

std::string join(const std::vector<std::string>& args) {
  std::string s;
  for (const auto& a : args) {
    if (!s.empty()) s.push_back(' ');
    s.append(shell_quote(a));
  }
  return s;
}

}  // namespace

std::vector<std::string> sweep_commands(const Sweep& sweep, const RunCache& cache, const std::string& exe) {
  std::vector<std::string> lines;
  const SweepWork work = sweep_work(sweep, cache);
  std::set<fs::path> beds;
  for (const auto& run : work.runs) {
    const fs::path scene_file = write_scene(run.run, cache);
    const fs::path bed = cache.bed_file(run.run.scene);
    if (!fs::exists(bed) && beds.insert(bed).second)
      // One thread, as every line: run side by side, lines of all the cores each would
      // oversubscribe them (measured: six times slower, two such preparations on two cores).
      lines.push_back(join({exe, "dem", "prepare", scene_file.string(), "-o", bed.string(), "--threads", "1"}));
  }
  const ChildProcessLauncher child(exe);
  // A resumed run appends to its log: the part before the checkpoint stays.
  const auto command = [&](const RunRequest& r) {
    return join(child.arguments(r)) + (r.resume ? " >> " : " > ") + shell_quote(r.log.string()) + " 2>&1";
  };
  for (const auto& prefix : work.prefixes)
    if (prefix.status != RunStatus::finished) lines.push_back(command(prefix_request(prefix, cache, 1)));
  for (const auto& run : work.runs) lines.push_back(command(run_request(run, cache, 1)));
  return lines;
}

std::vector<fs::path> run_sweep(const Sweep& sweep, const RunCache& cache, const SweepOptions& options) {
  if (options.jobs < 1) throw InvalidParameter("jobs", "must be at least 1");
  std::vector<fs::path> dirs;
  for (const auto& run : sweep.runs) dirs.push_back(cache.run_directory(run.scene));
  const SweepWork work = sweep_work(sweep, cache);
  for (const auto& run : work.runs) write_scene(run.run, cache);
  write_label_index(sweep, cache);
  const int cores = omp_get_num_procs();
  // Beds first, each once, with every core.
  std::set<fs::path> beds;
  for (const auto& run : work.runs) {
    const fs::path bed = cache.bed_file(run.run.scene);
    if (fs::exists(bed) || !beds.insert(bed).second) continue;
    if (!options.quiet) std::cerr << "preparing the bed " << bed.string() << " (" << run.run.label << ")\n";
    dem::prepare_and_save_bed(run.run.scene, bed, cores);
  }
  InProcessLauncher in_process;
  RunLauncher& launcher = options.launcher ? *options.launcher : in_process;
  // Then the prefixes, then the runs (the branches need their prefix whole).
  const auto launch = [&](const auto& items, const auto& request) {
    if (items.empty()) return;
    const int jobs = std::min<int>(launcher.concurrency(options.jobs), static_cast<int>(items.size()));
    const int threads = std::max(1, cores / jobs);
    std::vector<RunRequest> requests;
    for (const auto& item : items) requests.push_back(request(item, cache, threads));
    const std::vector<std::string> failures = launcher.launch(requests, jobs, options.quiet);
    if (!failures.empty()) {
      std::string message = "runs failed:";
      for (const auto& f : failures) message += "\n  " + f;
      throw core::OutputError(message);
    }
  };
  std::vector<SweepWork::Prefix> prefixes;
  for (const auto& prefix : work.prefixes)
    if (prefix.status != RunStatus::finished) prefixes.push_back(prefix);
  launch(prefixes, prefix_request);
  launch(work.runs, run_request);
  return dirs;
}

}  // namespace addedmass::compare
