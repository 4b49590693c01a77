// No heap in the application step: counts every operator new and malloc-family call
// while every controller (eval::AnyController) configures, starts and steps (every controller, both discretisations).
// Plain executable (CppUTest's leak detector replaces operator new); exit 0 = no allocation.
#include <cstdio>

#include "alloc_counter.hpp"
#include "ztrack/eval/any_controller.hpp"
#include "ztrack/reference/analytic.hpp"

int main() {
  if (!ztrack_test::alloc_counter_self_test()) return 1;
  using Ref = ztrack::reference::CosineReference<double>;
  const Ref ref(ztrack::Vec2<double>(0, 0), 5.0, 5.0, 0.5);
  static ztrack::eval::AnyController<double, Ref> app;  // static: its storage is not the heap either way
  ztrack_test::alloc_counting_start();
  double sum = 0;
  for (auto t : {ztrack::app::ControllerType::ZeroErrorEps, ztrack::app::ControllerType::PlainEps,
                 ztrack::app::ControllerType::PurePursuit, ztrack::app::ControllerType::Stanley}) {
    for (auto d : {ztrack::app::Discretisation::Zoh, ztrack::app::Discretisation::Midpoint}) {
      ztrack::app::ControllerParams<double> p;
      p.controller = t;
      p.discretisation = d;
      if (app.configure(p) != ztrack::Status::Ok) return 2;
      app.start(ref, 0);
      for (int k = 0; k < 200; ++k) {
        const ztrack::app::ControllerOutput<double> o =
            app.step(k * 10000, ztrack::app::Measurement<double>{0.05 * k, 5.0, 0.0, 5.0, 0.0});
        sum += o.cmd.accel_m_s2;
      }
    }
  }
  const long n = ztrack_test::alloc_counting_stop();
  std::printf("allocations during configure/start/step: %ld (checksum %.3f)\n", n, sum);
  return n == 0 ? 0 : 1;
}
