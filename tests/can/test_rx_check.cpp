// Pins the receive checks (opendbc-style): length, CRC, alive counter (counted; more
// than N wrong in a row invalidate the stream until it resynchronises) and the age
// timeout, with time driven explicitly in microseconds.
#include "CppUTest/TestHarness.h"

#include <cstdint>

#include "ztrack/can/messages.hpp"
#include "ztrack/can/rx_check.hpp"

namespace zc = ztrack::can;
using VS = zc::gen::VehicleState<double>;

namespace {
zc::Frame vs_frame(std::uint8_t counter, double v_m_s) {
  zc::Frame f = zc::blank_frame(VS::kMsg);
  zc::encode(VS::kVehicleSpeed, v_m_s, f.data);
  zc::seal(f, counter);
  return f;
}
constexpr std::int64_t kT = 10000;  // 10 ms period
}  // namespace

TEST_GROUP(RxCheck) {
  zc::RxChecker chk{zc::rx_config_for(VS::kMsg, 3, 2)};
};

TEST(RxCheck, ConfigFromDbc) {
  CHECK_TRUE(chk.config_valid());
  LONGS_EQUAL(50000, chk.config().timeout_us);
  CHECK_EQUAL(0x120U, chk.config().id);
  // The counter rule's defaults (docs/protocol.md): 3 wrong counters tolerated, 2 good ones resync;
  // classic CAN frames of 8 bytes.
  CHECK_EQUAL(3, zc::rx_config_for(VS::kMsg).max_consecutive_counter_errors);
  CHECK_EQUAL(2, zc::rx_config_for(VS::kMsg).resync_frames);
  const zc::RxCheckConfig d;
  CHECK_EQUAL(8, d.len);
  CHECK_EQUAL(3, d.max_consecutive_counter_errors);
  CHECK_EQUAL(2, d.resync_frames);
  zc::RxChecker none;
  CHECK_FALSE(none.config_valid());
  CHECK(none.check(vs_frame(0, 1.0), 0) == zc::RxVerdict::Unconfigured);
}

TEST(RxCheck, GoodStreamIsAcceptedAndFresh) {
  CHECK_FALSE(chk.fresh(0));
  CHECK(chk.status(0) == ztrack::Status::StaleInput);
  for (int i = 0; i < 40; ++i) {
    const std::int64_t t = i * kT;
    CHECK(chk.check(vs_frame(static_cast<std::uint8_t>(i % 16), 1.0), t) == zc::RxVerdict::Accepted);
    CHECK_TRUE(chk.fresh(t));
    CHECK(chk.status(t) == ztrack::Status::Ok);
  }
  LONGS_EQUAL(0, chk.counter_errors());
  LONGS_EQUAL(0, chk.crc_errors());
}

TEST(RxCheck, BadLengthRejectedAndCounted) {
  zc::Frame f = vs_frame(0, 1.0);
  f.len = 7;
  CHECK(chk.check(f, 0) == zc::RxVerdict::BadLength);
  LONGS_EQUAL(1, chk.length_errors());
  CHECK_FALSE(chk.fresh(0));
}

TEST(RxCheck, BadCrcRejectedAndCounted) {
  zc::Frame f = vs_frame(0, 1.0);
  f.data[4] = static_cast<std::uint8_t>(f.data[4] ^ 0x04);
  CHECK(chk.check(f, 0) == zc::RxVerdict::BadCrc);
  LONGS_EQUAL(1, chk.crc_errors());
  CHECK_FALSE(chk.fresh(0));
  // Wrong id is not this checker's frame.
  zc::Frame g = vs_frame(0, 1.0);
  g.id = 0x121;
  CHECK(chk.check(g, 0) == zc::RxVerdict::WrongId);
}

TEST(RxCheck, WrongCounterIsCountedButToleratedUpToN) {
  CHECK(chk.check(vs_frame(0, 1.0), 0) == zc::RxVerdict::Accepted);
  CHECK(chk.check(vs_frame(1, 1.0), kT) == zc::RxVerdict::Accepted);
  // One lost frame (counter jumps 1 -> 3): counted, accepted.
  CHECK(chk.check(vs_frame(3, 1.0), 2 * kT) == zc::RxVerdict::Accepted);
  LONGS_EQUAL(1, chk.counter_errors());
  LONGS_EQUAL(1, chk.consecutive_counter_errors());
  CHECK(chk.check(vs_frame(4, 1.0), 3 * kT) == zc::RxVerdict::Accepted);
  LONGS_EQUAL(0, chk.consecutive_counter_errors());
  // A repeated (frozen) counter is a wrong counter too.
  CHECK(chk.check(vs_frame(4, 1.0), 4 * kT) == zc::RxVerdict::Accepted);
  LONGS_EQUAL(2, chk.counter_errors());
  CHECK_TRUE(chk.stream_valid());
}

TEST(RxCheck, MoreThanNWrongInARowInvalidateUntilResync) {
  CHECK(chk.check(vs_frame(0, 1.0), 0) == zc::RxVerdict::Accepted);
  // N = 3: the 1st..3rd consecutive wrong counters are accepted, the 4th invalidates.
  CHECK(chk.check(vs_frame(5, 1.0), 1 * kT) == zc::RxVerdict::Accepted);
  CHECK(chk.check(vs_frame(9, 1.0), 2 * kT) == zc::RxVerdict::Accepted);
  CHECK(chk.check(vs_frame(2, 1.0), 3 * kT) == zc::RxVerdict::Accepted);
  CHECK(chk.check(vs_frame(7, 1.0), 4 * kT) == zc::RxVerdict::StreamInvalid);
  CHECK_FALSE(chk.stream_valid());
  CHECK_FALSE(chk.fresh(4 * kT));
  CHECK(chk.status(4 * kT) == ztrack::Status::CorruptInput);
  LONGS_EQUAL(4, chk.counter_errors());
  // Resync needs 2 correct counters in a row: 8 (1st), 9 (2nd) -> valid again.
  CHECK(chk.check(vs_frame(8, 1.0), 5 * kT) == zc::RxVerdict::StreamInvalid);
  CHECK(chk.check(vs_frame(9, 1.0), 6 * kT) == zc::RxVerdict::Accepted);
  CHECK_TRUE(chk.fresh(6 * kT));
}

TEST(RxCheck, InvalidStreamResyncsAfterSilence) {
  CHECK(chk.check(vs_frame(0, 1.0), 0) == zc::RxVerdict::Accepted);
  for (int i = 1; i <= 4; ++i) chk.check(vs_frame(static_cast<std::uint8_t>(i * 3), 1.0), i * kT);
  CHECK_FALSE(chk.stream_valid());
  // Silence beyond the timeout, then a fresh sequence from an arbitrary counter.
  std::int64_t t = 4 * kT + 60000;
  CHECK(chk.check(vs_frame(11, 1.0), t) == zc::RxVerdict::StreamInvalid);
  CHECK(chk.check(vs_frame(12, 1.0), t + kT) == zc::RxVerdict::StreamInvalid);
  CHECK(chk.check(vs_frame(13, 1.0), t + 2 * kT) == zc::RxVerdict::Accepted);
}

TEST(RxCheck, TimeoutWithExplicitTime) {
  CHECK(chk.check(vs_frame(0, 1.0), 1000) == zc::RxVerdict::Accepted);
  CHECK_TRUE(chk.fresh(1000));
  CHECK_TRUE(chk.fresh(1000 + 50000));   // exactly the timeout: still fresh
  CHECK_FALSE(chk.fresh(1000 + 50001));  // one microsecond later: stale
  CHECK(chk.status(1000 + 50001) == ztrack::Status::StaleInput);
  CHECK_FALSE(chk.fresh(999));           // time going backwards is not fresh
  // A rejected frame does not refresh the stream.
  zc::Frame bad = vs_frame(1, 1.0);
  bad.data[2] = static_cast<std::uint8_t>(bad.data[2] ^ 0xFF);
  CHECK(chk.check(bad, 40000) == zc::RxVerdict::BadCrc);
  CHECK_FALSE(chk.fresh(1000 + 50001));
  // After the silence the next good frame is accepted whatever its counter.
  CHECK(chk.check(vs_frame(9, 1.0), 200000) == zc::RxVerdict::Accepted);
  LONGS_EQUAL(0, chk.counter_errors());
  CHECK_TRUE(chk.fresh(200000));
}
