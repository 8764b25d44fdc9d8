#include "app.hpp"

namespace cornering::cli {

const char* command_list() { return "solve, sweep, metrics, map, ymd, gg, simulate, paper, plot, coeffs, tyre, vehicle, merge"; }

std::map<std::string, Command> build_app(CLI::App& app) {
  app.description("cornering " + std::string(cornering::version()) +
                  ": steady-state cornering of vehicles with a locked, open or limited-slip differential\n"
                  "(Frendo, Greco & Guiggiani, Vehicle System Dynamics 44(6), 2006). SI units in and out,\n"
                  "except where an option's name says otherwise (--steer-deg).");
  app.set_version_flag("--version", std::string("cornering ") + cornering::version());
  app.require_subcommand(0, 1);
  std::map<std::string, Command> commands;
  commands["solve"] = add_solve(app);
  commands["coeffs"] = add_coeffs(app);
  commands["sweep"] = add_sweep(app);
  commands["paper"] = add_paper(app);
  commands["plot"] = add_plot(app);
  commands["simulate"] = add_simulate(app);
  commands["tyre"] = add_tyre(app);
  commands["metrics"] = add_metrics(app);
  commands["vehicle"] = add_vehicle(app);
  commands["merge"] = add_merge(app);
  commands["map"] = add_map(app);
  commands["ymd"] = add_ymd(app);
  commands["gg"] = add_gg(app);
  return commands;
}

}  // namespace cornering::cli
