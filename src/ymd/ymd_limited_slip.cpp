// The yaw moment diagram's lines with the limited-slip differential (ymd_lines.hpp).
#include "ymd/ymd_lines_impl.hpp"

namespace cornering::detail {
CORNERING_YMD_INSTANTIATE(LimitedSlipDifferential);
}  // namespace cornering::detail
