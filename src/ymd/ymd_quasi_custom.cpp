// The yaw moment diagram's lines of the quasi-steady model (the full pitch balance) with the custom
// differential (ymd_lines.hpp, docs/model.md section 15).
#include "ymd/ymd_lines_impl.hpp"

namespace cornering::detail {
CORNERING_YMD_INSTANTIATE(QuasiSteady<CustomDifferential>);
}  // namespace cornering::detail
