// The motion programs: each U(t) against its formula written here, its dU/dt against a
// difference of U, its phases, and the one march that integrates it to the run's end.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "addedmass/core/error.hpp"
#include "addedmass/model/program.hpp"
#include "addedmass/model/scene.hpp"

namespace {
namespace model = addedmass::model;

model::MotionSpec sine(double u0, double a, double f, double ts) {
  model::MotionSpec m;
  m.program = model::Program::sine;
  m.speed = u0;
  m.amplitude = a;
  m.frequency = f;
  m.sine_start = ts;
  return m;
}

TEST(Program, TheSineIsSteadyThenFollowsItsFormula) {
  const model::MotionSpec m = sine(1.0, 0.3, 50.0, 0.02);
  for (double t : {0.0, 0.01, 0.02}) {
    EXPECT_EQ(model::program_speed(m, t), 1.0) << t;
    EXPECT_EQ(model::program_phase(m, t), 0) << t;
    EXPECT_EQ(model::program_acceleration(m, t), 0.0) << t;
  }
  for (double t : {0.0201, 0.025, 0.031, 0.0777}) {
    EXPECT_NEAR(model::program_speed(m, t), 1.0 + 0.3 * std::sin(2 * std::numbers::pi * 50.0 * (t - 0.02)), 1e-15) << t;
    EXPECT_EQ(model::program_phase(m, t), 1) << t;
    const double h = 1e-7;
    const double difference = (model::program_speed(m, t + h) - model::program_speed(m, t - h)) / (2 * h);
    EXPECT_NEAR(model::program_acceleration(m, t), difference, 1e-5 * 2 * std::numbers::pi * 50.0 * 0.3) << t;
  }
  EXPECT_EQ(model::top_speed(m), 1.3);
  EXPECT_EQ(model::steady_start(m).speed, 1.0);
  EXPECT_EQ(model::steady_start(m).end_time, 0.02);
}

// The table: linear between its rows (written out here), steady before the first change and
// after the last, its dU/dt a difference of U, its breaks its rows.
TEST(Program, TheTableIsLinearBetweenItsRows) {
  model::MotionSpec m;
  m.program = model::Program::table;
  m.table_time = {0.0, 0.01, 0.012, 0.03, 0.034, 0.05};
  m.table_speed = {1.0, 1.0, 1.5, 1.5, 2.0, 2.0};
  const auto by_hand = [](double t) {
    if (t <= 0.01) return 1.0;
    if (t <= 0.012) return 1.0 + 0.5 * (t - 0.01) / 0.002;
    if (t <= 0.03) return 1.5;
    if (t <= 0.034) return 1.5 + 0.5 * (t - 0.03) / 0.004;
    return 2.0;
  };
  for (double t = 0.0; t < 0.07; t += 0.000371) {
    EXPECT_NEAR(model::program_speed(m, t), by_hand(t), 1e-14) << t;
    const double h = 1e-8;
    if (std::abs(t - 0.01) > h && std::abs(t - 0.012) > h && std::abs(t - 0.03) > h && std::abs(t - 0.034) > h) {
      EXPECT_NEAR(model::program_acceleration(m, t), (by_hand(t + h) - by_hand(t - h)) / (2 * h), 1e-4) << t;
    }
    EXPECT_EQ(model::program_phase(m, t), t <= 0.01 ? 0 : t < 0.034 ? 1 : 2) << t;
  }
  EXPECT_EQ(model::steady_start(m).speed, 1.0);
  EXPECT_EQ(model::steady_start(m).end_time, 0.01);
  EXPECT_EQ(model::final_speed(m), 2.0);
  EXPECT_EQ(model::top_speed(m), 2.0);
  EXPECT_EQ(model::program_breaks(m), m.table_time);
  EXPECT_EQ(model::program_jump(m).size, 0.0);
  EXPECT_FALSE(model::program_rate_varies(m));
  EXPECT_EQ(model::change_end_time(m), 0.034);
}

// Where phase 2 begins: the first time program_phase says 2, for each program that has one.
TEST(Program, TheChangeEndsWherePhaseTwoBegins) {
  model::MotionSpec ramp;
  ramp.program = model::Program::ramp;
  ramp.acceleration = 250.0;
  ramp.ramp_start = 0.02;
  EXPECT_DOUBLE_EQ(model::change_end_time(ramp), 0.02 + (ramp.final_speed - ramp.initial_speed) / 250.0);
  model::MotionSpec step = ramp;
  step.program = model::Program::step;
  EXPECT_EQ(model::change_end_time(step), 0.02);
  for (const model::MotionSpec& m : {ramp, step}) {
    const double end = model::change_end_time(m);
    EXPECT_NE(model::program_phase(m, end - 1e-9), 2);
    EXPECT_EQ(model::program_phase(m, end + 1e-9), 2);
  }
  model::MotionSpec steady;
  EXPECT_TRUE(std::isinf(model::change_end_time(steady)));
}

TEST(Program, TheStepJumpsAtItsTimeAndHasNoRampPhase) {
  model::MotionSpec m;
  m.program = model::Program::step;
  m.initial_speed = 1.0;
  m.final_speed = 2.0;
  m.ramp_start = 0.01;
  EXPECT_EQ(model::program_speed(m, 0.01), 1.0);
  EXPECT_EQ(model::program_speed(m, std::nextafter(0.01, 1.0)), 2.0);
  EXPECT_EQ(model::program_phase(m, 0.005), 0);
  EXPECT_EQ(model::program_phase(m, 0.015), 2);
  EXPECT_EQ(model::program_acceleration(m, 0.015), 0.0);
  EXPECT_EQ(model::top_speed(m), 2.0);
}

TEST(Program, ADeceleratingRampSlowsAtMinusGamma) {
  model::MotionSpec m;
  m.program = model::Program::ramp;
  m.initial_speed = 2.0;
  m.final_speed = 1.0;
  m.acceleration = 100.0;
  m.ramp_start = 0.01;
  EXPECT_EQ(model::program_acceleration(m, 0.012), -100.0);
  EXPECT_NEAR(model::program_speed(m, 0.012), 1.8, 1e-14);
  EXPECT_EQ(model::program_speed(m, 0.03), 1.0);
  EXPECT_EQ(model::top_speed(m), 2.0);
}

// The march moves the intruder by dt U(t_n + dt/2): its travel over a whole number of the
// sine's periods is U_0 times their length (the sine's midpoint sum vanishes over a period
// to rounding), and its steps are those the run takes.
TEST(Program, TheMarchOfASineTravelsItsMeanSpeedOverWholePeriods) {
  model::Scene s;
  s.motion = sine(1.0, 0.5, 100.0, 0.0);
  s.container.length = 1.0;
  s.intruder.x0 = 0.1;
  s.motion.end = 0.5;
  const double dt = 1e-5;  // 1000 steps a period
  model::ProgramMarch march = model::march_of(s, s.intruder.x0, dt);
  double x = s.intruder.x0;
  for (long n = 0; n < 30'000; ++n) x = march.next().position;
  const model::ProgramStep next = march.next();
  EXPECT_NEAR(next.position - s.intruder.x0, 1.0 * 30'000 * dt, 1e-12);
  EXPECT_EQ(model::steps_to_end(s, s.intruder.x0, dt), static_cast<long>(std::ceil((0.5 - 0.1) / dt - 1e-9)));
  (void)x;
}

model::Scene parsed(const std::string& motion) {
  return model::parse_scene("[motion]\n" + motion, "test.toml");
}

TEST(Program, SceneFilesTakeTheSineAndTheStepAndRefuseWhatCannotRun) {
  const model::Scene s = parsed("program = \"sine\"\nspeed = 1.0\namplitude = 0.4\nfrequency = 80\nsine_start = 0.01\n");
  EXPECT_EQ(s.motion.program, model::Program::sine);
  EXPECT_EQ(s.motion.amplitude, 0.4);
  EXPECT_EQ(s.motion.frequency, 80.0);
  EXPECT_EQ(s.motion.sine_start, 0.01);
  // Written back and read again, the same scene.
  const model::Scene again = model::parse_scene(model::format_scene(s), "again.toml");
  EXPECT_EQ(model::format_scene(again, model::SceneText::key), model::format_scene(s, model::SceneText::key));
  EXPECT_EQ(parsed("program = \"step\"\ninitial_speed = 1.0\nfinal_speed = 2.0\nramp_start = 0.01\n").motion.program, model::Program::step);
  const auto refused = [](const std::string& text, const std::string& key) {
    try {
      parsed(text).validate();
      ADD_FAILURE() << "accepted: " << text;
    } catch (const addedmass::core::InvalidParameter& e) {
      EXPECT_EQ(e.parameter(), "test.toml: " + key) << e.what();  // the file, then the key
    }
  };
  refused("program = \"sine\"\nspeed = 1.0\namplitude = 1.0\nfrequency = 80\n", "motion.amplitude");
  refused("program = \"sine\"\nspeed = 1.0\namplitude = 0.2\n", "motion.frequency");
  refused("program = \"step\"\ninitial_speed = 1.0\nfinal_speed = 0.0\n", "motion.final_speed");
  refused("program = \"wobble\"\n", "motion.program");
}

// A scene of another program keeps the key text it had: the sine's keys are written only
// for a sine, so no cached run of a constant or ramp program changes its key.
TEST(Program, TheSinesKeysAreWrittenOnlyForASine) {
  const model::Scene ramp = parsed("program = \"ramp\"\n");
  const std::string text = model::format_scene(ramp, model::SceneText::key);
  for (const char* key : {"amplitude", "frequency", "sine_start"}) EXPECT_EQ(text.find(key), std::string::npos) << key;
}

}  // namespace
