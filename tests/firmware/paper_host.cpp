// ztrack-fw-paper-host: the firmware's paper loop (ztrack_fw/paper_loop.hpp) built for
// the host, printing the same "key=value" figures as ztrack-fw-paper. It is the
// reference the firmware's output is compared with (ctest fw.paper_matches_host).
// Usage: ztrack-fw-paper-host [float|double|float-dplant] [--out FILE]
// (float-dplant: float controller against a double plant, to separate the plant's
// float rounding from the controller's).
#include <cstdio>
#include <cstring>
#include <string>

#include "ztrack_fw/paper_loop.hpp"

namespace {

ztrack_fw::PaperWorkspace<float, ztrack_fw::kPaperSegments> g_ws_f;
ztrack_fw::PaperWorkspace<double, ztrack_fw::kPaperSegments> g_ws_d;

template <class S, class Ws, class P = S>
int run(Ws& ws, std::FILE* out) {
  const ztrack_fw::PaperScenario<S> sc = ztrack_fw::paper_scenario<S>();
  ztrack_fw::NoStepHook hook;
  ztrack_fw::PaperFigures<S> fig;
  const ztrack::Status st = ztrack_fw::run_paper_loop<S, ztrack_fw::kPaperSegments, ztrack_fw::NoStepHook, P>(sc, ws, hook, fig);
  ztrack_fw::print_figures(fig, [out](const char* line) { std::fputs(line, out); });
  return st == ztrack::Status::Ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scalar = "float";
  const char* out_path = nullptr;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
      out_path = argv[++i];
    } else if (std::strcmp(argv[i], "float") == 0 || std::strcmp(argv[i], "double") == 0 ||
               std::strcmp(argv[i], "float-dplant") == 0) {
      scalar = argv[i];
    } else {
      std::fprintf(stderr, "usage: %s [float|double|float-dplant] [--out FILE]\n", argv[0]);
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
  std::fprintf(out, "scalar=%s\n", scalar.c_str());
  int rc = 0;
  if (scalar == "float") {
    rc = run<float>(g_ws_f, out);
  } else if (scalar == "double") {
    rc = run<double>(g_ws_d, out);
  } else {
    rc = run<float, decltype(g_ws_f), double>(g_ws_f, out);
  }
  if (out != stdout) std::fclose(out);
  return rc;
}
