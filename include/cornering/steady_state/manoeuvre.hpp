// The three classical steady-state manoeuvres, docs/model.md section 7.
//
// Each holds one quantity and leaves the lateral acceleration ay as the free
// parameter: constant speed holds u, constant steer holds delta, constant
// radius holds R. In the regular variables (u^2, beta, rho, delta, xi) used by
// the solver nothing divides by u, so constant steer and constant radius stay
// regular as ay -> 0 (where u -> 0).
#pragma once

#include "cornering/vehicle/model_range.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace cornering {

inline constexpr double kPi = 3.14159265358979323846;
/// Degrees to radians, for values a person typed (--steer-deg).
constexpr double radians_from_degrees(double deg) { return deg * kPi / 180.0; }
/// Radians to degrees, for values a person reads.
constexpr double degrees_from_radians(double rad) { return rad * 180.0 / kPi; }

/// Which quantity a manoeuvre holds.
enum class ManoeuvreKind {
  constant_speed,   ///< u held; rho = ay / u^2
  constant_steer,   ///< delta held; u^2 = ay / rho
  constant_radius,  ///< R held; u^2 = ay R
};

/// The CSV spelling of a manoeuvre: "speed", "steer" or "radius".
inline std::string_view to_string(ManoeuvreKind k) {
  switch (k) {
    case ManoeuvreKind::constant_speed: return "speed";
    case ManoeuvreKind::constant_steer: return "steer";
    case ManoeuvreKind::constant_radius: return "radius";
  }
  return "?";
}

/// A manoeuvre: what is held, and its value in SI units.
struct Manoeuvre {
  ManoeuvreKind kind = ManoeuvreKind::constant_speed;
  double held = 0.0;  ///< u [m/s], delta [rad] or R [m]; negative delta or R is a right turn
  /// Constant speed only: the longitudinal acceleration held [m/s^2] (> 0
  /// accelerating, < 0 braking): a quasi-steady state, du/dt = ax (docs/model.md
  /// section 15; needs ModelOptions::longitudinal when not 0).
  double ax = 0.0;
  /// Constant speed only: a ray of the g-g plane instead, (ay, ax) = r (sin
  /// theta, cos theta) with r >= 0 the free parameter (the curve's "ay" is then
  /// r; each state reports its own ay and ax). NaN: no ray.
  double ray_theta = std::numeric_limits<double>::quiet_NaN();

  static Manoeuvre constant_speed(double u_m_per_s, double ax_m_per_s2 = 0.0) {
    return {ManoeuvreKind::constant_speed, u_m_per_s, ax_m_per_s2};
  }
  static Manoeuvre constant_steer(double delta_rad) { return {ManoeuvreKind::constant_steer, delta_rad}; }
  static Manoeuvre constant_radius(double R_m) { return {ManoeuvreKind::constant_radius, R_m}; }
  /// The ray of direction theta [rad] (0: pure traction, pi/2: a left turn,
  /// pi: pure braking) at speed u.
  static Manoeuvre gg_ray(double u_m_per_s, double theta_rad) {
    return {ManoeuvreKind::constant_speed, u_m_per_s, 0.0, theta_rad};
  }
  bool is_ray() const { return !std::isnan(ray_theta); }
  /// Quasi-steady: ax != 0 or a ray (ModelOptions::longitudinal).
  bool longitudinal() const { return ax != 0.0 || is_ray(); }

  /// +1 for a left turn, -1 for a right turn; 0 when the manoeuvre itself does
  /// not say (constant speed: the sign of ay decides).
  int turn_sign() const {
    if (kind == ManoeuvreKind::constant_speed) return 0;
    return held > 0 ? 1 : (held < 0 ? -1 : 0);
  }
};

/// Why a manoeuvre cannot be run, or nothing if it can. A steady state needs
/// u > 0 at constant speed, delta != 0 and |delta| within the model's range
/// at constant steer (the model assumes small steer angles), R != 0 at
/// constant radius.
inline std::optional<std::string> check(const Manoeuvre& m, const ModelRange& range = {}) {
  const double x = m.held;
  if (!std::isfinite(x)) return "the held value must be a finite number";
  if (!std::isfinite(m.ax) || std::isinf(m.ray_theta)) return "ax and the ray's direction must be finite numbers";
  if (m.kind != ManoeuvreKind::constant_speed && m.longitudinal()) {
    return "ax != 0 (or a g-g ray) needs the constant-speed manoeuvre: at constant steer or radius the speed would "
           "change";
  }
  switch (m.kind) {
    case ManoeuvreKind::constant_speed:
      if (x <= 0.0) return "the speed must be > 0 m/s";
      break;
    case ManoeuvreKind::constant_steer:
      if (x == 0.0) return "the steer angle must not be 0 (a straight line has no turning radius)";
      if (x > range.max_abs_delta || x < -range.max_abs_delta) {
        char bound[64];
        std::snprintf(bound, sizeof bound, "+-%g rad (%.3g deg)", range.max_abs_delta,
                      degrees_from_radians(range.max_abs_delta));
        return std::string("the steer angle must be within ") + bound + ": the model assumes small angles";
      }
      break;
    case ManoeuvreKind::constant_radius:
      if (x == 0.0) return "the radius must not be 0";
      break;
  }
  return std::nullopt;
}

/// Why a lateral acceleration cannot be asked of a manoeuvre, or nothing.
/// At constant steer or radius ay must turn the same way as the manoeuvre
/// (u^2 = ay / rho >= 0).
inline std::optional<std::string> check_ay(const Manoeuvre& m, double ay) {
  if (!std::isfinite(ay)) return "ay must be a finite number";
  const int s = m.turn_sign();
  if (s != 0 && ay * s < 0.0) {
    return std::string("at constant ") + (m.kind == ManoeuvreKind::constant_steer ? "steer" : "radius") +
           " ay must have the sign of the " + (m.kind == ManoeuvreKind::constant_steer ? "steer angle" : "radius") +
           " (u^2 = ay R must be >= 0)";
  }
  return std::nullopt;
}

}  // namespace cornering
