// The ztrack CAN protocol: message tables generated from hal/dbc/ztrack.dbc plus the
// E2E helpers shared by every frame (CRC-8 in byte 0, 4-bit alive counter in byte 1).
#pragma once

#include <cstdint>

#include "ztrack/can/crc8.hpp"
#include "ztrack/can/frame.hpp"
#include "ztrack/can/messages_generated.hpp"

namespace ztrack {
namespace can {

namespace detail {
/// True if a message table puts CRC8 at 0|8 and ALIVE_COUNTER at 8|4 (the E2E layout).
template <class Msg>
constexpr bool has_e2e_layout() {
  return Msg::kCrc8.start_bit == 0 && Msg::kCrc8.length == 8 && Msg::kAliveCounter.start_bit == 8 &&
         Msg::kAliveCounter.length == 4 && Msg::kMsg.len == 8;
}
static_assert(has_e2e_layout<gen::EngageRequest<float>>(), "E2E layout");
static_assert(has_e2e_layout<gen::PoseXy<float>>(), "E2E layout");
static_assert(has_e2e_layout<gen::PoseHeading<float>>(), "E2E layout");
static_assert(has_e2e_layout<gen::VehicleState<float>>(), "E2E layout");
static_assert(has_e2e_layout<gen::SteeringCmd<float>>(), "E2E layout");
static_assert(has_e2e_layout<gen::AccelCmd<float>>(), "E2E layout");
static_assert(has_e2e_layout<gen::ControllerStatus<float>>(), "E2E layout");
}  // namespace detail

constexpr std::uint8_t kCounterModulo = 16;

/// An all-zero 8-byte standard frame with the id of message spec `msg`.
constexpr Frame blank_frame(const MessageSpec& msg) {
  Frame f{};
  f.id = msg.id;
  f.len = msg.len;
  f.extended = false;
  return f;
}

/// 4-bit alive counter of a frame (low nibble of byte 1).
constexpr std::uint8_t alive_counter(const Frame& f) { return static_cast<std::uint8_t>(f.data[1] & 0x0FU); }

/// Writes the alive counter (mod 16) into byte 1 and the E2E CRC into byte 0 (docs/protocol.md).
constexpr void seal(Frame& f, std::uint8_t counter) {
  f.data[1] = static_cast<std::uint8_t>((f.data[1] & 0xF0U) | (counter & 0x0FU));
  f.data[0] = frame_crc(f);
}

/// True if byte 0 equals the E2E CRC of the frame's id and data bytes 1..7.
constexpr bool crc_ok(const Frame& f) { return f.data[0] == frame_crc(f); }

/// Next alive counter value after c (mod 16).
constexpr std::uint8_t next_counter(std::uint8_t c) { return static_cast<std::uint8_t>((c + 1U) % kCounterModulo); }

}  // namespace can
}  // namespace ztrack
