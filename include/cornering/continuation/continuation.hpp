// Handling curves: pseudo-arclength continuation of the steady states of one
// manoeuvre in ay, through its folds (limit points), with KINSOL as corrector.
//
// The curve is followed in the scaled coordinates y = (z, ay / g) of
// internal/system.hpp. Tangents are exact (AD Jacobian); each fold is located
// to a relative 1e-9 in ay or better and emitted as a labelled point; the
// understeer gradient K = d(delta - l rho)/d ay, eq. (34), comes from the
// tangent, so it is exact along the curve and infinite (absent) at a fold.
//
// The model's range (ModelRange: |beta|, |delta|, |xi|, u) bounds the curves.
#pragma once

#include "cornering/steady_state/manoeuvre.hpp"
#include "cornering/vehicle/model.hpp"
#include "cornering/steady_state/solver.hpp"
#include "cornering/steady_state/steady_state.hpp"

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cornering {

/// How a curve is followed and when it ends. Steps are arclengths in the
/// scaled coordinates y = (z, ay / g) of system.hpp (angles in rad).
struct ContinuationOptions {
  double ay_start = 0.0;         ///< first point [m/s^2]; 0 is regular for every manoeuvre
  /// Stop on reaching it [m/s^2]; unset: follow through the fold. At constant
  /// steer or radius ay turns with the manoeuvre and only |ay_end| counts.
  std::optional<double> ay_end;
  double initial_step = 0.01;    ///< arclength of the first step (scaled units: ay / g, rad)
  double min_step = 1e-9;        ///< below this a failing step ends the curve
  double max_step = 0.02;        ///< about 0.2 m/s^2 of ay per point on straight stretches
  int max_points = 5000;         ///< point budget
  int corrector_max_iterations = 6;
  double max_turn_deg = 25.0;    ///< largest angle between successive tangents (branch-jump guard)
  double fold_tolerance = 1e-12; ///< relative accuracy of a fold's ay
  /// Locate where `stable` changes along the curve and emit it as a point
  /// (PointKind::stability); the eigenvalues are computed at every point
  /// anyway. (With StabilityCriterion::spin_held, which flips at a fold, it is
  /// not located.)
  bool locate_stability_changes = true;
  /// End the curve at its first fold (the g-g envelope's rays).
  bool stop_at_fold = false;
  /// Checked once per point: when it becomes true the curve stops, keeping
  /// every point solved so far (Ctrl-C, SIGTERM, a GUI's cancel button).
  const std::atomic<bool>* cancel = nullptr;
  SolverOptions solver;

  /// Why the options are unusable, or empty.
  std::string invalid_reason() const;
};

/// The label of a point of a curve.
enum class PointKind {
  regular,
  start,
  fold,       ///< a located limit point: ay is largest (or smallest) there
  end,
  stability,  ///< a located change of `stable`: the largest real part of the eigenvalues is 0 there
  stick,      ///< a limited-slip differential's clutch sticks here (|Td| = Tcap, dw = 0)
  slip,       ///< and starts to slip here
  brake,      ///< the drive torque reaches 0 and the brakes take over (docs/model.md section 15)
  drive,      ///< the brake torque reaches 0 and the drive takes over
};
/// "regular", "start", "fold", "end", "stability", "stick", "slip", "brake", "drive"
std::string_view to_string(PointKind k);

/// Rates of change along the curve per unit arclength (SI quantities).
struct CurveRates {
  double ay = 0.0, beta = 0.0, rho = 0.0, delta = 0.0, xi21 = 0.0, xi22 = 0.0, Mz2 = 0.0;
};

/// One solved point of a curve: the state, its label, and the curve's tangent there.
struct CurvePoint {
  SteadyState state;
  PointKind kind = PointKind::regular;
  /// K = d(delta - l rho)/d ay along the manoeuvre, eq. (34) [rad s^2/m];
  /// empty at a fold, where it is infinite.
  std::optional<double> understeer_gradient;
  CurveRates rates;          ///< exact tangent, in SI
  int iterations = 0;        ///< corrector iterations for this point
  double residual_norm = 0;  ///< scaled max-norm at the point
};

/// Why a curve ended; complete() tells normal ends from cut-short ones.
enum class StopReason {
  reached_ay_end,      ///< the requested end ay was reached
  returned_to_start,   ///< past the fold, ay came back to ay_start
  turn_reversed,       ///< at constant steer or radius, ay would change sign
  beta_bound,          ///< |beta| reached its bound (ModelRange)
  delta_bound,         ///< |delta| reached its bound (ModelRange)
  xi_bound,            ///< |xi| reached its bound (ModelRange)
  speed_bound,         ///< u reached its bound (ModelRange)
  physical_limit,      ///< a wheel would lift or a tyre lose all friction
  point_budget,        ///< max_points reached
  step_too_small,      ///< the step fell below min_step without a solution
  non_finite,          ///< a value became infinite or NaN
  start_failed,        ///< no usable steady state at ay_start (none found, outside the model's range, or singular)
  interrupted,         ///< the cancel flag was raised
  invalid_request,     ///< the manoeuvre or the options cannot be used
};
std::string_view to_string(StopReason r);

/// A handling curve: every point solved, in arclength order.
struct Curve {
  Manoeuvre manoeuvre;
  std::vector<CurvePoint> points;
  StopReason stop = StopReason::start_failed;
  std::string stop_message;  ///< one line for a person
  int corrector_solves = 0;
  int corrector_iterations = 0;
  int rejected_steps = 0;
  long residual_evaluations = 0;

  /// True when the curve ended on a stop condition (end ay, back at the start,
  /// a bound) or at a physical limit (a wheel lifts, a tyre loses all
  /// friction: the stop message says which); false when it was cut short by
  /// the numerics (failure, budget, non-finite value, signal).
  bool complete() const;
  /// The lateral accelerations of the folds, in curve order [m/s^2].
  std::vector<double> fold_ay() const;
};

/// What the requests of CurveTracer::solve_on_branch are values of.
enum class BranchParameter {
  ay,     ///< the lateral acceleration [m/s^2]
  steer,  ///< the steer angle [rad] (constant speed or radius; the branch is followed the way it turns to them)
};

/// Traces handling curves of one model. Owns one KINSOL memory reused by every
/// curve it traces; use one tracer per thread.
class CurveTracer {
 public:
  explicit CurveTracer(Model model, const ContinuationOptions& options = {});
  ~CurveTracer();
  CurveTracer(CurveTracer&&) noexcept;
  CurveTracer& operator=(CurveTracer&&) noexcept;

  /// The whole curve of a manoeuvre.
  Curve trace(const Manoeuvre& manoeuvre);
  /// The same into `curve`, reusing its storage.
  void trace(const Manoeuvre& manoeuvre, Curve& curve);

  /// Steady states at the requested ay, all on the principal branch: the one
  /// reached from ay_start before the first fold. A request beyond the fold
  /// (or in the wrong direction) fails with a message giving the largest ay.
  /// With `points`, also each answer as a curve point with the exact tangent
  /// of the branch there (its understeer gradient and rates); a point whose
  /// answer did not converge is left default.
  std::vector<SolveResult> solve_on_branch(const Manoeuvre& manoeuvre, const std::vector<double>& ay,
                                           std::vector<CurvePoint>* points = nullptr);
  /// The same for requests that are values of `parameter`: at constant speed
  /// and steer angles, the steady states at held (delta, u), the nodes of a
  /// map (map.hpp). A request past the first fold fails with
  /// SolveStatus::beyond_limit; one the curve cannot reach before a bound of
  /// the model's range, with SolveStatus::outside_range.
  std::vector<SolveResult> solve_on_branch(const Manoeuvre& manoeuvre, BranchParameter parameter,
                                           const std::vector<double>& values, std::vector<CurvePoint>* points = nullptr);

  const Model& model() const;
  const ContinuationOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One curve, in one line of code.
Curve trace_curve(const Model& model, const Manoeuvre& manoeuvre, const ContinuationOptions& options = {});


}  // namespace cornering
