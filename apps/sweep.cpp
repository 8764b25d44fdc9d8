// `cornering sweep`: whole handling curves, through their folds, as one CSV.
#include "commands.hpp"

#include "cornering/io/json.hpp"

#include <iostream>
#include <memory>
#include <mutex>
#include <optional>

namespace cornering::cli {

namespace {

/// Above this many curves a run reports only its incomplete curves, one line each.
constexpr std::size_t kMaxCurveLines = 10;

struct SweepArgs {
  ModelArgs model;
  ManoeuvreArgs manoeuvre;
  StudyArgs study;
  std::optional<double> ay_max;
  std::string output = "-";
  std::string plot;
  std::string metrics;
  std::vector<std::string> at_ay;
  std::string format = "csv";
};

/// A JSON value of JsonWriter, indented by `levels` more levels, without its
/// last newline: a curve object placed in the document's "curves" array.
void append_indented(std::string& into, const std::string& value, int levels) {
  const std::string pad(static_cast<std::size_t>(2 * levels), ' ');
  std::size_t at = 0;
  while (at < value.size()) {
    std::size_t end = value.find('\n', at);
    if (end == std::string::npos) end = value.size();
    if (at > 0) into += '\n';
    into += pad;
    into.append(value, at, end - at);
    at = end + 1;
  }
}

std::string curve_summary(int id, const Curve& c, const std::string& variant) {
  std::string s = "curve " + std::to_string(id) + " (" + describe(c.manoeuvre) + variant + "): " +
                  std::to_string(c.points.size()) + " points";
  const std::vector<double> folds = c.fold_ay();
  if (folds.empty()) {
    s += ", no fold";
  } else {
    s += folds.size() == 1 ? ", fold at ay =" : ", folds at ay =";
    for (std::size_t i = 0; i < folds.size(); ++i) s += (i ? ", " : " ") + format_double(folds[i]);
    s += " m/s^2";
  }
  s += "; stop: " + std::string(to_string(c.stop)) + " (" + c.stop_message + ")";
  if (!c.complete()) s += " -- INCOMPLETE";
  return s;
}

/// Checks every output before any work: distinct files, writable folders, a
/// picture name gnuplot can write.
void check_outputs(const ModelArgs& model_args, const std::string& output, const std::string& plot,
                   const MetricsRequest* metrics) {
  const bool curves = !output.empty();
  std::vector<NamedFile> outputs;
  if (curves) outputs.push_back({"-o", output});
  if (!plot.empty()) outputs.push_back({"--plot", plot});
  if (metrics) outputs.push_back({curves ? "--metrics" : "-o", metrics->output});
  check_distinct_files(model_inputs(model_args), outputs);
  if (curves) check_output_path_or_fail(output);
  if (metrics) check_output_path_or_fail(metrics->output);
  if (!plot.empty()) {
    try {
      check_plot_output(plot);
    } catch (const PlotError& e) {
      throw Failure(e.kind() == PlotError::Kind::bad_input ? kUsageError : kIoError, e.what());
    }
  }
}

/// What a run writes and how: the request, fixed before any work.
struct SweepPlan {
  const std::vector<Manoeuvre>& mans;
  const StudyArgs& study_args;
  const Study study;
  ModelOptions options;
  std::optional<double> ay_max;
  const std::string& output;
  const std::string& plot;
  const MetricsRequest* metrics;
  bool json;
  Table<MetricsRow> metrics_columns;
  // The work is one curve per item (variant i, manoeuvre m: curve id
  // i * mans.size() + m). With --shard K/N the items are the K-th of N
  // contiguous balanced slices.
  std::size_t total_curves;
  ShardRange shard;
  bool line_per_curve;  ///< one line per curve (a short run), else the progress line and the incomplete curves

  bool curves() const { return !output.empty(); }
  bool rows() const { return (curves() && !json) || !plot.empty(); }  ///< CSV rows: the output, the picture
  std::size_t run_curves() const { return shard.end - shard.begin; }
  const char* command() const { return curves() || !plot.empty() ? "sweep" : "metrics"; }
};

/// What one curve gives: its CSV rows, its JSON object, its metrics row and
/// the lines to report.
struct CurveResult {
  std::string rows;
  std::string json;  // the curve's object
  std::string metrics;
  std::string summary;
  std::size_t points = 0;
  bool incomplete = false;
  bool skipped = false;  // not started: interrupted before its turn
};

/// What a worker keeps from one curve to the next of the same variant: the
/// model's tracer (one KINSOL memory), its row writer (with the variant's
/// label and key columns) and the variant's fields.
class CurveWorker {
 public:
  explicit CurveWorker(const SweepPlan& plan) : plan_(plan), rows_(plan.study.keys) {}

  /// Traces curve `id` into `result`; its rows go out in result.rows, in
  /// the storage of `spare` when given (a buffer of an earlier curve).
  void trace(std::size_t id, CurveResult& result, std::optional<std::string> spare) {
    const std::size_t i = id / plan_.mans.size();
    const std::size_t m = id % plan_.mans.size();
    if (variant_ != i || !tracer_) start_variant(i);
    if (spare) rows_.reuse(std::move(*spare));
    const int curve_id = static_cast<int>(id);
    tracer_->trace(plan_.mans[m], curve_);
    if (plan_.json && plan_.curves()) write_json(curve_id, result);
    if (plan_.metrics) {
      const CurveMetrics cm = curve_metrics(*tracer_, curve_, plan_.metrics->at_ay);
      result.metrics = metrics_row(plan_.metrics_columns, MetricsRow(curve_id, cm, speeds_, gravity_), context_,
                                   plan_.metrics->json);
      if (interrupt_flag().load()) result.incomplete = true;
    }
    if (plan_.rows()) write_rows(curve_id, result);
    if (plan_.line_per_curve || !curve_.complete()) {
      result.summary += curve_summary(curve_id, curve_, description_) + "\n";
    }
    result.incomplete = result.incomplete || !curve_.complete();
    result.points = curve_.points.size();
    result.rows = rows_.take();
  }

 private:
  void start_variant(std::size_t i) {
    variant_ = static_cast<std::size_t>(-1);
    const Model model(plan_.study.vehicle(i, context_.values), plan_.options);
    gravity_ = model.vehicle().gravity;
    description_.clear();
    for (std::size_t k = 0; k < plan_.study.keys.size(); ++k) {
      description_ += ", " + plan_.study.keys[k] + " = " + format_double(context_.values[k]);
    }
    ContinuationOptions o;
    o.cancel = &interrupt_flag();
    o.ay_end = plan_.ay_max;
    if (!plan_.ay_max && model.tyre() != TyreModel::magic_formula) {
      o.ay_end = friction_limit_ay(model);  // linear tyres never fold
    }
    context_.labels = model_labels(model);
    context_.keys = plan_.study.keys;
    if (plan_.metrics) speeds_ = car_speeds(model);
    rows_.context(context_.labels);
    rows_.context(context_.values);
    tracer_ = std::make_unique<CurveTracer>(model, o);
    variant_ = i;
  }

  /// The curve's object of --format json: its own members, then its points.
  void write_json(int curve_id, CurveResult& result) {
    JsonWriter jw(3);
    jw.begin_object();
    write_members(jw, curve_summary_table(), CurveSummary{curve_id, &curve_}, context_);
    jw.key("points").begin_array();
    for (const CurvePoint& p : curve_.points) {
      if (!write_row(jw, curve_point_table(), p)) {
        result.summary += "cornering sweep: curve " + std::to_string(curve_id) + ": a value is not finite at ay = " +
                          format_double(p.state.ay) + " m/s^2; the point is not written\n";
        result.incomplete = true;
      }
    }
    jw.end_array().end_object();
    append_indented(result.json, jw.take(), 2);
  }

  void write_rows(int curve_id, CurveResult& result) {
    for (const CurvePoint& p : curve_.points) {
      if (!rows_.row(curve_table(), CurveRow{curve_id, &p})) {
        result.summary += "cornering sweep: curve " + std::to_string(curve_id) + ": a value is not finite at ay = " +
                          format_double(p.state.ay) + " m/s^2; the row is not written\n";
        result.incomplete = true;
      }
    }
  }

  const SweepPlan& plan_;
  std::size_t variant_ = static_cast<std::size_t>(-1);
  std::unique_ptr<CurveTracer> tracer_;
  CsvWriter rows_;
  RowContext context_;  // the variant's labels, keys and values
  std::string description_;
  double gravity_ = 9.81;
  CarSpeeds speeds_;  // the variant's car's own speeds (with --metrics)
  Curve curve_;
};

/// The outputs, written on the calling thread in curve order as the curves
/// are done: rows stream into their files (a temporary file, renamed when
/// complete), so a study of any size needs no copy of its whole CSV (but for
/// the picture, which keeps the rows it draws).
class SweepWriter {
 public:
  explicit SweepWriter(const SweepPlan& plan) : plan_(plan) {
    CsvWriter csv(plan.study.keys);
    csv.header(curve_table());
    if (plan.curves()) {
      out_ = std::make_unique<Output>(plan.output);
      // --format json: {"curves": [{curve_summary_table()'s members, "points": [{the CSV's columns}...]}...]}
      if (plan.json) {
        out_->write("{\n  \"curves\": [\n");
      } else {
        out_->write(shard_first_line(plan.shard, "curves", plan.study.base));
        out_->start_digest();
        out_->write(csv.text());
      }
    }
    if (plan.metrics) {
      metrics_out_ = std::make_unique<Output>(plan.metrics->output);
      if (plan.metrics->json) {
        metrics_out_->write("[\n");
      } else {
        metrics_out_->write(shard_first_line(plan.shard, "curves", plan.study.base));
        metrics_out_->start_digest();
        metrics_out_->write(metrics_csv_header(plan.metrics_columns, plan.study.keys));
      }
    }
    if (!plan.plot.empty()) picture_ = csv.text();  // only what the picture needs
  }

  /// The next curve's outputs.
  void write(const CurveResult& result) {
    if (out_ && plan_.json && !result.json.empty()) {
      out_->write(first_curve_ ? result.json : ",\n" + result.json);
      first_curve_ = false;
    } else if (out_ && !plan_.json) {
      out_->write(result.rows);
    }
    if (metrics_out_ && !result.metrics.empty()) {
      if (plan_.metrics->json) {  // each curve's object, joined into one array
        std::string row = result.metrics;
        if (!row.empty() && row.back() == '\n') row.pop_back();
        metrics_out_->write(first_metrics_row_ ? row : ",\n" + row);
        first_metrics_row_ = false;
      } else {
        metrics_out_->write(result.metrics);
      }
    }
    any_rows_ = any_rows_ || !result.rows.empty();
    if (!plan_.plot.empty()) picture_ += result.rows;
  }

  /// Completes the files (a shard's last line says whether it is whole) and commits them.
  void finish(bool interrupted, bool incomplete) {
    if (out_) {
      out_->write(plan_.json ? std::string(first_curve_ ? "  ]\n}\n" : "\n  ]\n}\n")
                             : shard_last_line(plan_.shard, interrupted, incomplete, *out_));
      out_->commit();
    }
    if (metrics_out_) {
      metrics_out_->write(plan_.metrics->json ? std::string(first_metrics_row_ ? "]\n" : "\n]\n")
                                              : shard_last_line(plan_.shard, interrupted, incomplete, *metrics_out_));
      metrics_out_->commit();
    }
  }

  bool any_rows() const { return any_rows_; }
  const std::string& picture_csv() const { return picture_; }

 private:
  const SweepPlan& plan_;
  std::unique_ptr<Output> out_, metrics_out_;
  bool first_curve_ = true, first_metrics_row_ = true;
  bool any_rows_ = false;
  std::string picture_;
};

/// How the run went, counted as the curves are done.
struct SweepTally {
  std::size_t points = 0;
  std::size_t incomplete_curves = 0;
  std::size_t skipped = 0;
  bool incomplete = false;
  std::vector<std::string> failed_variants;  // "key = value, ..." of each variant with an incomplete curve
  std::size_t last_failed = static_cast<std::size_t>(-1);
};

/// Counts curve `id`'s result and passes its lines on to the progress display.
void tally(const SweepPlan& plan, std::size_t id, const CurveResult& result, Progress& progress, SweepTally& t) {
  const std::size_t n = plan.study.size();
  const std::size_t i = id / plan.mans.size();
  t.points += result.points;
  t.incomplete_curves += result.incomplete && !result.skipped;
  std::size_t at = 0;
  while (at < result.summary.size()) {
    const std::size_t end = result.summary.find('\n', at);
    progress.note(result.summary.substr(at, end - at));
    at = end + 1;
  }
  t.skipped += result.skipped;
  if (!result.incomplete) return;
  t.incomplete = true;
  if (n > 1 && !result.skipped && i != t.last_failed) {
    std::vector<double> values;
    plan.study.design.values(i, values);
    std::string variant;
    for (std::size_t k = 0; k < plan.study.keys.size(); ++k) {
      variant += (k ? ", " : "") + plan.study.keys[k] + " = " + format_double(values[k]);
    }
    t.failed_variants.push_back(variant);
    t.last_failed = i;
  }
}

/// The lines on standard error after the run: the variants that did not
/// complete, a summary line (a study or a long run), an interruption.
void report(const SweepPlan& plan, const SweepTally& t, const Progress& progress, bool interrupted) {
  const std::size_t n = plan.study.size();
  if (!t.failed_variants.empty()) {
    std::cerr << "cornering sweep: " << t.failed_variants.size() << " of " << n << " variants did not complete:";
    constexpr std::size_t kListed = 20;
    for (std::size_t i = 0; i < t.failed_variants.size() && i < kListed; ++i) {
      std::cerr << "\n  " << message_line(t.failed_variants[i]);
    }
    if (t.failed_variants.size() > kListed) std::cerr << "\n  and " << t.failed_variants.size() - kListed << " more";
    std::cerr << "\n";
  }
  const std::size_t run_curves = plan.run_curves();
  if (!plan.line_per_curve) {  // a study or a long run: one line that says how it went
    const std::size_t traced = run_curves - t.skipped;
    std::string summary = std::string("cornering ") + plan.command() + ": ";
    if (plan.shard.sharded) summary += "shard " + plan.study_args.shard + ": ";
    summary += std::to_string(traced) + (traced == 1 ? " curve" : " curves");
    if (n > 1 && traced > 0) {
      const std::size_t first = plan.shard.begin / plan.mans.size();
      const std::size_t variants = (plan.shard.begin + traced - 1) / plan.mans.size() - first + 1;
      summary += " of " + std::to_string(variants) + (variants == 1 ? " variant" : " variants");
    }
    summary += ", " + std::to_string(t.points) + " points; ";
    summary += t.incomplete_curves == 0 ? std::string(plan.total_curves == 1 ? "complete" : "all complete")
                                        : std::to_string(t.incomplete_curves) + " incomplete";
    summary += "; " + format_duration(progress.elapsed());
    std::cerr << message_line(summary) << "\n";
  }
  if (interrupted) {
    std::cerr << "cornering sweep: interrupted; every point solved so far was written";
    if (t.skipped > 0) std::cerr << " (" << t.skipped << " of " << run_curves << " curves not started)";
    std::cerr << "\n";
  }
}

/// The picture, last: it never hides why the curves were cut short, so a
/// failed plot sets the exit code only when everything else succeeded.
int draw_picture(const SweepPlan& plan, const SweepWriter& writer, bool interrupted, int code) {
  if (interrupted) {
    std::cerr << "cornering sweep: interrupted, so no picture was drawn\n";
  } else if (!writer.any_rows()) {
    std::cerr << "cornering sweep: no point was solved, so no picture was drawn\n";
  } else {
    try {
      PlotOptions o;
      o.cancel = &interrupt_flag();
      plot_or_fail(writer.picture_csv(), plan.plot, o);
    } catch (const Failure& f) {
      std::cerr << "cornering: " << message_line(f.what());
      if (f.code() != kInterrupted) std::cerr << "; the CSV is written";
      std::cerr << "\n";
      if (code == kOk) code = f.code();
    }
  }
  return code;
}

}  // namespace

int run_sweep_curves(const ModelArgs& model_args, const std::vector<Manoeuvre>& mans, const StudyArgs& study_args,
                     std::optional<double> ay_max, const std::string& output, const std::string& plot,
                     const MetricsRequest* metrics, bool json) {
  const ModelOptions options = model_options(model_args);
  if (ay_max && !std::isfinite(*ay_max)) throw Failure(kUsageError, "--ay-max must be a finite number");
  check_outputs(model_args, output, plot, metrics);
  SweepPlan plan{mans,
                 study_args,
                 make_study(model_args, study_args),
                 options,
                 ay_max,
                 output,
                 plot,
                 metrics,
                 json,
                 metrics_table(metrics ? metrics->at_labels : std::vector<std::string>()),
                 0,
                 {},
                 false};
  plan.total_curves = plan.study.size() * mans.size();
  plan.shard = shard_range(study_args.shard, plan.total_curves);
  if (plan.shard.sharded && (json || (metrics && metrics->json) || !plot.empty())) {
    throw Failure(kUsageError, std::string("--shard writes CSV slices for `cornering merge`: ") +
                                   (plot.empty() ? "drop --format json" : "drop --plot (draw the merged CSV)"));
  }
  // One line per curve only for a short run; a study or a long list of
  // manoeuvres shows the progress line and reports its incomplete curves.
  plan.line_per_curve = plan.total_curves <= kMaxCurveLines && !study_args.quiet && !plan.shard.sharded;

  // Each curve is traced and formatted by a worker; the calling thread only
  // appends the finished text in curve order, so the output is the same for
  // any --jobs and no buffer grows with the run: a curve's rows are bounded
  // by its point budget, and each buffer goes back to the workers. A ring of
  // results: parallel_for keeps at most this many curves in flight.
  std::vector<CurveResult> results(in_flight_limit(study_args.jobs));
  std::vector<std::unique_ptr<CurveWorker>> workers(
      static_cast<std::size_t>(study_args.jobs > 0 ? study_args.jobs : default_jobs()));
  for (auto& w : workers) w = std::make_unique<CurveWorker>(plan);
  SweepWriter writer(plan);
  Progress progress(plan.run_curves(), plan.command(), "curves", study_args.quiet);
  SweepTally counts;
  // A curve's text goes from its worker to the calling thread, and the
  // buffer back to the next worker: no buffer grows from empty (copying
  // itself and faulting in fresh pages) for each curve.
  std::mutex spare_mutex;
  std::vector<std::string> spare;
  auto work = [&](std::size_t j, int worker) {
    CurveResult& result = results[j % results.size()];
    result = CurveResult{};
    if (interrupt_flag().load()) {
      result.incomplete = true;
      result.skipped = true;
      return;
    }
    std::optional<std::string> buffer;
    {
      std::lock_guard<std::mutex> lock(spare_mutex);
      if (!spare.empty()) {
        buffer = std::move(spare.back());
        spare.pop_back();
      }
    }
    workers[static_cast<std::size_t>(worker)]->trace(plan.shard.begin + j, result, std::move(buffer));
    progress.count();
  };
  auto done = [&](std::size_t j) {
    CurveResult& result = results[j % results.size()];
    writer.write(result);
    tally(plan, plan.shard.begin + j, result, progress, counts);
    {
      std::lock_guard<std::mutex> lock(spare_mutex);
      spare.push_back(std::move(result.rows));
    }
    result = CurveResult{};
  };
  parallel_for(plan.run_curves(), study_args.jobs, work, done);
  progress.finish();

  const bool interrupted = interrupt_flag().load();
  writer.finish(interrupted, counts.incomplete);
  report(plan, counts, progress, interrupted);
  const int code = interrupted ? kInterrupted : counts.incomplete ? kNoSteadyState : kOk;
  return plot.empty() ? code : draw_picture(plan, writer, interrupted, code);
}

Command add_sweep(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* sub = app.add_subcommand(
      "sweep", "Handling curves of one or more manoeuvres through their limit (one CSV, every curve)");
  add_manoeuvre_options(*sub, args->manoeuvre, true, true);
  add_model_options(*sub, args->model);
  sub->add_option("--ay-max", args->ay_max,
                  "Stop at this lateral acceleration [m/s^2]; default: follow the curve through its fold "
                  "(linear tyres, which never fold: the tyres' friction limit)")
      ->type_name("A");
  add_study_options(*sub, args->study);
  sub->add_option("-o,--output", args->output, "Output CSV file; - for standard output")
      ->default_str("-")
      ->type_name("FILE");
  sub->add_option("--format", args->format,
                  "csv: one row per point; json: {\"curves\": [{curve, manoeuvre, held, vehicle, differential, tyre, "
                  "the varied keys, stop, stop_message, complete, \"points\": [{the CSV columns}...]}...]}")
      ->check(CLI::IsMember({"csv", "json"}))
      ->default_str("csv")
      ->type_name("FORMAT");
  sub->add_option("--plot", args->plot, "Also draw the handling diagram into FILE.png or FILE.svg (gnuplot)")
      ->type_name("FILE");
  sub->add_option("--metrics", args->metrics,
                  "Also write the metrics table of `cornering metrics` (CSV) into FILE, from the same curves")
      ->type_name("FILE");
  sub->add_option("--at-ay", args->at_ay, "With --metrics: the ay of the per-ay metrics [m/s^2]")
      ->delimiter(',')
      ->type_name("A[,A...]");
  return [args]() -> int {
    if (!args->at_ay.empty() && args->metrics.empty()) throw Failure(kUsageError, "--at-ay needs --metrics FILE");
    MetricsRequest request;
    if (!args->metrics.empty()) {
      request.output = args->metrics;
      request.at_ay = parse_at_ay(args->at_ay, request.at_labels);
    }
    args->model.longitudinal = needs_longitudinal(args->manoeuvre);
    return run_sweep_curves(args->model, manoeuvres(args->manoeuvre, model_options(args->model).range), args->study,
                            args->ay_max, args->output, args->plot, args->metrics.empty() ? nullptr : &request,
                            args->format == "json");
  };
}

}  // namespace cornering::cli
