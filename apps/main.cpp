// `cornering`: the command-line tool, a thin layer over the library.
#include "commands.hpp"

#include <iostream>
#include <map>

int main(int argc, char** argv) {
  using namespace cornering::cli;
  CLI::App app{"cornering " + std::string(cornering::version()) +
               ": steady-state cornering of vehicles with a locked or open differential\n"
               "(Frendo, Greco & Guiggiani, Vehicle System Dynamics 44(6), 2006). SI units in and out,\n"
               "except where an option's name says otherwise (--steer-deg)."};
  app.set_version_flag("--version", std::string("cornering ") + cornering::version());
  app.require_subcommand(0, 1);
  std::map<std::string, Command> commands;
  commands["solve"] = add_solve(app);
  commands["coeffs"] = add_coeffs(app);
  commands["sweep"] = add_sweep(app);
  commands["paper"] = add_paper(app);
  commands["plot"] = add_plot(app);

  // Name a mistyped command: CLI11 alone would only say one is required.
  if (argc > 1 && argv[1][0] != '-' && !commands.count(argv[1])) {
    std::cerr << "cornering: unknown command \"" << argv[1]
              << "\"; the commands are solve, sweep, paper, plot, coeffs. Run with --help for usage.\n";
    return kUsageError;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "cornering: " << e.what() << "\nRun with --help for usage.\n";
    return kUsageError;
  }

  if (app.get_subcommands().empty()) {
    std::cerr << "cornering: missing command; the commands are solve, sweep, paper, plot, coeffs. "
                 "Run with --help for usage.\n";
    return kUsageError;
  }
  try {
    install_signal_handlers();
    for (CLI::App* sub : app.get_subcommands()) return commands.at(sub->get_name())();
  } catch (const Failure& f) {
    std::cerr << "cornering: " << f.what() << "\n";
    return f.code();
  } catch (const std::exception& e) {
    std::cerr << "cornering: internal error: " << e.what() << "\n";
    return kInternalError;
  }
  return kInternalError;
}
