// The computing functions of the module, each the library calls of its
// command (apps/NAME.cpp) with the same defaults: the work runs without the
// GIL (run_released) and its results become numpy arrays afterwards
// (ColumnArrays), with the columns of the command's CSV.
#include "bindings.hpp"
#include "column_arrays.hpp"
#include "released.hpp"

#include <cornering/io/csv.hpp>

#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

namespace py = pybind11;

namespace cornering::python {

namespace {

template <class E>
std::string names_of() {
  std::string out;
  for (const E e : enum_values<E>()) {
    if constexpr (std::is_same_v<E, Differential>) {
      if (e == Differential::custom) continue;  // a law of a program's own is set in code
    }
    out += (out.empty() ? "" : ", ") + std::string(to_string(e));
  }
  return out;
}

template <class E>
E choice(const char* keyword, const std::string& text) {
  const std::optional<E> e = from_string<E>(text);
  if (!e) throw OptionsError(std::string(keyword) + "=" + text + ": expected one of " + names_of<E>());
  return *e;
}

/// A study of `vehicle`: its varied keys ("KEY=START:STOP:N", parse_vary) and design.
struct Study {
  std::vector<std::string> keys;
  StudyDesign design;
};

Study make_study(const std::vector<std::string>& vary) {
  Study s;
  std::vector<VaryRange> ranges;
  for (const std::string& v : vary) {
    try {
      ranges.push_back(parse_vary(v));
    } catch (const OptionsError& e) {
      throw OptionsError(std::string("vary ") + e.what());
    }
    if (std::find(s.keys.begin(), s.keys.end(), ranges.back().key) != s.keys.end()) {
      throw OptionsError("vary " + v + ": the key " + ranges.back().key + " is varied twice");
    }
    s.keys.push_back(ranges.back().key);
  }
  s.design = StudyDesign(ranges);
  return s;
}

/// True where the command line sets ModelArgs::longitudinal: ax != 0 (needs_longitudinal).
bool needs_longitudinal(std::optional<double> ax) { return ax && *ax != 0.0; }

/// The manoeuvres of --speed, --steer-deg or --radius: `kind` is which, the
/// values as the option takes them (steer in degrees, converted as the
/// command line converts them).
/// `ax`: the constant-speed manoeuvre's longitudinal acceleration (--ax),
/// checked as the command line checks it.
std::vector<Manoeuvre> manoeuvres(const std::string& kind, const std::vector<double>& values, const ModelRange& range,
                                  std::optional<double> ax = std::nullopt) {
  if (values.empty()) throw OptionsError(kind + ": expected at least one value");
  if (ax) {
    if (kind != "speed") {
      throw OptionsError("ax needs the constant-speed manoeuvre (speed): at constant steer or radius the speed "
                         "would change");
    }
    if (!std::isfinite(*ax) || std::abs(*ax) > 100.0) {
      throw OptionsError("ax=" + format_double(*ax) + ": expected an acceleration in [-100, 100] m/s^2");
    }
  }
  std::vector<Manoeuvre> out;
  for (double x : values) {
    Manoeuvre m;
    if (kind == "speed") {
      m = Manoeuvre::constant_speed(x, ax.value_or(0.0));
    } else if (kind == "steer_deg") {
      m = Manoeuvre::constant_steer(radians_from_degrees(x));
    } else if (kind == "radius") {
      m = Manoeuvre::constant_radius(x);
    } else {
      throw OptionsError("give exactly one of speed, steer_deg, radius");
    }
    if (const auto why = check(m, range)) throw OptionsError(kind + "=" + format_double(x) + ": " + *why);
    if (kind == "speed" && x > range.max_speed) {
      throw OptionsError("speed=" + format_double(x) + ": the speed must be within the model's range, <= " +
                         format_short(range.max_speed) + " m/s");
    }
    out.push_back(m);
  }
  return out;
}

py::dict table_result(ColumnArrays& columns) {
  py::dict d;
  d["columns"] = columns.to_python();
  d["dropped"] = columns.dropped();
  return d;
}

// ---- solve -------------------------------------------------------------

struct SolveWork {
  std::vector<std::vector<SolveResult>> answers;  // per variant
  std::vector<std::vector<double>> values;        // per variant: the varied keys' values
};

void fill_solve(const SolveWork& work, const std::vector<Manoeuvre>& mans, const std::vector<double>& ay,
                const std::vector<std::string>& keys, ColumnArrays& rows, ColumnArrays& failures);

py::dict solve(const PyVehicle& v, const ModelChoices& choices, const std::string& kind,
               const std::vector<double>& held, std::optional<double> ax, const std::vector<double>& ay,
               const std::vector<std::string>& vary, int jobs) {
  const ModelOptions options = model_options(choices, needs_longitudinal(ax));
  const std::vector<Manoeuvre> mans = manoeuvres(kind, held, options.range, ax);
  if (ay.empty()) throw OptionsError("ay: expected at least one lateral acceleration");
  for (const Manoeuvre& man : mans) {  // impossible requests, found before any work as the CLI finds them
    for (double a : ay) {
      if (auto why = check_ay(man, a)) throw OptionsError("ay=" + format_double(a) + " with " + kind + ": " + *why);
    }
  }
  const Study study = make_study(vary);
  ColumnArrays rows(solve_table(), study.keys);
  ColumnArrays failures(solve_failure_table(), study.keys, Formats::json);
  run_released([&](const std::atomic<bool>& cancel) {
    SolveWork w;
    w.answers.resize(study.design.size());
    w.values.resize(study.design.size());
    parallel_for(study.design.size(), jobs, [&](std::size_t i, int) {
      if (cancel.load()) return;
      const Model model(study.design.vehicle(v.vehicle, i, v.source, &w.values[i], "vary"), options);
      ContinuationOptions o;
      o.cancel = &cancel;
      CurveTracer tracer(model, o);
      for (const Manoeuvre& man : mans) {
        std::vector<SolveResult> r = tracer.solve_on_branch(man, ay);
        w.answers[i].insert(w.answers[i].end(), r.begin(), r.end());
      }
    });
    if (cancel.load()) return false;
    fill_solve(w, mans, ay, study.keys, rows, failures);
    return true;
  });
  py::dict out = table_result(rows);
  out["failures"] = failures.to_python();
  return out;
}

/// The rows of a solve and the requests that gave none, as `cornering solve` counts them.
void fill_solve(const SolveWork& work, const std::vector<Manoeuvre>& mans, const std::vector<double>& ay,
                const std::vector<std::string>& keys, ColumnArrays& rows, ColumnArrays& failures) {
  RowContext context;
  context.keys = keys;
  for (std::size_t i = 0; i < work.answers.size(); ++i) {
    context.values = work.values[i];
    for (std::size_t j = 0; j < work.answers[i].size(); ++j) {
      const SolveResult& r = work.answers[i][j];
      const SolveFailure request{mans[j / ay.size()], ay[j % ay.size()], r.summary.message};
      if (r.summary.status == SolveStatus::interrupted) continue;  // never attempted
      if (!r.summary.converged()) {
        failures.add(solve_failure_table(), request, context);
      } else if (!rows.add(solve_table(), r.state, context)) {
        const std::string message = "at ay = " + format_double(r.state.ay) +
                                    " m/s^2 a reported value is not finite; the row is not written";
        failures.add(solve_failure_table(), SolveFailure{request.manoeuvre, request.ay, message}, context);
      }
    }
  }
}

// ---- sweep and metrics ---------------------------------------------------

/// One curve of a sweep: what its rows need.
struct CurveWork {
  Curve curve;
  std::size_t variant = 0;
  std::shared_ptr<const RowContext> context;  // the variant's labels and values
  CurveMetrics metrics;
  std::shared_ptr<const CarSpeeds> speeds;
  double gravity = 9.81;
};

/// What a worker keeps from one curve to the next of the same variant (as
/// the CLI's CurveWorker): the model's tracer, the variant's context.
struct CurveWorker {
  std::size_t variant = static_cast<std::size_t>(-1);
  std::unique_ptr<CurveTracer> tracer;
  std::shared_ptr<const RowContext> context;
  std::shared_ptr<const CarSpeeds> speeds;
  double gravity = 9.81;
};

/// Traces every curve (variant i, manoeuvre m: curve id i * mans.size() + m)
/// and hands each to done(id, curve) in curve order, as it is finished. As
/// the CLI's sweep, the curves in flight sit in a ring of slots whose storage
/// is reused: no curve's points are kept after done(), and no fresh memory
/// is faulted in for each curve.
void trace_curves(const PyVehicle& v, const ModelOptions& options, const Study& study,
                  const std::vector<Manoeuvre>& mans, std::optional<double> ay_max, int jobs,
                  const std::vector<double>* at_ay, const std::atomic<bool>& cancel,
                  const std::function<void(std::size_t, const CurveWork&)>& done) {
  const std::size_t n = study.design.size() * mans.size();
  std::vector<CurveWork> curves(in_flight_limit(jobs));
  std::vector<CurveWorker> workers(static_cast<std::size_t>(jobs > 0 ? jobs : default_jobs()));
  parallel_for(n, jobs, [&](std::size_t id, int index) {
    if (cancel.load()) return;
    CurveWorker& w = workers[static_cast<std::size_t>(index)];
    const std::size_t i = id / mans.size();
    if (w.variant != i || !w.tracer) {  // start_variant of apps/sweep.cpp
      w.variant = static_cast<std::size_t>(-1);
      auto context = std::make_shared<RowContext>();
      const Model model(study.design.vehicle(v.vehicle, i, v.source, &context->values, "vary"), options);
      w.gravity = model.vehicle().gravity;
      ContinuationOptions o;
      o.cancel = &cancel;
      o.ay_end = ay_max;
      if (!ay_max && model.tyre() != TyreModel::magic_formula) o.ay_end = friction_limit_ay(model);
      context->labels = model_labels(model);
      context->keys = study.keys;
      w.speeds = at_ay ? std::make_shared<const CarSpeeds>(car_speeds(model)) : nullptr;
      w.context = std::move(context);
      w.tracer = std::make_unique<CurveTracer>(model, o);
      w.variant = i;
    }
    CurveWork& c = curves[id % curves.size()];
    w.tracer->trace(mans[id % mans.size()], c.curve);
    if (at_ay) c.metrics = curve_metrics(*w.tracer, c.curve, *at_ay);
    c.variant = i;
    c.context = w.context;
    c.speeds = w.speeds;
    c.gravity = w.gravity;
  }, [&](std::size_t id) {
    if (!cancel.load()) done(id, curves[id % curves.size()]);
  });
}

py::dict sweep(const PyVehicle& v, const ModelChoices& choices, const std::string& kind,
               const std::vector<double>& held, std::optional<double> ax, std::optional<double> ay_max,
               const std::vector<std::string>& vary, int jobs) {
  const ModelOptions options = model_options(choices, needs_longitudinal(ax));
  const std::vector<Manoeuvre> mans = manoeuvres(kind, held, options.range, ax);
  if (ay_max && !std::isfinite(*ay_max)) throw OptionsError("ay_max must be a finite number");
  const Study study = make_study(vary);
  // The arrays are filled without the GIL too: only making them Python objects needs it.
  ColumnArrays points(curve_table(), study.keys);
  ColumnArrays summaries(curve_summary_table(), study.keys, Formats::json);
  run_released([&](const std::atomic<bool>& cancel) {
    const std::size_t n = study.design.size() * mans.size();
    trace_curves(v, options, study, mans, ay_max, jobs, nullptr, cancel, [&](std::size_t id, const CurveWork& c) {
      const int curve_id = static_cast<int>(id);
      // Room for the whole run as the first curve suggests: the columns grow once, not by doubling.
      if (id == 0) points.reserve(c.curve.points.size() * n + c.curve.points.size() * n / 4);
      for (const CurvePoint& p : c.curve.points) points.add(curve_table(), CurveRow{curve_id, &p}, *c.context);
      summaries.add(curve_summary_table(), CurveSummary{curve_id, &c.curve}, *c.context);
    });
    return !cancel.load();
  });
  py::dict out = table_result(points);
  out["curves"] = summaries.to_python();
  return out;
}

py::dict metrics(const PyVehicle& v, const ModelChoices& choices, const std::string& kind,
                 const std::vector<double>& held, std::optional<double> ax, std::optional<double> ay_max,
                 const std::vector<double>& at_ay, const std::vector<std::string>& vary, int jobs) {
  const ModelOptions options = model_options(choices, needs_longitudinal(ax));
  const std::vector<Manoeuvre> mans = manoeuvres(kind, held, options.range, ax);
  if (ay_max && !std::isfinite(*ay_max)) throw OptionsError("ay_max must be a finite number");
  // The column suffixes: each ay in its shortest exact form, which is how
  // `--at-ay 4,2.5` names them when typed that way.
  std::vector<std::string> labels;
  for (double a : at_ay) {
    if (!std::isfinite(a) || std::abs(a) > 100.0) {
      throw OptionsError("at_ay=" + format_double(a) + ": expected a lateral acceleration in [-100, 100] m/s^2");
    }
    const std::string label = format_double(a);
    if (std::find(labels.begin(), labels.end(), label) != labels.end()) {
      throw OptionsError("at_ay=" + label + ": given twice");
    }
    labels.push_back(label);
  }
  const Study study = make_study(vary);
  const Table<MetricsRow> table = metrics_table(labels);
  ColumnArrays rows(table, study.keys);
  run_released([&](const std::atomic<bool>& cancel) {
    trace_curves(v, options, study, mans, ay_max, jobs, &at_ay, cancel, [&](std::size_t id, const CurveWork& c) {
      rows.add(table, MetricsRow(static_cast<long long>(id), c.metrics, *c.speeds, c.gravity), *c.context);
    });
    return !cancel.load();
  });
  return table_result(rows);
}

// ---- map -------------------------------------------------------------------

py::dict map(const PyVehicle& v, const ModelChoices& choices, const std::string& plane,
             const std::vector<double>& first, const std::vector<double>& second, std::optional<double> ax,
             bool no_curves, int jobs) {
  MapGrid grid;
  grid.plane = choice<MapPlane>("plane", plane);
  if (ax) {  // as apps/map.cpp's --ax
    if (!std::isfinite(*ax) || std::abs(*ax) > 100.0) {
      throw OptionsError("ax=" + format_double(*ax) + ": expected an acceleration in [-100, 100] m/s^2");
    }
    if (grid.plane == MapPlane::ay_radius) {
      throw OptionsError("ax needs speed lines (speed): at a held radius the speed would change");
    }
  }
  // As apps/map.cpp's grid_values: each value times its option's scale.
  const double first_scale = grid.plane == MapPlane::steer_speed ? radians_from_degrees(1.0) : 1.0;
  for (double x : first) grid.first.push_back(x * first_scale);
  grid.second = second;
  const ModelOptions options = model_options(choices, needs_longitudinal(ax));
  if (const std::string why = grid.invalid_reason(options.range); !why.empty()) throw OptionsError("map: " + why);
  if (grid.nodes() > 10'000'000) throw OptionsError("map: the grid has more than 10 million nodes");
  const Model model(v.vehicle, options);
  struct MapWork {
    std::vector<std::vector<MapPoint>> lines;
    MapBoundaries boundaries;
  };
  ColumnArrays rows(map_table(), {});
  const MapWork work = run_released([&](const std::atomic<bool>& cancel) {
    MapOptions mo;
    mo.continuation.cancel = &cancel;
    mo.cancel = &cancel;
    mo.fold_curve = mo.stability_curve = mo.edge_curve = !no_curves;
    mo.ax = ax.value_or(0.0);
    MapWork w;
    w.lines.resize(grid.second.size());
    std::vector<std::unique_ptr<MapBuilder>> builders(static_cast<std::size_t>(jobs > 0 ? jobs : default_jobs()));
    parallel_for(grid.second.size(), jobs, [&](std::size_t j, int worker) {
      if (cancel.load()) return;
      auto& b = builders[static_cast<std::size_t>(worker)];
      if (!b) b = std::make_unique<MapBuilder>(model, mo);
      b->line(grid, j, w.lines[j]);
    });
    if (!no_curves && !cancel.load()) w.boundaries = MapBuilder(model, mo).boundaries(grid);
    RowContext context;
    context.labels = model_labels(model);
    for (const std::vector<MapPoint>& line : w.lines) {
      for (const MapPoint& p : line) {
        if (p.status != MapStatus::interrupted) rows.add(map_table(), p, context);  // never attempted
      }
    }
    for (const auto* curve : {&w.boundaries.fold, &w.boundaries.stability, &w.boundaries.edge}) {
      for (const MapPoint& p : *curve) rows.add(map_table(), p, context);
    }
    w.lines.clear();
    return w;
  });
  py::dict out = table_result(rows);
  out["plane"] = std::string(to_string(grid.plane));
  out["fold_note"] = work.boundaries.fold_note;
  out["stability_note"] = work.boundaries.stability_note;
  out["edge_note"] = work.boundaries.edge_note;
  out["complete"] = work.boundaries.complete;
  return out;
}

// ---- simulate ----------------------------------------------------------------

py::dict simulate_run(const PyVehicle& v, const ModelChoices& choices, const std::string& kind, double held,
                      std::optional<double> ramp_ay, std::optional<double> step_steer_deg,
                      std::optional<double> step_time, std::optional<double> step_from_ay,
                      std::optional<double> ay_start, std::optional<double> ay_end, std::optional<double> max_time,
                      std::optional<double> output_interval) {
  const ModelOptions options = model_options(choices);
  const Manoeuvre man = manoeuvres(kind, {held}, options.range).front();
  if (ramp_ay.has_value() == step_steer_deg.has_value()) {
    throw OptionsError("give exactly one of ramp_ay and step_steer_deg");
  }
  SimulationOptions o;
  o.held = man.held;
  if (step_steer_deg) {
    if (ay_start || ay_end) throw OptionsError("ay_start and ay_end are a ramp's; a step steer runs to max_time");
    if (man.kind != ManoeuvreKind::constant_speed) {
      throw OptionsError("step_steer_deg needs speed: the step starts from a steady state at that speed");
    }
    o.test = SimulationTest::step_steer;
    o.step_steer = radians_from_degrees(*step_steer_deg);
    if (step_time) o.step_time = *step_time;
    if (step_from_ay) o.step_from_ay = *step_from_ay;
  } else {
    if (step_time || step_from_ay) throw OptionsError("step_time and step_from_ay are a step steer's; a ramp has none");
    o.test = man.kind == ManoeuvreKind::constant_radius  ? SimulationTest::ramp_radius
             : man.kind == ManoeuvreKind::constant_steer ? SimulationTest::ramp_steer
                                                         : SimulationTest::ramp_speed;
    o.ramp_ay = *ramp_ay;
    if (ay_start) o.ay_start = *ay_start;
    if (ay_end) o.ay_end = *ay_end;
  }
  o.max_time = max_time ? *max_time : default_max_time(o.test, o.ramp_ay);
  o.output_interval = output_interval ? *output_interval : default_output_interval(o.test);
  if (o.max_time / o.output_interval > 1e7) {
    throw OptionsError("max_time / output_interval makes more than 1e7 samples");
  }
  if (const std::string why = o.invalid_reason(); !why.empty()) throw OptionsError(why);
  const Model model(v.vehicle, options);
  ColumnArrays rows(simulation_table(), {});
  const SimulationResult run = run_released([&](const std::atomic<bool>& cancel) {
    SimulationOptions with_cancel = o;
    with_cancel.cancel = &cancel;
    SimulationResult r = simulate(model, with_cancel);
    for (const SimulationSample& s : r.samples) rows.add(simulation_table(), s, RowContext{});
    r.samples.clear();
    return r;
  });
  py::dict out = table_result(rows);
  out["stop"] = std::string(to_string(run.stop));
  out["message"] = run.message;
  out["complete"] = run.complete();
  out["steps"] = run.steps;
  if (o.test == SimulationTest::step_steer) {
    const StepResponse& r = run.response;
    py::dict response;
    auto number = [](double x) -> py::object { return std::isfinite(x) ? py::object(py::float_(x)) : py::none(); };
    response["measured"] = r.measured;
    response["why_not"] = r.why_not;
    response["yaw_rate_start"] = number(r.yaw_rate_start);
    response["yaw_rate_steady"] = number(r.yaw_rate_steady);
    response["response_time"] = number(r.response_time);
    response["peak_response_time"] = number(r.peak_response_time);
    response["overshoot"] = number(r.overshoot);
    out["response"] = response;
  }
  return out;
}

// ---- tyre --------------------------------------------------------------------

py::dict tyre(const std::optional<std::string>& tir, const PyVehicle* v, const std::string& axle,
              std::optional<std::vector<double>> fz, std::vector<double> kappa, std::vector<double> alpha_deg,
              std::optional<std::vector<double>> gamma_deg, std::optional<std::vector<double>> vx,
              const std::string& combined_slip) {
  // The subject and its defaults, as apps/tyre.cpp's subject_of.
  TyreSpec spec;
  double default_fz = 0.0, default_gamma = 0.0, default_vx = 20.0;
  if (tir) {
    if (v) throw OptionsError("tir evaluates a property file on its own: give it without vehicle and axle");
    spec.kind = TyreKind::property_file;
    spec.property_file = *tir;
    spec.property = std::make_shared<const MagicFormulaCoefficients>(read_tir_file(*tir));
    default_fz = spec.property->FNOMIN;
    default_vx = spec.property->LONGVL;
  } else {
    if (!v || (axle != "front" && axle != "rear")) {
      throw OptionsError("give tir=FILE, or vehicle= and axle='front' or 'rear' for a tyre of the vehicle");
    }
    const bool front = axle == "front";
    spec = front ? v->vehicle.front_tyre : v->vehicle.rear_tyre;
    const DerivedQuantities q = derive(v->vehicle);
    default_fz = front ? q.Fz0_1 : q.Fz0_2;
    default_gamma = -spec.camber;  // the left wheel (ISO-W inclination)
    default_vx = spec.kind == TyreKind::property_file ? spec.property->LONGVL : 20.0;
  }
  if (!combined_slip.empty()) {
    if (spec.kind != TyreKind::property_file) {
      throw OptionsError("combined_slip is for a tyre property file; this tyre is the isotropic Magic Formula");
    }
    const std::optional<CombinedSlip> c = combined_slip_from_string(combined_slip);
    if (!c) throw OptionsError("combined_slip=" + combined_slip + ": expected auto, magic-formula or friction-ellipse");
    spec.combined_slip = *c;
  }
  const double rad = radians_from_degrees(1.0);  // the list options' scale, as expand_value_list applies it
  const std::vector<double> loads = fz.value_or(std::vector<double>{default_fz});
  const std::vector<double> speeds = vx.value_or(std::vector<double>{default_vx});
  std::vector<double> alpha, gamma;
  for (double a : alpha_deg) alpha.push_back(a * rad);
  if (gamma_deg) {
    for (double g : *gamma_deg) gamma.push_back(g * rad);
  } else {
    gamma.push_back(default_gamma);
  }
  if (kappa.empty()) kappa.push_back(0.0);
  if (alpha.empty()) alpha.push_back(0.0);
  for (double f : loads) {
    if (!(f > 0.0 && f <= 1e6)) throw OptionsError("fz=" + format_double(f) + ": expected loads with 0 < Fz <= 1e6 N");
  }
  for (double s : speeds) {
    if (!(s > 0.0 && s <= 1e3)) throw OptionsError("vx=" + format_double(s) + ": expected speeds with 0 < Vx <= 1000 m/s");
  }
  for (double k : kappa) {
    if (!(k > -1.0 && k <= 100.0)) throw OptionsError("kappa=" + format_double(k) + ": expected -1 < kappa <= 100");
  }
  for (const auto* list : {&alpha, &gamma}) {
    for (double a : *list) {
      if (!(std::abs(a) < radians_from_degrees(90.0))) {
        throw OptionsError(std::string(list == &alpha ? "alpha_deg" : "gamma_deg") + "=" +
                           format_short(degrees_from_radians(a)) + ": expected angles with |angle| < 90 deg");
      }
    }
  }
  const double total = static_cast<double>(loads.size()) * static_cast<double>(speeds.size()) *
                       static_cast<double>(gamma.size()) * static_cast<double>(alpha.size()) *
                       static_cast<double>(kappa.size());
  if (total > 1e6) throw OptionsError("the lists ask for " + format_short(total) + " evaluations; at most 1000000");
  // Every combination; kappa varies fastest, then alpha, gamma, Vx and the load (as the CLI).
  ColumnArrays rows(tyre_table(), {});
  run_released([&](const std::atomic<bool>& cancel) {
    for (double f : loads) {
      for (double s : speeds) {
        for (double g : gamma) {
          for (double a : alpha) {
            for (double k : kappa) {
              if (cancel.load()) return false;
              rows.add(tyre_table(), evaluate_tyre(spec, f, k, a, g, s), RowContext{});
            }
          }
        }
      }
    }
    return true;
  });
  py::dict out = table_result(rows);
  out["warning"] = spec.combined_slip_warning();
  return out;
}

}  // namespace

ModelOptions model_options(const ModelChoices& c, bool longitudinal) {
  ModelOptions o;
  o.tyre = choice<TyreModel>("tyre", c.tyre);
  if (!c.differential.empty()) {
    const Differential d = choice<Differential>("differential", c.differential);
    if (d == Differential::custom) {
      throw OptionsError("differential=custom: expected one of " + names_of<Differential>());
    }
    o.differential = d;
  }
  o.mz2_load_coupling = !c.no_mz2_load_coupling;
  if (c.pitch_transfer == "full") {
    o.pitch_transfer = PitchTransfer::full;
  } else if (c.pitch_transfer != "paper") {
    throw OptionsError("pitch_transfer=" + c.pitch_transfer + ": expected one of paper, full");
  }
  o.longitudinal = longitudinal;
  o.stability = choice<StabilityCriterion>("stability", c.stability);
  if (!c.kinematics.empty()) o.kinematics = choice<SlipKinematics>("kinematics", c.kinematics);
  if (c.max_slip) o.range.max_abs_xi = *c.max_slip;
  if (c.max_angle_deg) o.range.max_abs_beta = o.range.max_abs_delta = radians_from_degrees(*c.max_angle_deg);
  if (const std::string why = o.range.invalid_reason(); !why.empty()) throw OptionsError(why);
  return o;
}

void bind_calls(py::module_& m) {
  py::class_<ModelChoices>(m, "ModelChoices", "The model options of every command (internal: built by cornering's functions).")
      .def(py::init([](std::string tyre, std::string differential, bool no_mz2_load_coupling, std::string stability,
                       std::string kinematics, std::optional<double> max_slip, std::optional<double> max_angle_deg,
                       std::string pitch_transfer) {
             ModelChoices c{std::move(tyre),       std::move(differential), no_mz2_load_coupling,
                            std::move(stability),  std::move(kinematics),   max_slip,
                            max_angle_deg,         std::move(pitch_transfer)};
             (void)model_options(c);  // checked here, named by keyword
             return c;
           }),
           py::arg("tyre") = "magic-formula", py::arg("differential") = "", py::arg("no_mz2_load_coupling") = false,
           py::arg("stability") = "motion", py::arg("kinematics") = "", py::arg("max_slip") = py::none(),
           py::arg("max_angle_deg") = py::none(), py::arg("pitch_transfer") = "paper");
  m.def("solve", &solve, py::arg("vehicle"), py::arg("model"), py::arg("kind"), py::arg("held"), py::arg("ax"),
        py::arg("ay"), py::arg("vary"), py::arg("jobs"));
  m.def("sweep", &sweep, py::arg("vehicle"), py::arg("model"), py::arg("kind"), py::arg("held"), py::arg("ax"),
        py::arg("ay_max"), py::arg("vary"), py::arg("jobs"));
  m.def("metrics", &metrics, py::arg("vehicle"), py::arg("model"), py::arg("kind"), py::arg("held"), py::arg("ax"),
        py::arg("ay_max"), py::arg("at_ay"), py::arg("vary"), py::arg("jobs"));
  m.def("map", &map, py::arg("vehicle"), py::arg("model"), py::arg("plane"), py::arg("first"), py::arg("second"),
        py::arg("ax"), py::arg("no_curves"), py::arg("jobs"));
  m.def("simulate", &simulate_run, py::arg("vehicle"), py::arg("model"), py::arg("kind"), py::arg("held"),
        py::arg("ramp_ay"), py::arg("step_steer_deg"), py::arg("step_time"), py::arg("step_from_ay"),
        py::arg("ay_start"), py::arg("ay_end"), py::arg("max_time"), py::arg("output_interval"));
  m.def("tyre", &tyre, py::arg("tir"), py::arg("vehicle"), py::arg("axle"), py::arg("fz"), py::arg("kappa"),
        py::arg("alpha_deg"), py::arg("gamma_deg"), py::arg("vx"), py::arg("combined_slip"));
}

}  // namespace cornering::python
