// Pseudo-arclength continuation of steady states (see continuation.hpp).
//
// A handling curve is the continuation core (arclength.hpp, its loop in
// follow.hpp) on the steady-state problem of one manoeuvre
// (steady_state_problem.hpp), with the handling curves' observers
// (observers.hpp) acting on each step in a fixed order: they intercept
// target values of the parameter, end the curve at its end ay, locate and
// emit folds, end it back at the start ay past a fold, stop it at a bound of
// the model's range, switch the differential's regime, and record the
// regular point. A fold is also an acceptance check: a step whose fold
// cannot be placed is retried shorter. Here: the start of a curve, and the
// public tracers.
#include "cornering/continuation/continuation.hpp"
#include "cornering/error.hpp"

#include "continuation/arclength.hpp"
#include "continuation/principal_branch.hpp"
#include "continuation/follow.hpp"
#include "continuation/observers.hpp"
#include "continuation/steady_state_problem.hpp"
#include "cornering/internal/drivetrain/differentials.hpp"
#include "cornering/internal/steady_state/linear_estimate.hpp"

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
    case PointKind::stability: return "stability";
    case PointKind::stick: return "stick";
    case PointKind::slip: return "slip";
    case PointKind::brake: return "brake";
    case PointKind::drive: return "drive";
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
    case StopReason::speed_bound:
    case StopReason::physical_limit: return true;  // a wheel lifts, a tyre loses all friction: the car's end, not the solver's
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
  if (!(fold_tolerance > 0.0 && fold_tolerance < 1e-3)) return "fold_tolerance must be in (0, 1e-3)";
  return solver.invalid_reason();
}

namespace {

using detail::format_number;
using detail::handling::RangeObserver;
using detail::handling::RegimeObserver;
using detail::handling::Stop;
using detail::handling::Target;
using detail::handling::TargetObserver;
using detail::handling::Trace;

/// A stop at a bound of the model's range.
bool is_bound(StopReason r) {
  return r == StopReason::beta_bound || r == StopReason::delta_bound || r == StopReason::xi_bound ||
         r == StopReason::speed_bound || r == StopReason::turn_reversed;
}

/// One curve: its start, then the core's loop with the observers.
template <class Diff>
class Driver {
 public:
  using EngineT = detail::Engine<Diff>;
  using Problem = detail::SteadyStateProblem<Diff>;
  using Core = detail::Arclength<Problem>;
  using Vec = typename Core::Vec;
  using At = detail::Cursor<Vec>;
  static constexpr int N = Problem::N;
  /// The component of y that is the steer angle (constant speed and radius).
  static constexpr int kSteer = Problem::System::kManoeuvre;

  Driver(EngineT& engine, const ContinuationOptions& options) : engine_(engine), opt_(options) {}

  /// Traces one curve. With targets (sorted along the direction of travel), it
  /// intercepts them on the principal branch and stops at the first fold.
  /// The targets are values of component `component` of y (N: lambda;
  /// kManoeuvre: the steer angle, met rising in `component_dir`).
  void run(Curve& curve, const std::vector<Target>* targets = nullptr, std::vector<SolveResult>* answers = nullptr,
           std::vector<CurvePoint>* points = nullptr, int component = N, double component_dir = 0.0) {
    curve.manoeuvre = engine_.system().manoeuvre();
    curve.points.clear();
    curve.stop_message.clear();
    curve.corrector_solves = curve.corrector_iterations = curve.rejected_steps = 0;
    const long evaluations_before = engine_.evaluations();
    Problem problem(engine_, opt_, curve);
    Core core(problem, problem.recipe());
    TargetObserver<Diff> target_observer(targets, answers, points, component, component_dir);
    trace_curve(core, curve, target_observer);
    curve.residual_evaluations = engine_.evaluations() - evaluations_before;
    if (!curve.points.empty() && curve.points.back().kind == PointKind::regular) {
      curve.points.back().kind = PointKind::end;
    }
  }

 private:
  /// Where a curve goes: the direction in which ay rises from the start (0
  /// when the end ay is the start ay), its end ay if any, the turn's sign.
  struct Plan {
    double dir = 1.0;
    std::optional<double> ay_end;
    int turn = 0;
  };

  static void stop(Curve& curve, Stop s) {
    curve.stop = s.reason;
    curve.stop_message = std::move(s.message);
  }

  /// The curve does not start: `message` says why, and every target fails with it.
  static void refuse(Curve& curve, TargetObserver<Diff>& targets, double g, StopReason reason, std::string message) {
    stop(curve, {reason, std::move(message)});
    targets.fail_pending(g, curve.stop_message);
  }

  /// A physical reason for a missing steady state, when there is an obvious
  /// one: the drag needs more traction than the rear tyres can give at all.
  std::string drag_hint(const detail::Kinematics<double>& k) const {
    const Vehicle& v = engine_.system().model().vehicle();
    const DerivedQuantities& q = engine_.system().model().derived();
    const double drag = v.body.drag_area * std::max(k.u2, 0.0) / 2.0;
    const double traction = 2.0 * peak_friction(v.rear_tyre, q.Fz0_2) * q.Fz0_2;
    if (drag < traction) return "";
    return "; the drag at u = " + format_number(std::sqrt(std::max(k.u2, 0.0))) + " m/s (" + format_number(drag) +
           " N) needs more traction than the rear tyres can give (" + format_number(traction) + " N)";
  }

  /// The plan of a curve of manoeuvre `man` from the options, or why it cannot be traced.
  std::optional<std::string> plan(const Manoeuvre& man, Plan& p) const {
    if (auto why = check(man, engine_.system().model())) return "invalid manoeuvre: " + *why;
    const double ay0 = opt_.ay_start;
    p.turn = man.turn_sign();
    // At constant steer or radius ay turns with the manoeuvre: the end ay is
    // taken in that direction whatever its sign.
    p.ay_end = opt_.ay_end;
    if (p.ay_end && p.turn != 0) p.ay_end = p.turn * std::abs(*p.ay_end);
    p.dir = p.turn != 0 ? p.turn : 1.0;
    if (p.ay_end) p.dir = *p.ay_end == ay0 ? 0.0 : (*p.ay_end > ay0 ? 1.0 : -1.0);
    for (double ay : {ay0, p.ay_end.value_or(ay0)}) {
      if (auto why = check_ay(man, ay)) return why;
    }
    if (p.turn != 0 && p.dir * p.turn < 0.0) return std::string("the end ay turns the other way from the manoeuvre");
    return std::nullopt;
  }

  /// The start of the curve: a cold solve at ay_start from the linear
  /// theory, in the regime whose law holds there, within the model's range,
  /// with its tangent along the direction of travel (for targets on the steer
  /// angle, the way the branch turns to them: trace.dir follows). Emitted
  /// into the curve; false (the curve stopped, the targets failed) without one.
  bool start(Core& core, Trace<Diff>& trace, TargetObserver<Diff>& targets, At& at) {
    Problem& problem = trace.problem;
    Curve& curve = trace.curve;
    const auto& sys = problem.system();
    const double g = problem.g();
    const double ay0 = opt_.ay_start;
    Vec& y = at.y;
    y = sys.pack(detail::linear_estimate(sys.model(), sys.manoeuvre(), ay0));
    // (Built only on failure: the normal path allocates nothing per curve but its stop message.)
    auto start = [&] { return "the curve starts at ay = " + format_number(ay0) + " m/s^2, "; };
    problem.engine().set_regime(Diff::start_regime(sys.model()));
    if (!problem.solve_at(y, trace.lambda0, opt_.solver.max_iterations) ||
        !RegimeObserver<Diff>::choose_start(trace, y, trace.lambda0)) {
      refuse(curve, targets, g, StopReason::start_failed,
             start() + "where no steady state was found: " +
                 detail::failure_reason(problem.last(), opt_.solver.residual_tolerance) + drag_hint(sys.unpack(y)));
      return false;
    }
    if (const std::optional<Stop> out = RangeObserver<Diff>::outside(trace, y, true)) {
      // The model's small-angle range is exceeded from the start.
      stop(curve,
           {StopReason::start_failed, start() + "where the steady state is outside the model's range: " + out->message});
      targets.fail_pending(g, curve.stop_message, "no steady state within the model's range at ",
                           SolveStatus::outside_range);
      return false;
    }
    Vec& t = at.t;
    if (!core.tangent(y, Vec::Unit(N), t)) {
      refuse(curve, targets, g, StopReason::start_failed, start() + "where the steady state is singular (no tangent)");
      return false;
    }
    if (t[N] * (trace.dir == 0.0 ? 1.0 : trace.dir) < 0.0) t = -t;
    // Targets on the steer angle: the branch is followed the way it turns to them.
    if (targets.active() && targets.component() != N && t[targets.component()] * targets.component_dir() < 0.0) {
      t = -t;
      trace.dir = -trace.dir;
    }
    trace.emit(y, t, PointKind::start);
    return true;
  }

  /// The steps of a handling curve: from the options' initial step, halved
  /// down to their minimum, grown after easy convergence up to their
  /// maximum, and kept short where the curve turns.
  detail::StepControl steps() const {
    detail::StepControl s{opt_.initial_step, opt_.min_step, opt_.max_step};
    s.ease_iterations = opt_.corrector_max_iterations;
    s.turn_limit = 0.5 * radians_from_degrees(opt_.max_turn_deg);
    return s;
  }

  void trace_curve(Core& core, Curve& curve, TargetObserver<Diff>& targets) {
    Problem& problem = core.problem();
    const auto& sys = problem.system();
    const double g = problem.g();
    Plan p;
    if (auto why = plan(sys.manoeuvre(), p)) return refuse(curve, targets, g, StopReason::invalid_request, *why);
    Trace<Diff> trace{core, problem, curve, p.dir, opt_.ay_start / g};
    At at;
    if (!start(core, trace, targets, at)) return;
    if (trace.dir == 0.0) {
      targets.intercept(trace, at.y, at.t, at.y, 0.0, 1.0);
      stop(curve, {StopReason::reached_ay_end, "the end ay equals the start ay"});
      return;
    }
    // (The spin-held criterion flips at the fold itself: nothing to locate.)
    const bool stability = opt_.locate_stability_changes && !targets.active() &&
                           sys.model().stability() == StabilityCriterion::motion;
    const std::optional<double> lambda_end = p.ay_end ? std::optional<double>(*p.ay_end / g) : std::nullopt;
    detail::handling::HandlingCurve<Diff> observers(trace, targets, lambda_end, p.turn, stability);
    detail::StepControl steps = this->steps();
    targets.intercept(trace, at.y, at.t, at.y, 0.0, trace.dir);
    stop(curve, detail::follow(core, at, steps, observers));
    targets.fail_pending(g, "the curve stopped before it: " + curve.stop_message, "no steady state at ",
                         curve.stop == StopReason::physical_limit ? SolveStatus::infeasible
                         : is_bound(curve.stop)                   ? SolveStatus::outside_range
                         : curve.stop == StopReason::interrupted  ? SolveStatus::interrupted
                                                                  : SolveStatus::not_converged);
  }

  EngineT& engine_;
  const ContinuationOptions& opt_;
};

}  // namespace

struct CurveTracer::Impl {
  Impl(Model m, const ContinuationOptions& o) : model(std::move(m)), options(o) {
    const std::string why = options.invalid_reason();
    if (!why.empty()) throw OptionsError("ContinuationOptions: " + why);
    engine = detail::make_model_policy<detail::Engine>(model, model, Manoeuvre::constant_speed(20.0),
                                                     options.solver);
  }

  template <class F>
  void with_driver(const Manoeuvre& man, const ContinuationOptions& o, F&& f) {
    std::visit(
        [&](auto& e) {
          e->set_manoeuvre(man);
          Driver<typename std::decay_t<decltype(*e)>::Diff> d(*e, o);
          f(d);
        },
        engine);
  }

  Model model;
  ContinuationOptions options;
  detail::PerModelPolicy<detail::Engine> engine;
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

std::vector<SolveResult> CurveTracer::solve_on_branch(const Manoeuvre& manoeuvre, const std::vector<double>& ay,
                                                      std::vector<CurvePoint>* points) {
  return solve_on_branch(manoeuvre, BranchParameter::ay, ay, points);
}

std::vector<SolveResult> CurveTracer::solve_on_branch(const Manoeuvre& manoeuvre, BranchParameter parameter,
                                                      const std::vector<double>& values,
                                                      std::vector<CurvePoint>* points) {
  const bool steer = parameter == BranchParameter::steer;
  std::vector<SolveResult> answers(values.size());
  if (points) points->assign(values.size(), CurvePoint{});
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::string why;
    if (auto m = check(manoeuvre, impl_->model)) {
      why = "invalid manoeuvre: " + *m;
    } else if (steer && manoeuvre.kind == ManoeuvreKind::constant_steer) {
      why = "the steer angle is held by this manoeuvre";
    } else if (steer && !std::isfinite(values[i])) {
      why = "the steer angle must be a finite number";
    } else if (auto a = steer ? std::nullopt : check_ay(manoeuvre, values[i])) {
      why = *a;
    }
    if (!why.empty()) {
      answers[i].summary.status = SolveStatus::invalid_request;
      answers[i].summary.message = "invalid request at " +
                                   (steer ? "delta = " + format_number(values[i]) + " rad"
                                          : "ay = " + format_number(values[i]) + " m/s^2") +
                                   ": " + why;
    }
  }
  const double g = impl_->model.vehicle().gravity;
  // One trace per direction from ay = 0 (steer angles: per sign), intercepting the requests in order.
  for (const double dir : {1.0, -1.0}) {
    std::vector<Target> targets;
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (answers[i].summary.status == SolveStatus::invalid_request) continue;
      if ((dir > 0.0 && values[i] >= 0.0) || (dir < 0.0 && values[i] < 0.0)) {
        targets.push_back({steer ? values[i] : values[i] / g, i});
      }
    }
    if (targets.empty()) continue;
    std::sort(targets.begin(), targets.end(),
              [dir](const Target& a, const Target& b) { return a.value * dir < b.value * dir; });
    ContinuationOptions o = impl_->options;
    o.ay_start = 0.0;
    o.ay_end.reset();
    if (!steer) o.ay_end = targets.back().value * g;
    if (o.ay_end == 0.0) o.ay_end.reset();
    Curve curve;
    impl_->with_driver(manoeuvre, o, [&](auto& driver) {
      using D = std::decay_t<decltype(driver)>;
      driver.run(curve, &targets, &answers, points, steer ? D::kSteer : D::N, steer ? dir : 0.0);
    });
  }
  return answers;
}

Curve trace_curve(const Model& model, const Manoeuvre& manoeuvre, const ContinuationOptions& options) {
  CurveTracer tracer(model, options);
  return tracer.trace(manoeuvre);
}

namespace detail {

struct PrincipalBranchSolver::Impl {
  Impl(Model m, const Manoeuvre& man, const ContinuationOptions& o)
      : solver(m, man, o.solver), manoeuvre(man), options(o), tracer(std::move(m), o) {}

  /// The sign of det(dF/dz) on the principal branch, from the state at ay = 0
  /// (0 when that cannot be solved).
  int principal_sign() {
    if (!principal) principal = solver.solve(0.0).summary.jacobian_sign;
    return *principal;
  }

  detail::NewtonSolver solver;
  Manoeuvre manoeuvre;
  ContinuationOptions options;
  CurveTracer tracer;
  std::optional<int> principal;
};

PrincipalBranchSolver::PrincipalBranchSolver(Model model, const Manoeuvre& manoeuvre, const ContinuationOptions& options)
    : impl_(std::make_unique<Impl>(std::move(model), manoeuvre, options)) {}
PrincipalBranchSolver::~PrincipalBranchSolver() = default;
PrincipalBranchSolver::PrincipalBranchSolver(PrincipalBranchSolver&&) noexcept = default;
PrincipalBranchSolver& PrincipalBranchSolver::operator=(PrincipalBranchSolver&&) noexcept = default;

const Model& PrincipalBranchSolver::model() const { return impl_->tracer.model(); }
const Manoeuvre& PrincipalBranchSolver::manoeuvre() const { return impl_->manoeuvre; }

SolveResult PrincipalBranchSolver::solve(double ay) {
  // A differential with regimes (a limited-slip clutch, stuck or slipping):
  // a cold Newton solve stays in the regime it starts in and may answer with
  // a state that breaks the law of the other one (stuck where the clutch must
  // slip), so the answer comes from the branch, which switches where the law does.
  const Model& model = impl_->tracer.model();
  const bool regimes =
      detail::with_model_policy(model, [&](auto policy) { return decltype(policy)::regimes(model) > 1; });
  if (regimes) return impl_->tracer.solve_on_branch(impl_->manoeuvre, {ay}).front();
  SolveResult cold = impl_->solver.solve(ay);
  if (cold.summary.status == SolveStatus::invalid_request) return cold;
  // Newton from the linear theory, kept when it lies in the model's range (the
  // solver checks) and on the principal branch; otherwise the branch is
  // followed from ay = 0.
  if (cold.summary.converged() && cold.summary.jacobian_sign != 0 &&
      cold.summary.jacobian_sign == impl_->principal_sign()) {
    return cold;
  }
  SolveResult on_branch = impl_->tracer.solve_on_branch(impl_->manoeuvre, {ay}).front();
  on_branch.summary.iterations += cold.summary.iterations;
  on_branch.summary.residual_evaluations += cold.summary.residual_evaluations;
  return on_branch;
}

}  // namespace detail

}  // namespace cornering
