#pragma once
// How a sweep's runs are carried out, injected into run_sweep and make_figures: in this
// process (the default, for programs that link the libraries), or as child `addedmass`
// processes, several at once (what the command line's --jobs uses).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace addedmass::compare {

// One run to carry out: its scene file and bed (both already in the cache), where its
// record goes, its log, its threads, and whether it continues from a checkpoint.
struct RunRequest {
  std::string label;
  std::filesystem::path scene_file, bed_file, out_dir, log;
  int threads = 1;
  bool resume = false;
  bool prefix_only = false;              // integrate the ramp's prefix only (dem::RunOptions)
  std::filesystem::path fork_from;       // start from the prefix in this directory
};

class RunLauncher {
 public:
  virtual ~RunLauncher() = default;
  // Carries out every request, at most `jobs` at once; returns one line per failed run
  // (its label and where to look), empty if all finished.
  virtual std::vector<std::string> launch(const std::vector<RunRequest>& requests, int jobs, bool quiet) = 0;
  // How many runs it can have under way at once with `jobs` asked for.
  virtual int concurrency(int jobs) const = 0;
};

// dem::run_scene in this process, one run after another.
class InProcessLauncher : public RunLauncher {
 public:
  std::vector<std::string> launch(const std::vector<RunRequest>& requests, int jobs, bool quiet) override;
  int concurrency(int) const override { return 1; }
};

// `EXECUTABLE dem run SCENE --bed BED --out DIR --threads N [--resume] [--prefix-only]
// [--fork-from PREFIX]`, `jobs` children at
// once, each one's stdout and stderr in its run.log.
class ChildProcessLauncher : public RunLauncher {
 public:
  explicit ChildProcessLauncher(std::string executable) : executable_(std::move(executable)) {}
  std::vector<std::string> launch(const std::vector<RunRequest>& requests, int jobs, bool quiet) override;
  int concurrency(int jobs) const override { return jobs; }
  // The command line of one request, for --print-commands and for the child.
  std::vector<std::string> arguments(const RunRequest& request) const;
  const std::string& executable() const { return executable_; }

 private:
  std::string executable_;
};

// The `addedmass dem run ...` command a request is equivalent to: the provenance of a run
// carried out in this process.
std::string run_command_line(const RunRequest& request);

// The program this process runs (/proc/self/exe): for the command line's own children.
std::string this_executable();

}  // namespace addedmass::compare
