// The contact law against statements written out here, never taken from the code under
// test: f = k z^(3/2) + lambda dz/dt (Sec. II of the paper, with the dissipative sign of
// dem/contact.hpp), k = E sqrt(d) / 2, the calibrated lambda checked by a Runge-Kutta
// integration of the two-body collision written in this file, and the overlaps of a grain
// with the floor, the side walls and the intruder measured from the geometry by hand.
// A planted fault in the law (a doubled damping term, a wrong power, a wrong sign) or in
// the contact geometry fails here whatever the calibration and the engine agree on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "addedmass/core/error.hpp"
#include "addedmass/model/calibration.hpp"
#include "addedmass/dem/engine.hpp"
#include "addedmass/model/scene.hpp"

namespace {
using namespace addedmass::dem;
using namespace addedmass::model;

// The paper's law, its plainest form: elastic k z^(3/2), damping lambda dz/dt, no
// attraction (the clamped rule).
double hertz_with_damping(double k, double lambda, double z, double rate) { return k * std::pow(z, 1.5) + lambda * rate; }
double clamped(double f) { return f > 0.0 ? f : 0.0; }

TEST(Law, IsHertzElasticityPlusViscousDampingWrittenOut) {
  const double k = 1.3e7, lambda = 0.021;
  for (double z : {1e-10, 3e-8, 1e-6, 2.5e-5, 1e-4}) {
    for (double rate : {-0.4, -1e-3, 0.0, 2e-3, 0.7}) {
      const double expected = hertz_with_damping(k, lambda, z, rate);
      const NormalContact overlap{HertzElastic{k}, ViscousDamping{lambda}, EndOfContact::overlap};
      const NormalContact clamp{HertzElastic{k}, ViscousDamping{lambda}, EndOfContact::clamped};
      const double tolerance = 1e-14 * (k * std::pow(z, 1.5) + lambda * std::abs(rate));
      EXPECT_NEAR(overlap.force(z, rate), expected, tolerance) << "z " << z << " rate " << rate;
      EXPECT_NEAR(clamp.force(z, rate), clamped(expected), tolerance) << "z " << z << " rate " << rate;
    }
  }
}

TEST(Law, StiffnessIsHalfTheYoungsModulusTimesTheRootOfTheDiameter) {
  EXPECT_DOUBLE_EQ(hertz_stiffness(1e9, 1e-3), 1e9 * std::sqrt(1e-3) / 2.0);
  const Scene scene;  // the paper's grains: E = 1 GPa, d = 1 mm
  EXPECT_DOUBLE_EQ(derive(scene).stiffness, 1e9 * std::sqrt(1e-3) / 2.0);
  EXPECT_DOUBLE_EQ(derive(scene).effective_mass, derive(scene).grain_mass / 2.0);
}

// e_n of a head-on collision, m_eff z'' = -f(z, z'), z(0) = 0, z'(0) = v0, by classical
// fourth-order Runge-Kutta, 4,000 steps per time unit (m_eff / k)^(2/5) v0^(-1/5) (the
// contact lasts ~3.2 of them); the contact ends where z returns to 0 or, clamped, where f
// would turn attractive while the bodies part.
double restitution_by_runge_kutta(double lambda, double v0, double m_eff, double k, bool clamp) {
  const auto accel = [&](double z, double v) {
    const double f = hertz_with_damping(k, lambda, std::max(z, 0.0), v);
    return -(clamp ? clamped(f) : f) / m_eff;
  };
  const double h = std::pow(m_eff * m_eff / (k * k * v0), 0.2) / 4000.0;
  double z = 0.0, v = v0;
  for (long i = 0; i < 100'000'000; ++i) {
    const double k1z = v, k1v = accel(z, v);
    const double k2z = v + 0.5 * h * k1v, k2v = accel(z + 0.5 * h * k1z, v + 0.5 * h * k1v);
    const double k3z = v + 0.5 * h * k2v, k3v = accel(z + 0.5 * h * k2z, v + 0.5 * h * k2v);
    const double k4z = v + h * k3v, k4v = accel(z + h * k3z, v + h * k3v);
    z += h / 6.0 * (k1z + 2 * k2z + 2 * k3z + k4z);
    v += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (v < 0.0 && (z <= 0.0 || (clamp && hertz_with_damping(k, lambda, z, v) <= 0.0))) return -v / v0;
  }
  return NAN;
}

TEST(Law, CalibratedDampingGivesTheTargetRestitutionInACollisionIntegratedHere) {
  const Scene scene;  // e_n = 0.5 at 1 m/s between two grains, the clamped rule
  const Derived d = derive(scene);
  const double e = restitution_by_runge_kutta(d.damping, scene.grains.restitution_speed, d.effective_mass, d.stiffness, true);
  EXPECT_NEAR(e, scene.grains.restitution, 1e-4);
  for (double target : {0.2}) {
    const Calibration c = calibrate_damping(target, 1.0, d.effective_mass, d.stiffness, EndOfContact::overlap);
    EXPECT_NEAR(restitution_by_runge_kutta(c.lambda, 1.0, d.effective_mass, d.stiffness, false), target, 1e-4) << target;
  }
}

// The engine's e_n for two grains meeting head on at `speed`, with the damping given: its
// own collision experiment (dem::collide_in_engine) at 1,000 steps a contact.
double engine_restitution(double lambda, double speed) {
  const Derived d = derive(Scene{});
  const NormalContact contact{HertzElastic{d.stiffness}, ViscousDamping{lambda}, EndOfContact::clamped};
  const double dt = hertz_contact_time(d.effective_mass, d.stiffness, speed) / 1000.0;
  return collide_in_engine(1e-3, d.grain_mass, contact, speed, dt, 1e-4).restitution;
}

TEST(Law, TheEnginesCollisionDissipatesAsTheLawWrittenHereDoes) {
  const Derived d = derive(Scene{});
  for (double speed : {0.3, 1.0, 3.0}) {
    const double expected = restitution_by_runge_kutta(d.damping, speed, d.effective_mass, d.stiffness, true);
    // Leapfrog takes the damping at half-step velocities: an O(dt) error, ~5e-4 at 1,000 steps a contact.
    EXPECT_NEAR(engine_restitution(d.damping, speed), expected, 2e-3) << speed;
  }
}

// One step from a grain touching a body: the change of its velocity is dt (f / m + gravity)
// with f the law at the overlap and rate computed here from the geometry.
struct OneStep {
  EngineConfig config;
  double k, lambda, m, dt;
};
OneStep one_step(double gravity, std::vector<PlaneWall> walls) {
  const Derived d = derive(Scene{});
  OneStep s;
  s.k = d.stiffness;
  s.lambda = d.damping;
  s.m = d.grain_mass;
  s.dt = 1e-8;
  s.config.grain_mass = s.m;
  s.config.contact = NormalContact{HertzElastic{s.k}, ViscousDamping{s.lambda}, EndOfContact::clamped};
  s.config.gravity = gravity;
  s.config.walls = std::move(walls);
  s.config.skin = 1e-4;
  s.config.max_overlap = 1e-3;
  s.config.time_step = s.dt;
  return s;
}

TEST(Law, TheFloorAndTheSideWallsPushByTheOverlapMeasuredByHand) {
  const double length = 0.02, r = 0.45e-3, z = 3e-6, w = 0.2;
  const OneStep s = one_step(10.0, container_walls(length));
  const double f = hertz_with_damping(s.k, s.lambda, z, w);
  // On the floor y = 0, sinking at w: overlap r - y.
  {
    Engine engine(s.config, GrainState{{0.01}, {r - z}, {0.0}, {-w}, {r}});
    engine.step();
    EXPECT_NEAR(engine.state().vy[0], -w + s.dt * (f / s.m - 10.0), 1e-12 * w);
    EXPECT_NEAR(engine.state().vx[0], 0.0, 1e-15);
  }
  // Against x = 0 moving left, and against x = L moving right: overlaps r - x and x + r - L.
  {
    Engine engine(s.config, GrainState{{r - z, length - r + z}, {0.01, 0.01}, {-w, w}, {0.0, 0.0}, {r, r}});
    engine.step();
    EXPECT_NEAR(engine.state().vx[0], -w + s.dt * f / s.m, 1e-12 * w);
    EXPECT_NEAR(engine.state().vx[1], w - s.dt * f / s.m, 1e-12 * w);
  }
  // Clear of every wall by a nanometre: free fall only.
  {
    Engine engine(s.config, GrainState{{0.01}, {r + 1e-9}, {0.0}, {-w}, {r}});
    engine.step();
    EXPECT_DOUBLE_EQ(engine.state().vy[0], -w - s.dt * 10.0);
  }
}

TEST(Law, TheIntruderPushesByTheOverlapMeasuredByHandAndFeelsTheReaction) {
  const OneStep s = one_step(0.0, {});
  const double big = 7.5e-3, r = 0.5e-3, z = 4e-6, u = 1.5;
  // A grain at rest at 30 degrees from the intruder's path, overlapping it by z; the
  // intruder moves along +x at u, so the overlap grows at u cos(30 degrees).
  const double angle = M_PI / 6.0, distance = big + r - z;
  const double nx = std::cos(angle), ny = std::sin(angle);
  const KinematicDisk intruder{0.05, 0.03, u, 0.0, big};
  Engine engine(s.config, GrainState{{0.05 + distance * nx}, {0.03 + distance * ny}, {0.0}, {0.0}, {r}}, {intruder});
  engine.step();
  const double f = hertz_with_damping(s.k, s.lambda, z, u * nx);
  EXPECT_NEAR(engine.state().vx[0], s.dt * f * nx / s.m, 1e-9 * s.dt * f / s.m);
  EXPECT_NEAR(engine.state().vy[0], s.dt * f * ny / s.m, 1e-9 * s.dt * f / s.m);
  EXPECT_NEAR(engine.disk_force(0).fx, -f * nx, 1e-9 * f);
  EXPECT_NEAR(engine.disk_force(0).fy, -f * ny, 1e-9 * f);
  EXPECT_EQ(engine.disk_force(0).contacts, 1);
  // Moved on by dt u, as a kinematic body.
  EXPECT_DOUBLE_EQ(engine.disk(0).x, 0.05 + s.dt * u);
}

TEST(Law, TwoGrainsPushEachOtherByTheOverlapOfTheirRadii) {
  const OneStep s = one_step(0.0, {});
  const double ri = 0.45e-3, rj = 0.55e-3, z = 2e-6, w = 0.1;
  // Along the diagonal, closing at w.
  const double c = std::sqrt(0.5), distance = ri + rj - z;
  Engine engine(s.config, GrainState{{0.01, 0.01 + distance * c}, {0.01, 0.01 + distance * c}, {0.5 * w * c, -0.5 * w * c},
                                     {0.5 * w * c, -0.5 * w * c}, {ri, rj}});
  engine.step();
  const double f = hertz_with_damping(s.k, s.lambda, z, w);
  const GrainState after = engine.state();
  EXPECT_NEAR(after.vx[0], 0.5 * w * c - s.dt * f * c / s.m, 1e-9 * s.dt * f / s.m);
  EXPECT_NEAR(after.vy[1], -0.5 * w * c + s.dt * f * c / s.m, 1e-9 * s.dt * f / s.m);
}

}  // namespace

namespace {

TEST(Engine, TakesAtMostItsLimitOfBodiesAndRefusesMoreByName) {
  const OneStep s = one_step(10.0, container_walls(0.2));
  const std::size_t room = Engine::kMaxBodies - s.config.walls.size();
  std::vector<KinematicDisk> disks;
  for (std::size_t k = 0; k < room; ++k) disks.push_back({0.005 + 0.006 * static_cast<double>(k), 0.1, 0.0, 0.0, 2e-3});
  const GrainState one{{0.19}, {0.05}, {0.0}, {0.0}, {0.5e-3}};
  Engine engine(s.config, one, disks);
  engine.step();
  EXPECT_EQ(engine.disk_count(), room);
  disks.push_back({0.19, 0.15, 0.0, 0.0, 2e-3});
  try {
    Engine too_many(s.config, one, disks);
    ADD_FAILURE() << "a body past the limit was taken";
  } catch (const addedmass::core::InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("disks"), std::string::npos) << e.what();
  }
}

}  // namespace
