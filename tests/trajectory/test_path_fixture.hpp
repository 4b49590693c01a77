// Test support: a hand-built CC path (line, clothoid in, arc, clothoid out, line,
// right-hand clothoid pair) whose joints are chained with the planner's closed-form
// end poses, so every segment type and both turn directions are covered.
#pragma once

#include <cstddef>

#include "ztrack/planner/segment.hpp"
#include "ztrack/planner/segment_eval.hpp"

namespace ztrack_test {

template <class S, std::size_t N>
void append_segment(ztrack::planner::CcPath<S, N>& path, ztrack::planner::SegmentType type, S length_m,
                    S kappa_start_per_m, S sigma_per_m2) {
  ztrack::planner::Segment<S> seg;
  seg.type = type;
  if (path.empty()) {
    seg.start = ztrack::Pose2<S>{S(1), S(-2), S(0.3)};
  } else {
    seg.start = ztrack::planner::end_pose(path[path.size() - 1]);
  }
  seg.length_m = length_m;
  seg.kappa_start_per_m = kappa_start_per_m;
  seg.sigma_per_m2 = sigma_per_m2;
  (void)path.push(seg);
}

/// Kappa_max 0.2 1/m, sigma 0.05 1/m^2: clothoids of 4 m. Total length 62 m.
template <class S, std::size_t N>
ztrack::planner::CcPath<S, N> make_test_path() {
  using ztrack::planner::SegmentType;
  ztrack::planner::CcPath<S, N> p;
  append_segment<S, N>(p, SegmentType::Line, S(10), S(0), S(0));
  append_segment<S, N>(p, SegmentType::Clothoid, S(4), S(0), S(0.05));
  append_segment<S, N>(p, SegmentType::Arc, S(6), S(0.2), S(0));
  append_segment<S, N>(p, SegmentType::Clothoid, S(4), S(0.2), S(-0.05));
  append_segment<S, N>(p, SegmentType::Line, S(20), S(0), S(0));
  append_segment<S, N>(p, SegmentType::Clothoid, S(4), S(0), S(-0.05));
  append_segment<S, N>(p, SegmentType::Clothoid, S(4), S(-0.2), S(0.05));
  append_segment<S, N>(p, SegmentType::Line, S(10), S(0), S(0));
  return p;
}

}  // namespace ztrack_test
