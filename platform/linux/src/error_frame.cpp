#include "ztrack/platform/linux/error_frame.hpp"

#include <linux/can.h>
#include <linux/can/error.h>

namespace ztrack {
namespace platform {

std::uint32_t subscribed_error_mask() {
  return CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED;
}

hal::BusState bus_state_after_error_frame(std::uint32_t raw_can_id, const std::uint8_t* data,
                                          std::uint8_t len, hal::BusState previous) {
  if ((raw_can_id & CAN_ERR_FLAG) == 0U) {
    return previous;  // not an error frame
  }
  const std::uint32_t cls = raw_can_id & CAN_ERR_MASK;
  if ((cls & CAN_ERR_BUSOFF) != 0U) {
    return hal::BusState::BusOff;
  }
  const std::uint8_t crtl = (data != nullptr && len > 1U) ? data[1] : std::uint8_t{0};
  if ((cls & CAN_ERR_CRTL) != 0U) {
    if ((crtl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0U) {
      return hal::BusState::ErrorPassive;
    }
    if ((crtl & CAN_ERR_CRTL_ACTIVE) != 0U) {
      return hal::BusState::Ok;
    }
  }
  if ((cls & CAN_ERR_RESTARTED) != 0U) {
    return hal::BusState::Ok;
  }
  return previous;
}

const char* to_string(hal::BusState s) {
  switch (s) {
    case hal::BusState::Ok: return "ok";
    case hal::BusState::ErrorPassive: return "error_passive";
    case hal::BusState::BusOff: return "bus_off";
    case hal::BusState::Down: return "down";
  }
  return "unknown";
}

}  // namespace platform
}  // namespace ztrack
