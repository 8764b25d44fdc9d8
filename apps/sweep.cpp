// `cornering sweep`: whole handling curves, through their folds, as one CSV.
#include "commands.hpp"

#include <iostream>
#include <memory>
#include <mutex>

namespace cornering::cli {

namespace {

struct SweepArgs {
  ModelArgs model;
  ManoeuvreArgs manoeuvre;
  StudyArgs study;
  std::optional<double> ay_max;
  std::string output = "-";
  std::string plot;
};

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

}  // namespace

int run_sweep_curves(const ModelArgs& model_args, const std::vector<Manoeuvre>& mans, const StudyArgs& study_args,
                     std::optional<double> ay_max, const std::string& output, const std::string& plot) {
  const ModelOptions options = model_options(model_args);
  if (ay_max && !std::isfinite(*ay_max)) throw Failure(kUsageError, "--ay-max must be a finite number");
  const Study study = make_study(model_args, study_args);
  check_output_path_or_fail(output);
  if (!plot.empty()) check_output_path_or_fail(plot);

  const std::size_t n = study.variants.size();
  std::vector<std::vector<Curve>> curves(n);
  std::vector<std::string> errors(n);
  Progress progress(n, "sweep");

  std::vector<std::string> extra_columns = study.keys;
  CsvWriter csv(extra_columns);
  csv.curve_header();
  int next_id = 0;
  bool incomplete = false;
  std::vector<std::string> failed_variants;

  auto work = [&](std::size_t i, int) {
    if (interrupt_flag().load()) return;
    const Model model(study.vehicles[i], options);
    ContinuationOptions o;
    o.cancel = &interrupt_flag();
    o.ay_end = ay_max;
    if (!ay_max && model.tyre() != TyreModel::magic_formula) {
      o.ay_end = friction_limit_ay(model);  // linear tyres never fold
    }
    CurveTracer tracer(model, o);
    curves[i].reserve(mans.size());
    for (const Manoeuvre& m : mans) curves[i].push_back(tracer.trace(m));
  };
  auto done = [&](std::size_t i) {
    progress.step();
    std::string variant;
    std::vector<std::string> extra;
    for (std::size_t k = 0; k < study.keys.size(); ++k) {
      variant += ", " + study.keys[k] + " = " + format_double(study.variants[i].values[k]);
      extra.push_back(format_double(study.variants[i].values[k]));
    }
    const double l = derive(study.vehicles[i]).l;
    bool variant_failed = false;
    for (const Curve& c : curves[i]) {
      const int id = next_id++;
      for (const CurvePoint& p : c.points) {
        if (!csv.curve_row(id, p, l, extra)) {
          std::cerr << "cornering sweep: curve " << id << ": a value is not finite at ay = "
                    << format_double(p.state.ay) << " m/s^2; the row is not written\n";
          incomplete = true;
        }
      }
      std::cerr << curve_summary(id, c, variant) << "\n";
      if (!c.complete()) {
        incomplete = true;
        variant_failed = true;
      }
    }
    if (curves[i].size() < mans.size()) {
      variant_failed = true;
      incomplete = true;
    }
    if (variant_failed && n > 1) failed_variants.push_back(variant.empty() ? "the vehicle" : variant.substr(2));
    curves[i].clear();
    curves[i].shrink_to_fit();
  };
  parallel_for(n, study_args.jobs, work, done);

  write(output, csv.text());
  if (!plot.empty()) plot_or_fail(csv.text(), plot, PlotOptions{});
  if (!failed_variants.empty()) {
    std::cerr << "cornering sweep: " << failed_variants.size() << " of " << n << " variants did not complete:";
    for (const std::string& v : failed_variants) std::cerr << "\n  " << v;
    std::cerr << "\n";
  }
  if (interrupt_flag().load()) {
    std::cerr << "cornering sweep: interrupted; every point solved so far was written\n";
    return kInterrupted;
  }
  return incomplete ? kNoSteadyState : kOk;
}

Command add_sweep(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* sub = app.add_subcommand(
      "sweep", "Handling curves of one or more manoeuvres through their limit (one CSV, every curve)");
  add_manoeuvre_options(*sub, args->manoeuvre, true);
  add_model_options(*sub, args->model);
  sub->add_option("--ay-max", args->ay_max,
                  "Stop at this lateral acceleration [m/s^2]; default: follow the curve through its fold "
                  "(linear tyres, which never fold: the tyres' friction limit)")
      ->type_name("A");
  add_study_options(*sub, args->study);
  sub->add_option("-o,--output", args->output, "Output CSV file; - for standard output")
      ->default_str("-")
      ->type_name("FILE");
  sub->add_option("--plot", args->plot, "Also draw the handling diagram into FILE.png or FILE.svg (gnuplot)")
      ->type_name("FILE");
  return [args]() -> int {
    return run_sweep_curves(args->model, manoeuvres(args->manoeuvre), args->study, args->ay_max, args->output,
                            args->plot);
  };
}

}  // namespace cornering::cli
