// The map's equations and boundary curves of the quasi-steady model with the limited-slip differential
// (map_policy.hpp, docs/model.md section 15).
#include "map/map_policy_impl.hpp"

namespace cornering::detail {
CORNERING_MAP_INSTANTIATE(QuasiSteady<LimitedSlipDifferential>);
}  // namespace cornering::detail
