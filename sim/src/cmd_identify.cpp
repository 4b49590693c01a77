// `ztrack-sim identify LOG [--out FILE]`: the fitted dead time and lag of each actuator
// channel of a recorded run (sim/include/ztrack/sim/identify.hpp, docs/actuator-dynamics.md).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include "ztrack/cli/cli.hpp"
#include "ztrack/sim/identify.hpp"

namespace ztrack {
namespace sim {

int identify_main(int argc, char** argv) {
  std::string log_path, out_path;
  CLI::App app{"fit each actuator channel's dead time and lag to a log.csv", "ztrack-sim identify"};
  app.add_option("log", log_path, "log.csv of a run (ztrack-sim run / compare)")->required();
  app.add_option("--out", out_path, "write the fit as a controller.actuator_model JSON object");
  if (const int rc = cli::parse(app, argc, argv, "ztrack-sim identify"); rc >= 0) return rc;
  ChannelLog steer, accel;
  std::string err;
  if (!read_channel_logs(log_path, steer, accel, err)) {
    std::cerr << err << "\n";
    return 1;
  }
  const ChannelFit fs = fit_channel(steer, servo_cost);
  const ChannelFit fa = fit_channel(accel, increment_cost);
  const auto show = [](const char* name, const char* unit, const ChannelFit& f) {
    if (!f.ok) {
      std::printf("%s: not identifiable (no variation in the command or too few samples)\n", name);
      return;
    }
    std::printf("%s: dead time %.3f s, lag %.3f s (RMS residual %.2e %s per step, RMS increment %.2e, %zu steps)\n",
                name, f.delay_s, f.tau_s, f.rms_residual, unit, f.rms_increment, f.samples);
  };
  show("steering", "rad", fs);
  show("acceleration", "m/s", fa);
  if (!out_path.empty()) {
    std::ofstream o(out_path, std::ios::binary);
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "{\"delay_steer_s\": %.3f, \"tau_steer_s\": %.3f, \"delay_accel_s\": %.3f, \"tau_accel_s\": %.3f}\n",
                  fs.delay_s, fs.tau_s, fa.delay_s, fa.tau_s);
    o << buf;
    if (!o) {
      std::cerr << "ztrack-sim: cannot write " << out_path << "\n";
      return 1;
    }
  }
  return fs.ok || fa.ok ? 0 : 2;
}

}  // namespace sim
}  // namespace ztrack
