// addedmass: the added-mass force in dry granular matter (Seguin & Gondret, PRE 105,
// 054903, 2022). A thin layer over the libraries; see README.
#include "addedmass/core/version.hpp"
#include <iostream>

#include "addedmass/core/files.hpp"
#include "addedmass/dem/bed.hpp"
#include "addedmass/dem/engine.hpp"
#include "addedmass/core/error.hpp"
#include "command.hpp"


namespace {
std::string& command_line_storage() {
  static std::string line = "addedmass";
  return line;
}
}  // namespace

const std::string& addedmass::app::command_line() { return command_line_storage(); }

int main(int argc, char** argv) {
  using namespace addedmass;
  CLI::App cli{"addedmass: the added-mass coefficient C_AM of a body in a granular flow, "
               "in theory and in a 2D and 3D DEM",
               "addedmass"};
  cli.set_version_flag("--version", addedmass::core::project_version());
  cli.require_subcommand(1);
  app::Dispatch dispatch;
  app::add_theory_commands(cli, dispatch);
  app::add_dem_commands(cli, dispatch);
  app::add_compare_commands(cli, dispatch);
  app::add_figure_commands(cli, dispatch);

  for (int i = 1; i < argc; ++i) command_line_storage() += std::string(" ") + argv[i];

  // CLI11 reports a misspelt subcommand only as "A subcommand is required": name it.
  CLI::App* level = &cli;
  for (int i = 1; i < argc && argv[i][0] != '-'; ++i) {
    const auto found = level->get_subcommands([&](CLI::App* sub) { return sub->get_name() == argv[i]; });
    if (found.empty()) {
      if (level->get_require_subcommand_min() > 0) {
        std::cerr << "addedmass: error: unknown command '" << argv[i] << "' (see " << level->get_name()
                  << " --help)\n";
        return app::kExitBadInput;
      }
      break;
    }
    level = found.front();
  }

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = cli.exit(e);  // prints help/version to stdout, errors to stderr
    return code == 0 ? 0 : app::kExitBadInput;
  } catch (const core::InvalidParameter& e) {
    std::cerr << "addedmass: error: " << e.what() << "\n";
    return app::kExitBadInput;
  }
  if (!dispatch.action) {
    std::cerr << cli.help();
    return app::kExitBadInput;
  }
  std::ostringstream out;
  try {
    const int status = dispatch.action(out);
    if (status == 0) std::cout << out.str() << std::flush;
    return status;
  } catch (const core::InvalidParameter& e) {
    std::cerr << "addedmass: error: " << e.what() << "\n";
    return app::kExitBadInput;
  } catch (const core::NoSolution& e) {
    std::cerr << "addedmass: error: " << e.what() << "\n";
    return app::kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "addedmass: error: " << e.what() << "\n";
    return app::kExitBadInput;
  } catch (const dem::PreparationStopped& e) {
    std::cerr << "addedmass: " << e.what() << "\n";
    return app::kExitFailure;
  } catch (const dem::EngineGuardTripped& e) {
    std::cerr << "addedmass: the run stopped: " << e.what() << "\n";
    return app::kExitFailure;
  } catch (const core::OutputError& e) {
    std::cerr << "addedmass: error: " << e.what() << "\n";
    return app::kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << "addedmass: internal error: " << e.what() << "\n";
    return app::kExitFailure;
  }
}
