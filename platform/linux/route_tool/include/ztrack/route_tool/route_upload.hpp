// The planner's side of one route upload on SocketCAN: listen to ROUTE_STATUS, send the
// message over the kernel's ISO-TP, pick the ECU's answer to it (AnswerPicker) and map it
// to ztrack-route's exit status. Host code, Linux only (CAN_RAW + CAN_ISOTP sockets).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ztrack/route_tool/isotp_sender.hpp"
#include "ztrack/route_tool/route_status.hpp"

namespace ztrack {
namespace route_tool {

struct UploadOptions {
  std::string interface{"vcan0"};
  std::int64_t timeout_us{2000000};        ///< wait this long for the answer after the transfer
  std::int64_t grace_us{250000};           ///< AnswerPicker's grace for a status equal to the baseline
  std::int64_t baseline_wait_us{150000};   ///< listen this long (or to the first status) before sending
  KernelIsoTpSender::Options isotp{};
  bool send{true};                         ///< false: send nothing, only wait for the answer (raw-frame tests)
};

struct UploadOutcome {
  int exit_code{0};
  bool answered{false};
  RouteStatus answer{};       ///< valid if answered
  bool has_last{false};
  RouteStatus last{};         ///< the last status seen at all (if any)
  double transfer_ms{0.0};    ///< duration of the ISO-TP transfer
  double answer_ms{0.0};      ///< from the end of the transfer to the answer
  std::string error;          ///< local failure (transport, interface), "" if none
};

/// Uploads msg (route id route_id) and waits for its answer; the outcome carries the exit
/// status (exit_code.hpp). Cost: baseline_wait + transfer + up to timeout of wall time.
UploadOutcome upload_and_wait(const std::vector<std::uint8_t>& msg, std::uint16_t route_id, const UploadOptions& o);

/// One line "result=NAME code=N route_id=... active_route_id=... progress_pct=... exit=N ..." of an outcome.
std::string format_outcome(const UploadOutcome& u, std::uint16_t route_id);

}  // namespace route_tool
}  // namespace ztrack
