// `cornering coeffs`: the derived quantities of the linear theory (docs/model.md section 6).
#include "commands.hpp"

#include "cornering/json.hpp"

#include <cstdio>
#include <memory>

namespace cornering::cli {

namespace {

struct CoeffsArgs {
  ModelArgs model;
  std::string output = "-";
  std::string format = "text";
};

struct Row {
  const char* name;
  double value;
  const char* unit;
  const char* meaning;
};

int run_coeffs(const CoeffsArgs& args) {
  check_distinct_files(model_inputs(args.model), {{"-o", args.output}});
  check_output_path_or_fail(args.output);
  const Vehicle vehicle = load_vehicle(args.model);
  const DerivedQuantities q = derive(vehicle);
  const double deg_per_g = degrees_from_radians(q.K0 * vehicle.gravity);
  char k0_meaning[96];
  std::snprintf(k0_meaning, sizeof k0_meaning, "classical understeer gradient, eq. (33); %.3g deg/g", deg_per_g);
  const Row rows[] = {
      {"K0", q.K0, "s^2/m", k0_meaning},
      {"G", q.G, "s^2/m", "locked-differential xi coefficient, eq. (32)"},
      {"F", q.F, "m", "locked-differential curvature coefficient, eq. (32)"},
      {"C1", q.C1, "N/rad", "front tyre slip stiffness at static load, eq. (15)"},
      {"C2", q.C2, "N/rad", "rear tyre slip stiffness at static load, eq. (15)"},
      {"k1", q.k1, "1/rad", "front tyre dC/dFz at static load, eq. (15)"},
      {"k2", q.k2, "1/rad", "rear tyre dC/dFz at static load, eq. (15)"},
      {"B1", q.B1, "-", "front load-transfer coefficient, eq. (17)"},
      {"B2", q.B2, "-", "rear load-transfer coefficient, eq. (17)"},
      {"A", q.A, "N m^2/rad", "C2 t2^2 / 2, eq. (25)"},
      {"Cc", q.Cc, "kg m/rad", "k2 B2 m t2 (the paper's C), eq. (25)"},
  };
  std::string text;
  if (args.format == "json") {  // {"K0": ..., "G": ..., ...}: exact values, SI units as in the table
    JsonWriter json(1);
    json.begin_object();
    for (const Row& r : rows) json.key(r.name).number(r.value);
    json.end_object();
    text = json.text();
  } else if (args.format == "csv") {  // one header line of names, one line of exact values
    for (const Row& r : rows) text += std::string(&r == rows ? "" : ",") + r.name;
    text += '\n';
    for (const Row& r : rows) text += (&r == rows ? "" : ",") + format_double(r.value);
    text += '\n';
  } else {
    char line[256];
    for (const Row& r : rows) {
      std::snprintf(line, sizeof line, "%-3s %13.6g  %-10s %s\n", r.name, r.value, r.unit, r.meaning);
      text += line;
    }
  }
  write(args.output, text);
  return kOk;
}

}  // namespace

Command add_coeffs(CLI::App& app) {
  auto args = std::make_shared<CoeffsArgs>();
  CLI::App* sub = app.add_subcommand("coeffs", "Derived quantities of the linear theory: K0, G, F, C1, C2, ...");
  add_vehicle_options(*sub, args->model);
  sub->add_option("-o,--output", args->output, "Output file; - for standard output")->default_str("-")->type_name("FILE");
  sub->add_option("--format", args->format,
                  "text: a table with units and meanings; csv: a header of names and one row of values; json: "
                  "one object, {\"K0\": ..., ...} (SI units as in the table)")
      ->check(CLI::IsMember({"text", "csv", "json"}))
      ->default_str("text")
      ->type_name("FORMAT");
  return [args]() -> int { return run_coeffs(*args); };
}

}  // namespace cornering::cli
