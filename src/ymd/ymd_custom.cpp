// The yaw moment diagram's lines with the custom differential (ymd_lines.hpp).
#include "ymd/ymd_lines_impl.hpp"

namespace cornering::detail {
CORNERING_YMD_INSTANTIATE(CustomDifferential);
}  // namespace cornering::detail
