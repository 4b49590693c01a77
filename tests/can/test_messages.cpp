// Pins the generated message tables against the documented layout (docs/protocol.md):
// ids, periods, timeouts, E2E positions, resolutions, no overlapping signals.
#include "CppUTest/TestHarness.h"

#include <cstdint>

#include "ztrack/can/messages.hpp"

namespace zc = ztrack::can;
namespace g = ztrack::can::gen;

TEST_GROUP(Messages){};

TEST(Messages, IdsPeriodsAndTimeouts) {
  CHECK_EQUAL(0x100U, g::EngageRequest<double>::kMsg.id);
  CHECK_EQUAL(0x110U, g::PoseXy<double>::kMsg.id);
  CHECK_EQUAL(0x111U, g::PoseHeading<double>::kMsg.id);
  CHECK_EQUAL(0x120U, g::VehicleState<double>::kMsg.id);
  CHECK_EQUAL(0x180U, g::SteeringCmd<double>::kMsg.id);
  CHECK_EQUAL(0x181U, g::AccelCmd<double>::kMsg.id);
  CHECK_EQUAL(0x210U, g::ControllerStatus<double>::kMsg.id);
  LONGS_EQUAL(10000, g::VehicleState<double>::kMsg.period_us);
  LONGS_EQUAL(50000, g::VehicleState<double>::kMsg.rx_timeout_us);
  LONGS_EQUAL(100000, g::EngageRequest<double>::kMsg.rx_timeout_us);
  LONGS_EQUAL(0, g::SteeringCmd<double>::kMsg.rx_timeout_us);
}

TEST(Messages, ResolutionsAsDocumented) {
  DOUBLES_EQUAL(0.001, g::PoseXy<double>::kPoseX.factor, 0.0);
  DOUBLES_EQUAL(0.0001, g::PoseHeading<double>::kPoseHeading.factor, 0.0);
  DOUBLES_EQUAL(0.00001, g::SteeringCmd<double>::kSteerAngleCmd.factor, 0.0);
  DOUBLES_EQUAL(0.00001, g::VehicleState<double>::kSteerAngle.factor, 0.0);
  DOUBLES_EQUAL(0.001, g::AccelCmd<double>::kAccelReq.factor, 0.0);
  // +-2000 m is inside the POSE_X/Y range with 1 mm counts.
  CHECK(g::PoseXy<double>::kPoseX.raw_max >= 2000000);
  CHECK(g::PoseXy<double>::kPoseX.raw_min <= -2000000);
}

TEST(Messages, EverySignalInsideThePayloadWithoutOverlap) {
  for (const auto& msg : g::all_messages<double>()) {
    CHECK_EQUAL(8, msg.msg.len);
    std::uint64_t used = 0;
    for (std::size_t i = 0; i < msg.n_signals; ++i) {
      const auto& s = msg.signals[i];
      CHECK(s.start_bit + s.length <= 64);
      const std::uint64_t m = zc::bit_mask(s.length) << s.start_bit;
      CHECK_EQUAL(0U, used & m);
      used |= m;
    }
    // CRC in byte 0, counter in the low nibble of byte 1.
    CHECK_EQUAL(0, msg.signals[0].start_bit);
    CHECK_EQUAL(8, msg.signals[0].length);
    CHECK_EQUAL(8, msg.signals[1].start_bit);
    CHECK_EQUAL(4, msg.signals[1].length);
  }
}

// blank_frame of every message, on a spec known only at run time (as the tools build it from
// the tables): its id and length, a standard id, all-zero payload, no receive timestamp.
TEST(Messages, BlankFrameOfEveryMessage) {
  for (const auto& msg : g::all_messages<double>()) {
    zc::MessageSpec spec = msg.msg;
    volatile std::uint32_t id = spec.id;  // run time, not folded
    spec.id = id;
    const zc::Frame f = zc::blank_frame(spec);
    CHECK_EQUAL(spec.id, f.id);
    CHECK_EQUAL(8, f.len);
    CHECK_FALSE(f.extended);
    for (std::uint8_t b : f.data) CHECK_EQUAL(0, b);
    LONGS_EQUAL(zc::kNoTimestamp, f.timestamp_us);
  }
}
