// Shared pieces of the `cornering` command line: exit codes, the model and
// manoeuvre options every computing command takes, and loading the vehicle.
#pragma once

#include "cornering/cornering.hpp"

#include <CLI/CLI.hpp>

#include <memory>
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

/// --vehicle and --set only (coeffs); add_model_options adds the model choices too.
void add_vehicle_options(CLI::App& app, ModelArgs& args);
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

/// check_output_path, mapping failure to kIoError.
void check_output_path_or_fail(const std::string& path);

/// --vary KEY=START:STOP:N (repeatable) and --jobs N.
struct StudyArgs {
  std::vector<std::string> vary;
  int jobs = 0;
};
void add_study_options(CLI::App& app, StudyArgs& args);

/// The variants of a study with their vehicles, all validated up front.
struct Study {
  std::vector<std::string> keys;  ///< the varied keys: one CSV column each
  std::vector<Variant> variants;  ///< one (with no overrides) when nothing varies
  std::vector<Vehicle> vehicles;  ///< one per variant
};
Study make_study(const ModelArgs& model, const StudyArgs& args);

/// "speed u = 20 m/s", "steer delta = 5 deg", "radius R = 35 m"
std::string describe(const Manoeuvre& m);

/// A progress bar on stderr, drawn only when stderr is a terminal.
class Progress {
 public:
  Progress(std::size_t total, const char* what);
  ~Progress();
  void step();

 private:
  std::size_t total_;
  std::size_t done_ = 0;
  const char* what_;
  bool enabled_;
};

/// The whole text of an input file, at most 1 GiB (kIoError if it cannot be read).
std::string read_text_file(const std::string& path);
/// plot_curves, mapping PlotError to exit codes.
void plot_or_fail(const std::string& csv_text, const std::string& output, const PlotOptions& options);
/// Renders a figure of `cornering paper --plot` beside its CSV.
void plot_paper_figure(const std::string& csv_path, const std::string& file, const std::string& title);

/// An OutputFile whose failures are Failure(kIoError).
class Output {
 public:
  explicit Output(const std::string& path);
  void write(std::string_view text);
  void commit();

 private:
  std::unique_ptr<OutputFile> file_;
};
}  // namespace cornering::cli
