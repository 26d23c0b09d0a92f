#include <unistd.h>

#include <csignal>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "detail/run_parts.hpp"

namespace addedmass::dem::detail {
namespace {
std::atomic<int> pending_signal{0};
extern "C" void on_signal(int signal) { pending_signal.store(signal); }
}  // namespace

SignalGuard::SignalGuard() {
  pending_signal.store(0);
  previous_int_ = std::signal(SIGINT, on_signal);
  previous_term_ = std::signal(SIGTERM, on_signal);
}

SignalGuard::~SignalGuard() {
  std::signal(SIGINT, previous_int_);
  std::signal(SIGTERM, previous_term_);
}

int SignalGuard::pending() { return pending_signal.load(); }

ProgressLine::ProgressLine(double total_time_estimate, long steps_before, double dt, bool quiet)
    : total_(total_time_estimate), dt_(dt), steps_before_(steps_before), quiet_(quiet), tty_(::isatty(STDERR_FILENO) != 0),
      started_(clock::now()), last_(started_) {}

void ProgressLine::update(double time, long steps, std::size_t grains) {
  if (quiet_) return;
  const auto now = clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (!(tty_ ? since > 0.5 : since > 30.0)) return;
  last_ = now;
  const double fraction = std::min(1.0, time / total_);
  const double elapsed = std::chrono::duration<double>(now - started_).count();
  const double rate = static_cast<double>(steps - steps_before_) * static_cast<double>(grains) / elapsed;
  const double fraction_done_here = fraction - static_cast<double>(steps_before_) * dt_ / total_;
  const double eta = fraction_done_here > 0 ? elapsed * (1.0 - fraction) / fraction_done_here : 0.0;
  std::ostringstream line;
  line << std::fixed << std::setprecision(4) << "t = " << time << " s  " << std::setprecision(1) << 100.0 * fraction
       << "%  ETA " << std::setprecision(0) << eta << " s  " << std::scientific << std::setprecision(2) << rate << " grain-steps/s";
  std::cerr << (tty_ ? "\r" : "") << line.str() << (tty_ ? "   " : "\n") << std::flush;
}

void ProgressLine::finish() const {
  if (tty_ && !quiet_) std::cerr << "\n";
}

}  // namespace addedmass::dem::detail
