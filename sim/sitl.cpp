// `ztrack-sim sitl --config ECU.json --scenario SCENARIO.json [--out DIR] [--log CSV]
//  [--duration S] [--error-limit M]`: software in the loop. The ECU program's application
// and loop (ztrack_ecu_program: EcuStack from the ECU configuration, EcuTask in a
// FixedRateLoop on the real-time clock, exactly as ztrack-ecu runs them) against the
// simulated vehicle (VehicleCanNode, from the scenario), wired over an in-memory loopback
// bus instead of SocketCAN (frames stamped with CLOCK_MONOTONIC at delivery). The vehicle is ticked in 1 ms steps before each ECU
// activation. The two files must describe the same run (sim::disagreement). The loop's
// jitter statistics at exit are the figures of docs/linux-platform.md.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "vehicle_can_node.hpp"
#include "ztrack/cli/cli.hpp"
#include "ztrack/config/ecu_config.hpp"
#include "ztrack/ecu_program/ecu_stack.hpp"
#include "ztrack/ecu_program/ecu_task.hpp"
#include "ztrack/hal/loopback_bus.hpp"
#include "ztrack/platform/linux/fixed_rate_loop.hpp"
#include "ztrack/platform/linux/linux_clock.hpp"
#include "ztrack/platform/linux/process_cli.hpp"
#include "ztrack/sim/commands.hpp"
#include "ztrack/sim/ecu_config_from_scenario.hpp"
#include "ztrack/sim/output.hpp"
#include "ztrack/sim/reference_build.hpp"
#include "ztrack/sim/scenario.hpp"

namespace ztrack {
namespace sim {

namespace {

constexpr const char* kProgram = "ztrack-sim sitl";
constexpr std::int64_t kVehicleTickUs = 1000;

/// One activation: the vehicle catches up to now in 1 ms ticks, then the ECU task runs.
/// Ends when the ECU task ends, or when the vehicle is done and the ECU has let go.
class SitlTask final : public platform::PeriodicTask {
 public:
  SitlTask(ecu_program::EcuTask& ecu, VehicleCanNode& vehicle, hal::CanBus& vehicle_bus)
      : ecu_(ecu), vehicle_(vehicle), vbus_(vehicle_bus) {}
  const char* name() const override { return kProgram; }
  std::int64_t period_us() const override { return ecu_.period_us(); }
  bool step(std::int64_t now_us) override {
    const std::int64_t from = last_us_ < 0 ? now_us - ecu_.period_us() : last_us_;
    for (std::int64_t t = from + kVehicleTickUs; t <= now_us; t += kVehicleTickUs) {
      if (!vehicle_done_) vehicle_done_ = !vehicle_.tick(t, vbus_);
    }
    last_us_ = now_us;
    const bool more = ecu_.step(now_us);
    return more && !(vehicle_done_ && !ecu_.in_control());
  }

 private:
  ecu_program::EcuTask& ecu_;
  VehicleCanNode& vehicle_;
  hal::CanBus& vbus_;
  std::int64_t last_us_{-1};
  bool vehicle_done_{false};
};

}  // namespace

int sitl_main(int argc, char** argv) {
  std::string config_path, scenario_path, out_dir, log_path;
  double duration_s = 0.0, error_limit_m = 0.0;
  CLI::App app{"Software in the loop: ztrack-ecu's application and fixed-rate loop against the simulated vehicle "
               "over an in-memory loopback bus. Exit 0 if the ECU engaged, 2 if it never did (or bad usage), "
               "1 on set-up or I/O failure.",
               kProgram};
  app.add_option("--config", config_path, "ECU configuration (docs/ecu-config.md)");
  app.add_option("--scenario", scenario_path, "scenario of the simulated vehicle (must describe the same run)");
  app.add_option("--out", out_dir, "write the vehicle's log.csv and summary.json here");
  app.add_option("--log", log_path, "the ECU's per-step CSV (as ztrack-ecu --log)");
  cli::add_number(app, "--duration", duration_s, {0.0, 1e9, true, "in (0, 1e9] s"},
                  "stop the ECU (as on SIGTERM) after S seconds");
  cli::add_number(app, "--error-limit", error_limit_m, {0.0, 1e300, true, "> 0"},
                  "tracking error in m that trips SAFE_STOP (default: the config's)");
  if (const int rc = cli::parse(app, argc, argv, kProgram); rc >= 0) return rc;
  if (config_path.empty() || scenario_path.empty()) {
    return cli::usage_error(kProgram, "--config and --scenario are required");
  }

  std::string err;
  config::EcuProgramConfig cfg;
  Scenario s;
  if (!config::load_ecu_config(config_path, cfg, err) || !load_scenario(scenario_path, s, err)) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return 2;
  }
  if (const std::string diff = disagreement(s, cfg); !diff.empty()) {
    std::fprintf(stderr, "%s: %s and %s describe different runs: %s\n", kProgram, config_path.c_str(),
                 scenario_path.c_str(), diff.c_str());
    return 2;
  }
  if (error_limit_m > 0) cfg.tracking_error_limit_m = error_limit_m;
  ecu_program::EcuStack stack;
  if (!ecu_program::build_ecu_stack(cfg, stack, err)) {
    std::fprintf(stderr, "%s: %s\n", kProgram, err.c_str());
    return 2;
  }
  auto ref = std::make_unique<SimTrajectory>();
  if (!build_reference(s, *ref, err)) {
    std::fprintf(stderr, "%s: %s\n", kProgram, err.c_str());
    return 2;
  }
  // frames are stamped at delivery on the loop's clock, as SocketCAN stamps them on receipt
  static const platform::LinuxClock clock;
  static hal::LoopbackLink<256> link(clock);
  VehicleCanNode vehicle;
  VehicleCanOptions vo;
  vo.ecu_period_us = cfg.app.period_us;
  vo.publish_period_us = cfg.app.period_us;
  vo.lead_us = cfg.app.period_us * 3 / 10;
  if (!vehicle.configure(s, *ref, vo, err) || vehicle.set_filters(link.b()) != Status::Ok) {
    std::fprintf(stderr, "%s: vehicle: %s\n", kProgram, err.c_str());
    return 2;
  }
  if (ecu_program::set_ecu_filters(link.a()) != Status::Ok) {
    std::fprintf(stderr, "%s: cannot set the ECU's receive filters\n", kProgram);
    return 1;
  }
  std::FILE* log = nullptr;
  if (!log_path.empty() && (log = ecu_program::open_step_log(log_path, err)) == nullptr) {
    std::fprintf(stderr, "%s: %s\n", kProgram, err.c_str());
    return 1;
  }
  if (!platform::install_stop_signals()) {
    std::fprintf(stderr, "%s: cannot install the SIGINT/SIGTERM handlers: %s\n", kProgram, std::strerror(errno));
    return 1;
  }
  std::fprintf(stderr, "%s: config %s + scenario %s: %s at %.1f Hz, trajectory %.2f m / %.2f s, track for %.2f s\n",
               kProgram, cfg.name.c_str(), s.name.c_str(), app::to_string(cfg.app.controller),
               1e6 / static_cast<double>(cfg.app.period_us), stack.trajectory->length_m(),
               stack.trajectory->duration_s(), cfg.tracking_s);

  ecu_program::EcuTask ecu_task(*stack.ecu, link.a(), cfg.app.period_us, cfg.shutdown_max_us, log,
                                "ztrack-ecu");
  if (duration_s > 0) ecu_task.set_deadline(static_cast<std::int64_t>(duration_s * 1e6));
  SitlTask task(ecu_task, vehicle, link.b());
  platform::FixedRateLoop loop(task);
  ecu_task.set_loop(&loop);
  loop.setup_realtime();
  loop.run(nullptr);  // the tasks end the loop (the ECU after its safe stop)
  if (log != nullptr) std::fclose(log);
  loop.print_stats();
  ecu_task.print_summary(stderr);
  const Summary vs = vehicle.summary();
  std::printf("%s: vehicle engaged %s, end: %s; %zu tracking rows, final error %.4f m, max error last 5 s %.4f m, "
              "rms %.4f m\n",
              kProgram, vehicle.engaged() ? "yes" : "no", vehicle.end_reason().empty() ? "-" : vehicle.end_reason().c_str(),
              vehicle.rows().size(), vs.final_error_m, vs.max_error_last_5s_m, vs.rms_error_m);
  std::fflush(stdout);
  if (!out_dir.empty()) {
    if (!make_dirs(out_dir) || !write_log_csv(out_dir + "/log.csv", vehicle.rows()) ||
        !write_summary_json(out_dir + "/summary.json", vs, s)) {
      std::fprintf(stderr, "%s: cannot write %s/log.csv or summary.json\n", kProgram, out_dir.c_str());
      return 1;
    }
  }
  return vehicle.engaged() ? 0 : 2;
}

}  // namespace sim
}  // namespace ztrack
