// The observers of a handling curve (internal): what acts on each step the
// continuation core (arclength.hpp) proposes along the curve of one
// manoeuvre, in the order continuation.cpp calls them. They intercept the
// target values of solve_on_branch, end the curve at its end ay, locate and
// emit folds, end it back at the start ay past a fold, stop it at a bound of
// the model's range, locate changes of stability, and switch the regime of
// the differential where its law changes. Every event is located with the
// core's one root finder (Arclength::illinois) or its level intercept.
#pragma once

#include "continuation/arclength.hpp"
#include "continuation/steady_state_problem.hpp"
#include "cornering/continuation/continuation.hpp"
#include "cornering/internal/drivetrain/differentials.hpp"
#include "steady_state/solver_detail.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cornering::detail::handling {

/// A target of solve_on_branch: a value of the component it is met on (the
/// parameter lambda = ay / g, or the steer angle), and where its answer goes.
struct Target {
  double value;
  std::size_t index;
};

/// How a curve ended, as the observers report it.
struct Stop {
  StopReason reason;
  std::string message;
};

/// What the observers of one curve share: the core and its problem, the
/// curve being recorded, the direction of travel in ay and the start's lambda.
template <class Diff>
struct Trace {
  using Problem = SteadyStateProblem<Diff>;
  using Core = Arclength<Problem>;
  using Vec = typename Core::Vec;
  static constexpr int N = Problem::N;

  Core& core;
  Problem& problem;
  Curve& curve;
  double dir;        ///< +1 or -1: the direction in which ay rises from the start
  double lambda0;    ///< ay_start / g
  int folds = 0;     ///< folds passed so far
  const Vec* from = nullptr;    ///< the start of the part of the step not yet emitted
  const Vec* from_t = nullptr;  ///< its tangent

  /// The reported point at a solved y with unit tangent t (the cache holds y).
  CurvePoint make_point(const Vec& y, const Vec& t, PointKind kind, bool fold, const CorrectorOutcome& solved) {
    const auto& sys = problem.system();
    CurvePoint p;
    problem.engine().evaluate(y);  // free when y is the cached point, as it is after a solve
    p.state = state_at_cache(problem.engine());
    p.kind = kind;
    p.iterations = solved.iterations;
    p.residual_norm = solved.residual_norm;
    p.rates = rates_along(sys, y, t);  // along the tangent, in SI
    if (!fold && p.rates.ay != 0.0) {
      const double l = sys.model().derived().l;
      p.understeer_gradient = (p.rates.delta - l * p.rates.rho) / p.rates.ay;  // eq. (34)
    }
    return p;
  }

  /// The current step's start and tangent: the events of a step are emitted
  /// in the order of their arclength t . (y - y_step).
  const Vec* step_y = nullptr;
  const Vec* step_t = nullptr;

  /// Appends the point solved at y (by the solve `solved`, the core's last by
  /// default), after the step's pending event if that lies before it.
  void emit(const Vec& y, const Vec& t, PointKind kind, bool fold = false,
            const CorrectorOutcome* solved = nullptr) {
    if (pending && step_y) flush(step_t->dot(y - *step_y));
    curve.points.push_back(make_point(y, t, kind, fold, solved ? *solved : problem.last()));
  }

  /// A located event of the current step not yet emitted (a change of
  /// `stable`), at arclength `s` from the step's start along its tangent.
  std::optional<std::pair<double, CurvePoint>> pending = std::nullopt;

  /// Emits the pending event if it lies before arclength `s` of the step.
  void flush(double s) {
    if (pending && pending->first < s) {
      curve.points.push_back(std::move(pending->second));
      pending.reset();
    }
  }
};

/// Where `stable` changes along the curve: the largest real part of the
/// eigenvalues of the equations of motion crosses 0. Located by the root
/// finder on the step's arclength, emitted in order among the step's points.
template <class Diff>
class StabilityObserver {
 public:
  using T = Trace<Diff>;
  using Vec = typename T::Vec;
  static constexpr int N = T::N;

  explicit StabilityObserver(bool active) : active_(active) {}

  /// Between the last point (y, t) and the candidate new point (y_new at
  /// arclength ds), whose states are `before` and `after`: the change, if any,
  /// as the step's pending event.
  void on_step(T& trace, const Vec& y, const Vec& t, double ds, const SteadyState& before, const SteadyState& after) {
    if (!active_ || before.stable == after.stable) return;
    auto& core = trace.core;
    // f = max Re lambda at the corrected point; where it is not defined (u = 0)
    // only its sign is known, from `stable`: bisect on that.
    auto f_of = [](const SteadyState& s) {
      if (std::isfinite(s.eig_max_re)) return s.eig_max_re;
      return s.stable ? -1.0 : 1.0;
    };
    const double fa = f_of(before), fb = f_of(after);
    const bool bisect = !std::isfinite(before.eig_max_re) || !std::isfinite(after.eig_max_re);
    Vec y_event;
    SteadyState at;
    const bool located = core.illinois(
        bisect ? (fa < 0.0 ? -1.0 : 1.0) : fa, ds, bisect ? (fb < 0.0 ? -1.0 : 1.0) : fb,
        [&](double s, Vec& p) -> std::optional<double> {
          if (!core.point_at(y, t, s, p)) return std::nullopt;
          at = state_at_cache(trace.problem.engine());
          const double f = f_of(at);
          return bisect ? (f < 0.0 ? -1.0 : 1.0) : f;
        },
        [&](double, double f, double sa, double s1) {
          return std::abs(f) <= 1e-10 || std::abs(s1 - sa) <= 1e-12;
        },
        !bisect, bisect ? 60 : 100, y_event);
    if (!located) return;  // the flip stays visible in the column, only unlabelled
    const double s_event = t.dot(y_event - y);
    CurvePoint point = trace.make_point(y_event, core.tangent_at(y_event, t), PointKind::stability, false, core.last());
    // There the largest real part is 0 (to 1e-10): an eigenvalue on the
    // imaginary axis is not asymptotic stability, whatever the sign of the
    // residual 1e-12 the search left. Defined so on every curve.
    point.state.stable = false;
    trace.pending.emplace(s_event, std::move(point));
  }

 private:
  bool active_;
};

/// The target values of solve_on_branch's requests, met in order along the
/// principal branch: values of the parameter lambda = ay / g (component N of
/// y), rising with ay, or of the steer angle (component kManoeuvre), rising
/// in the direction `component_dir`.
template <class Diff>
class TargetObserver {
 public:
  using T = Trace<Diff>;
  using Vec = typename T::Vec;
  static constexpr int N = T::N;

  TargetObserver(const std::vector<Target>* targets, std::vector<SolveResult>* answers,
                 std::vector<CurvePoint>* points = nullptr, int component = N, double component_dir = 0.0)
      : targets_(targets), answers_(answers), points_(points), component_(component), component_dir_(component_dir) {}

  bool active() const { return targets_ != nullptr; }
  bool all_reached() const { return targets_ && next_ == targets_->size(); }
  /// The component of y the targets are values of, and the direction in which
  /// they are met (0: with ay, the direction of travel).
  int component() const { return component_; }
  double component_dir() const { return component_dir_; }

  /// Intercepts every pending target in (y_a, y_b] along the direction of
  /// travel `dir` (of ay) or of the targets' component.
  void intercept(T& trace, const Vec& ya, const Vec& ta, const Vec& yb, double sb, double dir) {
    if (!targets_) return;
    const int c = component_;
    if (c != N) dir = component_dir_;
    const Vec* end = &yb;  // the step, or its part up to where the steer angle peaks
    double s_end = sb;
    bool peak_checked = false;
    while (next_ < targets_->size()) {
      const Target& tg = (*targets_)[next_];
      if ((tg.value - (*end)[c]) * dir > 0.0) {
        // A steer angle may peak inside the step and fall back below the
        // target by its end: the target then lies before the peak.
        if (c == N || peak_checked) break;
        peak_checked = true;
        if (!peak_before(trace, ya, ta, yb, sb, dir, tg.value)) break;
        end = &peak_;
        s_end = ta.dot(peak_ - ya);
        continue;
      }
      Vec y;
      if (solve(trace, tg, ya, ta, *end, s_end, dir, y)) answer(trace, tg, ta, y);
      ++next_;
    }
  }

  /// Every pending target fails with `why` and `status`.
  void fail_pending(double g, const std::string& why, const char* prefix = "no steady state at ",
                    SolveStatus status = SolveStatus::not_converged) {
    if (!targets_) return;
    for (; next_ < targets_->size(); ++next_) {
      const Target& tg = (*targets_)[next_];
      SolveResult& answer = (*answers_)[tg.index];
      answer.summary.status = status;
      answer.summary.message = prefix + describe(tg.value, g) + ": " + why;
    }
  }

 private:
  /// Where the steer angle peaks inside the step from (ya, ta) to yb at
  /// arclength sb, into peak_: true when it peaks there and `target` lies
  /// before the peak.
  bool peak_before(T& trace, const Vec& ya, const Vec& ta, const Vec& yb, double sb, double dir, double target) {
    auto& core = trace.core;
    const int c = component_;
    if (ta[c] * dir <= 0.0) return false;
    const Vec t_end = core.tangent_at(yb, ta);
    if (t_end[c] * dir >= 0.0) return false;
    Vec t_peak;
    const bool located = core.illinois(
        ta[c], sb, t_end[c],
        [&](double s, Vec& p) -> std::optional<double> {
          if (!core.point_at(ya, ta, s, p) || !core.tangent(p, ta, t_peak)) return std::nullopt;
          return t_peak[c];
        },
        [&](double, double f, double sa, double s1) { return std::abs(f) < 1e-12 || std::abs(s1 - sa) < 1e-13; },
        true, 100, peak_);
    return located && !((target - peak_[c]) * dir > 0.0);
  }

  /// The point of target tg between (ya, ta) and `end` at arclength s_end,
  /// into y: at the start point itself (solved there again), or intercepted.
  /// False when the intercept fails; the target's answer then says why.
  bool solve(T& trace, const Target& tg, const Vec& ya, const Vec& ta, const Vec& end, double s_end, double dir,
             Vec& y) {
    auto& core = trace.core;
    auto& problem = trace.problem;
    const int c = component_;
    if ((tg.value - ya[c]) * dir <= 0.0) {  // at the start point itself
      y = ya;
      const int iterations = problem.options().solver.max_iterations;
      const bool solved = c == N ? problem.solve_at(y, tg.value, iterations)
                                 : core.corrector(y, Component<Vec>{c}.held(tg.value), iterations);
      if (!solved) y = ya;
      return true;
    }
    if (core.intercept(ya, ta, end, s_end, Component<Vec>{c}, tg.value, y)) return true;
    const double tolerance = problem.options().solver.residual_tolerance;
    SolveResult& answer = (*answers_)[tg.index];
    answer.summary.status = SolveStatus::not_converged;
    answer.summary.message = c == N ? failure_message(problem.last(), tg.value * problem.g(), tolerance)
                                    : "at " + describe(tg.value, problem.g()) + ": " +
                                          failure_reason(problem.last(), tolerance);
    return false;
  }

  /// The answer of target tg: the state at y (solved by the last solve), and
  /// the point with its exact tangent (the understeer gradient there) when
  /// points are asked for.
  void answer(T& trace, const Target& tg, const Vec& ta, const Vec& y) {
    auto& problem = trace.problem;
    SolveResult& out = (*answers_)[tg.index];
    problem.engine().evaluate(y);
    out.state = state_at_cache(problem.engine());
    out.summary.status = SolveStatus::converged;
    out.summary.iterations = problem.last().iterations;
    out.summary.residual_evaluations = problem.last().evaluations;
    out.summary.residual_norm = problem.last().residual_norm;
    out.summary.kinsol_flag = problem.last().flag;
    out.summary.jacobian_sign = problem.engine().jacobian_sign();
    Vec t;
    if (points_ && problem.engine().tangent(ta, t)) {
      (*points_)[tg.index] = trace.make_point(y, t, PointKind::regular, false, problem.last());
    }
  }

  /// "ay = 4 m/s^2" or "delta = 0.05 rad"
  std::string describe(double value, double g) const {
    return component_ == N ? "ay = " + format_number(value * g) + " m/s^2" : "delta = " + format_number(value) + " rad";
  }

  const std::vector<Target>* targets_;
  std::vector<SolveResult>* answers_;
  std::vector<CurvePoint>* points_;
  int component_;
  double component_dir_;
  std::size_t next_ = 0;
  Vec peak_;  ///< where the steer angle peaks inside a step
};

/// The end ay of the curve (ContinuationOptions::ay_end), met while ay rises.
template <class Diff>
class EndObserver {
 public:
  using T = Trace<Diff>;
  using Vec = typename T::Vec;
  static constexpr int N = T::N;

  explicit EndObserver(std::optional<double> lambda_end) : lambda_end_(lambda_end) {}

  /// On the rising part from (y, t) to yb at arclength sb: the end, if passed.
  std::optional<Stop> on_rise(T& trace, const Vec& y, const Vec& t, const Vec& yb, double sb) {
    if (!lambda_end_ || (yb[N] - *lambda_end_) * trace.dir < 0.0) return std::nullopt;
    Vec y_end;
    if (trace.core.intercept(y, t, yb, sb, Component<Vec>{N}, *lambda_end_, y_end)) {
      trace.emit(y_end, trace.core.tangent_at(y_end, t), PointKind::end);
    }
    return Stop{StopReason::reached_ay_end,
                "reached ay = " + format_number(*lambda_end_ * trace.problem.g()) + " m/s^2"};
  }

 private:
  std::optional<double> lambda_end_;
};

/// Folds: where the ay component of the tangent changes sign. Located when a
/// step is accepted (a fold the search cannot place makes the step retry
/// shorter), emitted as a `fold` point.
template <class Diff>
class FoldObserver {
 public:
  using T = Trace<Diff>;
  using Vec = typename T::Vec;
  static constexpr int N = T::N;

  /// True when the step from (y, t) to t_new has a fold, located into
  /// y_fold, t_fold; false (and `placed` false) when it cannot be placed.
  bool in_step(T& trace, const Vec& y, const Vec& t, double ds, const Vec& t_new, bool& placed) {
    placed = true;
    if (t_new[N] * t[N] >= 0.0) return false;
    placed = locate(trace, y, t, t[N], ds, t_new[N]);
    return true;
  }

  const Vec& y_fold() const { return y_fold_; }
  const Vec& t_fold() const { return t_fold_; }

 private:
  /// The fold between (ya, ta) at s = 0 and arclength sb, where the
  /// lambda-component of the tangent changes sign from ga to gb.
  bool locate(T& trace, const Vec& ya, const Vec& ta, double ga, double sb, double gb) {
    auto& core = trace.core;
    double previous_lambda = ya[N];
    const double tolerance = trace.problem.options().fold_tolerance;
    return core.illinois(
        ga, sb, gb,
        [&](double s, Vec& y) -> std::optional<double> {
          if (!core.point_at(ya, ta, s, y) || !core.tangent(y, ta, t_fold_)) return std::nullopt;
          return t_fold_[N];
        },
        [&](double, double f, double sa, double s1) {
          const double lambda = y_fold_[N];
          const bool settled = std::abs(lambda - previous_lambda) <= tolerance * std::abs(lambda) && std::abs(f) < 1e-7;
          if (std::abs(f) < 1e-15 || settled || std::abs(s1 - sa) < 1e-15) return true;
          previous_lambda = lambda;
          return false;
        },
        true, 100, y_fold_);
  }

  Vec y_fold_, t_fold_;
};

/// Past a fold and back at the start ay: the curve ends exactly there.
template <class Diff>
class ReturnObserver {
 public:
  using T = Trace<Diff>;
  using Vec = typename T::Vec;
  static constexpr int N = T::N;

  std::optional<Stop> on_step(T& trace, const Vec& y_new, const Vec& t_new) {
    if (!(trace.folds > 0 && t_new[N] * trace.dir < 0.0 && (y_new[N] - trace.lambda0) * trace.dir <= 0.0)) {
      return std::nullopt;
    }
    Vec y_end;
    if (trace.core.intercept(*trace.from, *trace.from_t, y_new, trace.from_t->dot(y_new - *trace.from),
                             Component<Vec>{N}, trace.lambda0, y_end)) {
      trace.emit(y_end, trace.core.tangent_at(y_end, t_new), PointKind::end);
    }
    return Stop{StopReason::returned_to_start,
                "past the fold, ay came back to " + format_number(trace.lambda0 * trace.problem.g()) + " m/s^2"};
  }
};

/// The bounds of the model's range, and a turn that would reverse.
template <class Diff>
class RangeObserver {
 public:
  using T = Trace<Diff>;
  using Vec = typename T::Vec;
  static constexpr int N = T::N;

  explicit RangeObserver(int turn) : turn_(turn) {}

  /// At constant steer or radius ay keeps the sign of the turn (u^2 = ay / rho):
  /// a curve that would carry it through zero ends here.
  std::optional<Stop> turn_reversed(T& trace, const Vec& y, const Vec& y_new) const {
    if (turn_ == 0 || y_new[N] * turn_ >= 0.0) return std::nullopt;
    return Stop{StopReason::turn_reversed,
                "ay would change sign (the turn would reverse) after ay = " + format_number(y[N] * trace.problem.g()) +
                    " m/s^2"};
  }

  /// True when a reported state lies within the model's range.
  static bool within(const ModelRange& range, const SteadyState& s) {
    return std::abs(s.beta) <= range.max_abs_beta && std::abs(s.delta) <= range.max_abs_delta &&
           std::max({std::abs(s.xi21), std::abs(s.xi22), std::abs(s.kappa11), std::abs(s.kappa12)}) <= range.max_abs_xi &&
           s.u <= range.max_speed;
  }

  /// The bound of the model's range the state at y is outside of, if any,
  /// with a message: "... would pass its bound ... (at ay = ...)" for a step,
  /// "... is beyond the bound ..." for the start point.
  static std::optional<Stop> outside(const T& trace, const Vec& y, bool at_start = false) {
    const Kinematics<double> k = trace.problem.system().unpack(y);
    const ModelRange& range = trace.problem.system().model().range();
    const double u = std::sqrt(std::max(k.u2, 0.0));
    auto stop = [&](StopReason reason, const char* what, double value, double bound, const char* unit) {
      const std::string v = format_number(value) + (*unit ? " " : "") + unit;
      const std::string b = format_number(bound) + (*unit ? " " : "") + unit;
      return Stop{reason, at_start ? std::string(what) + " = " + v + " is beyond the bound " + b
                                   : std::string(what) + " = " + v + " would pass its bound " + b + " (at ay = " +
                                         format_number(k.ay) + " m/s^2)"};
    };
    if (std::abs(k.beta) > range.max_abs_beta) {
      return stop(StopReason::beta_bound, "|beta|", std::abs(k.beta), range.max_abs_beta, "rad");
    }
    if (std::abs(k.delta) > range.max_abs_delta) {
      return stop(StopReason::delta_bound, "|delta|", std::abs(k.delta), range.max_abs_delta, "rad");
    }
    const double xi = std::max(std::abs(k.xi21), std::abs(k.xi22));
    if (xi > range.max_abs_xi) return stop(StopReason::xi_bound, "|xi|", xi, range.max_abs_xi, "");
    // The front wheels' slips of the quasi-steady model (0 otherwise) are bound like the rear spins.
    const double kappa = std::max(std::abs(k.kappa11), std::abs(k.kappa12));
    if (kappa > range.max_abs_xi) return stop(StopReason::xi_bound, "|kappa1j|", kappa, range.max_abs_xi, "");
    if (u > range.max_speed) return stop(StopReason::speed_bound, "u", u, range.max_speed, "m/s");
    return std::nullopt;
  }

 private:
  int turn_;
};

/// The regimes of a differential (a limited-slip differential's clutch stuck
/// or slipping): where the current regime's switch function changes sign the
/// switch is located, the step ends there with a `stick` or `slip` point, and
/// the system changes regime (like a fold changes direction).
template <class Diff>
class RegimeObserver {
 public:
  using T = Trace<Diff>;
  using Vec = typename T::Vec;
  static constexpr int N = T::N;

  /// The switch function of the current regime at a solved y.
  static double switch_at(T& trace, const Vec& y) {
    auto& engine = trace.problem.engine();
    engine.evaluate(y);
    const auto& sys = engine.system();
    return Diff::switch_function(sys.model(), sys.regime(), sys.unpack(engine.cached_point()), engine.forces());
  }

  /// At the start: the regime whose switch function holds at y (solved again
  /// in it if the first guess does not). False if neither solves.
  static bool choose_start(T& trace, Vec& y, double lambda) {
    if constexpr (Diff::switches) {
      auto& problem = trace.problem;
      const int regimes = Diff::regimes(problem.engine().system().model());
      if (regimes == 1 || switch_at(trace, y) >= 0.0) return true;
      // The regime past the switch first, then every other: the first that
      // solves and holds (where Tcap = 0 at u = 0 either slip sign solves).
      const auto& sys = problem.engine().system();
      const int first = sys.regime();
      const int next = Diff::regime_after(sys.model(), first, sys.unpack(y), problem.engine().forces());
      const Vec start = y;
      for (int k = 0; k < regimes; ++k) {
        const int regime = (next + k) % regimes;
        if (regime == first) continue;
        problem.engine().set_regime(regime);
        y = start;
        if (problem.solve_at(y, lambda, problem.options().solver.max_iterations) && switch_at(trace, y) >= -1e-12) {
          return true;
        }
      }
      return false;
    }
    (void)trace, (void)y, (void)lambda;
    return true;
  }

  /// In the accepted step from (y, t) to y_new: a switch, located into
  /// (y_new, t_new, ds, solved) — the step then ends at it — and its regime.
  std::optional<int> in_step(T& trace, const Vec& y, const Vec& t, Vec& y_new, Vec& t_new, double& ds,
                             CorrectorOutcome& solved, double& turn_cos) {
    if constexpr (Diff::switches) {
      auto& core = trace.core;
      if (Diff::regimes(trace.problem.system().model()) == 1) return std::nullopt;
      const double g0 = switch_at(trace, y);
      const double g1 = switch_at(trace, y_new);
      if (!(g1 < 0.0 && g0 >= -1e-12)) return std::nullopt;
      Vec y_switch;
      const bool located = core.illinois(
          g0, ds, g1,
          [&](double s, Vec& p) -> std::optional<double> {
            if (!core.point_at(y, t, s, p)) return std::nullopt;
            return switch_at(trace, p);
          },
          [&](double, double f, double sa, double s1) { return std::abs(f) <= 1e-13 || std::abs(s1 - sa) <= 1e-14; },
          true, 100, y_switch);
      if (!located) return std::nullopt;  // (the step stands; the next one sees the sign change again)
      auto& engine = trace.problem.engine();
      const auto& sys = engine.system();
      engine.evaluate(y_switch);
      const int next = Diff::regime_after(sys.model(), sys.regime(), sys.unpack(y_switch), engine.forces());
      solved = trace.problem.last();
      y_new = y_switch;
      t_new = core.tangent_at(y_switch, t);
      ds = t.dot(y_switch - y);
      turn_cos = t_new.dot(t);
      return next;
    }
    (void)trace, (void)y, (void)t, (void)y_new, (void)t_new, (void)ds, (void)solved, (void)turn_cos;
    return std::nullopt;
  }
};


/// The observers of one handling curve, composed in their order, as the
/// core's loop (follow.hpp) calls them.
template <class Diff>
class HandlingCurve {
 public:
  using T = Trace<Diff>;
  using Vec = typename T::Vec;
  using At = Cursor<Vec>;
  using Step = typename T::Core::Step;
  using Stop = handling::Stop;
  static constexpr int N = T::N;

  /// `lambda_end`: the end ay / g, if any; `turn`: the manoeuvre's turn sign.
  HandlingCurve(T& trace, TargetObserver<Diff>& targets, std::optional<double> lambda_end, int turn, bool stability)
      : trace_(trace), targets_(targets), end_(lambda_end), range_(turn), stability_(stability) {}

  /// A cancel, or the point budget spent.
  std::optional<Stop> before_step() const {
    const ContinuationOptions& opt = trace_.problem.options();
    const std::size_t points = trace_.curve.points.size();
    if (opt.cancel && opt.cancel->load(std::memory_order_relaxed)) {
      return Stop{StopReason::interrupted, "interrupted after " + std::to_string(points) + " points"};
    }
    if (static_cast<int>(points) >= opt.max_points) {
      return Stop{StopReason::point_budget, "reached the budget of " + std::to_string(opt.max_points) + " points"};
    }
    return std::nullopt;
  }

  /// The checks of acceptance: a regime switch inside the step ends the step
  /// there; a fold in it must be placed, and a step without one must not
  /// move ay against its tangents.
  bool accept(const At& at, Step& step) {
    switch_to_ = regimes_.in_step(trace_, at.y, at.t, step.y, step.t, step.ds, step.solved, step.turn_cos);
    bool placed = true;
    fold_ = folds_.in_step(trace_, at.y, at.t, step.ds, step.t, placed);
    if (fold_) {
      const Vec& y_fold = folds_.y_fold();
      return placed && (y_fold[N] - at.y[N]) * at.t[N] >= -1e-13 && (y_fold[N] - step.y[N]) * at.t[N] >= -1e-13;
    }
    // Both tangents say ay rises (or falls) but it moved the other way:
    // the step holds an even number of folds. A shorter one separates them.
    return (step.y[N] - at.y[N]) * at.t[N] >= -1e-13;
  }

  void rejected() { ++trace_.curve.rejected_steps; }

  /// Why no step converges beyond `at`: a physical limit, a non-finite
  /// value, or the step fell below its minimum.
  Stop stalled(const At& at) const {
    const double ay_last = at.y[N] * trace_.problem.g();
    const CorrectorOutcome& last = trace_.problem.last();
    if (!last.feasibility.ok() && last.feasibility.code != Feasibility::Code::non_finite) {
      return {StopReason::physical_limit,
              describe(last.feasibility) + " beyond ay = " + format_number(ay_last) + " m/s^2"};
    }
    if (last.feasibility.code == Feasibility::Code::non_finite) {
      return {StopReason::non_finite, "a value became non-finite beyond ay = " + format_number(ay_last) + " m/s^2"};
    }
    return {StopReason::step_too_small, "the step fell below " + format_number(trace_.problem.options().min_step) +
                                            " without a converged point beyond ay = " + format_number(ay_last) +
                                            " m/s^2"};
  }

  /// The accepted step: its change of stability, its events in order, its
  /// new point; or how the curve ends in it.
  std::optional<Stop> on_step(const At& at, Step& step) {
    CurvePoint candidate = trace_.make_point(step.y, step.t, PointKind::regular, false, step.solved);
    trace_.step_y = &at.y;
    trace_.step_t = &at.t;
    stability_.on_step(trace_, at.y, at.t, step.ds, trace_.curve.points.back().state, candidate.state);
    if (std::optional<Stop> ended = events(at, step)) {
      // A change of `stable` before a bound is kept if it lies in the range.
      const ModelRange& range = trace_.problem.system().model().range();
      if (trace_.pending && RangeObserver<Diff>::within(range, trace_.pending->second.state)) {
        trace_.flush(INFINITY);
      }
      trace_.pending.reset();
      trace_.step_y = trace_.step_t = nullptr;
      return ended;
    }
    trace_.flush(INFINITY);
    if (switch_to_) {  // the point of the switch, labelled with the regime it enters
      const Model& model = trace_.problem.system().model();
      std::string_view name;
      if constexpr (is_quasi_v<Diff>) {
        name = Diff::event_name(model, trace_.problem.system().regime(), *switch_to_);
      } else {
        name = Diff::event_name(model, *switch_to_);
      }
      candidate.kind = name == "stick"   ? PointKind::stick
                       : name == "brake" ? PointKind::brake
                       : name == "drive" ? PointKind::drive
                                         : PointKind::slip;
      candidate.state.clutch = Diff::clutch(model, *switch_to_);
      if constexpr (is_quasi_v<Diff>) {
        candidate.state.regime = Diff::braking(model, *switch_to_) ? LongitudinalRegime::brake : LongitudinalRegime::drive;
      }
    }
    trace_.curve.points.push_back(std::move(candidate));
    trace_.step_y = trace_.step_t = nullptr;
    return std::nullopt;
  }

  /// To the new point. After a regime switch, the other system from there:
  /// its tangent, oriented by the old one, a first-order predictor for the
  /// next step and the same step length (false).
  bool advance(At& at, const Step& step) {
    if (switch_to_) {
      trace_.problem.engine().set_regime(*switch_to_);
      at.y = step.y;
      at.t = trace_.core.tangent_at(at.y, step.t);
      at.kappa.setZero();
      return false;
    }
    at.kappa = (step.t - at.t) / step.ds;
    at.y = step.y;
    at.t = step.t;
    return true;
  }

 private:
  /// The events of an accepted step in their order along it: while ay
  /// rises, the targets and the end ay (up to the fold, if the step has
  /// one); the fold; the return to the start ay; the bounds of the range;
  /// every target reached. The first that ends the curve says how.
  std::optional<Stop> events(const At& at, const Step& step) {
    trace_.from = &at.y;  // the start of the part of the step not yet emitted
    trace_.from_t = &at.t;
    const bool rising = at.t[N] * trace_.dir > 0.0;
    std::optional<Stop> ended;
    if (fold_) {
      const Vec& y_fold = folds_.y_fold();
      if (rising) ended = rise(at, y_fold, at.t.dot(y_fold - at.y));  // (the fold's arclength from y along t)
      if (!ended) ended = fold_point();
    } else if (rising) {
      ended = rise(at, step.y, step.ds);
    }
    if (!ended) ended = returns_.on_step(trace_, step.y, step.t);
    if (!ended) ended = range_.turn_reversed(trace_, at.y, step.y);
    if (!ended) ended = RangeObserver<Diff>::outside(trace_, step.y);
    if (!ended && targets_.all_reached()) ended = Stop{StopReason::reached_ay_end, "every requested ay was reached"};
    return ended;
  }

  /// The targets and the end ay from the cursor to yb at arclength sb.
  std::optional<Stop> rise(const At& at, const Vec& yb, double sb) {
    targets_.intercept(trace_, at.y, at.t, yb, sb, trace_.dir);
    return end_.on_rise(trace_, at.y, at.t, yb, sb);
  }

  /// The located fold of the step, emitted; the principal branch of
  /// solve_on_branch ends there, failing the targets beyond it.
  std::optional<Stop> fold_point() {
    const Vec& y_fold = folds_.y_fold();
    trace_.problem.engine().evaluate(y_fold);
    trace_.emit(y_fold, folds_.t_fold(), PointKind::fold, true);
    ++trace_.folds;
    trace_.from = &y_fold;
    trace_.from_t = &folds_.t_fold();
    if (!targets_.active()) {
      if (trace_.problem.options().stop_at_fold) return Stop{StopReason::reached_ay_end, "stopped at the first fold"};
      return std::nullopt;
    }
    const double g = trace_.problem.g();
    targets_.fail_pending(g,
                          (targets_.component() == N
                               ? "it is beyond the limit of this manoeuvre: the largest steady-state ay is "
                               : "the principal branch does not reach this steer angle before its limit, "
                                 "the largest steady-state ay, ") +
                              format_number(y_fold[N] * g) + " m/s^2 (a fold of the curve)",
                          "no steady state at ", SolveStatus::beyond_limit);
    return Stop{StopReason::reached_ay_end, "stopped at the first fold"};
  }

  T& trace_;
  TargetObserver<Diff>& targets_;
  EndObserver<Diff> end_;
  FoldObserver<Diff> folds_;
  ReturnObserver<Diff> returns_;
  RangeObserver<Diff> range_;
  StabilityObserver<Diff> stability_;
  RegimeObserver<Diff> regimes_;
  std::optional<int> switch_to_;  ///< the regime a switch in the accepted step enters
  bool fold_ = false;             ///< the accepted step holds a fold
};

}  // namespace cornering::detail::handling
