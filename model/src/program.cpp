#include "addedmass/model/program.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "addedmass/core/error.hpp"

namespace addedmass::model {

namespace {
double sine_phase(const MotionSpec& m, double t) { return 2.0 * std::numbers::pi * m.frequency * (t - m.sine_start); }

// The table's segment [t_k, t_k+1] that holds t (the first row's index for a time before
// it, the last but one's after): U and dU/dt on it.
std::size_t table_segment(const MotionSpec& m, double t) {
  const auto& times = m.table_time;
  const auto above = std::upper_bound(times.begin(), times.end(), t);
  const auto k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (above - times.begin()) - 1));
  return std::min(k, times.size() - 2);
}
double table_speed(const MotionSpec& m, double t) {
  const auto& tt = m.table_time;
  const auto& u = m.table_speed;
  if (t <= tt.front()) return u.front();
  if (t >= tt.back()) return u.back();
  const std::size_t k = table_segment(m, t);
  return u[k] + (u[k + 1] - u[k]) * (t - tt[k]) / (tt[k + 1] - tt[k]);
}
double table_rate(const MotionSpec& m, double t) {
  const auto& tt = m.table_time;
  if (!(t > tt.front() && t < tt.back())) return 0.0;
  const std::size_t k = table_segment(m, t);
  return (m.table_speed[k + 1] - m.table_speed[k]) / (tt[k + 1] - tt[k]);
}
// When the table's speed first changes, and when it last stops changing [s].
double table_first_change(const MotionSpec& m) {
  for (std::size_t k = 0; k + 1 < m.table_speed.size(); ++k)
    if (m.table_speed[k + 1] != m.table_speed[k]) return m.table_time[k];
  return m.table_time.back();
}
double table_last_change(const MotionSpec& m) {
  for (std::size_t k = m.table_speed.size() - 1; k > 0; --k)
    if (m.table_speed[k - 1] != m.table_speed[k]) return m.table_time[k];
  return m.table_time.front();
}
}  // namespace

double program_speed(const MotionSpec& m, double t) {
  switch (m.program) {
    case Program::constant: return m.speed;
    case Program::ramp: return m.ramp().speed(t);
    case Program::step: return t <= m.ramp_start ? m.initial_speed : m.final_speed;
    case Program::sine: return t <= m.sine_start ? m.speed : m.speed + m.amplitude * std::sin(sine_phase(m, t));
    case Program::table: return table_speed(m, t);
  }
  return m.speed;
}

int program_phase(const MotionSpec& m, double t) {
  switch (m.program) {
    case Program::constant: return 0;
    case Program::ramp: return m.ramp().phase(t);
    case Program::step: return t <= m.ramp_start ? 0 : 2;
    case Program::sine: return t <= m.sine_start ? 0 : 1;
    case Program::table: return t <= table_first_change(m) ? 0 : t < table_last_change(m) ? 1 : 2;
  }
  return 0;
}

double program_acceleration(const MotionSpec& m, double t) {
  switch (m.program) {
    case Program::ramp: return m.ramp().signed_acceleration(t);
    case Program::sine:
      return t <= m.sine_start ? 0.0 : 2.0 * std::numbers::pi * m.frequency * m.amplitude * std::cos(sine_phase(m, t));
    case Program::table: return table_rate(m, t);
    default: return 0.0;
  }
}

std::vector<double> program_breaks(const MotionSpec& m) {
  switch (m.program) {
    case Program::constant: return {};
    case Program::ramp: return {m.ramp_start, m.ramp_start + m.ramp_duration()};
    case Program::step: return {m.ramp_start};
    case Program::sine: return {m.sine_start};
    case Program::table: return m.table_time;
  }
  return {};
}

SpeedJump program_jump(const MotionSpec& m) {
  if (m.program == Program::step) return {m.ramp_start, m.final_speed - m.initial_speed};
  return {};
}

bool program_rate_varies(const MotionSpec& m) { return m.program == Program::sine; }

double change_end_time(const MotionSpec& m) {
  switch (m.program) {
    case Program::ramp: return m.ramp_start + m.ramp_duration();
    case Program::step: return m.ramp_start;
    case Program::table: return table_last_change(m);
    default: return std::numeric_limits<double>::infinity();
  }
}

double final_speed(const MotionSpec& m) {
  switch (m.program) {
    case Program::ramp:
    case Program::step: return m.final_speed;
    case Program::table: return m.table_speed.back();
    default: return steady_start(m).speed;
  }
}

SteadyStart steady_start(const MotionSpec& m) {
  switch (m.program) {
    case Program::constant: return {m.speed, std::numeric_limits<double>::infinity()};
    case Program::ramp:
    case Program::step: return {m.initial_speed, m.ramp_start};
    case Program::sine: return {m.speed, m.sine_start};
    case Program::table: return {m.table_speed.front(), table_first_change(m)};
  }
  return {m.speed, 0.0};
}

double top_speed(const MotionSpec& m) {
  switch (m.program) {
    case Program::constant: return m.speed;
    case Program::ramp:
    case Program::step: return std::max(m.initial_speed, m.final_speed);
    case Program::sine: return m.speed + m.amplitude;
    case Program::table: return *std::max_element(m.table_speed.begin(), m.table_speed.end());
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
