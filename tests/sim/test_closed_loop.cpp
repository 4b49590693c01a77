// Closed-loop figures on the shipped scenarios: the paper scenario per controller, the
// discretisation's order, every scenario x controller runs finite, same seed -> same
// rows, and the float instantiation of the application in the loop.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

#include "ztrack/app/tracking_controller_instances.hpp"
#include "ztrack/reference/analytic.hpp"
#include "ztrack/sim/plant.hpp"
#include "ztrack/sim/reference_build.hpp"
#include "ztrack/sim/run.hpp"
#include "ztrack/sim/scenario.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;
using namespace ztrack::sim;

static const std::string kSrc = ZTRACK_SOURCE_DIR;

static Scenario scenario(const char* name) {
  Scenario s;
  std::string err;
  CHECK_TRUE_TEXT(load_scenario(kSrc + "/scenarios/" + name + ".json", s, err), err.c_str());
  return s;
}

static RunResult run_ok(const Scenario& s) {
  RunResult r;
  std::string err;
  CHECK_TRUE_TEXT(run_scenario(s, r, err), err.c_str());
  return r;
}

static bool rows_finite(const RunResult& r) {
  for (const LogRow& w : r.rows) {
    const double v[] = {w.x_m, w.y_m, w.psi_rad, w.v_m_s, w.steer_rad, w.steer_rate_rad_s, w.accel_m_s2, w.error_m,
                        w.q_eps_x_m, w.q_eps_y_m, w.q_epsr_x_m, w.q_epsr_y_m};
    for (double x : v) {
      if (!std::isfinite(x)) return false;
    }
  }
  return !r.rows.empty();
}

TEST_GROUP(ClosedLoop){};

// Paper scenario, zero-error eps-tracking at 100 Hz, default (midpoint) discretisation.
// Measured: max error in the last 5 s about 5e-11 m, settle (< 1 cm) at 11.9 s.
TEST(ClosedLoop, PaperZeroErrorMidpoint) {
  const Scenario s = scenario("paper");
  const RunResult r = run_ok(s);
  const Summary& m = r.summary;
  CHECK(rows_finite(r));
  LONGS_EQUAL(6001, m.steps);
  LONGS_EQUAL(6001, r.rows.size());
  DOUBLES_EQUAL(0.0, r.rows.front().t_s, 0.0);
  DOUBLES_EQUAL(60.0, r.rows.back().t_s, 1e-9);
  CHECK(m.path_end_s > 10.0 && m.path_end_s < 30.0);
  CHECK(m.max_error_last_5s_m < 1e-6);
  CHECK(m.final_error_m < 1e-6);
  CHECK(m.settle_time_s.has_value());
  CHECK(*m.settle_time_s < 15.0);
  DOUBLES_EQUAL(std::hypot(-5.0, -8.0), r.rows.front().error_m, 1e-9);  // starts off the path
  CHECK(m.max_abs_steer_rate_rad_s <= 2.0);
  CHECK(m.max_abs_accel_m_s2 <= 4.0);
}

// Paper scenario with the naive ZOH loop: still below 1 mm in the last 5 s (brief's bound);
// measured about 4e-11 m on the run-out, settle at 18.9 s (slower than midpoint).
TEST(ClosedLoop, PaperZeroErrorZoh) {
  Scenario s = scenario("paper");
  s.app.discretisation = app::Discretisation::Zoh;
  const RunResult r = run_ok(s);
  CHECK(rows_finite(r));
  CHECK(r.summary.max_error_last_5s_m < 1e-3);
  CHECK(r.summary.settle_time_s.has_value());
}

// Plain eps-tracking converges to an error of eps (the corollary of lem:converge_unicycle):
// measured 5.000 m for eps = 5 m.
TEST(ClosedLoop, PaperPlainEpsErrorIsEps) {
  Scenario s = scenario("paper");
  s.app.controller = app::ControllerType::PlainEps;
  const RunResult r = run_ok(s);
  CHECK(rows_finite(r));
  DOUBLES_EQUAL(5.0, r.summary.final_error_m, 0.05);
  DOUBLES_EQUAL(5.0, r.summary.max_error_last_5s_m, 0.05);
  CHECK_FALSE(r.summary.settle_time_s.has_value());
}

// Geometric trackers with the along-track speed loop: on the paper's path they are about
// 1 m off in the last 5 s of the path (measured 1.05 m pure pursuit, 1.15 m Stanley) and
// converge on the run-out straight.
TEST(ClosedLoop, PaperGeometricTrackers) {
  for (app::ControllerType t : {app::ControllerType::PurePursuit, app::ControllerType::Stanley}) {
    Scenario s = scenario("paper");
    s.app.controller = t;
    const RunResult r = run_ok(s);
    CHECK(rows_finite(r));
    CHECK(r.summary.max_error_on_path_last_5s_m < 2.0);
    CHECK(r.summary.max_error_on_path_last_5s_m > 0.1);  // they do not track the clock exactly
    CHECK(r.summary.max_error_last_5s_m < 1.0);
    CHECK(r.summary.rms_error_m < 3.0);
  }
}

// The discretisation, starting exactly on the paper's reference: max error over the path.
// Measured at 100 Hz: ZOH 1.3e-2 m, midpoint 2.6e-4 m; midpoint at 200 Hz 9.7e-5 m.
TEST(ClosedLoop, MidpointBeatsZohAndConvergesFaster) {
  Scenario s = scenario("paper");
  s.start_on_reference = true;
  s.app.discretisation = app::Discretisation::Zoh;
  const double zoh100 = run_ok(s).summary.max_error_on_path_m;
  s.app.discretisation = app::Discretisation::Midpoint;
  const double mid100 = run_ok(s).summary.max_error_on_path_m;
  std::string err;
  CHECK(set_rate(s, 200.0, err));
  const double mid200 = run_ok(s).summary.max_error_on_path_m;
  CHECK(mid100 < 1e-3);
  CHECK(zoh100 > 10.0 * mid100);
  CHECK(mid200 < 0.5 * mid100);
  CHECK(mid100 > 0.0);
}

// The fixed-point application (TrackingController<Fixed> over the path converted segment by
// segment, `controller.scalar` / `--scalar` "fixed") on the paper's scenario against the double
// plant: steady-state error <= 1 mm and settle time within 5 % of double's (issue 14). Measured:
// 1.8e-8 m in the last 5 s (the quantised path's offset from the double one), settle 11.89 s
// like double.
TEST(ClosedLoop, FixedScalarMatchesDoubleOnPaperScenario) {
  Scenario s = scenario("paper");
  const RunResult d = run_ok(s);
  s.scalar = ControllerScalar::Fixed;
  const RunResult f = run_ok(s);
  CHECK(f.summary.scalar == "fixed");
  CHECK(rows_finite(f));
  LONGS_EQUAL(d.summary.steps_not_ok, f.summary.steps_not_ok);
  CHECK(f.summary.max_error_last_5s_m <= 1e-3);
  CHECK(d.summary.settle_time_s.has_value() && f.summary.settle_time_s.has_value());
  CHECK(std::fabs(*f.summary.settle_time_s - *d.summary.settle_time_s) <= 0.05 * *d.summary.settle_time_s);
  // The scenario word is accepted exactly as "fixed" (the paper's scenario with controller.scalar set).
  std::ifstream in(kSrc + "/scenarios/paper.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string::size_type at = text.find("\"controller\": {");
  CHECK(at != std::string::npos);
  const auto with_scalar = [&](const char* word) {
    std::string t = text;
    t.insert(at + 15, std::string("\"scalar\": \"") + word + "\", ");
    return t;
  };
  Scenario p;
  std::string err;
  CHECK_TRUE_TEXT(parse_scenario(with_scalar("fixed"), p, err), err.c_str());
  CHECK(p.scalar == ControllerScalar::Fixed);
  CHECK_FALSE(parse_scenario(with_scalar("Fixed"), p, err));
  CHECK(err.find("\"fixed\"") != std::string::npos);
}

// The float application (TrackingController<float>, as on a single-precision FPU) keeps the
// second-order behaviour down to 1 kHz, starting on the paper's reference. Measured max
// error on the path: 2.59e-4 m at 100 Hz, 4.2e-6 m at 1 kHz (double: 2.59e-4, 3.8e-6).
TEST(ClosedLoop, FloatMidpointAtHighRate) {
  Scenario s = scenario("paper");
  s.start_on_reference = true;
  s.scalar = ControllerScalar::Float;
  const RunResult r100 = run_ok(s);
  CHECK(r100.summary.scalar == "float");
  std::string err;
  CHECK(set_rate(s, 1000.0, err));
  const RunResult r1000 = run_ok(s);
  CHECK(rows_finite(r1000));
  CHECK(r100.summary.max_error_on_path_m < 1e-3);
  CHECK(r1000.summary.max_error_on_path_m < 2e-5);
  CHECK(r1000.summary.max_error_on_path_m < 0.1 * r100.summary.max_error_on_path_m);
}

// Every shipped scenario with every controller runs, stays finite and within the limits;
// the zero-error tracker ends within 1 cm of the reference on each (slalom, with lag and
// noise, measured 5.6e-4 m final error).
TEST(ClosedLoop, EveryScenarioEveryController) {
  for (const char* name : {"paper", "straight", "slalom", "uturn", "figure8"}) {
    for (app::ControllerType t : {app::ControllerType::ZeroErrorEps, app::ControllerType::PlainEps,
                                  app::ControllerType::PurePursuit, app::ControllerType::Stanley}) {
      Scenario s = scenario(name);
      s.app.controller = t;
      const RunResult r = run_ok(s);
      CHECK_TEXT(rows_finite(r), name);
      CHECK_TEXT(r.summary.max_abs_steer_rate_rad_s <= s.app.vehicle.max_steer_rate_rad_s, name);
      CHECK_TEXT(r.summary.max_abs_accel_m_s2 <= s.app.vehicle.max_accel_m_s2, name);
      if (t == app::ControllerType::ZeroErrorEps) CHECK_TEXT(r.summary.final_error_m < 1e-2, name);
      if (t == app::ControllerType::PlainEps) {
        DOUBLES_EQUAL(s.app.eps.eps_m, r.summary.final_error_m, 0.1 * s.app.eps.eps_m);
      }
    }
  }
}

// Same seed, same rows bit for bit (noise on); another seed, other rows.
TEST(ClosedLoop, SameSeedSameRun) {
  Scenario s = scenario("slalom");
  CHECK(s.noise.enabled());
  const RunResult a = run_ok(s), b = run_ok(s);
  s.noise.seed += 1;
  const RunResult c = run_ok(s);
  LONGS_EQUAL(a.rows.size(), b.rows.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    DOUBLES_EQUAL(a.rows[i].x_m, b.rows[i].x_m, 0.0);
    DOUBLES_EQUAL(a.rows[i].steer_rate_rad_s, b.rows[i].steer_rate_rad_s, 0.0);
    DOUBLES_EQUAL(a.rows[i].error_m, b.rows[i].error_m, 0.0);
    differs = differs || a.rows[i].x_m != c.rows[i].x_m;
  }
  CHECK(differs);
}

// The float instantiation of TrackingController over a float CC trajectory (the same path, segment
// by segment), driving the double plant at 100 Hz on the paper scenario. Measured: final
// error about 1e-4 m (float resolution of positions ~60 m from the origin is 4e-6 m).
TEST(ClosedLoop, FloatApplicationInTheLoop) {
  const Scenario s = scenario("paper");
  auto refd = std::make_unique<SimTrajectory>();
  std::string err;
  CHECK_TRUE_TEXT(build_reference(s, *refd, err), err.c_str());
  using RefF = trajectory::CcTrajectory<float, kPathCapacity>;
  auto pathf = std::make_unique<planner::CcPath<float, kPathCapacity>>();
  for (const planner::Segment<double>& g : refd->path()) {
    planner::Segment<float> f;
    f.type = g.type;
    f.start = Pose2<float>{float(g.start.x_m), float(g.start.y_m), float(g.start.psi_rad)};
    f.length_m = float(g.length_m);
    f.kappa_start_per_m = float(g.kappa_start_per_m);
    f.sigma_per_m2 = float(g.sigma_per_m2);
    CHECK_EQUAL(int(Status::Ok), int(pathf->push(f)));
  }
  auto reff = std::make_unique<RefF>();
  CHECK_EQUAL(int(Status::Ok), int(reff->build(*pathf, float(s.speed_m_s))));
  app::ControllerParams<float> pf;
  pf.controller = app::ControllerType::ZeroErrorEps;
  pf.discretisation = app::Discretisation::Midpoint;
  pf.period_us = s.app.period_us;
  pf.eps.eps_m = float(s.app.eps.eps_m);
  pf.eps.k_p = float(s.app.eps.k_p);
  pf.eps.k_d = float(s.app.eps.k_d);
  pf.vehicle.wheelbase_m = float(s.app.vehicle.wheelbase_m);
  pf.vehicle.max_steer_rad = float(s.app.vehicle.max_steer_rad);
  pf.vehicle.max_steer_rate_rad_s = float(s.app.vehicle.max_steer_rate_rad_s);
  pf.vehicle.max_accel_m_s2 = float(s.app.vehicle.max_accel_m_s2);
  app::TrackingController<float, RefF> ctl;
  CHECK_EQUAL(int(Status::Ok), int(ctl.configure(pf)));
  CHECK_EQUAL(int(Status::Ok), int(ctl.start(*reff, 0)));
  Plant plant;
  CHECK(plant.configure(s.plant));
  plant.reset(s.initial);
  const std::int64_t T_us = ctl.period_us();
  double final_error = 0;
  for (std::int64_t k = 0; k * T_us <= 40000000; ++k) {
    const PlantState& p = plant.state();
    const app::ControllerOutput<float> o = ctl.step(k * T_us, app::Measurement<float>{float(p.x_m), float(p.y_m),
                                                                              float(p.psi_rad), float(p.v_m_s),
                                                                              float(p.steer_rad)});
    CHECK(std::isfinite(o.cmd.steer_rate_rad_s) && std::isfinite(o.cmd.accel_m_s2));
    ReferenceDerivatives<double> d;
    refd->evaluate(double(k * T_us) * 1e-6, d);
    final_error = std::hypot(p.x_m - d.p_m.x(), p.y_m - d.p_m.y());
    plant.advance(app::ActuatorCommand<double>{o.cmd.steer_rad, o.cmd.steer_rate_rad_s, o.cmd.accel_m_s2},
                  double(T_us) * 1e-6);
  }
  CHECK(final_error < 5e-3);
}

// Order of accuracy on a smooth reference (the control engineer's analytic cosine,
// x_r = (5 t, 5 cos(0.5 t))), starting on it, max error over 30 s. Measured:
// ZOH 2.26e-3 / 1.13e-3 / 5.68e-4 m at 50 / 100 / 200 Hz (first order, ratio 2);
// midpoint 6.1e-5 / 1.5e-5 / 3.8e-6 m (second order, ratio 4).
static double cosine_max_error(double rate_hz, app::Discretisation d) {
  const reference::CosineReference<double> ref(Vec2<double>(0, 0), 5.0, 5.0, 0.5);
  app::ControllerParams<double> p;
  p.discretisation = d;
  p.period_us = std::llround(1e6 / rate_hz);
  app::TrackingController<double, reference::CosineReference<double>> ctl;
  CHECK_EQUAL(int(Status::Ok), int(ctl.configure(p)));
  CHECK_EQUAL(int(Status::Ok), int(ctl.start(ref, 0)));
  Plant plant;
  CHECK(plant.configure(PlantParams{}));
  ReferenceDerivatives<double> r0;
  ref.evaluate(0.0, r0);
  const double v = r0.v_m_s.norm();
  const double kappa = (r0.v_m_s.x() * r0.a_m_s2.y() - r0.v_m_s.y() * r0.a_m_s2.x()) / (v * v * v);
  plant.reset(PlantState{r0.p_m.x(), r0.p_m.y(), std::atan2(r0.v_m_s.y(), r0.v_m_s.x()), v, std::atan(2.5 * kappa)});
  const double T = double(p.period_us) * 1e-6;
  double worst = 0;
  for (std::int64_t k = 0; k * p.period_us <= 30000000; ++k) {
    const PlantState& x = plant.state();
    ReferenceDerivatives<double> r;
    ref.evaluate(double(k) * T, r);
    worst = std::max(worst, std::hypot(x.x_m - r.p_m.x(), x.y_m - r.p_m.y()));
    const app::ControllerOutput<double> o =
        ctl.step(k * p.period_us, app::Measurement<double>{x.x_m, x.y_m, x.psi_rad, x.v_m_s, x.steer_rad});
    plant.advance(o.cmd, T);
  }
  return worst;
}

TEST(ClosedLoop, OrderOfAccuracyOnSmoothReference) {
  const double z50 = cosine_max_error(50, app::Discretisation::Zoh);
  const double z100 = cosine_max_error(100, app::Discretisation::Zoh);
  const double z200 = cosine_max_error(200, app::Discretisation::Zoh);
  const double m50 = cosine_max_error(50, app::Discretisation::Midpoint);
  const double m100 = cosine_max_error(100, app::Discretisation::Midpoint);
  const double m200 = cosine_max_error(200, app::Discretisation::Midpoint);
  DOUBLES_EQUAL(2.0, z50 / z100, 0.3);
  DOUBLES_EQUAL(2.0, z100 / z200, 0.3);
  DOUBLES_EQUAL(4.0, m50 / m100, 0.6);
  DOUBLES_EQUAL(4.0, m100 / m200, 0.6);
  CHECK(z100 < 2e-3);
  CHECK(m100 < 3e-5);
  CHECK(z100 > 30.0 * m100);
}
