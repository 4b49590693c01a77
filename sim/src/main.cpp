// ztrack-sim: host simulator. Subcommands:
//   run SCENARIO.json --out DIR [--controller TYPE] [--rate HZ] [--discretisation zoh|midpoint]
//                               [--seed N] [--start-on-reference] [--scalar double|float|fixed] [--no-plots]
//   compare SCENARIO.json --out DIR [--rate HZ] [--discretisation D] [--start-on-reference]
//                                   [--scalars double,float,fixed] [--no-plots]
//   sweep SCENARIO.json --out DIR [--controller TYPE] [--rates 10,20,...] [--no-plots]
//     (sweep starts on the reference and reports the max error over the planned path,
//      for the ZOH and midpoint discretisations at each rate)
//   vehicle ...     the simulated vehicle on SocketCAN (sim/vehicle_can.cpp)
//   sitl ...        ztrack-ecu's application and loop against the vehicle on a loopback bus (sim/sitl.cpp)
//   ecu-config ...  the ECU configuration of a scenario, or --check one (src/cmd_ecu_config.cpp)
//   identify LOG    actuator dead time and lag per channel from a log.csv (src/cmd_identify.cpp)
// Command lines through CLI11 (ztrack_cli). Exit codes: 0 success, 1 run/I/O failure,
// 2 bad usage or invalid scenario.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "ztrack/app/control_types.hpp"
#include "ztrack/cli/cli.hpp"
#include "ztrack/sim/commands.hpp"
#include "ztrack/sim/identify.hpp"
#include "ztrack/sim/output.hpp"
#include "ztrack/sim/run.hpp"
#include "ztrack/sim/scenario.hpp"

using namespace ztrack;
using namespace ztrack::sim;

namespace {

const char* kUsage =
    "usage: ztrack-sim run SCENARIO.json --out DIR [--controller TYPE] [--rate HZ]\n"
    "                      [--discretisation zoh|midpoint] [--seed N] [--start-on-reference]\n"
    "                      [--scalar double|float|fixed] [--no-plots]\n"
    "       ztrack-sim compare SCENARIO.json --out DIR [--rate HZ] [--discretisation D]\n"
    "                      [--start-on-reference] [--scalars double,float,fixed] [--no-plots]\n"
    "       ztrack-sim sweep SCENARIO.json --out DIR [--controller TYPE] [--rates 10,20,...] [--no-plots]\n"
    "       ztrack-sim vehicle --can IFACE --scenario FILE [...]   (ztrack-sim vehicle --help)\n"
    "       ztrack-sim sitl --config ECU.json --scenario FILE [...]  (ztrack-sim sitl --help)\n"
    "       ztrack-sim ecu-config SCENARIO.json [--can IFACE] [--out FILE] [--check ECU.json]\n"
    "       ztrack-sim identify LOG.csv [--out MODEL.json]   (actuator dead time and lag per channel)\n"
    "TYPE: zero_error_eps | plain_eps | pure_pursuit | stanley\n";

struct Options {
  std::string scenario, out, controller, discretisation, rates, scalar, scalars;
  double rate_hz{0};
  bool has_rate{false};
  bool has_seed{false};
  std::uint64_t seed{0};
  bool plots{true};
  bool start_on_reference{false};
};

int usage(const std::string& msg) {
  if (!msg.empty()) std::cerr << "ztrack-sim: " << msg << "\n";
  std::cerr << kUsage;
  return 2;
}

/// The options every one of run, compare and sweep accepts (as they always did).
void add_run_options(CLI::App& sub, Options& o) {
  sub.add_option("scenario", o.scenario, "SCENARIO.json");
  sub.add_option("--out", o.out, "output directory");
  sub.add_option("--controller", o.controller, "zero_error_eps | plain_eps | pure_pursuit | stanley");
  sub.add_option("--discretisation", o.discretisation, "zoh | midpoint");
  sub.add_option("--rates", o.rates, "sweep: comma-separated rates in Hz");
  sub.add_option("--scalar", o.scalar, "double | float | fixed");
  sub.add_option("--scalars", o.scalars, "compare: comma-separated scalars side by side, e.g. double,float,fixed");
  cli::add_number(sub, "--rate", o.rate_hz, {1.0, 10000.0, false, "in [1, 10000] Hz"}, "control rate in Hz")
      ->each([&o](const std::string&) { o.has_rate = true; });
  cli::add_unsigned(sub, "--seed", o.seed, o.has_seed, "noise seed");
  sub.add_flag_callback("--no-plots", [&o] { o.plots = false; }, "do not run the plot scripts");
  sub.add_flag("--start-on-reference", o.start_on_reference, "start exactly on x_r(0)");
}

/// Loads the scenario and applies the command-line overrides; exit code 0 or 2.
int load(const Options& o, Scenario& s) {
  std::string err;
  if (!load_scenario(o.scenario, s, err)) {
    std::cerr << err << "\n";
    return 2;
  }
  if (!o.controller.empty() && !app::parse_controller_type(o.controller.c_str(), s.app.controller)) {
    return usage("--controller must be one of zero_error_eps, plain_eps, pure_pursuit, stanley");
  }
  if (!o.discretisation.empty() && !app::parse_discretisation(o.discretisation.c_str(), s.app.discretisation)) {
    return usage("--discretisation must be zoh or midpoint");
  }
  if (o.has_rate && !set_rate(s, o.rate_hz, err)) return usage("--rate must be in [1, 10000] Hz");  // checked at parse
  if (o.has_seed) s.noise.seed = o.seed;
  if (o.start_on_reference) s.start_on_reference = true;
  if (!o.scalar.empty()) {
    if (!parse_controller_scalar(o.scalar, s.scalar)) return usage("--scalar must be double, float or fixed");
  }
  return 0;
}

/// Runs one scenario into dir: log.csv, summary.json, plots. Exit code.
int run_into(const Scenario& s, const std::string& dir, bool plots, Summary* sum_out) {
  if (!make_dirs(dir)) {
    std::cerr << "ztrack-sim: cannot create " << dir << "\n";
    return 1;
  }
  RunResult r;
  std::string err;
  if (!run_scenario(s, r, err)) {
    std::cerr << err << "\n";
    return 2;
  }
  if (!write_log_csv(dir + "/log.csv", r.rows) || !write_summary_json(dir + "/summary.json", r.summary, s)) {
    std::cerr << "ztrack-sim: cannot write into " << dir << "\n";
    return 1;
  }
  if (plots) run_plot_script("plot_run.py", {dir});
  if (plots && s.has_profile) {
    run_plot_script("plot_profile.py", {dir, dir + "/profile.png", std::to_string(s.speed_m_s),
                                        std::to_string(s.profile.accel_max_m_s2), std::to_string(s.profile.decel_max_m_s2),
                                        std::to_string(s.profile.lat_accel_max_m_s2)});
  }
  // Reverse legs: the path coloured by the direction of travel, the cusps (docs/reverse-and-cusps.md).
  if (plots && r.summary.planner != "cc_dubins") run_plot_script("plot_cusps.py", {dir});
  if (sum_out != nullptr) *sum_out = r.summary;
  return 0;
}

void print_summary(const Summary& s, const std::string& dir) {
  std::printf("%s/%s @ %.0f Hz (%s, %s): final error %.3e m, max error last 5 s %.3e m, RMS %.3e m, settle %s s\n",
              s.scenario.c_str(), s.controller.c_str(), s.rate_hz, s.discretisation.c_str(), s.scalar.c_str(),
              s.final_error_m,
              s.max_error_last_5s_m, s.rms_error_m,
              s.settle_time_s ? std::to_string(*s.settle_time_s).c_str() : "never");
  std::printf("steps %lld, overruns %lld (max step %.1f us of %lld us), path_end_s %.3f; wrote %s/{log.csv,summary.json}\n",
              static_cast<long long>(s.steps), static_cast<long long>(s.overruns), s.max_step_us,
              static_cast<long long>(s.period_us), s.path_end_s, dir.c_str());
}

int cmd_run(const Options& o) {
  Scenario s;
  if (int rc = load(o, s)) return rc;
  Summary sum;
  if (int rc = run_into(s, o.out, o.plots, &sum)) return rc;
  print_summary(sum, o.out);
  return 0;
}

/// True if the scenario's plant has actuator dynamics or its controller an actuator model.
bool has_actuator_dynamics(const Scenario& s) {
  const PlantParams& p = s.plant;
  return s.app.compensate_actuators || p.delay_steer_s > 0 || p.tau_steer_s > 0 || p.delay_accel_s > 0 ||
         p.tau_accel_s > 0;
}

/// compare's section for a scenario with actuator dynamics (docs/actuator-dynamics.md): each
/// controller's max error on the path on the same plant, uncompensated (as the baselines
/// always run) and, for the product, compensated with the scenario's actuator model (or,
/// without one, the plant's own parameters: the exact model). Exit code in rc.
std::string actuator_section(const Scenario& base, const std::vector<Summary>& rows, int& rc) {
  rc = 0;
  app::ActuatorModel<double> model = base.app.actuator;
  if (!base.app.compensate_actuators) {
    model = app::ActuatorModel<double>{base.plant.delay_steer_s, base.plant.tau_steer_s, base.plant.delay_accel_s,
                                       base.plant.tau_accel_s};
  }
  std::ostringstream o;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "\nActuator dynamics: plant steering dead time %.3g s, lag %.3g s, acceleration dead time %.3g s, "
                "lag %.3g s; model %.3g / %.3g / %.3g / %.3g s. Max error on the path (m):\n\n",
                base.plant.delay_steer_s, base.plant.tau_steer_s, base.plant.delay_accel_s, base.plant.tau_accel_s,
                model.delay_steer_s, model.tau_steer_s, model.delay_accel_s, model.tau_accel_s);
  o << buf << "| controller | uncompensated | compensated | ratio |\n|---|---:|---:|---:|\n";
  for (const Summary& r : rows) {
    app::ControllerType t{};
    app::parse_controller_type(r.controller.c_str(), t);
    const bool product = t == app::ControllerType::ZeroErrorEps || t == app::ControllerType::PlainEps;
    double e[2] = {r.max_error_on_path_m, r.max_error_on_path_m};  // [uncompensated, compensated]
    if (product) {
      for (int with = 0; with < 2; ++with) {
        if ((with == 1) == base.app.compensate_actuators) continue;  // the main run is this one
        Scenario s = base;
        s.app.controller = t;
        s.app.compensate_actuators = with == 1;
        s.app.actuator = model;
        RunResult res;
        std::string err;
        if (!run_scenario(s, res, err)) {
          std::cerr << err << "\n";
          rc = 2;
          return "";
        }
        e[with] = res.summary.max_error_on_path_m;
      }
      std::snprintf(buf, sizeof buf, "| %s | %.3e | %.3e | %.0f |\n", r.controller.c_str(), e[0], e[1],
                    e[1] > 0 ? e[0] / e[1] : 0.0);
    } else {
      std::snprintf(buf, sizeof buf, "| %s | %.3e | - | - |\n", r.controller.c_str(), e[0]);
    }
    o << buf;
  }
  return o.str();
}

int cmd_compare(const Options& o) {
  Scenario base;
  if (int rc = load(o, base)) return rc;
  const app::ControllerType all[] = {app::ControllerType::ZeroErrorEps, app::ControllerType::PlainEps,
                                     app::ControllerType::PurePursuit, app::ControllerType::Stanley};
  // --scalars a,b,c: every controller in each scalar, into DIR/CONTROLLER/SCALAR, one table row
  // each (a "scalar" column); without it, the controllers in the scenario's scalar as always.
  std::vector<ControllerScalar> scalars;
  if (!o.scalars.empty()) {
    std::stringstream list(o.scalars);
    std::string item;
    while (std::getline(list, item, ',')) {
      ControllerScalar k{};
      if (!parse_controller_scalar(item, k)) return usage("--scalars must list double, float or fixed, comma-separated");
      scalars.push_back(k);
    }
  }
  const bool by_scalar = !scalars.empty();
  if (!by_scalar) scalars.push_back(base.scalar);
  std::vector<Summary> rows;
  std::vector<std::string> plot_args{o.out};
  for (app::ControllerType t : all) {
    for (ControllerScalar k : scalars) {
      Scenario s = base;
      s.app.controller = t;
      s.scalar = k;
      const std::string name = by_scalar ? std::string(app::to_string(t)) + "/" + to_string(k) : app::to_string(t);
      Summary sum;
      if (int rc = run_into(s, o.out + "/" + name, o.plots, &sum)) return rc;
      rows.push_back(sum);
      plot_args.push_back(name);
    }
  }
  std::string table = by_scalar ? compare_table_markdown_by_scalar(rows) : compare_table_markdown(rows);
  if (has_actuator_dynamics(base)) {
    int rc = 0;
    table += actuator_section(base, rows, rc);
    if (rc != 0) return rc;
  }
  {
    std::ofstream f(o.out + "/compare.md", std::ios::binary);
    f << "# " << base.name << ": controllers compared at " << base.rate_hz << " Hz ("
      << app::to_string(base.app.discretisation) << ")\n\n"
      << "Error is the distance of the rear axle to the time-indexed reference x_r(t).\n\n"
      << table;
    if (!f) {
      std::cerr << "ztrack-sim: cannot write " << o.out << "/compare.md\n";
      return 1;
    }
  }
  if (o.plots) run_plot_script("plot_compare.py", plot_args);
  std::cout << table;
  return 0;
}

int cmd_sweep(const Options& o) {
  Scenario base;
  if (int rc = load(o, base)) return rc;
  std::vector<double> rates{10, 20, 50, 100, 200, 500, 1000};
  if (!o.rates.empty()) {
    rates.clear();
    std::stringstream ss(o.rates);
    std::string tok;
    while (std::getline(ss, tok, ',')) {
      double r = 0.0;
      if (!cli::parse_finite(tok, r) || !(r >= 1 && r <= 10000)) return usage("--rates must be numbers in [1, 10000]");
      rates.push_back(r);
    }
  }
  if (!make_dirs(o.out)) {
    std::cerr << "ztrack-sim: cannot create " << o.out << "\n";
    return 1;
  }
  std::ostringstream csv, md;
  csv << "rate_hz,discretisation,max_error_on_path_m,rms_error_m,max_error_last_5s_m,final_error_m\n";
  md << "| rate (Hz) | ZOH: max error on path (m) | midpoint: max error on path (m) | ZOH / midpoint |\n"
     << "|---:|---:|---:|---:|\n";
  for (double rate : rates) {
    double e[2] = {0, 0};
    int i = 0;
    for (app::Discretisation d : {app::Discretisation::Zoh, app::Discretisation::Midpoint}) {
      Scenario s = base;
      s.app.discretisation = d;
      s.start_on_reference = true;
      std::string err;
      set_rate(s, rate, err);
      RunResult r;
      if (!run_scenario(s, r, err)) {
        std::cerr << err << "\n";
        return 2;
      }
      char buf[256];
      std::snprintf(buf, sizeof buf, "%g,%s,%.6e,%.6e,%.6e,%.6e\n", rate, app::to_string(d),
                    r.summary.max_error_on_path_m, r.summary.rms_error_m, r.summary.max_error_last_5s_m,
                    r.summary.final_error_m);
      csv << buf;
      e[i++] = r.summary.max_error_on_path_m;
    }
    char buf[256];
    std::snprintf(buf, sizeof buf, "| %g | %.3e | %.3e | %.0f |\n", rate, e[0], e[1], e[1] > 0 ? e[0] / e[1] : 0.0);
    md << buf;
  }
  {
    std::ofstream f(o.out + "/sweep.csv", std::ios::binary);
    f << csv.str();
    std::ofstream g(o.out + "/sweep.md", std::ios::binary);
    g << md.str();
    if (!f || !g) {
      std::cerr << "ztrack-sim: cannot write into " << o.out << "\n";
      return 1;
    }
  }
  if (o.plots) run_plot_script("plot_sweep.py", {o.out + "/sweep.csv", o.out + "/error_vs_rate.png"});
  std::cout << md.str();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage("");
  const std::string cmd = argv[1];
  if (cmd == "vehicle") return sim::vehicle_main(argc - 1, argv + 1);
  if (cmd == "sitl") return sim::sitl_main(argc - 1, argv + 1);
  if (cmd == "ecu-config") return sim::ecu_config_main(argc - 1, argv + 1);
  if (cmd == "identify") return sim::identify_main(argc - 1, argv + 1);
  if (cmd == "-h" || cmd == "--help" || cmd == "help") {
    std::cout << kUsage;
    return 0;
  }
  if (cmd != "run" && cmd != "compare" && cmd != "sweep") return usage("unknown subcommand " + cmd);
  Options o;
  CLI::App app{"ztrack host simulator", "ztrack-sim"};
  for (const char* name : {"run", "compare", "sweep"}) add_run_options(*app.add_subcommand(name), o);
  app.require_subcommand(1);
  if (const int rc = cli::parse(app, argc, argv, "ztrack-sim"); rc >= 0) {
    if (rc == 2) std::cerr << kUsage;
    return rc;
  }
  if (o.scenario.empty()) return usage("missing SCENARIO.json");
  if (o.out.empty()) return usage("missing --out DIR");
  if (cmd == "run") return cmd_run(o);
  if (cmd == "compare") return cmd_compare(o);
  return cmd_sweep(o);
}
