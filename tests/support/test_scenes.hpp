#pragma once
// The small scenes the test suites share, each written once here: the text of a scene
// file (for the command line's tests too) and, where the suite links dem, the scene.
#include <string>

namespace addedmass::test_support {

// About 300 grains in a container of 30 d, 10 d deep (d = 1 mm), settled for at most
// 0.3 s; an intruder of D = 4 d at depth 4 d, moved at 0.5 m/s to half the container, at a
// step of t_c / 25, the force in blocks of `block_steps`.
inline std::string tiny_scene_toml(const std::string& name = "tiny", long block_steps = 500) {
  return "name = \"" + name +
         "\"\n"
         "[container]\nlength = 0.03\n"
         "[bed]\nheight = 0.01\nsettle_time_max = 0.3\n"
         "[intruder]\ndiameter = 0.004\nx0 = 0.006\ndepth = 0.004\n"
         "[motion]\nspeed = 0.5\nend = 0.5\n"
         "[time]\nstep_factor = 25\n"
         "[record]\nblock_steps = " +
         std::to_string(block_steps) + "\n";
}

}  // namespace addedmass::test_support
