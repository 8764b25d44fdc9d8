// The steady-state equations in regular variables, MODEL.md sections 2-5.
//
// Kinematics -> slips (9) -> loads (16)-(18) -> tyre forces (11)-(15) ->
// equilibrium (2) and the yaw moment of the rear longitudinal forces (4).
#pragma once

#include "cornering/load_transfer.hpp"
#include "cornering/model.hpp"
#include "cornering/tyre.hpp"

namespace cornering {

/// The motion in regular variables (MODEL.md section 1). Nothing divides by u.
template <class T>
struct Kinematics {
  T u2;     ///< u^2, forward speed squared [m^2/s^2]
  T ay;     ///< lateral acceleration u^2 rho [m/s^2]
  T beta;   ///< sideslip angle of G, v / u [rad]
  T rho;    ///< path curvature r / u = 1 / R [1/m]
  T delta;  ///< front steer angle [rad]
  T xi21;   ///< non-dimensional spin of the rear left wheel, eq. (7) [-]
  T xi22;   ///< non-dimensional spin of the rear right wheel, eq. (7) [-]
  T Mz2;    ///< yaw moment of the rear longitudinal forces, eq. (4) [N m]
};

/// Everything the tyres produce at one state.
template <class T>
struct Forces {
  T alpha1, alpha2;             ///< axle slip angles, eq. (9) [rad]
  WheelLoads<T> Fz;             ///< vertical loads, eq. (18) [N]
  T Fy11, Fy12, Fy21, Fy22;     ///< lateral forces [N]
  T Fx21, Fx22;                 ///< rear longitudinal forces [N]
  T Fy1() const { return Fy11 + Fy12; }  ///< eq. (3)
  T Fy2() const { return Fy21 + Fy22; }  ///< eq. (3)
  T Fx2() const { return Fx21 + Fx22; }  ///< eq. (3)
};

/// Why a state cannot be evaluated (a physical limit, not a numerical one).
struct Feasibility {
  enum class Code {
    ok,
    wheel_lift,              ///< a load transfer would lift a wheel: Fz <= 0
    friction_exhausted,      ///< q1 Fz + q2 <= 0 at a tyre's load
    negative_speed_squared,  ///< u^2 < 0: ay and the curvature turn opposite ways
    non_finite,              ///< a value is infinite or NaN
  };
  Code code = Code::ok;
  int wheel = 0;  ///< 11, 12, 21 or 22 for wheel_lift / friction_exhausted
  bool ok() const { return code == Code::ok; }
};

namespace detail {

template <class T>
Feasibility check_tyre_load(const TyreParameters& p, const T& Fz, int wheel) {
  const double f = value_of(Fz);
  if (!(f > 0.0)) return {f == f ? Feasibility::Code::wheel_lift : Feasibility::Code::non_finite, wheel};
  if (!(friction_coefficient(p, f) > 0.0)) return {Feasibility::Code::friction_exhausted, wheel};
  return {};
}

}  // namespace detail

/// Tyre forces at a state, for the model's tyre choice. Returns the first
/// physical limit met; `out` is complete only when the result is ok.
template <class T>
Feasibility evaluate_forces(const Model& model, const Kinematics<T>& k, Forces<T>& out) {
  const Vehicle& v = model.vehicle();
  const DerivedQuantities& q = model.derived();
  const double a1 = v.body.cg_to_front_axle;
  const double a2 = v.body.cg_to_rear_axle;
  const double t2 = v.rear_axle.track;

  if (value_of(k.u2) < 0.0) return {Feasibility::Code::negative_speed_squared, 0};

  out.alpha1 = k.delta - k.beta - a1 * k.rho;  // eq. (9)
  out.alpha2 = -k.beta + a2 * k.rho;           // eq. (9)
  out.Fz = wheel_loads(v, q, k.ay, k.Mz2, model.mz2_load_coupling());  // eqs. (16)-(18)

  // Theoretical slips, eq. (9): front wheels roll freely (sigma_x = 0).
  const T e = k.rho * (t2 / 2.0);
  const T sx21 = -(k.xi21 + e);
  const T sx22 = -(k.xi22 - e);
  const T sy1 = -out.alpha1;
  const T sy2 = -out.alpha2;

  const int wheels[4] = {11, 12, 21, 22};
  const T* loads[4] = {&out.Fz.Fz11, &out.Fz.Fz12, &out.Fz.Fz21, &out.Fz.Fz22};
  for (int i = 0; i < 4; ++i) {
    const TyreParameters& p = i < 2 ? v.front_tyre : v.rear_tyre;
    const Feasibility f = detail::check_tyre_load(p, *loads[i], wheels[i]);
    if (!f.ok()) return f;
  }

  switch (model.tyre()) {
    case TyreModel::magic_formula: {
      const T s2_front = sy1 * sy1;
      const T c11 = magic_formula_secant_stiffness(v.front_tyre, s2_front, out.Fz.Fz11);
      const T c12 = magic_formula_secant_stiffness(v.front_tyre, s2_front, out.Fz.Fz12);
      const T c21 = magic_formula_secant_stiffness(v.rear_tyre, T(sx21 * sx21 + sy2 * sy2), out.Fz.Fz21);
      const T c22 = magic_formula_secant_stiffness(v.rear_tyre, T(sx22 * sx22 + sy2 * sy2), out.Fz.Fz22);
      out.Fy11 = -sy1 * c11;  // eq. (11)
      out.Fy12 = -sy1 * c12;
      out.Fx21 = -sx21 * c21;
      out.Fy21 = -sy2 * c21;
      out.Fx22 = -sx22 * c22;
      out.Fy22 = -sy2 * c22;
      break;
    }
    case TyreModel::linear: {
      // eq. (15) per tyre, stiffness C0 + k dFz about its own static load; with
      // the loads of (16) this is the exact solution (20)-(23).
      const T c11 = q.C1 + q.k1 * (out.Fz.Fz11 - q.Fz0_1);
      const T c12 = q.C1 + q.k1 * (out.Fz.Fz12 - q.Fz0_1);
      const T c21 = q.C2 + q.k2 * (out.Fz.Fz21 - q.Fz0_2);
      const T c22 = q.C2 + q.k2 * (out.Fz.Fz22 - q.Fz0_2);
      out.Fy11 = -sy1 * c11;  // eq. (11)
      out.Fy12 = -sy1 * c12;
      out.Fx21 = -sx21 * c21;
      out.Fy21 = -sy2 * c21;
      out.Fx22 = -sx22 * c22;
      out.Fy22 = -sy2 * c22;
      break;
    }
    case TyreModel::linear_first_order: {
      // Paper section 3: lateral forces by (19); rear longitudinal forces with
      // the load transfer m B2 ay only, which gives exactly (24)-(25).
      const double m = v.body.mass;
      out.Fy11 = q.C1 * out.alpha1;  // eq. (19), Fy1 = 2 C1 alpha1
      out.Fy12 = out.Fy11;
      out.Fy21 = q.C2 * out.alpha2;  // eq. (19), Fy2 = 2 C2 alpha2
      out.Fy22 = out.Fy21;
      const T dF = m * q.B2 * k.ay;
      out.Fx21 = -sx21 * (q.C2 - q.k2 * dF);  // sums to (24), difference to (25)
      out.Fx22 = -sx22 * (q.C2 + q.k2 * dF);
      break;
    }
  }
  return {};
}

/// Number of steady-state equations common to every differential.
inline constexpr int kEquilibriumEquations = 4;

/// The equilibrium (2) and the definition of Mz2 (4), scaled: forces by m g,
/// moments by m g l. F must hold at least kEquilibriumEquations entries.
template <class T, class Out>
void equilibrium(const Model& model, const Kinematics<T>& k, const Forces<T>& f, Out& F) {
  const Vehicle& v = model.vehicle();
  const double m = v.body.mass;
  const double mg = m * v.gravity;
  const double mgl = mg * model.derived().l;
  const T Fy1 = f.Fy1();
  const T Fy2 = f.Fy2();
  // eq. (2), first row: -m u^2 beta rho = Fx2 - Fy1 delta - rhoSCx u^2 / 2 (u^2 rho = ay)
  F[0] = (f.Fx2() - Fy1 * k.delta - (v.body.drag_area / 2.0) * k.u2 + m * k.ay * k.beta) / mg;
  // eq. (2), second row: m u^2 rho = Fy1 + Fy2
  F[1] = (Fy1 + Fy2 - m * k.ay) / mg;
  // eq. (2), third row: 0 = Fy1 a1 - Fy2 a2 + Mz2
  F[2] = (Fy1 * v.body.cg_to_front_axle - Fy2 * v.body.cg_to_rear_axle + k.Mz2) / mgl;
  // eq. (4): Mz2 = (Fx22 - Fx21) t2 / 2, solved together with the loads (16)
  F[3] = (k.Mz2 - (f.Fx22 - f.Fx21) * (v.rear_axle.track / 2.0)) / mgl;
}

}  // namespace cornering
