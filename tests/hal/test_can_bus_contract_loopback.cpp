// The CanBus contract (can_bus_contract.hpp) on the in-memory loopback bus, with a
// manual clock: the link stamps frames at delivery, tests advance time explicitly.
#include <cstddef>
#include <cstdint>
#include <memory>

#include "can_bus_contract.hpp"
#include "ztrack/hal/loopback_bus.hpp"
#include "ztrack/hal/manual_clock.hpp"

namespace {

using ztrack::hal::BusState;

class LoopbackBackend final : public ztrack::test::CanBusBackend {
 public:
  static constexpr std::size_t kQueue = 8;

  bool ready() const override { return true; }
  const char* why_not() const override { return ""; }
  Traits traits() const override {
    Traits t;
    t.counts_filtered = true;
    t.counts_error_frames = false;  // no controller: bus-off is set, not reported by frames
    t.reopens_after_down = false;   // nothing to re-open: the endpoint is usable as soon as the bus is
    t.max_delivery_us = 0;          // delivery is inside send()
    t.reopen_wait_us = 1000;
    t.flood_frames = kQueue + 5;
    return t;
  }
  ztrack::hal::CanBus& a() override { return link_.a(); }
  ztrack::hal::CanBus& b() override { return link_.b(); }
  std::int64_t now_us() override { return clock_.now_us(); }
  void let_time_pass(std::int64_t dt_us) override { clock_.advance_us(dt_us); }
  void bus_down() override {
    link_.a().set_state(BusState::Down);
    link_.b().set_state(BusState::Down);
  }
  void bus_up() override {
    link_.a().set_state(BusState::Ok);
    link_.b().set_state(BusState::Ok);
  }
  void b_bus_off() override { link_.b().set_state(BusState::BusOff); }
  void b_bus_restarted() override { link_.b().set_state(BusState::Ok); }

 private:
  ztrack::hal::ManualClock clock_{1000000};
  ztrack::hal::LoopbackLink<kQueue> link_{clock_};
};

std::unique_ptr<ztrack::test::CanBusBackend> make_loopback() { return std::make_unique<LoopbackBackend>(); }

}  // namespace

ZTRACK_CAN_BUS_CONTRACT(CanBusContractLoopback, make_loopback)
