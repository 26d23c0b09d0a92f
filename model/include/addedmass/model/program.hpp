#pragma once
// The intruder's motion program (scene [motion]) and the one march that integrates it to
// the run's end.
#include <vector>

#include "addedmass/model/scene.hpp"

namespace addedmass::model {

// The intruder's speed at time t after the start of motion.
double program_speed(const MotionSpec& motion, double t);
// Which phase of the program the time t is in: 0 before anything changes (all of a constant
// program), 1 while U changes (the ramp, the sine, a table between its first change and its
// last), 2 after a ramp, a step or a table's last change. A step belongs
// to the phase of its midpoint, where its speed is taken; force blocks never span two phases.
int program_phase(const MotionSpec& motion, double t);
// The program's dU/dt at t [m/s^2] (0 where U is constant; a step's jump is not a rate).
double program_acceleration(const MotionSpec& motion, double t);
// The times where the program's dU/dt changes abruptly (a ramp's ends, a step, the sine's
// start, a table's rows), in order: between two of them dU/dt is constant (ramp, step) or smooth (sine).
std::vector<double> program_breaks(const MotionSpec& motion);
// A jump of U (the step program's): where and by how much [s, m/s]; its size 0 for none.
struct SpeedJump {
  double time = 0.0, size = 0.0;
};
SpeedJump program_jump(const MotionSpec& motion);
// Whether dU/dt varies between the breaks (the sine): a response to it is integrated in
// pieces no longer than a time step.
bool program_rate_varies(const MotionSpec& motion);
// The steady start every program has: its speed, and when it ends [s] (infinity for a
// constant program): where the field is sampled and the F_S before a change is measured.
struct SteadyStart {
  double speed, end_time;
};
SteadyStart steady_start(const MotionSpec& motion);
// When the program's last change of speed ends, where phase 2 begins (a ramp's end, a
// step, a table's last change) [s]; infinity for a program that has no phase 2.
double change_end_time(const MotionSpec& motion);
// The speed the program ends at, where it ends in a steady speed (ramp, step, table) [m/s];
// the steady start's for the others.
double final_speed(const MotionSpec& motion);
// The highest speed the program reaches [m/s]: what the contacts' stiffness must withstand.
double top_speed(const MotionSpec& motion);

// The intruder's march under its program, the one loop that the run, its plan
// (planned_steps), its progress estimate and the LAMMPS deck's step plan all follow: the
// step from t_n = n dt moves the intruder by dt U(t_n + dt / 2), belongs to the phase of
// that midpoint, and the run ends before the first step that starts at x >= end L.
struct ProgramStep {
  long index;       // n
  double time;      // t_n = n dt [s]
  double position;  // x at t_n [m]
  double speed;     // U(t_n + dt / 2) [m/s]
  int phase;        // program_phase at the midpoint
};
class ProgramMarch {
 public:
  ProgramMarch(const MotionSpec& motion, double end_x, double time_step, long first_step, double first_position)
      : motion_(motion), end_x_(end_x), dt_(time_step), n_(first_step), x_(first_position) {}
  bool done() const { return !(x_ < end_x_); }
  // The step at hand; then the march is at the next one. Throws InvalidParameter("motion")
  // where the intruder stands still or backs away before its end (the run would not end).
  ProgramStep next();

 private:
  const MotionSpec& motion_;
  double end_x_, dt_;
  long n_;
  double x_;
};
// A march over the whole of the scene's run from x0 (the bed's intruder position).
ProgramMarch march_of(const Scene& scene, double x0, double time_step);


// The steps the program takes from x0 to the run's end, and the time they take.
long steps_to_end(const Scene& scene, double x0, double time_step);
double travel_time(const Scene& scene, double x0, double time_step);
// The steps a run of the scene takes from its bed to its end (the intruder moved by the
// run's own arithmetic): for plans, before anything is run.
long planned_steps(const Scene& scene);

}  // namespace addedmass::model
