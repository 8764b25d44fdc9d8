// The map's equations (internal): the steady-state equations with both
// inputs a driver sets free, N equations in w = (z, ay / g, u / 10) (N + 2
// unknowns, InputSystem of system.hpp), evaluated with the exact (AD)
// Jacobian. The slopes of the handling surface are null vectors of that
// Jacobian bordered by the row of what a manoeuvre holds; the boundary
// curves (boundary_problem.hpp) add one test function.
#pragma once

#include "cornering/internal/drivetrain/differentials.hpp"
#include "cornering/internal/steady_state/system.hpp"
#include "cornering/map/map.hpp"
#include "steady_state/engine.hpp"
#include "steady_state/small_lu.hpp"
#include "steady_state/solver_detail.hpp"

#include <cmath>
#include <optional>

namespace cornering::detail {

/// The plane's inputs at a steady state.
inline std::pair<double, double> inputs_of(MapPlane plane, const SteadyState& s) {
  switch (plane) {
    case MapPlane::steer_speed: return {s.delta, s.u};
    case MapPlane::radius_speed: return {1.0 / s.rho, s.u};
    case MapPlane::ay_speed: return {s.ay, s.u};
    case MapPlane::ay_radius: return {s.ay, 1.0 / s.rho};
  }
  return {NAN, NAN};
}

/// The map's equations F(w) = 0 in w = (z, lambda, u / 10) for one
/// differential policy: their residual and exact Jacobian, the state a row
/// reports at w, the slopes of the handling surface, the switch function of
/// the differential's regime.
template <class Diff>
class MapEquations {
 public:
  using Input = InputSystem<Diff>;
  static constexpr int N = Input::N;
  static constexpr int W = Input::W;
  static constexpr int kDelta = Input::kDelta;
  static constexpr int kLambda = Input::kLambda;
  static constexpr int kSpeed = Input::kSpeed;
  using WVec = Eigen::Matrix<double, W, 1>;
  using Res = Eigen::Matrix<double, N, 1>;
  using Jac = Eigen::Matrix<double, N, W>;
  using Square = Eigen::Matrix<double, W, W>;
  using EngineT = Engine<Diff>;

  MapEquations(const Model& model, const MapOptions& options)
      : model_(model),
        options_(options),
        input_(model_, Diff::start_regime(model_), options.ax),
        engine_(model_, Manoeuvre::constant_speed(20.0, options.ax), options.continuation.solver),
        g_(model_.vehicle().gravity),
        l_(model_.derived().l) {}

  /// F and its exact Jacobian at w; the physical limit met, if any.
  Feasibility evaluate(const WVec& w, Res& F, Jac& J) const {
    using AD = Dual<W>;
    typename Input::template Point<AD> wa;
    for (int i = 0; i < W; ++i) wa[i] = AD(w[i], W, i);
    typename Input::template Residual<AD> Fa;
    const Feasibility feasible = input_(wa, Fa);
    if (!feasible.ok()) return feasible;
    for (int i = 0; i < N; ++i) {
      F[i] = Fa[i].value();
      J.row(i) = Fa[i].derivatives().transpose();
    }
    if (!F.allFinite() || !J.allFinite()) return {Feasibility::Code::non_finite, 0};
    return {};
  }

  /// w of a reported state, and the regime of the differential that holds
  /// there (the one of the state's clutch whose residual vanishes).
  WVec point_of(const SteadyState& s) {
    Kinematics<double> k{s.u * s.u, s.ay, s.beta, s.rho, s.delta, s.xi21, s.xi22, s.Mz2};
    const WVec w = input_.pack(k);
    if (Diff::regimes(model_) == 1) return w;  // one law: nothing to choose
    int best = Diff::start_regime(model_);
    double best_norm = INFINITY;
    for (int r = 0; r < Diff::regimes(model_); ++r) {
      if (Diff::clutch(model_, r) != s.clutch) continue;
      if constexpr (is_quasi_v<Diff>) {  // and the state's drive or brake regime
        if (Diff::braking(model_, r) != (s.regime == LongitudinalRegime::brake)) continue;
      }
      input_.set_regime(r);
      Res F;
      Jac J;
      if (!evaluate(w, F, J).ok()) continue;
      const double n = F.cwiseAbs().maxCoeff();
      if (n < best_norm) {
        best_norm = n;
        best = r;
      }
    }
    input_.set_regime(best);
    return w;
  }

  /// The state at w, as every CSV row reports it (with its stability).
  std::optional<SteadyState> state_at(const WVec& w) {
    const double u = Input::speed_scale * w[kSpeed];
    if (!(u > 0.0)) return std::nullopt;
    engine_.set_manoeuvre(Manoeuvre::constant_speed(u, options_.ax));
    engine_.set_regime(input_.regime());
    if (!engine_.evaluate(w.template head<N + 1>()).ok()) return std::nullopt;
    return state_at_cache(engine_);
  }

  /// The slopes of the handling surface at w (a solved point).
  SurfaceSlopes slopes(const WVec& w) const {
    SurfaceSlopes out;
    Res F;
    Jac J;
    if (!evaluate(w, F, J).ok()) return out;
    const double u = Input::speed_scale * w[kSpeed];
    const double ay = g_ * w[kLambda];
    // The rates along a tangent t of w: ay' = g t_lambda, u' = 10 t_u,
    // rho' = ay' / u^2 - 2 ay u' / u^3, H' = delta' - l rho'.
    struct Rates {
      double ay, u, rho, H;
    };
    auto rates = [&](const WVec& t) {
      Rates r;
      r.ay = g_ * t[kLambda];
      r.u = Input::speed_scale * t[kSpeed];
      r.rho = r.ay / (u * u) - 2.0 * ay * r.u / (u * u * u);
      r.H = t[kDelta] - l_ * r.rho;
      return r;
    };
    // The null vector of [J; c^T], normalised by its component `unit`.
    auto tangent = [&](const WVec& c, int unit, WVec& t) {
      Square A;
      A.template topRows<N>() = J;
      A.row(N) = c.transpose();
      A.row(N + 1) = WVec::Unit(unit).transpose();
      SmallLU<W> lu;
      if (!lu.compute(A)) return false;
      t = lu.solve(WVec::Unit(N + 1));
      return t.allFinite();
    };
    auto finite_or_nan = [](double x) { return std::isfinite(x) ? x : NAN; };
    WVec t;
    if (tangent(WVec::Unit(kSpeed), kLambda, t)) {  // constant speed
      const Rates r = rates(t);
      out.K_speed = finite_or_nan(r.H / r.ay);  // eq. (34)
    }
    if (tangent(WVec::Unit(kDelta), kLambda, t)) {  // constant steer
      const Rates r = rates(t);
      out.K_steer = finite_or_nan(r.H / r.ay);
    }
    WVec rho_row = WVec::Zero();  // the gradient of rho = g lambda / u^2
    rho_row[kLambda] = g_ / (u * u);
    rho_row[kSpeed] = -2.0 * ay * Input::speed_scale / (u * u * u);
    if (tangent(rho_row, kLambda, t)) {  // constant radius
      const Rates r = rates(t);
      out.K_radius = finite_or_nan(r.H / r.ay);
    }
    if (tangent(WVec::Unit(kLambda), kSpeed, t)) {  // constant ay: u and rho change
      const Rates r = rates(t);
      out.dH_du = finite_or_nan(r.H / r.u);
      if (r.rho != 0.0) out.dH_drho = finite_or_nan(r.H / r.rho);
    }
    return out;
  }

  /// The switch function of the differential's regime at w (1 for a
  /// differential with one law): >= 0 where the regime holds.
  double switch_at(const WVec& w) {
    if constexpr (Diff::switches) {
      if (Diff::regimes(model_) == 1 || !state_at(w)) return 1.0;
      return Diff::switch_function(model_, input_.regime(), engine_.system().unpack(engine_.cached_point()),
                                   engine_.forces());
    }
    (void)w;
    return 1.0;
  }

  /// The sign of det(dF/dz) (0 if singular): constant along the principal
  /// branch up to its limit.
  static int det_sign(const Jac& J) {
    SmallLU<N> lu;
    if (!lu.compute(J.template leftCols<N>())) return 0;
    const double d = lu.determinant();
    return d > 0.0 ? 1 : (d < 0.0 ? -1 : 0);
  }

  const Model& model() const { return model_; }
  const MapOptions& options() const { return options_; }
  double g() const { return g_; }

 private:
  Model model_;
  MapOptions options_;
  Input input_;
  EngineT engine_;
  double g_, l_;
};

}  // namespace cornering::detail
