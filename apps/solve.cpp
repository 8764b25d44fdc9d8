// `cornering solve`: steady states at the requested lateral accelerations.
#include "commands.hpp"

#include <iostream>
#include <memory>

namespace cornering::cli {

namespace {

struct SolveArgs {
  ModelArgs model;
  ManoeuvreArgs manoeuvre;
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
  const Model model(load_vehicle(args.model), options);
  check_output_path_or_fail(args.output);

  CurveTracer tracer(model);
  CsvWriter csv;
  csv.solve_header();
  int failures = 0;
  int solved = 0;
  for (const Manoeuvre& man : mans) {
    const std::vector<SolveResult> results = tracer.solve_on_branch(man, args.ay);
    for (const SolveResult& r : results) {
      if (!r.summary.converged()) {
        std::cerr << "cornering solve: " << r.summary.message << "\n";
        ++failures;
        continue;
      }
      if (csv.solve_row(r.state, model.derived().l)) {
        ++solved;
      } else {
        std::cerr << "cornering solve: at ay = " << format_double(r.state.ay)
                  << " m/s^2 a reported value is not finite; the row is not written\n";
        ++failures;
      }
    }
  }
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
  sub->add_option("-o,--output", args->output, "Output CSV file; - for standard output")
      ->default_str("-")
      ->type_name("FILE");
  return [sub, args]() -> int {
    (void)sub;
    return run_solve(*args);
  };
}

}  // namespace cornering::cli
