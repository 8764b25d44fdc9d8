// Shared pieces of the `cornering` command line: exit codes, the model and
// manoeuvre options every computing command takes, and loading the vehicle.
#pragma once

#include "cornering/cornering.hpp"

#include <CLI/CLI.hpp>

#include <stdexcept>
#include <string>
#include <vector>

namespace cornering::cli {

/// One exit code per error class (README, "Reliability").
enum ExitCode : int {
  kOk = 0,
  kInternalError = 1,   ///< a bug: please report it
  kUsageError = 2,      ///< a bad option or argument
  kVehicleError = 3,    ///< a bad vehicle file or --set
  kNoSteadyState = 4,   ///< a requested steady state does not exist or did not converge; a curve cut short
  kIoError = 5,         ///< an output could not be written, an input not read, gnuplot missing
  kInterrupted = 130,   ///< SIGINT or SIGTERM: what was solved so far was written
};

/// An error with its exit code; what() is the one line the user sees.
class Failure : public std::runtime_error {
 public:
  Failure(ExitCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

/// --vehicle, --tyre, --differential, --no-mz2-load-coupling, --set.
struct ModelArgs {
  std::string vehicle;  // empty: the built-in reference car
  std::string tyre = "magic-formula";
  std::string differential;  // empty: the file's
  bool no_mz2_load_coupling = false;
  std::vector<std::string> set;  // KEY=VALUE
};

void add_model_options(CLI::App& app, ModelArgs& args);
/// The vehicle with every --set applied (throws Failure).
Vehicle load_vehicle(const ModelArgs& args, const std::vector<KeyOverride>& extra = {});
ModelOptions model_options(const ModelArgs& args);
std::vector<KeyOverride> parse_overrides(const std::vector<std::string>& items, const char* option);

/// --speed, --steer-deg, --radius: exactly one, each a list when `lists`.
struct ManoeuvreArgs {
  std::vector<double> speed;
  std::vector<double> steer_deg;
  std::vector<double> radius;
};
void add_manoeuvre_options(CLI::App& app, ManoeuvreArgs& args, bool lists);
std::vector<Manoeuvre> manoeuvres(const ManoeuvreArgs& args);

/// Writes a finished output, mapping I/O failures to kIoError.
void write(const std::string& path, const std::string& text);

/// Raised by SIGINT/SIGTERM once the handlers are installed.
const std::atomic<bool>& interrupt_flag();
void install_signal_handlers();

}  // namespace cornering::cli

namespace cornering::cli {
/// check_output_path, mapping failure to kIoError.
void check_output_path_or_fail(const std::string& path);
}  // namespace cornering::cli
