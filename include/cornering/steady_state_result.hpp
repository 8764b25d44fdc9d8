// A solved steady state in SI units, as reported in every CSV row.
#pragma once

#include "cornering/manoeuvre.hpp"
#include "cornering/model.hpp"
#include "cornering/steady_state.hpp"

#include <cmath>

namespace cornering {

/// One steady state: the motion, the slips and every force. SI units, radians.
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
  /// Asymptotically stable in sideslip and yaw with delta, u and the rear axle
  /// speed held (see stability.hpp).
  bool stable = false;

  /// The handling-diagram ordinate delta - l rho = alpha1 - alpha2 [rad].
  double delta_minus_l_rho(double wheelbase) const { return delta - wheelbase * rho; }
};

/// Assembles the reported state from the solved motion and its forces.
inline SteadyState make_steady_state(const Manoeuvre& man, const Kinematics<double>& k,
                                     const Forces<double>& f) {
  SteadyState s;
  s.manoeuvre = man;
  s.ay = k.ay;
  s.u = std::sqrt(k.u2 > 0.0 ? k.u2 : 0.0);
  s.beta = k.beta;
  s.rho = k.rho;
  s.delta = k.delta;
  s.xi21 = k.xi21;
  s.xi22 = k.xi22;
  s.Mz2 = k.Mz2;
  s.alpha1 = f.alpha1;
  s.alpha2 = f.alpha2;
  s.Fx21 = f.Fx21;
  s.Fx22 = f.Fx22;
  s.Fy1 = f.Fy1();
  s.Fy2 = f.Fy2();
  s.Fz11 = f.Fz.Fz11;
  s.Fz12 = f.Fz.Fz12;
  s.Fz21 = f.Fz.Fz21;
  s.Fz22 = f.Fz.Fz22;
  return s;
}

/// The motion of a reported state (for warm starts).
inline Kinematics<double> kinematics_of(const SteadyState& s) {
  return {s.u * s.u, s.ay, s.beta, s.rho, s.delta, s.xi21, s.xi22, s.Mz2};
}

}  // namespace cornering
