#include "cornering/solver.hpp"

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

std::string failure_message(const CorrectorOutcome& out, double ay, double tolerance) {
  const std::string where = "at ay = " + format_number(ay) + " m/s^2: ";
  if (!out.feasibility.ok()) return where + describe(out.feasibility);
  return where + "Newton did not converge (KINSOL " + kinsol_flag_name(out.flag) + ", scaled residual " +
         format_number(out.residual_norm) + " > tolerance " + format_number(tolerance) + ")";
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

  const double lambda = ay / system.gravity();
  const Vec border = Vec::Unit(Engine::N);
  const int max_iterations = engine.options().max_iterations;
  Vec y = system.pack(guess);
  y[Engine::N] = lambda;
  detail::CorrectorOutcome out = engine.correct(y, border, lambda, max_iterations, false);
  s.iterations = out.iterations;
  s.residual_evaluations = out.evaluations;
  if (!out.converged) {  // full Newton failed from this guess: try again with a line search
    y = system.pack(guess);
    y[Engine::N] = lambda;
    out = engine.correct(y, border, lambda, max_iterations, true);
    s.iterations += out.iterations;
    s.residual_evaluations += out.evaluations;
  }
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

struct SteadyStateSolver::Impl {
  Impl(Model m, const Manoeuvre& man, const SolverOptions& o) : model(std::move(m)), manoeuvre(man) {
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
  Model model;
  Manoeuvre manoeuvre;
  std::unique_ptr<detail::Engine<LockedDifferential>> locked;
  std::unique_ptr<detail::Engine<OpenDifferential>> open;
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
  const Kinematics<double> guess = linear_estimate(impl_->model, impl_->manoeuvre, ay);
  return impl_->visit([&](auto& e) { return solve_from(e, ay, guess); });
}

SolveResult SteadyStateSolver::solve(double ay, const SteadyState& initial_guess) {
  Kinematics<double> guess = kinematics_of(initial_guess);
  return impl_->visit([&](auto& e) { return solve_from(e, ay, guess); });
}

const Model& SteadyStateSolver::model() const { return impl_->model; }
const Manoeuvre& SteadyStateSolver::manoeuvre() const { return impl_->manoeuvre; }

void SteadyStateSolver::set_manoeuvre(const Manoeuvre& manoeuvre) {
  impl_->manoeuvre = manoeuvre;
  impl_->visit([&](auto& e) {
    e.set_manoeuvre(manoeuvre);
    return 0;
  });
}

}  // namespace cornering
