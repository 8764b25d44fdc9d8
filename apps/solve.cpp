// `cornering solve`: steady states at the requested lateral accelerations.
#include "commands.hpp"

#include "cornering/io/json.hpp"

#include <atomic>
#include <iostream>
#include <memory>
#include <optional>

namespace cornering::cli {

namespace {

struct SolveArgs {
  ModelArgs model;
  ManoeuvreArgs manoeuvre;
  StudyArgs study;
  std::vector<std::string> ay_items;  ///< as typed: numbers or START:STOP:STEP
  std::vector<double> ay;
  std::string output = "-";
  std::string format = "csv";
};

/// A request that gave no row: a "failures" entry of --format json.
struct FailedRequest {
  SolveFailure failure;
  std::vector<double> values;  // the varied keys' values
};

int run_solve(const SolveArgs& args) {
  const std::vector<Manoeuvre> mans = manoeuvres(args.manoeuvre, model_options(args.model).range);
  for (double ay : args.ay) {
    if (!std::isfinite(ay)) throw Failure(kUsageError, "--ay " + format_double(ay) + ": expected finite numbers");
  }
  for (const Manoeuvre& man : mans) {  // impossible requests are usage errors, found before any work
    for (double ay : args.ay) {
      if (auto why = check_ay(man, ay)) {
        throw Failure(kUsageError, "--ay " + format_double(ay) + " with " + describe(man) + ": " + *why);
      }
    }
  }
  const ModelOptions options = model_options(args.model);
  check_distinct_files(model_inputs(args.model), {{"-o", args.output}});
  check_output_path_or_fail(args.output);
  const Study study = make_study(args.model, args.study);

  // One result list per variant, computed in parallel, written in order; a
  // ring of them, as parallel_for keeps only so many variants in flight.
  const std::size_t n = study.size();
  // --shard K/N: the K-th of N balanced slices of the variants.
  const ShardRange shard = shard_range(args.study.shard, n);
  const bool json_format = args.format == "json";
  if (shard.sharded && json_format) {
    throw Failure(kUsageError, "--shard writes CSV slices for `cornering merge`: drop --format json");
  }
  struct VariantResult {
    std::vector<SolveResult> answers;
    std::vector<double> values;  // the varied keys' values
  };
  std::vector<VariantResult> results(in_flight_limit(args.study.jobs));
  std::atomic<std::size_t> skipped{0};
  auto work = [&](std::size_t j, int) {
    const std::size_t i = shard.begin + j;
    VariantResult& result = results[j % results.size()];
    result.answers.clear();
    if (interrupt_flag().load()) {  // SIGINT/SIGTERM: keep what is solved, start nothing new
      ++skipped;
      return;
    }
    const Model model(study.vehicle(i, result.values), options);
    ContinuationOptions o;
    o.cancel = &interrupt_flag();
    CurveTracer tracer(model, o);
    for (const Manoeuvre& man : mans) {
      std::vector<SolveResult> r = tracer.solve_on_branch(man, args.ay);
      result.answers.insert(result.answers.end(), r.begin(), r.end());
    }
  };
  // --format json: {"rows": [one object per solved steady state, the CSV's
  // columns as members, then the varied keys], "failures": [{"manoeuvre",
  // "held", "ay", "message", the varied keys}]}.
  //
  // Rows stream into the output as variants finish (a temporary file renamed
  // when complete), so a study of any size holds no copy of its whole output.
  // A CSV is opened at its first solved row: when none solves there is no
  // file and nothing on standard output. A JSON document is always written
  // (its failures say why), so it is opened at once.
  CsvWriter csv(study.keys);
  RowContext context;  // the varied keys of the JSON rows
  context.keys = study.keys;
  JsonWriter json(2);
  std::vector<FailedRequest> failed;  // kept for the JSON document's "failures"
  std::optional<Output> out;
  if (json_format) {
    json.begin_object().key("rows").begin_array();
    out.emplace(args.output);
  } else if (shard.sharded) {  // a shard's file always exists: merge reads its first and last lines
    out.emplace(args.output);
    out->write(shard_first_line(shard, "variants", study.base));
    out->start_digest();
    csv.header(solve_table());
  } else {
    csv.header(solve_table());
  }
  int failures = 0;
  int solved = 0;
  std::size_t not_attempted = 0;
  const std::size_t run_variants = shard.end - shard.begin;
  Progress progress(run_variants, "solve", "variants", args.study.quiet);
  auto done = [&](std::size_t j) {
    progress.count();
    VariantResult& result = results[j % results.size()];
    if (result.answers.empty()) return;  // not started: interrupted
    std::string variant;
    for (std::size_t k = 0; k < study.keys.size(); ++k) {
      variant += (k ? ", " : " (") + study.keys[k] + " = " + format_double(result.values[k]) +
                 (k + 1 == study.keys.size() ? ")" : "");
    }
    csv.context(result.values);
    context.values = result.values;
    // The answers of every manoeuvre, each in the order of --ay.
    for (std::size_t j = 0; j < result.answers.size(); ++j) {
      const SolveResult& r = result.answers[j];
      const Manoeuvre& man = mans[j / args.ay.size()];
      const double ay = args.ay[j % args.ay.size()];
      if (r.summary.status == SolveStatus::interrupted) {  // never attempted: not a failure, not a row
        ++not_attempted;
      } else if (!r.summary.converged()) {
        progress.note("cornering solve: " + r.summary.message + variant);
        if (json_format) failed.push_back({{man, ay, r.summary.message}, result.values});
        ++failures;
      } else if (json_format ? write_row(json, solve_table(), r.state, context) : csv.row(solve_table(), r.state)) {
        ++solved;
      } else {
        const std::string message = "at ay = " + format_double(r.state.ay) +
                                    " m/s^2 a reported value is not finite; the row is not written";
        progress.note("cornering solve: " + message);
        if (json_format) failed.push_back({{man, ay, message}, result.values});
        ++failures;
      }
    }
    result.answers.clear();  // the slot keeps its capacity for the variant that takes it next
    if (json_format) {
      out->write(json.take());
    } else if (solved > 0 || shard.sharded) {
      if (!out) out.emplace(args.output);
      out->write(csv.text());
      csv.clear();
    }
  };
  parallel_for(run_variants, args.study.jobs, work, done);
  progress.finish();
  if (json_format) {
    // The document is completed even with no row: its failures say why.
    json.end_array().key("failures").begin_array();
    for (const FailedRequest& f : failed) {
      context.values = f.values;
      write_row(json, solve_failure_table(), f.failure, context);
    }
    json.end_array().end_object();
    out->write(json.take());
  }
  if (shard.sharded) out->write(shard_last_line(shard, interrupt_flag().load(), failures > 0, *out));
  if (out) out->commit();  // rows that solved are kept, also when others failed
  if (n > 1) {  // a study: one line that says how it went
    const std::size_t started = run_variants - skipped.load();
    std::string summary = "cornering solve: ";
    if (shard.sharded) summary += "shard " + args.study.shard + ": ";
    summary += std::to_string(solved) + " of " +
                          std::to_string(started * mans.size() * args.ay.size()) + " steady states solved";
    summary += " (" + std::to_string(started) + " variants)";
    if (failures > 0) summary += "; " + std::to_string(failures) + " failed";
    summary += "; " + format_duration(progress.elapsed());
    std::cerr << message_line(summary) << "\n";
  }
  if (interrupt_flag().load()) {
    std::cerr << "cornering solve: interrupted; every steady state solved so far was written";
    if (skipped > 0) std::cerr << " (" << skipped.load() << " of " << run_variants << " variants not started)";
    if (not_attempted > 0) std::cerr << "; " << not_attempted << " steady states were not attempted";
    std::cerr << "\n";
    return kInterrupted;
  }
  return failures == 0 ? kOk : kNoSteadyState;
}

}  // namespace

Command add_solve(CLI::App& app) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* sub = app.add_subcommand("solve", "Steady states of one manoeuvre at given lateral accelerations (CSV)");
  add_manoeuvre_options(*sub, args->manoeuvre, false, true);
  sub->add_option("--ay", args->ay_items,
                  "Lateral acceleration(s) [m/s^2], comma-separated, each a number or START:STOP:STEP")
      ->required()
      ->type_name("A[,A...]");
  add_model_options(*sub, args->model);
  add_study_options(*sub, args->study);
  sub->add_option("-o,--output", args->output, "Output file; - for standard output")
      ->default_str("-")
      ->type_name("FILE");
  sub->add_option("--format", args->format,
                  "csv: one row per steady state; json: {\"rows\": [{the CSV columns}...], \"failures\": [{" +
                      solve_failure_table().list(", ", "", Formats::json) + "}...]}")
      ->check(CLI::IsMember({"csv", "json"}))
      ->default_str("csv")
      ->type_name("FORMAT");
  return [sub, args]() -> int {
    (void)sub;
    try {
      args->ay = expand_value_list(args->ay_items, 1.0, 100000);
    } catch (const std::invalid_argument& e) {
      throw Failure(kUsageError, std::string("--ay ") + e.what());
    }
    args->model.longitudinal = needs_longitudinal(args->manoeuvre);
    return run_solve(*args);
  };
}

}  // namespace cornering::cli
