#include "cornering/stability.hpp"

namespace cornering {

StabilityVerdict lateral_stability(const Model& model, const Kinematics<double>& k) {
  return model.differential() == Differential::locked ? detail::lateral_stability<LockedDifferential>(model, k)
                                                      : detail::lateral_stability<OpenDifferential>(model, k);
}

}  // namespace cornering
