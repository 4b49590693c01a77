// No heap in the closed loop: counts every operator new and malloc-family call while
// loop::run_closed_loop drives the product controller (double, midpoint) against
// loop::BicyclePlant for 2,000 periods with a hook and a bracketing probe.
// Plain executable (CppUTest's leak detector replaces operator new); exit 0 = no allocation.
#include <cstdint>
#include <cstdio>

#include "alloc_counter.hpp"
#include "ztrack/app/tracking_controller.hpp"
#include "ztrack/loop/bicycle_plant.hpp"
#include "ztrack/loop/closed_loop.hpp"
#include "ztrack/reference/analytic.hpp"

namespace {
struct Probe {
  long n{0};
  void before_step() {}
  void after_step() { ++n; }
};
}  // namespace

int main() {
  if (!ztrack_test::alloc_counter_self_test()) return 1;
  using Ref = ztrack::reference::CosineReference<double>;
  const Ref ref(ztrack::Vec2<double>(0, 0), 5.0, 5.0, 0.5);
  static ztrack::app::TrackingController<double, Ref> ctl;  // static: its storage is not the heap either way
  static ztrack::loop::BicyclePlant<double> plant;
  ztrack_test::alloc_counting_start();
  if (ctl.configure(ztrack::app::ControllerParams<double>{}) != ztrack::Status::Ok) return 2;
  ctl.start(ref, 0);
  if (plant.configure(ztrack::loop::BicyclePlantParams<double>{}) != ztrack::Status::Ok) return 2;
  ztrack::loop::BicyclePlantState<double> x0{};
  x0.y_m = 4.0;
  x0.v_m_s = 4.0;
  plant.reset(x0);
  Probe probe;
  ztrack::loop::BracketedController<ztrack::app::TrackingController<double, Ref>, Probe> counted(ctl, probe);
  double worst = 0.0;
  const auto sensor = [](const ztrack::loop::BicyclePlantState<double>& x) {
    return ztrack::loop::exact_measurement<double>(x);
  };
  const auto hook = [&](std::int64_t, std::int64_t, const ztrack::loop::BicyclePlantState<double>&,
                        const ztrack::app::ControllerOutput<double>& o) {
    worst = o.diag.error_m > worst ? o.diag.error_m : worst;
  };
  const ztrack::Status st =
      ztrack::loop::run_closed_loop(ztrack::loop::LoopTiming{0, 10000, 2000}, counted, plant, sensor, hook);
  const long n = ztrack_test::alloc_counting_stop();
  std::printf("allocations during the closed loop: %ld (%ld steps, status %s, max error %.3f m)\n", n, probe.n,
              ztrack::to_string(st), worst);
  return n == 0 && st == ztrack::Status::Ok && probe.n == 2000 ? 0 : 1;
}
