#include "cornering/solver.hpp"

#include "cornering/continuation.hpp"
#include "cornering/linear_theory.hpp"
#include "engine.hpp"
#include "solver_detail.hpp"

#include <cstdio>
#include <cstdlib>
#include <memory>

namespace cornering {

std::string SolverOptions::invalid_reason() const {
  if (!(residual_tolerance > 0.0 && residual_tolerance < 1e-2)) return "residual_tolerance must be in (0, 1e-2)";
  if (!(step_tolerance > 0.0 && step_tolerance < 1e-2)) return "step_tolerance must be in (0, 1e-2)";
  if (max_iterations < 1 || max_iterations > 1000) return "max_iterations must be in [1, 1000]";
  return {};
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
  }
  return "unknown limit";
}

namespace detail {

std::string format_number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}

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

}  // namespace detail

namespace {

template <class Diff>
SolveResult solve_from(detail::Engine<Diff>& engine, double ay, const Kinematics<double>& guess) {
  using Engine = detail::Engine<Diff>;
  using Vec = typename Engine::Vec;
  const auto& system = engine.system();
  SolveResult result;
  SolveSummary& s = result.summary;
  if (auto why = check(system.manoeuvre())) {
    s.status = SolveStatus::invalid_request;
    s.message = "invalid manoeuvre: " + *why;
    return result;
  }
  if (auto why = check_ay(system.manoeuvre(), ay)) {
    s.status = SolveStatus::invalid_request;
    s.message = "invalid request at ay = " + detail::format_number(ay) + " m/s^2: " + *why;
    return result;
  }

  Vec y = system.pack(guess);
  const detail::CorrectorOutcome out = engine.solve_fixed(y, ay / system.gravity(), engine.options().max_iterations);
  s.iterations = out.iterations;
  s.residual_evaluations = out.evaluations;
  s.kinsol_flag = out.flag;
  s.residual_norm = out.residual_norm;
  s.feasibility = out.feasibility;
  if (!out.converged) {
    s.status = out.feasibility.ok() ? SolveStatus::not_converged : SolveStatus::infeasible;
    s.message = detail::failure_message(out, ay, engine.options().residual_tolerance);
    return result;
  }
  s.status = SolveStatus::converged;
  engine.evaluate(y);  // cached: the corrector's last evaluation was at y
  result.state = detail::state_at_cache(engine);
  return result;
}

}  // namespace

namespace {

/// Why a converged state is outside what the model describes (small angles,
/// |beta|, |delta| <= 0.5 rad; |xi| <= 0.5), or nothing. Newton can converge
/// to such roots of the equations (a steer angle of -17 rad at R = 6 m).
std::optional<std::string> outside_model_range(const SteadyState& s) {
  const ContinuationOptions bounds;
  auto say = [](const char* what, double value, double bound) {
    return std::string(what) + " = " + detail::format_number(value) + " is beyond the model's range (" +
           detail::format_number(bound) + ")";
  };
  if (std::abs(s.beta) > bounds.max_abs_beta) return say("|beta|", std::abs(s.beta), bounds.max_abs_beta);
  if (std::abs(s.delta) > bounds.max_abs_delta) return say("|delta|", std::abs(s.delta), bounds.max_abs_delta);
  const double xi = std::max(std::abs(s.xi21), std::abs(s.xi22));
  if (xi > bounds.max_abs_xi) return say("|xi|", xi, bounds.max_abs_xi);
  return std::nullopt;
}

}  // namespace

struct SteadyStateSolver::Impl {
  Impl(Model m, const Manoeuvre& man, const SolverOptions& o) : model(std::move(m)), manoeuvre(man), options(o) {
    if (model.differential() == Differential::locked) {
      locked = std::make_unique<detail::Engine<LockedDifferential>>(model, man, o);
    } else {
      open = std::make_unique<detail::Engine<OpenDifferential>>(model, man, o);
    }
  }
  template <class F>
  auto visit(F&& f) {
    return locked ? f(*locked) : f(*open);
  }

  /// The sign of det(dF/dz) on the principal branch, from the state at ay = 0
  /// (0 when that cannot be solved).
  int principal_sign() {
    if (!principal) {
      principal = visit([&](auto& e) {
        const SolveResult r = solve_from(e, 0.0, linear_estimate(model, manoeuvre, 0.0));
        return r.summary.converged() ? e.jacobian_sign() : 0;
      });
    }
    return *principal;
  }

  CurveTracer& tracer() {
    if (!branch_tracer) {
      ContinuationOptions o;
      o.solver = options;
      branch_tracer = std::make_unique<CurveTracer>(model, o);
    }
    return *branch_tracer;
  }

  Model model;
  Manoeuvre manoeuvre;
  SolverOptions options;
  std::unique_ptr<detail::Engine<LockedDifferential>> locked;
  std::unique_ptr<detail::Engine<OpenDifferential>> open;
  std::optional<int> principal;
  std::unique_ptr<CurveTracer> branch_tracer;
};

SteadyStateSolver::SteadyStateSolver(Model model, const Manoeuvre& manoeuvre, const SolverOptions& options) {
  const std::string why = options.invalid_reason();
  if (!why.empty()) throw std::invalid_argument("SolverOptions: " + why);
  impl_ = std::make_unique<Impl>(std::move(model), manoeuvre, options);
}
SteadyStateSolver::~SteadyStateSolver() = default;
SteadyStateSolver::SteadyStateSolver(SteadyStateSolver&&) noexcept = default;
SteadyStateSolver& SteadyStateSolver::operator=(SteadyStateSolver&&) noexcept = default;

SolveResult SteadyStateSolver::solve(double ay) {
  if (check(impl_->manoeuvre) || check_ay(impl_->manoeuvre, ay)) {
    return impl_->visit([&](auto& e) { return solve_from(e, ay, Kinematics<double>{}); });
  }
  // Newton from the linear theory; kept only if it lies in the model's range
  // and on the principal branch (the sign of det(dF/dz) of the state at ay = 0).
  const Kinematics<double> guess = linear_estimate(impl_->model, impl_->manoeuvre, ay);
  int sign = 0;
  SolveResult cold = impl_->visit([&](auto& e) {
    SolveResult r = solve_from(e, ay, guess);
    if (r.summary.converged()) sign = e.jacobian_sign();
    return r;
  });
  if (cold.summary.converged() && !outside_model_range(cold.state) && sign != 0 &&
      sign == impl_->principal_sign()) {
    return cold;
  }
  // Otherwise follow the principal branch from ay = 0 to ay.
  SolveResult on_branch = impl_->tracer().solve_on_branch(impl_->manoeuvre, {ay}).front();
  on_branch.summary.iterations += cold.summary.iterations;
  on_branch.summary.residual_evaluations += cold.summary.residual_evaluations;
  return on_branch;
}

SolveResult SteadyStateSolver::solve(double ay, const SteadyState& initial_guess) {
  Kinematics<double> guess = kinematics_of(initial_guess);
  SolveResult r = impl_->visit([&](auto& e) { return solve_from(e, ay, guess); });
  if (r.summary.converged()) {
    if (const auto why = outside_model_range(r.state)) {
      r.summary.status = SolveStatus::not_converged;
      r.summary.message = "at ay = " + detail::format_number(ay) + " m/s^2: Newton converged to a root outside "
                          "the model's range: " + *why;
    }
  }
  return r;
}

const Model& SteadyStateSolver::model() const { return impl_->model; }
const Manoeuvre& SteadyStateSolver::manoeuvre() const { return impl_->manoeuvre; }

void SteadyStateSolver::set_manoeuvre(const Manoeuvre& manoeuvre) {
  impl_->manoeuvre = manoeuvre;
  impl_->principal.reset();
  impl_->visit([&](auto& e) {
    e.set_manoeuvre(manoeuvre);
    return 0;
  });
}

}  // namespace cornering
