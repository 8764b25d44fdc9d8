// The options every computing command shares: the vehicle and the model,
// the manoeuvres, value lists, and studies (--vary, --jobs, --shard).
#pragma once

#include "cli/failure.hpp"
#include "cornering/cornering.hpp"

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

namespace cornering::cli {

/// --vehicle, --tyre, --differential, --no-mz2-load-coupling, --set.
struct ModelArgs {
  std::string vehicle;  // empty: the built-in reference car
  std::string tyre = "magic-formula";
  std::string differential;  // empty: the file's
  bool no_mz2_load_coupling = false;
  std::string stability = "motion";  // or spin-held
  std::string kinematics;            // empty: the default (linear, exact with .tir tyres)
  std::optional<double> max_slip;       // |xi| bound
  std::optional<double> max_angle_deg;  // |beta|, |delta| bound [deg]
  std::vector<std::string> set;  // KEY=VALUE
  std::string pitch_transfer = "paper";  // or full
  bool longitudinal = false;  // set by a command whose manoeuvre has --ax != 0 (not an option of its own)
};

/// --vehicle and --set only (coeffs); add_model_options adds the model choices too.
void add_vehicle_options(CLI::App& app, ModelArgs& args);
void add_model_options(CLI::App& app, ModelArgs& args);
/// The vehicle with every --set applied (throws Failure).
Vehicle load_vehicle(const ModelArgs& args, const std::vector<KeyOverride>& extra = {});
ModelOptions model_options(const ModelArgs& args);
/// The input files the model options name, for check_distinct_files:
/// --vehicle and the tyre property files of the vehicle (read to find them;
/// throws Failure for a bad vehicle).
std::vector<NamedFile> model_inputs(const ModelArgs& args);
std::vector<KeyOverride> parse_overrides(const std::vector<std::string>& items, const char* option);

/// --speed, --steer-deg, --radius: exactly one, each a list when `lists`.
/// The most values a manoeuvre list may hold (one curve each).
inline constexpr std::size_t kMaxManoeuvres = 1000;
struct ManoeuvreArgs {
  std::vector<double> speed;
  std::vector<double> steer_deg;
  std::vector<double> radius;
  std::optional<double> ax;  ///< --ax [m/s^2], constant speed only (the quasi-steady model)
};
/// With `with_ax`, also --ax (the constant-speed manoeuvre's longitudinal acceleration).
void add_manoeuvre_options(CLI::App& app, ManoeuvreArgs& args, bool lists, bool with_ax = false);
/// True when the manoeuvres need the quasi-steady model (--ax != 0).
inline bool needs_longitudinal(const ManoeuvreArgs& args) { return args.ax && *args.ax != 0.0; }
/// The manoeuvres asked for, each checked against the model's range (throws Failure).
std::vector<Manoeuvre> manoeuvres(const ManoeuvreArgs& args, const ModelRange& range = {});

/// The values of a list option (each of `items` a comma-separated list, each
/// item a number or START:STOP:STEP, STOP included when a whole number of
/// steps reaches it, to 1e-9 of a step), times `scale`. Throws
/// std::invalid_argument ("ITEM: expected ...") for an empty item ("1,,2"),
/// an item that is neither, a step <= 0, STOP < START, or more than `max_values`.
std::vector<double> expand_value_list(const std::vector<std::string>& items, double scale, std::size_t max_values);

/// The values of a grid option (map, ymd): each item A:B:N (N values from A
/// to B, both included) or a comma-separated list of numbers, times `scale`
/// (throws Failure naming `option`).
std::vector<double> grid_values(const std::vector<std::string>& items, const char* option, double scale);

/// `text` (part of the list item `item`) as a finite number; throws
/// std::invalid_argument ("ITEM: expected <expected>") otherwise.
double list_number(const std::string& item, const std::string& text, const char* expected);

/// --vary KEY=START:STOP:N (repeatable), --jobs N and --quiet.
struct StudyArgs {
  std::vector<std::string> vary;
  int jobs = 0;
  bool quiet = false;  ///< --quiet: no progress line, no line per curve
  std::string shard;   ///< --shard K/N, as typed; empty: the whole study
};

void add_study_options(CLI::App& app, StudyArgs& args);

/// The variants of a study, enumerated on demand; every one is validated up
/// front (make_study), none is kept.
struct Study {
  std::vector<std::string> keys;  ///< the varied keys: one CSV column each
  StudyDesign design;             ///< one variant (with no overrides) when nothing varies
  Vehicle base;                   ///< the vehicle file with its --set
  std::string source;             ///< the vehicle file's name, for messages

  std::size_t size() const { return design.size(); }
  /// The vehicle of variant i, with its varied values in `values` (throws Failure).
  Vehicle vehicle(std::size_t i, std::vector<double>& values) const;
};
Study make_study(const ModelArgs& model, const StudyArgs& args);

/// "speed u = 20 m/s", "steer delta = 5 deg", "radius R = 35 m"
std::string describe(const Manoeuvre& m);

}  // namespace cornering::cli
