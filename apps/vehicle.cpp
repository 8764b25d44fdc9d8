// `cornering vehicle show`: the effective vehicle (the file with every --set
// and --differential applied) as a vehicle file that reads back to the same car.
#include "commands.hpp"

#include <memory>

namespace cornering::cli {

namespace {

struct VehicleArgs {
  ModelArgs model;
  std::string output = "-";
};

}  // namespace

Command add_vehicle(CLI::App& app) {
  auto args = std::make_shared<VehicleArgs>();
  CLI::App* vehicle = app.add_subcommand("vehicle", "Vehicle files: `vehicle show` prints the effective vehicle");
  vehicle->require_subcommand(1, 1);
  CLI::App* show = vehicle->add_subcommand(
      "show", "Print the vehicle, with every --set (and --differential) applied, as a valid vehicle file");
  add_vehicle_options(*show, args->model);
  show->add_option("--differential", args->model.differential,
                   "Replace the file's differential: locked, open or limited-slip")
      ->check(CLI::IsMember({"locked", "open", "limited-slip"}))
      ->type_name("KIND");
  show->add_option("-o,--output", args->output, "Output file; - for standard output")
      ->default_str("-")
      ->type_name("FILE");
  return [args]() -> int {
    check_distinct_files(model_inputs(args->model), {{"-o", args->output}});
    check_output_path_or_fail(args->output);
    Vehicle v = load_vehicle(args->model);
    if (!args->model.differential.empty()) {
      // The same spelling as the file's drivetrain.differential, checked the same way.
      try {
        v = apply_overrides(v, {{"drivetrain.differential", args->model.differential}},
                            args->model.vehicle.empty() ? kReferenceVehicleSource : args->model.vehicle,
                            "--differential");
      } catch (const VehicleFileError& e) {
        throw Failure(kVehicleError, e.what());
      }
    }
    write(args->output, vehicle_file_text(v));
    return kOk;
  };
}

}  // namespace cornering::cli
