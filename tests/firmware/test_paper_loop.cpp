// The firmware's paper loop (ztrack_fw/paper_loop.hpp) on the host: the figures the
// Cortex-M4F image must reproduce, for float and double, plus bad-scenario handling.
#include <cmath>
#include <cstring>
#include <limits>

#include "ztrack_fw/paper_loop.hpp"

// Last: CppUTest's leak detector redefines new, which standard and Eigen headers must not see.
#include "CppUTest/TestHarness.h"

namespace {

using ztrack::Status;
constexpr std::size_t kN = ztrack_fw::kPaperSegments;

// Static: a workspace is about 5 KiB (float) / 10 KiB (double).
ztrack_fw::PaperWorkspace<float, kN> g_ws_f;
ztrack_fw::PaperWorkspace<double, kN> g_ws_d;

struct CountingHook {
  long before{0};
  long after{0};
  void before_step() { ++before; }
  void after_step() {
    CHECK_EQUAL(before, after + 1);  // strictly alternating around each step
    ++after;
  }
};

template <class S, class P = S>
ztrack_fw::PaperFigures<S> run_loop(ztrack_fw::PaperWorkspace<S, kN>& ws, const ztrack_fw::PaperScenario<S>& sc,
                               Status& st) {
  ztrack_fw::NoStepHook hook;
  ztrack_fw::PaperFigures<S> fig;
  st = ztrack_fw::run_paper_loop<S, kN, ztrack_fw::NoStepHook, P>(sc, ws, hook, fig);
  return fig;
}

}  // namespace

TEST_GROUP(FwPaperLoop){};

// The firmware's configuration: float controller, double plant. Measured on the host
// 1.5e-5 m final, 2.2e-5 m steady (2.2e-5 / 2.2e-5 on the target; it moves with the
// core's discretisation and the scenario's rounded angles); bound 5e-4 m.
TEST(FwPaperLoop, FloatControllerDoublePlantConvergesToZeroError) {
  Status st = Status::NotReady;
  const auto fig = run_loop<float, double>(g_ws_f, ztrack_fw::paper_scenario<float>(), st);
  CHECK_EQUAL(static_cast<int>(Status::Ok), static_cast<int>(st));
  CHECK_EQUAL(6000, fig.steps);
  CHECK_EQUAL(0, fig.steps_failed);
  CHECK(fig.segments > 0u && fig.segments <= kN);
  CHECK(fig.steady_max_error_m < 5e-4f);
  CHECK(fig.final_error_m <= fig.steady_max_error_m);
  // The start is about 9.4 m off the reference, so the transient is large.
  CHECK(fig.max_error_m > 5.0f);
  // The final NaN measurement is refused with a Status and a finite (safe) command.
  CHECK_EQUAL(static_cast<int>(Status::NotFinite), static_cast<int>(fig.nan_input_status));
  CHECK(fig.nan_input_command_finite);
}

// Double throughout: measured below 1e-6 m; bound 1e-5 m.
TEST(FwPaperLoop, DoubleConvergesToZeroError) {
  Status st = Status::NotReady;
  const auto fig = run_loop<double>(g_ws_d, ztrack_fw::paper_scenario<double>(), st);
  CHECK_EQUAL(static_cast<int>(Status::Ok), static_cast<int>(st));
  CHECK_EQUAL(0, fig.steps_failed);
  CHECK(fig.steady_max_error_m < 1e-5);
}

// Float plant too: its rounding at ~200 m from the origin (ulp 1.5e-5 m per 1 ms
// sub-step) drifts the vehicle; measured ~1.1 cm steady. Bound 5 cm, and it must be
// visibly worse than with the double plant (why the firmware's plant is double).
TEST(FwPaperLoop, FloatPlantRoundingDominatesTheFloatError) {
  Status st = Status::NotReady;
  const auto ff = run_loop<float>(g_ws_f, ztrack_fw::paper_scenario<float>(), st);
  CHECK_EQUAL(static_cast<int>(Status::Ok), static_cast<int>(st));
  const auto fd = run_loop<float, double>(g_ws_f, ztrack_fw::paper_scenario<float>(), st);
  CHECK(ff.steady_max_error_m < 0.05f);
  CHECK(ff.steady_max_error_m > 10.0f * fd.steady_max_error_m);
}

// Same plan in float and double: segment count exact, length within 1e-4 m.
TEST(FwPaperLoop, FloatAndDoublePlanTheSamePath) {
  Status sf = Status::NotReady;
  Status sd = Status::NotReady;
  const auto f = run_loop<float, double>(g_ws_f, ztrack_fw::paper_scenario<float>(), sf);
  const auto d = run_loop<double>(g_ws_d, ztrack_fw::paper_scenario<double>(), sd);
  CHECK_EQUAL(d.segments, f.segments);
  DOUBLES_EQUAL(d.path_length_m, static_cast<double>(f.path_length_m), 1e-4);
  DOUBLES_EQUAL(d.final_x_m, static_cast<double>(f.final_x_m), 1e-3);
  DOUBLES_EQUAL(d.final_y_m, static_cast<double>(f.final_y_m), 1e-3);
}

TEST(FwPaperLoop, HookBracketsEveryStep) {
  CountingHook hook;
  ztrack_fw::PaperFigures<float> fig;
  const Status st = ztrack_fw::run_paper_loop<float>(ztrack_fw::paper_scenario<float>(), g_ws_f, hook, fig);
  CHECK_EQUAL(static_cast<int>(Status::Ok), static_cast<int>(st));
  CHECK_EQUAL(6000L, hook.before);
  CHECK_EQUAL(6000L, hook.after);
}

TEST(FwPaperLoop, BadScenarioIsReportedWithoutRunning) {
  ztrack_fw::PaperScenario<float> sc = ztrack_fw::paper_scenario<float>();
  sc.plant.substeps = 0;
  Status st = Status::Ok;
  auto fig = run_loop<float>(g_ws_f, sc, st);
  CHECK_EQUAL(static_cast<int>(Status::InvalidArgument), static_cast<int>(st));
  CHECK_EQUAL(0, fig.steps);

  sc = ztrack_fw::paper_scenario<float>();
  sc.speed_m_s = std::numeric_limits<float>::quiet_NaN();
  fig = run_loop<float>(g_ws_f, sc, st);
  CHECK(st != Status::Ok);
  CHECK_EQUAL(static_cast<int>(st), static_cast<int>(fig.status));
  CHECK_EQUAL(0, fig.steps);

  sc = ztrack_fw::paper_scenario<float>();
  sc.kappa_max_per_m = -0.2f;
  fig = run_loop<float>(g_ws_f, sc, st);
  CHECK(st != Status::Ok);
  CHECK_EQUAL(0, fig.steps);
}

// The figures' text is what compare_figures.py parses: one key=value per line.
TEST(FwPaperLoop, FiguresPrintAsKeyValueLines) {
  ztrack_fw::PaperFigures<float> fig;
  fig.status = Status::Ok;
  fig.segments = 12;
  fig.final_error_m = 2.2e-5f;
  ztrack_fw::TextBuffer<1024> all;
  int lines = 0;
  ztrack_fw::print_figures(fig, [&](const char* line) {
    all.str(line);
    ++lines;
  });
  CHECK_EQUAL(17, lines);
  CHECK(!all.truncated());
  CHECK(std::strstr(all.c_str(), "status=ok\n") != nullptr);
  CHECK(std::strstr(all.c_str(), "segments=12\n") != nullptr);
  CHECK(std::strstr(all.c_str(), "final_error_m=0.000022\n") != nullptr);
}
