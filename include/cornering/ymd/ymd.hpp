// The yaw moment diagram (Milliken moment method, docs/model.md section 15).
//
// At a speed u the car is held at a sideslip beta and a road steer angle
// delta; everything balances except yaw: the unknowns ay (through the path
// curvature rho = ay / u^2), the rear spins and Mz2 (and the differential's
// own equations) solve the longitudinal balance (the drive holds u), the
// lateral balance and the definition of Mz2, and what is left is the yaw
// moment
//     N = Fy1 a1 - Fy2 a2 + Mz2          (> 0 turns the car further left)
// and its non-dimensional form Cn = N / (m g l). Over a grid of (beta, delta)
// the lines of constant steer and of constant sideslip in the (ay / g, Cn)
// plane are the diagram. Where N = 0 the state is a steady state of the
// constant-speed manoeuvre at that steer angle: the trim line.
//
// Each constant-steer line is followed by continuation in beta from the line
// of zero sideslip, itself followed in delta from straight running: a node's
// state is the one reached from free rolling, never a cold solve. A line is
// not followed past its fold (past it the branch returns over sideslips
// already found); the nodes beyond are reported as such, with where the line
// folds.
#pragma once

#include "cornering/continuation/continuation.hpp"
#include "cornering/steady_state/steady_state.hpp"
#include "cornering/vehicle/model.hpp"

#include <atomic>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace cornering {

/// The grid of a yaw moment diagram: every sideslip on every steer angle.
struct YmdGrid {
  double speed = 20.0;        ///< u [m/s]
  std::vector<double> beta;   ///< sideslip angles [rad]: the nodes along a constant-steer line
  std::vector<double> delta;  ///< road steer angles [rad]: one constant-steer line each

  std::size_t nodes() const { return beta.size() * delta.size(); }
  /// Why the grid cannot be drawn (no values, a speed <= 0 or beyond the
  /// model's range, an angle outside it, a value twice), or empty.
  std::string invalid_reason(const ModelRange& range = {}) const;
};

/// What a diagram holds at a node, or why nothing.
enum class YmdStatus {
  solved,          ///< the forces balance (all but yaw): the node is drawn
  beyond_fold,     ///< past the fold of its grid line: no balance on the branch from free rolling
  physical_limit,  ///< a wheel lifts (or a tyre loses all friction) before the node
  outside_range,   ///< the line leaves the model's range before the node
  not_converged,   ///< the numerics failed: nothing reported
  interrupted,     ///< not attempted: the run was cancelled (no result; the CLI leaves it out)
};
/// "solved", "beyond-fold", "physical-limit", "outside-range", "not-converged", "interrupted"
std::string_view to_string(YmdStatus s);

/// The kind of a row of a diagram.
enum class YmdPointKind {
  node,  ///< a node of the grid
  trim,  ///< the point of a constant-steer line where N = 0: a steady state
};
/// "node", "trim"
std::string_view to_string(YmdPointKind k);

/// One row of a diagram.
struct YmdPoint {
  YmdPointKind kind = YmdPointKind::node;
  int i = -1;  ///< the node's index in YmdGrid::beta; -1 for a trim point
  int j = -1;  ///< its constant-steer line: the index in YmdGrid::delta
  double beta = std::numeric_limits<double>::quiet_NaN();   ///< [rad]
  double delta = std::numeric_limits<double>::quiet_NaN();  ///< road steer angle [rad]
  double u = std::numeric_limits<double>::quiet_NaN();      ///< the diagram's speed [m/s]
  YmdStatus status = YmdStatus::not_converged;
  /// The balanced forces at the node (manoeuvre: constant speed u; the yaw
  /// moment is not balanced, so `stable` and the eigenvalues are not set).
  SteadyState state;
  double N = std::numeric_limits<double>::quiet_NaN();   ///< yaw moment left over [N m]
  double Cn = std::numeric_limits<double>::quiet_NaN();  ///< N / (m g l) [-]
  /// The stability moment derivative dN/dbeta at constant delta [N m/rad],
  /// and the control moment derivative dN/ddelta at constant beta [N m/rad]:
  /// total derivatives (ay, the spins and Mz2 re-solved), exact.
  double dN_dbeta = std::numeric_limits<double>::quiet_NaN();
  double dN_ddelta = std::numeric_limits<double>::quiet_NaN();
  std::string message;  ///< why a node has nothing; empty when solved
};

/// How a diagram is made.
struct YmdOptions {
  SolverOptions solver;  ///< the Newton tolerance of every point
  /// Largest continuation step along a grid line, in the scaled unknowns
  /// (angles in rad, ay / g, spins, Mz2 / (m g l)).
  double max_step = 0.05;
  int max_steps = 20000;  ///< per grid line and direction
  double max_turn_deg = 30.0;  ///< the branch-jump guard: the largest turn of the tangent in one step
  bool trim = true;            ///< locate the trim point of every constant-steer line
  const std::atomic<bool>* cancel = nullptr;

  std::string invalid_reason() const;
};

/// What a diagram says, in numbers (`cornering ymd --metrics`).
struct YmdMetrics {
  double speed = 0.0;  ///< u [m/s]
  /// The trim point of largest |ay| among the constant-steer lines (the
  /// trim limit as far as the grid's steer angles reach): NaN without one.
  double trim_ay_max = std::numeric_limits<double>::quiet_NaN();     ///< [m/s^2]
  double trim_delta = std::numeric_limits<double>::quiet_NaN();      ///< its steer angle [rad]
  double trim_beta = std::numeric_limits<double>::quiet_NaN();       ///< its sideslip [rad]
  double trim_dN_dbeta = std::numeric_limits<double>::quiet_NaN();   ///< there [N m/rad]
  double trim_dN_ddelta = std::numeric_limits<double>::quiet_NaN();  ///< there [N m/rad]
  /// The diagram's limit: the solved node of largest |ay|, and the yaw
  /// moment left there (the limit balance: > 0 the car can still turn in).
  double limit_ay = std::numeric_limits<double>::quiet_NaN();     ///< [m/s^2]
  double limit_Cn = std::numeric_limits<double>::quiet_NaN();     ///< [-]
  double limit_beta = std::numeric_limits<double>::quiet_NaN();   ///< [rad]
  double limit_delta = std::numeric_limits<double>::quiet_NaN();  ///< [rad]
  /// The derivatives in straight running (beta = delta = 0, ay = 0) [N m/rad].
  double straight_dN_dbeta = std::numeric_limits<double>::quiet_NaN();
  double straight_dN_ddelta = std::numeric_limits<double>::quiet_NaN();
  std::size_t solved = 0;  ///< nodes with a balance
  std::size_t empty = 0;   ///< nodes without one
};

/// A whole diagram.
struct YawMomentDiagram {
  YmdGrid grid;
  std::vector<YmdPoint> nodes;  ///< line by line (j), then along the line (i)
  /// The trim points, in line order: where Cn changes sign along a
  /// constant-steer line within the grid's sideslips (usually one per line).
  std::vector<YmdPoint> trim;
  /// The node at (beta, delta) = (0, 0) solved from free rolling, wherever
  /// the grid is: straight running, for the derivatives there.
  YmdPoint straight;
};

/// Makes yaw moment diagrams of one model. Owns its solver memory; use one per thread.
class YmdBuilder {
 public:
  explicit YmdBuilder(Model model, const YmdOptions& options = {});
  ~YmdBuilder();
  YmdBuilder(YmdBuilder&&) noexcept;
  YmdBuilder& operator=(YmdBuilder&&) noexcept;

  /// The nodes of constant-steer line j (grid.delta[j]) into `nodes`
  /// (replaced), and its trim point, if any, into `trim` (cleared first).
  /// The line starts on the line of zero sideslip, followed from straight
  /// running to grid.delta[j].
  void line(const YmdGrid& grid, std::size_t j, std::vector<YmdPoint>& nodes, std::vector<YmdPoint>& trim);
  /// The straight-running node (beta = delta = 0) at the grid's speed.
  YmdPoint straight(const YmdGrid& grid);
  /// Everything: every line and the straight-running node.
  YawMomentDiagram build(const YmdGrid& grid);

  const Model& model() const;
  const YmdOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A diagram in one line of code.
YawMomentDiagram make_ymd(const Model& model, const YmdGrid& grid, const YmdOptions& options = {});

/// The numbers of a diagram (nodes, trim points and the straight-running node).
YmdMetrics ymd_metrics(const YawMomentDiagram& diagram);

}  // namespace cornering
