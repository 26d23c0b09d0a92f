#include "addedmass/compare/study/launcher.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <iostream>
#include <map>

#include "addedmass/core/files.hpp"
#include "addedmass/dem/bed.hpp"
#include "addedmass/dem/run.hpp"
#include "addedmass/model/scene.hpp"

namespace addedmass::compare {
namespace fs = std::filesystem;

std::string this_executable() { return fs::read_symlink("/proc/self/exe").string(); }

std::vector<std::string> InProcessLauncher::launch(const std::vector<RunRequest>& requests, int, bool quiet) {
  std::vector<std::string> failures;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const RunRequest& r = requests[i];
    if (!quiet) std::cerr << "run " << r.label << " -> " << r.out_dir.string() << " (in this process)\n";
    std::ofstream log(r.log, r.resume ? std::ios::app : std::ios::trunc);  // a resumed run keeps its log's start
    bool ok = false;
    try {
      const model::Scene scene = model::read_scene(r.scene_file);
      const model::Bed bed = dem::open_or_prepare_bed(scene, {r.bed_file, true}, r.threads);
      dem::RunOptions options;
      options.out_dir = r.out_dir;
      options.resume = r.resume;
      options.prefix_only = r.prefix_only;
      options.fork_from = r.fork_from;
      options.threads = r.threads;
      options.quiet = true;
      options.provenance = run_command_line(r);
      const dem::RunResult result = dem::run_scene(scene, bed, options);
      log << result.steps << " steps (" << result.steps_computed << " computed here), " << result.blocks.size() << " force blocks in " << result.wall_seconds << " s\n";
      ok = result.completed;
      if (!ok) failures.push_back(r.label + ": stopped before its end (see " + r.log.string() + ")");
    } catch (const std::exception& e) {
      log << "addedmass: error: " << e.what() << "\n";
      failures.push_back(r.label + ": " + e.what());
    }
    if (!quiet) std::cerr << "run " << r.label << (ok ? " finished" : " FAILED") << " (" << i + 1 << "/" << requests.size() << ")\n";
  }
  return failures;
}

std::string run_command_line(const RunRequest& r) {
  std::string line;
  for (const std::string& a : ChildProcessLauncher("addedmass").arguments(r)) line += (line.empty() ? "" : " ") + a;
  return line;
}

std::vector<std::string> ChildProcessLauncher::arguments(const RunRequest& r) const {
  std::vector<std::string> args = {executable_, "dem", "run", r.scene_file.string(), "--bed", r.bed_file.string(),
                                   "--out", r.out_dir.string(), "--threads", std::to_string(r.threads)};
  if (r.resume) args.push_back("--resume");
  if (r.prefix_only) args.push_back("--prefix-only");
  if (!r.fork_from.empty()) {
    args.push_back("--fork-from");
    args.push_back(r.fork_from.string());
  }
  return args;
}

std::vector<std::string> ChildProcessLauncher::launch(const std::vector<RunRequest>& requests, int jobs, bool quiet) {
  std::map<pid_t, const RunRequest*> running;
  std::size_t next = 0, done = 0;
  std::vector<std::string> failures;
  while (next < requests.size() || !running.empty()) {
    while (next < requests.size() && static_cast<int>(running.size()) < jobs) {
      const RunRequest& r = requests[next++];
      const auto args = arguments(r);
      if (!quiet) std::cerr << "run " << r.label << " -> " << r.out_dir.string() << "\n";
      const pid_t pid = ::fork();
      if (pid < 0) throw core::OutputError("cannot start a run: fork failed");
      if (pid == 0) {
        const int fd = ::open(r.log.c_str(), O_WRONLY | O_CREAT | (r.resume ? O_APPEND : O_TRUNC), 0644);
        if (fd >= 0) {
          ::dup2(fd, STDOUT_FILENO);
          ::dup2(fd, STDERR_FILENO);
          ::close(fd);
        }
        std::vector<char*> argv;
        for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        ::execv(argv[0], argv.data());
        std::_Exit(127);
      }
      running[pid] = &r;
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) break;
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    ++done;
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!quiet) std::cerr << "run " << it->second->label << (ok ? " finished" : " FAILED") << " (" << done << "/" << requests.size() << ")\n";
    if (!ok) failures.push_back(it->second->label + ": see " + it->second->log.string());
    running.erase(it);
  }
  return failures;
}

}  // namespace addedmass::compare
