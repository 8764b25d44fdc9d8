// `cornering gg`: the g-g envelope of the quasi-steady model at one or more
// speeds (the g-g-V diagram), one row per direction of the (ay, ax) plane.
#include "commands.hpp"

#include "cornering/gg/gg.hpp"
#include "cornering/io/json.hpp"
#include "cornering/plot/plot.hpp"

#include <cmath>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>

namespace cornering::cli {

namespace {

struct GgArgs {
  ModelArgs model;
  std::vector<std::string> speed_items;  // as typed
  std::vector<double> speed;
  int directions = 72;
  std::string output = "-";
  std::string format = "csv";
  std::string plot;
  std::string metrics;
  int jobs = 0;
  bool quiet = false;
};

int run_gg(GgArgs& args) {
  args.model.longitudinal = true;
  const ModelOptions options = model_options(args.model);
  args.speed = grid_values(args.speed_items, "--speed", 1.0);
  if (args.speed.empty()) throw Failure(kUsageError, "gg: give --speed U[,U...]");
  if (args.speed.size() > kMaxManoeuvres) {
    throw Failure(kUsageError, "--speed: at most " + std::to_string(kMaxManoeuvres) + " speeds");
  }
  for (double u : args.speed) {
    if (!std::isfinite(u) || u <= 0.0 || u > options.range.max_speed) {
      throw Failure(kUsageError, "--speed " + format_double(u) + ": expected a speed in (0, " +
                                     format_short(options.range.max_speed) + "] m/s");
    }
  }
  check_outputs(args.model, args.output, args.plot, args.metrics);
  const Vehicle vehicle = load_vehicle(args.model);
  if (!vehicle.has_brakes) {
    throw Failure(kUsageError, "gg: the envelope brakes, and the vehicle has no brake balance: add [brakes] "
                               "front_share to the vehicle file, or --set brakes.front_share=0.65");
  }
  const Model model(vehicle, options);
  GgOptions go;
  go.directions = args.directions;
  go.cancel = &interrupt_flag();
  go.continuation.cancel = &interrupt_flag();
  if (const std::string why = go.invalid_reason(); !why.empty()) throw Failure(kUsageError, "gg: " + why);

  const std::size_t n = args.speed.size();
  std::vector<GgEnvelope> results(n);
  Progress progress(n, "gg", "speeds", args.quiet);
  parallel_for(
      n, args.jobs,
      [&](std::size_t k, int) {
        if (interrupt_flag().load()) return;
        results[k] = gg_envelope(model, args.speed[k], go);
      },
      [&](std::size_t) { progress.count(); });
  progress.finish();
  const bool interrupted = interrupt_flag().load();

  const bool json_format = args.format == "json";
  CsvWriter csv;
  csv.context(model_labels(model));
  JsonWriter json(2);
  Output out(args.output);
  std::size_t limits = 0, others = 0, bad_rows = 0;
  std::vector<GgMetrics> metrics;
  if (json_format) {
    json.begin_object();
    json.key("envelopes").begin_array();
  } else {
    csv.header(gg_table());
  }
  for (const GgEnvelope& e : results) {
    if (e.points.empty()) continue;  // not started (interrupted)
    metrics.push_back(gg_metrics(e));
    if (json_format) {
      json.begin_object();
      json.key("speed").number(e.speed);
      json.key("metrics");
      write_row(json, gg_metrics_table(), metrics.back());
      json.key("points").begin_array();
    }
    for (const GgPoint& p : e.points) {
      if (p.end == GgEnd::interrupted && !p.found()) continue;
      (p.limit() ? limits : others) += 1;
      const bool ok = json_format ? write_row(json, gg_table(), p) : csv.row(gg_table(), p);
      if (!ok) ++bad_rows;
    }
    if (json_format) {
      json.end_array();
      json.end_object();
    }
    out.write(json_format ? json.take() : csv.take());
  }
  if (json_format) {
    json.end_array();
    json.end_object();
    out.write(json.take());
  }
  out.commit();
  if (!args.metrics.empty() && !interrupted) {
    CsvWriter m;
    m.context(model_labels(model));
    m.header(gg_metrics_table());
    for (const GgMetrics& g : metrics) m.row(gg_metrics_table(), g);
    write(args.metrics, m.take());
  }
  std::cerr << message_line("cornering gg: " + std::to_string(n) + " speeds x " + std::to_string(args.directions) +
                            " directions, " + std::to_string(limits) + " limits found, " + std::to_string(others) +
                            " rays ended otherwise; " + format_duration(progress.elapsed()))
            << "\n";
  if (!args.quiet) {
    for (const GgMetrics& g : metrics) {
      std::cerr << message_line("  u = " + format_short(g.speed, 6) + " m/s: traction " +
                                format_short(g.ax_traction, 6) + " m/s^2, braking " + format_short(g.ax_braking, 6) +
                                " m/s^2, largest ay " + format_short(g.ay_max, 6) + " m/s^2, " +
                                (std::isfinite(g.area) ? "area " + format_short(g.area, 6) + " m^2/s^4"
                                                       : std::string("no area (a ray ended before a limit)")))
                << "\n";
    }
  }
  if (bad_rows > 0) std::cerr << "cornering gg: " << bad_rows << " rows held a value that is not finite; not written\n";
  if (interrupted) {
    std::cerr << "cornering gg: interrupted; every envelope finished was written\n";
    return kInterrupted;
  }
  if (!args.plot.empty()) {
    try {
      PlotOptions po;
      po.cancel = &interrupt_flag();
      plot_gg_panels({gg_panel(model, results, "")}, args.plot, po);
    } catch (const PlotError& e) {
      const ExitCode code = e.kind() == PlotError::Kind::bad_input    ? kUsageError
                            : e.kind() == PlotError::Kind::interrupted ? kInterrupted
                                                                       : kIoError;
      throw Failure(code, "--plot " + printable_line(args.plot) + ": " + e.what());
    }
  }
  // A ray that ends at the model's range or a physical end is part of the
  // answer; one the numerics cut short is not.
  std::size_t failed = 0;
  for (const GgEnvelope& e : results) {
    for (const GgPoint& p : e.points) failed += p.end == GgEnd::not_converged;
  }
  return failed == 0 && bad_rows == 0 ? kOk : kNoSteadyState;
}

}  // namespace

Command add_gg(CLI::App& app) {
  auto args = std::make_shared<GgArgs>();
  CLI::App* sub = app.add_subcommand(
      "gg", "The g-g envelope under traction and braking at one or more speeds (the g-g-V diagram): for each direction "
            "of the (ay, ax) plane the largest acceleration with quasi-steady states all the way (CSV)");
  sub->add_option("--speed", args->speed_items, "Forward speeds [m/s], one envelope each: a list or A:B:N")
      ->required()
      ->delimiter(',')
      ->type_name("U[,...]");
  sub->add_option("--directions", args->directions, "Directions per envelope, equally spaced from theta = 0 (traction)")
      ->check(CLI::Range(2, 100000))
      ->default_str("72")
      ->type_name("N");
  add_model_options(*sub, args->model);
  sub->add_option("-o,--output", args->output, "Output file; - for standard output")
      ->default_str("-")
      ->type_name("FILE");
  sub->add_option("--format", args->format,
                  "csv: one row per direction; json: {envelopes: [{speed, metrics, points}]}")
      ->check(CLI::IsMember({"csv", "json"}))
      ->default_str("csv")
      ->type_name("FORMAT");
  sub->add_option("--plot", args->plot, "Also draw the envelopes in the (ay, ax) plane into FILE.png or FILE.svg")
      ->type_name("FILE");
  sub->add_option("--metrics", args->metrics,
                  "Also write per speed the envelope's area, its traction and braking limits and largest ay (CSV)")
      ->type_name("FILE");
  sub->add_option("--jobs", args->jobs, "Threads for the speeds; 0: all cores")
      ->check(CLI::Range(0, 1024))
      ->default_str("0")
      ->type_name("N");
  sub->add_flag("--quiet", args->quiet, "No progress line; the summary line stays");
  return [sub, args]() -> int {
    (void)sub;
    return run_gg(*args);
  };
}

}  // namespace cornering::cli
