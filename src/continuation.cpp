// Pseudo-arclength continuation of steady states (see continuation.hpp).
//
// Predictor y_k + ds t_k; corrector: KINSOL on [F(y); t_k . (y - y_k) - ds] = 0;
// tangent from [F_y; t_k^T] t = e_M at the corrected point, which keeps its
// orientation through folds. Folds are where the lambda-component of the
// tangent changes sign, located by an Illinois search in the arclength.
#include "cornering/continuation.hpp"

#include "cornering/linear_theory.hpp"
#include "engine.hpp"
#include "solver_detail.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace cornering {

std::string_view to_string(PointKind k) {
  switch (k) {
    case PointKind::regular: return "regular";
    case PointKind::start: return "start";
    case PointKind::fold: return "fold";
    case PointKind::end: return "end";
  }
  return "?";
}

std::string_view to_string(StopReason r) {
  switch (r) {
    case StopReason::reached_ay_end: return "reached the end ay";
    case StopReason::returned_to_start: return "returned to the start ay past the fold";
    case StopReason::turn_reversed: return "turn reversed";
    case StopReason::beta_bound: return "beta bound";
    case StopReason::delta_bound: return "steer-angle bound";
    case StopReason::xi_bound: return "xi bound";
    case StopReason::speed_bound: return "speed bound";
    case StopReason::physical_limit: return "physical limit";
    case StopReason::point_budget: return "point budget";
    case StopReason::step_too_small: return "step below minimum";
    case StopReason::non_finite: return "non-finite value";
    case StopReason::start_failed: return "no start";
    case StopReason::interrupted: return "interrupted";
    case StopReason::invalid_request: return "invalid request";
  }
  return "?";
}

bool Curve::complete() const {
  switch (stop) {
    case StopReason::reached_ay_end:
    case StopReason::returned_to_start:
    case StopReason::turn_reversed:
    case StopReason::beta_bound:
    case StopReason::delta_bound:
    case StopReason::xi_bound:
    case StopReason::speed_bound: return true;
    default: return false;
  }
}

std::vector<double> Curve::fold_ay() const {
  std::vector<double> folds;
  for (const CurvePoint& p : points) {
    if (p.kind == PointKind::fold) folds.push_back(p.state.ay);
  }
  return folds;
}

std::string ContinuationOptions::invalid_reason() const {
  auto finite = [](double x) { return std::isfinite(x); };
  if (!finite(ay_start)) return "ay_start must be finite";
  if (ay_end && !finite(*ay_end)) return "ay_end must be finite";
  if (!(min_step > 0.0 && min_step <= initial_step && initial_step <= max_step && finite(max_step))) {
    return "steps must satisfy 0 < min_step <= initial_step <= max_step";
  }
  if (max_points < 2 || max_points > 10'000'000) return "max_points must be in [2, 1e7]";
  if (corrector_max_iterations < 1 || corrector_max_iterations > 100) return "corrector_max_iterations must be in [1, 100]";
  if (!(max_turn_deg > 0.0 && max_turn_deg < 90.0)) return "max_turn_deg must be in (0, 90)";
  if (!(max_abs_beta > 0.0 && max_abs_delta > 0.0 && max_abs_xi > 0.0 && max_speed > 0.0)) {
    return "the bounds on beta, delta, xi and u must be > 0";
  }
  if (!(fold_tolerance > 0.0 && fold_tolerance < 1e-3)) return "fold_tolerance must be in (0, 1e-3)";
  return solver.invalid_reason();
}

namespace {

using detail::format_number;

/// A target of solve_on_branch: an ay to intercept and where its answer goes.
struct Target {
  double lambda;
  std::size_t index;
};

template <class Diff>
class Driver {
 public:
  using Engine = detail::Engine<Diff>;
  using System = typename Engine::System;
  using Vec = typename Engine::Vec;
  static constexpr int N = Engine::N;

  Driver(Engine& engine, const ContinuationOptions& options) : engine_(engine), opt_(options) {}

  /// Traces one curve. With targets (sorted along the direction of travel), it
  /// intercepts them on the principal branch and stops at the first fold.
  void run(Curve& curve, const std::vector<Target>* targets = nullptr, std::vector<SolveResult>* answers = nullptr) {
    const System& sys = engine_.system();
    curve.manoeuvre = sys.manoeuvre();
    curve.points.clear();
    curve.stop_message.clear();
    curve.corrector_solves = curve.corrector_iterations = curve.rejected_steps = 0;
    const long evaluations_before = engine_.evaluations();
    curve_ = &curve;
    targets_ = targets;
    answers_ = answers;
    next_target_ = 0;
    run_impl();
    curve.residual_evaluations = engine_.evaluations() - evaluations_before;
    if (!curve.points.empty() && curve.points.back().kind == PointKind::regular) {
      curve.points.back().kind = PointKind::end;
    }
  }

 private:
  void stop(StopReason reason, std::string message) {
    curve_->stop = reason;
    curve_->stop_message = std::move(message);
  }

  double g() const { return engine_.system().gravity(); }

  bool corrector(Vec& y, const Vec& border, double rhs, int max_iterations) {
    const detail::CorrectorOutcome out = engine_.correct(y, border, rhs, max_iterations, false);
    ++curve_->corrector_solves;
    curve_->corrector_iterations += out.iterations;
    last_ = out;
    return out.converged;
  }

  /// Solve at fixed lambda from a guess: full Newton, then with a line search.
  bool solve_at(Vec& y, double lambda, int max_iterations) {
    last_ = engine_.solve_fixed(y, lambda, max_iterations);
    ++curve_->corrector_solves;
    curve_->corrector_iterations += last_.iterations;
    return last_.converged;
  }

  /// The arclength-corrected point at distance s from (y0, t0).
  bool point_at(const Vec& y0, const Vec& t0, double s, Vec& y) {
    y = y0 + s * t0;
    return corrector(y, t0, t0.dot(y0) + s, opt_.corrector_max_iterations + 2);
  }

  /// Reported point at a solved y with unit tangent t (cache must hold y).
  CurvePoint make_point(const Vec& y, const Vec& t, PointKind kind, bool fold,
                        const detail::CorrectorOutcome& solved) {
    const System& sys = engine_.system();
    CurvePoint p;
    engine_.evaluate(y);  // free when y is the cached point, as it is after a solve
    p.state = detail::state_at_cache(engine_);
    p.kind = kind;
    p.iterations = solved.iterations;
    p.residual_norm = solved.residual_norm;
    // Rates along the tangent: unpack y + eps t with a one-component dual.
    using D1 = Dual<1>;
    typename System::template Point<D1> yd;
    for (int i = 0; i <= N; ++i) yd[i] = D1(y[i], Eigen::Matrix<double, 1, 1>(t[i]));
    const Kinematics<D1> kd = sys.unpack(yd);
    p.rates.ay = kd.ay.derivatives()[0];
    p.rates.beta = kd.beta.derivatives()[0];
    p.rates.rho = kd.rho.derivatives()[0];
    p.rates.delta = kd.delta.derivatives()[0];
    p.rates.xi21 = kd.xi21.derivatives()[0];
    p.rates.xi22 = kd.xi22.derivatives()[0];
    p.rates.Mz2 = kd.Mz2.derivatives()[0];
    if (!fold && p.rates.ay != 0.0) {
      const double l = sys.model().derived().l;
      p.understeer_gradient = (p.rates.delta - l * p.rates.rho) / p.rates.ay;  // eq. (34)
    }
    return p;
  }

  /// Appends the point solved at y (by the solve `solved`, the last one by default).
  void emit(const Vec& y, const Vec& t, PointKind kind, bool fold = false,
            const detail::CorrectorOutcome* solved = nullptr) {
    curve_->points.push_back(make_point(y, t, kind, fold, solved ? *solved : last_));
  }

  /// The unit tangent at a solved y oriented by `previous`; `previous` itself
  /// if the bordered matrix is singular there.
  Vec tangent_at(const Vec& y, const Vec& previous) {
    engine_.evaluate(y);
    Vec t;
    return engine_.tangent(previous, t) ? t : previous;
  }

  /// The bound the state at y is outside of, if any (with a message in
  /// `why`: "... would pass its bound ... (at ay = ...)" for a step, "... is
  /// beyond the bound ..." for the start point).
  std::optional<StopReason> bound_violated(const Vec& y, std::string& why, bool at_start = false) const {
    const Kinematics<double> k = engine_.system().unpack(y);
    const double u = std::sqrt(std::max(k.u2, 0.0));
    auto msg = [&](const char* what, double value, double bound, const char* unit) {
      const std::string v = format_number(value) + (*unit ? " " : "") + unit;
      const std::string b = format_number(bound) + (*unit ? " " : "") + unit;
      why = at_start ? std::string(what) + " = " + v + " is beyond the bound " + b
                     : std::string(what) + " = " + v + " would pass its bound " + b + " (at ay = " +
                           format_number(k.ay) + " m/s^2)";
    };
    if (std::abs(k.beta) > opt_.max_abs_beta) {
      msg("|beta|", std::abs(k.beta), opt_.max_abs_beta, "rad");
      return StopReason::beta_bound;
    }
    if (std::abs(k.delta) > opt_.max_abs_delta) {
      msg("|delta|", std::abs(k.delta), opt_.max_abs_delta, "rad");
      return StopReason::delta_bound;
    }
    if (std::max(std::abs(k.xi21), std::abs(k.xi22)) > opt_.max_abs_xi) {
      msg("|xi|", std::max(std::abs(k.xi21), std::abs(k.xi22)), opt_.max_abs_xi, "");
      return StopReason::xi_bound;
    }
    if (u > opt_.max_speed) {
      msg("u", u, opt_.max_speed, "m/s");
      return StopReason::speed_bound;
    }
    return std::nullopt;
  }

  /// The point between (ya, ta) and arclength sb where lambda = target.
  /// First a fixed-lambda Newton from the secant interpolation; if that fails
  /// (next to a fold, where the fixed-lambda Jacobian is singular), an Illinois
  /// search on the arclength with the bordered corrector.
  bool intercept(const Vec& ya, const Vec& ta, const Vec& yb, double sb, double target, Vec& y) {
    const double la = ya[N], lb = yb[N];
    const double w = lb != la ? (target - la) / (lb - la) : 0.0;
    y = ya + std::clamp(w, 0.0, 1.0) * (yb - ya);
    const Vec guess = y;
    if (corrector(y, Vec::Unit(N), target, opt_.corrector_max_iterations + 2) &&
        (y - guess).norm() <= 2.0 * (yb - ya).norm() + 1e-12) {
      return true;
    }
    double sa = 0.0, fa = la - target, s1 = sb, f1 = lb - target;
    int side = 0;
    bool located = false;
    detail::CorrectorOutcome on_curve;
    for (int it = 0; it < 80; ++it) {
      const double s = f1 != fa ? (sa * f1 - s1 * fa) / (f1 - fa) : 0.5 * (sa + s1);
      if (!point_at(ya, ta, s, y)) return false;
      on_curve = last_;
      const double f = y[N] - target;
      if (std::abs(f) <= 1e-13 * std::max(1.0, std::abs(target))) {
        located = true;
        break;
      }
      if (f * f1 > 0.0) {
        s1 = s;
        f1 = f;
        if (side == -1) fa *= 0.5;
        side = -1;
      } else {
        sa = s;
        fa = f;
        if (side == 1) f1 *= 0.5;
        side = 1;
      }
    }
    if (!located) return false;
    // Finish at exactly the target if Newton can; else keep the located point,
    // a solved point within 1e-13 of it.
    Vec exact = y;
    if (corrector(exact, Vec::Unit(N), target, opt_.corrector_max_iterations)) {
      y = exact;
    } else {
      last_ = on_curve;
    }
    engine_.evaluate(y);
    return true;
  }

  /// Locates the fold between (ya, ta) at s = 0 and arclength sb, where the
  /// lambda-component of the tangent changes sign. Leaves y, t at the fold.
  bool locate_fold(const Vec& ya, const Vec& ta, double ga, double sb, double gb, Vec& y, Vec& t) {
    double sa = 0.0, s1 = sb, fa = ga, f1 = gb;
    int side = 0;
    double previous_lambda = ya[N];
    for (int it = 0; it < 100; ++it) {
      double s = f1 != fa ? (sa * f1 - s1 * fa) / (f1 - fa) : 0.5 * (sa + s1);
      if (!(s > std::min(sa, s1) && s < std::max(sa, s1))) s = 0.5 * (sa + s1);
      if (!point_at(ya, ta, s, y) || !engine_.tangent(ta, t)) return false;
      const double f = t[N];
      const double lambda = y[N];
      const bool settled = std::abs(lambda - previous_lambda) <= opt_.fold_tolerance * std::abs(lambda) &&
                           std::abs(f) < 1e-7;
      if (std::abs(f) < 1e-15 || settled || std::abs(s1 - sa) < 1e-15) return true;
      previous_lambda = lambda;
      if (f * f1 > 0.0) {
        s1 = s;
        f1 = f;
        if (side == -1) fa *= 0.5;
        side = -1;
      } else {
        sa = s;
        fa = f;
        if (side == 1) f1 *= 0.5;
        side = 1;
      }
    }
    return false;
  }

  /// Intercepts every pending target in (lambda_a, lambda_b] along dir.
  void intercept_targets(const Vec& ya, const Vec& ta, const Vec& yb, double sb, double dir) {
    if (!targets_) return;
    while (next_target_ < targets_->size()) {
      const Target& tg = (*targets_)[next_target_];
      if ((tg.lambda - yb[N]) * dir > 0.0) break;
      Vec y;
      SolveResult& answer = (*answers_)[tg.index];
      if ((tg.lambda - ya[N]) * dir <= 0.0) {  // at the start point itself
        y = ya;
        if (!solve_at(y, tg.lambda, opt_.solver.max_iterations)) y = ya;
      } else if (!intercept(ya, ta, yb, sb, tg.lambda, y)) {
        answer.summary.status = SolveStatus::not_converged;
        answer.summary.message = detail::failure_message(last_, tg.lambda * g(), opt_.solver.residual_tolerance);
        ++next_target_;
        continue;
      }
      engine_.evaluate(y);
      answer.state = detail::state_at_cache(engine_);
      answer.summary.status = SolveStatus::converged;
      answer.summary.iterations = last_.iterations;
      answer.summary.residual_evaluations = last_.evaluations;
      answer.summary.residual_norm = last_.residual_norm;
      answer.summary.kinsol_flag = last_.flag;
      ++next_target_;
    }
  }

  void fail_pending_targets(const std::string& why, const char* prefix = "no steady state at ay = ") {
    if (!targets_) return;
    for (; next_target_ < targets_->size(); ++next_target_) {
      const Target& tg = (*targets_)[next_target_];
      SolveResult& answer = (*answers_)[tg.index];
      answer.summary.status = SolveStatus::not_converged;
      answer.summary.message = prefix + format_number(tg.lambda * g()) + " m/s^2: " + why;
    }
  }

  /// A physical reason for a missing steady state, when there is an obvious
  /// one: the drag needs more traction than the rear tyres can give at all.
  std::string drag_hint(const Kinematics<double>& k) const {
    const Vehicle& v = engine_.system().model().vehicle();
    const DerivedQuantities& q = engine_.system().model().derived();
    const double drag = v.body.drag_area * std::max(k.u2, 0.0) / 2.0;
    const double traction = 2.0 * friction_coefficient(v.rear_tyre, q.Fz0_2) * q.Fz0_2;
    if (drag < traction) return "";
    return "; the drag at u = " + format_number(std::sqrt(std::max(k.u2, 0.0))) + " m/s (" + format_number(drag) +
           " N) needs more traction than the rear tyres can give (" + format_number(traction) + " N)";
  }

  void run_impl() {
    const System& sys = engine_.system();
    const Manoeuvre& man = sys.manoeuvre();
    if (auto why = check(man)) {
      stop(StopReason::invalid_request, "invalid manoeuvre: " + *why);
      fail_pending_targets(curve_->stop_message);
      return;
    }
    const double ay0 = opt_.ay_start;
    const int turn = man.turn_sign();
    // At constant steer or radius ay turns with the manoeuvre: the end ay is
    // taken in that direction whatever its sign.
    std::optional<double> ay_end = opt_.ay_end;
    if (ay_end && turn != 0) ay_end = turn * std::abs(*ay_end);
    double dir = turn != 0 ? turn : 1.0;
    if (ay_end) {
      if (*ay_end == ay0) {
        dir = 0.0;
      } else {
        dir = *ay_end > ay0 ? 1.0 : -1.0;
      }
    }
    for (double ay : {ay0, ay_end.value_or(ay0)}) {
      if (auto why = check_ay(man, ay)) {
        stop(StopReason::invalid_request, *why);
        fail_pending_targets(curve_->stop_message);
        return;
      }
    }
    if (turn != 0 && dir * turn < 0.0) {
      stop(StopReason::invalid_request, "the end ay turns the other way from the manoeuvre");
      fail_pending_targets(curve_->stop_message);
      return;
    }

    // Start: a cold solve from the linear theory.
    const double lambda0 = ay0 / g();
    Vec y = sys.pack(linear_estimate(sys.model(), man, ay0));
    // (Built only on failure: the normal path allocates nothing per curve but its stop message.)
    auto start = [&] { return "the curve starts at ay = " + format_number(ay0) + " m/s^2, "; };
    if (!solve_at(y, lambda0, opt_.solver.max_iterations)) {
      stop(StopReason::start_failed, start() + "where no steady state was found: " +
                                         detail::failure_reason(last_, opt_.solver.residual_tolerance) +
                                         drag_hint(sys.unpack(y)));
      fail_pending_targets(curve_->stop_message);
      return;
    }
    {
      std::string why;
      if (bound_violated(y, why, true)) {  // the model's small-angle range is exceeded from the start
        stop(StopReason::start_failed, start() + "where the steady state is outside the model's range: " + why);
        fail_pending_targets(curve_->stop_message, "no steady state within the model's range at ay = ");
        return;
      }
    }
    Vec t;
    if (!engine_.tangent(Vec::Unit(N), t)) {
      stop(StopReason::start_failed, start() + "where the steady state is singular (no tangent)");
      fail_pending_targets(curve_->stop_message);
      return;
    }
    if (t[N] * (dir == 0.0 ? 1.0 : dir) < 0.0) t = -t;
    emit(y, t, PointKind::start);
    if (dir == 0.0) {
      intercept_targets(y, t, y, 0.0, 1.0);
      stop(StopReason::reached_ay_end, "the end ay equals the start ay");
      return;
    }
    const double lambda_end = ay_end ? *ay_end / g() : 0.0;
    const double cos_max_turn = std::cos(radians_from_degrees(opt_.max_turn_deg));
    double ds = opt_.initial_step;
    int folds = 0;
    Vec y_new, t_new, y_fold, t_fold;
    // Second-order predictor: y + ds t + ds^2/2 kappa, with the curvature
    // kappa = dt/ds from the last two tangents. Its error is O(ds^3), so the
    // corrector usually needs one Newton iteration instead of two.
    Vec kappa = Vec::Zero();
    intercept_targets(y, t, y, 0.0, dir);

    for (;;) {
      if (opt_.cancel && opt_.cancel->load(std::memory_order_relaxed)) {
        stop(StopReason::interrupted, "interrupted after " + std::to_string(curve_->points.size()) + " points");
        break;
      }
      if (static_cast<int>(curve_->points.size()) >= opt_.max_points) {
        stop(StopReason::point_budget, "reached the budget of " + std::to_string(opt_.max_points) + " points");
        break;
      }
      // Predictor and corrector.
      const Vec y_pred = y + ds * t + (0.5 * ds * ds) * kappa;
      y_new = y_pred;
      bool accepted = corrector(y_new, t, t.dot(y) + ds, opt_.corrector_max_iterations) && engine_.tangent(t, t_new);
      const detail::CorrectorOutcome step = last_;  // this point's own solve (fold and target searches come later)
      double turn_cos = 1.0;
      if (accepted) {
        turn_cos = t_new.dot(t);
        const double correction = (y_new - y_pred).norm();
        accepted = turn_cos >= cos_max_turn && correction <= ds;
      }
      const bool fold = accepted && t_new[N] * t[N] < 0.0;
      if (accepted && !fold) {
        // Both tangents say ay rises (or falls) but it moved the other way:
        // the step holds an even number of folds. A shorter one separates them.
        accepted = (y_new[N] - y[N]) * t[N] >= -1e-13;
      }
      if (fold) {
        // A fold the search cannot place is not reported: retry shorter.
        accepted = locate_fold(y, t, t[N], ds, t_new[N], y_fold, t_fold) &&
                   (y_fold[N] - y[N]) * t[N] >= -1e-13 && (y_fold[N] - y_new[N]) * t[N] >= -1e-13;
      }
      if (!accepted) {
        ++curve_->rejected_steps;
        ds *= 0.5;
        if (ds < opt_.min_step) {
          const double ay_last = y[N] * g();
          if (!last_.feasibility.ok() && last_.feasibility.code != Feasibility::Code::non_finite) {
            stop(StopReason::physical_limit,
                 describe(last_.feasibility) + " beyond ay = " + format_number(ay_last) + " m/s^2");
          } else if (last_.feasibility.code == Feasibility::Code::non_finite) {
            stop(StopReason::non_finite, "a value became non-finite beyond ay = " + format_number(ay_last) + " m/s^2");
          } else {
            stop(StopReason::step_too_small, "the step fell below " + format_number(opt_.min_step) +
                                                 " without a converged point beyond ay = " +
                                                 format_number(ay_last) + " m/s^2");
          }
          break;
        }
        continue;
      }

      bool done = false;
      const Vec* from = &y;  // the start of the part of the step not yet emitted
      const Vec* from_t = &t;
      if (fold) {
        const bool ascending = t[N] * dir > 0.0;
        const double s_fold = t.dot(y_fold - y);  // the fold's arclength from y along t
        if (ascending) intercept_targets(y, t, y_fold, s_fold, dir);
        if (ay_end && ascending && (y_fold[N] - lambda_end) * dir >= 0.0) {
          Vec y_end;
          if (intercept(y, t, y_fold, s_fold, lambda_end, y_end)) {
            emit(y_end, tangent_at(y_end, t), PointKind::end);
          }
          stop(StopReason::reached_ay_end, "reached ay = " + format_number(lambda_end * g()) + " m/s^2");
          break;
        }
        engine_.evaluate(y_fold);
        emit(y_fold, t_fold, PointKind::fold, true);
        ++folds;
        if (targets_) {
          fail_pending_targets("it is beyond the limit of this manoeuvre: the largest steady-state ay is " +
                               format_number(y_fold[N] * g()) + " m/s^2 (a fold of the curve)");
          stop(StopReason::reached_ay_end, "stopped at the first fold");
          break;
        }
        from = &y_fold;
        from_t = &t_fold;
      } else if (t[N] * dir > 0.0) {
        intercept_targets(y, t, y_new, ds, dir);
        if (ay_end && (y_new[N] - lambda_end) * dir >= 0.0) {
          Vec y_end;
          if (intercept(y, t, y_new, ds, lambda_end, y_end)) {
            emit(y_end, tangent_at(y_end, t), PointKind::end);
          }
          stop(StopReason::reached_ay_end, "reached ay = " + format_number(lambda_end * g()) + " m/s^2");
          done = true;
        }
      }
      if (done) break;

      // Past a fold and back to the start ay: end exactly there.
      if (folds > 0 && t_new[N] * dir < 0.0 && (y_new[N] - lambda0) * dir <= 0.0) {
        Vec y_end;
        if (intercept(*from, *from_t, y_new, from_t->dot(y_new - *from), lambda0, y_end)) {
          emit(y_end, tangent_at(y_end, t_new), PointKind::end);
        }
        stop(StopReason::returned_to_start,
             "past the fold, ay came back to " + format_number(lambda0 * g()) + " m/s^2");
        break;
      }

      // At constant steer or radius ay keeps the sign of the turn (u^2 = ay / rho):
      // a curve that would carry it through zero ends here.
      if (turn != 0 && y_new[N] * turn < 0.0) {
        stop(StopReason::turn_reversed, "ay would change sign (the turn would reverse) after ay = " +
                                            format_number(y[N] * g()) + " m/s^2");
        break;
      }
      std::string why;
      if (const std::optional<StopReason> bound = bound_violated(y_new, why)) {
        stop(*bound, why);
        break;
      }
      if (targets_ && targets_->size() == next_target_) {
        stop(StopReason::reached_ay_end, "every requested ay was reached");
        break;
      }

      emit(y_new, t_new, PointKind::regular, false, &step);
      kappa = (t_new - t) / ds;
      y = y_new;
      t = t_new;
      // Grow the step after easy convergence; keep it where the curve turns.
      const double n_max = opt_.corrector_max_iterations;
      const double ease = std::max(0.0, (n_max - step.iterations) / n_max);
      ds = std::min(opt_.max_step, ds * (1.0 + ease * ease));
      if (std::acos(std::clamp(turn_cos, -1.0, 1.0)) > 0.5 * radians_from_degrees(opt_.max_turn_deg)) ds *= 0.7;
    }
    if (targets_) {
      fail_pending_targets("the curve stopped before it: " + curve_->stop_message);
    }
  }

  Engine& engine_;
  const ContinuationOptions& opt_;
  Curve* curve_ = nullptr;
  const std::vector<Target>* targets_ = nullptr;
  std::vector<SolveResult>* answers_ = nullptr;
  std::size_t next_target_ = 0;
  detail::CorrectorOutcome last_;
};

}  // namespace

struct CurveTracer::Impl {
  Impl(Model m, const ContinuationOptions& o) : model(std::move(m)), options(o) {
    const std::string why = options.invalid_reason();
    if (!why.empty()) throw std::invalid_argument("ContinuationOptions: " + why);
    const Manoeuvre any = Manoeuvre::constant_speed(20.0);
    if (model.differential() == Differential::locked) {
      locked = std::make_unique<detail::Engine<LockedDifferential>>(model, any, options.solver);
    } else {
      open = std::make_unique<detail::Engine<OpenDifferential>>(model, any, options.solver);
    }
  }

  template <class F>
  void with_driver(const Manoeuvre& man, const ContinuationOptions& o, F&& f) {
    if (locked) {
      locked->set_manoeuvre(man);
      Driver<LockedDifferential> d(*locked, o);
      f(d);
    } else {
      open->set_manoeuvre(man);
      Driver<OpenDifferential> d(*open, o);
      f(d);
    }
  }

  Model model;
  ContinuationOptions options;
  std::unique_ptr<detail::Engine<LockedDifferential>> locked;
  std::unique_ptr<detail::Engine<OpenDifferential>> open;
};

CurveTracer::CurveTracer(Model model, const ContinuationOptions& options)
    : impl_(std::make_unique<Impl>(std::move(model), options)) {}
CurveTracer::~CurveTracer() = default;
CurveTracer::CurveTracer(CurveTracer&&) noexcept = default;
CurveTracer& CurveTracer::operator=(CurveTracer&&) noexcept = default;

const Model& CurveTracer::model() const { return impl_->model; }
const ContinuationOptions& CurveTracer::options() const { return impl_->options; }

Curve CurveTracer::trace(const Manoeuvre& manoeuvre) {
  Curve curve;
  curve.points.reserve(256);
  trace(manoeuvre, curve);
  return curve;
}

void CurveTracer::trace(const Manoeuvre& manoeuvre, Curve& curve) {
  impl_->with_driver(manoeuvre, impl_->options, [&](auto& driver) { driver.run(curve); });
}

std::vector<SolveResult> CurveTracer::solve_on_branch(const Manoeuvre& manoeuvre, const std::vector<double>& ay) {
  std::vector<SolveResult> answers(ay.size());
  for (std::size_t i = 0; i < ay.size(); ++i) {
    std::string why;
    if (auto m = check(manoeuvre)) {
      why = "invalid manoeuvre: " + *m;
    } else if (auto a = check_ay(manoeuvre, ay[i])) {
      why = *a;
    }
    if (!why.empty()) {
      answers[i].summary.status = SolveStatus::invalid_request;
      answers[i].summary.message = "invalid request at ay = " + format_number(ay[i]) + " m/s^2: " + why;
    }
  }
  const double g = impl_->model.vehicle().gravity;
  // One trace per direction from ay = 0, intercepting the requests in order.
  for (const double dir : {1.0, -1.0}) {
    std::vector<Target> targets;
    for (std::size_t i = 0; i < ay.size(); ++i) {
      if (answers[i].summary.status == SolveStatus::invalid_request) continue;
      if ((dir > 0.0 && ay[i] >= 0.0) || (dir < 0.0 && ay[i] < 0.0)) targets.push_back({ay[i] / g, i});
    }
    if (targets.empty()) continue;
    std::sort(targets.begin(), targets.end(),
              [dir](const Target& a, const Target& b) { return a.lambda * dir < b.lambda * dir; });
    ContinuationOptions o = impl_->options;
    o.ay_start = 0.0;
    o.ay_end = targets.back().lambda * g;
    if (o.ay_end == 0.0) o.ay_end.reset();
    Curve curve;
    impl_->with_driver(manoeuvre, o, [&](auto& driver) { driver.run(curve, &targets, &answers); });
  }
  return answers;
}

Curve trace_curve(const Model& model, const Manoeuvre& manoeuvre, const ContinuationOptions& options) {
  CurveTracer tracer(model, options);
  return tracer.trace(manoeuvre);
}

}  // namespace cornering
