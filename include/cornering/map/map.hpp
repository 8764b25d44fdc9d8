// The whole steady-state picture of a car over two inputs (docs/model.md
// section 12): the MAP (Map of Achievable Performance, Guiggiani) over the
// steer angle and the speed a driver sets, the same over turning radius and
// speed, and the handling surface delta - l rho over (ay, u) and (ay, R).
//
// A steady state has two degrees of freedom: the N equations of the car hold
// N + 2 unknowns (beta, delta, the rear spins, Mz2, ay and u). A manoeuvre
// adds one equation and leaves a curve; a map adds two and leaves a point, a
// node of the grid. The nodes of one grid line (one speed, or one radius) are
// found by continuation along it from the straight line, on the principal
// branch, never by cold solves. The limit of the principal branch (where the
// handling curves fold, dF/dz singular: the largest ay) and the loss of
// stability (the largest real part of the eigenvalues crosses 0) are curves
// of the map, each traced by continuation of F = 0 plus its one condition.
#pragma once

#include "cornering/continuation/continuation.hpp"
#include "cornering/vehicle/model.hpp"
#include "cornering/steady_state/steady_state.hpp"

#include <atomic>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace cornering {

/// Which two inputs span the map. The second one is held along each grid line.
enum class MapPlane {
  steer_speed,   ///< (delta [rad], u [m/s]): the MAP; each speed a constant-speed line, nodes at steer angles
  radius_speed,  ///< (R [m], u [m/s]): each speed a constant-speed line, nodes at ay = u^2 / R
  ay_speed,      ///< (ay [m/s^2], u [m/s]): the handling surface over (ay, u)
  ay_radius,     ///< (ay [m/s^2], R [m]): the handling surface over (ay, rho = 1 / R); each radius a constant-radius line
};
/// "steer-speed", "radius-speed", "ay-speed", "ay-radius"
std::string_view to_string(MapPlane p);
/// The names of the plane's two inputs as CSV columns: {"delta", "u"}, {"R", "u"}, {"ay", "u"}, {"ay", "R"}.
std::pair<std::string_view, std::string_view> input_names(MapPlane p);

/// The grid: every value of the first input on every line of the second.
struct MapGrid {
  MapPlane plane = MapPlane::steer_speed;
  std::vector<double> first;   ///< delta [rad], R [m] or ay [m/s^2]
  std::vector<double> second;  ///< u [m/s] or, for ay_radius, R [m]: one grid line each

  std::size_t nodes() const { return first.size() * second.size(); }
  /// Why the grid cannot be mapped (empty values, a speed <= 0, a radius of
  /// 0, a steer angle outside the model's range), or empty.
  std::string invalid_reason(const ModelRange& range = {}) const;
};

/// What a map holds at a node, or why nothing.
enum class MapStatus {
  solved,          ///< a steady state on the principal branch
  beyond_limit,    ///< past the limit (the first fold) of the principal branch along the grid line
  outside_range,   ///< the principal branch leaves the model's range before the node
  physical_limit,  ///< a wheel lifts (or a tyre loses all friction) before the node
  not_converged,   ///< the solver failed: no steady state reported
  interrupted,     ///< not attempted: the run was cancelled before the node (no result; the CLI leaves it out)
  invalid,         ///< the inputs cannot be asked for (an ay against the turn, ...)
};
/// "solved", "beyond-limit", "outside-range", "physical-limit", "not-converged", "invalid", "interrupted"
std::string_view to_string(MapStatus s);

/// The slopes of the handling surface H = delta - l rho at a steady state
/// [rad s^2/m unless said]; NaN where the rate is infinite (at a fold of that
/// manoeuvre) or undefined.
struct SurfaceSlopes {
  double K_speed = std::numeric_limits<double>::quiet_NaN();   ///< dH/d ay at constant u = dH/d ay of (ay, u), eq. (34)
  double K_steer = std::numeric_limits<double>::quiet_NaN();   ///< dH/d ay at constant delta
  double K_radius = std::numeric_limits<double>::quiet_NaN();  ///< dH/d ay at constant R = dH/d ay of (ay, rho)
  double dH_du = std::numeric_limits<double>::quiet_NaN();     ///< dH/du at constant ay [rad s/m]
  double dH_drho = std::numeric_limits<double>::quiet_NaN();   ///< dH/d rho at constant ay [rad m]
};

/// The kind of a row of a map.
enum class MapPointKind {
  node,       ///< a node of the grid
  fold,       ///< a point of the limit curve: the handling curves fold there (largest ay)
  stability,  ///< a point of the curve where stability is lost (max Re lambda = 0)
  /// (steer-speed plane) a point of the edge of the region: the largest steer
  /// angle of the principal branch at a speed, where the map over (delta, u)
  /// folds back over itself (d delta = 0 along the constant-speed curve)
  edge,
};
/// "node", "fold", "stability", "edge"
std::string_view to_string(MapPointKind k);

/// One row of a map: a node, or a point of a boundary curve.
struct MapPoint {
  MapPointKind kind = MapPointKind::node;
  MapPlane plane = MapPlane::steer_speed;
  int i = -1, j = -1;  ///< a node's indices in MapGrid::first and ::second; -1 on a curve
  int branch = -1;     ///< a curve point's curve (0, 1, ... in the order traced); -1 for a node
  double first = std::numeric_limits<double>::quiet_NaN();   ///< the plane's first input here
  double second = std::numeric_limits<double>::quiet_NaN();  ///< and its second
  MapStatus status = MapStatus::not_converged;
  SteadyState state;     ///< meaningful when solved
  SurfaceSlopes slopes;  ///< meaningful when solved
  std::string message;   ///< why a node has no steady state; empty when solved
};

/// How a map is made.
struct MapOptions {
  ContinuationOptions continuation;  ///< for the grid lines (and the solver)
  bool fold_curve = true;            ///< trace the limit curve
  bool stability_curve = true;       ///< trace the curve where stability is lost
  bool edge_curve = true;            ///< trace the edge of the region (steer-speed plane only)
  /// Largest step of a boundary curve, in the scaled unknowns (angles in
  /// rad, ay / g, u / 10 m/s).
  double curve_max_step = 0.02;
  int curve_max_points = 4000;  ///< per curve and direction
  /// How many handling curves are traced to seed the boundary curves (spread
  /// over the grid lines, the first and last among them).
  int seed_lines = 9;
  /// The longitudinal acceleration held on every speed line [m/s^2]
  /// (docs/model.md section 15; needs ModelOptions::longitudinal when not 0,
  /// and the grid's lines speed lines); the stability curve is not traced for
  /// quasi-steady states.
  double ax = 0.0;
  const std::atomic<bool>* cancel = nullptr;

  std::string invalid_reason() const;
};

/// The boundary curves of a map and how their tracing ended.
struct MapBoundaries {
  std::vector<MapPoint> fold;       ///< in curve order, branch by branch
  std::vector<MapPoint> stability;  ///< likewise
  std::vector<MapPoint> edge;       ///< likewise (steer-speed plane only)
  std::string fold_note;            ///< one line for a person: the extent, or why there is none
  std::string stability_note;
  std::string edge_note;
  bool complete = true;             ///< false when a curve was cut short by the numerics
};

/// A whole map.
struct SteadyStateMap {
  MapGrid grid;
  std::vector<MapPoint> nodes;  ///< line by line (j), then along the line (i)
  MapBoundaries boundaries;
};

/// Makes maps of one model. Owns its solver memory; use one per thread.
class MapBuilder {
 public:
  explicit MapBuilder(Model model, const MapOptions& options = {});
  ~MapBuilder();
  MapBuilder(MapBuilder&&) noexcept;
  MapBuilder& operator=(MapBuilder&&) noexcept;

  /// The nodes of grid line j (grid.second[j]), into `nodes` (replaced).
  void line(const MapGrid& grid, std::size_t j, std::vector<MapPoint>& nodes);
  /// The limit, stability and edge curves over the range of the grid lines
  /// (speeds, or radii), each cut exactly at every grid line and at its ends.
  MapBoundaries boundaries(const MapGrid& grid);
  /// Everything: every line, then the boundaries.
  SteadyStateMap build(const MapGrid& grid);

  /// The slopes of the handling surface at a steady state of this model
  /// (u > 0); NaN members where a rate is undefined.
  SurfaceSlopes slopes(const SteadyState& state);

  const Model& model() const;
  const MapOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A map in one line of code.
SteadyStateMap make_map(const Model& model, const MapGrid& grid, const MapOptions& options = {});

}  // namespace cornering
