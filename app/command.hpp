#pragma once
// The command line's shared plumbing: a subcommand registers an action that writes its
// standard output into a buffer, which main prints only when the action succeeded, so a
// failed command leaves nothing on stdout.
#include <CLI/CLI.hpp>

#include "addedmass/core/format.hpp"
#include <functional>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <string>

namespace addedmass::app {

// Exit statuses: 0 success, 1 a computation or output that failed, 2 bad input.
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

using Action = std::function<int(std::ostream& out)>;

// The action of the subcommand that was parsed.
struct Dispatch {
  Action action;
};

// The command line this process was started with ("addedmass theory cam ..."): the
// provenance the commands hand to the writers of their files.
const std::string& command_line();

void add_theory_commands(CLI::App& app, Dispatch& dispatch);
void add_dem_commands(CLI::App& app, Dispatch& dispatch);
void add_compare_commands(CLI::App& app, Dispatch& dispatch);
void add_figure_commands(CLI::App& app, Dispatch& dispatch);

// A number for people: 16 significant digits, no trailing zeros.
// Numbers for people (core/format.hpp): a quantity to four significant digits, a measured
// value with its error to the digits the error supports. JSON output keeps full precision.
inline std::string number(double value) { return core::significant(value); }
inline std::string measured(double value, double error) { return core::with_error(value, error); }

}  // namespace addedmass::app
