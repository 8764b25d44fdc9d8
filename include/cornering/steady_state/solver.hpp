// Solving for one steady state: SUNDIALS KINSOL with a dense linear solver and
// the exact (forward-mode AD) Jacobian, one solver memory reused across solves.
#pragma once

#include "cornering/steady_state/manoeuvre.hpp"
#include "cornering/vehicle/model.hpp"
#include "cornering/steady_state/steady_state.hpp"

#include <limits>
#include <memory>
#include <string>

namespace cornering {

/// Newton options. Residuals are scaled (forces by m g, moments by m g l).
struct SolverOptions {
  /// A point is accepted only if the max-norm of the scaled residual is below
  /// this (1e-10 is 1.2e-6 N on the reference car).
  double residual_tolerance = 1e-10;
  /// KINSOL's scaled-step tolerance; a step this small without a small
  /// residual is a failure, never a solution.
  double step_tolerance = 1e-14;
  /// Newton iterations allowed per solve.
  int max_iterations = 50;

  /// Why the options are unusable, or empty if they are fine.
  std::string invalid_reason() const;
};

/// The outcome of one solve.
enum class SolveStatus {
  converged,        ///< the scaled residual is below tolerance
  not_converged,    ///< Newton did not reach the tolerance
  infeasible,       ///< the iteration met a physical limit (lifted wheel, ...)
  invalid_request,  ///< the manoeuvre or ay cannot be asked for
  beyond_limit,     ///< past the first fold of the principal branch: no steady state there on it
  outside_range,    ///< the principal branch leaves the model's range before the request
  interrupted,      ///< not attempted: the run was cancelled (ContinuationOptions::cancel) before it
};

/// What the solver did. Failure is a result to inspect, not an exception.
struct SolveSummary {
  SolveStatus status = SolveStatus::not_converged;
  int iterations = 0;            ///< Newton iterations, all attempts
  int residual_evaluations = 0;  ///< residual + Jacobian evaluations
  double residual_norm = std::numeric_limits<double>::infinity();  ///< scaled, max-norm
  int kinsol_flag = 0;           ///< KINSOL's last return flag
  Feasibility feasibility;       ///< the limit met when infeasible
  /// The sign of det(dF/dz) at the solution (0 when not converged or
  /// singular): constant along a branch of steady states between folds.
  int jacobian_sign = 0;
  std::string message;           ///< one line for a person; empty when converged

  bool converged() const { return status == SolveStatus::converged; }
};

/// A steady state and how it was (or was not) found.
struct SolveResult {
  SteadyState state;  ///< meaningful only when summary.converged()
  SolveSummary summary;
};

/// One line naming a physical limit, e.g. "the rear left wheel lifts (Fz21 <= 0)".
/// Why `model` cannot run `m`, or nothing: check(m, model.range()), then
/// the quasi-steady model's needs (docs/model.md section 15): ax != 0 or a
/// g-g ray needs ModelOptions::longitudinal, and braking (ax < 0, a ray
/// pointing backwards) the vehicle's [brakes].
std::optional<std::string> check(const Manoeuvre& m, const Model& model);

std::string describe(const Feasibility& f);

/// Steady states of one manoeuvre: the library's one way to solve a state.
/// Owns its solver memory (KINSOL's, and that of the continuation it may
/// need): create one per thread and reuse it; the warm solve does not
/// allocate once warmed up. A Model may be shared by any number of solvers.
///
/// solve(ay) answers with the state on the principal branch (the one reached
/// from ay = 0 before the first fold), as `cornering solve` does: Newton from
/// the linear theory, kept when it lies in the model's range and on that
/// branch (the sign of det(dF/dz) of the state at ay = 0), else the branch
/// followed from ay = 0 (CurveTracer::solve_on_branch); a differential with
/// regimes (a limited-slip clutch, a law of your own) is always answered from
/// the branch, whose regime switches where its law says. Beyond the fold, or
/// where no steady state exists, it says so in its status (SolveStatus,
/// to_string in enums.hpp) and message; it never throws for a numerical outcome.
class SteadyStateSolver {
 public:
  SteadyStateSolver(Model model, const Manoeuvre& manoeuvre, const SolverOptions& options = {});
  ~SteadyStateSolver();
  SteadyStateSolver(SteadyStateSolver&&) noexcept;
  SteadyStateSolver& operator=(SteadyStateSolver&&) noexcept;

  /// The steady state at lateral acceleration ay [m/s^2] on the principal
  /// branch (see the class comment).
  SolveResult solve(double ay);
  /// Warm solve from a nearby state: Newton only (the guess chooses the root,
  /// on whichever branch it lies), each regime of the differential tried
  /// from the guess until one whose law holds at its root.
  SolveResult solve(double ay, const SteadyState& initial_guess);

  const Model& model() const;
  const Manoeuvre& manoeuvre() const;
  void set_manoeuvre(const Manoeuvre& manoeuvre);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cornering
