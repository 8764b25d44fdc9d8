// The boundary curves of a map (internal): the limit, stability and edge
// curves, each the continuation core (continuation/arclength.hpp, its loop
// continuation/follow.hpp) on the boundary problem (boundary_problem.hpp)
// from a seed, both ways, with the map's observers on each step:
//   targets   the cuts at the grid lines: every value of the line level (a
//             speed, or a radius) the step crosses, solved with it held;
//   end       the range of the grid lines: the curve ends past the last one;
//   stops     where the map ends: the model's range, ay reaching 0, the
//             switch of the differential's regime (not followed across),
//             and, for the stability and edge curves, the limit curve met.
#pragma once

#include "continuation/follow.hpp"
#include "map/boundary_problem.hpp"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

namespace cornering::detail {

/// The observers of one direction of a boundary curve, as the core's loop
/// (follow.hpp) calls them. The points it emits are the cuts and the
/// regular points, in order along the curve.
template <class Diff>
class BoundaryObservers {
 public:
  using Problem = BoundaryProblem<Diff>;
  using Core = Arclength<Problem>;
  using Vec = typename Problem::Vec;
  using At = Cursor<Vec>;
  using Step = typename Core::Step;
  using Eq = MapEquations<Diff>;
  /// How a direction ended: `complete` false when the numerics cut it short.
  struct Stop {
    bool complete;
    std::string why;
  };
  /// What the stops compare with: the principal branch at the seed.
  struct Seed {
    int principal_sign;  ///< sign of det(dF/dz)
    double ay_sign;      ///< the side of the map (+1 left turns, -1 right)
  };

  /// Why a curve ends at a regime switch: the clutch's, or under traction and braking also the brakes'.
  static constexpr const char* kRegimeStop =
      is_quasi_v<Diff> ? "the differential's clutch or the drive/brake regime changes state (the curve is not "
                         "followed across)"
                       : "the clutch of the differential changes state (the curve is not followed across)";

  /// Cuts at `sorted_cuts` (ascending), ends outside [lo, hi]; the points into `points`.
  BoundaryObservers(Core& core, Eq& eq, const LineLevel<Diff>& level, const std::vector<double>& sorted_cuts,
                    double lo, double hi, const Seed& seed, std::vector<Vec>& points)
      : core_(core), eq_(eq), level_(level), cuts_(sorted_cuts), lo_(lo), hi_(hi), seed_(seed), points_(points) {}

  /// The smallest step: below it a rejected step stalls the curve.
  static constexpr double kMinStep = 1e-9;

  /// The steps of a boundary curve: from a quarter of the largest, halved
  /// down to 1e-9, grown by half after every accepted step.
  static StepControl steps(const MapOptions& o) { return {0.25 * o.curve_max_step, kMinStep, o.curve_max_step}; }

  /// The budget of steps (accepted or not) per direction, and a cancel.
  std::optional<Stop> before_step() {
    const MapOptions& o = eq_.options();
    if (attempts_ == o.curve_max_points) {
      return Stop{false, "reached the budget of " + std::to_string(o.curve_max_points) + " points"};
    }
    ++attempts_;
    if (o.cancel && o.cancel->load(std::memory_order_relaxed)) return Stop{false, "interrupted"};
    return std::nullopt;
  }

  bool accept(const At&, Step&) { return true; }  // (no event of a step needs placing first)
  void rejected() {}

  /// A curve that runs into the switch of a limited-slip clutch ends there:
  /// past it the other law holds, where the curve would be another one.
  /// Anything else is the numerics failing.
  Stop stalled(const At& at) {
    if (std::abs(eq_.switch_at(at.y)) <= 1e-6) return {true, kRegimeStop};
    return {false, "the step fell below " + format_number(kMinStep) + " without a solution"};
  }

  /// The accepted step: its cuts in order (the targets); the end of the
  /// range; the stops; the new point.
  std::optional<Stop> on_step(const At& at, Step& step) {
    cut(at, step.y);
    if (past_range(step.y)) return Stop{true, ""};  // the range's end (a grid line) is the last cut
    const std::string out = outside(step.y);
    if (!out.empty()) return Stop{true, out};
    emit(step.y);
    return std::nullopt;
  }

  /// To the new point, the test function's borders with it.
  bool advance(At& at, const Step& step) {
    core_.problem().follow_to(step.y);
    at.y = step.y;
    at.t = step.t;
    return true;
  }

  /// Why w is outside what the map describes, or empty: the model's range,
  /// the side of the map, the regime of the differential, the limit curve.
  std::string outside(const Vec& w) {
    const std::optional<SteadyState> s = eq_.state_at(w);
    if (!s) return "a wheel lifts or a value is not finite";
    if (auto why = outside_model_range(eq_.model().range(), *s)) return *why;
    if (s->u > eq_.model().range().max_speed) return "u is beyond the model's range";
    if (!(s->ay * seed_.ay_sign > 0.0)) return "ay reaches 0";
    if (eq_.switch_at(w) < 0.0) return kRegimeStop;
    if (core_.problem().test() != BoundaryTest::fold && meets_limit_curve(w)) return "it meets the limit curve";
    return "";
  }

 private:
  /// Past the limit curve dF/dz changes sign: the principal branch ends there.
  bool meets_limit_curve(const Vec& w) const {
    typename Eq::Res F;
    typename Eq::Jac J;
    return eq_.evaluate(w, F, J).ok() && Eq::det_sign(J) != seed_.principal_sign;
  }

  /// The end of the curve: past the first or the last grid line.
  bool past_range(const Vec& w) const {
    const double p = level_.value(w);
    return p > hi_ || p < lo_;
  }

  /// A regular point of the curve, unless it is a cut already (on a grid line).
  void emit(const Vec& w) {
    if (!std::binary_search(cuts_.begin(), cuts_.end(), level_.value(w))) points_.push_back(w);
  }

  /// The targets of a step from the cursor to yb: every grid line it
  /// crosses (or ends on), solved with the line held from the secant guess
  /// and kept if the map describes it, emitted in their order along the step.
  void cut(const At& at, const Vec& yb) {
    const double pa = level_.value(at.y), pb = level_.value(yb);
    for (double c : cuts_) {
      if (!((c - pa) * (c - pb) < 0.0 || c == pb)) continue;
      if (pa == pb) continue;  // (a step along the line: no secant, and nothing to cut)
      Vec wc = core_.secant(at.y, yb, level_, c);
      if (core_.hold_level(wc, level_, c) && outside(wc).empty()) cut_points_.push_back(wc);
    }
    std::sort(cut_points_.begin(), cut_points_.end(),
              [&](const Vec& a, const Vec& b) { return at.t.dot(a - at.y) < at.t.dot(b - at.y); });
    for (const Vec& c : cut_points_) points_.push_back(c);
    cut_points_.clear();
  }

  Core& core_;
  Eq& eq_;
  const LineLevel<Diff>& level_;
  const std::vector<double>& cuts_;
  double lo_, hi_;
  Seed seed_;
  std::vector<Vec>& points_;
  std::vector<Vec> cut_points_;
  int attempts_ = 0;
};

/// One boundary curve through a seed state: both directions from it on the
/// core, cut at every grid line (`cuts`, the lines' speeds or radii) and
/// ended at their range. Its points are the map's rows of branch `branch`.
template <class Diff>
class BoundaryCurve {
 public:
  using Eq = MapEquations<Diff>;
  using Problem = BoundaryProblem<Diff>;
  using Core = Arclength<Problem>;
  using Observers = BoundaryObservers<Diff>;
  using Vec = typename Problem::Vec;

  BoundaryCurve(Eq& eq, BoundaryTest test, MapPlane plane)
      : eq_(eq), problem_(eq, test), core_(problem_, problem_.recipe()), level_{plane, eq.g()} {}

  /// Appends the curve's points to `out`; false when the numerics cut it
  /// short (the note says where).
  bool trace(const SteadyState& seed_state, const std::vector<double>& cuts, int branch, std::vector<MapPoint>& out,
             std::string& note) {
    Vec w;
    typename Observers::Seed seed{0, 1.0};
    if (std::optional<bool> complete = start(seed_state, w, seed, note)) return *complete;
    Vec t;
    if (!core_.tangent(w, level_.gradient(w), t)) {
      note = "the curve is singular at its seed";
      return false;
    }
    const double p0 = level_.value(w);
    // Orient to increase the line's value (speed or radius).
    if (level_.gradient(w).dot(t) < 0.0) t = -t;
    std::vector<double> sorted = cuts;
    std::sort(sorted.begin(), sorted.end());
    const double lo = sorted.front(), hi = sorted.back();
    std::vector<Vec> backward, forward;
    const typename Problem::Borders borders = problem_.borders();
    const typename Observers::Stop above = follow_from(w, t, sorted, lo, hi, seed, forward);
    problem_.set_borders(borders);  // the test function of the seed again, for the other way
    const typename Observers::Stop below = follow_from(w, -t, sorted, lo, hi, seed, backward);
    const std::size_t first = out.size();
    for (auto it = backward.rbegin(); it != backward.rend(); ++it) push(*it, branch, out);
    if (p0 >= lo && p0 <= hi) push(w, branch, out);
    for (const Vec& x : forward) push(x, branch, out);
    const bool complete = above.complete && below.complete;
    note = out.size() == first ? "no point within the range" : extent(out, first, below.why, above.why);
    return complete;
  }

 private:
  /// The seed on this curve: polished on its equations at its own speed (or
  /// radius), with the test function's borders and the principal branch
  /// there. A result when there is nothing to follow (true: no curve from
  /// this seed, not a failure); empty otherwise.
  std::optional<bool> start(const SteadyState& seed_state, Vec& w, typename Observers::Seed& seed, std::string& note) {
    w = eq_.point_of(seed_state);
    typename Eq::Res F;
    typename Eq::Jac J;
    if (!eq_.evaluate(w, F, J).ok()) {
      note = "its seed cannot be evaluated";
      return false;
    }
    seed.principal_sign = Eq::det_sign(J);
    if (problem_.test() != BoundaryTest::stability) problem_.init_borders(J);
    // The seed is a located fold or stability point: polish it on this
    // system, at its own speed (or radius).
    if (!core_.hold_level(w, level_, level_.value(w))) {
      note = "its seed (a point of a handling curve next to it) does not solve the curve's equations: not traced";
      return true;  // nothing was cut short: this seed gave no curve
    }
    const std::optional<SteadyState> s = eq_.state_at(w);
    seed.ay_sign = s && s->ay < 0.0 ? -1.0 : 1.0;
    return std::nullopt;
  }

  /// One direction from (w0, t0): its points, and how it ended.
  typename Observers::Stop follow_from(const Vec& w0, const Vec& t0, const std::vector<double>& sorted, double lo,
                                       double hi, const typename Observers::Seed& seed, std::vector<Vec>& points) {
    Cursor<Vec> at{w0, t0};
    StepControl steps = Observers::steps(eq_.options());
    Observers observers(core_, eq_, level_, sorted, lo, hi, seed, points);
    return follow(core_, at, steps, observers);
  }

  /// "u 12 to 30, delta 0.01 to 0.08; below: why; above: why"
  std::string extent(const std::vector<MapPoint>& out, std::size_t first, const std::string& why_below,
                     const std::string& why_above) const {
    const auto names = input_names(level_.plane);
    std::string note = std::string(names.second) + " " + format_number(out[first].second) + " to " +
                       format_number(out.back().second) + ", " + std::string(names.first) + " " +
                       format_number(out[first].first) + " to " + format_number(out.back().first);
    if (!why_below.empty()) note += "; below: " + why_below;
    if (!why_above.empty()) note += "; above: " + why_above;
    return note;
  }

  void push(const Vec& w, int branch, std::vector<MapPoint>& out) {
    const std::optional<SteadyState> s = eq_.state_at(w);
    if (!s) return;
    MapPoint p;
    const BoundaryTest test = problem_.test();
    p.kind = test == BoundaryTest::fold ? MapPointKind::fold
             : test == BoundaryTest::edge ? MapPointKind::edge
                                          : MapPointKind::stability;
    p.branch = branch;
    p.plane = level_.plane;
    p.status = MapStatus::solved;
    p.state = *s;
    std::tie(p.first, p.second) = inputs_of(level_.plane, *s);
    p.slopes = eq_.slopes(w);
    out.push_back(std::move(p));
  }

  Eq& eq_;
  Problem problem_;
  Core core_;
  LineLevel<Diff> level_;
};

}  // namespace cornering::detail
