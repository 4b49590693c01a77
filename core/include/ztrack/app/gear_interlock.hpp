// The gear interlock (docs/reverse-and-cusps.md): never a gear against the motion, never an
// acceleration away from standstill in the gear the vehicle is not moving in. Written once for
// the product controller's command (app/command_saturation.hpp) and the ECU's output stage
// (ecu/ecu_app.hpp), which applies it to every ACCEL_CMD it sends.
#pragma once

#include <cstdint>

#include "ztrack/math/scalar.hpp"

namespace ztrack {
namespace app {

/// At or below this |speed| (m/s, one LSB of VEHICLE_SPEED) a vehicle counts as standing still
/// for a change of gear.
constexpr double kGearStandstill_m_s = 1e-3;

/// While the measured speed v is beyond kGearStandstill in the direction opposite to `gear`,
/// the gear of the motion is kept and the acceleration (signed dv/dt) may only brake it
/// (a <= 0 moving forward, a >= 0 reversing): so never a reverse request or a reverse
/// acceleration while moving forward, nor the converse. Otherwise (gear, a) pass unchanged; a
/// gear other than -1 is +1. True if it intervened. Cost: two compares.
template <class S>
bool gear_interlock(S v_m_s, std::int8_t& gear, S& accel_m_s2) {
  gear = gear < 0 ? std::int8_t(-1) : std::int8_t(1);
  const S tol = static_cast<S>(kGearStandstill_m_s);
  if (gear < 0 && v_m_s > tol) {
    gear = 1;
    accel_m_s2 = m::min(accel_m_s2, S(0));
    return true;
  }
  if (gear > 0 && v_m_s < -tol) {
    gear = -1;
    accel_m_s2 = m::max(accel_m_s2, S(0));
    return true;
  }
  return false;
}

}  // namespace app
}  // namespace ztrack
