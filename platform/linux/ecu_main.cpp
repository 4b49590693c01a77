// ztrack-ecu --config FILE [--can IFACE] [--rate HZ] [--log CSV] [--candump FILE] [--duration S] [--error-limit M]
//
// The vehicle-controller ECU as a Linux process; this file only wires. The ECU
// configuration (ztrack_ecu_config, docs/ecu-config.md) gives the vehicle limits, the
// controller, the rates, the supervisor limits and the route; the ECU plans its CC
// trajectory from that route at start-up (ztrack_ecu_program's EcuStack), opens
// SocketCAN and runs the ECU activity (EcuTask: poll, EcuApp::step, send, log, stop
// handling) in the fixed-rate loop. SIGINT/SIGTERM end it through a safe stop (reason
// SHUTDOWN) to standstill, bounded by timeouts.shutdown_s; then the loop jitter and a
// summary line are printed. The in-process vehicle is the simulator's program now:
// ztrack-sim sitl --config FILE --scenario FILE (docs/linux-platform.md).
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "ztrack/cli/cli.hpp"
#include "ztrack/config/ecu_config.hpp"
#include "ztrack/ecu_program/ecu_candump.hpp"
#if ZTRACK_HAVE_ROUTES
#include "ztrack/ecu_program/ecu_routes.hpp"
#endif
#include "ztrack/ecu_program/ecu_stack.hpp"
#include "ztrack/ecu_program/ecu_task.hpp"
#include "ztrack/platform/linux/candump_log.hpp"
#include "ztrack/platform/linux/fixed_rate_loop.hpp"
#include "ztrack/platform/linux/process_cli.hpp"
#include "ztrack/platform/linux/socket_can_bus.hpp"

namespace {

constexpr const char* kProgram = "ztrack-ecu";

struct Args {
  std::string config, iface, log, candump, scenario;
  double rate_hz{0.0};
  double duration_s{0.0};
  double error_limit_m{0.0};
  bool no_can{false};
};

/// The command line; -1 to go on, else the exit status.
int parse_args(int argc, char** argv, Args& a) {
  CLI::App app{"The ztrack vehicle-controller ECU on SocketCAN (docs/linux-platform.md).", kProgram};
  app.add_option("--config", a.config, "ECU configuration file (JSON, docs/ecu-config.md)");
  app.add_option("--can", a.iface, "SocketCAN interface (e.g. vcan0, can0); default: the config's can.interface");
  ztrack::cli::add_number(app, "--rate", a.rate_hz, {ztrack::config::kMinControlHz, ztrack::config::kMaxControlHz, false, "in [10, 10000] Hz"},
                          "control rate in Hz (default: the config's rates.control_hz)");
  app.add_option("--log", a.log, "CSV, one row per control step: state, commands, sent frames");
  app.add_option("--candump", a.candump,
                 "candump -L log of the bus as the ECU saw it: received frames, step records, sent frames "
                 "(ztrack-replay reads it; docs/replay.md)");
  ztrack::cli::add_number(app, "--duration", a.duration_s, {0.0, 1e9, true, "in (0, 1e9] s"},
                          "stop (as on SIGTERM) after S seconds");
  ztrack::cli::add_number(app, "--error-limit", a.error_limit_m, {0.0, 1e300, true, "> 0"},
                          "tracking error in m that trips SAFE_STOP (default: supervisor.tracking_error_limit_m)");
  // removed in favour of --config and ztrack-sim sitl: refused with a message saying so
  app.add_option("--scenario", a.scenario)->group("");
  app.add_flag("--no-can", a.no_can)->group("");
  app.footer("SIGINT/SIGTERM: safe stop (reason SHUTDOWN, brake to standstill, at most timeouts.shutdown_s), then exit 0.");
  const int rc = ztrack::cli::parse(app, argc, argv, kProgram);
  if (rc >= 0) return rc;
  if (!a.scenario.empty()) {
    return ztrack::cli::usage_error(kProgram, "--scenario is gone: give the ECU its own --config FILE "
                                              "(ztrack-sim ecu-config SCENARIO.json writes one)");
  }
  if (a.no_can) {
    return ztrack::cli::usage_error(kProgram, "--no-can is gone: the in-process vehicle is "
                                              "ztrack-sim sitl --config FILE --scenario FILE");
  }
  if (a.config.empty()) return ztrack::cli::usage_error(kProgram, "--config FILE is required");
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace ztrack;
  Args a;
  if (const int rc = parse_args(argc, argv, a); rc >= 0) return rc;

  std::string err;
  config::EcuProgramConfig cfg;
  if (!config::load_ecu_config(a.config, cfg, err) || (a.rate_hz > 0 && !config::set_ecu_rate(cfg, a.rate_hz, err))) {
    std::fprintf(stderr, "%s: %s\n", kProgram, err.c_str());
    return 2;
  }
  if (a.error_limit_m > 0) cfg.tracking_error_limit_m = a.error_limit_m;
  if (!a.iface.empty()) cfg.can_interface = a.iface;
  if (cfg.can_interface.empty()) {
    return cli::usage_error(kProgram, "no CAN interface: give --can IFACE or can.interface in the config");
  }
  ecu_program::EcuStack stack;
  if (!ecu_program::build_ecu_stack(cfg, stack, err)) {
    std::fprintf(stderr, "%s: %s\n", kProgram, err.c_str());
    return 2;
  }
  if (cfg.has_start_route) {
    std::fprintf(stderr, "%s: config %s: %s at %.1f Hz, trajectory %.2f m / %.2f s, track for %.2f s, "
                 "tracking-error trip %.2f m\n", kProgram,
                 cfg.name.c_str(), app::to_string(cfg.app.controller), 1e6 / static_cast<double>(cfg.app.period_us),
                 stack.trajectory->length_m(), stack.trajectory->duration_s(), cfg.tracking_s,
                 stack.ecu_config.tracking_error_limit_m);
  } else {
    std::fprintf(stderr, "%s: config %s: %s at %.1f Hz, no start-up route: waiting in INIT for a route over CAN, "
                 "tracking-error trip %.2f m\n", kProgram, cfg.name.c_str(), app::to_string(cfg.app.controller),
                 1e6 / static_cast<double>(cfg.app.period_us), stack.ecu_config.tracking_error_limit_m);
  }
#if ZTRACK_HAVE_ROUTES
  std::unique_ptr<ecu_program::EcuRoutes> routes;
  if (cfg.routes.enabled) {
    routes = std::make_unique<ecu_program::EcuRoutes>(cfg.routes.counter_file);
    std::string warning;
    if (!routes->open(cfg, cfg.has_start_route ? stack.trajectory.get() : nullptr, cfg.can_interface, err, warning)) {
      std::fprintf(stderr, "%s: %s\n", kProgram, err.c_str());
      return 1;
    }
    if (!warning.empty()) std::fprintf(stderr, "%s: warning: %s\n", kProgram, warning.c_str());
    std::fprintf(stderr, "%s: routes over CAN on %s: ISO-TP 0x6A0 (flow control 0x6A8), ROUTE_STATUS 0x212\n",
                 kProgram, cfg.can_interface.c_str());
  }
#else
  if (cfg.routes.enabled) {
    std::fprintf(stderr, "%s: routes.enabled: this build has no route authentication (mbedTLS not found)\n", kProgram);
    return 2;
  }
#endif

  std::FILE* log = nullptr;
  if (!a.log.empty() && (log = ecu_program::open_step_log(a.log, err)) == nullptr) {
    std::fprintf(stderr, "%s: %s\n", kProgram, err.c_str());
    return 1;
  }
  platform::CandumpWriter dump;
  ecu_program::EcuCandumpRecorder recorder(dump, cfg.can_interface.c_str());
  if (!a.candump.empty()) {
    std::string text;
    if (!ecu_program::read_text_file(a.config, text, err) || !dump.open(a.candump, err)) {
      std::fprintf(stderr, "%s: %s\n", kProgram, err.c_str());
      return 1;
    }
    recorder.begin(ecu_program::ecu_log_identity(text, cfg), cfg.app.period_us);
  }
  platform::SocketCanBus bus;
  const Status os = bus.open(cfg.can_interface.c_str());
  if (os == Status::NotReady && !bus.can_unsupported()) {
    // the interface exists but is not usable yet (down): the bus retries every 100 ms
    std::fprintf(stderr, "%s: %s not ready (%s), waiting for it\n", kProgram, cfg.can_interface.c_str(),
                 bus.last_error());
  } else if (os != Status::Ok) {
    std::fprintf(stderr, "%s: cannot open %s: %s (%s)\n", kProgram, cfg.can_interface.c_str(), bus.last_error(),
                 to_string(os));
    return 1;
  }
  if (ecu_program::set_ecu_filters(bus) != Status::Ok) {
    std::fprintf(stderr, "%s: cannot set CAN receive filters\n", kProgram);
    return 1;
  }
  if (!platform::install_stop_signals()) {
    std::fprintf(stderr, "%s: cannot install the SIGINT/SIGTERM handlers: %s\n", kProgram, std::strerror(errno));
    return 1;
  }

  ecu_program::EcuTask task(*stack.ecu, bus, cfg.app.period_us, cfg.shutdown_max_us, log, kProgram);
  if (dump.is_open()) task.set_candump(&recorder);
  if (a.duration_s > 0) task.set_deadline(static_cast<std::int64_t>(a.duration_s * 1e6));
#if ZTRACK_HAVE_ROUTES
  if (routes) {
    task.set_extension(routes.get());
    routes->start();  // the planning thread, at the normal priority the process has before setup_realtime()
  }
#endif
  platform::FixedRateLoop loop(task);
  task.set_loop(&loop);
  loop.setup_realtime();
  loop.run(nullptr);  // the task itself ends the loop (stop flag handled inside, after the safe stop)
#if ZTRACK_HAVE_ROUTES
  if (routes) routes->stop();
#endif
  if (log != nullptr) std::fclose(log);
  if (dump.is_open() && !dump.close()) std::fprintf(stderr, "%s: writing %s failed\n", kProgram, a.candump.c_str());
  loop.print_stats();
  task.print_summary(stderr);
#if ZTRACK_HAVE_ROUTES
  if (routes) routes->print_summary(stderr);
#endif
  return 0;
}
