#include "cornering/steady_state/solver.hpp"
#include "cornering/error.hpp"

#include "cornering/internal/drivetrain/differentials.hpp"
#include "cornering/internal/steady_state/linear_estimate.hpp"
#include "steady_state/engine.hpp"
#include "steady_state/solver_detail.hpp"

#include "continuation/principal_branch.hpp"

#include <cstdlib>
#include <memory>

namespace cornering {

std::string SolverOptions::invalid_reason() const {
  if (!(residual_tolerance > 0.0 && residual_tolerance < 1e-2)) return "residual_tolerance must be in (0, 1e-2)";
  if (!(step_tolerance > 0.0 && step_tolerance < 1e-2)) return "step_tolerance must be in (0, 1e-2)";
  if (max_iterations < 1 || max_iterations > 1000) return "max_iterations must be in [1, 1000]";
  return {};
}

std::optional<std::string> check(const Manoeuvre& m, const Model& model) {
  if (auto why = check(m, model.range())) return why;
  if (m.longitudinal() && !model.longitudinal()) {
    return std::string("ax != 0 (or a g-g ray) needs the quasi-steady model (ModelOptions::longitudinal, the CLI's "
                       "--ax)");
  }
  const bool brakes = m.is_ray() ? std::cos(m.ray_theta) < -1e-12 : m.ax < 0.0;
  if (brakes && !model.vehicle().has_brakes) {
    return std::string("braking (ax < 0) needs the brake balance: add [brakes] front_share to the vehicle file "
                       "(or --set brakes.front_share=...)");
  }
  return std::nullopt;
}

std::string describe(const Feasibility& f) {
  static const char* const names[] = {"front left", "front right", "rear left", "rear right"};
  const int index = f.wheel == 11 ? 0 : f.wheel == 12 ? 1 : f.wheel == 21 ? 2 : f.wheel == 22 ? 3 : -1;
  const std::string wheel = index >= 0 ? names[index] : "a";
  const std::string id = std::to_string(f.wheel);
  switch (f.code) {
    case Feasibility::Code::ok: return "feasible";
    case Feasibility::Code::wheel_lift:
      return "the load transfer would lift the " + wheel + " wheel (Fz" + id + " <= 0)";
    case Feasibility::Code::friction_exhausted:
      return "the friction coefficient q1 Fz + q2 of the " + wheel + " tyre would be <= 0 at its load";
    case Feasibility::Code::negative_speed_squared:
      return "u^2 would be negative (ay and the path curvature turn opposite ways)";
    case Feasibility::Code::non_finite: return "a value became infinite or NaN";
    case Feasibility::Code::needs_brakes:
      return "the state would need braking (a negative drive torque) and the vehicle has no [brakes] front_share";
  }
  return "unknown limit";
}

namespace detail {

std::string kinsol_flag_name(int flag) {
  // KINGetReturnFlagName of SUNDIALS 6.4 does not know the system-function flags.
  switch (flag) {
    case KIN_SYSFUNC_FAIL: return "KIN_SYSFUNC_FAIL";
    case KIN_FIRST_SYSFUNC_ERR: return "KIN_FIRST_SYSFUNC_ERR";
    case KIN_REPTD_SYSFUNC_ERR: return "KIN_REPTD_SYSFUNC_ERR";
    case KIN_VECTOROP_ERR: return "KIN_VECTOROP_ERR";
    case KIN_CONTEXT_ERR: return "KIN_CONTEXT_ERR";
    default: break;
  }
  char* name = KINGetReturnFlagName(flag);  // allocated by KINSOL
  std::string s = name ? name : "flag " + std::to_string(flag);
  std::free(name);
  return s;
}

std::string failure_reason(const CorrectorOutcome& out, double tolerance) {
  if (!out.feasibility.ok()) return describe(out.feasibility);
  return "Newton did not converge (KINSOL " + kinsol_flag_name(out.flag) + ", scaled residual " +
         format_number(out.residual_norm) + " > tolerance " + format_number(tolerance) + ")";
}

std::string failure_message(const CorrectorOutcome& out, double ay, double tolerance) {
  return "at ay = " + format_number(ay) + " m/s^2: " + failure_reason(out, tolerance);
}

/// Newton can converge to roots of the equations that the model does not
/// describe (a steer angle of -17 rad at R = 6 m).
std::optional<std::string> outside_model_range(const ModelRange& range, const SteadyState& s) {
  auto say = [](const char* what, double value, double bound) {
    return std::string(what) + " = " + format_number(value) + " is beyond the model's range (" +
           format_number(bound) + ")";
  };
  if (std::abs(s.beta) > range.max_abs_beta) return say("|beta|", std::abs(s.beta), range.max_abs_beta);
  if (std::abs(s.delta) > range.max_abs_delta) return say("|delta|", std::abs(s.delta), range.max_abs_delta);
  const double xi = std::max(std::abs(s.xi21), std::abs(s.xi22));
  if (xi > range.max_abs_xi) return say("|xi|", xi, range.max_abs_xi);
  const double kappa = std::max(std::abs(s.kappa11), std::abs(s.kappa12));  // the quasi-steady model's front slips
  if (kappa > range.max_abs_xi) return say("|kappa1j|", kappa, range.max_abs_xi);
  return std::nullopt;
}

}  // namespace detail

namespace {

/// The law of the differential's regime holds at the engine's cached point
/// (a limited-slip clutch stuck with |Td| <= Tcap, or slipping the way dw
/// goes); always true for a differential with one law.
template <class Diff>
bool regime_holds(const detail::Engine<Diff>& engine) {
  if constexpr (Diff::switches) {
    const auto& system = engine.system();
    if (Diff::regimes(system.model()) == 1) return true;
    return Diff::switch_function(system.model(), system.regime(), system.unpack(engine.cached_point()),
                                 engine.forces()) >= -1e-10;
  }
  (void)engine;
  return true;
}

template <class Diff>
SolveResult solve_from(detail::Engine<Diff>& engine, double ay, const detail::Kinematics<double>& guess) {
  using Engine = detail::Engine<Diff>;
  using Vec = typename Engine::Vec;
  const auto& system = engine.system();
  SolveResult result;
  SolveSummary& s = result.summary;
  if (auto why = check(system.manoeuvre(), system.model())) {
    s.status = SolveStatus::invalid_request;
    s.message = "invalid manoeuvre: " + *why;
    return result;
  }
  if (auto why = check_ay(system.manoeuvre(), ay)) {
    s.status = SolveStatus::invalid_request;
    s.message = "invalid request at ay = " + detail::format_number(ay) + " m/s^2: " + *why;
    return result;
  }

  // A differential with several laws (a limited-slip clutch stuck or
  // slipping): a root of one regime's equations is a steady state only where
  // that regime's law holds; the regimes are tried in turn from the guess.
  const int first = Diff::start_regime(system.model());
  const int regimes = Diff::regimes(system.model());
  Vec y;
  detail::CorrectorOutcome out;
  bool law = true;
  for (int k = 0; k < regimes; ++k) {
    engine.set_regime((first + k) % regimes);
    y = system.pack(guess);
    const detail::CorrectorOutcome attempt = engine.solve_fixed(y, ay / system.gravity(), engine.options().max_iterations);
    s.iterations += attempt.iterations;
    s.residual_evaluations += attempt.evaluations;
    if (k == 0 || attempt.converged) out = attempt;
    if (!attempt.converged) continue;
    engine.evaluate(y);  // cached: the corrector's last evaluation was at y
    law = regime_holds(engine);
    if (law) break;
  }
  s.kinsol_flag = out.flag;
  s.residual_norm = out.residual_norm;
  s.feasibility = out.feasibility;
  if (!out.converged) {
    s.status = out.feasibility.ok() ? SolveStatus::not_converged : SolveStatus::infeasible;
    s.message = detail::failure_message(out, ay, engine.options().residual_tolerance);
    return result;
  }
  if (!law) {
    s.status = SolveStatus::not_converged;
    s.message = "at ay = " + detail::format_number(ay) + " m/s^2: Newton found no state that keeps the law of " +
                (Diff::kind == Differential::custom
                     ? "the differential law " + system.model().differential_law()->name() + " in any of its regimes"
                     : std::string("the limited-slip differential (stuck with |Td| <= Tcap, or slipping the way the "
                                   "wheels turn)")) +
                " from this start";
    return result;
  }
  s.status = SolveStatus::converged;
  result.state = detail::state_at_cache(engine);
  s.jacobian_sign = engine.jacobian_sign();
  // A root the model does not describe is not an answer.
  if (const auto why = detail::outside_model_range(system.model().range(), result.state)) {
    s.status = SolveStatus::not_converged;
    s.jacobian_sign = 0;
    s.message = "at ay = " + detail::format_number(ay) + " m/s^2: Newton converged to a root outside "
                "the model's range: " + *why;
  }
  return result;
}

}  // namespace

namespace detail {

struct NewtonSolver::Impl {
  Impl(Model m, const Manoeuvre& man, const SolverOptions& o)
      : model(std::move(m)),
        manoeuvre(man),
        engine(detail::make_model_policy<detail::Engine>(model, model, man, o)) {}

  template <class F>
  auto visit(F&& f) {
    return std::visit([&](auto& e) { return f(*e); }, engine);
  }

  Model model;
  Manoeuvre manoeuvre;
  detail::PerModelPolicy<detail::Engine> engine;
};

NewtonSolver::NewtonSolver(Model model, const Manoeuvre& manoeuvre, const SolverOptions& options) {
  const std::string why = options.invalid_reason();
  if (!why.empty()) throw OptionsError("SolverOptions: " + why);
  impl_ = std::make_unique<Impl>(std::move(model), manoeuvre, options);
}
NewtonSolver::~NewtonSolver() = default;
NewtonSolver::NewtonSolver(NewtonSolver&&) noexcept = default;
NewtonSolver& NewtonSolver::operator=(NewtonSolver&&) noexcept = default;

SolveResult NewtonSolver::solve(double ay) {
  const detail::Kinematics<double> guess =
      check(impl_->manoeuvre, impl_->model) || check_ay(impl_->manoeuvre, ay) ? detail::Kinematics<double>{}
                                                                : detail::linear_estimate(impl_->model, impl_->manoeuvre, ay);
  return impl_->visit([&](auto& e) { return solve_from(e, ay, guess); });
}

SolveResult NewtonSolver::solve(double ay, const SteadyState& initial_guess) {
  const detail::Kinematics<double> guess = detail::kinematics_of(initial_guess);
  return impl_->visit([&](auto& e) { return solve_from(e, ay, guess); });
}

bool NewtonSolver::rates(CurveRates& out) {
  return impl_->visit([&](auto& e) {
    using Vec = typename std::decay_t<decltype(e)>::Vec;
    constexpr int N = std::decay_t<decltype(e)>::N;
    Vec t;
    if (!e.tangent(Vec::Unit(N), t)) return false;
    out = rates_along(e.system(), e.cached_point(), t);
    return true;
  });
}

const Model& NewtonSolver::model() const { return impl_->model; }
const Manoeuvre& NewtonSolver::manoeuvre() const { return impl_->manoeuvre; }

void NewtonSolver::set_manoeuvre(const Manoeuvre& manoeuvre) {
  impl_->manoeuvre = manoeuvre;
  impl_->visit([&](auto& e) {
    e.set_manoeuvre(manoeuvre);
    return 0;
  });
}

}  // namespace detail

// The public solver: the principal branch for a request alone, Newton from
// the caller's guess for a warm solve (both keep the differential's law).
struct SteadyStateSolver::Impl {
  Impl(Model m, const Manoeuvre& man, const SolverOptions& o)
      : newton(m, man, o), options(continuation_options(o)), principal(std::move(m), man, options) {}

  static ContinuationOptions continuation_options(const SolverOptions& o) {
    ContinuationOptions c;
    c.solver = o;
    return c;
  }

  detail::NewtonSolver newton;
  ContinuationOptions options;
  detail::PrincipalBranchSolver principal;
};

SteadyStateSolver::SteadyStateSolver(Model model, const Manoeuvre& manoeuvre, const SolverOptions& options) {
  const std::string why = options.invalid_reason();
  if (!why.empty()) throw OptionsError("SolverOptions: " + why);
  impl_ = std::make_unique<Impl>(std::move(model), manoeuvre, options);
}
SteadyStateSolver::~SteadyStateSolver() = default;
SteadyStateSolver::SteadyStateSolver(SteadyStateSolver&&) noexcept = default;
SteadyStateSolver& SteadyStateSolver::operator=(SteadyStateSolver&&) noexcept = default;

SolveResult SteadyStateSolver::solve(double ay) { return impl_->principal.solve(ay); }

SolveResult SteadyStateSolver::solve(double ay, const SteadyState& initial_guess) {
  return impl_->newton.solve(ay, initial_guess);
}

const Model& SteadyStateSolver::model() const { return impl_->newton.model(); }
const Manoeuvre& SteadyStateSolver::manoeuvre() const { return impl_->newton.manoeuvre(); }

void SteadyStateSolver::set_manoeuvre(const Manoeuvre& manoeuvre) {
  impl_->newton.set_manoeuvre(manoeuvre);
  impl_->principal = detail::PrincipalBranchSolver(impl_->newton.model(), manoeuvre, impl_->options);
}

}  // namespace cornering
