// The whole public API of the cornering library, in one include.
//
//   #include <cornering/cornering.hpp>
//   cornering::Model model(cornering::reference_vehicle());
//   cornering::Curve curve = cornering::trace_curve(model, cornering::Manoeuvre::constant_speed(20.0));
#pragma once

#include "cornering/continuation.hpp"
#include "cornering/csv.hpp"
#include "cornering/differential.hpp"
#include "cornering/json.hpp"
#include "cornering/linear_theory.hpp"
#include "cornering/load_transfer.hpp"
#include "cornering/manoeuvre.hpp"
#include "cornering/model.hpp"
#include "cornering/output.hpp"
#include "cornering/plot.hpp"
#include "cornering/solver.hpp"
#include "cornering/stability.hpp"
#include "cornering/steady_state.hpp"
#include "cornering/steady_state_result.hpp"
#include "cornering/study.hpp"
#include "cornering/system.hpp"
#include "cornering/tyre.hpp"
#include "cornering/vehicle.hpp"
#include "cornering/vehicle_file.hpp"
#include "cornering/version.hpp"
