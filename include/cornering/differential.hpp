// Differentials, MODEL.md section 3.
//
// A differential decides how many spin unknowns the rear axle has and what
// extra equations close the system. Each is a small policy type; a new one
// (a limited-slip differential, say) is one more struct like these, plus its
// case in the dispatch of the solver.
#pragma once

#include "cornering/steady_state.hpp"

namespace cornering {

/// Locked: one rear axle spin, xi21 = xi22 = xi; no extra equation.
struct LockedDifferential {
  static constexpr Differential kind = Differential::locked;
  static constexpr int spin_unknowns = 1;
  static constexpr int extra_equations = 0;

  template <class T, class Z>
  static void spins(const Z& z, T& xi21, T& xi22) {
    xi21 = z[0];
    xi22 = z[0];
  }
  template <class T, class Z>
  static void set_spins(const T& xi21, const T& /*xi22*/, Z& z) {
    z[0] = xi21;
  }
  template <class T, class Out>
  static void equations(const Model&, const Forces<T>&, Out&) {}
};

/// Open: each rear wheel spins freely; equal traction forces, Fx21 = Fx22.
struct OpenDifferential {
  static constexpr Differential kind = Differential::open;
  static constexpr int spin_unknowns = 2;
  static constexpr int extra_equations = 1;

  template <class T, class Z>
  static void spins(const Z& z, T& xi21, T& xi22) {
    xi21 = z[0];
    xi22 = z[1];
  }
  template <class T, class Z>
  static void set_spins(const T& xi21, const T& xi22, Z& z) {
    z[0] = xi21;
    z[1] = xi22;
  }
  /// Fx21 - Fx22 = 0, scaled by m g.
  template <class T, class Out>
  static void equations(const Model& model, const Forces<T>& f, Out& F) {
    const Vehicle& v = model.vehicle();
    F[0] = (f.Fx21 - f.Fx22) / (v.body.mass * v.gravity);
  }
};

}  // namespace cornering
