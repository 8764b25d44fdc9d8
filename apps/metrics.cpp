// `cornering metrics`, and the table `sweep --metrics FILE` writes beside its
// curves: one row per curve (per variant and manoeuvre) with the answers an
// engineer reads off it (include/cornering/continuation/metrics.hpp).
#include "commands.hpp"

#include "cornering/io/json.hpp"

#include <cmath>
#include <memory>

namespace cornering::cli {

std::string metrics_csv_header(const Table<MetricsRow>& table, const std::vector<std::string>& keys) {
  CsvWriter csv(keys);
  csv.header(table);
  return csv.take();
}

std::string metrics_row(const Table<MetricsRow>& table, const MetricsRow& row, const RowContext& context, bool json) {
  if (json) {
    JsonWriter out;
    write_row(out, table, row, context);
    return out.take();
  }
  CsvWriter csv(context.keys);
  csv.context(context.values);
  csv.row(table, row);
  return csv.take();
}

std::vector<double> parse_at_ay(const std::vector<std::string>& items, std::vector<std::string>& labels) {
  std::vector<double> at;
  labels.clear();
  for (const std::string& item : items) {
    for (const char c : item) {
      if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E')) {
        throw Failure(kUsageError, "--at-ay " + item + ": expected a plain number (it names the columns *_at_" +
                                       printable_line(item) + ")");
      }
    }
    std::vector<double> one;
    try {
      one = expand_value_list({item}, 1.0, 1);
    } catch (const std::invalid_argument& e) {
      throw Failure(kUsageError, std::string("--at-ay ") + e.what());
    }
    if (one.size() != 1 || !std::isfinite(one[0]) || std::abs(one[0]) > 100.0) {
      throw Failure(kUsageError, "--at-ay " + item + ": expected a lateral acceleration in [-100, 100] m/s^2");
    }
    for (const std::string& l : labels) {
      if (l == item) throw Failure(kUsageError, "--at-ay " + item + ": given twice");
    }
    at.push_back(one[0]);
    labels.push_back(item);
  }
  return at;
}

namespace {

struct MetricsArgs {
  ModelArgs model;
  ManoeuvreArgs manoeuvre;
  StudyArgs study;
  std::optional<double> ay_max;
  std::vector<std::string> at_ay;
  std::vector<double> at_ax;
  std::string format = "csv";
  std::string output = "-";
};

}  // namespace

Command add_metrics(CLI::App& app) {
  auto args = std::make_shared<MetricsArgs>();
  CLI::App* sub = app.add_subcommand(
      "metrics", "Handling metrics, one row per curve: the limit, where stability is lost, understeer gradients and gains");
  add_manoeuvre_options(*sub, args->manoeuvre, true, true);
  add_model_options(*sub, args->model);
  sub->add_option("--ay-max", args->ay_max, "Stop each curve at this lateral acceleration [m/s^2] (as sweep)")
      ->type_name("A");
  sub->add_option("--at-ay", args->at_ay,
                  "Also the understeer gradient, steer, sideslip, Mz2, spins and gains at these ay [m/s^2] "
                  "(columns *_at_A, A as typed)")
      ->delimiter(',')
      ->type_name("A[,A...]");
  sub->add_option("--at-ax", args->at_ax,
                  "With --speed: one curve per speed and per longitudinal acceleration A [m/s^2] (the quasi-steady "
                  "model): its limit is the largest ay at that ax, its --at-ay gradients those under that ax")
      ->delimiter(',')
      ->type_name("A[,A...]");
  add_study_options(*sub, args->study);
  sub->add_option("--format", args->format, "Output format")
      ->check(CLI::IsMember({"csv", "json"}))
      ->default_str("csv")
      ->type_name("FORMAT:{csv,json}");
  sub->add_option("-o,--output", args->output, "Output file; - for standard output")->default_str("-")->type_name("FILE");
  return [args]() -> int {
    MetricsRequest request;
    request.output = args->output;
    request.json = args->format == "json";
    request.at_ay = parse_at_ay(args->at_ay, request.at_labels);
    args->model.longitudinal = needs_longitudinal(args->manoeuvre);
    std::vector<Manoeuvre> mans = manoeuvres(args->manoeuvre, model_options(args->model).range);
    if (!args->at_ax.empty()) {  // each speed at each ax, in that order
      if (args->manoeuvre.ax) throw Failure(kUsageError, "give --ax or --at-ax, not both");
      if (args->manoeuvre.speed.empty()) {
        throw Failure(kUsageError, "--at-ax needs the constant-speed manoeuvre (--speed): at constant steer or "
                                   "radius the speed would change");
      }
      if (mans.size() * args->at_ax.size() > kMaxManoeuvres) {
        throw Failure(kUsageError, "--speed x --at-ax: at most " + std::to_string(kMaxManoeuvres) + " curves");
      }
      std::vector<Manoeuvre> each;
      for (const Manoeuvre& m : mans) {
        for (double ax : args->at_ax) {
          if (!std::isfinite(ax) || std::abs(ax) > 100.0) {
            throw Failure(kUsageError, "--at-ax " + format_double(ax) + ": expected an acceleration in [-100, 100] m/s^2");
          }
          each.push_back(Manoeuvre::constant_speed(m.held, ax));
        }
      }
      mans = std::move(each);
      args->model.longitudinal = true;
    }
    return run_sweep_curves(args->model, mans, args->study, args->ay_max, "", "", &request);
  };
}

}  // namespace cornering::cli
