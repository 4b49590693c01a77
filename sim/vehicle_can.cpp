// `ztrack-sim vehicle --can IFACE --scenario FILE [--out DIR] ...`: the simulated vehicle
// on a SocketCAN bus, closing the loop with a separate ztrack-ecu process.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "vehicle_can_node.hpp"
#include "ztrack/platform/linux/error_frame.hpp"
#include "ztrack/platform/linux/fixed_rate_loop.hpp"
#include "ztrack/platform/linux/process_cli.hpp"
#include "ztrack/platform/linux/socket_can_bus.hpp"
#include "ztrack/sim/output.hpp"
#include "ztrack/sim/reference_build.hpp"
#include "ztrack/sim/scenario.hpp"
#include "ztrack/sim/vehicle_mode.hpp"

namespace {

const char* const kVehicleUsage =
    "usage: ztrack-sim vehicle --can IFACE --scenario FILE [--out DIR] [--duration S] [--rate HZ]\n"
    "                          [--stop-state-at S] [--engage-timeout S] [--tick-us US] [--lead-us US]\n"
    "  --rate HZ must equal ztrack-ecu's --rate if that is given (publication period = ECU period).\n"
    "  The simulated vehicle on CAN: sends ENGAGE_REQUEST, VEHICLE_STATE, POSE_XY/POSE_HEADING,\n"
    "  follows STEERING_CMD/ACCEL_CMD. Exit 0 if the ECU engaged, 2 if it never did (or bad\n"
    "  usage), 1 on set-up or I/O failure.\n";

class VehicleTask final : public ztrack::platform::PeriodicTask {
 public:
  VehicleTask(ztrack::sim::VehicleCanNode& node, ztrack::platform::SocketCanBus& bus, std::int64_t period_us)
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
  ztrack::platform::SocketCanBus& bus_;
  std::int64_t period_us_;
  ztrack::sim::VehiclePhase last_phase_{ztrack::sim::VehiclePhase::WaitReady};
  ztrack::hal::BusState last_bus_{ztrack::hal::BusState::Ok};
};

}  // namespace

int ztrack_sim_vehicle_main(int argc, char** argv) {
  using namespace ztrack;
  std::string iface, scenario_path, out_dir;
  sim::VehicleCanOptions vo;
  double tick_us = 1000.0;
  double rate_hz = 0.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    double v = 0.0;
    if (a == "--can" && has_value) {
      iface = argv[++i];
    } else if (a == "--scenario" && has_value) {
      scenario_path = argv[++i];
    } else if (a == "--out" && has_value) {
      out_dir = argv[++i];
    } else if (a == "--duration" && has_value && platform::parse_number(argv[i + 1], v) && v > 0) {
      vo.duration_s = v;
      ++i;
    } else if (a == "--stop-state-at" && has_value && platform::parse_number(argv[i + 1], v) && v >= 0) {
      vo.stop_state_at_s = v;
      ++i;
    } else if (a == "--engage-timeout" && has_value && platform::parse_number(argv[i + 1], v) && v > 0) {
      vo.engage_timeout_s = v;
      ++i;
    } else if (a == "--tick-us" && has_value && platform::parse_number(argv[i + 1], v) && v >= 100 && v <= 10000) {
      tick_us = v;
      ++i;
    } else if (a == "--rate" && has_value && platform::parse_number(argv[i + 1], v) && v > 0) {
      rate_hz = v;
      ++i;
    } else if (a == "--lead-us" && has_value && platform::parse_number(argv[i + 1], v) && v >= 0 && v <= 1e6) {
      vo.lead_us = static_cast<std::int64_t>(v);
      ++i;
    } else if (a == "-h" || a == "--help") {
      std::fputs(kVehicleUsage, stdout);
      return 0;
    } else {
      std::fprintf(stderr, "ztrack-sim vehicle: bad argument '%s'\n%s", a.c_str(), kVehicleUsage);
      return 2;
    }
  }
  if (iface.empty() || scenario_path.empty()) {
    std::fprintf(stderr, "ztrack-sim vehicle: --can and --scenario are required\n%s", kVehicleUsage);
    return 2;
  }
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
  platform::SocketCanBus bus;
  const Status os = bus.open(iface.c_str());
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
