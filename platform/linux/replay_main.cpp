// ztrack-replay --config FILE --candump LOG [--rate HZ] [--error-limit M] [--out LOG]
//
// Feeds an ECU candump log (ztrack-ecu --candump, docs/replay.md) back into the ECU step
// offline: the ECU is built from the same configuration as ztrack-ecu builds it
// (EcuStack), every step record runs the step again on the recorded frames, times and
// platform inputs, and the frames it produces are compared bit for bit with the recorded
// ones. This file only wires. Exit 0: identical; 1: a step produced other frames (the
// first difference is printed); 2: bad usage, configuration, or a log that is not this
// ECU's (malformed, or recorded with another configuration).
#include <cstdio>
#include <string>

#include "ztrack/cli/cli.hpp"
#include "ztrack/config/ecu_config.hpp"
#include "ztrack/ecu_program/ecu_candump.hpp"
#include "ztrack/ecu_program/ecu_replay.hpp"
#include "ztrack/ecu_program/ecu_stack.hpp"

int main(int argc, char** argv) {
  using namespace ztrack;
  constexpr const char* kProgram = "ztrack-replay";
  std::string config_path, log_path, out_path;
  double rate_hz = 0.0, error_limit_m = 0.0;
  CLI::App app{"Replays an ECU candump log through the ECU step offline; exit 0 if every produced frame equals "
               "the recorded one bit for bit (docs/replay.md).",
               kProgram};
  app.add_option("--config", config_path, "the ECU configuration the log was recorded with (JSON)");
  app.add_option("--candump", log_path, "the log (ztrack-ecu --candump FILE)");
  cli::add_number(app, "--rate", rate_hz, {config::kMinControlHz, config::kMaxControlHz, false, "in [10, 10000] Hz"},
                  "the --rate the ECU ran with (default: the config's rates.control_hz)");
  cli::add_number(app, "--error-limit", error_limit_m, {0.0, 1e300, true, "> 0"},
                  "the --error-limit the ECU ran with (default: supervisor.tracking_error_limit_m)");
  app.add_option("--out", out_path, "write the replayed log here (byte-identical to the input when identical)");
  if (const int rc = cli::parse(app, argc, argv, kProgram); rc >= 0) return rc;
  if (config_path.empty() || log_path.empty()) return cli::usage_error(kProgram, "--config and --candump are required");

  std::string err, text;
  config::EcuProgramConfig cfg;
  if (!config::load_ecu_config(config_path, cfg, err) || (rate_hz > 0 && !config::set_ecu_rate(cfg, rate_hz, err)) ||
      !ecu_program::read_text_file(config_path, text, err)) {
    std::fprintf(stderr, "%s: %s\n", kProgram, err.c_str());
    return 2;
  }
  if (error_limit_m > 0) cfg.tracking_error_limit_m = error_limit_m;
  ecu_program::EcuStack stack;
  if (!ecu_program::build_ecu_stack(cfg, stack, err)) {
    std::fprintf(stderr, "%s: %s\n", kProgram, err.c_str());
    return 2;
  }
  std::FILE* in = std::fopen(log_path.c_str(), "r");
  if (in == nullptr) {
    std::perror((std::string(kProgram) + ": " + log_path).c_str());
    return 2;
  }
  std::FILE* out = nullptr;
  if (!out_path.empty() && (out = std::fopen(out_path.c_str(), "w")) == nullptr) {
    std::perror((std::string(kProgram) + ": " + out_path).c_str());
    std::fclose(in);
    return 2;
  }
  const ecu_program::ReplayReport r =
      ecu_program::replay_ecu_log(in, *stack.ecu, ecu_program::ecu_log_identity(text, cfg), out);
  std::fclose(in);
  if (out != nullptr && std::fclose(out) != 0) {
    std::fprintf(stderr, "%s: writing %s failed\n", kProgram, out_path.c_str());
    return 2;
  }
  if (!r.log_ok) {
    std::fprintf(stderr, "%s: %s: %s\n", kProgram, log_path.c_str(), r.error.c_str());
    return 2;
  }
  std::printf("ztrack-replay: %s: %llu lines, %llu steps, %llu received frames, %llu sent frames compared; "
              "%llu steps differ; final state %s (reason %s)\n",
              log_path.c_str(), static_cast<unsigned long long>(r.lines), static_cast<unsigned long long>(r.steps),
              static_cast<unsigned long long>(r.rx_frames), static_cast<unsigned long long>(r.tx_compared),
              static_cast<unsigned long long>(r.mismatches), ecu::to_string(stack.ecu->state()),
              ecu::to_string(stack.ecu->reason()));
  if (r.identical()) {
    std::printf("ztrack-replay: IDENTICAL: every produced frame equals the recorded one\n");
    return 0;
  }
  if (r.steps == 0) {
    std::fprintf(stderr, "%s: %s holds no step record\n", kProgram, log_path.c_str());
    return 2;
  }
  std::printf("ztrack-replay: DIFFERENT: first at %s\n", r.first_difference.c_str());
  return 1;
}
