#include "addedmass/model/program.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "addedmass/core/error.hpp"

namespace addedmass::model {

namespace {
double sine_phase(const MotionSpec& m, double t) { return 2.0 * std::numbers::pi * m.frequency * (t - m.sine_start); }
}  // namespace

double program_speed(const MotionSpec& m, double t) {
  switch (m.program) {
    case Program::constant: return m.speed;
    case Program::ramp: return m.ramp().speed(t);
    case Program::step: return t <= m.ramp_start ? m.initial_speed : m.final_speed;
    case Program::sine: return t <= m.sine_start ? m.speed : m.speed + m.amplitude * std::sin(sine_phase(m, t));
  }
  return m.speed;
}

int program_phase(const MotionSpec& m, double t) {
  switch (m.program) {
    case Program::constant: return 0;
    case Program::ramp: return m.ramp().phase(t);
    case Program::step: return t <= m.ramp_start ? 0 : 2;
    case Program::sine: return t <= m.sine_start ? 0 : 1;
  }
  return 0;
}

double program_acceleration(const MotionSpec& m, double t) {
  switch (m.program) {
    case Program::ramp: return m.ramp().signed_acceleration(t);
    case Program::sine:
      return t <= m.sine_start ? 0.0 : 2.0 * std::numbers::pi * m.frequency * m.amplitude * std::cos(sine_phase(m, t));
    default: return 0.0;
  }
}

SteadyStart steady_start(const MotionSpec& m) {
  switch (m.program) {
    case Program::constant: return {m.speed, std::numeric_limits<double>::infinity()};
    case Program::ramp:
    case Program::step: return {m.initial_speed, m.ramp_start};
    case Program::sine: return {m.speed, m.sine_start};
  }
  return {m.speed, 0.0};
}

double top_speed(const MotionSpec& m) {
  switch (m.program) {
    case Program::constant: return m.speed;
    case Program::ramp:
    case Program::step: return std::max(m.initial_speed, m.final_speed);
    case Program::sine: return m.speed + m.amplitude;
  }
  return m.speed;
}

ProgramStep ProgramMarch::next() {
  const double t = static_cast<double>(n_) * dt_, midpoint = t + 0.5 * dt_;
  const ProgramStep step{n_, t, x_, program_speed(motion_, midpoint), program_phase(motion_, midpoint)};
  if (!(step.speed > 0.0)) throw core::InvalidParameter("motion", "the intruder stops before the run's end: the run would not end");
  x_ += dt_ * step.speed;  // as the engine moves the disk
  ++n_;
  return step;
}

ProgramMarch march_of(const Scene& scene, double x0, double time_step) {
  return ProgramMarch(scene.motion, scene.motion.end * scene.container.length, time_step, 0, x0);
}

long steps_to_end(const Scene& scene, double x0, double time_step) {
  ProgramMarch march = march_of(scene, x0, time_step);
  long n = 0;
  for (; !march.done(); ++n) march.next();
  return n;
}

long planned_steps(const Scene& scene) { return steps_to_end(scene, scene.intruder.x0, derive(scene).time_step); }

double travel_time(const Scene& scene, double x0, double dt) { return static_cast<double>(steps_to_end(scene, x0, dt)) * dt; }

}  // namespace addedmass::model
