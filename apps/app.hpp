// The whole `cornering` command line as one CLI11 App: used by main.cpp and by
// the command-line fuzzer (fuzz/fuzz_cli_args.cpp), so both parse alike.
#pragma once

#include "commands.hpp"

#include <map>
#include <string>

namespace cornering::cli {

/// Registers the description, --version and every subcommand on a fresh
/// `app`; returns the function that runs each subcommand, by name.
std::map<std::string, Command> build_app(CLI::App& app);

/// The names of the subcommands, for messages: "solve, sweep, paper, plot, coeffs".
const char* command_list();

}  // namespace cornering::cli
