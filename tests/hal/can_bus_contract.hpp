// The contract every hal::CanBus backend passes, written once (opendbc style: one common
// suite, one small class per backend that says how to build and drive it).
//
// A backend provides a CanBusBackend: two nodes a() and b() on one bus, the clock the
// backend stamps received frames with, and the few actions the contract cannot perform
// through the interface (let time pass, take the whole bus down and up, drive a node into
// bus-off and back). ZTRACK_CAN_BUS_CONTRACT(Group, factory) then registers every case
// below as CppUTest tests of Group. Users: tests/hal/test_can_bus_contract_loopback.cpp
// (host, label unit) and tests/vcan/test_can_bus_contract_socketcan.cpp (vcan0 in the VM).
//
// The contract:
//  1. send/poll round trip: id, len, extended flag and the len data bytes arrive unchanged,
//     in order, in both directions; a zero-length frame is a frame.
//  2. no echo: the sender never receives its own frame.
//  3. receive timestamps: every received frame carries its receive time on the backend's
//     clock, within [before send, after poll]; it is the receive time, not the poll time
//     (a frame polled late keeps its early stamp); stamps never decrease.
//  4. filters: (frame.id & mask) == (id & mask) passes, for standard and extended frames;
//     n == 0 receives nothing; kMaxFilters are accepted, kMaxFilters + 1 (or n > 0 with no
//     array) are refused and leave the filters in force unchanged.
//  5. invalid frames (id beyond 11/29 bits, len > 8) are refused with InvalidArgument and
//     never reach the bus.
//  6. statistics: every send() lands in one tx_* counter, every frame polled in rx_frames,
//     frames lost to a full receive queue in rx_dropped (received + dropped == sent),
//     filter rejections in rx_filtered (where the backend can see them), bus-off and down
//     transitions in their counters; the counters are never reset.
//  7. bus down: both nodes report Down, send() is NotReady (tx_failed), poll() returns
//     nothing, down_events counts it; after the bus is back, service() brings the nodes
//     back to Ok (reopens counted where the backend re-opens), filters still in force,
//     round trip works again.
//  8. never blocks: empty polls, polls on a down bus and sends into a full or down bus
//     each return within kNeverBlocksBoundUs of wall time.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "CppUTest/TestHarness.h"
#include "ztrack/can/frame.hpp"
#include "ztrack/hal/can_bus.hpp"

namespace ztrack {
namespace test {

/// One backend under the contract: two nodes on one bus plus the actions only the
/// backend's test harness can perform.
class CanBusBackend {
 public:
  /// What differs between backends, declared instead of special-cased in the contract.
  struct Traits {
    bool counts_filtered{true};       ///< rx_filtered is counted (false: the kernel filters unseen)
    bool counts_error_frames{false};  ///< bus-off arrives as error frames (error_frames counted)
    bool reopens_after_down{false};   ///< service() re-opens after Down (reopens counted)
    std::int64_t max_delivery_us{0};  ///< worst time from send() returning to the frame being pollable
    std::int64_t reopen_wait_us{0};   ///< time to let pass between service() calls while recovering
    std::size_t flood_frames{0};      ///< frames that certainly overflow a node's receive queue
  };

  virtual ~CanBusBackend() = default;
  /// True if the nodes are open and usable; why_not() says why not.
  virtual bool ready() const = 0;
  virtual const char* why_not() const = 0;
  virtual Traits traits() const = 0;
  /// The two nodes on the bus.
  virtual hal::CanBus& a() = 0;
  virtual hal::CanBus& b() = 0;
  /// Now on the clock the backend stamps frames with (us).
  virtual std::int64_t now_us() = 0;
  /// Lets dt_us pass on that clock (manual clock: advance; real clock: sleep).
  virtual void let_time_pass(std::int64_t dt_us) = 0;
  /// Takes the whole bus down (both nodes) / brings it back.
  virtual void bus_down() = 0;
  virtual void bus_up() = 0;
  /// Drives node b into bus-off / out of it again (as its controller would report it).
  virtual void b_bus_off() = 0;
  virtual void b_bus_restarted() = 0;
};

/// Wall-time bound of one send()/poll() call: far above a non-blocking syscall under
/// QEMU TCG (~0.1 ms), far below anything that waits (a 10 ms control period).
constexpr std::int64_t kNeverBlocksBoundUs = 5000;

namespace contract {

inline std::int64_t wall_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

inline can::Frame make(std::uint32_t id, std::uint8_t len, std::uint8_t seed, bool extended = false) {
  can::Frame f{};
  f.id = id;
  f.len = len;
  f.extended = extended;
  for (std::uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(seed + 17U * i);
  return f;
}

/// Polls `bus` until a frame arrives or the backend's delivery bound has passed.
inline bool poll_wait(CanBusBackend& be, hal::CanBus& bus, can::Frame& out) {
  if (bus.poll(out)) return true;
  const std::int64_t step_us = 200;
  for (std::int64_t waited = 0; waited < be.traits().max_delivery_us; waited += step_us) {
    be.let_time_pass(step_us);
    if (bus.poll(out)) return true;
  }
  return false;
}

/// Checks that got is sent as the bus carries it (id, len, extended, the len data bytes).
inline void check_same_frame(const can::Frame& sent, const can::Frame& got) {
  CHECK_EQUAL(sent.id, got.id);
  CHECK_EQUAL(sent.len, got.len);
  CHECK_EQUAL(sent.extended, got.extended);
  if (sent.len > 0) MEMCMP_EQUAL(sent.data.data(), got.data.data(), sent.len);
}

/// 1. Round trip, both directions, standard/extended, 0..8 bytes, in order.
inline void round_trip(CanBusBackend& be) {
  const can::Frame sent[5] = {make(0x123, 8, 0x10), make(0x000, 0, 0), make(0x7FF, 1, 0xFE),
                              make(0x1ABCDE0, 3, 0xA0, true), make(0x1FFFFFFF, 8, 0x5A, true)};
  for (const can::Frame& f : sent) CHECK(Status::Ok == be.a().send(f));
  for (const can::Frame& f : sent) {
    can::Frame got{};
    CHECK_TEXT(poll_wait(be, be.b(), got), "frame sent on a not received on b");
    check_same_frame(f, got);
  }
  const can::Frame back = make(0x321, 5, 0x33);
  CHECK(Status::Ok == be.b().send(back));
  can::Frame got{};
  CHECK_TEXT(poll_wait(be, be.a(), got), "frame sent on b not received on a");
  check_same_frame(back, got);
  CHECK_FALSE(poll_wait(be, be.b(), got));
}

/// 2. The sender does not receive its own frames.
inline void no_echo(CanBusBackend& be) {
  CHECK(Status::Ok == be.a().send(make(0x100, 2, 1)));
  can::Frame got{};
  CHECK_TRUE(poll_wait(be, be.b(), got));
  CHECK_FALSE(poll_wait(be, be.a(), got));
}

/// 3a. A frame's stamp lies in [before send, after poll] on the backend's clock.
inline void timestamp_within_send_and_poll(CanBusBackend& be) {
  for (int i = 0; i < 5; ++i) {
    const std::int64_t before_send_us = be.now_us();
    CHECK(Status::Ok == be.a().send(make(0x200, 1, static_cast<std::uint8_t>(i))));
    can::Frame got{};
    CHECK_TRUE(poll_wait(be, be.b(), got));
    const std::int64_t after_poll_us = be.now_us();
    const SimpleString where = StringFromFormat("frame %d: stamp %lld, sent from %lld, polled by %lld", i,
                                                static_cast<long long>(got.timestamp_us),
                                                static_cast<long long>(before_send_us),
                                                static_cast<long long>(after_poll_us));
    CHECK_TEXT(got.timestamp_us != can::kNoTimestamp, where.asCharString());
    CHECK_TEXT(got.timestamp_us >= before_send_us, where.asCharString());
    CHECK_TEXT(got.timestamp_us <= after_poll_us, where.asCharString());
    be.let_time_pass(1000);
  }
}

/// 3b. Frames polled long after they arrived keep their receive time: each stamp is within
/// [before its send, after its send + delivery bound], and the stamps never decrease.
inline void timestamp_is_receive_time_and_monotonic(CanBusBackend& be) {
  constexpr int kN = 6;
  constexpr std::int64_t kGapUs = 3000;
  std::int64_t before_send_us[kN] = {};
  std::int64_t after_send_us[kN] = {};
  for (int i = 0; i < kN; ++i) {
    before_send_us[i] = be.now_us();
    CHECK(Status::Ok == be.a().send(make(0x201, 2, static_cast<std::uint8_t>(i))));
    after_send_us[i] = be.now_us();
    be.let_time_pass(kGapUs);
  }
  be.let_time_pass(20000 + be.traits().max_delivery_us);  // the frames wait, unpolled
  const std::int64_t before_poll_us = be.now_us();
  std::int64_t previous_us = can::kNoTimestamp;
  for (int i = 0; i < kN; ++i) {
    can::Frame got{};
    CHECK_TRUE(be.b().poll(got));
    CHECK_EQUAL(i, got.data[0]);
    const SimpleString where = StringFromFormat(
        "frame %d: stamp %lld, sent in [%lld, %lld], polled from %lld, previous stamp %lld", i,
        static_cast<long long>(got.timestamp_us), static_cast<long long>(before_send_us[i]),
        static_cast<long long>(after_send_us[i]), static_cast<long long>(before_poll_us),
        static_cast<long long>(previous_us));
    CHECK_TEXT(got.timestamp_us >= before_send_us[i], where.asCharString());
    CHECK_TEXT(got.timestamp_us <= after_send_us[i] + be.traits().max_delivery_us, where.asCharString());
    CHECK_TEXT(got.timestamp_us < before_poll_us, where.asCharString());
    CHECK_TEXT(got.timestamp_us >= previous_us, where.asCharString());
    previous_us = got.timestamp_us;
  }
}

/// 4a. Mask semantics for standard and extended ids; rejections counted where visible.
inline void filters_mask_semantics(CanBusBackend& be) {
  // 0x110..0x11F, exactly 0x120, and any id whose low byte is 0x42 (standard or extended)
  const hal::CanFilter f[3] = {{0x110, 0x7F0}, {0x120, 0x7FF}, {0x42, 0xFF}};
  CHECK(Status::Ok == be.b().set_filters(f, 3));
  const can::Frame offered[8] = {make(0x111, 1, 1),  make(0x120, 1, 2),       make(0x121, 1, 3),
                                 make(0x180, 1, 4),  make(0x11F, 1, 5),       make(0x142, 1, 6),
                                 make(0x18DAF142, 1, 7, true), make(0x18DAF143, 1, 8, true)};
  const bool passes[8] = {true, true, false, false, true, true, true, false};
  const hal::BusStatistics before = be.b().statistics();
  for (const can::Frame& x : offered) CHECK(Status::Ok == be.a().send(x));
  std::uint64_t rejected = 0;
  for (std::size_t i = 0; i < 8; ++i) {
    if (!passes[i]) {
      ++rejected;
      continue;
    }
    can::Frame got{};
    CHECK_TRUE(poll_wait(be, be.b(), got));
    check_same_frame(offered[i], got);
  }
  can::Frame extra{};
  CHECK_FALSE(poll_wait(be, be.b(), extra));
  const hal::BusStatistics after = be.b().statistics();
  if (be.traits().counts_filtered) {
    CHECK_EQUAL(before.rx_filtered + rejected, after.rx_filtered);
  }
  CHECK_EQUAL(before.rx_frames + 8U - rejected, after.rx_frames);
}

/// 4b. n == 0 receives nothing; a later filter list receives again.
inline void filters_none_receives_nothing(CanBusBackend& be) {
  CHECK(Status::Ok == be.b().set_filters(nullptr, 0));
  CHECK(Status::Ok == be.a().send(make(0x100, 1, 0)));
  CHECK(Status::Ok == be.a().send(make(0x1234567, 1, 0, true)));
  can::Frame got{};
  CHECK_FALSE(poll_wait(be, be.b(), got));
  const hal::CanFilter all{0, 0};
  CHECK(Status::Ok == be.b().set_filters(&all, 1));
  CHECK(Status::Ok == be.a().send(make(0x101, 1, 0)));
  CHECK_TRUE(poll_wait(be, be.b(), got));
  CHECK_EQUAL(0x101U, got.id);
}

/// 4c. kMaxFilters accepted, one more refused (filters in force unchanged), null array refused.
inline void filters_capacity(CanBusBackend& be) {
  hal::CanFilter many[hal::CanBus::kMaxFilters + 1] = {};
  for (std::size_t i = 0; i < hal::CanBus::kMaxFilters + 1; ++i) {
    many[i] = hal::CanFilter{static_cast<std::uint32_t>(0x300U + i), 0x7FFU};
  }
  CHECK(Status::Ok == be.b().set_filters(many, hal::CanBus::kMaxFilters));
  CHECK(Status::InvalidArgument == be.b().set_filters(many, hal::CanBus::kMaxFilters + 1));
  CHECK(Status::InvalidArgument == be.b().set_filters(nullptr, 1));
  const std::uint32_t last_kept = 0x300U + hal::CanBus::kMaxFilters - 1U;
  const std::uint32_t not_kept = 0x300U + hal::CanBus::kMaxFilters;  // only in the refused list
  CHECK(Status::Ok == be.a().send(make(not_kept, 1, 0)));
  CHECK(Status::Ok == be.a().send(make(0x300, 1, 0)));
  CHECK(Status::Ok == be.a().send(make(last_kept, 1, 0)));
  can::Frame got{};
  CHECK_TRUE(poll_wait(be, be.b(), got));
  CHECK_EQUAL(0x300U, got.id);
  CHECK_TRUE(poll_wait(be, be.b(), got));
  CHECK_EQUAL(last_kept, got.id);
  CHECK_FALSE(poll_wait(be, be.b(), got));
}

/// 5. Invalid frames are refused, counted as tx_invalid, and never reach the bus.
inline void invalid_frames_refused(CanBusBackend& be) {
  const hal::BusStatistics before = be.a().statistics();
  can::Frame too_long_id = make(0x800, 1, 0);  // 12 bits in a standard frame
  can::Frame too_long_ext = make(0x20000000, 1, 0, true);  // 30 bits
  can::Frame too_long_data = make(0x100, 8, 0);
  too_long_data.len = 9;
  CHECK(Status::InvalidArgument == be.a().send(too_long_id));
  CHECK(Status::InvalidArgument == be.a().send(too_long_ext));
  CHECK(Status::InvalidArgument == be.a().send(too_long_data));
  can::Frame got{};
  CHECK_FALSE(poll_wait(be, be.b(), got));
  const hal::BusStatistics after = be.a().statistics();
  CHECK_EQUAL(before.tx_invalid + 3U, after.tx_invalid);
  CHECK_EQUAL(before.tx_frames, after.tx_frames);
  CHECK(hal::BusState::Ok == be.a().state());
}

/// 6a. The counters of a plain exchange: what was sent, received, refused, nothing more.
inline void statistics_count_exchange(CanBusBackend& be) {
  const hal::BusStatistics a0 = be.a().statistics();
  const hal::BusStatistics b0 = be.b().statistics();
  for (std::uint8_t i = 0; i < 7; ++i) CHECK(Status::Ok == be.a().send(make(0x400, 4, i)));
  CHECK(Status::InvalidArgument == be.a().send(make(0x900, 1, 0)));
  CHECK(Status::Ok == be.b().send(make(0x401, 4, 0)));
  can::Frame got{};
  for (int i = 0; i < 7; ++i) CHECK_TRUE(poll_wait(be, be.b(), got));
  CHECK_TRUE(poll_wait(be, be.a(), got));
  const hal::BusStatistics a1 = be.a().statistics();
  const hal::BusStatistics b1 = be.b().statistics();
  CHECK_EQUAL(a0.tx_frames + 7U, a1.tx_frames);
  CHECK_EQUAL(a0.tx_invalid + 1U, a1.tx_invalid);
  CHECK_EQUAL(a0.tx_full, a1.tx_full);
  CHECK_EQUAL(a0.tx_failed, a1.tx_failed);
  CHECK_EQUAL(a0.rx_frames + 1U, a1.rx_frames);
  CHECK_EQUAL(b0.tx_frames + 1U, b1.tx_frames);
  CHECK_EQUAL(b0.rx_frames + 7U, b1.rx_frames);
  CHECK_EQUAL(b0.rx_dropped, b1.rx_dropped);
  CHECK_EQUAL(b0.error_frames, b1.error_frames);
  CHECK_EQUAL(b0.down_events, b1.down_events);
  CHECK_EQUAL(b0.bus_off_events, b1.bus_off_events);
}

/// 6b. A receiver that does not poll loses frames, and rx_dropped accounts for each one
/// (received + dropped == sent; a last frame after the drain carries the final count).
/// No send blocks meanwhile.
inline void statistics_count_overflow(CanBusBackend& be) {
  const std::size_t n = be.traits().flood_frames;
  std::uint64_t sent = 0;
  std::int64_t worst_send_us = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t t0 = wall_us();
    const Status s = be.a().send(make(0x500, 8, static_cast<std::uint8_t>(i)));
    const std::int64_t dt = wall_us() - t0;
    if (dt > worst_send_us) worst_send_us = dt;
    CHECK(s == Status::Ok || s == Status::CapacityExceeded);
    if (s == Status::Ok) ++sent;
  }
  CHECK(worst_send_us < kNeverBlocksBoundUs);
  std::uint64_t received = 0;
  can::Frame got{};
  while (be.b().poll(got)) ++received;
  CHECK(Status::Ok == be.a().send(make(0x501, 1, 0)));
  ++sent;
  CHECK_TRUE(poll_wait(be, be.b(), got));
  CHECK_EQUAL(0x501U, got.id);
  ++received;
  const hal::BusStatistics bs = be.b().statistics();
  CHECK(bs.rx_dropped > 0U);
  CHECK(received < sent);
  CHECK_EQUAL(sent, received + bs.rx_dropped);
  CHECK_EQUAL(received, bs.rx_frames);
  CHECK_EQUAL(sent, be.a().statistics().tx_frames);
}

/// 6c. Bus-off is reported by state() and counted once per transition; a restart clears it.
inline void statistics_count_bus_off(CanBusBackend& be) {
  const hal::BusStatistics b0 = be.b().statistics();
  be.b_bus_off();
  can::Frame got{};
  CHECK_FALSE(poll_wait(be, be.b(), got));  // an error report is no data frame
  be.b().service(be.now_us());
  CHECK(hal::BusState::BusOff == be.b().state());
  be.b_bus_restarted();
  CHECK_FALSE(poll_wait(be, be.b(), got));
  be.b().service(be.now_us());
  CHECK(hal::BusState::Ok == be.b().state());
  const hal::BusStatistics b1 = be.b().statistics();
  CHECK_EQUAL(b0.bus_off_events + 1U, b1.bus_off_events);
  if (be.traits().counts_error_frames) CHECK_EQUAL(b0.error_frames + 2U, b1.error_frames);
  CHECK(Status::Ok == be.a().send(make(0x600, 1, 0)));
  CHECK_TRUE(poll_wait(be, be.b(), got));
}

/// 7. Bus down: Down on both nodes, sends NotReady, nothing received, counted; after the
/// bus is back, service() recovers both nodes with their filters.
inline void bus_down_and_back(CanBusBackend& be) {
  const hal::CanFilter only = {0x700, 0x7F0};
  CHECK(Status::Ok == be.b().set_filters(&only, 1));
  const hal::BusStatistics a0 = be.a().statistics();
  const hal::BusStatistics b0 = be.b().statistics();
  be.bus_down();
  can::Frame got{};
  std::int64_t t0 = wall_us();
  CHECK(Status::NotReady == be.a().send(make(0x701, 1, 0)));
  CHECK(wall_us() - t0 < kNeverBlocksBoundUs);
  t0 = wall_us();
  CHECK_FALSE(be.b().poll(got));
  CHECK(wall_us() - t0 < kNeverBlocksBoundUs);
  be.a().service(be.now_us());
  be.b().service(be.now_us());
  CHECK(hal::BusState::Down == be.a().state());
  CHECK(hal::BusState::Down == be.b().state());
  CHECK(Status::NotReady == be.b().send(make(0x702, 1, 0)));
  CHECK_FALSE(be.a().poll(got));
  // still down after the re-open interval: service() retries and stays Down
  be.let_time_pass(be.traits().reopen_wait_us);
  be.a().service(be.now_us());
  CHECK(hal::BusState::Down == be.a().state());
  be.bus_up();
  for (int i = 0; i < 50 && (be.a().state() != hal::BusState::Ok || be.b().state() != hal::BusState::Ok);
       ++i) {
    be.let_time_pass(be.traits().reopen_wait_us);
    be.a().service(be.now_us());
    be.b().service(be.now_us());
  }
  CHECK(hal::BusState::Ok == be.a().state());
  CHECK(hal::BusState::Ok == be.b().state());
  CHECK_FALSE(poll_wait(be, be.b(), got));  // nothing sent while down arrives later
  CHECK(Status::Ok == be.a().send(make(0x7A0, 1, 0)));  // filtered out: filters kept
  CHECK(Status::Ok == be.a().send(make(0x705, 2, 9)));
  CHECK_TRUE(poll_wait(be, be.b(), got));
  CHECK_EQUAL(0x705U, got.id);
  CHECK_FALSE(poll_wait(be, be.b(), got));
  const hal::BusStatistics a1 = be.a().statistics();
  const hal::BusStatistics b1 = be.b().statistics();
  CHECK_EQUAL(a0.down_events + 1U, a1.down_events);
  CHECK_EQUAL(b0.down_events + 1U, b1.down_events);
  CHECK_EQUAL(a0.tx_failed + 1U, a1.tx_failed);
  CHECK_EQUAL(b0.tx_failed + 1U, b1.tx_failed);
  if (be.traits().reopens_after_down) {
    CHECK_EQUAL(a0.reopens + 1U, a1.reopens);
    CHECK_EQUAL(b0.reopens + 1U, b1.reopens);
  }
}

/// 8. Empty polls never wait.
inline void never_blocks(CanBusBackend& be) {
  can::Frame got{};
  std::int64_t worst_us = 0;
  for (int i = 0; i < 200; ++i) {
    const std::int64_t t0 = wall_us();
    CHECK_FALSE(be.b().poll(got));
    be.b().service(be.now_us());
    const std::int64_t dt = wall_us() - t0;
    if (dt > worst_us) worst_us = dt;
  }
  CHECK(worst_us < kNeverBlocksBoundUs);
}

}  // namespace contract
}  // namespace test
}  // namespace ztrack

/// Registers the whole contract as CppUTest group GROUP; MAKE_BACKEND() returns a
/// std::unique_ptr<CanBusBackend> (fresh nodes for every test).
#define ZTRACK_CAN_BUS_CONTRACT(GROUP, MAKE_BACKEND)                                   \
  TEST_GROUP(GROUP) {                                                                 \
    std::unique_ptr<::ztrack::test::CanBusBackend> be;                                \
    void setup() override {                                                           \
      be = MAKE_BACKEND();                                                            \
      CHECK_TEXT(be->ready(), be->why_not());                                         \
    }                                                                                 \
    void teardown() override { be.reset(); }                                          \
  };                                                                                  \
  TEST(GROUP, RoundTripPreservesIdLenExtendedData) { ::ztrack::test::contract::round_trip(*be); } \
  TEST(GROUP, NoEchoToTheSender) { ::ztrack::test::contract::no_echo(*be); }          \
  TEST(GROUP, TimestampWithinSendAndPoll) {                                           \
    ::ztrack::test::contract::timestamp_within_send_and_poll(*be);                    \
  }                                                                                   \
  TEST(GROUP, TimestampIsReceiveTimeAndMonotonic) {                                   \
    ::ztrack::test::contract::timestamp_is_receive_time_and_monotonic(*be);           \
  }                                                                                   \
  TEST(GROUP, FiltersMaskSemantics) { ::ztrack::test::contract::filters_mask_semantics(*be); } \
  TEST(GROUP, NoFiltersReceivesNothing) {                                             \
    ::ztrack::test::contract::filters_none_receives_nothing(*be);                     \
  }                                                                                   \
  TEST(GROUP, FilterCapacity) { ::ztrack::test::contract::filters_capacity(*be); }    \
  TEST(GROUP, InvalidFramesRefused) { ::ztrack::test::contract::invalid_frames_refused(*be); } \
  TEST(GROUP, StatisticsCountExchange) {                                              \
    ::ztrack::test::contract::statistics_count_exchange(*be);                         \
  }                                                                                   \
  TEST(GROUP, StatisticsCountOverflow) {                                              \
    ::ztrack::test::contract::statistics_count_overflow(*be);                         \
  }                                                                                   \
  TEST(GROUP, StatisticsCountBusOff) { ::ztrack::test::contract::statistics_count_bus_off(*be); } \
  TEST(GROUP, BusDownAndBack) { ::ztrack::test::contract::bus_down_and_back(*be); }   \
  TEST(GROUP, NeverBlocks) { ::ztrack::test::contract::never_blocks(*be); }
