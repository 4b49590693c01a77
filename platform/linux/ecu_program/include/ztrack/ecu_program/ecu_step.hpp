// One ECU step with everything the platform hands the application: the time, the received
// frames, the bus state, the loop's overrun count and the local stop request. EcuTask runs
// it every period; ztrack-replay runs it again from a recorded log (docs/replay.md), so
// this is the complete input surface of EcuApp that a replay has to reproduce.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ztrack/can/frame.hpp"
#include "ztrack/ecu_program/ecu_stack.hpp"

namespace ztrack {
namespace ecu_program {

/// The platform inputs of one step besides the received frames.
struct StepInputs {
  std::int64_t now_us{0};                 ///< the step's time on the HAL clock
  bool bus_off{false};                    ///< the bus is BusOff or Down
  std::uint32_t overruns{0};              ///< the loop's total overrun count
  ecu::Reason local_stop{ecu::Reason::None};  ///< None, LocalStopRequest or Shutdown
};

/// Applies `in` to the application (bus state, overruns, local stop request made or
/// cleared to match) and runs EcuApp::step on rx[0..n_rx); returns the frames written to tx.
inline std::size_t run_ecu_step(Ecu& ecu, const StepInputs& in, const can::Frame* rx, std::size_t n_rx,
                                can::Frame* tx, std::size_t tx_capacity) {
  ecu.set_bus_off(in.bus_off);
  ecu.set_overrun_count(in.overruns);
  if (in.local_stop != ecu.safe_stop_request()) {
    if (in.local_stop == ecu::Reason::None) {
      (void)ecu.clear_safe_stop_request();
    } else {
      (void)ecu.request_safe_stop(in.local_stop);
    }
  }
  return ecu.step(in.now_us, rx, n_rx, tx, tx_capacity);
}

}  // namespace ecu_program
}  // namespace ztrack
