// The quasi-steady model under traction and braking, docs/model.md section
// 15 (internal): any differential policy D with the longitudinal acceleration
// ax, the front wheels' longitudinal slips, and the drive and braking regimes.
//
// Unknowns: D's spins, then kappa11, kappa12 (the front slips) and
// tau = (T - Tb) / (m g R2), the torque demand; three more equations:
//   drive (tau >= 0):  T = tau m g R2 through D; Fx2 R2 = T;
//                      the fronts roll freely: kappa11 = kappa12 = 0
//   braking (tau <= 0): T = 0, Tb = -tau m g R2 shared by the brake balance phi:
//                      Fx2 R2 = -(1 - phi) Tb;  each front Fx1j R1 = -phi Tb / 2
// and D's own equations on the drive side of the rear axle: the brake torque
// is the same on both rear wheels, so Td = (Fx21 - Fx22) R2 is unchanged and
// the drive torque T is Fx2 R2 + (1 - phi) Tb (0 under braking: a
// limited-slip clutch keeps its preload alone). A regime is D's regime plus
// D::regimes() times braking (0 or 1); the switch between drive and braking is
// located where tau = 0 (T = Tb = 0, continuous), like a clutch's.
#pragma once

#include "cornering/internal/drivetrain/differential_policy.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>

namespace cornering::detail {

template <class D>
struct QuasiSteady {
  using Base = D;
  static constexpr Differential kind = D::kind;
  static constexpr bool quasi = true;
  static constexpr int kBaseSpins = D::spin_unknowns;
  static constexpr int spin_unknowns = D::spin_unknowns + 3;
  static constexpr int extra_equations = D::extra_equations + 3;
  static constexpr bool switches = true;

  static int base_regimes(const Model& model) { return D::regimes(model); }
  static int regimes(const Model& model) { return 2 * D::regimes(model); }
  static int base_regime(const Model& model, int regime) { return regime % D::regimes(model); }
  static bool braking(const Model& model, int regime) { return regime >= D::regimes(model); }

  template <class T, class Z>
  static void spins(const Z& z, T& xi21, T& xi22) {
    D::spins(z.template head<kBaseSpins>(), xi21, xi22);
  }
  template <class T, class Z>
  static void set_spins(const T& xi21, const T& xi22, Z& z) {
    auto head = z.template head<kBaseSpins>();
    D::set_spins(xi21, xi22, head);
  }
  /// The front slips and the torque demand from the unknowns, into k.
  template <class T, class Z>
  static void unpack_longitudinal(const Z& z, Kinematics<T>& k) {
    k.kappa11 = z[kBaseSpins];
    k.kappa12 = z[kBaseSpins + 1];
    k.tau = z[kBaseSpins + 2];
  }
  template <class Z>
  static void pack_longitudinal(const Kinematics<double>& k, Z& z) {
    z[kBaseSpins] = k.kappa11;
    z[kBaseSpins + 1] = k.kappa12;
    z[kBaseSpins + 2] = k.tau;
  }

  /// The brake balance phi (0 for a vehicle without brakes: it never brakes).
  static double front_share(const Model& model) {
    return model.vehicle().has_brakes ? model.vehicle().brakes.front_share : 0.0;
  }

  /// The forces on the drive side of the rear axle (what the differential
  /// sees): each rear wheel's force with its brake part (-(1 - phi) Tb / 2 R2)
  /// taken out. The same forces in the drive regime.
  template <class T>
  static Forces<T> drive_side(const Model& model, int regime, const Kinematics<T>& k, const Forces<T>& f) {
    if (!braking(model, regime)) return f;
    Forces<T> d = f;
    // (1 - phi) Tb / (2 R2) = -(1 - phi) tau m g / 2
    const Vehicle& v = model.vehicle();
    const T brake = (-(1.0 - front_share(model)) * v.body.mass * v.gravity / 2.0) * k.tau;
    d.Fx21 = f.Fx21 + brake;
    d.Fx22 = f.Fx22 + brake;
    return d;
  }

  /// A front wheel's longitudinal force in its own axes (with the exact
  /// slips the stored forces are the body-axis ones, turned by delta).
  template <class T>
  static T front_wheel_force(const Model& model, const Kinematics<T>& k, const T& fx, const T& fy) {
    if (!model.exact_kinematics()) return fx;
    return fx * cos(k.delta) + fy * sin(k.delta);
  }

  /// D's equations on the drive side, then the torque demand's and the front wheels'.
  template <class T, class Out>
  static void equations(const Model& model, int regime, const Kinematics<T>& k, const Forces<T>& f, Out& F) {
    const int base = base_regime(model, regime);
    auto own = F.template head<D::extra_equations>();
    if constexpr (D::extra_equations > 0) D::equations(model, base, k, drive_side(model, regime, k, f), own);
    const Vehicle& v = model.vehicle();
    const double mg = v.body.mass * v.gravity;
    constexpr int e = D::extra_equations;
    if (!braking(model, regime)) {
      F[e] = f.Fx2() / mg - k.tau;  // Fx2 R2 = T = tau m g R2
      F[e + 1] = k.kappa11;         // the fronts roll freely
      F[e + 2] = k.kappa12;
      return;
    }
    const double phi = front_share(model);
    const double R1 = v.front_axle.rolling_radius, R2 = v.rear_axle.rolling_radius;
    F[e] = f.Fx2() / mg - (1.0 - phi) * k.tau;  // Fx2 R2 = -(1 - phi) Tb, Tb = -tau m g R2
    // Fx1j R1 = -phi Tb / 2 = phi tau m g R2 / 2
    F[e + 1] = front_wheel_force(model, k, f.Fx11, f.Fy11) / mg - (phi * R2 / (2.0 * R1)) * k.tau;
    F[e + 2] = front_wheel_force(model, k, f.Fx12, f.Fy12) / mg - (phi * R2 / (2.0 * R1)) * k.tau;
  }

  /// >= 0 while the regime holds: D's switch function on the drive side and
  /// the sign of the torque demand (tau >= 0 driving, <= 0 braking); a
  /// vehicle without [brakes] never brakes (its states needing it are infeasible).
  static double switch_function(const Model& model, int regime, const Kinematics<double>& k,
                                const Forces<double>& f) {
    const double base = D::switch_function(model, base_regime(model, regime), k, drive_side(model, regime, k, f));
    if (!model.vehicle().has_brakes) return base;
    return std::min(base, braking(model, regime) ? -k.tau : k.tau);
  }

  /// The regime past a switch: the torque demand's sign changed (drive <->
  /// braking) or D's law did.
  static int regime_after(const Model& model, int regime, const Kinematics<double>& k, const Forces<double>& f) {
    const int n = D::regimes(model);
    const int base = base_regime(model, regime);
    const bool brakes = braking(model, regime);
    const double base_switch = D::switch_function(model, base, k, drive_side(model, regime, k, f));
    if (model.vehicle().has_brakes && std::abs(k.tau) <= std::abs(base_switch)) return brakes ? base : base + n;
    return D::regime_after(model, base, k, drive_side(model, regime, k, f)) + (brakes ? n : 0);
  }

  static int start_regime(const Model& model) { return D::start_regime(model); }

  /// The `point` label of the switch from `before` into `after`.
  static std::string_view event_name(const Model& model, int before, int after) {
    if (braking(model, before) != braking(model, after)) return braking(model, after) ? "brake" : "drive";
    return D::event_name(model, base_regime(model, after));
  }
  static std::string_view event_name(const Model& model, int after) {
    return D::event_name(model, base_regime(model, after));
  }

  static ClutchState clutch(const Model& model, int regime) { return D::clutch(model, base_regime(model, regime)); }
};

/// Whether a policy is a quasi-steady one (QuasiSteady<D>).
template <class P, class = void>
struct is_quasi : std::false_type {};
template <class P>
struct is_quasi<P, std::void_t<decltype(P::quasi)>> : std::bool_constant<P::quasi> {};
template <class P>
inline constexpr bool is_quasi_v = is_quasi<P>::value;

}  // namespace cornering::detail
