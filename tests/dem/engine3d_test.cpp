// The engine in three dimensions against what is written here: Hertz's two-sphere
// collision, brute-force sums over every pair (six walls and a sphere; a periodic width and
// a cylinder along it), a monolayer of spheres against the 2D engine bit for bit, and
// bitwise identity across threads and between the vector and scalar paths.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "addedmass/core/error.hpp"
#include "addedmass/core/random.hpp"
#include "addedmass/dem/engine.hpp"
#include "addedmass/model/calibration.hpp"
#include "addedmass/model/contact_law.hpp"

namespace {
using namespace addedmass::dem;
using namespace addedmass::model;
namespace core = addedmass::core;

constexpr double kDiameter = 1e-3, kDensity = 2500.0, kYoung = 1e9, kPoisson = 0.3;
const double kMass = kDensity * std::numbers::pi * kDiameter * kDiameter * kDiameter / 6.0;
const double kStiffness = hertz_sphere_stiffness(kYoung, kPoisson, kDiameter, kDiameter);

EngineConfig sphere_config(double dt, double damping) {
  EngineConfig c;
  c.time_step = dt;
  c.grain_mass = kMass;
  c.contact = NormalContact{HertzElastic{kStiffness}, ViscousDamping{damping}, EndOfContact::clamped};
  c.gravity = 0.0;
  c.skin = 0.2 * kDiameter;
  c.max_overlap = 0.1 * kDiameter;
  return c;
}

// Spheres at random in the box [0, box)^3, none deeper than 5% of a diameter in another
// (across z too where `periodic_z`) nor in the centre's body of radius `hole`, at random
// velocities up to `speed` per axis.
GrainState random_spheres(std::size_t n, double box, double hole, std::uint64_t seed, double speed, bool periodic_z = false) {
  core::SplitMix64 rng(seed);
  GrainState g;
  while (g.size() < n) {
    const double x = box * rng.uniform(), y = box * rng.uniform(), z = box * rng.uniform();
    const auto distance = [&](double ox, double oy, double oz) {
      double dz = z - oz;
      if (periodic_z) dz -= box * std::round(dz / box);
      return std::sqrt((x - ox) * (x - ox) + (y - oy) * (y - oy) + dz * dz);
    };
    bool deep = distance(box / 2, box / 2, box / 2) < hole + 0.55 * kDiameter;
    for (std::size_t j = 0; j < g.size() && !deep; ++j) deep = distance(g.x[j], g.y[j], g.z[j]) < 0.95 * 1.2 * kDiameter;
    if (deep) continue;
    g.x.push_back(x);
    g.y.push_back(y);
    g.z.push_back(z);
    g.vx.push_back(speed * (2 * rng.uniform() - 1));
    g.vy.push_back(speed * (2 * rng.uniform() - 1));
    g.vz.push_back(speed * (2 * rng.uniform() - 1));
    g.radius.push_back(0.5 * kDiameter * (0.8 + 0.4 * rng.uniform()));
  }
  return g;
}

double law_written_out(const EngineConfig& c, double z, double rate) {
  const double f = c.contact.elastic.stiffness * z * std::sqrt(z) + c.contact.damping.coefficient * rate;
  return std::max(f, 0.0);
}

// The walls of a box [lo, hi] along each axis where lo < hi (none where lo == hi).
struct Walls {
  double lo[3], hi[3];
};

// The next half-step velocities by an O(N^2) sum, from the law: pairs (nearest image across
// a periodic z), bodies (a cylinder along z measured in x-y), walls.
std::vector<std::vector<double>> brute_force(const EngineConfig& c, const Walls* walls, const GrainState& g, const std::vector<KinematicDisk>& bodies) {
  const std::size_t n = g.size();
  std::vector<std::vector<double>> v = {g.vx, g.vy, g.vz};
  for (std::size_t i = 0; i < n; ++i) {
    double f[3] = {0.0, 0.0, 0.0};
    const double qi[3] = {g.x[i], g.y[i], g.z[i]}, vi[3] = {g.vx[i], g.vy[i], g.vz[i]};
    const auto add = [&](const double* q, const double* vq, double reach, int axes) {
      double d[3] = {0.0, 0.0, 0.0}, d2 = 0.0;
      for (int a = 0; a < axes; ++a) {
        d[a] = qi[a] - q[a];
        if (a == 2 && c.period_z > 0) d[a] -= c.period_z * std::round(d[a] / c.period_z);
        d2 += d[a] * d[a];
      }
      const double dist = std::sqrt(d2);
      if (dist >= reach) return;
      double rate = 0.0;
      for (int a = 0; a < axes; ++a) rate -= (vi[a] - vq[a]) * d[a] / dist;
      const double fn = law_written_out(c, reach - dist, rate);
      for (int a = 0; a < axes; ++a) f[a] += fn * d[a] / dist;
    };
    for (std::size_t j = 0; j < n; ++j) {
      const double q[3] = {g.x[j], g.y[j], g.z[j]}, vq[3] = {g.vx[j], g.vy[j], g.vz[j]};
      if (j != i) add(q, vq, g.radius[i] + g.radius[j], 3);
    }
    for (const KinematicDisk& b : bodies) {
      const double q[3] = {b.x, b.y, b.z}, vq[3] = {b.vx, b.vy, b.vz};
      add(q, vq, g.radius[i] + b.radius, b.along_z ? 2 : 3);
    }
    for (int a = 0; walls && a < 3; ++a) {
      if (!(walls->lo[a] < walls->hi[a])) continue;
      const double r = g.radius[i];
      if (r - (qi[a] - walls->lo[a]) > 0) f[a] += law_written_out(c, r - (qi[a] - walls->lo[a]), -vi[a]);
      if (qi[a] + r - walls->hi[a] > 0) f[a] -= law_written_out(c, qi[a] + r - walls->hi[a], vi[a]);
    }
    for (int a = 0; a < 3; ++a) v[a][i] += c.time_step * (f[a] / c.grain_mass - (a == 1 ? c.gravity : 0.0));
  }
  return v;
}

// The largest relative difference over `steps` steps between the engine's next velocities
// and the brute-force sums; `contacts` counts the grain-steps touching bodies, `z_walls`
// those touching a wall across z.
double worst_against_brute_force(Engine3& engine, const Walls* walls, int steps, long& contacts, long& z_walls) {
  double worst = 0.0;
  for (int step = 0; step < steps; ++step) {
    const GrainState before = engine.state();
    for (std::size_t i = 0; walls && i < before.size(); ++i)
      z_walls += walls->lo[2] < walls->hi[2] && (before.z[i] < walls->lo[2] + before.radius[i] || before.z[i] > walls->hi[2] - before.radius[i]);
    std::vector<KinematicDisk> bodies;
    for (std::size_t k = 0; k < engine.disk_count(); ++k) bodies.push_back(engine.disk(k));
    const auto expected = brute_force(engine.config(), walls, before, bodies);
    engine.step();
    for (std::size_t k = 0; k < engine.disk_count(); ++k) contacts += engine.disk_force(k).contacts;
    const GrainState after = engine.state();
    const std::vector<double>* got[3] = {&after.vx, &after.vy, &after.vz};
    for (std::size_t i = 0; i < before.size(); ++i) {
      double scale = 1.0, error = 0.0;
      for (int a = 0; a < 3; ++a) {
        scale += std::abs(expected[a][i]);
        error += std::abs((*got[a])[i] - expected[a][i]);
      }
      worst = std::max(worst, error / scale);
    }
  }
  return worst;
}

// Two spheres meeting along n = (1, 2, 2) / 3 at 1 m/s: the restitution of the damping
// calibrated for e_n = 0.5 (the dimensionless ODE does not know the dimension), and
// undamped, Hertz's contact time 2.8683 (m*^2 / (R* E*^2 v))^(1/5) written out.
TEST(Engine3, TwoSpheresMeetingObliquelyRestituteAsCalibratedInHertzsContactTime) {
  const double m_star = kMass / 2.0, e_star = kYoung / (2.0 * (1.0 - kPoisson * kPoisson)), r_star = kDiameter / 4.0, speed = 1.0;
  const double hertz_time = 2.8683 * std::pow(m_star * m_star / (r_star * e_star * e_star * speed), 0.2);
  const double n[3] = {1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0};
  for (const double e_n : {0.5, 1.0}) {
    const double lambda = e_n < 1.0 ? calibrate_damping(e_n, speed, m_star, kStiffness, EndOfContact::clamped).lambda : 0.0;
    const double dt = hertz_time / 400.0, gap = 0.5 * kDiameter + 1e-9;
    GrainState g;
    for (const double side : {-1.0, 1.0}) {
      g.x.push_back(side * gap * n[0]), g.y.push_back(side * gap * n[1]), g.z.push_back(side * gap * n[2]);
      g.vx.push_back(-side * 0.5 * speed * n[0]), g.vy.push_back(-side * 0.5 * speed * n[1]), g.vz.push_back(-side * 0.5 * speed * n[2]);
      g.radius.push_back(0.5 * kDiameter);
    }
    Engine3 engine(sphere_config(dt, lambda), g);
    long touching = 0;
    for (int step = 0; step < 4000; ++step) {
      const double before = engine.state().vz[0];
      engine.step();
      touching += engine.state().vz[0] != before;
    }
    const GrainState s = engine.state();
    const double separation = (s.vx[1] - s.vx[0]) * n[0] + (s.vy[1] - s.vy[0]) * n[1] + (s.vz[1] - s.vz[0]) * n[2];
    EXPECT_NEAR(separation / speed, e_n, 2e-3) << e_n;
    if (e_n == 1.0) {
      EXPECT_NEAR(static_cast<double>(touching) * dt, hertz_time, 2.0 * dt);
    }
    // The motion stays on the line of centres.
    const double across = s.vx[0] * n[1] - s.vy[0] * n[0];
    EXPECT_LT(std::abs(across), 1e-12);
  }
}

// Equal densities: a sphere of 1.2 d meets one of 0.8 d head-on, their masses in proportion
// to their volumes. The momentum is kept to 1e-12, the restitution is that of the pair's own
// reduced mass under the one lambda (model::collide), and the kinetic energy is each grain's.
TEST(Engine3, SpheresOfUnequalMassKeepTheirMomentumAndRestituteAsTheirPairDoes) {
  const double small = 0.4 * kDiameter, large = 0.6 * kDiameter, speed = 1.0;
  const double m_small = kDensity * 4.0 / 3.0 * std::numbers::pi * std::pow(small, 3), m_large = m_small * std::pow(large / small, 3);
  const double m_pair = m_small * m_large / (m_small + m_large);
  const double lambda = calibrate_damping(0.5, speed, kMass / 2.0, kStiffness, EndOfContact::clamped).lambda;
  const double expected = addedmass::model::collide(lambda, speed, m_pair, kStiffness, EndOfContact::clamped).restitution;
  GrainState g;
  g.x = {-small - 1e-9, large + 1e-9}, g.y = {0.0, 0.0}, g.z = {0.0, 0.0};
  // The centre of mass at rest.
  g.vx = {speed * m_large / (m_small + m_large), -speed * m_small / (m_small + m_large)}, g.vy = {0.0, 0.0}, g.vz = {0.0, 0.0};
  g.radius = {small, large};
  EngineConfig c = sphere_config(hertz_contact_time(m_pair, kStiffness, speed) / 400.0, lambda);
  c.grain_masses = {m_small, m_large};
  Engine3 engine(c, g);
  EXPECT_NEAR(engine.kinetic_energy(), 0.5 * (m_small * g.vx[0] * g.vx[0] + m_large * g.vx[1] * g.vx[1]), 1e-15 * m_small);
  for (int step = 0; step < 4000; ++step) engine.step();
  const GrainState s = engine.state();
  EXPECT_NEAR(m_small * s.vx[0] + m_large * s.vx[1], 0.0, 1e-12 * m_small * speed);
  EXPECT_NEAR((s.vx[1] - s.vx[0]) / speed, expected, 2e-3);
  // The pair's e_n differs from the mean pair's (0.5): the test can tell the masses apart.
  EXPECT_GT(std::abs(expected - 0.5), 0.01) << expected;
  RecordProperty("pair_restitution", std::to_string(expected));
  // One mass per grain, or none.
  c.grain_masses = {m_small};
  EXPECT_THROW(Engine3(c, g), addedmass::core::InvalidParameter);
}

TEST(Engine3, ForcesEqualBruteForceInABoxOfSixWallsWithASphere) {
  EngineConfig c = sphere_config(2e-7, 1e-4);
  c.gravity = 10.0;
  const double box = 0.011;
  const Walls walls{{0.0, 0.0, 0.0}, {box, box, box}};
  c.walls = {{PlaneWall::Axis::y, 0.0, true}, {PlaneWall::Axis::x, 0.0, true}, {PlaneWall::Axis::x, box, false},
             {PlaneWall::Axis::z, 0.0, true}, {PlaneWall::Axis::z, box, false}, {PlaneWall::Axis::y, box, false}};
  GrainState g = random_spheres(300, box - 1.2e-3, 2e-3, 11, 3.0);
  for (std::size_t i = 0; i < g.size(); ++i) g.x[i] += 0.6e-3, g.y[i] += 0.6e-3, g.z[i] += 0.6e-3;
  KinematicDisk sphere{box / 2, box / 2, 0.3, -0.2, 2e-3};
  sphere.z = box / 2;
  sphere.vz = 0.1;
  Engine3 engine(c, g, {sphere});
  long contacts = 0, z_walls = 0;
  EXPECT_LT(worst_against_brute_force(engine, &walls, 800, contacts, z_walls), 1e-12);
  EXPECT_GT(contacts, 50);
  EXPECT_GT(z_walls, 50);
  EXPECT_GT(engine.neighbour_rebuilds(), 5);
}

TEST(Engine3, ForcesEqualBruteForceAcrossAPeriodicWidthWithACylinderAlongIt) {
  EngineConfig c = sphere_config(2e-7, 1e-4);
  c.gravity = 10.0;
  const double box = 0.011;
  c.period_z = box;
  c.walls = {{PlaneWall::Axis::y, 0.0, true}, {PlaneWall::Axis::x, 0.0, true}, {PlaneWall::Axis::x, box + 1.2e-3, false}};
  const Walls walls{{0.0, 0.0, 0.0}, {box + 1.2e-3, 1e9, 0.0}};
  GrainState g = random_spheres(300, box, 0.0, 5, 3.0, true);
  for (std::size_t i = 0; i < g.size(); ++i) g.x[i] += 0.6e-3, g.y[i] += 0.6e-3;
  // Through the box's middle, clear of the grains placed there: a cylinder along z.
  GrainState clear;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (std::hypot(g.x[i] - box / 2, g.y[i] - box / 2) > 2e-3 + 0.6e-3) {
      for (auto [to, from] : {std::pair{&clear.x, &g.x}, {&clear.y, &g.y}, {&clear.z, &g.z}, {&clear.vx, &g.vx}, {&clear.vy, &g.vy},
                              {&clear.vz, &g.vz}, {&clear.radius, &g.radius}})
        to->push_back((*from)[i]);
    }
  KinematicDisk cylinder{box / 2, box / 2, 0.4, 0.1, 2e-3};
  cylinder.along_z = true;
  Engine3 engine(c, clear, {cylinder});
  long contacts = 0, z_walls = 0;
  EXPECT_LT(worst_against_brute_force(engine, &walls, 800, contacts, z_walls), 1e-12);
  EXPECT_GT(contacts, 50);
  // Grains did cross the periodic sides (wrapped at the rebuilds).
  const GrainState s = engine.state();
  int wrapped = 0;
  for (std::size_t i = 0; i < s.size(); ++i) wrapped += std::abs(s.z[i] - clear.z[i]) > box / 2;
  EXPECT_GT(wrapped, 0);
}

// Spheres all at one z, at rest along it, in a periodic width, around a cylinder along z:
// the 2D engine's disks, step for step and bit for bit (dz = 0 adds exact zeros).
TEST(Engine3, AMonolayerOfSpheresIsBitwiseTheTwoDimensionalEngine) {
  EngineConfig c = sphere_config(2e-7, 1e-4);
  c.gravity = 10.0;
  const double box = 0.035;
  c.walls = container_walls(box + 1e-3);
  core::SplitMix64 rng(3);
  GrainState flat;
  while (flat.size() < 500) {
    const double x = 0.6e-3 + box * rng.uniform(), y = 0.6e-3 + box * rng.uniform();
    bool deep = std::hypot(x - box / 2, y - box / 2) < 2.5e-3 + 0.6e-3;
    for (std::size_t j = 0; j < flat.size() && !deep; ++j) deep = std::hypot(x - flat.x[j], y - flat.y[j]) < 1.14e-3;
    if (deep) continue;
    flat.x.push_back(x), flat.y.push_back(y);
    flat.vx.push_back(3.0 * (2 * rng.uniform() - 1)), flat.vy.push_back(3.0 * (2 * rng.uniform() - 1));
    flat.radius.push_back(0.5e-3 * (0.8 + 0.4 * rng.uniform()));
  }
  GrainState layer = flat;
  layer.z.assign(flat.size(), 2e-3);
  layer.vz.assign(flat.size(), 0.0);
  EngineConfig c3 = c;
  c3.period_z = 4e-3;
  KinematicDisk disk{box / 2, box / 2, 0.0, 0.0, 2.5e-3}, cylinder = disk;
  cylinder.z = 2e-3;
  cylinder.along_z = true;
  Engine two(c, flat, {disk});
  Engine3 three(c3, layer, {cylinder});
  long touched = 0;
  for (int step = 0; step < 2000; ++step) {
    two.set_disk_velocity(0, 0.5, -0.2);
    three.set_disk_velocity(0, 0.5, -0.2);
    two.step();
    three.step();
    ASSERT_EQ(two.disk_force(0).fx, three.disk_force(0).fx) << step;
    ASSERT_EQ(two.disk_force(0).fy, three.disk_force(0).fy) << step;
    ASSERT_EQ(three.disk_force(0).fz, 0.0) << step;
    touched += two.disk_force(0).contacts;
  }
  EXPECT_GT(touched, 100);
  const GrainState a = two.state(), b = three.state();
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.x[i], b.x[i]) << i;
    ASSERT_EQ(a.y[i], b.y[i]) << i;
    ASSERT_EQ(a.vx[i], b.vx[i]) << i;
    ASSERT_EQ(a.vy[i], b.vy[i]) << i;
    ASSERT_EQ(b.z[i], 2e-3) << i;
  }
}

bool bitwise_equal(const GrainState& a, const GrainState& b) {
  for (auto [p, q] : {std::pair{&a.x, &b.x}, {&a.y, &b.y}, {&a.z, &b.z}, {&a.vx, &b.vx}, {&a.vy, &b.vy}, {&a.vz, &b.vz}})
    if (*p != *q) return false;
  return true;
}

TEST(Engine3, ThreadsAndTheScalarPathGiveBitwiseTheSameState) {
  EngineConfig c = sphere_config(2e-7, 1e-4);
  c.gravity = 10.0;
  const double box = 0.025;
  c.period_z = box;
  c.walls = {{PlaneWall::Axis::y, 0.0, true}, {PlaneWall::Axis::x, 0.0, true}, {PlaneWall::Axis::x, box + 1.2e-3, false}};
  GrainState g = random_spheres(4500, box, 2e-3, 17, 2.0, true);
  for (std::size_t i = 0; i < g.size(); ++i) g.x[i] += 0.6e-3, g.y[i] += 0.6e-3;
  KinematicDisk sphere{box / 2 + 0.6e-3, box / 2 + 0.6e-3, 0.5, 0.0, 2e-3};
  sphere.z = box / 2;
  EngineConfig two = c, scalar = c;
  two.threads = 2;
  scalar.vectorised = false;
  Engine3 a(c, g, {sphere}), b(two, g, {sphere}), s(scalar, g, {sphere});
  ASSERT_EQ(b.config().threads, 2);
  for (int step = 0; step < 300; ++step) {
    a.step(), b.step(), s.step();
    ASSERT_EQ(a.disk_force(0).fz, b.disk_force(0).fz) << step;
    ASSERT_EQ(a.disk_force(0).fz, s.disk_force(0).fz) << step;
  }
  EXPECT_TRUE(bitwise_equal(a.state(), b.state()));
  EXPECT_TRUE(bitwise_equal(a.state(), s.state()));
  EXPECT_GT(a.neighbour_rebuilds(), 2);
}

TEST(Engine3, RefusesStatesAndBoxesOfTheWrongDimension) {
  const auto named = [](auto make, const std::string& name) {
    try {
      make();
      ADD_FAILURE() << "accepted: " << name;
    } catch (const core::InvalidParameter& e) {
      EXPECT_EQ(e.parameter(), name);
    }
  };
  const EngineConfig c = sphere_config(1e-7, 0.0);
  GrainState flat{{0.0}, {0.0}, {0.0}, {0.0}, {0.5e-3}};
  GrainState sphere = flat;
  sphere.z = sphere.vz = {0.0};
  named([&] { Engine3(c, flat); }, "grains");   // no z
  named([&] { Engine(c, sphere); }, "grains");  // a z in 2D
  EngineConfig periodic = c;
  periodic.period_z = 0.01;
  named([&] { Engine(periodic, flat); }, "period_z");
  periodic.period_x = 0.01;
  named([&] { Engine3(periodic, sphere); }, "period_z");  // two periodic axes
  EngineConfig wall = c;
  wall.walls = {{PlaneWall::Axis::z, 0.0, true}};
  named([&] { Engine(wall, flat); }, "walls");
  wall.period_z = 0.01;
  named([&] { Engine3(wall, sphere); }, "period_z");  // a wall across the periodic z
  KinematicDisk cylinder{0.0, 0.01, 0.0, 0.0, 1e-3};
  cylinder.along_z = true;
  named([&] { Engine(c, flat, {cylinder}); }, "disks");
  sphere.z = {std::nan("")};
  named([&] { Engine3(c, sphere); }, "grains");
}

}  // namespace
