// Prints a fingerprint of the engine's state after a run with every kind of contact
// (grains, walls, the moving intruder, gravity): built once with the project's flags and
// once for AVX2 (tests/CMakeLists.txt), so that a test can hold the claim that builds
// sharing the FMA setting give the same bits whatever their SIMD width.
#include <cstdint>
#include <cstdio>

#include "addedmass/core/random.hpp"
#include "addedmass/dem/bed.hpp"
#include "addedmass/core/binary.hpp"
#include "addedmass/dem/engine.hpp"

using namespace addedmass::dem;
using namespace addedmass::model;
namespace core = addedmass::core;

// The same in 3D: a jittered cubic lattice of spheres, fast, in a box periodic across z,
// around a moving sphere.
std::uint64_t sphere_fingerprint(EngineConfig c) {
  core::SplitMix64 rng(20261225);
  GrainState g;
  for (int layer = 0; layer < 8; ++layer)
    for (int row = 0; row < 12; ++row)
      for (int column = 0; column < 24; ++column) {
        const double x = 1.2e-3 + 1.25e-3 * column + 0.1e-3 * rng.uniform(), y = 0.8e-3 + 1.25e-3 * row + 0.1e-3 * rng.uniform();
        const double z = 0.625e-3 + 1.25e-3 * layer + 0.1e-3 * rng.uniform();
        if ((x - 0.016) * (x - 0.016) + (y - 0.008) * (y - 0.008) + (z - 0.005) * (z - 0.005) < 3.2e-3 * 3.2e-3) continue;
        g.x.push_back(x);
        g.y.push_back(y);
        g.z.push_back(z);
        g.vx.push_back(2.0 * (2 * rng.uniform() - 1));
        g.vy.push_back(2.0 * (2 * rng.uniform() - 1));
        g.vz.push_back(2.0 * (2 * rng.uniform() - 1));
        g.radius.push_back(0.5e-3 * (0.8 + 0.4 * rng.uniform()));
      }
  c.walls = container_walls(0.0315);
  c.period_z = 0.01;
  KinematicDisk sphere{0.016, 0.008, 1.0, 0.0, 2.5e-3};
  sphere.z = 0.005;
  Engine3 engine(c, g, {sphere});
  for (int step = 0; step < 3000; ++step) engine.step();
  const GrainState s = engine.state();
  std::uint64_t hash = core::fnv1a(nullptr, 0);
  for (const auto* v : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz})
    hash = core::fnv1a(reinterpret_cast<const unsigned char*>(v->data()), v->size() * sizeof(double), hash);
  return hash;
}

int main() {
  // A loose, fast cloud in a box (positions on a jittered lattice), so that grains collide
  // with each other, the walls and the intruder within the run.
  core::SplitMix64 rng(20261216);
  GrainState g;
  for (int row = 0; row < 20; ++row)
    for (int column = 0; column < 30; ++column) {
      const double x = 1.2e-3 + 1.25e-3 * column + 0.1e-3 * rng.uniform(), y = 0.8e-3 + 1.25e-3 * row + 0.1e-3 * rng.uniform();
      if ((x - 0.02) * (x - 0.02) + (y - 0.013) * (y - 0.013) < 3.2e-3 * 3.2e-3) continue;  // the intruder's place
      g.x.push_back(x);
      g.y.push_back(y);
      g.vx.push_back(2.0 * (2 * rng.uniform() - 1));
      g.vy.push_back(2.0 * (2 * rng.uniform() - 1));
      g.radius.push_back(0.5e-3 * (0.8 + 0.4 * rng.uniform()));
    }
  EngineConfig c;
  c.time_step = 1e-7;
  c.grain_mass = 1.1e-6;
  c.contact = NormalContact{HertzElastic{1.6e7}, ViscousDamping{2e-4}, EndOfContact::clamped};
  c.gravity = 10.0;
  c.walls = container_walls(0.0385);
  c.skin = 1e-4;
  c.max_overlap = 1e-3;
  c.threads = 1;
  Engine engine(c, g, {KinematicDisk{0.02, 0.013, 0.0, 0.0, 2.5e-3}});
  engine.set_disk_velocity(0, 1.0, 0.0);
  long intruder_contacts = 0;  // summed over the steps: the intruder was touched
  for (int step = 0; step < 5000; ++step) {
    engine.step();
    intruder_contacts += engine.disk_force(0).contacts;
  }
  const GrainState s = engine.state();
  std::uint64_t hash = core::fnv1a(nullptr, 0);  // FNV-1a's offset basis, then the state's bits
  for (const auto* v : {&s.x, &s.y, &s.vx, &s.vy})
    hash = core::fnv1a(reinterpret_cast<const unsigned char*>(v->data()), v->size() * sizeof(double), hash);
  const std::uint64_t spheres = sphere_fingerprint(c);
  std::printf("%016llx %016llx %zu lanes, %ld rebuilds, %ld grain-steps touching the intruder\n", static_cast<unsigned long long>(hash),
              static_cast<unsigned long long>(spheres), simd_width(), engine.neighbour_rebuilds(), intruder_contacts);
  return 0;
}
