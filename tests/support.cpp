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

}  // namespace

std::vector<double> residuals(const cornering::Model& model, const cornering::SteadyState& s) {
  return cornering::detail::with_differential(
      model.differential(), [&](auto policy) { return residuals_with<decltype(policy)>(model, s); });
}

double residual_norm(const cornering::Model& model, const cornering::SteadyState& s) {
  return cornering::detail::with_differential(
      model.differential(), [&](auto policy) { return residual_norm_with<decltype(policy)>(model, s); });
}

}  // namespace test
