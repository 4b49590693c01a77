// Identification of the actuators' dead time and lag from a recorded run (`ztrack-sim
// identify LOG`, docs/actuator-dynamics.md): per channel, the dead time d and the lag tau of
// the model of loop::BicyclePlant, fitted to a log.csv with a step or chirp in the command.
//
// Model of a channel: the command u (held from each row's time to the next) acts d later
// through the lag, w' = (u(t - d) - w) / tau (w = 0 and u = 0 before the log), and the
// measured y integrates w: the steering angle integrates the actual steering rate (command:
// steer_rate_rad_s), the speed the actual acceleration (command: accel_m_s2). The fit
// minimises the squared difference of the measured and modelled increments of y over each
// row interval (increments, so that an error does not integrate over the log; the steering
// channel by its servo from each measured angle, servo_cost, which also covers the rate
// limit and the end stops): a grid over d and tau (20 ms), then 1 ms around the best point.
#pragma once

#include <string>
#include <vector>

namespace ztrack {
namespace sim {

/// One channel's samples: row times, the command held from each, the measured integral.
struct ChannelLog {
  std::vector<double> t_s, u, y;
  std::vector<bool> use;  ///< increments that count (the speed channel skips standstill)
};

/// The fitted dead time and lag of one channel.
struct ChannelFit {
  bool ok{false};             ///< false: too few samples or no variation in the command
  double delay_s{0.0};
  double tau_s{0.0};
  double rms_residual{0.0};   ///< RMS of the increment residuals at the fit (units of y)
  double rms_increment{0.0};  ///< RMS of the measured increments (for scale)
  std::size_t samples{0};
};

/// Sum of squared increment residuals of the channel model (d, tau) on `log`.
double increment_cost(const ChannelLog& log, double delay_s, double tau_s, std::size_t* n = nullptr);

/// Sum of squared one-interval prediction errors of the steering servo (d, tau) on `log`: from
/// each row's measured angle, the servo phi' = clip((phi_c - phi) / tau) toward the setpoint
/// phi_c (the integral of the delayed commands), its rate and angle limits the largest seen
/// in the log; this one follows the servo through rate saturation and the end stops.
double servo_cost(const ChannelLog& log, double delay_s, double tau_s, std::size_t* n = nullptr);

/// A channel's cost function (increment_cost, servo_cost).
using ChannelCost = double (*)(const ChannelLog&, double, double, std::size_t*);

/// Fits d and tau in [0, 1] s to one channel (header) with the given cost.
ChannelFit fit_channel(const ChannelLog& log, ChannelCost cost);

/// Both channels of a log.csv written by ztrack-sim (columns t_s, v_m_s, steer_rad,
/// steer_rate_rad_s, accel_m_s2); false with a message if the file cannot be read.
bool read_channel_logs(const std::string& path, ChannelLog& steer, ChannelLog& accel, std::string& error);

/// `ztrack-sim identify LOG [--out FILE]`: prints each channel's fit; --out writes the fit as
/// a controller.actuator_model JSON object. Exit code (0, 1 unreadable, 2 bad usage or no fit).
int identify_main(int argc, char** argv);

}  // namespace sim
}  // namespace ztrack
