// The steady-state equations in regular variables, docs/model.md sections 2-5
// (internal).
//
// Kinematics -> slips (9) -> loads (16)-(18) -> tyre forces through the tyre
// seam (tyre_models.hpp) -> equilibrium (2) and the yaw moment of the rear
// longitudinal forces (4). Templated on the scalar: double for values, an AD
// scalar for exact Jacobians.
#pragma once

#include "cornering/internal/steady_state/load_transfer.hpp"
#include "cornering/internal/tyres/tyre_models.hpp"
#include "cornering/vehicle/model.hpp"
#include "cornering/steady_state/steady_state.hpp"

#include <algorithm>
#include <cmath>
#include <variant>

namespace cornering::detail {

/// The motion in regular variables (docs/model.md section 1). Nothing divides by u.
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
  // The quasi-steady model (docs/model.md section 15; 0 in the paper's):
  T ax = T(0.0);       ///< longitudinal acceleration du/dt [m/s^2]
  T kappa11 = T(0.0);  ///< front left longitudinal slip (ISO, < 0 braking) [-]
  T kappa12 = T(0.0);  ///< front right longitudinal slip [-]
  T tau = T(0.0);      ///< the torque demand (T - Tb) / (m g R2) [-]: > 0 drive, < 0 braking
};

/// Everything the tyres produce at one state.
template <class T>
struct Forces {
  T alpha1, alpha2;             ///< axle slip angles, eq. (9) [rad]
  WheelLoads<T> Fz;             ///< vertical loads, eq. (18) [N]
  T Fy11, Fy12, Fy21, Fy22;     ///< lateral forces [N]
  T Fx21, Fx22;                 ///< rear longitudinal forces [N]
  /// Front longitudinal forces in body axes [N]: the turned wheels' Fy has a
  /// component along x (exact kinematics; 0 with the linearised slips, where
  /// that component is the -Fy1 delta of eq. (2)).
  T Fx11, Fx12;
  /// The first tyre-file limit a wheel's inputs are outside of (an index in
  /// kTirLimitNames, -1 for none) and that wheel: reported, never clipped.
  int limit = -1;
  int limit_wheel = 0;
  T Fy1() const { return Fy11 + Fy12; }  ///< eq. (3)
  T Fy2() const { return Fy21 + Fy22; }  ///< eq. (3)
  T Fx2() const { return Fx21 + Fx22; }  ///< eq. (3)
};

/// Notes the first wheel whose tyre inputs are outside its model's limits.
template <class Tyre, class T>
void note_limit(const Tyre& tyre, const TyreInput<T>& in, int wheel, Forces<T>& out) {
  if constexpr (has_limits<Tyre>::value) {
    if (out.limit >= 0) return;
    const TyreInput<double> d{value_of(in.kappa), value_of(in.alpha), value_of(in.Fz), 0.0, in.gamma, in.Vx, in.right};
    const int l = tyre.limit_outside(d);
    if (l >= 0) {
      out.limit = l;
      out.limit_wheel = wheel;
    }
  }
}

template <class T, bool Quasi = false>
Feasibility evaluate_forces_exact(const Model& model, const Kinematics<T>& k, Forces<T>& out);

/// The longitudinal load transfer of docs/model.md section 15, added to the
/// loads: dFzx = m ax h / (2 l) per wheel (the paper's), or with the full
/// pitch balance (m (ax - ay beta) h + Fa h_a) / (2 l); the fronts lose it,
/// the rears gain it.
template <class T>
void add_pitch_transfer(const Model& model, const Kinematics<T>& k, WheelLoads<T>& Fz) {
  const Vehicle& v = model.vehicle();
  const double m = v.body.mass, h = v.body.cg_height, l2 = 2.0 * model.derived().l;
  T dFzx = (m * h / l2) * k.ax;
  if (model.pitch_transfer() == PitchTransfer::full) {
    const double ha = std::isfinite(v.body.drag_height) ? v.body.drag_height : h;
    dFzx = (m * h / l2) * (k.ax - k.ay * k.beta) + ((v.body.drag_area / 2.0) * ha / l2) * k.u2;
  }
  Fz.Fz11 = Fz.Fz11 - dFzx;
  Fz.Fz12 = Fz.Fz12 - dFzx;
  Fz.Fz21 = Fz.Fz21 + dFzx;
  Fz.Fz22 = Fz.Fz22 + dFzx;
}

/// Tyre forces at a state, for the model's tyres and slip kinematics. Returns
/// the first physical limit met (wheels in the order 11, 12, 21, 22); `out` is
/// complete only when the result is ok.
/// The first wheel whose load leaves its tyre's range (wheel lift, a load
/// the tyre model cannot take), in the order 11, 12, 21, 22; ok otherwise.
template <class T, class Loads>
Feasibility check_wheel_loads(const AxleTyres& tyres, const Loads& Fz) {
  Feasibility limit;
  auto check = [&](const AxleTyre& axle, const T& left, const T& right, int wheel) {
    std::visit(
        [&](const auto& tyre) {
          limit.code = tyre.check_load(value_of(left));
          limit.wheel = wheel;
          if (limit.ok()) {
            limit.code = tyre.check_load(value_of(right));
            limit.wheel = wheel + 1;
          }
        },
        axle);
    return limit.ok();
  };
  if (!check(tyres.front, Fz.Fz11, Fz.Fz12, 11)) return limit;
  check(tyres.rear, Fz.Fz21, Fz.Fz22, 21);
  return limit;
}

/// Tyre forces at a state. With Quasi (the quasi-steady policies, section
/// 15) the front wheels have their longitudinal slips, combined with the
/// lateral, and the loads the longitudinal transfer; without, the paper's
/// model exactly.
template <class T, bool Quasi = false>
Feasibility evaluate_forces(const Model& model, const Kinematics<T>& k, Forces<T>& out) {
  if (model.exact_kinematics()) return evaluate_forces_exact<T, Quasi>(model, k, out);
  out.limit = -1;
  const Vehicle& v = model.vehicle();
  const DerivedQuantities& q = model.derived();
  const double a1 = v.body.cg_to_front_axle;
  const double a2 = v.body.cg_to_rear_axle;
  const double t2 = v.rear_axle.track;

  if (value_of(k.u2) < 0.0) return {Feasibility::Code::negative_speed_squared, 0};

  out.alpha1 = k.delta - k.beta - a1 * k.rho;  // eq. (9)
  out.alpha2 = -k.beta + a2 * k.rho;           // eq. (9)
  out.Fz = wheel_loads(v, q, k.ay, k.Mz2, model.mz2_load_coupling());  // eqs. (16)-(18)
  if constexpr (Quasi) add_pitch_transfer(model, k, out.Fz);

  const AxleTyres& tyres = model.axle_tyres();
  if (const Feasibility limit = check_wheel_loads<T>(tyres, out.Fz); !limit.ok()) return limit;

  // The linearised slips of eq. (9) as the tyres' ISO-W inputs (docs/model.md
  // section 11): kappa = -sigma_x, alpha = sigma_y; front wheels roll freely.
  out.Fx11 = T(0.0);  // free-rolling front wheels; their Fy's x component is -Fy1 delta in eq. (2)
  out.Fx12 = T(0.0);
  const T e = k.rho * (t2 / 2.0);
  const double u = std::sqrt(std::max(value_of(k.u2), 0.0));  // the wheels' speed (a .tir tyre's Vx)
  const T alpha_front = -out.alpha1;
  const T alpha_rear = -out.alpha2;
  std::visit(
      [&](const auto& tyre) {
        if constexpr (Quasi) {  // section 15: each front wheel's own longitudinal slip, combined
          const TyreInput<T> left{k.kappa11, alpha_front, out.Fz.Fz11, T(0.0), 0.0, u, false};
          const TyreInput<T> right{k.kappa12, alpha_front, out.Fz.Fz12, T(0.0), 0.0, u, true};
          const TyreForce<T> f11 = tyre.forces(left);
          const TyreForce<T> f12 = tyre.forces(right);
          out.Fx11 = f11.Fx;  // wheel axes: the body-axis terms are those of section 15
          out.Fx12 = f12.Fx;
          out.Fy11 = f11.Fy;
          out.Fy12 = f12.Fy;
          note_limit(tyre, left, 11, out);
          note_limit(tyre, right, 12, out);
        } else {
          const TyreInput<T> left{T(0.0), alpha_front, out.Fz.Fz11, T(0.0), 0.0, u, false};
          const TyreInput<T> right{T(0.0), alpha_front, out.Fz.Fz12, T(0.0), 0.0, u, true};
          out.Fy11 = tyre.lateral_force(left);
          out.Fy12 = tyre.lateral_force(right);
          note_limit(tyre, left, 11, out);
          note_limit(tyre, right, 12, out);
        }
      },
      tyres.front);
  std::visit(
      [&](const auto& tyre) {
        TyreInput<T> left{T(k.xi21 + e), alpha_rear, out.Fz.Fz21, T(0.0), 0.0, u, false};
        TyreInput<T> right{T(k.xi22 - e), alpha_rear, out.Fz.Fz22, T(0.0), 0.0, u, true};
        if constexpr (std::decay_t<decltype(tyre)>::uses_first_order_load) {
          const T dF = v.body.mass * q.B2 * k.ay;  // the first-order load transfer of eqs. (24)-(25)
          left.dFz_first_order = -dF;
          right.dFz_first_order = dF;
        }
        const TyreForce<T> f21 = tyre.forces(left);
        const TyreForce<T> f22 = tyre.forces(right);
        note_limit(tyre, left, 21, out);
        note_limit(tyre, right, 22, out);
        out.Fx21 = f21.Fx;
        out.Fy21 = f21.Fy;
        out.Fx22 = f22.Fx;
        out.Fy22 = f22.Fy;
      },
      tyres.rear);
  return {};
}

/// The same with the exact slips (docs/model.md section 11): each wheel's centre
/// velocity over u in body axes, (1 - rho y, beta + rho x) at (x, y) =
/// (a1 | -a2, +-t/2), turned by delta at the front; slip angle
/// atan(Vyw / Vxw) (ISO-W), longitudinal slip (omega R2 - Vxw)/Vxw at the rear
/// (omega R2 / u = 1 + xi), 0 at the front; the front forces turned back into
/// body axes. Nothing divides by u. The reported axle slip angles are those
/// of the axle centres, with this model's sign (alpha = -alpha_ISO).
template <class T, bool Quasi>
Feasibility evaluate_forces_exact(const Model& model, const Kinematics<T>& k, Forces<T>& out) {
  const Vehicle& v = model.vehicle();
  const DerivedQuantities& q = model.derived();
  const double a1 = v.body.cg_to_front_axle;
  const double a2 = v.body.cg_to_rear_axle;
  const double h1 = v.front_axle.track / 2.0;
  const double h2 = v.rear_axle.track / 2.0;
  out.limit = -1;
  if (value_of(k.u2) < 0.0) return {Feasibility::Code::negative_speed_squared, 0};
  const double u = std::sqrt(value_of(k.u2));
  const T cd = cos(k.delta), sd = sin(k.delta);
  // Axle centres, for the report.
  const T vy1 = k.beta + a1 * k.rho;
  const T vy2 = k.beta - a2 * k.rho;
  out.alpha1 = -atan2(T(-sd + vy1 * cd), T(cd + vy1 * sd));
  out.alpha2 = -atan2(vy2, T(1.0 + 0.0 * k.rho));
  out.Fz = wheel_loads(v, q, k.ay, k.Mz2, model.mz2_load_coupling());  // eqs. (16)-(18)
  if constexpr (Quasi) add_pitch_transfer(model, k, out.Fz);

  const AxleTyres& tyres = model.axle_tyres();
  if (const Feasibility limit = check_wheel_loads<T>(tyres, out.Fz); !limit.ok()) return limit;
  // Front wheels: body velocities (vx, vy1) at y = +-t1/2, in wheel axes.
  std::visit(
      [&](const auto& tyre) {
        for (int side = 0; side < 2; ++side) {
          const double y = side == 0 ? h1 : -h1;
          const T vx = 1.0 - k.rho * y;
          const T vxw = vx * cd + vy1 * sd;
          const T vyw = -vx * sd + vy1 * cd;
          T kappa = T(0.0 * k.rho);
          if constexpr (Quasi) kappa = side == 0 ? k.kappa11 : k.kappa12;  // section 15: braked front wheels
          const TyreInput<T> in{kappa, atan2(vyw, vxw), side == 0 ? out.Fz.Fz11 : out.Fz.Fz12, T(0.0), 0.0,
                                u * value_of(vxw), side == 1};
          const TyreForce<T> fw = tyre.forces(in);
          note_limit(tyre, in, side == 0 ? 11 : 12, out);
          const T fx = fw.Fx * cd - fw.Fy * sd;  // back into body axes
          const T fy = fw.Fx * sd + fw.Fy * cd;
          (side == 0 ? out.Fx11 : out.Fx12) = fx;
          (side == 0 ? out.Fy11 : out.Fy12) = fy;
        }
      },
      tyres.front);
  // Rear wheels: not steered, wheel axes are body axes.
  std::visit(
      [&](const auto& tyre) {
        for (int side = 0; side < 2; ++side) {
          const double y = side == 0 ? h2 : -h2;
          const T vx = 1.0 - k.rho * y;
          const T spin = 1.0 + (side == 0 ? k.xi21 : k.xi22);  // omega R2 / u
          TyreInput<T> in{T((spin - vx) / vx), atan2(vy2, vx), side == 0 ? out.Fz.Fz21 : out.Fz.Fz22, T(0.0), 0.0,
                          u * value_of(vx), side == 1};
          if constexpr (std::decay_t<decltype(tyre)>::uses_first_order_load) {
            const T dF = v.body.mass * q.B2 * k.ay;
            in.dFz_first_order = side == 0 ? T(-dF) : dF;
          }
          const TyreForce<T> f = tyre.forces(in);
          note_limit(tyre, in, side == 0 ? 21 : 22, out);
          (side == 0 ? out.Fx21 : out.Fx22) = f.Fx;
          (side == 0 ? out.Fy21 : out.Fy22) = f.Fy;
        }
      },
      tyres.rear);
  return {};
}

/// The resultant of the tyre forces and the drag on the body, in body axes at
/// the centre of mass: the right-hand sides of eq. (2) (docs/model.md sections 2
/// and 10). The yaw moment takes Mz2 from the kinematics (an unknown solved
/// with eq. (4) in steady state, the algebraic loop's value in motion).
template <class T>
struct BodyForces {
  T X;  ///< longitudinal: Fx2 - Fy1 delta - rhoSCx u^2 / 2 [N]
  T Y;  ///< lateral: Fy1 + Fy2 [N]
  T N;  ///< yaw moment about G: Fy1 a1 - Fy2 a2 + Mz2 [N m]
};

template <class T, bool Quasi = false>
BodyForces<T> body_forces(const Model& model, const Kinematics<T>& k, const Forces<T>& f) {
  const Vehicle& v = model.vehicle();
  if constexpr (Quasi) {
    if (!model.exact_kinematics()) {  // section 15 with the linearised slips: the front wheels' own Fx (wheel axes)
      const T Fx1 = f.Fx11 + f.Fx12;
      const T Fy1 = f.Fy1();
      const T Fy2 = f.Fy2();
      return {T(Fx1 + f.Fx2() - Fy1 * k.delta - (v.body.drag_area / 2.0) * k.u2), T(Fy1 + Fy2 + Fx1 * k.delta),
              T((Fy1 + Fx1 * k.delta) * v.body.cg_to_front_axle - Fy2 * v.body.cg_to_rear_axle +
                (v.front_axle.track / 2.0) * (f.Fx12 - f.Fx11) + k.Mz2)};
    }
  }
  if (model.exact_kinematics()) {  // every wheel's body-axis force at its place (docs/model.md section 11)
    const T Fx1 = f.Fx11 + f.Fx12;
    return {T(f.Fx2() + Fx1 - (v.body.drag_area / 2.0) * k.u2), T(f.Fy1() + f.Fy2()),
            T(f.Fy1() * v.body.cg_to_front_axle - f.Fy2() * v.body.cg_to_rear_axle -
              (v.front_axle.track / 2.0) * (f.Fx11 - f.Fx12) + k.Mz2)};
  }
  const T Fy1 = f.Fy1();
  const T Fy2 = f.Fy2();
  return {T(f.Fx2() - Fy1 * k.delta - (v.body.drag_area / 2.0) * k.u2),  // eq. (2), first row
          T(Fy1 + Fy2),                                                   // eq. (2), second row
          T(Fy1 * v.body.cg_to_front_axle - Fy2 * v.body.cg_to_rear_axle + k.Mz2)};  // eq. (2), third row
}

/// The yaw moment of the rear longitudinal forces, eq. (4): (Fx22 - Fx21) t2 / 2 [N m].
template <class T>
T rear_yaw_moment(const Model& model, const Forces<T>& f) {
  return (f.Fx22 - f.Fx21) * (model.vehicle().rear_axle.track / 2.0);
}

/// Number of steady-state equations common to every differential.
inline constexpr int kEquilibriumEquations = 4;

/// The equilibrium (2) and the definition of Mz2 (4), scaled: forces by m g,
/// moments by m g l. F must hold at least kEquilibriumEquations entries.
template <class T, class Out, bool Quasi = false>
void equilibrium(const Model& model, const Kinematics<T>& k, const Forces<T>& f, Out& F) {
  const Vehicle& v = model.vehicle();
  const double m = v.body.mass;
  const double mg = m * v.gravity;
  const double mgl = mg * model.derived().l;
  const BodyForces<T> b = body_forces<T, Quasi>(model, k, f);
  // eq. (2), first row: -m u^2 beta rho = Fx2 - Fy1 delta - rhoSCx u^2 / 2 (u^2 rho = ay);
  // quasi-steady (section 15): m (ax - u^2 beta rho) = X
  if constexpr (Quasi) {
    F[0] = (b.X + m * k.ay * k.beta - m * k.ax) / mg;
  } else {
    F[0] = (b.X + m * k.ay * k.beta) / mg;
  }
  // eq. (2), second row: m u^2 rho = Fy1 + Fy2
  F[1] = (b.Y - m * k.ay) / mg;
  // eq. (2), third row: 0 = Fy1 a1 - Fy2 a2 + Mz2
  F[2] = b.N / mgl;
  // eq. (4): Mz2 = (Fx22 - Fx21) t2 / 2, solved together with the loads (16)
  F[3] = (k.Mz2 - rear_yaw_moment(model, f)) / mgl;
}

}  // namespace cornering::detail
