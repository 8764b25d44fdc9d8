// The lines of a yaw moment diagram (internal; the definitions behind
// ymd_lines.hpp, compiled once per policy by ymd_<differential>.cpp).
//
// A grid line is the continuation core (continuation/arclength.hpp, its loop
// continuation/follow.hpp) on the line's problem: Newton on
//     [G(y); c(y)] = 0,     G the N - 1 balanced equations, c one more
// (the core's arclength hyperplane, a grid value held, or Cn = 0 for a trim
// point), with the exact Jacobian; its tangent is the null vector of dG/dy.
// The line's observers, on each accepted step:
//   switch    a limited-slip clutch that sticks or slips inside the step:
//             located, the step ends there, the other law from there on;
//   targets   every grid value the step crosses, solved with it held;
//   trim      Cn changing sign (constant-steer lines): located with Cn = 0;
//   fold      the varying input turning back: the line ends there, and the
//             nodes beyond are beyond its fold;
//   range     a rear spin beyond the model's range ends the line.
#pragma once

#include "continuation/follow.hpp"
#include "steady_state/solver_detail.hpp"
#include "ymd/ymd_lines.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace cornering::detail {

namespace ymd {

/// A line's problem for the continuation core (arclength.hpp).
template <class Diff>
class LineProblem {
 public:
  using Eq = YmdLines<Diff>;
  static constexpr int K = Eq::K;
  static constexpr int B = Eq::B;
  using Vec = typename Eq::Vec;
  struct Outcome {
    bool converged = false;
    int iterations = 0;
    Feasibility feasibility;
  };

  explicit LineProblem(const Eq& eq) : eq_(eq) {}

  Recipe recipe() const { return {10, 12, eq_.options().max_turn_deg, false}; }
  const Outcome& last() const { return last_; }
  void restore(const Vec&, const Outcome& o) { last_ = o; }

  /// Newton on [G(y); c(y)] = 0 from y, for a constraint c(y, grad).
  template <class Constraint>
  Outcome correct(Vec& y, const Constraint& c, int max_iterations) {
    last_ = newton(y, c, max_iterations);
    return last_;
  }

  /// The unit tangent at a solved y, oriented by `previous`.
  bool tangent(const Vec& y, const Vec& previous, Vec& t) {
    typename Eq::Res F;
    typename Eq::Jac J;
    if (!eq_.evaluate(eq_.full(y), F, J).ok()) return false;
    typename Eq::BVec G;
    typename Eq::BJac A;
    eq_.balanced(F, J, G, A);
    Eigen::Matrix<double, K, K> M;
    M.template topRows<B>() = A;
    M.row(B) = previous.transpose();
    SmallLU<K> lu;
    if (!lu.compute(M)) return false;
    t = lu.solve(Vec::Unit(B));
    const double n = t.norm();
    if (!(n > 0.0) || !std::isfinite(n)) return false;
    t /= n;
    if (t.dot(previous) < 0.0) t = -t;
    return true;
  }

 private:
  template <class Constraint>
  Outcome newton(Vec& y, const Constraint& c, int max_iterations) {
    for (int it = 0; it <= max_iterations; ++it) {
      typename Eq::Res F;
      typename Eq::Jac J;
      const Feasibility f = eq_.evaluate(eq_.full(y), F, J);
      if (!f.ok()) return {false, it, f};
      typename Eq::BVec G;
      typename Eq::BJac A;
      eq_.balanced(F, J, G, A);
      Vec grad;
      const double e = c(y, grad);
      Vec R;
      R.template head<B>() = G;
      R[B] = e;
      const double norm = R.cwiseAbs().maxCoeff();
      if (!std::isfinite(norm)) return {false, it, {Feasibility::Code::non_finite, 0}};
      if (norm <= eq_.tolerance()) return {true, it, {}};
      if (it == max_iterations) break;
      Eigen::Matrix<double, K, K> M;
      M.template topRows<B>() = A;
      M.row(B) = grad.transpose();
      SmallLU<K> lu;
      if (!lu.compute(M)) break;
      y -= lu.solve(R);
      if (!y.allFinite()) return {false, it, {Feasibility::Code::non_finite, 0}};
    }
    return {false, max_iterations, {}};
  }

  const Eq& eq_;
  Outcome last_;
};

/// The level Cn of a line (for the trim point: Cn held at 0).
template <class Diff>
struct YawLevel {
  using Eq = YmdLines<Diff>;
  using Vec = typename Eq::Vec;
  const Eq* eq;
  double value(const Vec& y) const {
    double cn = NAN;
    Vec grad;
    return eq->yaw(y, cn, grad).ok() ? cn : NAN;
  }
  struct Held {
    const Eq* eq;
    double target;
    double operator()(const Vec& y, Vec& grad) const {
      double cn = NAN;
      if (!eq->yaw(y, cn, grad).ok()) {
        grad.setZero();
        return NAN;
      }
      return cn - target;
    }
  };
  Held held(double target) const { return {eq, target}; }
};

/// How one direction of a line ended; the targets it did not reach get its status.
struct Stop {
  YmdStatus status = YmdStatus::solved;  ///< solved: every target reached
  std::string why;
};

/// The grid values one direction of a line aims at, in the order it meets them.
struct Targets {
  std::vector<double> value;
  std::vector<int> index;  ///< the value's index in its grid (for the caller)
};

/// A person's angle: "beta = 3.5 deg".
inline std::string angle(const char* name, double rad) {
  return std::string(name) + " = " + format_number(degrees_from_radians(rad)) + " deg";
}

/// The observers of one direction of a line, as the core's loop calls them.
template <class Diff>
class LineObservers {
 public:
  using Eq = YmdLines<Diff>;
  using Problem = LineProblem<Diff>;
  using Core = Arclength<Problem>;
  using Vec = typename Eq::Vec;
  using At = Cursor<Vec>;
  using Step = typename Core::Step;
  using Stop = ymd::Stop;
  /// found(k, y): target k solved at y (y[0] is exactly its value);
  /// trim(y): a point of Cn = 0.
  template <class Found, class Trim>
  LineObservers(Core& core, Eq& eq, const Targets& targets, double dir, bool trim, Found&& found, Trim&& trim_found)
      : core_(core), eq_(eq), targets_(targets), dir_(dir), trim_(trim), found_(found), trim_found_(trim_found) {}

  static constexpr double kMinStep = 1e-9;

  std::optional<Stop> before_step() {
    const YmdOptions& o = eq_.options();
    if (o.cancel && o.cancel->load(std::memory_order_relaxed)) return Stop{YmdStatus::interrupted, "interrupted"};
    if (next_ >= targets_.value.size()) return Stop{};
    if (steps_++ == o.max_steps) {
      return Stop{YmdStatus::not_converged, "the line reached its budget of " + std::to_string(o.max_steps) + " steps"};
    }
    return std::nullopt;
  }

  /// A switch of the differential's regime inside the step ends the step there.
  bool accept(const At& at, Step& step) {
    switch_to_.reset();
    if constexpr (Diff::switches) {
      const double g0 = eq_.switch_at(at.y);
      const double g1 = eq_.switch_at(step.y);
      if (!(g1 < 0.0 && g0 >= -1e-12)) return true;
      Vec y_switch;
      const bool located = core_.illinois(
          g0, step.ds, g1,
          [&](double s, Vec& p) -> std::optional<double> {
            if (!core_.point_at(at.y, at.t, s, p)) return std::nullopt;
            return eq_.switch_at(p);
          },
          [](double, double f, double sa, double s1) { return std::abs(f) <= 1e-13 || std::abs(s1 - sa) <= 1e-14; },
          true, 100, y_switch);
      if (!located) return true;  // (the step stands; the next one sees the sign change again)
      switch_to_ = eq_.regime_after(y_switch);
      step.y = y_switch;
      step.t = core_.tangent_at(y_switch, at.t);
      step.ds = at.t.dot(y_switch - at.y);
      step.turn_cos = step.t.dot(at.t);
    }
    return true;
  }

  void rejected() {}

  /// The step fell below the smallest: a physical limit just ahead, or the numerics.
  Stop stalled(const At& at) {
    const Vec ahead = at.y + 1e-6 * at.t;
    typename Eq::Res F;
    typename Eq::Jac J;
    const Feasibility f = eq_.evaluate(eq_.full(ahead), F, J);
    const char* name = eq_.varying() == Eq::vary_beta ? "beta" : "delta";
    if (!f.ok()) return {YmdStatus::physical_limit, describe(f) + " past " + angle(name, at.y[0])};
    return {YmdStatus::not_converged,
            "the continuation stalled at " + angle(name, at.y[0]) + " (the step fell below 1e-9 without a solution)"};
  }

  std::optional<Stop> on_step(const At& at, Step& step) {
    Vec end = step.y;
    double s_end = step.ds;
    std::optional<Stop> stop;
    const char* name = eq_.varying() == Eq::vary_beta ? "beta" : "delta";
    if (step.t[0] * dir_ <= 0.0) {  // the varying input turns back inside the step: locate where
      Vec y_fold = step.y;
      const bool located = core_.illinois(
          at.t[0] * dir_, step.ds, step.t[0] * dir_,
          [&](double s, Vec& p) -> std::optional<double> {
            if (!core_.point_at(at.y, at.t, s, p)) return std::nullopt;
            Vec t;
            if (!core_.tangent(p, at.t, t)) return std::nullopt;
            return t[0] * dir_;
          },
          [](double, double f, double sa, double s1) { return std::abs(f) <= 1e-12 || std::abs(s1 - sa) <= 1e-13; },
          true, 100, y_fold);
      if (located) {
        end = y_fold;
        s_end = at.t.dot(y_fold - at.y);
      }
      stop = Stop{YmdStatus::beyond_fold, "the line folds at " + angle(name, end[0]) + " (" + fold_kind(end) + ")"};
    }
    if (std::optional<Stop> s = targets(at, end, s_end)) return s;
    if (trim_) trim(at, end, s_end);
    if (stop) return stop;
    if (const std::string why = eq_.outside(step.y); !why.empty()) {
      return Stop{YmdStatus::outside_range, why + " past " + angle(name, at.y[0])};
    }
    return std::nullopt;
  }

  /// To the new point; after a switch, the other law's tangent from there.
  bool advance(At& at, const Step& step) {
    at.y = step.y;
    if (switch_to_) {
      eq_.set_regime(*switch_to_);
      at.t = core_.tangent_at(step.y, step.t);
      switch_to_.reset();
      return false;
    }
    at.t = step.t;
    return true;
  }

 private:
  /// What runs out at a fold: the null vector's largest share among the
  /// solved unknowns (the spins: the rear axle's longitudinal force peaks;
  /// ay: the lateral forces).
  std::string fold_kind(const Vec& y) {
    Vec t;
    if (!core_.tangent(y, Vec::Unit(0), t)) return "dG/dy singular";
    const int spins = Diff::spin_unknowns;
    double spin = 0.0;
    for (int k = 1; k <= spins; ++k) spin = std::max(spin, std::abs(t[k]));
    const double lambda = std::abs(t[Eq::K - 1]);
    return spin > lambda ? "the rear axle cannot hold the speed: its longitudinal force peaks"
                         : "the lateral balance has no solution past it";
  }

  /// The targets between at.y and yb (arclength sb along at.t), solved.
  std::optional<Stop> targets(const At& at, const Vec& yb, double sb) {
    const double pb = yb[0];
    while (next_ < targets_.value.size()) {
      const double c = targets_.value[next_];
      if ((c - pb) * dir_ > 0.0) break;  // beyond this step
      Vec yc;
      const char* name = eq_.varying() == Eq::vary_beta ? "beta" : "delta";
      if (!core_.intercept(at.y, at.t, yb, sb, Component<Vec>{0}, c, yc)) {
        return Stop{YmdStatus::not_converged, "Newton failed at " + angle(name, c) + " on the line"};
      }
      yc[0] = c;  // (held exactly: the row reports the grid value)
      if (const std::string why = eq_.outside(yc); !why.empty()) {
        return Stop{YmdStatus::outside_range, why + " at " + angle(name, c)};
      }
      found_(targets_.index[next_], yc);
      ++next_;
    }
    return std::nullopt;
  }

  /// A change of sign of Cn between at.y and yb: the trim point.
  void trim(const At& at, const Vec& yb, double sb) {
    const YawLevel<Diff> level{&eq_};
    const double ca = level.value(at.y), cb = level.value(yb);
    if (!(ca * cb < 0.0 || (cb == 0.0 && ca != 0.0))) return;
    Vec yt;
    if (core_.intercept(at.y, at.t, yb, sb, level, 0.0, yt)) trim_found_(yt);
  }

  Core& core_;
  Eq& eq_;
  const Targets& targets_;
  double dir_;
  bool trim_;
  std::function<void(int, const Vec&)> found_;
  std::function<void(const Vec&)> trim_found_;
  std::size_t next_ = 0;
  int steps_ = 0;
  std::optional<int> switch_to_;
};

/// The targets of one direction from `start` (dir = +1: the values above it,
/// ascending; -1: below it, descending); a value equal to `start` in neither.
inline Targets targets_from(const std::vector<double>& values, double start, double dir) {
  Targets t;
  std::vector<int> order;
  for (int k = 0; k < static_cast<int>(values.size()); ++k) {
    if ((values[k] - start) * dir > 0.0) order.push_back(k);
  }
  std::sort(order.begin(), order.end(), [&](int a, int b) { return values[a] * dir < values[b] * dir; });
  for (int k : order) {
    t.value.push_back(values[k]);
    t.index.push_back(k);
  }
  return t;
}

}  // namespace ymd

template <class Diff>
std::string YmdLines<Diff>::outside(const Vec& y) const {
  const Kinematics<double> k = input_.unpack(full(y));
  // (The front slips of the quasi-steady model, 0 otherwise, are bound like the rear spins.)
  const double xi = std::max({std::abs(k.xi21), std::abs(k.xi22), std::abs(k.kappa11), std::abs(k.kappa12)});
  const ModelRange& range = model_.range();
  if (xi > range.max_abs_xi) {
    return "|xi| = " + format_number(xi) + " is beyond the model's range (" + format_number(range.max_abs_xi) + ")";
  }
  return "";
}

template <class Diff>
YmdPoint YmdLines<Diff>::point_at(const Vec& y, YmdPointKind kind) const {
  YmdPoint p;
  p.kind = kind;
  const WVec w = full(y);
  Res F;
  Jac J;
  if (!evaluate(w, F, J).ok()) {
    p.status = YmdStatus::not_converged;
    p.message = "the solved point cannot be evaluated again";
    return p;
  }
  Forces<double> f{};
  typename Input::template Residual<double> Fd;
  if (!input_(w, Fd, &f).ok()) {
    p.status = YmdStatus::not_converged;
    p.message = "the solved point cannot be evaluated again";
    return p;
  }
  const Kinematics<double> k = input_.unpack(w);
  p.state = make_steady_state(Manoeuvre::constant_speed(u_), k, f, model_.derived().l);
  set_torques(model_.vehicle().rear_axle.rolling_radius, f, p.state);
  p.state.clutch = Diff::clutch(model_, input_.regime());
  p.beta = k.beta;
  p.delta = k.delta;
  p.u = u_;
  p.status = YmdStatus::solved;
  p.Cn = F[kYaw];
  p.N = mgl_ * F[kYaw];
  // Total derivatives at u held: the solved unknowns x = w[kSpin ..] move
  // with beta (or delta) so that the balanced rows G stay 0:
  // dx = -G_x^-1 G_p, dCn = Cn_p + Cn_x dx.
  Eigen::Matrix<double, B, B> Gx;
  Eigen::Matrix<double, B, 2> Gp;
  Eigen::Matrix<double, 1, B> Cx = J.row(kYaw).template segment<B>(kSpin);
  int r = 0;
  for (int i = 0; i < N; ++i) {
    if (i == kYaw) continue;
    Gx.row(r) = J.row(i).template segment<B>(kSpin);
    Gp(r, 0) = J(i, Input::kBeta);
    Gp(r, 1) = J(i, Input::kDelta);
    ++r;
  }
  SmallLU<B> lu;
  if (lu.compute(Gx)) {
    const BVec dx_beta = -lu.solve(Gp.col(0));
    const BVec dx_delta = -lu.solve(Gp.col(1));
    const double db = mgl_ * (J(kYaw, Input::kBeta) + Cx.dot(dx_beta));
    const double dd = mgl_ * (J(kYaw, Input::kDelta) + Cx.dot(dx_delta));
    if (std::isfinite(db)) p.dN_dbeta = db;
    if (std::isfinite(dd)) p.dN_ddelta = dd;
  }
  return p;
}

template <class Diff>
bool YmdLines<Diff>::straight_start(double u, Vec& y, std::string& why) {
  set_line(vary_delta, 0.0, u);
  const Hyperplane<Vec> zero_steer{Vec::Unit(0), 0.0};
  ymd::LineProblem<Diff> problem(*this);
  // The regime that holds in straight running: the start regime, else the others in turn.
  const int regimes = Diff::regimes(model_);
  for (int k = 0; k < regimes; ++k) {
    set_regime((Diff::start_regime(model_) + k) % regimes);
    y = Vec::Zero();  // free rolling: xi = 0, Mz2 = 0, ay = 0
    const auto out = problem.correct(y, zero_steer, 30);
    if (out.converged && switch_at(y) >= -1e-12) return true;
    why = out.feasibility.ok() ? "Newton did not converge in straight running" : describe(out.feasibility);
  }
  why = "no straight running at u = " + format_number(u) + " m/s: " + why;
  return false;
}

template <class Diff>
void YmdLines<Diff>::spine(const YmdGrid& grid) {
  if (spine_speed_ == grid.speed && spine_delta_ == grid.delta) return;
  spine_speed_ = grid.speed;
  spine_delta_ = grid.delta;
  spine_.assign(grid.delta.size(), SpinePoint{});
  Vec y0;
  std::string why;
  if (!straight_start(grid.speed, y0, why)) {
    for (SpinePoint& s : spine_) {
      s.status = YmdStatus::not_converged;
      s.message = why;
    }
    return;
  }
  const int regime0 = regime();
  for (std::size_t j = 0; j < grid.delta.size(); ++j) {
    if (grid.delta[j] == 0.0) spine_[j] = {YmdStatus::solved, y0, regime0, ""};
  }
  for (double dir : {1.0, -1.0}) {
    const ymd::Targets targets = ymd::targets_from(grid.delta, 0.0, dir);
    if (targets.value.empty()) continue;
    set_line(vary_delta, 0.0, grid.speed);
    set_regime(regime0);
    ymd::LineProblem<Diff> problem(*this);
    Arclength<ymd::LineProblem<Diff>> core(problem, problem.recipe());
    Cursor<Vec> at{y0, Vec::Unit(0) * dir};
    if (!core.tangent(y0, Vec::Unit(0) * dir, at.t)) at.t = Vec::Unit(0) * dir;
    StepControl steps{0.25 * options_.max_step, ymd::LineObservers<Diff>::kMinStep, options_.max_step};
    ymd::LineObservers<Diff> observers(
        core, *this, targets, dir, false,
        [&](int k, const Vec& y) { spine_[k] = {YmdStatus::solved, y, regime(), ""}; }, [](const Vec&) {});
    const ymd::Stop stop = follow(core, at, steps, observers);
    if (stop.status == YmdStatus::solved) continue;
    for (int k : targets.index) {
      if (spine_[k].status == YmdStatus::solved) continue;
      spine_[k].status = stop.status;
      spine_[k].message = "the line of zero sideslip does not reach " + ymd::angle("delta", grid.delta[k]) + ": " +
                          stop.why;
    }
  }
}

template <class Diff>
void YmdLines<Diff>::line(const YmdGrid& grid, std::size_t j, std::vector<YmdPoint>& nodes,
                          std::vector<YmdPoint>& trim) {
  trim.clear();
  nodes.assign(grid.beta.size(), YmdPoint{});
  const double delta = grid.delta.at(j);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    nodes[i].i = static_cast<int>(i);
    nodes[i].j = static_cast<int>(j);
    nodes[i].beta = grid.beta[i];
    nodes[i].delta = delta;
    nodes[i].u = grid.speed;
  }
  auto fill = [&](YmdStatus status, const std::string& why) {
    for (YmdPoint& p : nodes) {
      if (p.status == YmdStatus::solved) continue;
      p.status = status;
      p.message = why;
    }
  };
  if (options_.cancel && options_.cancel->load(std::memory_order_relaxed)) {
    fill(YmdStatus::interrupted, "interrupted");
    return;
  }
  spine(grid);
  const SpinePoint& start = spine_[j];
  if (start.status != YmdStatus::solved) {
    fill(start.status, start.message);
    return;
  }
  auto found = [&](int i, const Vec& y) {
    YmdPoint p = point_at(y, YmdPointKind::node);
    p.i = i;
    p.j = static_cast<int>(j);
    p.beta = grid.beta[i];
    p.delta = delta;
    nodes[i] = std::move(p);
  };
  auto trim_found = [&](const Vec& y) {
    YmdPoint p = point_at(y, YmdPointKind::trim);
    p.j = static_cast<int>(j);
    p.delta = delta;
    trim.push_back(std::move(p));
  };
  Vec y0 = start.y;
  y0[0] = 0.0;  // on the constant-steer line, beta = 0
  set_line(vary_beta, delta, grid.speed);
  set_regime(start.regime);
  for (std::size_t i = 0; i < grid.beta.size(); ++i) {
    if (grid.beta[i] == 0.0) found(static_cast<int>(i), y0);
  }
  if (options_.trim) {
    double cn = NAN;
    Vec grad;
    if (yaw(y0, cn, grad).ok() && cn == 0.0) trim_found(y0);
  }
  for (double dir : {1.0, -1.0}) {
    const ymd::Targets targets = ymd::targets_from(grid.beta, 0.0, dir);
    set_line(vary_beta, delta, grid.speed);
    set_regime(start.regime);
    ymd::LineProblem<Diff> problem(*this);
    Arclength<ymd::LineProblem<Diff>> core(problem, problem.recipe());
    Cursor<Vec> at{y0, Vec::Unit(0) * dir};
    if (!core.tangent(y0, Vec::Unit(0) * dir, at.t)) at.t = Vec::Unit(0) * dir;
    StepControl steps{0.25 * options_.max_step, ymd::LineObservers<Diff>::kMinStep, options_.max_step};
    // Trim points are looked for out to the grid's ends (and not beyond).
    ymd::LineObservers<Diff> observers(core, *this, targets, dir, options_.trim, found, trim_found);
    const ymd::Stop stop = follow(core, at, steps, observers);
    if (stop.status != YmdStatus::solved) {
      for (int k : targets.index) {
        YmdPoint& p = nodes[k];
        if (p.status == YmdStatus::solved) continue;
        p.status = stop.status;
        p.message = stop.why;
      }
    }
  }
}

template <class Diff>
YmdPoint YmdLines<Diff>::straight(const YmdGrid& grid) {
  Vec y;
  std::string why;
  YmdPoint p;
  if (!straight_start(grid.speed, y, why)) {
    p.status = YmdStatus::not_converged;
    p.message = why;
    p.beta = p.delta = 0.0;
    p.u = grid.speed;
    return p;
  }
  p = point_at(y, YmdPointKind::node);
  p.beta = p.delta = 0.0;
  return p;
}

}  // namespace cornering::detail

/// The explicit instantiation of one policy (inside namespace cornering::detail).
#define CORNERING_YMD_INSTANTIATE(Diff) template class YmdLines<Diff>
