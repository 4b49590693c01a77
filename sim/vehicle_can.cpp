// `ztrack-sim vehicle --can IFACE --scenario FILE [--out DIR] ...`: the simulated vehicle
// on a SocketCAN bus, closing the loop with a separate ztrack-ecu process.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "vehicle_can_node.hpp"
#include "ztrack/cli/cli.hpp"
#include "ztrack/platform/linux/candump_log.hpp"
#include "ztrack/platform/linux/error_frame.hpp"
#include "ztrack/platform/linux/fixed_rate_loop.hpp"
#include "ztrack/platform/linux/process_cli.hpp"
#include "ztrack/platform/linux/socket_can_bus.hpp"
#include "ztrack/sim/commands.hpp"
#include "ztrack/sim/output.hpp"
#include "ztrack/sim/reference_build.hpp"
#include "ztrack/sim/scenario.hpp"

namespace {

class VehicleTask final : public ztrack::platform::PeriodicTask {
 public:
  VehicleTask(ztrack::sim::VehicleCanNode& node, ztrack::hal::CanBus& bus, std::int64_t period_us)
      : node_(node), bus_(bus), period_us_(period_us) {}
  const char* name() const override { return "ztrack-sim vehicle"; }
  std::int64_t period_us() const override { return period_us_; }
  bool step(std::int64_t now_us) override {
    bus_.service(now_us);
    const bool more = node_.tick(now_us, bus_);
    if (bus_.state() != last_bus_) {
      std::fprintf(stderr, "ztrack-sim vehicle: bus %s -> %s%s%s\n", ztrack::platform::to_string(last_bus_),
                   ztrack::platform::to_string(bus_.state()), bus_.last_error()[0] ? ": " : "", bus_.last_error());
      last_bus_ = bus_.state();
    }
    if (node_.phase() != last_phase_) {
      std::fprintf(stderr, "ztrack-sim vehicle: %s -> %s\n", ztrack::sim::to_string(last_phase_),
                   ztrack::sim::to_string(node_.phase()));
      last_phase_ = node_.phase();
    }
    return more;
  }

 private:
  ztrack::sim::VehicleCanNode& node_;
  ztrack::hal::CanBus& bus_;
  std::int64_t period_us_;
  ztrack::sim::VehiclePhase last_phase_{ztrack::sim::VehiclePhase::WaitReady};
  ztrack::hal::BusState last_bus_{ztrack::hal::BusState::Ok};
};

}  // namespace

namespace ztrack {
namespace sim {

int vehicle_main(int argc, char** argv) {
  constexpr const char* kProgram = "ztrack-sim vehicle";
  std::string iface, scenario_path, out_dir, candump;
  sim::VehicleCanOptions vo;
  double tick_us = 1000.0;
  double rate_hz = 0.0;
  double lead_us = static_cast<double>(vo.lead_us);
  CLI::App app{"The simulated vehicle on CAN: sends ENGAGE_REQUEST, VEHICLE_STATE, POSE_XY/POSE_HEADING, follows "
               "STEERING_CMD/ACCEL_CMD. Exit 0 if the ECU engaged, 2 if it never did (or bad usage), 1 on set-up "
               "or I/O failure.",
               "ztrack-sim vehicle"};
  app.add_option("--can", iface, "SocketCAN interface (vcan0, can0)");
  app.add_option("--scenario", scenario_path, "SCENARIO.json: vehicle, initial state, noise, reference");
  app.add_option("--out", out_dir, "write log.csv and summary.json here");
  app.add_option("--candump", candump, "candump -L log of the frames the vehicle received (R) and sent (T)");
  cli::add_number(app, "--duration", vo.duration_s, {0.0, 1e300, true, "> 0"}, "seconds of tracking, then stop");
  cli::add_number(app, "--stop-state-at", vo.stop_state_at_s, {0.0, 1e300, false, ">= 0"},
                  "stop VEHICLE_STATE this long after engagement");
  cli::add_number(app, "--engage-timeout", vo.engage_timeout_s, {0.0, 1e300, true, "> 0"},
                  "give up if the ECU has not engaged by then (s)");
  cli::add_number(app, "--tick-us", tick_us, {100.0, 10000.0, false, "in [100, 10000]"}, "vehicle loop period (us)");
  cli::add_number(app, "--rate", rate_hz, {1.0, 10000.0, false, "in [1, 10000] Hz"},
                  "publication rate in Hz; must equal ztrack-ecu's rate (default: the scenario's)");
  cli::add_number(app, "--lead-us", lead_us, {0.0, 1e6, false, "in [0, 1e6]"},
                  "publish this long before the ECU's activation");
  if (const int rc = cli::parse(app, argc, argv, kProgram); rc >= 0) return rc;
  vo.lead_us = static_cast<std::int64_t>(lead_us);
  if (iface.empty() || scenario_path.empty()) return cli::usage_error(kProgram, "--can and --scenario are required");
  std::string err;
  sim::Scenario s;
  if (!sim::load_scenario(scenario_path, s, err) || (rate_hz > 0 && !sim::set_rate(s, rate_hz, err))) {
    std::fprintf(stderr, "ztrack-sim vehicle: %s\n", err.c_str());
    return 2;
  }
  auto ref = std::make_unique<sim::SimTrajectory>();
  if (!sim::build_reference(s, *ref, err)) {
    std::fprintf(stderr, "ztrack-sim vehicle: %s\n", err.c_str());
    return 2;
  }
  vo.ecu_period_us = s.app.period_us;
  vo.publish_period_us = s.app.period_us;
  if (vo.lead_us >= vo.ecu_period_us) vo.lead_us = vo.ecu_period_us / 3;
  sim::VehicleCanNode node;
  if (!node.configure(s, *ref, vo, err)) {
    std::fprintf(stderr, "ztrack-sim vehicle: %s\n", err.c_str());
    return 2;
  }
  platform::SocketCanBus can_bus;
  platform::CandumpWriter dump;
  if (!candump.empty() && !dump.open(candump, err)) {
    std::fprintf(stderr, "ztrack-sim vehicle: %s\n", err.c_str());
    return 1;
  }
  platform::RecordingCanBus recording(can_bus, dump, iface.c_str());
  hal::CanBus& bus = candump.empty() ? static_cast<hal::CanBus&>(can_bus) : recording;
  const Status os = can_bus.open(iface.c_str());
  if (os != Status::Ok) {
    std::fprintf(stderr, "ztrack-sim vehicle: cannot open %s: %s (%s)\n", iface.c_str(), bus.last_error(),
                 to_string(os));
    return 1;
  }
  if (node.set_filters(bus) != Status::Ok) {
    std::fprintf(stderr, "ztrack-sim vehicle: cannot set CAN filters: %s\n", bus.last_error());
    return 1;
  }
  if (!platform::install_stop_signals()) {
    std::fprintf(stderr, "ztrack-sim vehicle: cannot install the SIGINT/SIGTERM handlers: %s\n", std::strerror(errno));
    return 1;
  }

  VehicleTask task(node, bus, static_cast<std::int64_t>(tick_us));
  platform::LoopOptions lo;
  lo.fifo_priority = 40;
  platform::FixedRateLoop loop(task, lo);
  loop.setup_realtime();
  std::fprintf(stderr, "ztrack-sim vehicle: %s on %s, tick %.0f us, publish every %lld us, lead %lld us\n",
               s.name.c_str(), iface.c_str(), tick_us, static_cast<long long>(vo.publish_period_us),
               static_cast<long long>(vo.lead_us));
  loop.run(platform::stop_flag());
  loop.print_stats();
  if (dump.is_open() && !dump.close()) std::fprintf(stderr, "ztrack-sim vehicle: writing %s failed\n", candump.c_str());

  const sim::Summary sum = node.summary();
  const auto& c = node.counters();
  std::printf("ztrack-sim vehicle: %s; engaged %s, end: %s; %zu tracking rows, final error %.4f m, "
              "max error last 5 s %.4f m, rms %.4f m; tx %llu (failed %llu), rx %llu (bad CRC %llu), "
              "stale-command ticks %llu\n",
              platform::stop_requested() ? "stopped by signal" : "run over", node.engaged() ? "yes" : "no",
              node.end_reason().empty() ? "-" : node.end_reason().c_str(), node.rows().size(), sum.final_error_m,
              sum.max_error_last_5s_m, sum.rms_error_m, static_cast<unsigned long long>(c.tx),
              static_cast<unsigned long long>(c.tx_failed), static_cast<unsigned long long>(c.rx),
              static_cast<unsigned long long>(c.rx_bad_crc), static_cast<unsigned long long>(c.stale_command_ticks));
  std::fflush(stdout);
  if (!out_dir.empty()) {
    if (!sim::make_dirs(out_dir) || !sim::write_log_csv(out_dir + "/log.csv", node.rows()) ||
        !sim::write_summary_json(out_dir + "/summary.json", sum, s)) {
      std::fprintf(stderr, "ztrack-sim vehicle: cannot write %s/log.csv or summary.json\n", out_dir.c_str());
      return 1;
    }
  }
  return node.engaged() ? 0 : 2;
}

}  // namespace sim
}  // namespace ztrack
