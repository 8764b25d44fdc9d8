// `cornering simulate`: a transient test of the equations of motion (CVODE),
// as in ISO 4138 (slow ramps) and ISO 7401 (step steer), written as a time
// history while it runs, with the cross-plot over the steady-state curve.
#include "commands.hpp"

#include <array>
#include <cmath>
#include <iostream>
#include <memory>

namespace cornering::cli {

namespace {

struct SimulateArgs {
  ModelArgs model;
  ManoeuvreArgs manoeuvre;
  std::optional<double> ramp_ay;
  std::optional<double> step_steer_deg;
  std::optional<double> step_time;
  std::optional<double> step_from_ay;
  std::optional<double> ay_start;  // ramps; 0.5 when not given
  std::optional<double> ay_end;
  std::optional<double> max_time;
  std::optional<double> output_interval;
  std::string output = "-";
  std::string plot;
};

constexpr double kDefaultAyStart = 0.5;   // [m/s^2]
constexpr double kMaxTime = 1e5;          // [s], SimulationOptions' bound
constexpr double kMinStepTime = 1e-3, kMaxStepTime = 1.0;  // [s], --step-time
constexpr double kMaxSamples = 1e7;

/// The points of a run for the cross-plot, bounded whatever its length: at
/// most kEven evenly spaced samples (when full, every other one is dropped
/// and the spacing doubles), and the last kTail samples whole, so that a loss
/// of control at the end of a long ramp keeps its detail.
class PlotTrace {
 public:
  void add(double x, double y) {
    if (count_ % stride_ == 0) {
      even_.push_back({count_, x, y});
      if (even_.size() == kEven) {
        for (std::size_t i = 0; 2 * i < even_.size(); ++i) even_[i] = even_[2 * i];
        even_.resize(kEven / 2);
        stride_ *= 2;
      }
    }
    tail_[count_ % kTail] = {count_, x, y};
    ++count_;
  }
  std::vector<std::pair<double, double>> points() const {
    const unsigned long long tail_begin = count_ > kTail ? count_ - kTail : 0;
    std::vector<std::pair<double, double>> out;
    for (const Point& p : even_) {
      if (p.index < tail_begin) out.emplace_back(p.x, p.y);
    }
    for (unsigned long long i = tail_begin; i < count_; ++i) out.emplace_back(tail_[i % kTail].x, tail_[i % kTail].y);
    return out;
  }

 private:
  static constexpr std::size_t kEven = 4096, kTail = 1024;
  struct Point {
    unsigned long long index = 0;
    double x = 0.0, y = 0.0;
  };
  std::vector<Point> even_;
  std::array<Point, kTail> tail_{};
  unsigned long long count_ = 0, stride_ = 1;
};

/// The cross-plot: the run over the steady-state curve of the same car and
/// manoeuvre (ramps: the handling diagram; step steer: the yaw rate in time).
CurveTable cross_plot(const Model& model, const SimulationOptions& o, const SimulationResult& run,
                      const PlotTrace& trace, const Manoeuvre& man) {
  CurveTable table;
  const double deg = degrees_from_radians(1.0);
  PlotSeries sim;
  sim.id = 1;
  sim.dashed = true;
  sim.points = trace.points();
  if (o.test == SimulationTest::step_steer) {
    table.y_column = "r";
    table.y_label = "yaw rate r [deg/s]";
    table.x_label = "time t [s]";
    sim.title = "simulated step steer";
    if (run.response.steady_found) {
      PlotSeries steady;
      steady.title = "steady state at the final steer angle";
      const double r = run.response.yaw_rate_steady * deg;
      steady.points = {{0.0, r}, {run.last.t, r}};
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
  }
  table.series.push_back(sim);
  for (PlotSeries& s : table.series) s.base = s.title;  // a colour each
  return table;
}

/// "--max-time 20" when given, else what the default is.
std::string max_time_words(const SimulateArgs& args, const SimulationOptions& o) {
  if (args.max_time) return "--max-time " + format_double(*args.max_time);
  return "the default run of " + format_short(o.max_time) + " s";
}

/// Options that contradict each other are refused, naming both: none is
/// ignored. Then the values' ranges.
SimulationOptions simulation_options(const SimulateArgs& args, const Manoeuvre& man) {
  if (args.ramp_ay.has_value() == args.step_steer_deg.has_value()) {
    throw Failure(kUsageError, "give exactly one of --ramp-ay and --step-steer-deg");
  }
  SimulationOptions o;
  o.held = man.held;
  o.cancel = &interrupt_flag();
  if (args.step_steer_deg) {
    if (args.ay_start) {
      throw Failure(kUsageError, "--ay-start is where a ramp starts; --step-steer-deg starts from straight running, "
                                 "or give --step-from-ay A for a step from the steady turn at A");
    }
    if (args.ay_end) {
      throw Failure(kUsageError, "--ay-end ends a ramp; --step-steer-deg runs to --max-time and is measured there");
    }
    if (man.kind != ManoeuvreKind::constant_speed) {
      throw Failure(kUsageError, "--step-steer-deg needs --speed: the step starts from a steady state at that speed");
    }
    o.test = SimulationTest::step_steer;
    o.step_steer = radians_from_degrees(*args.step_steer_deg);
    if (!std::isnormal(o.step_steer) || std::abs(*args.step_steer_deg) > 28.6) {
      throw Failure(kUsageError, "--step-steer-deg " + format_double(*args.step_steer_deg) +
                                     ": expected a steer angle with 0 < |D| <= 28.6 deg");
    }
    if (args.step_time) {
      if (!(*args.step_time >= kMinStepTime && *args.step_time <= kMaxStepTime)) {
        throw Failure(kUsageError, "--step-time " + format_double(*args.step_time) +
                                       ": expected a rise time in [0.001, 1] s (ISO 7401: 0.05 to 0.15 s)");
      }
      o.step_time = *args.step_time;
    }
    if (args.step_from_ay) {
      if (!std::isfinite(*args.step_from_ay)) {
        throw Failure(kUsageError, "--step-from-ay " + format_double(*args.step_from_ay) +
                                       ": expected a finite lateral acceleration [m/s^2]");
      }
      o.step_from_ay = *args.step_from_ay;
    }
    o.max_time = default_max_time(o.test, o.ramp_ay);
    o.output_interval = default_output_interval(o.test);
  } else {
    if (args.step_time) {
      throw Failure(kUsageError, "--step-time is the rise time of --step-steer-deg's steer; --ramp-ay has none");
    }
    if (args.step_from_ay) {
      throw Failure(kUsageError, "--step-from-ay is where --step-steer-deg starts; a ramp (--ramp-ay) starts at "
                                 "--ay-start");
    }
    o.test = man.kind == ManoeuvreKind::constant_radius  ? SimulationTest::ramp_radius
             : man.kind == ManoeuvreKind::constant_steer ? SimulationTest::ramp_steer
                                                         : SimulationTest::ramp_speed;
    o.ramp_ay = *args.ramp_ay;
    if (!(o.ramp_ay > 0.0) || !std::isfinite(o.ramp_ay) || o.ramp_ay > 100.0) {
      throw Failure(kUsageError, "--ramp-ay " + format_double(o.ramp_ay) + ": expected a rate in (0, 100] m/s^2 per s");
    }
    o.ay_start = args.ay_start.value_or(kDefaultAyStart);
    if (!std::isfinite(o.ay_start) || o.ay_start == 0.0) {
      throw Failure(kUsageError, "--ay-start " + format_double(o.ay_start) + ": expected a finite ay [m/s^2], not 0");
    }
    if (man.kind != ManoeuvreKind::constant_speed && o.ay_start * man.held < 0.0) {
      // At constant radius or steer the turn's direction is the held value's sign.
      const bool radius = man.kind == ManoeuvreKind::constant_radius;
      throw Failure(kUsageError, "--ay-start " + format_double(o.ay_start) + " turns the other way from " +
                                     (radius ? "--radius " + format_short(man.held)
                                             : "--steer-deg " + format_short(degrees_from_radians(man.held))) +
                                     ", which sets the turn's direction: give --ay-start " +
                                     format_double(std::copysign(o.ay_start, man.held)));
    }
    if (args.ay_end && !(*args.ay_end > std::abs(o.ay_start))) {
      throw Failure(kUsageError, "--ay-end " + format_double(*args.ay_end) + " is not above the ramp's start, " +
                                     (args.ay_start ? "--ay-start " + format_double(o.ay_start)
                                                    : format_short(kDefaultAyStart) + " m/s^2 (--ay-start's default)") +
                                     ": the ramp starts there and |ay| only grows");
    }
    o.max_time = default_max_time(o.test, o.ramp_ay);
  }
  if (args.ay_end) {
    if (!(*args.ay_end > 0.0)) {
      throw Failure(kUsageError, "--ay-end " + format_double(*args.ay_end) + ": expected an |ay| > 0 [m/s^2]");
    }
    o.ay_end = *args.ay_end;
  }
  if (args.max_time) {
    if (!(*args.max_time > 0.0 && *args.max_time <= kMaxTime)) {
      throw Failure(kUsageError, "--max-time " + format_double(*args.max_time) + ": expected a time in (0, 1e5] s");
    }
    o.max_time = *args.max_time;
  }
  if (args.output_interval) {
    if (!(*args.output_interval > 0.0) || !std::isfinite(*args.output_interval)) {
      throw Failure(kUsageError, "--output-interval " + format_double(*args.output_interval) + ": expected a time > 0 [s]");
    }
    if (*args.output_interval > o.max_time) {
      throw Failure(kUsageError, "--output-interval " + format_double(*args.output_interval) + " is longer than " +
                                     max_time_words(args, o));
    }
    if (o.max_time / *args.output_interval > kMaxSamples) {
      throw Failure(kUsageError, "--output-interval " + format_double(*args.output_interval) + " over " +
                                     max_time_words(args, o) + " makes more than 1e7 samples");
    }
    o.output_interval = *args.output_interval;
  } else if (o.max_time / o.output_interval > kMaxSamples) {
    throw Failure(kUsageError, max_time_words(args, o) + " at the default --output-interval " +
                                   format_short(o.output_interval) + " makes more than 1e7 samples");
  }
  const std::string why = o.invalid_reason();
  if (!why.empty()) throw Failure(kUsageError, why);
  return o;
}

int run_simulate(const SimulateArgs& args) {
  if (args.model.pitch_transfer == "full") {
    throw Failure(kUsageError, "--pitch-transfer full: simulate runs the equations of motion of the paper's model, "
                               "whose loads have the paper's pitch balance (drop the option)");
  }
  const std::vector<Manoeuvre> mans = manoeuvres(args.manoeuvre, model_options(args.model).range);
  const Manoeuvre man = mans.front();
  const SimulationOptions o = simulation_options(args, man);
  const bool step = o.test == SimulationTest::step_steer;

  check_outputs(args.model, args.output, args.plot);
  const Model model(load_vehicle(args.model), model_options(args.model));

  // The CSV is written while the run goes, in chunks, into an output that
  // appears whole at the end (or, for "-", streams); the picture keeps a
  // bounded trace. Nothing grows with the run's length.
  constexpr std::size_t kChunk = 1 << 20;
  std::unique_ptr<Output> out;  // opened at the first sample: a run that cannot start writes no file
  CsvWriter csv;
  PlotTrace trace;
  const bool plotting = !args.plot.empty();
  const double deg = degrees_from_radians(1.0);
  int dropped = 0;
  auto sink = [&](const SimulationSample& s) {
    if (!out) {
      out = std::make_unique<Output>(args.output);
      csv.header(simulation_table());
    }
    dropped += !csv.row(simulation_table(), s);
    if (csv.text().size() >= kChunk) {
      out->write(csv.text());
      csv.clear();
    }
    if (plotting) {
      if (step) {
        trace.add(s.t, s.r * deg);
      } else {
        trace.add(s.ay, s.delta_minus_l_rho * deg);
      }
    }
  };
  const SimulationResult run = simulate(model, o, sink);
  if (out) {
    out->write(csv.text());
    out->commit();
  }

  std::string summary = "simulate (" + describe(man) + ", " +
                        (step ? "step steer " + format_short(*args.step_steer_deg) + " deg over " +
                                    format_short(o.step_time) + " s from " +
                                    (o.step_from_ay == 0.0 ? std::string("straight running")
                                                           : "the steady turn at ay = " + format_short(o.step_from_ay) +
                                                                 " m/s^2") +
                                    ", speed held"
                              : "ramp " + format_short(o.ramp_ay) + " m/s^2 per s") +
                        "): " + std::to_string(run.sample_count) + " samples, " + std::to_string(run.steps) +
                        " CVODE steps";
  if (run.sample_count > 0) {
    summary += ", t = 0 to " + format_short(run.last.t) + " s, ay " + format_short(run.first.ay) + " to " +
               format_short(run.last.ay) + " m/s^2";
  }
  const StepResponse& response = run.response;
  if (step && response.measured) {
    // ISO 7401's values, on the change from the start, against the steady
    // state at the final steer angle (StepResponse, simulation.hpp).
    summary += "; yaw rate to the steady " + format_short(response.yaw_rate_steady * deg, 4) +
               " deg/s: response time " + format_short(response.response_time, 4) + " s, peak response time " +
               (std::isfinite(response.peak_response_time) ? format_short(response.peak_response_time, 4) + " s"
                                                           : std::string("none")) +
               ", overshoot " + format_short(100.0 * response.overshoot, 3) + " %";
  }
  summary += "; stop: " + std::string(to_string(run.stop)) + " (" + run.message + ")";
  std::cerr << "cornering " << message_line(summary) << "\n";
  if (step && !response.measured && run.sample_count > 0 && !interrupt_flag().load()) {  // else the stop says why
    std::cerr << "cornering simulate: no step-steer metrics: " << message_line(response.why_not) << "\n";
  }
  if (dropped > 0) std::cerr << "cornering simulate: " << dropped << " samples held a non-finite value and were not written\n";
  if (interrupt_flag().load()) return kInterrupted;
  // A step's metrics are its answer: none (no settled response) is exit 4.
  int code = run.complete() && dropped == 0 && (!step || response.measured) ? kOk : kNoSteadyState;
  if (plotting && run.sample_count > 0) {
    try {
      PlotOptions po;
      po.title = model.vehicle().name + ": " + (step ? "step steer" : "slow ramp") + " over the steady state (" +
                 std::string(to_string(model.differential())) + " differential)";
      plot_table_or_fail(cross_plot(model, o, run, trace, man), args.plot, po);
    } catch (const Failure& f) {
      std::cerr << "cornering: " << message_line(f.what()) << "\n";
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
                  "A step steer (ISO 7401) of D [deg] at --speed, the speed held: the summary gives the yaw rate's "
                  "response time, peak response time and overshoot against the steady state at the final steer "
                  "angle (exit 4 when the response does not settle to it)")
      ->type_name("D");
  sub->add_option("--step-time", args->step_time, "Step steer: the steer's rise time [s], in [0.001, 1]")
      ->default_str("0.05")
      ->type_name("S");
  sub->add_option("--step-from-ay", args->step_from_ay,
                  "Step steer: start from the steady turn at ay = A [m/s^2] at --speed (0: straight running); the "
                  "steer steps by D from its steer angle")
      ->default_str("0")
      ->type_name("A");
  sub->add_option("--ay-start", args->ay_start, "Ramps: the steady state they start from [m/s^2]")
      ->default_str("0.5")
      ->type_name("A");
  sub->add_option("--ay-end", args->ay_end, "Ramps: stop when |ay| reaches A [m/s^2], above --ay-start")->type_name("A");
  sub->add_option("--max-time", args->max_time,
                  "Stop at this time [s], at most 1e5 (default: ramps 15/RATE + 10, capped at 1e5; step 5)")
      ->type_name("S");
  sub->add_option("--output-interval", args->output_interval,
                  "Time between samples [s] (default: ramps 0.05, step 0.002)")
      ->type_name("S");
  add_model_options(*sub, args->model);
  sub->add_option("-o,--output", args->output, "Time-history CSV, written as the run goes; - for standard output")
      ->default_str("-")
      ->type_name("FILE");
  sub->add_option("--plot", args->plot,
                  "Also draw the run over the steady-state curve (ramps: handling diagram; step: yaw rate) into "
                  "FILE.png or FILE.svg")
      ->type_name("FILE");
  return [args]() -> int { return run_simulate(*args); };
}

}  // namespace cornering::cli
