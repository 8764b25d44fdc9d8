// `cornering ymd`: the yaw moment diagram (Milliken moment method) at one
// speed over a grid of sideslip and steer angles, with its trim points.
#include "commands.hpp"

#include "cornering/io/json.hpp"
#include "cornering/plot/plot.hpp"
#include "cornering/ymd/ymd.hpp"

#include <atomic>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>

namespace cornering::cli {

namespace {

struct YmdArgs {
  ModelArgs model;
  double speed = 0.0;
  std::vector<std::string> beta_deg, steer_deg;  // as typed
  std::string output = "-";
  std::string format = "csv";
  std::string plot;
  std::string metrics;
  bool no_trim = false;
  int jobs = 0;
  bool quiet = false;
  std::string shard;
};

int run_ymd(const YmdArgs& args) {
  YmdGrid grid;
  grid.speed = args.speed;
  grid.beta = grid_values(args.beta_deg, "--beta-deg", radians_from_degrees(1.0));
  grid.delta = grid_values(args.steer_deg, "--steer-deg", radians_from_degrees(1.0));
  if (grid.nodes() > 10'000'000) throw Failure(kUsageError, "the grid has more than 10 million nodes");
  const ModelOptions options = model_options(args.model);
  if (const std::string why = grid.invalid_reason(options.range); !why.empty()) {
    throw Failure(kUsageError, "ymd: " + why);
  }
  const bool json_format = args.format == "json";
  const ShardRange shard = shard_range(args.shard, grid.delta.size());
  if (shard.sharded && (json_format || !args.plot.empty() || !args.metrics.empty())) {
    throw Failure(kUsageError, std::string("--shard writes CSV slices for `cornering merge`: ") +
                                   (json_format          ? "drop --format json"
                                    : !args.plot.empty() ? "drop --plot (draw the merged diagram with `cornering plot`)"
                                                         : "drop --metrics"));
  }
  if (!args.plot.empty() && grid.nodes() > 250'000) {
    throw Failure(kUsageError, "--plot draws diagrams of at most 250000 nodes; this grid has " +
                                   std::to_string(grid.nodes()) + " (write the CSV and draw a coarser grid)");
  }
  check_outputs(args.model, args.output, args.plot, args.metrics);
  const Vehicle vehicle = load_vehicle(args.model);
  const Model model(vehicle, options);

  YmdOptions yo;
  yo.cancel = &interrupt_flag();
  yo.trim = !args.no_trim;
  const std::size_t lines = shard.end - shard.begin;
  const int jobs = args.jobs;
  std::vector<std::unique_ptr<YmdBuilder>> builders(in_flight_limit(jobs) + 1);
  struct LineResult {
    std::vector<YmdPoint> nodes, trim;
  };
  std::vector<LineResult> results(in_flight_limit(jobs));
  YawMomentDiagram kept;  // every row, for --plot and --metrics
  const bool keep = !args.plot.empty() || !args.metrics.empty();
  kept.grid = grid;
  CsvWriter csv;
  csv.context(model_labels(model));
  JsonWriter json(2);
  std::optional<Output> out;
  out.emplace(args.output);
  if (json_format) {
    json.begin_object();
    json.key("u").number(grid.speed);
    json.key("rows").begin_array();
  } else {
    if (shard.sharded) {
      out->write(shard_first_line(shard, "lines", model.vehicle()));
      out->start_digest();
    }
    csv.header(ymd_table());
  }
  std::size_t solved = 0, empty = 0, trims = 0, bad_rows = 0, not_attempted = 0;
  Progress progress(lines, "ymd", "lines", args.quiet);
  std::mutex builders_mutex;
  auto builder_for = [&](int worker) -> YmdBuilder& {
    std::lock_guard<std::mutex> lock(builders_mutex);
    auto& b = builders[static_cast<std::size_t>(worker) % builders.size()];
    if (!b) b = std::make_unique<YmdBuilder>(model, yo);
    return *b;
  };
  std::atomic<std::size_t> skipped{0};
  auto work = [&](std::size_t k, int worker) {
    LineResult& r = results[k % results.size()];
    r.nodes.clear();
    r.trim.clear();
    if (interrupt_flag().load()) {
      ++skipped;
      return;
    }
    builder_for(worker).line(grid, shard.begin + k, r.nodes, r.trim);
  };
  auto write_point = [&](const YmdPoint& p) {
    const bool ok = json_format ? write_row(json, ymd_table(), p) : csv.row(ymd_table(), p);
    if (!ok) ++bad_rows;
  };
  auto done = [&](std::size_t k) {
    progress.count();
    LineResult& r = results[k % results.size()];
    for (const YmdPoint& p : r.nodes) {
      if (p.status == YmdStatus::interrupted) {  // never attempted: not a result
        ++not_attempted;
        continue;
      }
      (p.status == YmdStatus::solved ? solved : empty) += 1;
      write_point(p);
    }
    for (const YmdPoint& p : r.trim) {
      ++trims;
      write_point(p);
    }
    if (keep) {
      kept.nodes.insert(kept.nodes.end(), r.nodes.begin(), r.nodes.end());
      kept.trim.insert(kept.trim.end(), r.trim.begin(), r.trim.end());
    }
    r.nodes.clear();
    r.trim.clear();
    out->write(json_format ? json.take() : csv.take());
  };
  parallel_for(lines, jobs, work, done);
  progress.finish();
  const bool interrupted = interrupt_flag().load();

  std::optional<YmdMetrics> metrics;
  if (keep && !interrupted) {
    YmdBuilder b(model, yo);
    kept.straight = b.straight(grid);
    metrics = ymd_metrics(kept);
  }
  if (json_format) {
    json.end_array();
    if (metrics) {
      json.key("metrics");
      write_row(json, ymd_metrics_table(), *metrics);
    }
    json.end_object();
    out->write(json.take());
  }
  if (shard.sharded) out->write(shard_last_line(shard, interrupted, bad_rows > 0, *out));
  out->commit();
  if (metrics && !args.metrics.empty()) {
    CsvWriter m;
    m.context(model_labels(model));
    m.header(ymd_metrics_table());
    m.row(ymd_metrics_table(), *metrics);
    write(args.metrics, m.take());
  }

  std::string summary = "cornering ymd: ";
  if (shard.sharded) summary += "shard " + args.shard + ": ";
  summary += "u = " + format_short(grid.speed, 6) + " m/s, " + std::to_string(grid.beta.size()) + " x " +
             std::to_string(lines) + " nodes, " + std::to_string(solved) + " balanced, " + std::to_string(empty) +
             " without a balance, " + std::to_string(trims) + " trim points; " + format_duration(progress.elapsed());
  std::cerr << message_line(summary) << "\n";
  if (metrics && !args.quiet) {
    std::cerr << message_line("  limit: ay = " + format_short(metrics->limit_ay, 6) + " m/s^2 with Cn = " +
                              format_short(metrics->limit_Cn, 6) + "; trim limit on the grid: ay = " +
                              format_short(metrics->trim_ay_max, 6) + " m/s^2")
              << "\n";
  }
  if (bad_rows > 0) std::cerr << "cornering ymd: " << bad_rows << " rows held a value that is not finite; not written\n";
  if (interrupted) {
    std::cerr << "cornering ymd: interrupted; every line solved so far was written";
    if (skipped > 0) std::cerr << " (" << skipped.load() << " of " << lines << " lines not started)";
    if (not_attempted > 0) std::cerr << "; " << not_attempted << " nodes of the lines in progress were not attempted";
    std::cerr << "\n";
    return kInterrupted;
  }
  if (!args.plot.empty()) {
    try {
      PlotOptions po;
      po.cancel = &interrupt_flag();
      plot_ymd(model, kept, args.plot, po);
    } catch (const PlotError& e) {
      const ExitCode code = e.kind() == PlotError::Kind::bad_input    ? kUsageError
                            : e.kind() == PlotError::Kind::interrupted ? kInterrupted
                                                                       : kIoError;
      throw Failure(code, "--plot " + printable_line(args.plot) + ": " + e.what());
    }
  }
  // Nodes without a balance are part of the answer (the diagram says where
  // none exists); rows that could not be written are not.
  return bad_rows == 0 ? kOk : kNoSteadyState;
}

}  // namespace

Command add_ymd(CLI::App& app) {
  auto args = std::make_shared<YmdArgs>();
  CLI::App* sub = app.add_subcommand(
      "ymd", "The yaw moment diagram (Milliken moment method) at one speed: for every sideslip and steer angle, the "
             "lateral acceleration and the yaw moment left over, with the trim points (CSV)");
  sub->add_option("--speed", args->speed, "Forward speed [m/s]")->required()->type_name("U");
  sub->add_option("--beta-deg", args->beta_deg, "Sideslip angles [deg]: A:B:N (N values from A to B) or a list")
      ->required()
      ->delimiter(',')
      ->type_name("A:B:N");
  sub->add_option("--steer-deg", args->steer_deg,
                  "Road steer angles [deg], one constant-steer line each: A:B:N or a list")
      ->required()
      ->delimiter(',')
      ->type_name("A:B:N");
  add_model_options(*sub, args->model);
  sub->add_option("-o,--output", args->output, "Output file; - for standard output")
      ->default_str("-")
      ->type_name("FILE");
  sub->add_option("--format", args->format,
                  "csv: one row per node and trim point (kind = node, trim); json: {u, rows, metrics}")
      ->check(CLI::IsMember({"csv", "json"}))
      ->default_str("csv")
      ->type_name("FORMAT");
  sub->add_option("--plot", args->plot,
                  "Also draw the diagram into FILE.png or FILE.svg: Cn over ay / g, lines of constant steer and of "
                  "constant sideslip, the trim points and the limit")
      ->type_name("FILE");
  sub->add_option("--metrics", args->metrics,
                  "Also write the diagram's numbers (trim limit, limit balance, moment derivatives) as CSV to FILE")
      ->type_name("FILE");
  sub->add_flag("--no-trim", args->no_trim, "Nodes only: do not locate the trim points");
  sub->add_option("--jobs", args->jobs, "Threads for the constant-steer lines; 0: all cores")
      ->check(CLI::Range(0, 1024))
      ->default_str("0")
      ->type_name("N");
  sub->add_option("--shard", args->shard,
                  "Run only the K-th of N balanced slices of the constant-steer lines, for `cornering merge` (CSV only)")
      ->type_name("K/N");
  sub->add_flag("--quiet", args->quiet, "No progress line; the summary line stays");
  return [sub, args]() -> int {
    (void)sub;
    return run_ymd(*args);
  };
}

}  // namespace cornering::cli
