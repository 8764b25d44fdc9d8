// The subcommands of `cornering`; each registers its options and returns the
// function that runs it (which returns the exit code or throws cli::Failure).
#pragma once

#include "cli.hpp"

#include <functional>

namespace cornering::cli {

using Command = std::function<int()>;

Command add_solve(CLI::App& app);
Command add_coeffs(CLI::App& app);
Command add_sweep(CLI::App& app);
Command add_paper(CLI::App& app);
Command add_plot(CLI::App& app);
Command add_simulate(CLI::App& app);
Command add_tyre(CLI::App& app);
Command add_metrics(CLI::App& app);
Command add_vehicle(CLI::App& app);
Command add_merge(CLI::App& app);
Command add_map(CLI::App& app);
Command add_ymd(CLI::App& app);
Command add_gg(CLI::App& app);

/// A metrics table to write (cornering metrics, sweep --metrics FILE).
struct MetricsRequest {
  std::string output;                   ///< the file, "-" for standard output
  bool json = false;                    ///< JSON (an array of objects) instead of CSV
  std::vector<double> at_ay;            ///< the --at-ay values [m/s^2]
  std::vector<std::string> at_labels;   ///< as typed: the column suffixes
};
/// --at-ay items: plain numbers in [-100, 100], none twice; `labels` gets them as typed.
std::vector<double> parse_at_ay(const std::vector<std::string>& items, std::vector<std::string>& labels);
/// The header line of a metrics table (metrics_table()) with the varied keys `keys`.
std::string metrics_csv_header(const Table<MetricsRow>& table, const std::vector<std::string>& keys);
/// One row of a metrics table: a CSV line, or with `json` a JSON object on one line.
std::string metrics_row(const Table<MetricsRow>& table, const MetricsRow& row, const RowContext& context, bool json);

/// The curves of every variant and manoeuvre: the curve CSV (or with
/// `json` the JSON document) into `output` (nothing when empty), the handling
/// diagram into `plot` (when given), the metrics table as `metrics` asks (when
/// given).
int run_sweep_curves(const ModelArgs& model_args, const std::vector<Manoeuvre>& mans, const StudyArgs& study_args,
                     std::optional<double> ay_max, const std::string& output, const std::string& plot,
                     const MetricsRequest* metrics = nullptr, bool json = false);

}  // namespace cornering::cli
