// Pins the in-memory loopback CAN bus: delivery between the two endpoints, FIFO
// order, fixed capacity with counted overflow, acceptance filters, bus states.
#include "CppUTest/TestHarness.h"

#include <cstdint>

#include "ztrack/hal/loopback_bus.hpp"

using ztrack::Status;
using ztrack::can::Frame;
using ztrack::hal::BusState;
using ztrack::hal::CanBus;
using ztrack::hal::CanFilter;

namespace {
Frame frame(std::uint32_t id, std::uint8_t b0) {
  Frame f{};
  f.id = id;
  f.len = 8;
  f.data[0] = b0;
  return f;
}
}  // namespace

TEST_GROUP(LoopbackBus) {
  ztrack::hal::LoopbackLink<4> link;
};

TEST(LoopbackBus, DeliversToThePeerInOrderNotToItself) {
  CanBus& a = link.a();
  CanBus& b = link.b();
  CHECK(a.send(frame(0x100, 1)) == Status::Ok);
  CHECK(a.send(frame(0x101, 2)) == Status::Ok);
  Frame out{};
  CHECK_FALSE(a.poll(out));  // no echo to the sender
  CHECK_TRUE(b.poll(out));
  CHECK_EQUAL(0x100U, out.id);
  CHECK_EQUAL(1, out.data[0]);
  CHECK_TRUE(b.poll(out));
  CHECK_EQUAL(0x101U, out.id);
  CHECK_FALSE(b.poll(out));
  CHECK(b.send(frame(0x200, 3)) == Status::Ok);
  CHECK_TRUE(a.poll(out));
  CHECK_EQUAL(0x200U, out.id);
  CHECK_EQUAL(2U, link.a().statistics().tx_frames);
}

TEST(LoopbackBus, FixedCapacityOverflowIsCountedAndOldestKept) {
  for (std::uint8_t i = 0; i < 6; ++i) CHECK(link.a().send(frame(0x100, i)) == Status::Ok);
  CHECK_EQUAL(4U, link.b().pending());
  CHECK_EQUAL(2U, link.b().statistics().rx_dropped);
  Frame out{};
  for (std::uint8_t i = 0; i < 4; ++i) {
    CHECK_TRUE(link.b().poll(out));
    CHECK_EQUAL(i, out.data[0]);
  }
  CHECK_FALSE(link.b().poll(out));
}

TEST(LoopbackBus, FiltersAreHonoured) {
  const CanFilter f[2] = {{0x110, 0x7F0}, {0x120, 0x7FF}};  // 0x110..0x11F and exactly 0x120
  CHECK(link.b().set_filters(f, 2) == Status::Ok);
  link.a().send(frame(0x111, 1));
  link.a().send(frame(0x120, 2));
  link.a().send(frame(0x121, 3));
  link.a().send(frame(0x180, 4));
  Frame out{};
  CHECK_TRUE(link.b().poll(out));
  CHECK_EQUAL(0x111U, out.id);
  CHECK_TRUE(link.b().poll(out));
  CHECK_EQUAL(0x120U, out.id);
  CHECK_FALSE(link.b().poll(out));
  CHECK_EQUAL(2U, link.b().statistics().rx_filtered);
  // No filters: nothing is received.
  CHECK(link.b().set_filters(nullptr, 0) == Status::Ok);
  link.a().send(frame(0x111, 5));
  CHECK_FALSE(link.b().poll(out));
  // Too many filters: refused.
  CanFilter many[CanBus::kMaxFilters + 1] = {};
  CHECK(link.b().set_filters(many, CanBus::kMaxFilters + 1) == Status::InvalidArgument);
}

TEST(LoopbackBus, BusOffAndDownNeitherSendNorReceive) {
  link.a().set_state(BusState::BusOff);
  CHECK(link.a().state() == BusState::BusOff);
  CHECK(link.a().send(frame(0x100, 1)) == Status::NotReady);
  CHECK_EQUAL(1U, link.a().statistics().tx_failed);
  link.b().send(frame(0x200, 2));  // dropped: receiver is bus-off
  Frame out{};
  CHECK_FALSE(link.a().poll(out));
  CHECK_FALSE(link.b().poll(out));
  link.a().set_state(BusState::ErrorPassive);  // error passive still works
  CHECK(link.a().send(frame(0x100, 3)) == Status::Ok);
  CHECK_TRUE(link.b().poll(out));
  CHECK_EQUAL(3, out.data[0]);
  link.b().set_state(BusState::Down);
  CHECK(link.b().send(frame(0x100, 4)) == Status::NotReady);
}

TEST(LoopbackBus, InvalidFramesAreRefused) {
  Frame f = frame(0x800, 0);  // not an 11-bit id
  CHECK(link.a().send(f) == Status::InvalidArgument);
  f.extended = true;
  CHECK(link.a().send(f) == Status::Ok);
  f.len = 9;
  CHECK(link.a().send(f) == Status::InvalidArgument);
}
