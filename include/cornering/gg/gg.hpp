// The g-g envelope (docs/model.md section 15): at a speed u, for every
// direction theta of the (ay, ax) plane, the largest r >= 0 such that
// quasi-steady states exist all along the ray (ay, ax) = r (sin theta,
// cos theta) from straight running: where the continuation in r folds, or a
// physical end (a wheel lifts, the model's range). theta = 0 is pure
// traction, pi / 2 a left turn at ax = 0 (the fold of the constant-speed
// curve), pi pure braking. Over several speeds it is the g-g-V diagram.
//
// Each ray is one handling curve of the quasi-steady model
// (Manoeuvre::gg_ray, ModelOptions::longitudinal) traced by the library's
// continuation to its first fold: the drive and braking regimes and a
// limited-slip clutch switch along it like everywhere else.
#pragma once

#include "cornering/continuation/continuation.hpp"
#include "cornering/vehicle/model.hpp"

#include <atomic>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace cornering {

/// How a ray of the envelope ended.
enum class GgEnd {
  fold,            ///< the continuation in r folds: the largest r of the ray
  physical_limit,  ///< a wheel lifts (or a tyre loses all friction) first: the ray's last state
  outside_range,   ///< a bound of the model's range first: the ray's last state within it
  not_converged,   ///< the numerics failed: the ray's last state, not a limit
  interrupted,     ///< cancelled: the ray's last state, not a limit
};
/// "fold", "physical-limit", "outside-range", "not-converged", "interrupted"
std::string_view to_string(GgEnd e);

/// One direction of an envelope.
struct GgPoint {
  double speed = 0.0;  ///< u [m/s]
  double theta = 0.0;  ///< the direction [rad]: (ay, ax) = r (sin theta, cos theta)
  double r = std::numeric_limits<double>::quiet_NaN();   ///< the envelope's radius [m/s^2]
  double ay = std::numeric_limits<double>::quiet_NaN();  ///< r sin theta [m/s^2]
  double ax = std::numeric_limits<double>::quiet_NaN();  ///< r cos theta [m/s^2]
  GgEnd end = GgEnd::not_converged;
  std::string message;  ///< how the ray ended, in words
  SteadyState state;    ///< the quasi-steady state at the envelope (when found())
  bool found() const { return std::isfinite(r); }
  /// A limit of the car (a fold or a physical end), not a failure.
  bool limit() const { return found() && (end == GgEnd::fold || end == GgEnd::physical_limit); }
};

/// How an envelope is made.
struct GgOptions {
  ContinuationOptions continuation;  ///< for the rays (stop_at_fold is set)
  int directions = 72;               ///< equally spaced over [0, 2 pi), theta = 0 first
  const std::atomic<bool>* cancel = nullptr;
  std::string invalid_reason() const;
};

/// The envelope at one speed: one point per direction, in order of theta.
struct GgEnvelope {
  double speed = 0.0;
  std::vector<GgPoint> points;
};

/// The numbers of an envelope.
struct GgMetrics {
  double speed = 0.0;
  /// The area of the envelope's polygon in the (ay, ax) plane [m^2/s^4];
  /// NaN unless every direction found its limit.
  double area = std::numeric_limits<double>::quiet_NaN();
  double ax_traction = std::numeric_limits<double>::quiet_NaN();  ///< the largest ax at ay = 0 [m/s^2]
  double ax_braking = std::numeric_limits<double>::quiet_NaN();   ///< the most negative ax at ay = 0 [m/s^2]
  double ay_max = std::numeric_limits<double>::quiet_NaN();       ///< the largest ay of the envelope [m/s^2]
  double ax_at_ay_max = std::numeric_limits<double>::quiet_NaN(); ///< the ax there [m/s^2]
};

/// The ray of direction theta at speed u: its limit (a quasi-steady model,
/// Model::longitudinal(); braking needs the vehicle's [brakes]). Throws
/// OptionsError for a model or options that cannot be used.
GgPoint gg_ray(const Model& model, double speed, double theta, const GgOptions& options = {});

/// The envelope at speed u over options.directions directions.
GgEnvelope gg_envelope(const Model& model, double speed, const GgOptions& options = {});

/// Its numbers (the traction and braking limits from the rays theta = 0 and
/// pi, which every even number of directions has; NaN otherwise).
GgMetrics gg_metrics(const GgEnvelope& envelope);

}  // namespace cornering
