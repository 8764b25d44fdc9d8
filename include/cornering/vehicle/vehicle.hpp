// Vehicle parameters, exactly the keys of a vehicle file (data/vehicles/*.toml),
// and the derived quantities of docs/model.md sections 5 and 6.
//
// Units are SI throughout: kg, m, s, N, rad.
#pragma once

#include "cornering/drivetrain/differential.hpp"
#include "cornering/tyres/tyre.hpp"

#include <limits>
#include <memory>
#include <string>

namespace cornering {

/// The body: mass, yaw inertia, where the centre of mass G is, and drag.
struct BodyParameters {
  double mass = 0.0;              ///< m [kg]
  double yaw_inertia = 0.0;       ///< J [kg m^2], about the vertical axis through G
  double cg_to_front_axle = 0.0;  ///< a1 [m]
  double cg_to_rear_axle = 0.0;   ///< a2 [m]
  double cg_height = 0.0;         ///< h [m]
  double drag_area = 0.0;         ///< rho*S*Cx [kg/m]; drag Fa = drag_area u^2 / 2
  /// h_a [m]: the height of the drag's line of action, for the full pitch
  /// balance (docs/model.md section 15); NaN (the file has no key): h.
  double drag_height = std::numeric_limits<double>::quiet_NaN();
};

/// The brakes (docs/model.md section 15): how the brake torque is shared.
struct BrakeParameters {
  double front_share = 0.0;  ///< phi in (0, 1): the front axle's share of the brake torque Tb
};

/// One axle's geometry and roll stiffness.
struct AxleParameters {
  double track = 0.0;               ///< t [m]
  double roll_centre_height = 0.0;  ///< d [m], height of the roll axis at the axle
  double roll_stiffness = 0.0;      ///< k [N m/rad]
  double rolling_radius = 0.0;      ///< R [m], defines xi = omega R / u - 1, eq. (7)
  /// Jw [kg m^2]: polar inertia of one wheel with its half-shaft (rear axle
  /// only: the equations of motion, docs/model.md section 10).
  double spin_inertia = 0.0;
};

/// A complete vehicle. Every field corresponds to one key of the vehicle file.
struct Vehicle {
  std::string name;
  double gravity = 9.81;  ///< g [m/s^2]
  BodyParameters body;
  AxleParameters front_axle;
  AxleParameters rear_axle;
  Differential differential = Differential::locked;  ///< the driven axle is always the rear one
  /// The [limited_slip] table: required when the differential is
  /// limited-slip, checked whenever the file has it (so that a file can switch
  /// with --differential).
  LimitedSlipParameters limited_slip;
  bool has_limited_slip = false;  ///< the file (or the code) gave limited_slip
  /// The [brakes] table: needed wherever a state brakes (ax < 0, or the drive
  /// would need a negative torque), optional otherwise.
  BrakeParameters brakes;
  bool has_brakes = false;  ///< the file (or the code) gave brakes
  /// The law of Differential::custom (cornering/drivetrain/differential_law.hpp),
  /// set in code: no vehicle file holds one. Here rather than in ModelOptions
  /// because it belongs to the car, like its tyres and its [limited_slip]
  /// parameters, and travels with it (copies, the variants of a study);
  /// ModelOptions::differential can still switch the car to a built-in one.
  std::shared_ptr<const DifferentialLaw> differential_law;
  TyreSpec front_tyre;
  TyreSpec rear_tyre;
};

/// Quantities derived from the parameters (docs/model.md sections 4-6).
/// Index 1 is the front axle, 2 the rear.
struct DerivedQuantities {
  double l = 0.0;        ///< wheelbase a1 + a2 [m]
  double Fz0_1 = 0.0;    ///< static load of each front tyre, m g a2 / (2 l) [N]
  double Fz0_2 = 0.0;    ///< static load of each rear tyre, m g a1 / (2 l) [N]
  double d = 0.0;        ///< roll-axis height at G, (d1 a2 + d2 a1) / l [m]
  double roll_stiffness = 0.0;  ///< total roll stiffness of the suspensions, front + rear [N m/rad]
  double B1 = 0.0;       ///< front load-transfer coefficient, eq. (17) [-]: dFz = m B ay
  double B2 = 0.0;       ///< rear load-transfer coefficient, eq. (17) [-]: dFz = m B ay
  double C1 = 0.0;       ///< front tyre slip stiffness at static load, eq. (15) [N/rad]
  double C2 = 0.0;       ///< rear tyre slip stiffness at static load, eq. (15) [N/rad]
  double k1 = 0.0;       ///< front tyre dC/dFz at static load, eq. (15) [1/rad]
  double k2 = 0.0;       ///< rear tyre dC/dFz at static load, eq. (15) [1/rad]
  double A = 0.0;        ///< C2 t2^2 / 2, eq. (25) [N m^2/rad]
  double Cc = 0.0;       ///< k2 B2 m t2 (the paper's C), eq. (25) [kg m/rad]
  double K0 = 0.0;       ///< classical understeer gradient, eq. (33) [s^2/m]
  double G = 0.0;        ///< eq. (32) [s^2/m]
  double F = 0.0;        ///< eq. (32) [m]
};

/// Computes the derived quantities of a vehicle, the tyres' through the tyre
/// seam (slip_stiffness of tyre.hpp at the static loads). It assumes a valid
/// vehicle (see validate() in vehicle_file.hpp).
DerivedQuantities derive(const Vehicle& v);

}  // namespace cornering
