// The command line as a script sees it: JSON keys, exit statuses, an empty stdout on
// error, a message naming the parameter, and the files the figure commands write.
#include <gtest/gtest.h>

#include <cmath>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {
namespace fs = std::filesystem;

struct Invocation {
  int status;
  std::string out;
  std::string err;
};

Invocation run(const std::string& arguments) {
  const fs::path err_file = fs::temp_directory_path() / ("addedmass_cli_err_" + std::to_string(::getpid()));
  const std::string command = std::string(ADDEDMASS_EXE) + " " + arguments + " 2>" + err_file.string();
  std::FILE* pipe = ::popen(command.c_str(), "r");
  Invocation r{-1, {}, {}};
  std::array<char, 4096> buffer{};
  std::size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_file);
  r.err.assign(std::istreambuf_iterator<char>(in), {});
  fs::remove(err_file);
  return r;
}

nlohmann::json json_of(const Invocation& r) { return nlohmann::json::parse(r.out); }

TEST(Cli, CamJsonHasTheDocumentedKeys) {
  const Invocation r = run("theory cam --d-over-D 0 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = json_of(r);
  for (const char* key : {"cam", "alpha", "dim", "method", "error_estimate", "evaluations", "seconds"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["cam"].get<double>(), 39.0 / 32.0);
  EXPECT_EQ(j["alpha"].get<double>(), 0.25);
  EXPECT_EQ(j["dim"].get<int>(), 2);
}

TEST(Cli, EveryMethodAndBothDimensionsFromTheCommandLine) {
  for (const char* method : {"gauss-laguerre", "gsl-qag", "gsl-qagiu", "boost-gauss-kronrod", "boost-exp-sinh", "auto", "closed-form"}) {
    for (int dim : {2, 3}) {
      const Invocation r = run(std::string("theory cam --alpha 0.25 --json --dim ") + std::to_string(dim) + " --method " + method);
      ASSERT_EQ(r.status, 0) << method << r.err;
      EXPECT_NEAR(json_of(r)["cam"].get<double>(), dim == 2 ? 39.0 / 32.0 : 39.0 / 64.0, 1e-12) << method;
    }
  }
}

TEST(Cli, PotentialAndTabulatedFields) {
  Invocation r = run("theory cam --field potential --dim 3 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NEAR(json_of(r)["cam"].get<double>(), 0.5, 1e-12);

  const fs::path table = fs::temp_directory_path() / "addedmass_cli_table.toml";
  std::ofstream(table) << "format = \"addedmass-field\"\nversion = 1\ndimension = 2\ninterpolation = \"linear\"\n"
                          "r_over_D = [0.5, 1.0]\nA_r = [1, 1]\nA_theta = [1, 1]\n[tail]\nkind = \"zero\"\n";
  r = run("theory cam --field table " + table.string() + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  // A uniform field of unit amplitude out to r = 2R: (1/R^2) * 2 * (4R^2 - R^2)/2 = 3.
  EXPECT_NEAR(json_of(r)["cam"].get<double>(), 3.0, 1e-10);
  r = run("theory cam --field table " + table.string() + " --dim 3");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("dim"), std::string::npos);
  fs::remove(table);
}

TEST(Cli, InvertGivesBothBranchesAndRefusesValuesBelowTheMinimum) {
  Invocation r = run("theory invert --cam 1.5 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(json_of(r)["alphas"].size(), 2u);
  r = run("theory invert --cam 0.8");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("below the minimum"), std::string::npos) << r.err;
}

// A lagged response: the paper's estimator sees 1 - (T/tau)(1 - exp(-tau/T)) of the added
// mass, and the force relaxes after the ramp instead of dropping at its end.
TEST(Cli, ForceWithALagTime) {
  Invocation r = run("theory force --gamma 125 --lag-time 0.001 --json --samples 31");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = json_of(r);
  const double tau = 0.008, T = 0.001;
  EXPECT_NEAR(j["paper_estimator_fraction"].get<double>(), 1.0 - (T / tau) * (1.0 - std::exp(-tau / T)), 1e-15);
  const auto& samples = j["samples"];
  bool relaxing = false;
  for (const auto& s : samples)
    if (s["t"].get<double>() > tau + 1e-9 && s["dUdt"].get<double>() == 0.0 && s["F_AM"].get<double>() > 0.0) relaxing = true;
  EXPECT_TRUE(relaxing) << "no added mass after the ramp";
}

void expect_bad_input(const std::string& arguments, const std::string& named);

// Any program from a table or a scene: the added-mass impulse over a window long past the
// change is C_AM rho V Delta U whatever the kernel (rho V from the ramp's own closed form), the
// two-part kernel's C_0 follows dU/dt at once, and a step's jump is kept.
TEST(Cli, ForceOfAnyProgramKeepsItsImpulse) {
  Invocation ramp = run("theory force --gamma 125 --json --samples 11 --cam 1.3");
  ASSERT_EQ(ramp.status, 0) << ramp.err;
  const double rho_v = json_of(ramp)["C_AM_rho_V_Gamma"].get<double>() / (1.3 * 125.0);
  const std::string dir = (fs::temp_directory_path() / ("addedmass_force_program_" + std::to_string(::getpid()))).string();
  fs::create_directories(dir);
  {
    std::ofstream(dir + "/two.csv") << "time_s,speed_m_s\n0,1\n0.06,1\n0.061,1.5\n0.064,1.5\n0.065,2\n";
    std::ofstream(dir + "/step.toml") << "[motion]\nprogram = \"step\"\ninitial_speed = 1.0\nfinal_speed = 1.4\nramp_start = 0.01\n";
  }
  for (const std::string kernel : {"--lag-time 0.0012", "--lag-time 0.0012 --cam-instant 0.3", "--lag-time 0"}) {
    Invocation r = run("theory force --program " + dir + "/two.csv --cam 1.3 --json --samples 4001 --t-end 0.2 " + kernel);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = json_of(r);
    EXPECT_NEAR(j["added_mass_impulse_N_s"].get<double>(), 1.3 * rho_v * 1.0, 1e-4 * 1.3 * rho_v) << kernel;
    EXPECT_EQ(j["program"], "table");
  }
  Invocation r = run("theory force --program " + dir + "/two.csv --cam 1.3 --cam-instant 0.3 --lag-time 0.0012 --json --samples 3 --t-begin 0.0605 --t-end 0.0606");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = json_of(r);
  // On the first ramp at 0.5 ms of 1.2: the instant part plus the lagged one's rise.
  const double expected = rho_v * 500.0 * (0.3 + 1.0 * -std::expm1(-0.0005 / 0.0012));
  EXPECT_NEAR(j["samples"][0]["F_AM"].get<double>(), expected, 1e-6 * expected);
  r = run("theory force --program " + dir + "/step.toml --cam 1.3 --lag-time 0.001 --json --samples 2001 --t-end 0.05");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NEAR(json_of(r)["added_mass_impulse_N_s"].get<double>(), 1.3 * rho_v * 0.4, 1e-3 * 1.3 * rho_v * 0.4);
  expect_bad_input("theory force --program " + dir + "/two.csv --gamma 100", "--gamma");
  expect_bad_input("theory force --program " + dir + "/missing.csv", "missing.csv");
  expect_bad_input("theory force --program " + dir + "/two.csv --cam 1 --cam-instant 2", "cam-instant");
  expect_bad_input("theory force --cam-instant 0.2", "cam-instant");
  fs::remove_all(dir);
}

// The criteria under a lag: the threshold moves up, and a change too small for any Gamma is
// said so.
TEST(Cli, CriteriaWithALag) {
  Invocation r = run("theory criteria --speed 1 --lag-time 0.0011 --delta-u 0.1 --gamma 500 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = json_of(r);
  const double plain = j["gamma_threshold"].get<double>(), lagged = j["gamma_threshold_lagged"].get<double>();
  EXPECT_GT(lagged, plain);
  EXPECT_NEAR(lagged * -std::expm1(-0.1 / (lagged * 0.0011)), plain, 1e-9 * plain);
  EXPECT_NEAR(j["added_mass_over_steady_lagged"].get<double>() / j["added_mass_over_steady"].get<double>(), -std::expm1(-0.1 / (500 * 0.0011)), 1e-12);
  r = run("theory criteria --speed 1 --lag-time 0.0011 --delta-u 0.001 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  j = json_of(r);
  EXPECT_TRUE(j["gamma_threshold_lagged"].is_null());
  EXPECT_GT(j["delta_u_least"].get<double>(), 0.001);
  expect_bad_input("theory criteria --lag-time 0.001", "delta-u");
  expect_bad_input("compare steady " + std::string(ADDEDMASS_SOURCE_DIR) + "/figures/runs/paper/9ddb115abfc27e9f --window-length -1", "window-length");
  expect_bad_input("compare steady " + std::string(ADDEDMASS_SOURCE_DIR) + "/figures/runs/paper/9ddb115abfc27e9f --relaxation-time nan", "relaxation-time");
  expect_bad_input("compare steady " + std::string(ADDEDMASS_SOURCE_DIR) + "/figures/runs/paper/9ddb115abfc27e9f --baseline-length 3", "baseline-length");
}

TEST(Cli, ForceAndCriteria) {
  Invocation r = run("theory force --gamma 125 --json --samples 11");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = json_of(r);
  EXPECT_EQ(j["samples"].size(), 11u);
  EXPECT_NEAR(j["F_AM"].get<double>() / j["C_AM_rho_V_Gamma"].get<double>(), 1.0, 1e-10);
  r = run("theory criteria --speed 0.2 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  j = json_of(r);
  EXPECT_EQ(j["regime"], "quasistatic");
  EXPECT_GT(j["gamma_threshold"].get<double>(), 0.0);
}

// Bad input: exit status 2, nothing on stdout, the parameter named on stderr.
void expect_bad_input(const std::string& arguments, const std::string& named) {
  const Invocation r = run(arguments);
  EXPECT_EQ(r.status, 2) << arguments;
  EXPECT_TRUE(r.out.empty()) << arguments << "\nstdout: " << r.out;
  EXPECT_NE(r.err.find(named), std::string::npos) << arguments << "\nstderr: " << r.err;
}

TEST(Cli, BadInputExitsTwoWithNothingOnStdoutAndTheParameterNamed) {
  expect_bad_input("theory cam --alpha nan", "alpha");
  expect_bad_input("theory cam --alpha inf", "alpha");
  expect_bad_input("theory cam --alpha -1", "alpha");
  expect_bad_input("theory cam --alpha 0", "alpha");
  expect_bad_input("theory cam --alpha abc", "--alpha");
  expect_bad_input("theory cam --d-over-D -0.5", "d-over-D");
  expect_bad_input("theory cam --alpha 1 --dim 4", "dim");
  expect_bad_input("theory cam --alpha 1 --tol -1e-6", "tol");
  expect_bad_input("theory cam --alpha 1 --tol nan", "tol");
  expect_bad_input("theory cam --alpha 1 --method simpson", "method");
  expect_bad_input("theory cam", "alpha");
  expect_bad_input("theory cam --alpha 1 --d-over-D 0.1", "--alpha");
  expect_bad_input("theory cam --field table /nonexistent.toml", "/nonexistent.toml");
  expect_bad_input("theory cam --field table", "field");
  expect_bad_input("theory cam --field vortex", "field");
  expect_bad_input("theory invert --cam -2", "cam");
  expect_bad_input("theory invert --cam 2 --dim 1", "dim");
  expect_bad_input("theory force --gamma 0", "gamma");
  expect_bad_input("theory force --u-initial 0.2", "drag");  // Fr outside the linear fit
  expect_bad_input("theory force --body-diameter -1", "body-diameter");
  expect_bad_input("theory force --lag-time -1e-3", "lag-time");
  expect_bad_input("theory criteria --depth nan", "depth");
  expect_bad_input("theory cam --alpha 1 --no-such-option", "--no-such-option");
  expect_bad_input("nosuchcommand", "nosuchcommand");
}

TEST(Cli, HelpOnEveryLevel) {
  for (const char* level : {"--help", "theory --help", "dem --help", "dem run --help", "dem prepare --help", "dem bench --help", "theory cam --help", "theory invert --help",
                            "theory force --help", "theory criteria --help", "theory report --help", "theory curve --help"}) {
    const Invocation r = run(level);
    EXPECT_EQ(r.status, 0) << level;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << level;
  }
}

TEST(Cli, DemCalibrateAndCollide) {
  Invocation r = run("dem calibrate --e-n 0.5 --v0 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = json_of(r);
  for (const char* key : {"lambda", "beta", "contact_time"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_GT(j["lambda"].get<double>(), 0.0);
  r = run("dem collide --e-n 0.5 --v0 1 --speed 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  j = json_of(r);
  EXPECT_NEAR(j["e_n"].get<double>(), 0.5, 3e-3);
  EXPECT_GT(j["contact_time"].get<double>(), 0.0);
  r = run("dem collide --rule overlap --speed 0.3 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NEAR(json_of(r)["e_n"].get<double>(), json_of(r)["ode_e_n"].get<double>(), 3e-3);
}

TEST(Cli, DemBadInput) {
  const fs::path scene = fs::temp_directory_path() / "addedmass_cli_scene.toml";
  std::ofstream(scene) << "[grains]\ndiameter = -1\n";
  expect_bad_input("dem run " + scene.string(), "grains.diameter");
  expect_bad_input("dem prepare " + scene.string(), "grains.diameter");
  std::ofstream(scene) << "[grains]\nsize = 1\n";
  expect_bad_input("dem prepare " + scene.string(), "grains.size");
  expect_bad_input("dem prepare /nonexistent/scene.toml", "/nonexistent/scene.toml");
  expect_bad_input("dem calibrate --e-n 2", "e-n");
  expect_bad_input("dem calibrate --rule sticky", "rule");
  expect_bad_input("dem collide --speed -1", "speed");
  expect_bad_input("dem bench --grains 0", "grains");
  fs::remove(scene);
}

// What needs no simulation is refused before any: a directory as a file, a step the
// preflight refuses (before the paper's 23,500-grain bed is prepared), a bench bed too
// small for its intruder, a resume of a run that has finished. Each takes well under the
// seconds a bed would.
TEST(Cli, RefusedBeforeAnyWork) {
  const fs::path dir = fs::temp_directory_path() / ("addedmass_refuse_" + std::to_string(::getpid()));
  fs::create_directories(dir / "adir");
  expect_bad_input("dem run " + (dir / "adir").string() + " --out " + (dir / "o").string(), "is a directory");
  expect_bad_input("theory cam --field table " + (dir / "adir").string(), "is a directory");
  const fs::path coarse = dir / "coarse.toml";
  std::ofstream(coarse) << "[time]\nstep_factor = 2\n";  // the paper's bed, dt = t_c / 2
  for (const std::string command : {"dem run", "dem prepare", "dem stability", "dem bench --scene"}) {
    const auto start = std::chrono::steady_clock::now();
    expect_bad_input(command + " " + coarse.string() + (command == "dem run" ? " --out " + (dir / "o").string() : ""),
                     "time.step_factor");
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0) << command;
  }
  EXPECT_FALSE(fs::exists(dir / "coarse.bed"));
  expect_bad_input("dem bench --grains 500", "grains");
  fs::create_directories(dir / "done");
  std::ofstream(dir / "done" / "summary.json") << "{}";
  expect_bad_input("dem run " + coarse.string() + " --resume --out " + (dir / "done").string(), "has finished");
  // Forks: a steady scene has no prefix; a branch needs its prefix there.
  const fs::path steady = dir / "steady.toml", ramp = dir / "ramp.toml";
  std::ofstream(steady) << "[container]\nlength = 0.03\n[bed]\nheight = 0.01\n[intruder]\ndiameter = 0.004\nx0 = 0.006\ndepth = 0.004\n";
  std::ofstream(ramp) << "[container]\nlength = 0.03\n[bed]\nheight = 0.01\n[intruder]\ndiameter = 0.004\nx0 = 0.006\ndepth = 0.004\n[motion]\nprogram = \"ramp\"\nramp_start = 0.005\n";
  expect_bad_input("dem run " + steady.string() + " --prefix-only --out " + (dir / "p").string(), "prefix_only");
  expect_bad_input("dem run " + ramp.string() + " --fork-from " + (dir / "adir").string() + " --out " + (dir / "b").string(), "fork_from");
  EXPECT_FALSE(fs::exists(dir / "steady.bed"));
  EXPECT_FALSE(fs::exists(dir / "ramp.bed"));
  expect_bad_input("figure all --plan --throughput -1 --out " + dir.string(), "throughput");
  expect_bad_input("figure all --plan --throughput nan --out " + dir.string(), "throughput");
  fs::remove_all(dir);
}

std::string without_command_lines(const fs::path& file) {
  std::ifstream in(file);
  std::string out;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("# generated by", 0) != 0 && line.rfind("# addedmass-seal", 0) != 0) out += line + "\n";
  return out;
}

// SIGINT mid-run: exit status 1 with a checkpoint; --resume finishes the run, and its
// force record is the same as that of a run never interrupted.
TEST(Cli, InterruptedRunResumesToTheSameRecord) {
  const fs::path dir = fs::temp_directory_path() / ("addedmass_sigint_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "tiny.toml") << "[container]\nlength = 0.03\n[bed]\nheight = 0.01\nsettle_time_max = 0.3\n"
                                      "[intruder]\ndiameter = 0.004\nx0 = 0.006\ndepth = 0.004\n"
                                      "[motion]\nspeed = 0.1\nend = 0.6\n[time]\nstep_factor = 50\n[record]\nblock_steps = 1000\n";
  const std::string scene = (dir / "tiny.toml").string();
  Invocation r = run("dem prepare " + scene);
  ASSERT_EQ(r.status, 0) << r.err;
  r = run("dem run " + scene + " --out " + (dir / "straight").string());
  ASSERT_EQ(r.status, 0) << r.err;
  // The same run, interrupted after a moment.
  const std::string command = std::string(ADDEDMASS_EXE) + " dem run " + scene + " --out " + (dir / "cut").string() +
                              " >/dev/null 2>&1 & pid=$!; sleep 0.7; kill -INT $pid; wait $pid; echo $?";
  std::FILE* pipe = ::popen(command.c_str(), "r");
  char status[16] = {0};
  ASSERT_NE(std::fgets(status, sizeof status, pipe), nullptr);
  ::pclose(pipe);
  EXPECT_EQ(std::string(status), "1\n");
  ASSERT_TRUE(fs::exists(dir / "cut" / "checkpoint.bin"));
  EXPECT_FALSE(fs::exists(dir / "cut" / "forces.csv"));  // no partial output
  r = run("dem run " + scene + " --out " + (dir / "cut").string() + " --resume");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(without_command_lines(dir / "straight" / "forces.csv"), without_command_lines(dir / "cut" / "forces.csv"));
  fs::remove_all(dir);
}

bool have_gnuplot() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

TEST(Cli, CurveWritesDataWithItsCommandAndPictures) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  const fs::path dir = fs::temp_directory_path() / ("addedmass_curve_" + std::to_string(::getpid()));
  const Invocation r = run("theory curve --points 50 --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream data(dir / "data" / "fig4_theory.csv");
  std::string first, second;
  std::getline(data, first);
  std::getline(data, second);
  EXPECT_NE(second.find("addedmass theory curve --points 50"), std::string::npos) << second;
  EXPECT_GT(fs::file_size(dir / "fig4_theory.png"), 1000u);
  EXPECT_GT(fs::file_size(dir / "fig4_theory.svg"), 1000u);
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
  fs::remove_all(dir);
}

TEST(Cli, QuickReportFindsNoSilentlyWrongResult) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  const fs::path dir = fs::temp_directory_path() / ("addedmass_report_" + std::to_string(::getpid()));
  const Invocation r = run("theory report --quick --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("in t: no accepted result was beyond its tolerance"), std::string::npos) << r.out;
  EXPECT_GT(fs::file_size(dir / "work_precision.png"), 1000u);
  EXPECT_TRUE(fs::exists(dir / "data" / "work_precision_summary.csv"));
  fs::remove_all(dir);
}

}  // namespace

namespace {

// A small end-to-end sweep: two ramp runs in one tiny bed, run two at a time into a cache,
// then analysed; a second call finds them finished and runs nothing.
TEST(Cli, SmallSweepRunsIntoItsCacheAndGivesCam) {
  const fs::path dir = fs::temp_directory_path() / ("addedmass_sweep_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "sweep.toml")
      << "name = \"tiny\"\n[base.container]\nlength = 0.05\n[base.bed]\nheight = 0.01\nsettle_time_max = 0.3\n"
         "[base.intruder]\ndiameter = 0.004\nx0 = 0.006\ndepth = 0.004\n"
         "[base.motion]\nprogram = \"ramp\"\ninitial_speed = 0.5\nfinal_speed = 1.0\nramp_start = 0.02\nend = 0.9\n"
         "[base.time]\nstep_factor = 25\n[base.record]\nblock_steps = 20\n"
         "[[run]]\nlabel = \"g50\"\nset = { motion = { acceleration = 50.0 } }\n"
         "[[run]]\nlabel = \"g100\"\nset = { motion = { acceleration = 100.0 } }\n";
  const std::string sweep = (dir / "sweep.toml").string(), cache = (dir / "cache").string();
  Invocation r = run("compare sweep " + sweep + " --cache " + cache + " --print-commands");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("'prepare'"), std::string::npos);
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 4);  // one bed, the ramps' shared prefix, two runs
  EXPECT_LT(r.out.find("--prefix-only"), r.out.find("--fork-from")) << r.out;
  r = run("compare sweep " + sweep + " --cache " + cache + " --jobs 2");
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> dirs;
  std::istringstream lines(r.out);
  for (std::string label, path; lines >> label >> path;) dirs.push_back(path);
  ASSERT_EQ(dirs.size(), 2u);
  for (const auto& d : dirs) EXPECT_TRUE(fs::exists(fs::path(d) / "summary.json")) << d;
  r = run("compare unsteady " + dirs[0] + " " + dirs[1] + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = json_of(r);
  EXPECT_TRUE(j["cam"].is_number());
  EXPECT_GT(j["cam_error"].get<double>(), 0.0);
  EXPECT_EQ(j["runs"].size(), 2u);
  // Both estimators for each run and each fit.
  for (const auto& one : j["runs"]) EXPECT_TRUE(one["impulse"]["added_mass_force"].is_number()) << one.dump();
  EXPECT_TRUE(j["impulse_fit_nominal"]["cam"].is_number());
  EXPECT_EQ(j["steady_law"], "quadratic");
  expect_bad_input("compare unsteady " + dirs[0] + " --steady-law cubic", "steady-law");
  // The noise check wants a constant-speed run and a positive window.
  expect_bad_input("compare noise " + dirs[0] + " --ramp-duration 0.001", "ramp run");
  expect_bad_input("compare noise " + dirs[0] + " --ramp-duration -1", "ramp-duration");
  expect_bad_input("compare noise " + dirs[0] + " --ramp-duration nan", "ramp-duration");
  r = run("compare steady " + dirs[0]);
  EXPECT_EQ(r.status, 2);  // a ramp run has no single steady force
  EXPECT_NE(r.err.find("ramp"), std::string::npos) << r.err;
  // Finished runs are never redone.
  r = run("compare sweep " + sweep + " --cache " + cache + " --print-commands");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  // A corrupted record is refused, naming the file.
  std::ofstream(fs::path(dirs[1]) / "forces.csv", std::ios::app) << "0.1,garbage\n";
  expect_bad_input("compare unsteady " + dirs[1], "forces.csv");
  fs::remove_all(dir);
}

TEST(Cli, CompareAndFigureBadInput) {
  expect_bad_input("compare unsteady /nonexistent/run", "summary.json");
  expect_bad_input("compare sweep /nonexistent/sweep.toml", "/nonexistent/sweep.toml");
  expect_bad_input("figure fig9", "figure");
  expect_bad_input("figure fig4 --preset huge", "preset");
  expect_bad_input("figure fig4 --jobs -1", "jobs");
  const fs::path sweep = fs::temp_directory_path() / ("addedmass_badsweep_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(sweep) << "[[run]]\nlabel = \"a\"\nset = { motion = { speed = nan } }\n";
  expect_bad_input("compare sweep " + sweep.string(), "motion.speed");
  std::ofstream(sweep) << "[[run]]\nlabel = \"a\"\nset = { motion = { colour = 1 } }\n";
  expect_bad_input("compare sweep " + sweep.string(), "motion.colour");
  fs::remove(sweep);
  expect_bad_input("compare steady /tmp --skip -1", "skip");
}

// The figure command can hand its runs to a scheduler: independent lines, beds first.
TEST(Cli, FigurePrintsItsRunsAsCommandLines) {
  const fs::path dir = fs::temp_directory_path() / ("addedmass_figcmd_" + std::to_string(::getpid()));
  const Invocation r = run("figure all --preset quick --print-commands --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream lines(r.out);
  std::vector<std::string> all;
  for (std::string line; std::getline(lines, line);) all.push_back(line);
  // One shared bed, the four ramps' prefix, 7 steady, 4 ramp runs and one that samples the field.
  ASSERT_EQ(all.size(), 14u);
  EXPECT_NE(all[0].find("'prepare'"), std::string::npos);
  EXPECT_NE(all[1].find("'--prefix-only'"), std::string::npos) << all[1];
  EXPECT_EQ(std::count_if(all.begin(), all.end(), [](const std::string& l) { return l.find("'--fork-from'") != std::string::npos; }), 4);
  for (std::size_t i = 1; i < all.size(); ++i) EXPECT_NE(all[i].find("'run'"), std::string::npos) << all[i];
  EXPECT_TRUE(fs::exists(dir / "data" / "unsteady_quick.sweep.toml"));
  EXPECT_TRUE(fs::exists(dir / "data" / "steady_quick.sweep.toml"));
  // With --available nothing runs: every figure is skipped and every run named as missing.
  const Invocation a = run("figure all --preset quick --available --json --out " + dir.string());
  ASSERT_EQ(a.status, 0) << a.err;
  const auto j = json_of(a);
  EXPECT_EQ(j["missing_runs"].size(), 12u);
  EXPECT_TRUE(j["fig4"].contains("skipped"));
  EXPECT_FALSE(fs::exists(dir / "runs" / "quick" / "beds"));
  fs::remove_all(dir);
}

}  // namespace

namespace {
// The lines of a text file that are data, not '#' comments (the command, the seal).
std::vector<std::string> data_lines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  return lines;
}
}  // namespace

// tests/data/small-steady and small-unsteady were written by engine revision 3 before the
// engine's redesign (law as an evaluator, bodies as lists, one velocity program): the
// redesign must not move a bit of them, at constant speed or through a ramp.
void expect_rerun_matches(const std::string& name) {
  const fs::path source = ADDEDMASS_SOURCE_DIR;
  const fs::path out = fs::temp_directory_path() / ("addedmass_rerun_" + name + std::to_string(::getpid()));
  fs::remove_all(out);
  // A copy of the scene, so that its bed is prepared beside the copy, not in the sources.
  fs::copy_file(source / "scenes" / (name + ".toml"), out.string() + ".toml", fs::copy_options::overwrite_existing);
  const Invocation r = run("dem run " + out.string() + ".toml --out " + out.string() + " --threads 1");
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path committed = source / "tests/data" / name;
  const auto expected = data_lines(committed / "forces.csv"), got = data_lines(out / "forces.csv");
  ASSERT_GT(expected.size(), 50u);
  EXPECT_EQ(got, expected);
  const auto physics = [](const fs::path& file) {
    nlohmann::json j = nlohmann::json::parse(std::ifstream(file));
    for (const char* timing : {"wall_seconds", "cpu_seconds", "cpu_seconds_estimated", "grain_steps_per_second", "seal", "threads", "simd_width", "version"}) j.erase(timing);
    return j;
  };
  // Written since: what the run integrated itself (all of it) and the prefix it forked from (none).
  nlohmann::json rerun = physics(out / "summary.json");
  EXPECT_EQ(rerun["steps_computed"], rerun["steps"]);
  EXPECT_TRUE(rerun["forked_from"].is_null());
  rerun.erase("steps_computed");
  rerun.erase("forked_from");
  EXPECT_EQ(rerun, physics(committed / "summary.json"));
  fs::remove_all(out);
  fs::remove(out.string() + ".bed");
  fs::remove(out.string() + ".toml");
}

TEST(Cli, ARerunOfTheCommittedSmallRecordsMatchesThemBitForBit) {
  expect_rerun_matches("small-steady");
  expect_rerun_matches("small-unsteady");
}

// The paper preset's Fig. 4 from the committed runs, as text: C_AM at D = 15 d with the
// spread between the preset's own beds, and one point per size (both estimators).
TEST(Cli, ThePaperPresetsFig4ReadsAsTextFromTheCommittedRuns) {
  const fs::path out = fs::temp_directory_path() / ("addedmass_fig4_text_" + std::to_string(::getpid()));
  const Invocation r = run("figure fig4 --preset paper --available --out " + out.string() + " --cache " +
                           (fs::path(ADDEDMASS_SOURCE_DIR) / "figures/runs/paper").string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("pooled in the fit"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("C_AM against D/d"), std::string::npos) << r.out;
  fs::remove_all(out);
}
