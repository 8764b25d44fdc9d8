// The steady-state equations of one manoeuvre as a square system F(z; lambda) = 0
// in scaled unknowns, ready for Newton's method and continuation (internal).
//
// y = (z, lambda) with lambda = ay / g and, for N unknowns z,
//   z[0]            beta                       [rad]
//   z[1]            delta (speed, radius) or l rho (steer)   [rad]
//   z[2 .. N-2]     rear spins xi (locked) or xi21, xi22 (open)  [-]
//   z[N-1]          Mz2 / (m g l)              [-]
// Residuals are scaled by m g (forces) and m g l (moments), so every entry of
// y and F is O(1) or smaller and one tolerance fits all.
#pragma once

#include "cornering/internal/drivetrain/differentials.hpp"
#include "cornering/internal/steady_state/equations.hpp"
#include "cornering/steady_state/manoeuvre.hpp"
#include "cornering/vehicle/model.hpp"

#include <Eigen/Dense>

#include <cmath>

namespace cornering::detail {

/// The scaled system F(y) = 0 of one manoeuvre with the differential policy
/// Diff (differentials.hpp) in one of its regimes; T may be double or an AD scalar.
template <class Diff>
class SteadyStateSystem {
 public:
  static constexpr int N = 3 + Diff::spin_unknowns;  ///< unknowns at fixed ay
  static constexpr int M = N + 1;                    ///< with the parameter lambda
  static constexpr int kBeta = 0;
  static constexpr int kManoeuvre = 1;  ///< delta, or l rho at constant steer
  static constexpr int kSpin = 2;
  static constexpr int kMz2 = N - 1;
  static constexpr int kLambda = N;
  static_assert(kEquilibriumEquations + Diff::extra_equations == N, "the system must be square");

  template <class T>
  using Point = Eigen::Matrix<T, M, 1>;
  template <class T>
  using Residual = Eigen::Matrix<T, N, 1>;

  /// The system keeps a reference to `model`, which must outlive it (a
  /// temporary Model is refused at compile time).
  SteadyStateSystem(const Model& model, const Manoeuvre& manoeuvre, int regime = 0)
      : model_(&model),
        manoeuvre_(manoeuvre),
        regime_(regime),
        g_(model.vehicle().gravity),
        l_(model.derived().l),
        moment_scale_(model.vehicle().body.mass * model.vehicle().gravity * model.derived().l) {}
  SteadyStateSystem(const Model&& model, const Manoeuvre& manoeuvre, int regime = 0) = delete;

  const Model& model() const { return *model_; }
  const Manoeuvre& manoeuvre() const { return manoeuvre_; }
  double gravity() const { return g_; }
  int regime() const { return regime_; }
  void set_regime(int regime) { regime_ = regime; }

  /// The motion at a point y of the scaled unknowns.
  template <class T>
  Kinematics<T> unpack(const Point<T>& y) const {
    Kinematics<T> k;
    k.ay = g_ * y[kLambda];
    k.beta = y[kBeta];
    k.Mz2 = moment_scale_ * y[kMz2];
    Diff::spins(y.template segment<Diff::spin_unknowns>(kSpin), k.xi21, k.xi22);
    if constexpr (is_quasi_v<Diff>) Diff::unpack_longitudinal(y.template segment<Diff::spin_unknowns>(kSpin), k);
    const double h = manoeuvre_.held;
    switch (manoeuvre_.kind) {
      case ManoeuvreKind::constant_speed:  // u held, rho = ay / u^2
        k.u2 = T(h * h);
        if constexpr (is_quasi_v<Diff>) {  // section 15: ax held, or (ay, ax) on a ray r (sin, cos)
          if (manoeuvre_.is_ray()) {
            k.ay = (g_ * std::sin(manoeuvre_.ray_theta)) * y[kLambda];
            k.ax = (g_ * std::cos(manoeuvre_.ray_theta)) * y[kLambda];
          } else {
            k.ax = T(manoeuvre_.ax);
          }
        }
        k.rho = k.ay / (h * h);
        k.delta = y[kManoeuvre];
        break;
      case ManoeuvreKind::constant_steer:  // delta held, u^2 = ay / rho
        k.delta = T(h);
        k.rho = y[kManoeuvre] / l_;
        k.u2 = k.ay / k.rho;
        break;
      case ManoeuvreKind::constant_radius:  // R held, u^2 = ay R
        k.rho = T(1.0 / h);
        k.u2 = k.ay * h;
        k.delta = y[kManoeuvre];
        break;
    }
    return k;
  }

  /// The scaled point of a motion (inverse of unpack for the held quantity).
  Point<double> pack(const Kinematics<double>& k) const {
    Point<double> y;
    y[kBeta] = k.beta;
    y[kManoeuvre] = manoeuvre_.kind == ManoeuvreKind::constant_steer ? l_ * k.rho : k.delta;
    Eigen::Matrix<double, Diff::spin_unknowns, 1> spins;
    Diff::set_spins(k.xi21, k.xi22, spins);
    if constexpr (is_quasi_v<Diff>) Diff::pack_longitudinal(k, spins);
    y.template segment<Diff::spin_unknowns>(kSpin) = spins;
    y[kMz2] = k.Mz2 / moment_scale_;
    y[kLambda] = k.ay / g_;
    if constexpr (is_quasi_v<Diff>) {
      if (manoeuvre_.is_ray()) y[kLambda] = std::hypot(k.ay, k.ax) / g_;  // r / g
    }
    return y;
  }

  /// F(y): the scaled residual. Returns the physical limit met, if any; F is
  /// meaningful only when the result is ok.
  template <class T>
  Feasibility operator()(const Point<T>& y, Residual<T>& F, Forces<T>* forces = nullptr) const {
    return residual(unpack(y), F, forces);
  }

  /// F of a motion k (whatever is held): the scaled residual, or the physical limit met.
  template <class T>
  Feasibility residual(const Kinematics<T>& k, Residual<T>& F, Forces<T>* forces = nullptr) const {
    if (!std::isfinite(value_of(k.u2))) return {Feasibility::Code::non_finite, 0};
    Forces<T> local;
    Forces<T>& f = forces ? *forces : local;
    constexpr bool quasi = is_quasi_v<Diff>;
    if constexpr (quasi) {  // a state that brakes needs brakes (section 15)
      if (value_of(k.tau) < 0.0 && !model_->vehicle().has_brakes) return {Feasibility::Code::needs_brakes, 0};
    }
    const Feasibility feasible = evaluate_forces<T, quasi>(*model_, k, f);
    if (!feasible.ok()) return feasible;
    equilibrium<T, Residual<T>, quasi>(*model_, k, f, F);
    auto extra = F.template tail<Diff::extra_equations>();
    Diff::equations(*model_, regime_, k, f, extra);
    return {};
  }

 private:
  const Model* model_;
  Manoeuvre manoeuvre_;
  int regime_;
  double g_;
  double l_;
  double moment_scale_;
};

/// The same equations with both inputs a driver sets free (the map, map.hpp):
/// w = (y of constant speed, u / speed_scale), that is (beta, delta, spins,
/// Mz2 / (m g l), lambda = ay / g, u / speed_scale), N equations in N + 2
/// unknowns. Its solutions form the two-dimensional set of every steady state
/// of the car; a manoeuvre is one more equation on w.
template <class Diff>
class InputSystem {
 public:
  using Base = SteadyStateSystem<Diff>;
  static constexpr int N = Base::N;
  static constexpr int W = N + 2;
  static constexpr int kBeta = Base::kBeta;
  static constexpr int kDelta = Base::kManoeuvre;
  static constexpr int kLambda = Base::kLambda;
  static constexpr int kSpeed = N + 1;
  /// u is carried as u / speed_scale so that every entry of w is O(1).
  static constexpr double speed_scale = 10.0;

  template <class T>
  using Point = Eigen::Matrix<T, W, 1>;
  template <class T>
  using Residual = typename Base::template Residual<T>;

  /// `ax`: the longitudinal acceleration held everywhere (the quasi-steady policies only).
  InputSystem(const Model& model, int regime = 0, double ax = 0.0)
      : base_(model, Manoeuvre::constant_speed(1.0, ax), regime) {}
  InputSystem(const Model&& model, int regime = 0, double ax = 0.0) = delete;

  const Model& model() const { return base_.model(); }
  int regime() const { return base_.regime(); }
  void set_regime(int regime) { base_.set_regime(regime); }
  double gravity() const { return base_.gravity(); }

  /// The motion at w: as at constant speed, with u from w (rho = ay / u^2).
  template <class T>
  Kinematics<T> unpack(const Point<T>& w) const {
    Kinematics<T> k = base_.unpack(typename Base::template Point<T>(w.template head<N + 1>()));
    const T u = speed_scale * w[kSpeed];
    k.u2 = u * u;
    k.rho = k.ay / k.u2;
    return k;
  }

  /// w of a motion with u = sqrt(k.u2) > 0.
  Point<double> pack(const Kinematics<double>& k) const {
    Point<double> w;
    w.template head<N + 1>() = base_.pack(k);  // (the held speed does not enter pack)
    w[kSpeed] = std::sqrt(k.u2) / speed_scale;
    return w;
  }

  template <class T>
  Feasibility operator()(const Point<T>& w, Residual<T>& F, Forces<T>* forces = nullptr) const {
    return base_.residual(unpack(w), F, forces);
  }

 private:
  Base base_;
};

}  // namespace cornering::detail
