// The command line as a script sees it: JSON keys, exit statuses, an empty stdout on
// error, a message naming the parameter, and the files the figure commands write.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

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

std::string without_command_lines(const fs::path& file) {
  std::ifstream in(file);
  std::string out;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("# generated by", 0) != 0) out += line + "\n";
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
