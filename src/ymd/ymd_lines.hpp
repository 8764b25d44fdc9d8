// The yaw moment diagram's equations and grid lines for one differential
// policy (internal; ymd.hpp, docs/model.md section 15).
//
// The equations are the map's (InputSystem of system.hpp: N equations in
// w = (beta, delta, spins, Mz2 / (m g l), ay / g, u / 10)) with u held and
// the yaw row (row 2, eq. (2) third row) taken out as the output Cn: N - 1
// balanced equations. On a grid line one of beta, delta is held too, and
// the other one varies: the line's free unknowns
//     y = (the varying input, spins, Mz2 / (m g l), ay / g)   (N of them)
// solve N - 1 equations, a curve that the continuation core follows.
//
// The heavy members (the lines) are defined in ymd_lines_impl.hpp and
// compiled once per policy (ymd_<differential>.cpp).
#pragma once

#include "cornering/internal/drivetrain/differentials.hpp"
#include "cornering/internal/scalar.hpp"
#include "cornering/internal/steady_state/steady_state_report.hpp"
#include "cornering/internal/steady_state/system.hpp"
#include "cornering/ymd/ymd.hpp"
#include "steady_state/small_lu.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <string>
#include <vector>

namespace cornering::detail {

template <class Diff>
class YmdLines {
 public:
  using Input = InputSystem<Diff>;
  static constexpr int N = Input::N;  ///< equations of the map (the yaw row among them)
  static constexpr int W = Input::W;  ///< N + 2 unknowns of the map
  static constexpr int K = N;         ///< a line's free unknowns
  static constexpr int B = N - 1;     ///< balanced equations (all but yaw)
  static constexpr int kYaw = 2;      ///< the yaw row of F: Cn
  static constexpr int kSpin = Input::kDelta + 1;  ///< the first solved unknown in w
  using Vec = Eigen::Matrix<double, K, 1>;
  using WVec = Eigen::Matrix<double, W, 1>;
  using Res = Eigen::Matrix<double, N, 1>;
  using Jac = Eigen::Matrix<double, N, W>;
  using BVec = Eigen::Matrix<double, B, 1>;
  using BJac = Eigen::Matrix<double, B, K>;

  /// Which input a grid line varies.
  enum Varying { vary_beta = 0, vary_delta = 1 };

  YmdLines(const Model& model, const YmdOptions& options)
      : model_(model),
        options_(options),
        input_(model_, Diff::start_regime(model_)),
        g_(model_.vehicle().gravity),
        mgl_(model_.vehicle().body.mass * model_.vehicle().gravity * model_.derived().l) {}

  /// The nodes and trim points of constant-steer line j (ymd.hpp).
  void line(const YmdGrid& grid, std::size_t j, std::vector<YmdPoint>& nodes, std::vector<YmdPoint>& trim);
  /// The node at beta = delta = 0.
  YmdPoint straight(const YmdGrid& grid);

  // ---- The equations on a line (for the line's problem and observers) ----

  const Model& model() const { return model_; }
  const YmdOptions& options() const { return options_; }
  double tolerance() const { return options_.solver.residual_tolerance; }
  int regime() const { return input_.regime(); }
  void set_regime(int r) {
    input_.set_regime(r);
    cached_ = false;
  }
  /// The line: the input it varies, the other one's value, the speed.
  void set_line(Varying varying, double held, double u) {
    varying_ = varying;
    held_ = held;
    u_ = u;
    cached_ = false;
  }
  Varying varying() const { return varying_; }
  double speed() const { return u_; }

  /// w at a line's free unknowns y.
  WVec full(const Vec& y) const {
    WVec w;
    w[varying_] = y[0];
    w[1 - varying_] = held_;
    w.template segment<K - 1>(kSpin) = y.template tail<K - 1>();
    w[Input::kSpeed] = u_ / Input::speed_scale;
    return w;
  }

  /// F and its exact Jacobian at w (the last evaluation is kept).
  Feasibility evaluate(const WVec& w, Res& F, Jac& J) const {
    if (!(cached_ && w == cached_w_)) {
      using AD = Dual<W>;
      typename Input::template Point<AD> wa;
      for (int i = 0; i < W; ++i) wa[i] = AD(w[i], W, i);
      typename Input::template Residual<AD> Fa;
      cached_feasibility_ = input_(wa, Fa);
      if (cached_feasibility_.ok()) {
        for (int i = 0; i < N; ++i) {
          cached_F_[i] = Fa[i].value();
          cached_J_.row(i) = Fa[i].derivatives().transpose();
        }
        if (!cached_F_.allFinite() || !cached_J_.allFinite()) cached_feasibility_ = {Feasibility::Code::non_finite, 0};
      }
      cached_w_ = w;
      cached_ = true;
    }
    F = cached_F_;
    J = cached_J_;
    return cached_feasibility_;
  }

  /// The balanced rows of F and of its Jacobian in a line's free unknowns.
  void balanced(const Res& F, const Jac& J, BVec& G, BJac& A) const {
    int r = 0;
    for (int i = 0; i < N; ++i) {
      if (i == kYaw) continue;
      G[r] = F[i];
      A(r, 0) = J(i, varying_);
      A.row(r).template tail<K - 1>() = J.row(i).template segment<K - 1>(kSpin);
      ++r;
    }
  }

  /// Cn and its gradient in a line's free unknowns at y (empty grad on failure).
  Feasibility yaw(const Vec& y, double& Cn, Vec& grad) const {
    Res F;
    Jac J;
    const Feasibility f = evaluate(full(y), F, J);
    if (!f.ok()) return f;
    Cn = F[kYaw];
    grad[0] = J(kYaw, varying_);
    grad.template tail<K - 1>() = J.row(kYaw).template segment<K - 1>(kSpin).transpose();
    return f;
  }

  /// The differential's switch function at y (>= 0 while the regime holds;
  /// 1 for a differential with one law).
  double switch_at(const Vec& y) const {
    if constexpr (Diff::switches) {
      if (Diff::regimes(model_) == 1) return 1.0;
      const WVec w = full(y);
      Forces<double> f{};
      typename Input::template Residual<double> F;
      if (!input_(w, F, &f).ok()) return 1.0;
      return Diff::switch_function(model_, input_.regime(), input_.unpack(w), f);
    }
    (void)y;
    return 1.0;
  }

  /// The regime past a switch at y.
  int regime_after(const Vec& y) const {
    if constexpr (Diff::switches) {
      const WVec w = full(y);
      Forces<double> f{};
      typename Input::template Residual<double> F;
      input_(w, F, &f);
      return Diff::regime_after(model_, input_.regime(), input_.unpack(w), f);
    }
    (void)y;
    return input_.regime();
  }

  /// Why y is outside the model's range (a rear spin), or empty.
  std::string outside(const Vec& y) const;

  /// The row of a diagram at a solved y: the state, N, Cn and the exact
  /// derivatives dN/dbeta and dN/ddelta.
  YmdPoint point_at(const Vec& y, YmdPointKind kind) const;

 private:
  Model model_;
  YmdOptions options_;
  Input input_;
  double g_, mgl_;
  Varying varying_ = vary_beta;
  double held_ = 0.0;
  double u_ = 20.0;
  // The last evaluation.
  mutable bool cached_ = false;
  mutable WVec cached_w_;
  mutable Res cached_F_;
  mutable Jac cached_J_;
  mutable Feasibility cached_feasibility_;
  // The line of zero sideslip at the grid's steer angles (computed once per grid).
  struct SpinePoint {
    YmdStatus status = YmdStatus::not_converged;
    Vec y = Vec::Zero();  ///< (delta, spins, Mz2 / (m g l), ay / g) there
    int regime = 0;
    std::string message;
  };
  std::vector<SpinePoint> spine_;
  std::vector<double> spine_delta_;
  double spine_speed_ = NAN;
  void spine(const YmdGrid& grid);
  /// Straight running at the grid's speed (beta = delta = ay = 0): the
  /// free unknowns on the line of zero sideslip, from free rolling.
  bool straight_start(double u, Vec& y, std::string& why);
};

}  // namespace cornering::detail
