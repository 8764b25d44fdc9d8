// `cornering simulate`: a transient test of the equations of motion (CVODE),
// as in ISO 4138 (slow ramps) and ISO 7401 (step steer), written as a time
// history, with the cross-plot over the steady-state curve.
#include "commands.hpp"

#include <iostream>
#include <memory>

namespace cornering::cli {

namespace {

struct SimulateArgs {
  ModelArgs model;
  ManoeuvreArgs manoeuvre;
  std::optional<double> ramp_ay;
  std::optional<double> step_steer_deg;
  double ay_start = 0.5;
  std::optional<double> ay_end;
  std::optional<double> max_time;
  std::optional<double> output_interval;
  std::string output = "-";
  std::string plot;
};

/// The cross-plot: the run over the steady-state curve of the same car and
/// manoeuvre (ramps: the handling diagram; step steer: the yaw rate in time).
CurveTable cross_plot(const Model& model, const SimulationOptions& o, const SimulationResult& run,
                      const Manoeuvre& man) {
  CurveTable table;
  const double deg = degrees_from_radians(1.0);
  PlotSeries sim;
  sim.id = 1;
  sim.dashed = true;
  if (o.test == SimulationTest::step_steer) {
    table.y_column = "r";
    table.y_label = "yaw rate r [deg/s]";
    table.x_label = "time t [s]";
    sim.title = "simulated step steer";
    for (const SimulationSample& s : run.samples) sim.points.emplace_back(s.t, s.r * deg);
    if (!run.samples.empty()) {
      PlotSeries steady;
      steady.title = "final yaw rate";
      steady.points = {{0.0, run.samples.back().r * deg}, {run.samples.back().t, run.samples.back().r * deg}};
      table.series.push_back(steady);
    }
  } else {
    table.y_column = "delta_minus_l_rho";
    table.y_label = "δ − l/R [deg]";
    ContinuationOptions co;
    co.cancel = &interrupt_flag();
    if (model.tyre() != TyreModel::magic_formula) co.ay_end = friction_limit_ay(model);
    const Curve curve = trace_curve(model, man, co);
    PlotSeries steady;
    steady.title = "steady state, " + describe(man);
    for (const CurvePoint& p : curve.points) {
      steady.points.emplace_back(p.state.ay, p.state.delta_minus_l_rho * deg);
      if (p.kind == PointKind::fold && steady.before_fold == 0) {
        steady.before_fold = steady.points.size();
        table.folds.emplace_back(p.state.ay, p.state.delta_minus_l_rho * deg);
      }
    }
    table.series.push_back(steady);
    sim.title = "simulated ramp, " + format_short(o.ramp_ay) + " m/s^2 per s";
    for (const SimulationSample& s : run.samples) sim.points.emplace_back(s.ay, s.delta_minus_l_rho * deg);
  }
  table.series.push_back(sim);
  for (PlotSeries& s : table.series) s.base = s.title;  // a colour each
  return table;
}

int run_simulate(const SimulateArgs& args) {
  const std::vector<Manoeuvre> mans = manoeuvres(args.manoeuvre, model_options(args.model).range);
  const Manoeuvre man = mans.front();
  if (args.ramp_ay.has_value() == args.step_steer_deg.has_value()) {
    throw Failure(kUsageError, "give exactly one of --ramp-ay and --step-steer-deg");
  }
  SimulationOptions o;
  o.held = man.held;
  o.ay_start = args.ay_start;
  o.cancel = &interrupt_flag();
  if (args.step_steer_deg) {
    if (man.kind != ManoeuvreKind::constant_speed) {
      throw Failure(kUsageError, "--step-steer-deg needs --speed: the step starts from straight running at that speed");
    }
    o.test = SimulationTest::step_steer;
    o.step_steer = radians_from_degrees(*args.step_steer_deg);
    if (!std::isnormal(o.step_steer) || std::abs(*args.step_steer_deg) > 28.6) {
      throw Failure(kUsageError, "--step-steer-deg " + format_double(*args.step_steer_deg) +
                                     ": expected a steer angle with 0 < |D| <= 28.6 deg");
    }
    o.max_time = 5.0;
    o.output_interval = 0.002;
  } else {
    o.test = man.kind == ManoeuvreKind::constant_radius  ? SimulationTest::ramp_radius
             : man.kind == ManoeuvreKind::constant_steer ? SimulationTest::ramp_steer
                                                         : SimulationTest::ramp_speed;
    o.ramp_ay = *args.ramp_ay;
    if (!(o.ramp_ay > 0.0) || !std::isfinite(o.ramp_ay) || o.ramp_ay > 100.0) {
      throw Failure(kUsageError, "--ramp-ay " + format_double(o.ramp_ay) + ": expected a rate in (0, 100] m/s^2 per s");
    }
    // Long enough for the ramp to pass the tyres' limit, with a margin.
    o.max_time = 15.0 / o.ramp_ay + 10.0;
  }
  if (args.ay_end) o.ay_end = *args.ay_end;
  if (args.max_time) o.max_time = *args.max_time;
  if (args.output_interval) o.output_interval = *args.output_interval;
  const std::string why = o.invalid_reason();
  if (!why.empty()) throw Failure(kUsageError, why);

  check_outputs(args.model, args.output, args.plot);
  const Model model(load_vehicle(args.model), model_options(args.model));
  const SimulationResult run = simulate(model, o);

  CsvWriter csv;
  csv.simulation_header();
  int dropped = 0;
  for (const SimulationSample& s : run.samples) dropped += !csv.simulation_row(s);
  if (!run.samples.empty()) write(args.output, csv.text());

  std::string summary = "simulate (" + describe(man) + ", " +
                        (o.test == SimulationTest::step_steer
                             ? "step steer " + format_short(*args.step_steer_deg) + " deg"
                             : "ramp " + format_short(o.ramp_ay) + " m/s^2 per s") +
                        "): " + std::to_string(run.samples.size()) + " samples, " + std::to_string(run.steps) +
                        " CVODE steps";
  if (!run.samples.empty()) {
    summary += ", t = 0 to " + format_short(run.samples.back().t) + " s, ay " + format_short(run.samples.front().ay) +
               " to " + format_short(run.samples.back().ay) + " m/s^2";
  }
  if (o.test == SimulationTest::step_steer && std::isfinite(run.yaw_rate_response_time)) {
    summary += "; yaw rate: 90 % after " + format_short(run.yaw_rate_response_time, 4) + " s, overshoot " +
               format_short(100.0 * run.yaw_rate_overshoot, 3) + " %";
  }
  summary += "; stop: " + std::string(to_string(run.stop)) + " (" + run.message + ")";
  std::cerr << "cornering " << printable_line(summary) << "\n";
  if (dropped > 0) std::cerr << "cornering simulate: " << dropped << " samples held a non-finite value and were not written\n";
  if (interrupt_flag().load()) return kInterrupted;
  int code = run.complete() && dropped == 0 ? kOk : kNoSteadyState;
  if (!args.plot.empty() && !run.samples.empty()) {
    try {
      PlotOptions po;
      po.title = model.vehicle().name + ": " + (o.test == SimulationTest::step_steer ? "step steer" : "slow ramp") +
                 " over the steady state (" + std::string(to_string(model.differential())) + " differential)";
      plot_table_or_fail(cross_plot(model, o, run, man), args.plot, po);
    } catch (const Failure& f) {
      std::cerr << "cornering: " << printable_line(f.what()) << "\n";
      if (code == kOk) code = f.code();
    }
  }
  return code;
}

}  // namespace

Command add_simulate(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* sub = app.add_subcommand(
      "simulate", "A transient test of the equations of motion (CVODE): a slow ramp (ISO 4138) or a step steer (ISO 7401)");
  add_manoeuvre_options(*sub, args->manoeuvre, false);
  sub->add_option("--ramp-ay", args->ramp_ay,
                  "A slow ramp: ay grows at RATE [m/s^2 per s] (constant radius or steer: the speed rises; "
                  "constant speed: the steer)")
      ->type_name("RATE");
  sub->add_option("--step-steer-deg", args->step_steer_deg,
                  "A step steer of D [deg] from straight running at --speed, the drive torque held")
      ->type_name("D");
  sub->add_option("--ay-start", args->ay_start, "Ramps: the steady state they start from [m/s^2]")
      ->default_str("0.5")
      ->type_name("A");
  sub->add_option("--ay-end", args->ay_end, "Stop when |ay| reaches A [m/s^2]")->type_name("A");
  sub->add_option("--max-time", args->max_time, "Stop at this time [s] (default: ramps 15/RATE + 10, step 5)")
      ->type_name("S");
  sub->add_option("--output-interval", args->output_interval,
                  "Time between samples [s] (default: ramps 0.05, step 0.002)")
      ->type_name("S");
  add_model_options(*sub, args->model);
  sub->add_option("-o,--output", args->output, "Time-history CSV; - for standard output")
      ->default_str("-")
      ->type_name("FILE");
  sub->add_option("--plot", args->plot,
                  "Also draw the run over the steady-state curve (ramps: handling diagram; step: yaw rate) into "
                  "FILE.png or FILE.svg")
      ->type_name("FILE");
  return [args]() -> int { return run_simulate(*args); };
}

}  // namespace cornering::cli
