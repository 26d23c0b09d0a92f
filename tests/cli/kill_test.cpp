// Killed runs: a run, a bed's preparation and a sweep are killed with SIGKILL at random
// moments, again and again, and resumed each time; the finished records and beds are
// bitwise those of a run that was never interrupted, and no checkpoint left behind by a
// kill is ever unreadable.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "addedmass/dem/run.hpp"
#include "addedmass/core/error.hpp"

namespace {
namespace fs = std::filesystem;

// Starts the command line in a process group of its own (so a sweep's children die with
// it); stdout and stderr to `log`.
pid_t start(const std::vector<std::string>& arguments, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    std::FILE* out = std::freopen(log.c_str(), "a", stdout);
    (void)out;
    ::dup2(STDOUT_FILENO, STDERR_FILENO);
    std::vector<char*> argv;
    static std::string exe = ADDEDMASS_EXE;
    argv.push_back(exe.data());
    for (const auto& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  ::setpgid(pid, pid);
  return pid;
}

// Waits for pid; its exit status, or -1 if it was killed.
int wait_for(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Runs until done or `after` has passed, then SIGKILLs the whole group. True if it finished.
bool run_or_kill(pid_t pid, std::chrono::milliseconds after) {
  const auto deadline = std::chrono::steady_clock::now() + after;
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) return WIFEXITED(status) && WEXITSTATUS(status) == 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::kill(-pid, SIGKILL);
  wait_for(pid);
  // Let orphaned children of the group be reaped by init before the next start.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return false;
}

// The data lines of a force record (its comment lines name the command that wrote it).
std::string data_lines(const fs::path& file) {
  std::ifstream in(file);
  std::string line, out;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') out += line + "\n";
  return out;
}

const char* kScene = R"(name = "killed"
[container]
length = 0.05
[bed]
height = 0.01
settle_time_max = 0.3
[intruder]
diameter = 0.004
x0 = 0.006
depth = 0.004
[motion]
program = "ramp"
initial_speed = 0.5
final_speed = 1.0
acceleration = 50
ramp_start = 0.02
end = 0.9
[time]
step_factor = 25
[record]
block_steps = 20
[output]
checkpoint_seconds = 0.01
)";

TEST(Kill, ARunKilledAtRandomMomentsResumesToBitwiseTheSameRecord) {
  const fs::path dir = fs::temp_directory_path() / ("addedmass_kill_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "scene.toml") << kScene;
  const std::string scene = (dir / "scene.toml").string(), bed = (dir / "scene.bed").string();
  ASSERT_EQ(wait_for(start({"dem", "prepare", scene, "-o", bed}, dir / "log")), 0);
  ASSERT_EQ(wait_for(start({"dem", "run", scene, "--bed", bed, "--out", (dir / "whole").string(), "--threads", "1"}, dir / "log")), 0);
  const std::string reference = data_lines(dir / "whole" / "forces.csv");
  ASSERT_FALSE(reference.empty());

  std::mt19937 rng(20261214);
  std::uniform_int_distribution<int> moment(30, 250);  // ms
  const fs::path out = dir / "killed";
  int kills = 0, checkpoints_seen = 0;
  for (int attempt = 0; attempt < 200; ++attempt) {
    std::vector<std::string> args = {"dem", "run", scene, "--bed", bed, "--out", out.string(), "--threads", "1"};
    if (fs::exists(out / "checkpoint.bin")) args.push_back("--resume");
    // Later and later, so that a slow machine, whose start-up alone may outlast the first
    // kills, still gets past its first checkpoint.
    if (run_or_kill(start(args, dir / "log"), std::chrono::milliseconds(moment(rng) + 20 * attempt))) break;
    ++kills;
    // Whatever a kill left behind is readable: a checkpoint is whole or absent.
    if (fs::exists(out / "checkpoint.bin")) {
      EXPECT_NO_THROW(addedmass::dem::read_checkpoint_info(out / "checkpoint.bin")) << "after kill " << kills;
      ++checkpoints_seen;
    }
    // A run's files are renamed into place together, summary.json last (the mark of a
    // finished run): whatever a kill left is whole, and no summary stands without its record.
    if (fs::exists(out / "forces.csv")) {
      EXPECT_NO_THROW(addedmass::model::read_force_blocks(out / "forces.csv")) << "after kill " << kills;
    }
    if (fs::exists(out / "summary.json")) {
      EXPECT_TRUE(fs::exists(out / "forces.csv")) << "a summary without its record, after kill " << kills;
    }
  }
  ASSERT_TRUE(fs::exists(out / "forces.csv")) << "never finished";
  EXPECT_GE(kills, 3);
  EXPECT_GE(checkpoints_seen, 2);
  EXPECT_EQ(data_lines(out / "forces.csv"), reference) << kills << " kills";
  std::printf("run: %d kills (%d left a checkpoint), record bitwise the same\n", kills, checkpoints_seen);
  fs::remove_all(dir);
}

std::string file_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// A bed's preparation keeps a checkpoint (BED.part, every output.checkpoint_seconds): killed
// at random moments and started again each time, it ends in the bed file of a preparation
// that never stopped, byte for byte; SIGTERM stops it with its checkpoint and says so.
TEST(Kill, ABedsPreparationKilledAtRandomMomentsEndsInTheSameBed) {
  const fs::path dir = fs::temp_directory_path() / ("addedmass_killbed_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "scene.toml") << kScene;
  const std::string scene = (dir / "scene.toml").string();
  ASSERT_EQ(wait_for(start({"dem", "prepare", scene, "-o", (dir / "whole.bed").string(), "--threads", "1"}, dir / "log")), 0);
  const std::string reference = file_bytes(dir / "whole.bed");
  ASSERT_FALSE(reference.empty());

  const fs::path bed = dir / "killed.bed", part = dir / "killed.bed.part";
  const std::vector<std::string> args = {"dem", "prepare", scene, "-o", bed.string(), "--threads", "1"};
  // SIGTERM: stopped with a checkpoint, exit status 1, no bed.
  const pid_t first = start(args, dir / "term.log");
  for (int i = 0; i < 500 && !fs::exists(part); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(part)) << "no checkpoint within 5 s";
  ::kill(first, SIGTERM);
  EXPECT_EQ(wait_for(first), 1);
  EXPECT_TRUE(fs::exists(part));
  EXPECT_FALSE(fs::exists(bed));
  EXPECT_NE(file_bytes(dir / "term.log").find("the same command continues it"), std::string::npos) << file_bytes(dir / "term.log");

  std::mt19937 rng(20261217);
  std::uniform_int_distribution<int> moment(30, 250);  // ms
  int kills = 0, checkpoints_seen = 0;
  for (int attempt = 0; attempt < 200; ++attempt) {
    if (run_or_kill(start(args, dir / "log"), std::chrono::milliseconds(moment(rng) + 20 * attempt))) break;
    ++kills;
    if (fs::exists(part)) ++checkpoints_seen;
    // A kill between the bed's (atomic) save and the exit leaves the finished bed: whole.
    if (fs::exists(bed)) {
      EXPECT_TRUE(file_bytes(bed) == reference) << "a partial bed after kill " << kills;
    }
  }
  ASSERT_TRUE(fs::exists(bed)) << "never finished";
  EXPECT_FALSE(fs::exists(part)) << "the finished bed left its checkpoint";
  EXPECT_GE(kills, 3);
  EXPECT_GE(checkpoints_seen, 2);
  EXPECT_TRUE(file_bytes(bed) == reference) << kills << " kills";
  std::printf("bed: %d kills (%d left a checkpoint), bed file byte for byte the same\n", kills, checkpoints_seen);
  fs::remove_all(dir);
}

TEST(Kill, ASweepKilledAtRandomMomentsFinishesWithTheSameRecords) {
  const fs::path dir = fs::temp_directory_path() / ("addedmass_killsweep_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string base = kScene;
  base = base.substr(base.find('\n') + 1);  // the scene without its name, as the sweep's base
  std::ostringstream sweep;
  sweep << "name = \"killed-sweep\"\n";
  // Each table of the scene becomes a [base.*] table.
  std::istringstream lines(base);
  for (std::string line; std::getline(lines, line);)
    sweep << (line.rfind("[", 0) == 0 ? "[base." + line.substr(1) : line) << "\n";
  sweep << "[[run]]\nlabel = \"g50\"\nset = { motion = { acceleration = 50.0 } }\n"
        << "[[run]]\nlabel = \"g100\"\nset = { motion = { acceleration = 100.0 } }\n";
  std::ofstream(dir / "sweep.toml") << sweep.str();
  const std::string file = (dir / "sweep.toml").string();
  ASSERT_EQ(wait_for(start({"compare", "sweep", file, "--cache", (dir / "whole").string(), "--jobs", "2"}, dir / "log")), 0);

  std::mt19937 rng(1214);
  std::uniform_int_distribution<int> moment(50, 400);
  int kills = 0;
  bool finished = false;
  for (int attempt = 0; attempt < 200 && !finished; ++attempt) {
    // Kills later and later, so that a slow machine gets past each stage whatever its
    // start-up costs.
    finished = run_or_kill(start({"compare", "sweep", file, "--cache", (dir / "killed").string(), "--jobs", "2"}, dir / "log"),
                           std::chrono::milliseconds(moment(rng) + 200 * attempt));
    if (!finished) ++kills;
  }
  ASSERT_TRUE(finished);
  EXPECT_GE(kills, 2);
  // The same runs under the same keys, with the same records.
  int runs = 0;
  for (const auto& entry : fs::directory_iterator(dir / "whole")) {
    if (!fs::exists(entry.path() / "forces.csv")) continue;
    const fs::path twin = dir / "killed" / entry.path().filename();
    ASSERT_TRUE(fs::exists(twin / "forces.csv")) << twin;
    EXPECT_EQ(data_lines(twin / "forces.csv"), data_lines(entry.path() / "forces.csv")) << twin;
    ++runs;
  }
  EXPECT_EQ(runs, 2);
  std::printf("sweep: %d kills, %d records bitwise the same\n", kills, runs);
  fs::remove_all(dir);
}

// An output directory that cannot be made is refused before anything runs; one that fills
// up mid-run stops the run with a message naming the file, the last checkpoint intact,
// and once there is room again the run resumes to bitwise the same record.
TEST(Disk, UnwritableOutputIsRefusedBeforeTheRun) {
  const fs::path dir = fs::temp_directory_path() / ("addedmass_unwritable_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "scene.toml") << kScene;
  std::ofstream(dir / "file") << "a file, not a directory";
  const fs::path log = dir / "log";
  // No bed is prepared first: the refusal comes before any work.
  const int status = wait_for(start({"dem", "run", (dir / "scene.toml").string(), "--out", (dir / "file" / "out").string()}, log));
  EXPECT_EQ(status, 1);
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find((dir / "file" / "out").string()), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(dir / "scene.bed"));
  fs::remove_all(dir);
}

TEST(Disk, AFullOutputDirectoryStopsTheRunAndKeepsTheLastCheckpoint) {
  const fs::path dir = fs::temp_directory_path() / ("addedmass_full_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "small");
  if (::mount("tmpfs", (dir / "small").c_str(), "tmpfs", 0, "size=1m") != 0) GTEST_SKIP() << "cannot mount a small tmpfs here";
  std::ofstream(dir / "scene.toml") << kScene;
  const std::string scene = (dir / "scene.toml").string(), bed = (dir / "scene.bed").string();
  ASSERT_EQ(wait_for(start({"dem", "prepare", scene, "-o", bed}, dir / "log")), 0);
  ASSERT_EQ(wait_for(start({"dem", "run", scene, "--bed", bed, "--out", (dir / "whole").string(), "--threads", "1"}, dir / "log")), 0);
  // The size of a checkpoint early in the run.
  ASSERT_EQ(wait_for(start({"dem", "run", scene, "--bed", bed, "--out", (dir / "probe").string(), "--threads", "1", "--stop-after", "2000"}, dir / "log")), 1);
  const auto checkpoint_size = fs::file_size(dir / "probe" / "checkpoint.bin");
  // Leave room for the scene and one checkpoint, not for the next beside it.
  const fs::path out = dir / "small" / "run";
  fs::create_directories(out);
  {
    const auto space = fs::space(dir / "small");
    std::ofstream filler(dir / "small" / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    const auto keep = static_cast<std::uintmax_t>(1.5 * static_cast<double>(checkpoint_size)) + 8192;
    for (std::uintmax_t written = 0; written + keep < space.available; written += block.size()) filler << block;
  }
  const fs::path log = dir / "full.log";
  const int status = wait_for(start({"dem", "run", scene, "--bed", bed, "--out", out.string(), "--threads", "1"}, log));
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(status, 1) << text;
  EXPECT_NE(text.find("checkpoint.bin"), std::string::npos) << text;  // the message names the file
  ASSERT_TRUE(fs::exists(out / "checkpoint.bin")) << text;
  EXPECT_NO_THROW(addedmass::dem::read_checkpoint_info(out / "checkpoint.bin"));
  EXPECT_FALSE(fs::exists(out / "forces.csv"));
  // Room again: the run resumes from that checkpoint to the uninterrupted record.
  fs::remove(dir / "small" / "filler");
  EXPECT_EQ(wait_for(start({"dem", "run", scene, "--bed", bed, "--out", out.string(), "--threads", "1", "--resume"}, log)), 0);
  EXPECT_EQ(data_lines(out / "forces.csv"), data_lines(dir / "whole" / "forces.csv"));
  ::umount((dir / "small").c_str());
  fs::remove_all(dir);
}

}  // namespace
