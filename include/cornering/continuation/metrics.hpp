// Handling metrics: the answers an engineer reads off a handling curve (the
// limit, where stability is lost, the understeer gradient at ay = 0 and at
// chosen ay, the gains there), computed from the traced curve and from exact
// solves on its principal branch, never from a grid of points.
#pragma once

#include "cornering/continuation/continuation.hpp"

#include <optional>
#include <string>
#include <vector>

namespace cornering {

/// The metrics at one requested lateral acceleration, on the principal branch.
struct MetricsAtAy {
  double ay = 0.0;              ///< the request [m/s^2]
  bool solved = false;          ///< false: beyond the limit, or not converged (then `why`)
  /// Why there is no steady state at this ay, or (solved) why the
  /// understeer gradient is absent: at the fold itself it is infinite.
  std::string why;
  CurvePoint point;             ///< the steady state with the branch's exact tangent there
  /// r / delta = u rho / delta [1/s]; empty when delta = 0.
  std::optional<double> yaw_rate_gain;
  /// beta / ay [rad s^2/m]; empty at ay = 0.
  std::optional<double> sideslip_gain;
};

/// The metrics of one curve.
struct CurveMetrics {
  Manoeuvre manoeuvre;
  /// The first fold (the limit: the largest steady-state ay on the branch
  /// from ay = 0) and the state there; for a curve without a fold that ends at
  /// a physical limit (a wheel lifts, a tyre loses all friction), its last
  /// point, the largest ay the car holds; empty otherwise.
  std::optional<CurvePoint> limit;
  /// What the limit is: "fold", "physical limit" (stop_message says which
  /// wheel) or empty.
  std::string limit_kind;
  /// The ay where `stable` first turns 0 along the curve (the located
  /// stability point, or the first point when it is unstable); empty when
  /// every point is stable.
  std::optional<double> ay_stability_loss;
  /// K = d(delta - l rho)/d ay at the curve's start, ay = 0 [rad s^2/m].
  std::optional<double> understeer_gradient_0;
  /// The quasi-steady model at constant speed (ModelOptions::longitudinal):
  /// the traction limit, the largest ax in straight running at this speed, and
  /// the braking limit, the most negative (with the vehicle's [brakes]) [m/s^2].
  std::optional<double> ax_traction, ax_braking;
  std::vector<MetricsAtAy> at;  ///< one per requested ay, in request order
  StopReason stop = StopReason::start_failed;
  std::string stop_message;
  bool complete = false;  ///< Curve::complete()
};

/// The metrics of `curve` (traced by `tracer`, whose model it is), with the
/// per-ay quantities at each of `at_ay` solved exactly on the principal branch.
CurveMetrics curve_metrics(CurveTracer& tracer, const Curve& curve, const std::vector<double>& at_ay);

/// The car's own speeds, from straight running (ay -> 0) at every speed, not
/// from one curve: with a locked differential K(0) changes with the speed
/// (F / u^2, G xi), so sqrt(l / |K(0)|) of one curve is no property of the car.
struct CarSpeeds {
  /// The characteristic speed: where the steady-state yaw-rate gain at small
  /// steer, (r / delta) at ay -> 0 = u (d rho / d delta), peaks [m/s]; empty
  /// when it has no peak within the model's speeds (it rises to the end, as
  /// for an oversteering car up to its critical speed).
  std::optional<double> characteristic;
  std::optional<double> yaw_rate_gain_peak;  ///< that peak [1/s]
  /// The critical speed: the lowest speed at which straight running is not
  /// stable (ModelOptions::stability) [m/s]; empty when it is stable at every
  /// speed of the model's range, or unstable already at the lowest.
  std::optional<double> critical;
  double speed_low = 0.0, speed_high = 0.0;  ///< the speeds searched [m/s]
};

/// The car's characteristic and critical speeds (CarSpeeds) over
/// [1 m/s, the model's largest speed]: a scan, then a golden-section search
/// of the gain's peak to 1e-7 in u and a bisection of the loss of stability
/// to 1e-10 relative in u.
CarSpeeds car_speeds(const Model& model);

/// An understeer gradient in deg/g from rad s^2/m: K (180/pi) g.
inline double degrees_per_g(double K, double gravity) { return degrees_from_radians(K) * gravity; }

}  // namespace cornering
