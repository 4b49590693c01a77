// The planner's side of one route upload on SocketCAN: listen to ROUTE_STATUS, send the
// message over the kernel's ISO-TP, pick the ECU's answer to it (AnswerPicker) and map it
// to ztrack-route's exit status. Host code, Linux only (CAN_RAW + CAN_ISOTP sockets).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ztrack/route_tool/isotp_sender.hpp"
#include "ztrack/route_tool/route_status.hpp"

namespace ztrack {
namespace platform {
class SocketCanBus;
}  // namespace platform
namespace route_tool {

struct UploadOptions {
  std::string interface{"vcan0"};
  std::int64_t timeout_us{2000000};        ///< wait this long for the answer after the transfer
  std::int64_t grace_us{250000};           ///< AnswerPicker's grace for a status equal to the baseline
  std::int64_t baseline_wait_us{150000};   ///< listen this long (or to the first status) before sending
  std::int64_t failed_settle_us{300000};   ///< after a failed transfer, wait this long for the receiver's answer
  KernelIsoTpSender::Options isotp{};
  bool send{true};                         ///< false: send nothing, only wait for the answer (raw-frame tests)
};

struct UploadOutcome {
  int exit_code{0};
  bool answered{false};
  RouteStatus answer{};       ///< valid if answered
  bool has_last{false};
  RouteStatus last{};         ///< the last status seen at all (if any)
  bool has_after_failure{false};
  RouteStatus after_failure{};  ///< after a failed transfer: the receiver's answer to the abandoned reception
  double transfer_ms{0.0};    ///< duration of the ISO-TP transfer
  double answer_ms{0.0};      ///< from the end of the transfer to the answer
  std::string error;          ///< local failure (transport, interface), "" if none
};

/// One planner connection for several uploads (ztrack-route --repeat): the ROUTE_STATUS socket
/// and the ISO-TP sender stay open, and the last status seen is the next upload's baseline
/// (only the first upload listens up to baseline_wait_us for one).
class UploadSession {
 public:
  UploadSession();
  ~UploadSession();
  UploadSession(const UploadSession&) = delete;
  UploadSession& operator=(const UploadSession&) = delete;
  /// Opens the status socket (and the ISO-TP sender if o.send); false with a message otherwise.
  bool open(const UploadOptions& o, std::string& error);
  /// Uploads msg (route id route_id) and waits for its answer (see upload_and_wait).
  UploadOutcome upload(const std::vector<std::uint8_t>& msg, std::uint16_t route_id);

 private:
  void drain();
  void drain_until_differs(const AnswerPicker& picker, UploadOutcome& u);
  UploadOptions o_{};
  std::unique_ptr<platform::SocketCanBus> bus_;
  std::unique_ptr<KernelIsoTpSender> tx_;
  bool has_last_{false};
  RouteStatus last_{};
};

/// Uploads msg (route id route_id) and waits for its answer; the outcome carries the exit
/// status (exit_code.hpp). Cost: baseline_wait + transfer + up to timeout of wall time.
UploadOutcome upload_and_wait(const std::vector<std::uint8_t>& msg, std::uint16_t route_id, const UploadOptions& o);

/// One line "result=NAME code=N route_id=... active_route_id=... progress_pct=... exit=N ..." of an outcome.
std::string format_outcome(const UploadOutcome& u, std::uint16_t route_id);

}  // namespace route_tool
}  // namespace ztrack
