// cornering.Vehicle: a vehicle file read and checked by the library, and
// changed key by key exactly as --set changes it (apply_overrides).
#include "bindings.hpp"

#include <pybind11/stl.h>

#include <utility>
#include <vector>

namespace py = pybind11;

namespace cornering::python {

namespace {

/// A Python value as the text of a --set value: a number in its shortest
/// exact form (so 0.1 is the double 0.1, as on the command line), a bool as
/// TOML's true/false, a str as it is.
std::string override_text(const std::string& key, const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value)) return format_double(value.cast<double>());
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  // numpy scalars and anything else that is a number
  if (py::hasattr(value, "__float__")) return format_double(value.cast<double>());
  throw OptionsError(key + ": expected a number, a bool or a str, got " +
                     std::string(py::str(value.get_type().attr("__name__"))));
}

std::vector<KeyOverride> overrides_of(const py::dict& items) {
  std::vector<KeyOverride> out;
  for (const auto& [key, value] : items) {
    const std::string k = py::str(key);
    out.emplace_back(k, override_text(k, value));
  }
  return out;
}

PyVehicle with_overrides(const PyVehicle& v, const std::vector<KeyOverride>& overrides) {
  if (overrides.empty()) return v;
  return {apply_overrides(v.vehicle, overrides, v.source, "set"), v.source};
}

}  // namespace

void bind_vehicle(py::module_& m) {
  py::class_<PyVehicle>(m, "Vehicle",
                        "A vehicle, as a vehicle file gives it (docs/vehicle-file.md): every key required, typed and\n"
                        "range-checked. Make one with Vehicle.load(path) or Vehicle.builtin(name); change it with\n"
                        "with_(**{key: value}) (a new vehicle) or set(key, value) (this one), which take the keys of\n"
                        "--set and check them as --set does.")
      .def_static(
          "load", [](const std::string& path) { return PyVehicle{read_vehicle_file(path), path}; }, py::arg("path"),
          "The vehicle of a vehicle file (TOML). Raises VehicleError for a file that cannot be used.")
      .def_static(
          "builtin",
          [](const std::string& name) {
            const std::string source = name == "compact_rwd" ? std::string(kReferenceVehicleSource)
                                                             : data_directory() + "/vehicles/" + name + ".toml";
            return PyVehicle{bundled_vehicle(name), source};
          },
          py::arg("name") = "compact_rwd",
          "A bundled vehicle by name (data/vehicles/NAME.toml; see builtin_names()). compact_rwd is the\n"
          "CLI's default car. Raises VehicleError for an unknown name.")
      .def_static("builtin_names", &bundled_vehicles, "The names of the bundled vehicles, sorted.")
      .def_static("keys", &vehicle_keys, "Every dotted key a vehicle file holds, in file order.")
      .def_static("derived_keys", &derived_vehicle_keys,
                  "The keys no file holds that set/with_ take too (body.wheelbase, body.front_weight_fraction).")
      .def(
          "with_",
          [](const PyVehicle& v, const py::kwargs& items) {
            std::vector<KeyOverride> overrides = overrides_of(items);
            py::gil_scoped_release release;  // a custom tyre is evaluated by validate(): no Python in it
            return with_overrides(v, overrides);
          },
          "A new vehicle with keys changed: v.with_(**{\"rear_axle.roll_stiffness\": 30000}). Keys and checks\n"
          "are those of --set; the values are SI (as in the file). Raises VehicleError for a bad key or value.")
      .def(
          "set",
          [](PyVehicle& v, const std::string& key, const py::object& value) {
            const std::vector<KeyOverride> overrides = {{key, override_text(key, value)}};
            v = with_overrides(v, overrides);  // unchanged when it throws
          },
          py::arg("key"), py::arg("value"),
          "Changes one key of this vehicle, as --set KEY=VALUE does; raises VehicleError (and leaves the\n"
          "vehicle unchanged) for a bad key or value.")
      .def(
          "get", [](const PyVehicle& v, const std::string& key) { return vehicle_value(v.vehicle, key); },
          py::arg("key"), "The value of a numeric key (SI), derived keys too. Raises VehicleError for an unknown key.")
      .def(
          "has_key", [](const PyVehicle& v, const std::string& key) { return vehicle_has_key(v.vehicle, key); },
          py::arg("key"), "Whether the vehicle has the key (an absent [limited_slip] table has none).")
      .def("to_toml", [](const PyVehicle& v) { return vehicle_file_text(v.vehicle); },
           "The vehicle as the text of a vehicle file that reads back to the same car.")
      .def_property_readonly("name", [](const PyVehicle& v) { return v.vehicle.name; }, "The vehicle file's name key.")
      .def_property_readonly("source", [](const PyVehicle& v) { return v.source; },
                             "Where the vehicle came from: the file's path, or the bundled file's name.")
      .def_property_readonly("differential", [](const PyVehicle& v) { return std::string(to_string(v.vehicle.differential)); },
                             "The vehicle's differential: locked, open or limited-slip.")
      .def("__repr__", [](const PyVehicle& v) {
        return "<cornering.Vehicle " + v.vehicle.name + " from " + v.source + ">";
      });
}

}  // namespace cornering::python
