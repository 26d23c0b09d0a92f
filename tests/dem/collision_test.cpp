// The contact law and its calibration: the two-body ODE against Hertz's exact contact
// time, the engine's own binary collision against the ODE, a grain resting on the floor.
#include <gtest/gtest.h>

#include <cmath>

#include "addedmass/model/calibration.hpp"
#include "addedmass/dem/engine.hpp"
#include "addedmass/model/scene.hpp"
#include "addedmass/core/error.hpp"

namespace {
using namespace addedmass::dem;
using namespace addedmass::model;
namespace core = addedmass::core;
using addedmass::core::InvalidParameter;
using addedmass::core::NoSolution;

TEST(Calibration, UndampedCollisionIsElasticWithHertzContactTime) {
  for (auto rule : {EndOfContact::clamped, EndOfContact::overlap}) {
    const Collision c = collide_dimensionless(0.0, rule);
    EXPECT_NEAR(c.restitution, 1.0, 1e-10);
    // zeta'' = -zeta^(3/2): zeta_max = (5/4)^(2/5) and
    // t_c = 2 zeta_max (2/5) B(2/5, 1/2) = 2 (5/4)^(2/5) (2/5) sqrt(pi) Gamma(2/5) / Gamma(9/10) = 3.2181 t*.
    const double exact = 2.0 * std::pow(1.25, 0.4) * 0.4 * std::sqrt(M_PI) * std::tgamma(0.4) / std::tgamma(0.9);
    EXPECT_NEAR(c.contact_time, exact, 1e-9);
  }
}

TEST(Calibration, CalibratedDampingGivesTheTargetRestitution) {
  const Derived d = derive(Scene{});
  for (auto rule : {EndOfContact::clamped, EndOfContact::overlap}) {
    for (double e : {0.05, 0.5, 0.9, 0.99}) {
      const Calibration cal = calibrate_damping(e, 1.0, d.effective_mass, d.stiffness, rule);
      EXPECT_NEAR(collide(cal.lambda, 1.0, d.effective_mass, d.stiffness, rule).restitution, e, 1e-9) << e;
    }
  }
}

TEST(Calibration, RestitutionRisesWithSpeedAtFixedDamping) {
  const Derived d = derive(Scene{});
  double previous = 0.0;
  for (double v : {0.01, 0.1, 1.0, 10.0}) {
    const double e = collide(d.damping, v, d.effective_mass, d.stiffness, EndOfContact::clamped).restitution;
    EXPECT_GT(e, previous);
    previous = e;
  }
  // A grain on a wall (m_eff = m) keeps more of its speed than two grains (m / 2).
  EXPECT_GT(collide(d.damping, 1.0, d.grain_mass, d.stiffness, EndOfContact::clamped).restitution, 0.5);
}

TEST(Calibration, ClampingTheForceRaisesTheRestitutionAtEqualDamping) {
  // The overlap rule lets the damping pull at the end of contact: more is lost.
  for (double beta : {0.1, 0.5, 1.0})
    EXPECT_GT(collide_dimensionless(beta, EndOfContact::clamped).restitution,
              collide_dimensionless(beta, EndOfContact::overlap).restitution);
}

TEST(Calibration, RejectsImpossibleTargets) {
  for (double e : {0.0, -0.5, 1.5, std::nan("")})
    EXPECT_THROW(calibrate_damping(e, 1.0, 1e-6, 1e7, EndOfContact::clamped), addedmass::core::InvalidParameter) << e;
  EXPECT_THROW(calibrate_damping(0.5, 0.0, 1e-6, 1e7, EndOfContact::clamped), addedmass::core::InvalidParameter);
}

// The engine's own head-on collision (dem::collide_in_engine) of two grains of the paper's
// size and mass, with damping lambda, at a step of the contact time over step_factor.
addedmass::dem::EngineCollision engine_collision(double lambda, double speed, double step_factor, EndOfContact rule) {
  const Derived d = derive(Scene{});
  const NormalContact contact{HertzElastic{d.stiffness}, ViscousDamping{lambda}, rule};
  const double dt = hertz_contact_time(d.effective_mass, d.stiffness, speed) / step_factor;
  return collide_in_engine(1e-3, d.grain_mass, contact, speed, dt, 1e-4);
}

// The largest relative error of the energy along an undamped collision through the engine:
// kinetic energy at the whole step (the mean of the half-step velocities) plus the elastic
// energy (2/5) k z^(5/2).
double worst_energy_error(double speed, double step_factor) {
  const Derived d = derive(Scene{});
  const double r = 0.5e-3;
  EngineConfig c;
  c.grain_mass = d.grain_mass;
  c.contact = NormalContact{HertzElastic{d.stiffness}, ViscousDamping{0.0}, EndOfContact::clamped};
  c.gravity = 0.0;
  c.skin = 2e-4;
  c.max_overlap = 1e-4;
  c.time_step = hertz_contact_time(d.effective_mass, d.stiffness, speed) / step_factor;
  Engine engine(c, GrainState{{-r - 1e-9, r + 1e-9}, {0.0, 0.0}, {0.5 * speed, -0.5 * speed}, {0.0, 0.0}, {r, r}});
  const double e0 = engine.kinetic_energy();
  double worst = 0.0;
  for (long i = 0; i < 1'000'000; ++i) {
    const GrainState before = engine.state();
    engine.step();
    const GrainState s = engine.state();
    const double z = std::max(0.0, 2 * r - (before.x[1] - before.x[0]));
    double kinetic = 0.0;
    for (int k = 0; k < 2; ++k) {
      const double u = 0.5 * (before.vx[k] + s.vx[k]);
      kinetic += 0.5 * d.grain_mass * u * u;
    }
    worst = std::max(worst, std::abs(kinetic + 0.4 * d.stiffness * z * z * std::sqrt(z) - e0) / e0);
    if (s.vx[1] > s.vx[0] && s.x[1] - s.x[0] >= 2 * r) break;
  }
  return worst;
}

TEST(EngineCollision, RestitutionMatchesTheOdeForBothRulesAndSeveralSpeeds) {
  const Derived d = derive(Scene{});
  for (auto rule : {EndOfContact::clamped, EndOfContact::overlap}) {
    const Calibration cal = calibrate_damping(0.5, 1.0, d.effective_mass, d.stiffness, rule);
    for (double v : {0.1, 1.0, 3.0}) {
      const double ode = collide(cal.lambda, v, d.effective_mass, d.stiffness, rule).restitution;
      const auto e = engine_collision(cal.lambda, v, 200.0, rule);
      // Leapfrog sees the damping at half-step velocities: an O(dt) error, ~0.2% here.
      EXPECT_NEAR(e.restitution, ode, 3e-3) << "rule " << static_cast<int>(rule) << " v " << v;
      EXPECT_NEAR(e.contact_time / collide(cal.lambda, v, d.effective_mass, d.stiffness, rule).contact_time, 1.0, 0.02);
    }
  }
}

TEST(EngineCollision, RestitutionErrorShrinksWithTheStep) {
  const Derived d = derive(Scene{});
  const double ode = 0.5;
  const double coarse = std::abs(engine_collision(d.damping, 1.0, 50.0, EndOfContact::clamped).restitution - ode);
  const double fine = std::abs(engine_collision(d.damping, 1.0, 400.0, EndOfContact::clamped).restitution - ode);
  EXPECT_LT(fine, coarse / 4.0);  // first order or better: 8x smaller step, >= 4x smaller error
}

TEST(EngineCollision, EnergyIsConservedWithoutDamping) {
  EXPECT_NEAR(engine_collision(0.0, 1.0, 200.0, EndOfContact::clamped).restitution, 1.0, 1e-6);
  EXPECT_LT(worst_energy_error(1.0, 200.0), 1e-3);  // leapfrog: bounded, O(dt^2) energy error
}

TEST(Engine, GrainRestsOnTheFloorAtTheStaticOverlap) {
  Scene scene;
  const Derived d = derive(scene);
  const double r = 0.5e-3;
  GrainState g{{0.01}, {r}, {0.0}, {0.0}, {r}};
  EngineConfig c;
  c.grain_mass = d.grain_mass;
  c.contact = NormalContact{HertzElastic{d.stiffness}, ViscousDamping{d.damping}, EndOfContact::clamped};
  c.gravity = 10.0;
  c.walls = container_walls(0.02);
  c.skin = 2e-4;
  c.max_overlap = 1e-4;
  c.time_step = d.contact_time / 50.0;
  Engine engine(c, g);
  engine.run(200000);
  const double overlap = r - engine.state().y[0];
  const double expected = std::pow(d.grain_mass * 10.0 / d.stiffness, 2.0 / 3.0);  // k z^(3/2) = m g
  EXPECT_NEAR(overlap / expected, 1.0, 1e-6);
}

}  // namespace
