// SocketCAN error frames -> the HAL's bus state (ISO 11898 fault confinement).
#pragma once

#include <cstdint>

#include "ztrack/hal/can_bus.hpp"

namespace ztrack {
namespace platform {

/// Error classes the backend subscribes to with CAN_RAW_ERR_FILTER (controller, bus-off,
/// restart, TX timeout); bus-error floods (CAN_ERR_BUSERROR) are deliberately left out.
std::uint32_t subscribed_error_mask();

/// New bus state after one error frame (raw can_id with CAN_ERR_FLAG, data bytes as the
/// kernel sends them): bus-off wins, then error-passive, then restart/active -> Ok; warnings
/// and classes that say nothing about the state keep `previous`.
hal::BusState bus_state_after_error_frame(std::uint32_t raw_can_id, const std::uint8_t* data,
                                          std::uint8_t len, hal::BusState previous);

/// Short stable name of a bus state for logs ("ok", "error_passive", "bus_off", "down").
const char* to_string(hal::BusState s);

}  // namespace platform
}  // namespace ztrack
