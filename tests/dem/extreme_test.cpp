// Stiff and extreme scenes: each either runs stably with the step the scene derives, or is
// refused with the key to change before anything runs; never a silent blow-up. The table
// this prints is the README's ("Robustness").
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>

#include "test_scenes.hpp"
#include "addedmass/dem/bed.hpp"
#include "addedmass/dem/run.hpp"
#include "addedmass/core/error.hpp"

namespace {
using namespace addedmass::dem;
using namespace addedmass::model;
namespace core = addedmass::core;
using addedmass::core::InvalidParameter;
using addedmass::core::NoSolution;
namespace fs = std::filesystem;

// A tiny bed (~300 grains) and a short run; each case changes it.
Scene base() { return parse_scene(addedmass::test_support::tiny_scene_toml("extreme", 200), "extreme"); }

struct Case {
  const char* what;
  std::function<void(Scene&)> change;
  const char* refused_key;  // nullptr: it must run
};

const Case kCases[] = {
    {"E = 1e6 Pa", [](Scene& s) { s.grains.youngs_modulus = 1e6; }, nullptr},
    {"E = 1e11 Pa", [](Scene& s) { s.grains.youngs_modulus = 1e11; }, nullptr},
    {"E = 1e6 Pa at U = 10 m/s", [](Scene& s) { s.grains.youngs_modulus = 1e6; s.motion.speed = 10; }, "grains.youngs_modulus"},
    {"e_n = 0.05, clamped", [](Scene& s) { s.grains.restitution = 0.05; }, nullptr},
    {"e_n = 0.05, overlap", [](Scene& s) { s.grains.restitution = 0.05; s.grains.rule = EndOfContact::overlap; }, nullptr},
    {"e_n = 0.99, clamped", [](Scene& s) { s.grains.restitution = 0.99; }, nullptr},
    {"e_n = 0.99, overlap", [](Scene& s) { s.grains.restitution = 0.99; s.grains.rule = EndOfContact::overlap; }, nullptr},
    {"Gamma = 5000 m/s^2 (0.5 -> 1 m/s)",
     [](Scene& s) {
       s.motion.program = Program::ramp;
       s.motion.initial_speed = 0.5;
       s.motion.final_speed = 1.0;
       s.motion.acceleration = 5000;
       s.motion.ramp_start = 0.005;
     },
     nullptr},
    {"U = 10 m/s", [](Scene& s) { s.motion.speed = 10; }, nullptr},
    {"D/d = 1", [](Scene& s) { s.intruder.diameter = 0.001; s.intruder.depth = 0.003; }, nullptr},
    {"D/d = 100 in this box", [](Scene& s) { s.intruder.diameter = 0.1; }, "intruder.diameter"},
    {"D/d = 20, the bed too shallow for it", [](Scene& s) { s.intruder.diameter = 0.02; s.container.length = 0.1; s.intruder.x0 = 0.015; }, "intruder.depth"},
    {"loose bed (packing 0.5)", [](Scene& s) { s.bed.packing = 0.5; }, nullptr},
    {"dense bed (packing 0.91)", [](Scene& s) { s.bed.packing = 0.91; }, nullptr},
    {"dt = t_c / 2", [](Scene& s) { s.time.step_factor = 2; }, "time.step_factor"},
    {"dt = 1e-5 s given", [](Scene& s) { s.time.step = 1e-5; }, "time.step"},
    {"U = 10 m/s at dt = t_c / 8", [](Scene& s) { s.motion.speed = 10; s.time.step_factor = 8; }, "time.step_factor"},
};

class Extreme : public ::testing::TestWithParam<int> {};

TEST_P(Extreme, RunsStablyOrIsRefusedBeforeItStarts) {
  const Case& c = kCases[GetParam()];
  Scene scene = base();
  c.change(scene);
  const auto started = std::chrono::steady_clock::now();
  std::string outcome;
  try {
    scene.validate();
    const Derived derived = derive(scene);
    preflight(scene, derived);
    const Bed bed = prepare_bed(scene, 1);
    RunOptions options;
    options.out_dir = fs::temp_directory_path() / ("addedmass_extreme_" + std::to_string(::getpid()) + "_" + std::to_string(GetParam()));
    options.threads = 1;
    options.quiet = true;
    const RunResult r = run_scene(scene, bed, options);
    ASSERT_TRUE(r.completed);
    double largest = 0.0;
    for (const auto& b : r.blocks) {
      ASSERT_TRUE(std::isfinite(b.fx) && std::isfinite(b.fy)) << c.what;
      largest = std::max(largest, std::abs(b.fx));
    }
    char line[200];
    std::snprintf(line, sizeof line, "runs: %ld steps of %.3g s, %zu blocks, largest |F_x| %.3g N", r.steps, derived.time_step,
                  r.blocks.size(), largest);
    outcome = line;
    fs::remove_all(options.out_dir);
    EXPECT_EQ(c.refused_key, nullptr) << c.what << " ran, but should have been refused";
  } catch (const addedmass::core::InvalidParameter& e) {
    outcome = "refused: " + e.parameter() + ": " + e.reason();
    ASSERT_NE(c.refused_key, nullptr) << c.what << " was refused: " << e.what();
    EXPECT_EQ(e.parameter(), c.refused_key) << e.what();
  } catch (const EngineGuardTripped& e) {
    FAIL() << c.what << ": a guard tripped mid-run (it should have been refused before): " << e.what();
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::printf("| %s | %s | %.1f s |\n", c.what, outcome.c_str(), seconds);
}

INSTANTIATE_TEST_SUITE_P(Scenes, Extreme, ::testing::Range(0, static_cast<int>(std::size(kCases))));

}  // namespace
