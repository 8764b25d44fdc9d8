// The yaw moment diagram's lines with the locked differential (ymd_lines.hpp).
#include "ymd/ymd_lines_impl.hpp"

namespace cornering::detail {
CORNERING_YMD_INSTANTIATE(LockedDifferential);
}  // namespace cornering::detail
