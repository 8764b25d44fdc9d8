// `cornering`: the command-line tool, a thin layer over the library.
#include "app.hpp"

#include <iostream>
#include <map>

int main(int argc, char** argv) {
  using namespace cornering::cli;
  CLI::App app;
  const std::map<std::string, Command> commands = build_app(app);

  // Name a mistyped command: CLI11 alone would only say one is required.
  if (argc > 1 && argv[1][0] != '-' && !commands.count(argv[1])) {
    std::cerr << "cornering: unknown command \"" << cornering::printable_line(argv[1]) << "\"; the commands are "
              << command_list()
              << ". Run with --help for usage.\n";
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
    std::cerr << "cornering: " << cornering::printable_line(e.what()) << "\nRun with --help for usage.\n";
    return kUsageError;
  }

  if (app.get_subcommands().empty()) {
    std::cerr << "cornering: missing command; the commands are " << command_list() << ". Run with --help for usage.\n";
    return kUsageError;
  }
  try {
    install_signal_handlers();
    for (CLI::App* sub : app.get_subcommands()) return commands.at(sub->get_name())();
  } catch (const Failure& f) {
    std::cerr << "cornering: " << cornering::printable_line(f.what()) << "\n";
    return f.code();
  } catch (const std::exception& e) {
    std::cerr << "cornering: internal error: " << cornering::printable_line(e.what()) << "\n";
    return kInternalError;
  }
  return kInternalError;
}
