#include "addedmass/model/program.hpp"

#include "addedmass/core/error.hpp"

namespace addedmass::model {

double program_speed(const MotionSpec& m, double t) { return m.program == Program::constant ? m.speed : m.ramp().speed(t); }

int program_phase(const MotionSpec& m, double t) { return m.program == Program::constant ? 0 : m.ramp().phase(t); }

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
