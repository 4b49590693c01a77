// The ECU process's local stop switch (SIGINT/SIGTERM): every received ENGAGE_REQUEST is
// rewritten to DISENGAGE before the ECU application sees it, keeping the frame's alive
// counter and resealing its CRC, so the supervisor takes its normal DISENGAGE path
// (SAFE_STOP, brake to standstill, INIT) and the receive checks stay satisfied.
#pragma once

#include "ztrack/can/frame.hpp"
#include "ztrack/can/messages.hpp"
#include "ztrack/can/signal.hpp"

namespace ztrack {
namespace platform {

/// Rewrites f to ENGAGE_REQ = DISENGAGE if it is a valid ENGAGE_REQUEST (right id, length
/// and CRC); returns true if it did. Frames that fail the CRC are left as they are (the
/// ECU's receive checks reject them anyway).
inline bool override_engage_to_disengage(can::Frame& f) {
  using Engage = can::gen::EngageRequest<double>;
  if (f.extended || f.id != Engage::kMsg.id || f.len != Engage::kMsg.len || !can::crc_ok(f)) return false;
  const std::uint8_t counter = can::alive_counter(f);
  can::encode_raw(Engage::kEngageReq, static_cast<std::int64_t>(can::gen::EngageReqValue::kDisengage), f.data);
  can::seal(f, counter);
  return true;
}

}  // namespace platform
}  // namespace ztrack
