// ROUTE_STATUS (0x212) as the planner reads it (docs/protocol.md "ROUTE_STATUS"; layout from the DBC
// through the generated tables): decoding
// with the E2E checks of every frame (CRC-8, length), and the choice of THE answer to the
// route just sent among the periodic repetitions of older answers. Pure functions with
// explicit time (microseconds); host code.
#pragma once

#include <cstdint>

#include "ztrack/can/frame.hpp"
#include "ztrack/route/route_result.hpp"

namespace ztrack {
namespace route_tool {

constexpr std::uint32_t kRouteRequestId = 0x6A0;      ///< ROUTE_REQUEST: ISO-TP from the planner (SecOC Data ID)
constexpr std::uint32_t kRouteFlowControlId = 0x6A8;  ///< ROUTE_FLOW_CONTROL: the ECU's ISO-TP flow control
constexpr std::uint32_t kRouteStatusId = 0x212;       ///< ROUTE_STATUS

/// One decoded ROUTE_STATUS frame.
struct RouteStatus {
  std::uint8_t result_code{0};     ///< ROUTE_RESULT raw (route::RouteResult value if < kRouteResultCount)
  std::uint16_t route_id{0};       ///< ROUTE_ID: the message answered (0 unreadable)
  std::uint16_t active_route_id{0};///< ACTIVE_ROUTE_ID (0 none)
  std::uint8_t progress_raw{0};    ///< ROUTE_PROGRESS raw, 0.5 % per count
  std::uint8_t counter{0};         ///< alive counter
  std::int64_t t_us{0};            ///< receive time
  /// Progress along the active route in percent.
  double progress_pct() const { return 0.5 * progress_raw; }
  /// The result's DBC name ("UNKNOWN" beyond the table).
  const char* result_name() const;
};

/// Decodes f as ROUTE_STATUS: false if it is not one (id, extended, length != 8) or its CRC-8 fails. O(1).
bool decode_route_status(const can::Frame& f, RouteStatus& out);

/// Encodes s (and its alive counter) as a sealed ROUTE_STATUS frame (test peers, tests). O(1).
can::Frame encode_route_status(const RouteStatus& s);

/// Picks the answer to one route message out of the status stream. The ECU answers at once
/// and repeats the last answer every 100 ms, so a status seen after the upload may still be
/// the previous message's: one equal (result, route id, active route id) to the last status
/// before the upload is taken only after `grace_us` (two periods and a step); one that differs is taken at once.
/// A status for route id 0 (the ECU could not read the id: a failed reception) answers too.
class AnswerPicker {
 public:
  AnswerPicker(std::uint16_t route_id, std::int64_t grace_us) : route_id_(route_id), grace_us_(grace_us) {}
  /// A status received before the upload ended (the baseline: the last one counts).
  void before(const RouteStatus& s);
  /// The upload ended at t_us: statuses from now on are candidates.
  void sent(std::int64_t t_us) { sent_us_ = t_us; started_ = true; }
  /// True if s (received after sent()) is the answer to route_id.
  bool is_answer(const RouteStatus& s) const;
  bool has_baseline() const { return has_baseline_; }
  const RouteStatus& baseline() const { return baseline_; }

 private:
  std::uint16_t route_id_;
  std::int64_t grace_us_;
  std::int64_t sent_us_{0};
  bool started_{false};
  bool has_baseline_{false};
  RouteStatus baseline_{};
};

}  // namespace route_tool
}  // namespace ztrack
