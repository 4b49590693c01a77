// ztrack-ecu --can IFACE --scenario FILE [--rate HZ] [--log CSV] [--duration S] [--no-can]
//
// The vehicle-controller ECU as a Linux process: plans the scenario's CC trajectory at
// start-up, then runs the ECU application step (ecu/ecu_app.hpp) in a fixed-rate loop
// on SocketCAN: poll frames, EcuApp::step, send frames. SIGINT/SIGTERM end it cleanly:
// the ECU application's local safe-stop input is set (EcuApp::request_safe_stop(SHUTDOWN)),
// so while the vehicle is under control the supervisor goes SAFE_STOP -> standstill -> INIT
// and never engages again; after standstill or at most 5 s the process prints the loop
// jitter and a summary line and exits. --no-can runs the same loop on an in-memory
// loopback bus with the simulated vehicle in-process (jitter measurement without CAN).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "ecu_scenario_config.hpp"
#include "vehicle_can_node.hpp"
#include "ztrack/app/tracking_controller_instances.hpp"
#include "ztrack/ecu/ecu_app_instances.hpp"
#include "ztrack/can/messages.hpp"
#include "ztrack/ecu/ecu_app.hpp"
#include "ztrack/hal/loopback_bus.hpp"
#include "ztrack/platform/linux/error_frame.hpp"
#include "ztrack/platform/linux/fixed_rate_loop.hpp"
#include "ztrack/platform/linux/process_cli.hpp"
#include "ztrack/platform/linux/socket_can_bus.hpp"
#include "ztrack/sim/reference_build.hpp"
#include "ztrack/sim/scenario.hpp"

namespace {

using namespace ztrack;
using Traj = sim::SimTrajectory;
using Ctl = app::HostTrackingController<double>;
using Ecu = ecu::HostEcuApp<double>;  // compiled once in ztrack_app_instances
static_assert(sim::kPathCapacity == app::kHostPathCapacity, "the ECU uses the compiled instances");

const char* const kUsage =
    "usage: ztrack-ecu --can IFACE --scenario FILE [--rate HZ] [--log CSV] [--duration S] [--error-limit M]\n"
    "       ztrack-ecu --no-can --scenario FILE [--rate HZ] [--log CSV] [--duration S]\n"
    "  --can IFACE   SocketCAN interface (e.g. vcan0, can0)\n"
    "  --rate HZ     control rate (default: the scenario's rate_hz)\n"
    "  --log CSV     one row per control step: state, commands, sent frames\n"
    "  --duration S  stop (as on SIGTERM) after S seconds\n"
    "  --error-limit M  tracking error that trips SAFE_STOP (default max(2, 2 x start offset + 2) m)\n"
    "  --no-can      in-memory loopback bus with the simulated vehicle in-process\n"
    "SIGINT/SIGTERM: safe stop (reason SHUTDOWN, brake to standstill, at most 5 s), then exit 0.\n";

constexpr std::size_t kMaxRx = 64;
constexpr std::int64_t kShutdownMaxUs = 5000000;

struct Args {
  std::string iface, scenario, log;
  double rate_hz{0.0};
  double duration_s{0.0};
  double error_limit_m{0.0};
  bool no_can{false};
};

bool parse(int argc, char** argv, Args& a) {
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const bool v = i + 1 < argc;
    if (s == "--can" && v) {
      a.iface = argv[++i];
    } else if (s == "--scenario" && v) {
      a.scenario = argv[++i];
    } else if (s == "--log" && v) {
      a.log = argv[++i];
    } else if (s == "--rate" && v) {
      if (!platform::parse_number(argv[++i], a.rate_hz) || !(a.rate_hz > 0)) return false;
    } else if (s == "--duration" && v) {
      if (!platform::parse_number(argv[++i], a.duration_s) || !(a.duration_s > 0 && a.duration_s <= 1e9)) return false;
    } else if (s == "--error-limit" && v) {
      if (!platform::parse_number(argv[++i], a.error_limit_m) || !(a.error_limit_m > 0)) return false;
    } else if (s == "--no-can") {
      a.no_can = true;
    } else {
      return false;
    }
  }
  return !a.scenario.empty() && (a.no_can != !a.iface.empty());
}

void hex(const can::Frame& f, char* out) {
  static const char* const d = "0123456789ABCDEF";
  for (std::size_t i = 0; i < f.len; ++i) {
    out[2 * i] = d[f.data[i] >> 4];
    out[2 * i + 1] = d[f.data[i] & 0xF];
  }
  out[2 * f.len] = '\0';
}

/// The ECU activity, one activation per control period.
class EcuTask final : public platform::PeriodicTask {
 public:
  EcuTask(Ecu& ecu, hal::CanBus& bus, platform::SocketCanBus* scan, std::int64_t period_us, std::FILE* log)
      : ecu_(ecu), bus_(bus), scan_(scan), period_us_(period_us), log_(log), last_bus_(bus.state()) {}

  const char* name() const override { return "ztrack-ecu"; }
  std::int64_t period_us() const override { return period_us_; }
  void set_loop(const platform::FixedRateLoop* loop) { loop_ = loop; }
  /// In-process vehicle for --no-can: ticked in 1 ms steps before each ECU step.
  void set_vehicle(sim::VehicleCanNode* v, hal::CanBus* vbus) {
    vehicle_ = v;
    vbus_ = vbus;
  }
  void set_deadline(std::int64_t stop_after_us) { stop_after_us_ = stop_after_us; }

  bool step(std::int64_t now_us) override {
    if (t_first_us_ < 0) t_first_us_ = now_us;
    if (vehicle_ != nullptr) {
      for (std::int64_t t = (last_us_ < 0 ? now_us - period_us_ : last_us_) + 1000; t <= now_us; t += 1000) {
        vehicle_->tick(t, *vbus_);
      }
    }
    last_us_ = now_us;
    if (scan_ != nullptr) {
      const hal::BusState before = scan_->state();
      scan_->service(now_us);
      if (scan_->state() != before) note_bus(now_us, before);
    }
    std::size_t n_rx = 0;
    while (n_rx < kMaxRx && bus_.poll(rx_[n_rx])) ++n_rx;
    if (scan_ != nullptr && scan_->state() != last_bus_) note_bus(now_us, last_bus_);

    const bool by_signal = platform::stop_requested();
    const bool stop_now = by_signal || (stop_after_us_ > 0 && now_us - t_first_us_ >= stop_after_us_);
    if (stop_now && !stopping_) {
      stopping_ = true;
      stop_us_ = now_us;
      std::fprintf(stderr, "ztrack-ecu: t=%.3f s: stop requested (%s) in %s: %s\n", rel(now_us),
                   by_signal ? "signal" : "--duration", ecu::to_string(ecu_.state()),
                   in_control() ? "safe stop (SHUTDOWN), braking to standstill"
                                : "vehicle not under control, exiting");
      // the ECU's local stop input: TRACKING -> SAFE_STOP, READY -> INIT, never engages again
      if (ecu_.request_safe_stop(ecu::Reason::Shutdown) != Status::Ok) {
        std::fprintf(stderr, "ztrack-ecu: safe-stop request refused\n");
      }
    }

    ecu_.set_bus_off(bus_.state() == hal::BusState::BusOff || bus_.state() == hal::BusState::Down);
    if (loop_ != nullptr) ecu_.set_overrun_count(static_cast<std::uint32_t>(loop_->stats().overruns));
    const std::size_t n_tx = ecu_.step(now_us, rx_, n_rx, tx_, Ecu::kMaxTxPerStep);
    char steer_hex[17] = "";
    char accel_hex[17] = "";
    for (std::size_t i = 0; i < n_tx; ++i) {
      if (bus_.send(tx_[i]) == Status::Ok) {
        ++tx_ok_;
        if (tx_[i].id == can::gen::SteeringCmd<double>::kMsg.id) hex(tx_[i], steer_hex);
        if (tx_[i].id == can::gen::AccelCmd<double>::kMsg.id) hex(tx_[i], accel_hex);
      } else {
        ++tx_failed_;
      }
    }
    track(now_us);
    if (log_ != nullptr) {
      const auto& d = ecu_.diagnostics();
      std::fprintf(log_, "%lld,%s,%s,%d,%.9g,%.9g,%d,%d,%.9g,%.9g,%s,%s\n",
                   static_cast<long long>(now_us), ecu::to_string(ecu_.state()), ecu::to_string(ecu_.reason()),
                   d.steer_active ? 1 : 0, d.cmd.steer_rad, d.cmd.steer_rate_rad_s, d.accel_active ? 1 : 0,
                   d.standstill_req ? 1 : 0, d.cmd.accel_m_s2, d.tracking_error_m, steer_hex, accel_hex);
    }
    if (stopping_) {
      if (!in_control()) return false;
      if (now_us - stop_us_ >= kShutdownMaxUs) {
        std::fprintf(stderr, "ztrack-ecu: t=%.3f s: shutdown bound of %.1f s reached in %s\n", rel(now_us),
                     static_cast<double>(kShutdownMaxUs) * 1e-6, ecu::to_string(ecu_.state()));
        return false;
      }
    }
    return true;
  }

  void print_summary(std::FILE* out) const {
    const auto& d = ecu_.diagnostics();
    std::fprintf(out,
                 "ztrack-ecu summary: states %s; faults %u; final state %s (reason %s); final tracking error "
                 "%.4f m (last TRACKING step), max %.4f m; %u steps, %u TRACKING; rx %u (rejected %u, unknown %u), "
                 "tx %llu (failed %llu)",
                 visited_, faults_, ecu::to_string(ecu_.state()), ecu::to_string(ecu_.reason()), final_error_m_,
                 max_error_m_, d.steps, d.controller_steps, d.rx_frames, d.rx_rejected, d.rx_unknown,
                 static_cast<unsigned long long>(tx_ok_), static_cast<unsigned long long>(tx_failed_));
    if (scan_ != nullptr) {
      const auto& c = scan_->counters();
      std::fprintf(out, "; bus %s, down events %llu, reopens %llu, kernel rx drops %llu",
                   platform::to_string(scan_->state()), static_cast<unsigned long long>(c.down_events),
                   static_cast<unsigned long long>(c.reopens), static_cast<unsigned long long>(c.rx_kernel_drops));
    }
    std::fprintf(out, "\n");
  }

 private:
  double rel(std::int64_t now_us) const { return static_cast<double>(now_us - t_first_us_) * 1e-6; }
  bool in_control() const {
    return ecu_.state() == ecu::SupervisorState::Tracking || ecu_.state() == ecu::SupervisorState::SafeStop;
  }

  void note_bus(std::int64_t now_us, hal::BusState before) {
    std::fprintf(stderr, "ztrack-ecu: t=%.3f s: bus %s -> %s%s%s\n", rel(now_us), platform::to_string(before),
                 platform::to_string(scan_->state()), scan_->last_error()[0] ? ": " : "", scan_->last_error());
    last_bus_ = scan_->state();
  }

  void track(std::int64_t now_us) {
    const ecu::SupervisorState st = ecu_.state();
    const auto& d = ecu_.diagnostics();
    if (st == ecu::SupervisorState::Tracking) {
      final_error_m_ = d.tracking_error_m;
      if (d.tracking_error_m > max_error_m_) max_error_m_ = d.tracking_error_m;
    }
    if (have_state_ && st == last_state_) return;
    const ecu::Reason r = ecu_.reason();
    if (!have_state_) {
      std::fprintf(stderr, "ztrack-ecu: t=%.3f s: state %s\n", rel(now_us), ecu::to_string(st));
    } else {
      std::fprintf(stderr, "ztrack-ecu: t=%.3f s: %s -> %s (reason %s; pose %s, vehicle state %s, engage %s)\n",
                   rel(now_us), ecu::to_string(last_state_), ecu::to_string(st), ecu::to_string(r),
                   d.pose_fresh ? "ok" : "stale", d.vehicle_state_fresh ? "ok" : "stale",
                   d.engage_fresh ? "ok" : "stale");
      if (st == ecu::SupervisorState::SafeStop || st == ecu::SupervisorState::Fault) {
        std::fprintf(stderr, "ztrack-ecu: t=%.3f s: %s because %s%s\n", rel(now_us), ecu::to_string(st),
                     ecu::to_string(r), ecu::is_fault(r) ? " (fault)" : "");
        if (ecu::is_fault(r) && st == ecu::SupervisorState::SafeStop) ++faults_;
      }
    }
    std::size_t len = std::strlen(visited_);
    std::snprintf(visited_ + len, sizeof visited_ - len, "%s%s", len ? ">" : "", ecu::to_string(st));
    last_state_ = st;
    have_state_ = true;
  }

  Ecu& ecu_;
  hal::CanBus& bus_;
  platform::SocketCanBus* scan_;
  std::int64_t period_us_;
  std::FILE* log_;
  const platform::FixedRateLoop* loop_{nullptr};
  sim::VehicleCanNode* vehicle_{nullptr};
  hal::CanBus* vbus_{nullptr};
  can::Frame rx_[kMaxRx]{};
  can::Frame tx_[Ecu::kMaxTxPerStep]{};
  std::int64_t t_first_us_{-1};
  std::int64_t last_us_{-1};
  std::int64_t stop_after_us_{0};
  bool stopping_{false};
  std::int64_t stop_us_{0};
  hal::BusState last_bus_{hal::BusState::Ok};  // set from the bus in the constructor
  bool have_state_{false};
  ecu::SupervisorState last_state_{ecu::SupervisorState::Init};
  char visited_[512]{};
  unsigned faults_{0};
  double final_error_m_{0.0};
  double max_error_m_{0.0};
  unsigned long long tx_ok_{0};
  unsigned long long tx_failed_{0};
};

}  // namespace

int main(int argc, char** argv) {
  Args a;
  if (!parse(argc, argv, a)) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  std::string err;
  static sim::Scenario s;
  if (!sim::load_scenario(a.scenario, s, err) || (a.rate_hz > 0 && !sim::set_rate(s, a.rate_hz, err))) {
    std::fprintf(stderr, "ztrack-ecu: %s\n", err.c_str());
    return 2;
  }
  // Plan at start-up: CC-Dubins through the waypoints, time-indexed at the scenario speed.
  auto traj = std::make_unique<Traj>();
  if (!sim::build_reference(s, *traj, err)) {
    std::fprintf(stderr, "ztrack-ecu: planning failed: %s\n", err.c_str());
    return 2;
  }
  auto ctl = std::make_unique<Ctl>();
  Status st = ctl->configure(s.app);
  auto ecu_app = std::make_unique<Ecu>(*ctl);
  const ecu::EcuConfig<double> ecfg = platform::ecu_config_for(s, *traj, a.error_limit_m);
  if (st == Status::Ok) st = ecu_app->configure(ecfg);
  if (st == Status::Ok) {
    st = ecu_app->load_trajectory(*traj, static_cast<std::int64_t>(std::llround(s.duration_s * 1e6)));
  }
  if (st != Status::Ok) {
    std::fprintf(stderr, "ztrack-ecu: configuration rejected: %s\n", to_string(st));
    return 2;
  }
  std::fprintf(stderr, "ztrack-ecu: scenario %s: %s at %.1f Hz, trajectory %.2f m / %.2f s, track for %.2f s, "
               "tracking-error trip %.2f m\n",
               s.name.c_str(), app::to_string(s.app.controller), 1e6 / static_cast<double>(s.app.period_us),
               traj->length_m(), traj->duration_s(), s.duration_s, ecfg.tracking_error_limit_m);

  std::FILE* log = nullptr;
  if (!a.log.empty()) {
    log = std::fopen(a.log.c_str(), "w");
    if (log == nullptr) {
      std::fprintf(stderr, "ztrack-ecu: cannot write %s: %s\n", a.log.c_str(), std::strerror(errno));
      return 1;
    }
    static char buf[1 << 16];
    std::setvbuf(log, buf, _IOFBF, sizeof buf);
    std::fprintf(log, "t_us,state,reason,steer_active,steer_rad,steer_rate_rad_s,accel_active,standstill,"
                      "accel_m_s2,error_m,steer_frame,accel_frame\n");
  }

  const hal::CanFilter consumed[4] = {{can::gen::EngageRequest<double>::kMsg.id, 0x7FFU},
                                      {can::gen::PoseXy<double>::kMsg.id, 0x7FFU},
                                      {can::gen::PoseHeading<double>::kMsg.id, 0x7FFU},
                                      {can::gen::VehicleState<double>::kMsg.id, 0x7FFU}};
  platform::SocketCanBus scan;
  static hal::LoopbackLink<256> link;
  hal::CanBus* bus = nullptr;
  std::unique_ptr<sim::VehicleCanNode> vehicle;
  if (a.no_can) {
    bus = &link.a();
    vehicle = std::make_unique<sim::VehicleCanNode>();
    sim::VehicleCanOptions vo;
    vo.ecu_period_us = s.app.period_us;
    vo.publish_period_us = s.app.period_us;
    vo.lead_us = s.app.period_us * 3 / 10;
    if (!vehicle->configure(s, *traj, vo, err) || vehicle->set_filters(link.b()) != Status::Ok) {
      std::fprintf(stderr, "ztrack-ecu: in-process vehicle: %s\n", err.c_str());
      return 2;
    }
  } else {
    const Status os = scan.open(a.iface.c_str());
    if (os == Status::NotReady && !scan.can_unsupported()) {
      // the interface exists but is not usable yet (down): the bus retries every 100 ms
      std::fprintf(stderr, "ztrack-ecu: %s not ready (%s), waiting for it\n", a.iface.c_str(), scan.last_error());
    } else if (os != Status::Ok) {
      std::fprintf(stderr, "ztrack-ecu: cannot open %s: %s (%s)\n", a.iface.c_str(), scan.last_error(),
                   to_string(os));
      return 1;
    }
    bus = &scan;
  }
  if (bus->set_filters(consumed, 4) != Status::Ok) {
    std::fprintf(stderr, "ztrack-ecu: cannot set CAN receive filters\n");
    return 1;
  }

  if (!platform::install_stop_signals()) {
    std::fprintf(stderr, "ztrack-ecu: cannot install the SIGINT/SIGTERM handlers: %s\n", std::strerror(errno));
    return 1;
  }

  EcuTask task(*ecu_app, *bus, a.no_can ? nullptr : &scan, s.app.period_us, log);
  if (a.no_can) task.set_vehicle(vehicle.get(), &link.b());
  if (a.duration_s > 0) task.set_deadline(static_cast<std::int64_t>(a.duration_s * 1e6));
  platform::FixedRateLoop loop(task);
  task.set_loop(&loop);
  loop.setup_realtime();
  loop.run(nullptr);  // the task itself ends the loop (stop flag handled inside, after the safe stop)
  if (log != nullptr) std::fclose(log);
  loop.print_stats();
  task.print_summary(stderr);
  if (vehicle) {
    const sim::Summary vs = vehicle->summary();
    std::fprintf(stderr, "ztrack-ecu: in-process vehicle: engaged %s, %zu tracking rows, final error %.4f m, "
                 "max error last 5 s %.4f m (%s)\n", vehicle->engaged() ? "yes" : "no", vehicle->rows().size(),
                 vs.final_error_m, vs.max_error_last_5s_m, vehicle->end_reason().c_str());
  }
  return 0;
}
