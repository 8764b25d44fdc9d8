// The enums' names and values (enums.hpp). A new enumerator goes into its
// enum's list here and into its to_string.
#include "cornering/enums.hpp"

namespace cornering {

std::string_view to_string(TyreKind k) {
  switch (k) {
    case TyreKind::isotropic_magic_formula: return "isotropic-magic-formula";
    case TyreKind::property_file: return "property-file";
    case TyreKind::custom: return "custom";
  }
  return "?";
}

std::string_view to_string(TyreSide s) { return s == TyreSide::right ? "right" : "left"; }

std::string_view to_string(StabilityCriterion c) { return c == StabilityCriterion::spin_held ? "spin-held" : "motion"; }

std::string_view to_string(SolveStatus s) {
  switch (s) {
    case SolveStatus::converged: return "converged";
    case SolveStatus::not_converged: return "not-converged";
    case SolveStatus::infeasible: return "infeasible";
    case SolveStatus::invalid_request: return "invalid-request";
    case SolveStatus::beyond_limit: return "beyond-limit";
    case SolveStatus::outside_range: return "outside-range";
    case SolveStatus::interrupted: return "interrupted";
  }
  return "?";
}

std::string_view to_string(Feasibility::Code c) {
  switch (c) {
    case Feasibility::Code::ok: return "ok";
    case Feasibility::Code::wheel_lift: return "wheel-lift";
    case Feasibility::Code::friction_exhausted: return "friction-exhausted";
    case Feasibility::Code::negative_speed_squared: return "negative-speed-squared";
    case Feasibility::Code::non_finite: return "non-finite";
    case Feasibility::Code::needs_brakes: return "needs-brakes";
  }
  return "?";
}

std::string_view to_string(BranchParameter p) { return p == BranchParameter::steer ? "steer" : "ay"; }

std::string_view to_string(SimulationTest t) {
  switch (t) {
    case SimulationTest::ramp_radius: return "ramp-radius";
    case SimulationTest::ramp_steer: return "ramp-steer";
    case SimulationTest::ramp_speed: return "ramp-speed";
    case SimulationTest::step_steer: return "step-steer";
    case SimulationTest::hold: return "hold";
  }
  return "?";
}




#define CORNERING_VALUES(E, ...) \
  template <>                    \
  std::vector<E> enum_values<E>() { return {__VA_ARGS__}; }

CORNERING_VALUES(Differential, Differential::locked, Differential::open, Differential::limited_slip,
                 Differential::custom)
CORNERING_VALUES(ClutchState, ClutchState::none, ClutchState::stuck, ClutchState::slipping)
CORNERING_VALUES(TyreKind, TyreKind::isotropic_magic_formula, TyreKind::property_file, TyreKind::custom)
CORNERING_VALUES(TyreModel, TyreModel::magic_formula, TyreModel::linear, TyreModel::linear_first_order)
CORNERING_VALUES(MagicFormulaVersion, MagicFormulaVersion::mf52, MagicFormulaVersion::mf61, MagicFormulaVersion::mf62)
CORNERING_VALUES(TyreSide, TyreSide::left, TyreSide::right)
CORNERING_VALUES(TyreLimit, TyreLimit::none, TyreLimit::Fz_min, TyreLimit::Fz_max, TyreLimit::kappa_min,
                 TyreLimit::kappa_max, TyreLimit::alpha_min, TyreLimit::alpha_max, TyreLimit::gamma_min,
                 TyreLimit::gamma_max, TyreLimit::pressure_min, TyreLimit::pressure_max)
CORNERING_VALUES(CombinedSlip, CombinedSlip::automatic, CombinedSlip::magic_formula, CombinedSlip::friction_ellipse)
CORNERING_VALUES(SlipKinematics, SlipKinematics::linear, SlipKinematics::exact)
CORNERING_VALUES(StabilityCriterion, StabilityCriterion::motion, StabilityCriterion::spin_held)
CORNERING_VALUES(ManoeuvreKind, ManoeuvreKind::constant_speed, ManoeuvreKind::constant_steer,
                 ManoeuvreKind::constant_radius)
CORNERING_VALUES(SolveStatus, SolveStatus::converged, SolveStatus::not_converged, SolveStatus::infeasible,
                 SolveStatus::invalid_request, SolveStatus::beyond_limit, SolveStatus::outside_range,
                 SolveStatus::interrupted)
CORNERING_VALUES(Feasibility::Code, Feasibility::Code::ok, Feasibility::Code::wheel_lift,
                 Feasibility::Code::friction_exhausted, Feasibility::Code::negative_speed_squared,
                 Feasibility::Code::non_finite, Feasibility::Code::needs_brakes)
CORNERING_VALUES(PointKind, PointKind::regular, PointKind::start, PointKind::fold, PointKind::end,
                 PointKind::stability, PointKind::stick, PointKind::slip, PointKind::brake, PointKind::drive)
CORNERING_VALUES(StopReason, StopReason::reached_ay_end, StopReason::returned_to_start, StopReason::turn_reversed,
                 StopReason::beta_bound, StopReason::delta_bound, StopReason::xi_bound, StopReason::speed_bound,
                 StopReason::physical_limit, StopReason::point_budget, StopReason::step_too_small,
                 StopReason::non_finite, StopReason::start_failed, StopReason::interrupted,
                 StopReason::invalid_request)
CORNERING_VALUES(BranchParameter, BranchParameter::ay, BranchParameter::steer)
CORNERING_VALUES(MapPlane, MapPlane::steer_speed, MapPlane::radius_speed, MapPlane::ay_speed, MapPlane::ay_radius)
CORNERING_VALUES(MapStatus, MapStatus::solved, MapStatus::beyond_limit, MapStatus::outside_range,
                 MapStatus::physical_limit, MapStatus::not_converged, MapStatus::interrupted, MapStatus::invalid)
CORNERING_VALUES(MapPointKind, MapPointKind::node, MapPointKind::fold, MapPointKind::stability, MapPointKind::edge)
CORNERING_VALUES(SimulationTest, SimulationTest::ramp_radius, SimulationTest::ramp_steer, SimulationTest::ramp_speed,
                 SimulationTest::step_steer, SimulationTest::hold)
CORNERING_VALUES(SimulationStop, SimulationStop::max_time, SimulationStop::ay_reached,
                 SimulationStop::loss_of_control, SimulationStop::start_failed, SimulationStop::integration_failed,
                 SimulationStop::interrupted, SimulationStop::invalid_request)

#undef CORNERING_VALUES

}  // namespace cornering
