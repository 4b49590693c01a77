// libFuzzer target: the CC-Dubins (planner/cc_dubins.hpp) and CC-Reeds-Shepp
// (planner/cc_reeds_shepp.hpp) planners on arbitrary poses and limits. Input: a selector byte
// (bit 0: Reeds-Shepp, bit 1: raw doubles instead of scaled integers), then x0 y0 th0 x1 y1 th1
// kappa_max sigma_max. Properties on every input:
//  * configure: Ok exactly for finite positive limits whose CC circle exists, else InvalidArgument;
//  * plan: Ok with a path that passes path_check.hpp (independent quadrature of the segments reaches the
//    goal within tolerance, limits respected, continuous, forward only for Dubins), or a Status
//    that says why not: InvalidArgument only for a non-finite pose or coordinates beyond the
//    planner's documented scale, never for a moderate query (a CC-Dubins / CC-RS path always
//    exists between two poses: no Infeasible / NotReady there).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "path_check.hpp"
#include "ztrack/planner/cc_dubins.hpp"
#include "ztrack/planner/cc_reeds_shepp.hpp"

using ztrack::Status;
using ztrack_fuzz::Reader;

namespace {

/// A scaled value: v = i16 / 32768 * span (so that most inputs are sane numbers).
double scaled(Reader& in, double span) { return static_cast<double>(static_cast<std::int16_t>(in.u16())) / 32768.0 * span; }

/// A positive limit spread over decades: 10^(u16 / 65536 * (hi - lo) + lo).
double decade(Reader& in, double lo, double hi) {
  return std::pow(10.0, static_cast<double>(in.u16()) / 65536.0 * (hi - lo) + lo);
}

/// ZT_FUZZ_STRICT_LIMITS=1: the moderate-query property for unusual limits too (reproduces the
/// open finding in tests/fuzz/findings/).
bool strict_limits() {
  static const bool on = std::getenv("ZT_FUZZ_STRICT_LIMITS") != nullptr;
  return on;
}

template <class Planner>
void run(const double* q) {
  Planner planner;
  ztrack::planner::CcLimits<double> lim{q[6], q[7]};
  const Status sc = planner.configure(lim);
  const bool finite_pos = std::isfinite(q[6]) && std::isfinite(q[7]) && q[6] > 0 && q[7] > 0;
  ZT_FUZZ_CHECK(sc == Status::Ok || sc == Status::InvalidArgument, "configure: %s", ztrack::to_string(sc));
  if (!finite_pos) {
    ZT_FUZZ_CHECK(sc == Status::InvalidArgument, "configure accepted kappa %g sigma %g", q[6], q[7]);
  }
  const ztrack::Pose2<double> start{q[0], q[1], q[2]}, goal{q[3], q[4], q[5]};
  ztrack::planner::CcPath<double, 64> path;
  const Status sp = planner.plan(start, goal, path);
  if (sc != Status::Ok) {
    ZT_FUZZ_CHECK(sp == Status::NotReady, "plan without limits: %s", ztrack::to_string(sp));
    return;
  }
  const double r = planner.circle().r_m;
  bool finite = true;
  double big = 0.0;
  for (int i = 0; i < 6; ++i) {
    finite = finite && std::isfinite(q[i]);
    if (i % 3 != 2) big = std::fmax(big, std::fabs(q[i]));
  }
  // Moderate: finite, within 1e4 radii and 1e6 m, headings within 100 rad, limits within
  // 6 decades and "usual" (delta_min = kappa^2 / sigma <= 4 pi, docs/planner.md): a path exists
  // and must be found. For unusual limits (delta_min of thousands of rad) CC-Dubins answers
  // Infeasible on some queries although docs/planner.md says a family always exists: an open
  // finding (docs/fuzzing.md, tests/fuzz/findings/), kept out of the property until it is fixed.
  const bool usual = q[6] * q[6] / q[7] <= 4.0 * 3.141592653589793;
  const bool moderate = finite && big <= 1e4 * r && big <= 1e6 && std::fabs(q[2]) <= 100 && std::fabs(q[5]) <= 100 &&
                        q[6] >= 1e-3 && q[6] <= 1e3 && q[7] >= 1e-3 && q[7] <= 1e3 && (usual || strict_limits());
  if (sp != Status::Ok) {
    ZT_FUZZ_CHECK(sp == Status::InvalidArgument || sp == Status::Infeasible, "plan: %s", ztrack::to_string(sp));
    ZT_FUZZ_CHECK(!moderate, "no path (%s) for (%.17g, %.17g, %.17g) -> (%.17g, %.17g, %.17g), kappa %.17g sigma %.17g",
                  ztrack::to_string(sp), q[0], q[1], q[2], q[3], q[4], q[5], q[6], q[7]);
    if (!finite) ZT_FUZZ_CHECK(sp == Status::InvalidArgument, "non-finite pose: %s", ztrack::to_string(sp));
    ZT_FUZZ_CHECK(path.size() == 0, "failed plan left %zu segments", path.size());
    return;
  }
  ZT_FUZZ_CHECK(finite, "planned from a non-finite pose");
  ztrack_fuzz::check_path(path, {q[0], q[1], q[2]}, {q[3], q[4], q[5]}, q[6], q[7], r, !Planner::kReverse);
}

template <class S>
struct Dubins : ztrack::planner::CcPlanner<S> {
  static constexpr bool kReverse = false;
};
template <class S>
struct ReedsShepp : ztrack::planner::CcRsPlanner<S> {
  static constexpr bool kReverse = true;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader in(data, size);
  const std::uint8_t sel = in.u8();
  double q[8];
  if (sel & 2U) {
    for (double& v : q) v = in.f64();
  } else {
    const double span = decade(in, -1, 4);  // 0.1 m .. 10 km
    q[0] = scaled(in, span);
    q[1] = scaled(in, span);
    q[2] = scaled(in, 4 * 3.141592653589793);
    q[3] = scaled(in, span);
    q[4] = scaled(in, span);
    q[5] = scaled(in, 4 * 3.141592653589793);
    q[6] = decade(in, -2, 1);  // kappa_max 0.01 .. 10 1/m
    q[7] = decade(in, -3, 2);  // sigma_max 0.001 .. 100 1/m^2
  }
  if (sel & 1U) {
    run<ReedsShepp<double>>(q);
  } else {
    run<Dubins<double>>(q);
  }
  return 0;
}
