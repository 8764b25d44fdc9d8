// Vehicle parameters, exactly the keys of a vehicle file (data/vehicles/*.toml),
// and the derived quantities of MODEL.md sections 5 and 6.
//
// Units are SI throughout: kg, m, s, N, rad.
#pragma once

#include "cornering/tyre.hpp"

#include <string>

namespace cornering {

/// Which differential couples the rear (driven) wheels. MODEL.md section 3.
enum class Differential {
  locked,  ///< both rear wheels spin together: xi21 = xi22
  open,    ///< equal traction forces: Fx21 = Fx22
};

/// The body: mass, yaw inertia, where the centre of mass G is, and drag.
struct BodyParameters {
  double mass = 0.0;              ///< m [kg]
  double yaw_inertia = 0.0;       ///< J [kg m^2], about the vertical axis through G
  double cg_to_front_axle = 0.0;  ///< a1 [m]
  double cg_to_rear_axle = 0.0;   ///< a2 [m]
  double cg_height = 0.0;         ///< h [m]
  double drag_area = 0.0;         ///< rho*S*Cx [kg/m]; drag Fa = drag_area u^2 / 2
};

/// One axle's geometry and roll stiffness.
struct AxleParameters {
  double track = 0.0;               ///< t [m]
  double roll_centre_height = 0.0;  ///< d [m], height of the roll axis at the axle
  double roll_stiffness = 0.0;      ///< k [N m/rad]
  double rolling_radius = 0.0;      ///< R [m], defines xi = omega R / u - 1, eq. (7)
};

/// A complete vehicle. Every field corresponds to one key of the vehicle file.
struct Vehicle {
  std::string name;
  double gravity = 9.81;  ///< g [m/s^2]
  BodyParameters body;
  AxleParameters front_axle;
  AxleParameters rear_axle;
  Differential differential = Differential::locked;  ///< the driven axle is always the rear one
  TyreParameters front_tyre;
  TyreParameters rear_tyre;
};

/// Quantities derived from the parameters (MODEL.md sections 4-6).
/// Index 1 is the front axle, 2 the rear.
struct DerivedQuantities {
  double l = 0.0;        ///< wheelbase a1 + a2 [m]
  double Fz0_1 = 0.0;    ///< static load of each front tyre, m g a2 / (2 l) [N]
  double Fz0_2 = 0.0;    ///< static load of each rear tyre, m g a1 / (2 l) [N]
  double d = 0.0;        ///< roll-axis height at G, (d1 a2 + d2 a1) / l [m]
  double k = 0.0;        ///< total roll stiffness k1 + k2 [N m/rad]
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

/// Computes the derived quantities of a vehicle. It assumes a valid vehicle
/// (see validate() in vehicle_file.hpp).
inline DerivedQuantities derive(const Vehicle& v) {
  const BodyParameters& b = v.body;
  DerivedQuantities q;
  q.l = b.cg_to_front_axle + b.cg_to_rear_axle;
  q.Fz0_1 = b.mass * v.gravity * b.cg_to_rear_axle / (2.0 * q.l);   // section 5
  q.Fz0_2 = b.mass * v.gravity * b.cg_to_front_axle / (2.0 * q.l);  // section 5
  const double d1 = v.front_axle.roll_centre_height;
  const double d2 = v.rear_axle.roll_centre_height;
  const double k1 = v.front_axle.roll_stiffness;
  const double k2 = v.rear_axle.roll_stiffness;
  q.d = (d1 * b.cg_to_rear_axle + d2 * b.cg_to_front_axle) / q.l;
  q.k = k1 + k2;
  // eq. (17)
  q.B1 = (d1 * b.cg_to_rear_axle / q.l + (b.cg_height - q.d) * k1 / q.k) / v.front_axle.track;
  q.B2 = (d2 * b.cg_to_front_axle / q.l + (b.cg_height - q.d) * k2 / q.k) / v.rear_axle.track;
  // eq. (15): linear tyre about the static load
  q.C1 = slip_stiffness(v.front_tyre, q.Fz0_1);
  q.C2 = slip_stiffness(v.rear_tyre, q.Fz0_2);
  q.k1 = slip_stiffness_load_sensitivity(v.front_tyre, q.Fz0_1);
  q.k2 = slip_stiffness_load_sensitivity(v.rear_tyre, q.Fz0_2);
  const double t2 = v.rear_axle.track;
  q.A = q.C2 * t2 * t2 / 2.0;            // eq. (25)
  q.Cc = q.k2 * q.B2 * b.mass * t2;      // eq. (25), the paper's C
  const double twolC1C2 = 2.0 * q.l * q.C1 * q.C2;
  q.K0 = b.mass * (q.C2 * b.cg_to_rear_axle - q.C1 * b.cg_to_front_axle) / twolC1C2;  // eq. (33)
  q.G = -(q.C1 + q.C2) * q.Cc / twolC1C2;  // eq. (32)
  q.F = (q.C1 + q.C2) * q.A / twolC1C2;    // eq. (32)
  return q;
}

}  // namespace cornering
