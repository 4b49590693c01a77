// ztrack-fw-ecu-host: the firmware's ECU-in-the-loop run (ztrack_fw/ecu_loop.hpp) built
// for the host, printing the same "key=value" figures as ztrack-fw-ecu: the reference the
// firmware's output is compared with (ctest fw.ecu_matches_host, fw.ecu_stale_pose_matches_host).
// Usage: ztrack-fw-ecu-host [run|stale-pose] [--out FILE]   (float ECU, double plant)
#include <cstdio>
#include <cstring>
#include <string>

#include "ztrack_fw/ecu_loop.hpp"

namespace {

ztrack_fw::EcuLoopWorkspace<float, ztrack_fw::kPaperSegments> g_ws;

}  // namespace

int main(int argc, char** argv) {
  std::string mode = "run";
  const char* out_path = nullptr;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
      out_path = argv[++i];
    } else if (std::strcmp(argv[i], "run") == 0 || std::strcmp(argv[i], "stale-pose") == 0) {
      mode = argv[i];
    } else {
      std::fprintf(stderr, "usage: %s [run|stale-pose] [--out FILE]\n", argv[0]);
      return 2;
    }
  }
  std::FILE* out = stdout;
  if (out_path != nullptr) {
    out = std::fopen(out_path, "w");
    if (out == nullptr) {
      std::perror(out_path);
      return 2;
    }
  }
  const ztrack_fw::PaperScenario<float> sc = ztrack_fw::paper_scenario<float>();
  ztrack_fw::EcuLoopOptions opt;
  if (mode == "stale-pose") opt.stop_pose_after_us = ztrack_fw::kStalePoseAfterUs;
  ztrack_fw::NoEcuStepHook hook;
  ztrack_fw::EcuFigures<float> fig;
  const ztrack::Status st = ztrack_fw::run_ecu_loop<float, ztrack_fw::kPaperSegments, ztrack_fw::NoEcuStepHook, double>(
      sc, g_ws, hook, opt, fig);
  std::fprintf(out, "mode=%s\n", mode.c_str());
  ztrack_fw::print_ecu_figures(fig, [out](const char* line) { std::fputs(line, out); });
  bool ok = st == ztrack::Status::Ok;
  if (mode == "stale-pose") {
    ok = ok && ztrack_fw::stale_pose_verdict(fig, sc.controller.period_us);
    std::fprintf(out, "stale_pose_verdict=%s\n", ok ? "PASS" : "FAIL");
  }
  if (out != stdout) std::fclose(out);
  return ok ? 0 : 1;
}
