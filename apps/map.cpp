// `cornering map`: every steady state of the car over two inputs (the MAP,
// the handling surface), with the limit and stability curves.
#include "commands.hpp"

#include "cornering/io/json.hpp"
#include "cornering/map/map.hpp"
#include "cornering/plot/plot.hpp"

#include <algorithm>
#include <atomic>
#include <iostream>
#include <memory>
#include <optional>

namespace cornering::cli {

namespace {

struct MapArgs {
  ModelArgs model;
  std::vector<std::string> steer_deg, speed, radius, ay;  // as typed
  std::string output = "-";
  std::string format = "csv";
  std::string plot;
  bool no_curves = false;
  int jobs = 0;
  bool quiet = false;
  std::string shard;
  std::optional<double> ax;  // --ax [m/s^2]: the quasi-steady model on every speed line
};

/// The plane and grid the options ask for.
MapGrid grid_of(const MapArgs& a) {
  const bool steer = !a.steer_deg.empty(), speed = !a.speed.empty(), radius = !a.radius.empty(), ay = !a.ay.empty();
  MapGrid g;
  if (steer && speed && !radius && !ay) {
    g.plane = MapPlane::steer_speed;
    g.first = grid_values(a.steer_deg, "--steer-deg", radians_from_degrees(1.0));
    g.second = grid_values(a.speed, "--speed", 1.0);
  } else if (radius && speed && !steer && !ay) {
    g.plane = MapPlane::radius_speed;
    g.first = grid_values(a.radius, "--radius", 1.0);
    g.second = grid_values(a.speed, "--speed", 1.0);
  } else if (ay && speed && !steer && !radius) {
    g.plane = MapPlane::ay_speed;
    g.first = grid_values(a.ay, "--ay", 1.0);
    g.second = grid_values(a.speed, "--speed", 1.0);
  } else if (ay && radius && !steer && !speed) {
    g.plane = MapPlane::ay_radius;
    g.first = grid_values(a.ay, "--ay", 1.0);
    g.second = grid_values(a.radius, "--radius", 1.0);
  } else {
    throw Failure(kUsageError,
                  "map takes two inputs: --steer-deg and --speed (the MAP), --radius and --speed, --ay and --speed, "
                  "or --ay and --radius (the handling surface)");
  }
  if (g.nodes() > 10'000'000) throw Failure(kUsageError, "the grid has more than 10 million nodes");
  return g;
}

int run_map(MapArgs& args) {
  MapGrid grid = grid_of(args);
  if (args.ax) {
    if (!std::isfinite(*args.ax) || std::abs(*args.ax) > 100.0) {
      throw Failure(kUsageError, "--ax " + format_double(*args.ax) + ": expected an acceleration in [-100, 100] m/s^2");
    }
    if (grid.plane == MapPlane::ay_radius) {
      throw Failure(kUsageError, "--ax needs speed lines (--speed): at a held radius the speed would change");
    }
    args.model.longitudinal = *args.ax != 0.0;
  }
  const ModelOptions options = model_options(args.model);
  if (const std::string why = grid.invalid_reason(options.range); !why.empty()) {
    throw Failure(kUsageError, "map: " + why);
  }
  check_outputs(args.model, args.output, args.plot);
  const Vehicle vehicle = load_vehicle(args.model);
  if (args.ax && *args.ax < 0.0 && !vehicle.has_brakes) {
    throw Failure(kUsageError, "--ax " + format_double(*args.ax) + ": braking needs the brake balance: add [brakes] "
                               "front_share to the vehicle file (or --set brakes.front_share=...)");
  }
  const Model model(vehicle, options);
  const bool json_format = args.format == "json";
  // --shard K/N: a slice of the grid lines; the boundary curves go with the last slice.
  const ShardRange shard = shard_range(args.shard, grid.second.size());
  if (shard.sharded && (json_format || !args.plot.empty())) {
    throw Failure(kUsageError, std::string("--shard writes CSV slices for `cornering merge`: ") +
                                   (json_format ? "drop --format json" : "drop --plot (draw the merged map)"));
  }
  const bool last_slice = !shard.sharded || shard.index + 1 == shard.count;
  // A picture keeps every node in memory and no one reads more level curves than this.
  if (!args.plot.empty() && grid.nodes() > 250'000) {
    throw Failure(kUsageError, "--plot draws maps of at most 250000 nodes; this grid has " +
                                   std::to_string(grid.nodes()) + " (write the CSV and draw a coarser grid)");
  }

  MapOptions mo;
  mo.continuation.cancel = &interrupt_flag();
  mo.cancel = &interrupt_flag();
  mo.fold_curve = mo.stability_curve = mo.edge_curve = !args.no_curves;
  mo.ax = args.ax.value_or(0.0);
  const std::size_t lines = shard.end - shard.begin;
  const int jobs = args.jobs;
  std::vector<std::unique_ptr<MapBuilder>> builders(in_flight_limit(jobs) + 1);
  std::vector<std::vector<MapPoint>> results(in_flight_limit(jobs));
  std::vector<MapPoint> all_nodes;  // kept only for --plot
  CsvWriter csv;
  csv.context(model_labels(model));
  JsonWriter json(2);
  std::optional<Output> out;
  out.emplace(args.output);
  if (json_format) {
    json.begin_object();
    json.key("plane").string(to_string(grid.plane));
    json.key("nodes").begin_array();
  } else {
    if (shard.sharded) {
      out->write(shard_first_line(shard, "lines", model.vehicle()));
      out->start_digest();
    }
    csv.header(map_table());
  }
  std::size_t solved = 0, empty = 0, bad_rows = 0, not_attempted = 0;
  Progress progress(lines, "map", "lines", args.quiet);
  std::mutex builders_mutex;
  auto builder_for = [&](int worker) -> MapBuilder& {
    std::lock_guard<std::mutex> lock(builders_mutex);
    auto& b = builders[static_cast<std::size_t>(worker) % builders.size()];
    if (!b) b = std::make_unique<MapBuilder>(model, mo);
    return *b;
  };
  std::atomic<std::size_t> skipped{0};
  auto work = [&](std::size_t k, int worker) {
    std::vector<MapPoint>& r = results[k % results.size()];
    r.clear();
    if (interrupt_flag().load()) {
      ++skipped;
      return;
    }
    builder_for(worker).line(grid, shard.begin + k, r);
  };
  auto write_point = [&](const MapPoint& p) {
    const bool ok = json_format ? write_row(json, map_table(), p) : csv.row(map_table(), p);
    if (!ok) ++bad_rows;
  };
  auto done = [&](std::size_t k) {
    progress.count();
    std::vector<MapPoint>& r = results[k % results.size()];
    for (const MapPoint& p : r) {
      if (p.status == MapStatus::interrupted) {  // never attempted: not a result
        ++not_attempted;
        continue;
      }
      (p.status == MapStatus::solved ? solved : empty) += 1;
      write_point(p);
    }
    if (!args.plot.empty()) all_nodes.insert(all_nodes.end(), r.begin(), r.end());
    r.clear();
    out->write(json_format ? json.take() : csv.take());
  };
  parallel_for(lines, jobs, work, done);
  progress.finish();

  MapBoundaries boundaries;
  if (last_slice && !args.no_curves && !interrupt_flag().load()) {
    MapBuilder b(model, mo);
    boundaries = b.boundaries(grid);
  }
  if (json_format) {
    json.end_array();
    json.key("fold").begin_array();
    for (const MapPoint& p : boundaries.fold) write_point(p);
    json.end_array();
    json.key("stability").begin_array();
    for (const MapPoint& p : boundaries.stability) write_point(p);
    json.end_array();
    json.key("edge").begin_array();
    for (const MapPoint& p : boundaries.edge) write_point(p);
    json.end_array();
    json.key("fold_note").string(boundaries.fold_note);
    json.key("stability_note").string(boundaries.stability_note);
    json.key("edge_note").string(boundaries.edge_note);
    json.end_object();
    out->write(json.take());
  } else {
    for (const MapPoint& p : boundaries.fold) write_point(p);
    for (const MapPoint& p : boundaries.stability) write_point(p);
    for (const MapPoint& p : boundaries.edge) write_point(p);
    out->write(csv.take());
  }
  const bool interrupted = interrupt_flag().load();
  if (shard.sharded) out->write(shard_last_line(shard, interrupted, !boundaries.complete || bad_rows > 0, *out));
  out->commit();

  std::string summary = "cornering map: ";
  if (shard.sharded) summary += "shard " + args.shard + ": ";
  summary += to_string(grid.plane);
  summary += " " + std::to_string(grid.first.size()) + " x " + std::to_string(lines) + " nodes, " +
             std::to_string(solved) + " with a steady state, " + std::to_string(empty) + " without";
  if (last_slice && !args.no_curves) {
    summary += "; limit curve " + std::to_string(boundaries.fold.size()) + " points, stability curve " +
               std::to_string(boundaries.stability.size()) + " points";
    if (grid.plane == MapPlane::steer_speed) summary += ", edge " + std::to_string(boundaries.edge.size()) + " points";
  }
  summary += "; " + format_duration(progress.elapsed());
  std::cerr << message_line(summary) << "\n";
  if (last_slice && !args.no_curves && !args.quiet) {
    std::cerr << "  limit: " << message_line(boundaries.fold_note) << "\n  stability: "
              << message_line(boundaries.stability_note) << "\n";
    if (grid.plane == MapPlane::steer_speed) std::cerr << "  edge: " << message_line(boundaries.edge_note) << "\n";
  }
  if (bad_rows > 0) std::cerr << "cornering map: " << bad_rows << " rows held a value that is not finite; not written\n";
  if (interrupted) {
    std::cerr << "cornering map: interrupted; every line solved so far was written";
    if (skipped > 0) std::cerr << " (" << skipped.load() << " of " << lines << " lines not started)";
    if (not_attempted > 0) std::cerr << "; " << not_attempted << " nodes of the lines in progress were not attempted";
    std::cerr << "\n";
    return kInterrupted;
  }
  if (!args.plot.empty()) {
    SteadyStateMap m;
    m.grid = grid;
    m.nodes = std::move(all_nodes);
    m.boundaries = std::move(boundaries);
    try {
      PlotOptions po;
      po.cancel = &interrupt_flag();
      plot_map(model, m, args.plot, po);
    } catch (const PlotError& e) {
      const ExitCode code = e.kind() == PlotError::Kind::bad_input    ? kUsageError
                            : e.kind() == PlotError::Kind::interrupted ? kInterrupted
                                                                       : kIoError;
      throw Failure(code, "--plot " + printable_line(args.plot) + ": " + e.what());
    }
  }
  // Nodes without a steady state are part of the answer (the map says where
  // none exists); a curve cut short by the numerics is not.
  return boundaries.complete && bad_rows == 0 ? kOk : kNoSteadyState;
}

}  // namespace

Command add_map(CLI::App& app) {
  auto args = std::make_shared<MapArgs>();
  CLI::App* sub = app.add_subcommand(
      "map", "Every steady state over two inputs: the MAP over (steer, speed), or the handling surface over (ay, speed) "
             "or (ay, radius), with the limit and stability curves (CSV)");
  sub->add_option("--steer-deg", args->steer_deg, "Steer angles [deg]: A:B:N (N values from A to B) or a list")
      ->delimiter(',')
      ->type_name("A:B:N");
  sub->add_option("--speed", args->speed, "Speeds [m/s]: one grid line each; A:B:N or a list")
      ->delimiter(',')
      ->type_name("A:B:N");
  sub->add_option("--radius", args->radius, "Turning radii [m]: A:B:N or a list")->delimiter(',')->type_name("A:B:N");
  sub->add_option("--ay", args->ay, "Lateral accelerations [m/s^2]: A:B:N or a list")->delimiter(',')->type_name("A:B:N");
  add_model_options(*sub, args->model);
  sub->add_option("-o,--output", args->output, "Output file; - for standard output")
      ->default_str("-")
      ->type_name("FILE");
  sub->add_option("--format", args->format,
                  "csv: one row per node and curve point (kind = node, fold, stability, edge); json: {plane, nodes, "
                  "fold, stability, edge, fold_note, stability_note, edge_note}")
      ->check(CLI::IsMember({"csv", "json"}))
      ->default_str("csv")
      ->type_name("FORMAT");
  sub->add_option("--plot", args->plot,
                  "Also draw the map into FILE.png or FILE.svg: level curves of rho and beta with the limit and "
                  "stability curves (steer or radius by speed), or the handling surface with three manoeuvres (ay planes)")
      ->type_name("FILE");
  sub->add_flag("--no-curves", args->no_curves, "Nodes only: do not trace the limit, stability and edge curves");
  sub->add_option("--ax", args->ax,
                  "The longitudinal acceleration A [m/s^2] held on every speed line (quasi-steady states; < 0 needs "
                  "[brakes]); no stability curve then")
      ->type_name("A");
  sub->add_option("--jobs", args->jobs, "Threads for the grid lines; 0: all cores")
      ->check(CLI::Range(0, 1024))
      ->default_str("0")
      ->type_name("N");
  sub->add_option("--shard", args->shard,
                  "Run only the K-th of N balanced slices of the grid lines (the last slice adds the curves), for "
                  "`cornering merge` (CSV only)")
      ->type_name("K/N");
  sub->add_flag("--quiet", args->quiet, "No progress line; the summary line stays");
  return [sub, args]() -> int {
    (void)sub;
    return run_map(*args);
  };
}

}  // namespace cornering::cli
