// Helpers shared by the solver and the continuation driver (internal).
#pragma once

#include "cornering/stability.hpp"
#include "cornering/steady_state_result.hpp"
#include "cornering/system.hpp"
#include "engine.hpp"

#include <string>

namespace cornering::detail {

std::string format_number(double x);
std::string kinsol_flag_name(int flag);
/// Why the corrector failed: a physical limit, or KINSOL's flag and the residual.
std::string failure_reason(const CorrectorOutcome& out, double tolerance);
/// "at ay = ... m/s^2: <failure_reason>"
std::string failure_message(const CorrectorOutcome& out, double ay, double tolerance);

/// The reported state at the engine's cached point (no re-evaluation).
template <class Diff>
SteadyState state_at_cache(const Engine<Diff>& engine) {
  const auto& system = engine.system();
  const Kinematics<double> k = system.unpack(engine.cached_point());
  SteadyState s = make_steady_state(system.manoeuvre(), k, engine.forces());
  s.stable = lateral_stability(system.model(), k).stable;
  return s;
}

}  // namespace cornering::detail
