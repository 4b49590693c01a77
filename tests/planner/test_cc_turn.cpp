// CC turn geometry: ends on the CC circle heading mu outwards, deflection, chord, length formulas,
// limits, and the emitted segments checked by an independent RK4 of the extended Dubins model.
#include <cmath>

#include "path_check.hpp"
#include "ztrack/planner/cc_turn.hpp"

// CppUTest last: its leak detector redefines operator new for what follows (Eigen).
#include "test_scale.hpp"
#include "CppUTest/TestHarness.h"

namespace zp = ztrack::planner;
using ztrack::Pose2;
using ztrack::Status;

namespace {

const double kLimits[4][2] = {{1.0, 1.0}, {0.2, 0.05}, {0.1, 0.02}, {0.5, 2.0}};

struct TurnCheck {
  double worst_radius;   // | |end - Omega| - r |
  double worst_tangent;  // angle(tangent) - heading - mu at the end
  double worst_heading;  // end heading - delta
  double worst_chord;    // chord length and direction
  double worst_rk4;      // closed-form end vs RK4 end
};

void check_turn(const zp::CcCircle<double>& cc, double delta, zp::TurnDir dir, TurnCheck& w) {
  zp::CcTurn<double> t;
  CHECK_TRUE(zp::cc_turn(cc, delta, t) == Status::Ok);
  zp::CcPath<double, 4> path;
  Pose2<double> end;
  const Pose2<double> start{1.5, -2.0, 0.7};
  CHECK_TRUE(zp::append_cc_turn(t, dir, start, path, end) == Status::Ok);
  const double sgn = dir == zp::TurnDir::Left ? 1.0 : -1.0;
  // Circle centre in the world: start + R(psi0) (r sin mu, sgn r cos mu).
  const double c0 = std::cos(start.psi_rad), s0 = std::sin(start.psi_rad);
  const double lx = cc.centre_x_m, ly = sgn * cc.centre_y_m;
  const double ox = start.x_m + c0 * lx - s0 * ly, oy = start.y_m + s0 * lx + c0 * ly;
  const double rx = end.x_m - ox, ry = end.y_m - oy;
  w.worst_radius = std::fmax(w.worst_radius, std::fabs(std::hypot(rx, ry) - cc.r_m));
  // Tangent in the direction of motion at the end; the heading points mu outwards from it.
  const double tang = std::atan2(ry, rx) + sgn * M_PI / 2.0;
  w.worst_tangent = std::fmax(w.worst_tangent, std::fabs(ztrack_test::angle_diff(tang - sgn * cc.mu_rad, end.psi_rad)));
  w.worst_heading = std::fmax(w.worst_heading, std::fabs(ztrack_test::angle_diff(end.psi_rad, start.psi_rad + sgn * delta)));
  // Chord vector: 2 r sin(delta/2 + mu) e(psi0 + sgn delta/2) (the sine changes sign past pi).
  const double cx = end.x_m - start.x_m, cy = end.y_m - start.y_m;
  const double dwrap = std::fmod(delta, 2.0 * M_PI);
  const double chord = 2.0 * cc.r_m * std::sin(dwrap / 2.0 + cc.mu_rad);
  const double cdir = start.psi_rad + sgn * dwrap / 2.0;
  w.worst_chord = std::fmax(w.worst_chord, std::hypot(cx - chord * std::cos(cdir), cy - chord * std::sin(cdir)));
  // Segment structure: zero curvature at both ends, continuity, limits, length sum.
  double k = 0.0;
  double total = 0.0;
  ztrack_test::State st{start.x_m, start.y_m, start.psi_rad, 0.0L};
  for (std::size_t i = 0; i < path.size(); ++i) {
    const zp::Segment<double>& sg = path[i];
    DOUBLES_EQUAL(k, zp::kappa_at(sg, 0.0), 1e-15);
    CHECK_TRUE(std::fabs(zp::kappa_at(sg, 0.0)) <= cc.kappa_max_per_m * (1.0 + 1e-12));
    CHECK_TRUE(std::fabs(zp::kappa_at(sg, sg.length_m)) <= cc.kappa_max_per_m * (1.0 + 1e-12));
    CHECK_TRUE(std::fabs(sg.sigma_per_m2) <= cc.sigma_max_per_m2 * (1.0 + 1e-12));
    CHECK_TRUE(sg.length_m > 0.0);
    if (i > 0) {
      const Pose2<double> pe = zp::end_pose(path[i - 1]);
      DOUBLES_EQUAL(pe.x_m, sg.start.x_m, 0.0);
      DOUBLES_EQUAL(pe.y_m, sg.start.y_m, 0.0);
      DOUBLES_EQUAL(pe.psi_rad, sg.start.psi_rad, 0.0);
    }
    k = zp::kappa_at(sg, sg.length_m);
    total += sg.length_m;
    st = ztrack_test::rk4_segment(st, sg.length_m, ztrack_test::model_sigma(sg), 0.005L);
  }
  DOUBLES_EQUAL(0.0, k, 1e-15);
  DOUBLES_EQUAL(t.length_m, total, 1e-12);
  w.worst_rk4 = std::fmax(w.worst_rk4, std::fabs(static_cast<double>(st.x - end.x_m)));
  w.worst_rk4 = std::fmax(w.worst_rk4, std::fabs(static_cast<double>(st.y - end.y_m)));
  w.worst_rk4 = std::fmax(w.worst_rk4, std::fabs(ztrack_test::angle_diff(st.psi, end.psi_rad)));
}

}  // namespace

TEST_GROUP(CcTurn){};

TEST(CcTurn, EndsOnCircleWithDeflectionForAllDeltas) {
  TurnCheck w{0, 0, 0, 0, 0};
  for (const auto& l : kLimits) {
    zp::CcCircle<double> cc;
    CHECK_TRUE(zp::make_cc_circle(l[0], l[1], cc) == Status::Ok);
    for (int i = 0; i < 64; ++i) {
      if (!ztrack_test::keep_sample(i)) continue;
      const double delta = 2.0 * M_PI * i / 64.0 + 0.001;
      check_turn(cc, delta, zp::TurnDir::Left, w);
      check_turn(cc, delta, zp::TurnDir::Right, w);
    }
    check_turn(cc, 0.0, zp::TurnDir::Left, w);
    check_turn(cc, cc.delta_min_rad, zp::TurnDir::Right, w);
    check_turn(cc, cc.delta_min_rad * (1.0 - 1e-9), zp::TurnDir::Left, w);
    check_turn(cc, 1e-12, zp::TurnDir::Left, w);
  }
  CHECK_TRUE(w.worst_radius < 1e-12);
  CHECK_TRUE(w.worst_tangent < 1e-12);
  CHECK_TRUE(w.worst_heading < 1e-12);
  CHECK_TRUE(w.worst_chord < 1e-12);
  CHECK_TRUE(w.worst_rk4 < 1e-10);
}

TEST(CcTurn, LengthFormulas) {
  zp::CcCircle<double> cc;
  CHECK_TRUE(zp::make_cc_circle(0.2, 0.05, cc) == Status::Ok);
  zp::CcTurn<double> t;
  // delta = 0: straight chord 2 r sin(mu).
  CHECK_TRUE(zp::cc_turn(cc, 0.0, t) == Status::Ok);
  CHECK_TRUE(t.kind == zp::CcTurnKind::Straight);
  DOUBLES_EQUAL(2.0 * cc.r_m * std::sin(cc.mu_rad), t.length_m, 1e-14);
  // delta >= delta_min: 2 kappa/sigma + (delta - delta_min)/kappa.
  for (double d : {0.85, 1.0, M_PI, 6.0}) {
    CHECK_TRUE(zp::cc_turn(cc, d, t) == Status::Ok);
    CHECK_TRUE(t.kind == zp::CcTurnKind::Full);
    DOUBLES_EQUAL(2.0 * 0.2 / 0.05 + (d - 0.8) / 0.2, t.length_m, 1e-13);
    DOUBLES_EQUAL((d - 0.8) / 0.2, t.arc_length_m, 1e-13);
  }
  // Elementary for 0 < delta < delta_min: sigma' <= sigma_max, kappa' = sqrt(sigma' delta) <= kappa_max,
  // length 2 sqrt(delta / sigma'), and continuous with the full turn at delta_min.
  for (double d : {1e-6, 0.1, 0.4, 0.79}) {
    CHECK_TRUE(zp::cc_turn(cc, d, t) == Status::Ok);
    CHECK_TRUE(t.kind == zp::CcTurnKind::Elementary);
    CHECK_TRUE(t.sigma_per_m2 <= 0.05);
    CHECK_TRUE(t.kappa_peak_per_m <= 0.2);
    DOUBLES_EQUAL(std::sqrt(t.sigma_per_m2 * d), t.kappa_peak_per_m, 1e-15);
    DOUBLES_EQUAL(2.0 * std::sqrt(d / t.sigma_per_m2), t.length_m, 1e-9);
  }
  CHECK_TRUE(zp::cc_turn(cc, 0.8 * (1.0 - 1e-10), t) == Status::Ok);
  DOUBLES_EQUAL(8.0, t.length_m, 1e-8);
  DOUBLES_EQUAL(0.05, t.sigma_per_m2, 1e-9);
  // Wrapping: 2 pi + 0.3 is the same turn as 0.3.
  zp::CcTurn<double> t2;
  CHECK_TRUE(zp::cc_turn(cc, 0.3, t) == Status::Ok);
  CHECK_TRUE(zp::cc_turn(cc, 0.3 + 2.0 * M_PI, t2) == Status::Ok);
  DOUBLES_EQUAL(t.length_m, t2.length_m, 1e-12);
}

TEST(CcTurn, LoopWhenNoElementaryPathFitsTheLimits) {
  // kappa = 1, sigma = 0.1: delta_min = 10 rad > 2 pi; elementary paths do not exist for
  // every delta, and then the turn loops (delta + 2 pi k >= delta_min) but still ends on the circle.
  zp::CcCircle<double> cc;
  CHECK_TRUE(zp::make_cc_circle(1.0, 0.1, cc) == Status::Ok);
  zp::CcTurn<double> t;
  CHECK_TRUE(zp::cc_turn(cc, 6.0, t) == Status::Ok);
  CHECK_TRUE(t.kind == zp::CcTurnKind::Full);
  DOUBLES_EQUAL(6.0 + 2.0 * M_PI, t.delta_rad, 1e-12);
  TurnCheck w{0, 0, 0, 0, 0};
  check_turn(cc, 6.0, zp::TurnDir::Left, w);
  check_turn(cc, 2.0, zp::TurnDir::Right, w);
  CHECK_TRUE(w.worst_radius < 1e-12);
  CHECK_TRUE(w.worst_heading < 1e-12);
  CHECK_TRUE(w.worst_rk4 < 1e-10);
}

TEST(CcTurn, BadInputAndCapacity) {
  zp::CcCircle<double> cc;
  CHECK_TRUE(zp::make_cc_circle(0.2, 0.05, cc) == Status::Ok);
  zp::CcTurn<double> t;
  CHECK_TRUE(zp::cc_turn(cc, std::nan(""), t) == Status::InvalidArgument);
  CHECK_TRUE(t.kind == zp::CcTurnKind::Straight);
  CHECK_TRUE(zp::cc_turn(cc, 2.0, t) == Status::Ok);
  zp::CcPath<double, 2> small;
  Pose2<double> end;
  CHECK_TRUE(zp::append_cc_turn(t, zp::TurnDir::Left, Pose2<double>{}, small, end) == Status::CapacityExceeded);
  CHECK_EQUAL(0u, small.size());
}

TEST(CcTurn, FloatInstantiation) {
  zp::CcCircle<float> cc;
  CHECK_TRUE(zp::make_cc_circle(0.2f, 0.05f, cc) == Status::Ok);
  zp::CcTurn<float> t;
  CHECK_TRUE(zp::cc_turn(cc, 2.0f, t) == Status::Ok);
  zp::CcPath<float, 4> p;
  Pose2<float> end;
  CHECK_TRUE(zp::append_cc_turn(t, zp::TurnDir::Left, Pose2<float>{}, p, end) == Status::Ok);
  DOUBLES_EQUAL(2.0, static_cast<double>(end.psi_rad), 1e-5);
  const double rx = static_cast<double>(end.x_m - cc.centre_x_m), ry = static_cast<double>(end.y_m - cc.centre_y_m);
  DOUBLES_EQUAL(static_cast<double>(cc.r_m), std::hypot(rx, ry), 1e-4);
}
