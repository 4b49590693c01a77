// A planned CC path as a constant table of raw Q31.32 values: the planning side (the host, in
// double) plans once and quantises every field to Fixed; the Cortex-M3 image links the table
// (no planner on the target). Generated tables: tools/gen_path_table.cpp (drift-tested).
#pragma once

#include <cstddef>
#include <cstdint>

namespace ztrack_fw_m3 {

/// One segment of a planned path (planner::Segment<Fixed> as raw integers).
struct PathTableRow {
  std::uint8_t type;        ///< planner::SegmentType (0 line, 1 arc, 2 clothoid)
  std::int8_t direction;    ///< +1 forward, -1 reverse
  std::int64_t x_raw;       ///< start x, Q31.32 m
  std::int64_t y_raw;       ///< start y, Q31.32 m
  std::int64_t psi_raw;     ///< start heading, Q31.32 rad
  std::int64_t length_raw;  ///< arc length, Q31.32 m
  std::int64_t kappa_raw;   ///< curvature at the start, Q31.32 1/m
  std::int64_t sigma_raw;   ///< sharpness, Q31.32 1/m^2
};

}  // namespace ztrack_fw_m3
