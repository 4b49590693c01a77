// The paper's closed loop on the Cortex-M3 (issue 14): the controller translation unit
// (src/loop_control.cpp: the path as a generated constant table, CcTrajectory and
// TrackingController, all in the Q31.32 Scalar, nm-checked: no floating point) and the plant translation
// unit (src/loop_plant.cpp: kinematic bicycle, RK4 in double, soft-float on the M3) talk through
// raw Q31.32 integers only, so no floating-point value crosses into the controller's object.
#pragma once

#include <cstdint>

namespace ztrack_fw_m3 {

/// Plant measurement as Q31.32 raw values (x, y, psi, v, steering angle).
struct LoopMeasurement {
  std::int64_t x_raw, y_raw, psi_raw, v_raw, steer_raw;
};
/// Controller output as Q31.32 raw values, its Status and the fixed-point flags of the step.
struct LoopCommand {
  std::int64_t accel_raw, steer_rate_raw, steer_raw, error_raw;
  std::uint8_t status;
  std::uint32_t fixed_flags;
};

/// Loads the paper's CC path from its table (planned in double on the host, quantised to Q31.32:
/// paper_path_table.hpp), builds the 5 m/s trajectory and starts the zero-error
/// eps app (midpoint, 100 Hz); returns the first non-Ok Status as an int (0 = Ok) and the segment count.
int loop_setup(int& segments);
/// One TrackingController<Fixed>::step at t_us (clears and reports the fixed-point flags).
LoopCommand loop_step(std::int64_t t_us, const LoopMeasurement& m);

/// Plant at the paper's start state (-5, -8, 0.3 rad, 1 m/s, steering 0).
void plant_reset();
/// Current plant state, rounded to Q31.32.
LoopMeasurement plant_measure();
/// Holds (a, xi) of cmd over one 10 ms period: 10 RK4 sub-steps, steering clamped to +-0.6 rad.
/// Trigonometry by the fixed-point primitives (converted), so the plant is bit-identical on
/// every IEEE double target. Returns false if the state is not finite.
bool plant_advance(const LoopCommand& cmd);

}  // namespace ztrack_fw_m3
