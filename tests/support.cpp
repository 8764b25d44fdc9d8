// The compiled helpers of support.hpp.
#include "support.hpp"

namespace test {

namespace {

template <class Diff>
double residual_norm_with(const cornering::Model& model, const cornering::SteadyState& s) {
  const cornering::SteadyStateSystem<Diff> sys(model, s.manoeuvre, regime_of(model, s));
  const auto y = sys.pack(cornering::kinematics_of(s));
  typename cornering::SteadyStateSystem<Diff>::template Residual<double> F;
  if (!sys(y, F).ok()) return INFINITY;
  return F.cwiseAbs().maxCoeff();
}

template <class Diff>
std::vector<double> residuals_with(const cornering::Model& model, const cornering::SteadyState& s) {
  const cornering::SteadyStateSystem<Diff> sys(model, s.manoeuvre, regime_of(model, s));
  const auto y = sys.pack(cornering::kinematics_of(s));
  typename cornering::SteadyStateSystem<Diff>::template Residual<double> F;
  if (!sys(y, F).ok()) return {};
  return std::vector<double>(F.data(), F.data() + F.size());
}

template <class Base>
std::vector<double> quasi_residuals_with(const cornering::Model& model, const cornering::SteadyState& s, bool braking,
                                         int base_regime) {
  using Q = cornering::detail::QuasiSteady<Base>;
  const int regime = base_regime + (braking ? Base::regimes(model) : 0);
  const cornering::SteadyStateSystem<Q> sys(model, s.manoeuvre, regime);
  cornering::Kinematics<double> k = cornering::kinematics_of(s);
  const cornering::Vehicle& v = model.vehicle();
  k.ax = s.ax;
  k.kappa11 = s.kappa11;
  k.kappa12 = s.kappa12;
  k.tau = (s.T - s.Tb) / (v.body.mass * v.gravity * v.rear_axle.rolling_radius);
  const auto y = sys.pack(k);
  typename cornering::SteadyStateSystem<Q>::template Residual<double> F;
  if (!sys(y, F).ok()) return {};
  return std::vector<double>(F.data(), F.data() + F.size());
}

}  // namespace

std::vector<double> quasi_residuals(const cornering::Model& model, const cornering::SteadyState& s, bool braking) {
  return cornering::detail::with_differential(model.differential(), [&](auto policy) {
    return quasi_residuals_with<decltype(policy)>(model, s, braking, regime_of(model, s));
  });
}

std::vector<double> residuals(const cornering::Model& model, const cornering::SteadyState& s) {
  return cornering::detail::with_differential(
      model.differential(), [&](auto policy) { return residuals_with<decltype(policy)>(model, s); });
}

double residual_norm(const cornering::Model& model, const cornering::SteadyState& s) {
  return cornering::detail::with_differential(
      model.differential(), [&](auto policy) { return residual_norm_with<decltype(policy)>(model, s); });
}

}  // namespace test
