// Helpers shared by the solver and the continuation driver (internal).
#pragma once

#include "cornering/continuation/continuation.hpp"
#include "cornering/internal/steady_state/steady_state_report.hpp"
#include "cornering/internal/steady_state/system.hpp"
#include "cornering/io/text.hpp"
#include "steady_state/engine.hpp"

#include <memory>
#include <optional>
#include <string>

namespace cornering::detail {

/// A number in a message for a person: 6 significant digits.
inline std::string format_number(double x) { return format_short(x, 6); }
std::string kinsol_flag_name(int flag);
/// Why the corrector failed: a physical limit, or KINSOL's flag and the residual.
std::string failure_reason(const CorrectorOutcome& out, double tolerance);
/// "at ay = ... m/s^2: <failure_reason>"
std::string failure_message(const CorrectorOutcome& out, double ay, double tolerance);
/// Why a converged state is outside what the model describes, or nothing.
std::optional<std::string> outside_model_range(const ModelRange& range, const SteadyState& s);

/// Newton's method on the steady-state equations from the linear theory (or
/// a caller's guess), a root near the start: the corrector of the principal
/// branch's cold solve (PrincipalBranchSolver) and the warm solve of
/// SteadyStateSolver. A limited-slip differential's regimes are tried in
/// turn: a root is an answer only where its regime's law holds, and only
/// within the model's range. It does not say on which branch the root lies.
class NewtonSolver {
 public:
  NewtonSolver(Model model, const Manoeuvre& manoeuvre, const SolverOptions& options = {});
  ~NewtonSolver();
  NewtonSolver(NewtonSolver&&) noexcept;
  NewtonSolver& operator=(NewtonSolver&&) noexcept;

  SolveResult solve(double ay);
  SolveResult solve(double ay, const SteadyState& initial_guess);
  /// After a converged solve: the rates along the manoeuvre's curve there
  /// (its unit tangent, oriented with ay rising); false if it is singular.
  bool rates(CurveRates& out);
  const Model& model() const;
  const Manoeuvre& manoeuvre() const;
  void set_manoeuvre(const Manoeuvre& manoeuvre);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The stability of a steady state by the model's criterion, into s (for the
/// policy of the model's differential, in `regime`; stability.cpp, so that
/// the equations of motion and the eigensolver are compiled once).
void judge_stability(const Model& model, int regime, const Kinematics<double>& k, const Forces<double>& f,
                     SteadyState& s);

/// The rates along a unit tangent t of the curve at y, in SI quantities:
/// unpack(y + eps t) with a one-component dual number.
template <class System, class Vec>
CurveRates rates_along(const System& sys, const Vec& y, const Vec& t) {
  using D1 = Dual<1>;
  typename System::template Point<D1> yd;
  for (int i = 0; i < y.size(); ++i) yd[i] = D1(y[i], Eigen::Matrix<double, 1, 1>(t[i]));
  const Kinematics<D1> kd = sys.unpack(yd);
  CurveRates r;
  r.ay = kd.ay.derivatives()[0];
  r.beta = kd.beta.derivatives()[0];
  r.rho = kd.rho.derivatives()[0];
  r.delta = kd.delta.derivatives()[0];
  r.xi21 = kd.xi21.derivatives()[0];
  r.xi22 = kd.xi22.derivatives()[0];
  r.Mz2 = kd.Mz2.derivatives()[0];
  return r;
}

/// The front wheels' longitudinal forces in body axes: with the exact slips
/// as computed; with the linearised ones Fx1j - Fy1j delta, to first order
/// as in eq. (2) (Fx1j = 0 for free-rolling wheels).
inline void set_front_forces(const Model& model, const Kinematics<double>& k, const Forces<double>& f,
                             SteadyState& s) {
  if (model.exact_kinematics()) {
    s.Fx11 = f.Fx11;
    s.Fx12 = f.Fx12;
  } else {
    s.Fx11 = f.Fx11 - f.Fy11 * k.delta;
    s.Fx12 = f.Fx12 - f.Fy12 * k.delta;
  }
}

/// The quasi-steady part of a reported state (docs/model.md section 15): ax,
/// the front slips and forces (body axes), the regime, the drive torque T
/// (0 under braking) and the brake torque Tb. A quasi-steady state is not an
/// equilibrium: its stability is not judged.
template <class Diff>
void set_longitudinal(const Model& model, int regime, const Kinematics<double>& k, const Forces<double>& /*f*/,
                      SteadyState& s) {
  const Vehicle& v = model.vehicle();
  const double R2 = v.rear_axle.rolling_radius;
  const double mgR2 = v.body.mass * v.gravity * R2;
  s.ax = k.ax;
  s.kappa11 = k.kappa11;
  s.kappa12 = k.kappa12;
  const bool braking = Diff::braking(model, regime);
  s.regime = braking ? LongitudinalRegime::brake : LongitudinalRegime::drive;
  s.T = braking ? 0.0 : k.tau * mgR2;
  s.Tb = braking ? -k.tau * mgR2 : 0.0;
  s.stability_judged = false;
  s.stable = false;
}

/// The reported state at the engine's cached point (no re-evaluation).
template <class Diff>
SteadyState state_at_cache(const Engine<Diff>& engine) {
  const auto& system = engine.system();
  const Kinematics<double> k = system.unpack(engine.cached_point());
  SteadyState s = make_steady_state(system.manoeuvre(), k, engine.forces(), system.model().derived().l);
  set_torques(system.model().vehicle().rear_axle.rolling_radius, engine.forces(), s);
  s.clutch = Diff::clutch(system.model(), system.regime());
  set_front_forces(system.model(), k, engine.forces(), s);
  if constexpr (is_quasi_v<Diff>) {
    set_longitudinal<Diff>(system.model(), system.regime(), k, engine.forces(), s);
  } else {
    judge_stability(system.model(), system.regime(), k, engine.forces(), s);
  }
  return s;
}

}  // namespace cornering::detail
