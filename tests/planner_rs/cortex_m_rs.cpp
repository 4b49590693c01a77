// Cortex-M4F compile of CcRsPlanner<float> (configure + plan): compiled by
// ZtrackCortexMCheck.cmake with -fno-exceptions -fno-rtti and inspected with nm (no heap, no
// exceptions, no software double).
#include "ztrack/planner/cc_reeds_shepp.hpp"

ztrack::planner::CcRsPlanner<float> g_planner;
ztrack::planner::CcPath<float, 16> g_path;

/// Plans one query in float; returns the path length (or -1).
float zt_rs_plan(float x_m, float y_m, float psi_rad) {
  if (g_planner.configure({0.2f, 0.05f}) != ztrack::Status::Ok) return -1.0f;
  g_path.clear();
  if (g_planner.plan({0.0f, 0.0f, 0.0f}, {x_m, y_m, psi_rad}, g_path) != ztrack::Status::Ok) return -1.0f;
  return g_path.length_m();
}
