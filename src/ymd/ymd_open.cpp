// The yaw moment diagram's lines with the open differential (ymd_lines.hpp).
#include "ymd/ymd_lines_impl.hpp"

namespace cornering::detail {
CORNERING_YMD_INSTANTIATE(OpenDifferential);
}  // namespace cornering::detail
