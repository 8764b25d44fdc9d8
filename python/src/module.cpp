// _cornering: the extension module under the Python package `cornering`
// (python/cornering/__init__.py), which gives it its notebook shape.
//
// The library's exceptions become Python exceptions with the library's
// message: cornering::Error -> Error, VehicleFileError and TirFileError ->
// VehicleError (a vehicle or tyre file, or a key of one, that cannot be
// used), OptionsError -> OptionsError. Numerical outcomes are not exceptions
// in the library; the package raises NoSteadyState where a command exits 4.
#include "bindings.hpp"

#include <cornering/version.hpp>

namespace py = pybind11;

PYBIND11_MODULE(_cornering, m) {
  using namespace cornering;
  m.doc() = "The cornering library (C++); use it through the package `cornering`.";
  // The classes live as long as the interpreter: never destroyed (a static
  // py::object would be released after the interpreter is gone).
  static auto* error = new py::exception<Error>(m, "Error", PyExc_RuntimeError);
  static auto* vehicle_error = new py::exception<VehicleFileError>(m, "VehicleError", error->ptr());
  static auto* options_error = new py::exception<OptionsError>(m, "OptionsError", error->ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const TirFileError& e) {
      PyErr_SetString(vehicle_error->ptr(), e.what());
    } catch (const VehicleFileError& e) {
      PyErr_SetString(vehicle_error->ptr(), e.what());
    } catch (const OptionsError& e) {
      PyErr_SetString(options_error->ptr(), e.what());
    } catch (const Error& e) {
      PyErr_SetString(error->ptr(), e.what());
    }
  });
  m.attr("version") = CORNERING_VERSION_STRING;
  python::bind_vehicle(m);
  python::bind_calls(m);
  python::bind_diagrams(m);
}
