// `ztrack-sim ecu-config SCENARIO.json [--can IFACE] [--out FILE] [--check ECU.json]`:
// writes the ECU configuration that describes the scenario's run (stdout or FILE), or
// with --check compares a given ECU configuration with the scenario (exit 0 if they
// agree, 2 naming the first field that differs).
#include <cstdio>
#include <fstream>
#include <string>

#include "ztrack/cli/cli.hpp"
#include "ztrack/config/ecu_config.hpp"
#include "ztrack/sim/commands.hpp"
#include "ztrack/sim/ecu_config_from_scenario.hpp"
#include "ztrack/sim/scenario.hpp"

namespace ztrack {
namespace sim {

int ecu_config_main(int argc, char** argv) {
  constexpr const char* kProgram = "ztrack-sim ecu-config";
  std::string scenario_path, iface, out_path, check_path;
  CLI::App app{"The ECU configuration (docs/ecu-config.md) of a scenario's run, or --check that one agrees.",
               "ztrack-sim ecu-config"};
  app.add_option("scenario", scenario_path, "SCENARIO.json");
  app.add_option("--can", iface, "can.interface of the written configuration");
  app.add_option("--out", out_path, "write the configuration here instead of stdout");
  app.add_option("--check", check_path, "compare this ECU configuration with the scenario instead");
  if (const int rc = cli::parse(app, argc, argv, kProgram); rc >= 0) return rc;
  if (scenario_path.empty()) return cli::usage_error(kProgram, "missing SCENARIO.json");

  std::string err;
  Scenario s;
  if (!load_scenario(scenario_path, s, err)) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return 2;
  }
  if (!check_path.empty()) {
    config::EcuProgramConfig given;
    if (!config::load_ecu_config(check_path, given, err)) {
      std::fprintf(stderr, "%s\n", err.c_str());
      return 2;
    }
    const std::string diff = disagreement(s, given);
    if (!diff.empty()) {
      std::fprintf(stderr, "%s: %s and %s disagree: %s\n", kProgram, check_path.c_str(), scenario_path.c_str(),
                   diff.c_str());
      return 2;
    }
    std::printf("%s agrees with %s\n", check_path.c_str(), scenario_path.c_str());
    return 0;
  }
  config::EcuProgramConfig c;
  if (!ecu_config_from_scenario(s, iface, c, err)) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return 2;
  }
  const std::string text = config::to_json_text(c);
  if (out_path.empty()) {
    std::fputs(text.c_str(), stdout);
    return 0;
  }
  std::ofstream f(out_path, std::ios::binary);
  f << text;
  if (!f) {
    std::fprintf(stderr, "%s: cannot write %s\n", kProgram, out_path.c_str());
    return 1;
  }
  return 0;
}

}  // namespace sim
}  // namespace ztrack
