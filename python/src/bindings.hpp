// What the two halves of the extension module share: a vehicle with the name
// its messages give it, and the modelling choices as the command line spells
// them.
#pragma once

#include <cornering/cornering.hpp>

#include <pybind11/pybind11.h>

#include <optional>
#include <string>

namespace cornering::python {

/// A vehicle and its source (a file's path, or the bundled file's name),
/// which messages name. Python's cornering.Vehicle.
struct PyVehicle {
  Vehicle vehicle;
  std::string source;
};

/// The options of the command line's add_model_options, by their names
/// (--tyre -> tyre, ...); empty strings and unset numbers are the defaults.
struct ModelChoices {
  std::string tyre = "magic-formula";
  std::string differential;  ///< empty: the vehicle's
  bool no_mz2_load_coupling = false;
  std::string stability = "motion";
  std::string kinematics;  ///< empty: linear, exact with .tir tyres
  std::optional<double> max_slip;
  std::optional<double> max_angle_deg;
  std::string pitch_transfer = "paper";  ///< or full
};

/// The ModelOptions the choices name (throws OptionsError naming the
/// keyword and what it takes). `longitudinal`: the quasi-steady model, which
/// the command line sets itself (not an option): solve, sweep and metrics
/// when ax != 0, gg always.
ModelOptions model_options(const ModelChoices& choices, bool longitudinal = false);

void bind_vehicle(pybind11::module_& m);
void bind_calls(pybind11::module_& m);
void bind_diagrams(pybind11::module_& m);  ///< ymd, gg

}  // namespace cornering::python
