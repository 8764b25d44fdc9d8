// A solved steady state in SI units, as reported in every CSV row, and why a
// state can fail to be one (a physical limit).
#pragma once

#include "cornering/drivetrain/differential.hpp"
#include "cornering/steady_state/manoeuvre.hpp"

#include <limits>
#include <string_view>

namespace cornering {

/// One steady state: the motion, the slips and every force. SI units, radians.
/// How the car holds its speed (docs/model.md section 15).
enum class LongitudinalRegime {
  drive,  ///< the drive torque T >= 0 through the differential, the front wheels rolling
  brake,  ///< T = 0, the brake torque Tb >= 0 shared by the brake balance
};
/// "drive" or "brake"
inline std::string_view to_string(LongitudinalRegime r) { return r == LongitudinalRegime::brake ? "brake" : "drive"; }

struct SteadyState {
  Manoeuvre manoeuvre;
  double ay = 0.0;      ///< lateral acceleration u^2 / R [m/s^2]
  double u = 0.0;       ///< forward speed [m/s]
  double beta = 0.0;    ///< sideslip angle of G [rad]
  double rho = 0.0;     ///< path curvature 1 / R [1/m]
  double delta = 0.0;   ///< front steer angle [rad]
  double xi21 = 0.0;    ///< rear left wheel spin, eq. (7) [-]
  double xi22 = 0.0;    ///< rear right wheel spin, eq. (7) [-]
  double Mz2 = 0.0;     ///< yaw moment of the rear longitudinal forces, eq. (4) [N m]
  double alpha1 = 0.0;  ///< front axle slip angle, eq. (9) [rad]
  double alpha2 = 0.0;  ///< rear axle slip angle, eq. (9) [rad]
  double Fx21 = 0.0, Fx22 = 0.0;  ///< rear longitudinal forces [N]
  double Fy1 = 0.0, Fy2 = 0.0;    ///< axle lateral forces, eq. (3) [N]
  double Fz11 = 0.0, Fz12 = 0.0, Fz21 = 0.0, Fz22 = 0.0;  ///< vertical loads, eq. (18) [N]
  /// The handling-diagram ordinate delta - l rho = alpha1 - alpha2 (eq. (31)) [rad].
  double delta_minus_l_rho = 0.0;
  /// The drive torque that holds the state, T = Fx2 R2 [N m] (docs/model.md section 9).
  double T = 0.0;
  /// The locking torque Td = T21 - T22 = (Fx21 - Fx22) R2 [N m]: > 0 when the
  /// left wheel gets more torque; 0 with an open differential.
  double Td = 0.0;
  /// The clutch of a limited-slip differential (ClutchState::none otherwise).
  ClutchState clutch = ClutchState::none;
  /// The first limit of a tyre property file (FZMIN..PRESMAX) that a wheel's
  /// inputs are outside of, with the wheel: "KPUMAX@21"; empty inside them
  /// and for tyres without limits. The forces there are the formula's,
  /// extrapolated, not clipped.
  std::string_view tyre_limit;
  /// Asymptotically stable: every eigenvalue of the equations of motion
  /// linearised with the steer angle and the drive torque held has a negative
  /// real part (docs/model.md section 10; ModelOptions::stability).
  bool stable = false;
  /// The largest real part of those eigenvalues [1/s]; NaN where the
  /// equations of motion are singular (u = 0, the start of a constant-steer or
  /// constant-radius curve) or the spin-held criterion was asked for.
  double eig_max_re = std::numeric_limits<double>::quiet_NaN();
  /// Natural frequency [rad/s] and damping ratio of the lateral (sideslip-yaw)
  /// pair of eigenvalues; NaN where the pair is real.
  double wn = std::numeric_limits<double>::quiet_NaN();
  double zeta = std::numeric_limits<double>::quiet_NaN();
  /// Whether `stable` was judged: not for a quasi-steady state (ax != 0, or
  /// the longitudinal model), which is not an equilibrium (docs/model.md
  /// section 15): its column is then empty.
  bool stability_judged = true;
  // The quasi-steady model (docs/model.md section 15); 0 in the paper's.
  double ax = 0.0;       ///< longitudinal acceleration [m/s^2]
  double Tb = 0.0;       ///< brake torque, all four wheels [N m]
  double kappa11 = 0.0;  ///< front left longitudinal slip (ISO: < 0 braking) [-]
  double kappa12 = 0.0;  ///< front right longitudinal slip [-]
  double Fx11 = 0.0;     ///< front left longitudinal force (body axes) [N]
  double Fx12 = 0.0;     ///< front right longitudinal force (body axes) [N]
  LongitudinalRegime regime = LongitudinalRegime::drive;
};

/// Why a state cannot be evaluated (a physical limit, not a numerical one).
struct Feasibility {
  enum class Code {
    ok,
    wheel_lift,              ///< a load transfer would lift a wheel: Fz <= 0
    friction_exhausted,      ///< a tyre's friction coefficient is <= 0 at its load
    negative_speed_squared,  ///< u^2 < 0: ay and the curvature turn opposite ways
    non_finite,              ///< a value is infinite or NaN
    /// the state would brake (the drive torque negative) and the vehicle has
    /// no [brakes] (docs/model.md section 15)
    needs_brakes,
  };
  Code code = Code::ok;
  int wheel = 0;  ///< 11, 12, 21 or 22 for wheel_lift / friction_exhausted
  bool ok() const { return code == Code::ok; }
};

}  // namespace cornering
