// The map's equations and boundary curves of the quasi-steady model with the custom differential
// (map_policy.hpp, docs/model.md section 15).
#include "map/map_policy_impl.hpp"

namespace cornering::detail {
CORNERING_MAP_INSTANTIATE(QuasiSteady<CustomDifferential>);
}  // namespace cornering::detail
