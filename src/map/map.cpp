// Maps of steady states over two inputs (see map.hpp).
//
// The nodes: one continuation per grid line (CurveTracer::solve_on_branch,
// targets on the steer angle or on ay). The slopes of the handling surface:
// null vectors of the N x (N + 2) Jacobian of InputSystem bordered by the
// row of what a manoeuvre holds (map_equations.hpp). The boundary curves:
// the same continuation core as every handling curve, on the problem
//     F(w) = 0,   tau(w) = 0,   w = (z, ay / g, u / 10)
// with tau the test function of the curve (boundary_problem.hpp), cut at
// the grid lines by the map's observers (boundary_curve.hpp), seeded by
// the folds and changes of stability of handling curves on some grid lines.
#include "cornering/map/map.hpp"
#include "cornering/error.hpp"

#include "cornering/internal/drivetrain/differentials.hpp"
#include "map/map_equations.hpp"
#include "map/map_policy.hpp"
#include "steady_state/solver_detail.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace cornering {

std::string_view to_string(MapPlane p) {
  switch (p) {
    case MapPlane::steer_speed: return "steer-speed";
    case MapPlane::radius_speed: return "radius-speed";
    case MapPlane::ay_speed: return "ay-speed";
    case MapPlane::ay_radius: return "ay-radius";
  }
  return "?";
}

std::pair<std::string_view, std::string_view> input_names(MapPlane p) {
  switch (p) {
    case MapPlane::steer_speed: return {"delta", "u"};
    case MapPlane::radius_speed: return {"R", "u"};
    case MapPlane::ay_speed: return {"ay", "u"};
    case MapPlane::ay_radius: return {"ay", "R"};
  }
  return {"?", "?"};
}

std::string_view to_string(MapStatus s) {
  switch (s) {
    case MapStatus::solved: return "solved";
    case MapStatus::beyond_limit: return "beyond-limit";
    case MapStatus::outside_range: return "outside-range";
    case MapStatus::physical_limit: return "physical-limit";
    case MapStatus::not_converged: return "not-converged";
    case MapStatus::interrupted: return "interrupted";
    case MapStatus::invalid: return "invalid";
  }
  return "?";
}

std::string_view to_string(MapPointKind k) {
  switch (k) {
    case MapPointKind::node: return "node";
    case MapPointKind::fold: return "fold";
    case MapPointKind::stability: return "stability";
    case MapPointKind::edge: return "edge";
  }
  return "?";
}

std::string MapGrid::invalid_reason(const ModelRange& range) const {
  const auto [a, b] = input_names(plane);
  if (first.empty()) return "no values of " + std::string(a);
  if (second.empty()) return "no values of " + std::string(b);
  for (const std::vector<double>* v : {&first, &second}) {
    for (double x : *v) {
      if (!std::isfinite(x)) return "every input must be a finite number";
    }
  }
  const bool speed_lines = plane != MapPlane::ay_radius;
  for (double x : second) {
    if (speed_lines && x <= 0.0) return "every speed must be > 0 m/s";
    if (!speed_lines && x == 0.0) return "no radius may be 0";
  }
  for (double x : first) {
    if (plane == MapPlane::radius_speed && x == 0.0) return "no radius may be 0";
    if (plane == MapPlane::steer_speed && std::abs(x) > range.max_abs_delta) {
      return "every steer angle must be within the model's range, |delta| <= " + detail::format_number(range.max_abs_delta) +
             " rad";
    }
  }
  if (!speed_lines) {
    for (double ay : first) {
      for (double R : second) {
        if (ay * R < 0.0) return "at a held radius ay must turn the same way as the radius (u^2 = ay R >= 0)";
      }
    }
  }
  return "";
}

std::string MapOptions::invalid_reason() const {
  if (!(curve_max_step > 0.0 && curve_max_step <= 0.5)) return "curve_max_step must be in (0, 0.5]";
  if (curve_max_points < 2 || curve_max_points > 1'000'000) return "curve_max_points must be in [2, 1e6]";
  if (seed_lines < 1 || seed_lines > 1000) return "seed_lines must be in [1, 1000]";
  if (!std::isfinite(ax) || std::abs(ax) > 100.0) return "ax must be in [-100, 100] m/s^2";
  return continuation.invalid_reason();
}

namespace {

using detail::format_number;

MapStatus status_of(SolveStatus s) {
  switch (s) {
    case SolveStatus::converged: return MapStatus::solved;
    case SolveStatus::beyond_limit: return MapStatus::beyond_limit;
    case SolveStatus::outside_range: return MapStatus::outside_range;
    case SolveStatus::infeasible: return MapStatus::physical_limit;
    case SolveStatus::invalid_request: return MapStatus::invalid;
    case SolveStatus::not_converged: return MapStatus::not_converged;
    case SolveStatus::interrupted: return MapStatus::interrupted;
  }
  return MapStatus::not_converged;
}

/// The seeds of the boundary curves: points of handling curves on some grid
/// lines next to the limit (their first fold), where stability changes
/// before it, and where the steer angle turns back before it (the edge).
struct BoundarySeeds {
  std::vector<SteadyState> fold, stability, edge;
};

/// The grid lines whose handling curves seed the boundary curves: `count`
/// of them spread over the lines, the first and the last among them.
std::vector<std::size_t> seed_lines(std::size_t lines, std::size_t count) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < count; ++k) {
    out.push_back(count == 1 ? 0 : (k * (lines - 1) + (count - 1) / 2) / (count - 1));
  }
  return out;
}

/// The handling curve of grid line j from ay = 0 through its fold, on the
/// map's side (`right`: every first input turns right).
Curve seed_curve(const Model& model, const MapOptions& o, const MapGrid& grid, std::size_t j, bool right) {
  const bool radius_lines = grid.plane == MapPlane::ay_radius;
  const double held = grid.second[j];
  const Manoeuvre man = radius_lines ? Manoeuvre::constant_radius(held) : Manoeuvre::constant_speed(held, o.ax);
  ContinuationOptions c = o.continuation;
  c.ay_start = 0.0;
  c.ay_end.reset();
  if (!radius_lines && right) c.ay_end = -1e6;  // a right turn at constant speed; never reached
  CurveTracer tracer(model, c);
  Curve curve = tracer.trace(man);
  // Over (delta, u) the branch that steers the grid's way: above the
  // critical speed of an oversteering car delta and ay have opposite signs.
  if (grid.plane == MapPlane::steer_speed && curve.points.size() > 1 &&
      curve.points[1].state.delta * (right ? -1.0 : 1.0) < 0.0) {
    c.ay_end = right ? std::optional<double>() : std::optional<double>(-1e6);
    CurveTracer other(model, c);
    curve = other.trace(man);
  }
  return curve;
}

/// The seeds on one handling curve, up to its first fold.
void collect_seeds(const Curve& curve, BoundarySeeds& seeds) {
  for (std::size_t k = 0; k < curve.points.size(); ++k) {
    const CurvePoint& p = curve.points[k];
    if (p.kind == PointKind::fold) {
      seeds.fold.push_back(p.state);
      break;
    }
    if (p.kind == PointKind::stability) seeds.stability.push_back(p.state);
    // The steer angle turns back before the fold: the nearer of the two
    // points around its turn, which the edge's corrector polishes.
    if (k > 0 && curve.points[k - 1].rates.delta * p.rates.delta < 0.0) {
      const CurvePoint& q = curve.points[k - 1];
      seeds.edge.push_back(std::abs(q.rates.delta) < std::abs(p.rates.delta) ? q.state : p.state);
    }
  }
}

BoundarySeeds boundary_seeds(const Model& model, const MapOptions& o, const MapGrid& grid) {
  const std::size_t lines = grid.second.size();
  const std::size_t count = std::min<std::size_t>(lines, static_cast<std::size_t>(o.seed_lines));
  // The side of the map: left turns unless every first input turns right.
  const bool right = std::all_of(grid.first.begin(), grid.first.end(), [](double x) { return x < 0.0; });
  BoundarySeeds seeds;
  for (std::size_t j : seed_lines(lines, count)) collect_seeds(seed_curve(model, o, grid, j, right), seeds);
  return seeds;
}

}  // namespace

struct MapBuilder::Impl {
  Impl(Model m, const MapOptions& o) : model(std::move(m)), options(o), tracer(model, o.continuation) {
    const std::string why = options.invalid_reason();
    if (!why.empty()) throw OptionsError("MapOptions: " + why);
    if (options.ax != 0.0 && !model.longitudinal()) {
      throw OptionsError("MapOptions: ax != 0 needs the quasi-steady model (ModelOptions::longitudinal)");
    }
    if (options.ax < 0.0 && !model.vehicle().has_brakes) {
      throw OptionsError("MapOptions: braking (ax < 0) needs the brake balance: [brakes] front_share");
    }
    equations = detail::make_model_policy<detail::MapEquations>(model, model, options);
  }

  Model model;
  MapOptions options;
  CurveTracer tracer;
  detail::PerModelPolicy<detail::MapEquations> equations;
};

MapBuilder::MapBuilder(Model model, const MapOptions& options)
    : impl_(std::make_unique<Impl>(std::move(model), options)) {}
MapBuilder::~MapBuilder() = default;
MapBuilder::MapBuilder(MapBuilder&&) noexcept = default;
MapBuilder& MapBuilder::operator=(MapBuilder&&) noexcept = default;

const Model& MapBuilder::model() const { return impl_->model; }
const MapOptions& MapBuilder::options() const { return impl_->options; }

SurfaceSlopes MapBuilder::slopes(const SteadyState& state) {
  if (!(state.u > 0.0)) return {};
  return std::visit(
      [&](auto& eq) {
        return detail::map_slopes(*eq, state);
      },
      impl_->equations);
}

void MapBuilder::line(const MapGrid& grid, std::size_t j, std::vector<MapPoint>& nodes) {
  if (impl_->options.ax != 0.0 && grid.plane == MapPlane::ay_radius) {
    throw OptionsError("MapOptions: ax != 0 needs speed lines: at a held radius the speed would change");
  }
  nodes.assign(grid.first.size(), MapPoint{});
  const double held = grid.second.at(j);
  const bool radius_lines = grid.plane == MapPlane::ay_radius;
  const Manoeuvre man =
      radius_lines ? Manoeuvre::constant_radius(held) : Manoeuvre::constant_speed(held, impl_->options.ax);
  std::vector<double> values(grid.first.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double x = grid.first[i];
    values[i] = grid.plane == MapPlane::radius_speed ? held * held / x : x;  // ay = u^2 / R
  }
  const BranchParameter parameter =
      grid.plane == MapPlane::steer_speed ? BranchParameter::steer : BranchParameter::ay;
  const std::vector<SolveResult> answers = impl_->tracer.solve_on_branch(man, parameter, values);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    MapPoint& p = nodes[i];
    p.kind = MapPointKind::node;
    p.plane = grid.plane;
    p.i = static_cast<int>(i);
    p.j = static_cast<int>(j);
    p.first = grid.first[i];
    p.second = held;
    p.status = status_of(answers[i].summary.status);
    if (p.status == MapStatus::solved) {
      p.state = answers[i].state;
      p.slopes = slopes(p.state);
    } else {
      p.message = answers[i].summary.message;
    }
  }
}

MapBoundaries MapBuilder::boundaries(const MapGrid& grid) {
  MapBoundaries out;
  const MapOptions& o = impl_->options;
  if (!o.fold_curve && !o.stability_curve && !(o.edge_curve && grid.plane == MapPlane::steer_speed)) return out;
  const BoundarySeeds seeds = boundary_seeds(impl_->model, o, grid);
  std::visit(
      [&](auto& eq) {
        auto run = [&](detail::BoundaryTest test, const std::vector<SteadyState>& from, std::vector<MapPoint>& points,
                       std::string& note, const char* none) {
          out.complete &= detail::trace_boundary(*eq, test, from, grid, points, note, none);
        };
        if (o.fold_curve) {
          run(detail::BoundaryTest::fold, seeds.fold, out.fold, out.fold_note,
              "none: no handling curve on the seed lines folds within the model's range");
        }
        if (o.edge_curve && grid.plane == MapPlane::steer_speed) {
          run(detail::BoundaryTest::edge, seeds.edge, out.edge, out.edge_note,
              "none: the steer angle rises up to the limit on every seed line");
        }
        // (A quasi-steady state is not an equilibrium: no stability, so no stability curve.)
        if (o.stability_curve && impl_->model.longitudinal()) {
          out.stability_note = "none: a quasi-steady state (ax != 0) is not an equilibrium, its stability is not judged";
        } else if (o.stability_curve && impl_->model.stability() == StabilityCriterion::motion) {
          run(detail::BoundaryTest::stability, seeds.stability, out.stability, out.stability_note,
              "none: stability does not change before the limit on the seed lines");
        }
      },
      impl_->equations);
  return out;
}

SteadyStateMap MapBuilder::build(const MapGrid& grid) {
  SteadyStateMap map;
  map.grid = grid;
  const std::string why = grid.invalid_reason(impl_->model.range());
  if (!why.empty()) throw OptionsError("MapGrid: " + why);
  std::vector<MapPoint> line_nodes;
  map.nodes.reserve(grid.nodes());
  for (std::size_t j = 0; j < grid.second.size(); ++j) {
    line(grid, j, line_nodes);
    map.nodes.insert(map.nodes.end(), line_nodes.begin(), line_nodes.end());
  }
  map.boundaries = boundaries(grid);
  return map;
}

SteadyStateMap make_map(const Model& model, const MapGrid& grid, const MapOptions& options) {
  MapBuilder builder(model, options);
  return builder.build(grid);
}

}  // namespace cornering
