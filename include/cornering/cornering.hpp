// The whole public API of the cornering library, in one include.
//
//   #include <cornering/cornering.hpp>
//   cornering::Model model(cornering::reference_vehicle());
//   cornering::Curve curve = cornering::trace_curve(model, cornering::Manoeuvre::constant_speed(20.0));
//
// The core (library cornering::cornering): vehicle, tyres, differentials,
// model, manoeuvres, steady states, solver, continuation, maps, simulation,
// parameter studies, vehicle and tyre files. The outputs (library
// cornering::io): columns, CSV, JSON, output files, plots. No header this one
// includes brings Eigen (tyres/autodiff_tyre.hpp, which is not included here,
// does); the templated equations are in cornering/internal/.
#pragma once

#include "cornering/io/columns.hpp"
#include "cornering/io/table.hpp"
#include "cornering/continuation/continuation.hpp"
#include "cornering/io/csv.hpp"
#include "cornering/drivetrain/differential.hpp"
#include "cornering/drivetrain/differential_law.hpp"
#include "cornering/enums.hpp"
#include "cornering/error.hpp"
#include "cornering/io/input_file.hpp"
#include "cornering/io/io_enums.hpp"
#include "cornering/io/json.hpp"
#include "cornering/steady_state/linear_theory.hpp"
#include "cornering/gg/gg.hpp"
#include "cornering/map/map.hpp"
#include "cornering/continuation/metrics.hpp"
#include "cornering/steady_state/manoeuvre.hpp"
#include "cornering/vehicle/model.hpp"
#include "cornering/vehicle/model_range.hpp"
#include "cornering/io/output.hpp"
#include "cornering/plot/plot.hpp"
#include "cornering/dynamics/simulation.hpp"
#include "cornering/steady_state/solver.hpp"
#include "cornering/steady_state/steady_state.hpp"
#include "cornering/study/study.hpp"
#include "cornering/io/text.hpp"
#include "cornering/tyres/tir_file.hpp"
#include "cornering/tyres/tyre.hpp"
#include "cornering/tyres/tyre_interface.hpp"
#include "cornering/vehicle/vehicle.hpp"
#include "cornering/vehicle/vehicle_file.hpp"
#include "cornering/vehicle/bundled.hpp"
#include "cornering/version.hpp"
#include "cornering/ymd/ymd.hpp"
