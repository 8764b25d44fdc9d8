// `cornering solve`: steady states at the requested lateral accelerations.
#include "commands.hpp"

#include <iostream>
#include <memory>

namespace cornering::cli {

namespace {

struct SolveArgs {
  ModelArgs model;
  ManoeuvreArgs manoeuvre;
  StudyArgs study;
  std::vector<double> ay;
  std::string output = "-";
};

int run_solve(const SolveArgs& args) {
  const std::vector<Manoeuvre> mans = manoeuvres(args.manoeuvre);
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
  const Study study = make_study(args.model, args.study);
  check_output_path_or_fail(args.output);

  // One result list per variant, computed in parallel, written in order.
  const std::size_t n = study.variants.size();
  std::vector<std::vector<SolveResult>> results(n);
  auto work = [&](std::size_t i, int) {
    const Model model(study.vehicles[i], options);
    CurveTracer tracer(model);
    for (const Manoeuvre& man : mans) {
      std::vector<SolveResult> r = tracer.solve_on_branch(man, args.ay);
      results[i].insert(results[i].end(), r.begin(), r.end());
    }
  };
  CsvWriter csv(study.keys);
  csv.solve_header();
  int failures = 0;
  int solved = 0;
  Progress progress(n, "solve");
  auto done = [&](std::size_t i) {
    progress.step();
    std::vector<std::string> extra;
    std::string variant;
    for (std::size_t k = 0; k < study.keys.size(); ++k) {
      extra.push_back(format_double(study.variants[i].values[k]));
      variant += (k ? ", " : " (") + study.keys[k] + " = " + extra.back() + (k + 1 == study.keys.size() ? ")" : "");
    }
    const double l = derive(study.vehicles[i]).l;
    for (const SolveResult& r : results[i]) {
      if (!r.summary.converged()) {
        std::cerr << "cornering solve: " << r.summary.message << variant << "\n";
        ++failures;
      } else if (csv.solve_row(r.state, l, extra)) {
        ++solved;
      } else {
        std::cerr << "cornering solve: at ay = " << format_double(r.state.ay)
                  << " m/s^2 a reported value is not finite; the row is not written\n";
        ++failures;
      }
    }
    results[i].clear();
  };
  parallel_for(n, args.study.jobs, work, done);
  // Rows that solved are kept; when none did there is nothing to write.
  if (solved > 0) write(args.output, csv.text());
  return failures == 0 ? kOk : kNoSteadyState;
}

}  // namespace

Command add_solve(CLI::App& app) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* sub = app.add_subcommand("solve", "Steady states of one manoeuvre at given lateral accelerations (CSV)");
  add_manoeuvre_options(*sub, args->manoeuvre, false);
  sub->add_option("--ay", args->ay, "Lateral acceleration(s) [m/s^2], comma-separated")
      ->required()
      ->delimiter(',')
      ->type_name("A[,A...]");
  add_model_options(*sub, args->model);
  add_study_options(*sub, args->study);
  sub->add_option("-o,--output", args->output, "Output CSV file; - for standard output")
      ->default_str("-")
      ->type_name("FILE");
  return [sub, args]() -> int {
    (void)sub;
    return run_solve(*args);
  };
}

}  // namespace cornering::cli
