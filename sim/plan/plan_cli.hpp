// ztrack-plan: the host command-line front end of the CC-Dubins and CC-Reeds-Shepp planners
// and the time-indexed CC trajectory. Split from main() so the parsing can be reasoned
// about on its own; the planning functions return an error message instead of exiting.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ztrack/math/pose.hpp"

namespace ztrack_plan {

/// Segment capacity of the path behind one invocation (CSC / CCC legs use at most 9).
constexpr std::size_t kPathCapacity = 1024;
/// Refuse --sample requests that would print more than this many samples.
constexpr std::size_t kMaxSamples = 2000000;

/// Which planner plans the legs (--planner; cc_dubins is the default).
enum class PlannerKind { CcDubins, CcReedsShepp };

struct PlanRequest {
  PlannerKind planner{PlannerKind::CcDubins};
  double kappa_max_per_m{0};
  double sigma_max_per_m2{0};
  double speed_m_s{1};
  std::optional<double> sample_dt_s;
  std::vector<ztrack::Pose2<double>> waypoints;
};

/// What the command line asks for: batch mode, or one plan.
struct PlanCommand {
  bool batch{false};  ///< batch mode; request.planner applies to every line
  PlanRequest request;
};

/// Parses the command line (argv[0] the program) through CLI11 (ztrack_cli): -1 to go
/// on with `cmd`, else the exit status (0 after --help, 2 after a message naming the
/// bad argument on stderr).
int parse_plan_command_line(int argc, const char* const* argv, PlanCommand& cmd);

/// Plans the legs and builds the JSON result; on error returns false and fills `error`.
bool run_plan(const PlanRequest& req, nlohmann::json& out, std::string& error);

/// One line of batch input "x0 y0 th0 x1 y1 th1 kappa_max sigma_max" -> one JSON object
/// (the plan, or {"error": "..."} naming the field or the reason).
nlohmann::json run_batch_line(const std::string& line, PlannerKind planner = PlannerKind::CcDubins);

}  // namespace ztrack_plan
