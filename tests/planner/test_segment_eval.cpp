// Closed-form segment evaluation against an independent long-double quadrature of
// psi(u) = psi0 + k0 u + sigma u^2 / 2 (eq:extended_dubins, eq:fresnel_integrals).
#include "CppUTest/TestHarness.h"

#include <cmath>

#include "quadrature.hpp"
#include "ztrack/planner/segment_eval.hpp"

namespace zp = ztrack::planner;
using ztrack::Pose2;

namespace {

struct RefPose {
  long double x, y, psi;
};

RefPose reference(const zp::Segment<double>& seg, double s) {
  const long double k0 = seg.type == zp::SegmentType::Line ? 0.0L : seg.kappa_start_per_m;
  const long double sg = seg.type == zp::SegmentType::Clothoid ? seg.sigma_per_m2 : 0.0L;
  const long double p0 = seg.start.psi_rad;
  const long double d = seg.direction;  // dx/du = d cos psi, dpsi/du = d kappa (segment.hpp)
  auto psi = [&](long double u) { return p0 + d * (k0 * u + 0.5L * sg * u * u); };
  const long double turn = std::fabs(k0) * s + 0.5L * std::fabs(sg) * s * s;
  const int panels = 50 + static_cast<int>(turn * 20.0L);
  RefPose r{};
  r.x = seg.start.x_m + d * ztrack_test::integrate([&](long double u) { return std::cos(psi(u)); }, 0.0L, s, panels);
  r.y = seg.start.y_m + d * ztrack_test::integrate([&](long double u) { return std::sin(psi(u)); }, 0.0L, s, panels);
  r.psi = psi(s);
  return r;
}

zp::Segment<double> make(zp::SegmentType t, double x, double y, double psi, double len, double k0, double sg) {
  zp::Segment<double> s;
  s.type = t;
  s.start = Pose2<double>{x, y, psi};
  s.length_m = len;
  s.kappa_start_per_m = k0;
  s.sigma_per_m2 = sg;
  return s;
}

/// Worst position/heading error over 41 points along the segment.
double worst_error(const zp::Segment<double>& seg) {
  double worst = 0.0;
  for (int i = 0; i <= 40; ++i) {
    const double s = seg.length_m * i / 40.0;
    const Pose2<double> p = zp::pose_at(seg, s);
    const RefPose r = reference(seg, s);
    worst = std::fmax(worst, static_cast<double>(std::fabs(p.x_m - r.x)));
    worst = std::fmax(worst, static_cast<double>(std::fabs(p.y_m - r.y)));
    worst = std::fmax(worst, static_cast<double>(std::fabs(p.psi_rad - r.psi)));
  }
  return worst;
}

}  // namespace

TEST_GROUP(SegmentEval){};

TEST(SegmentEval, LineAndArcs) {
  CHECK_TRUE(worst_error(make(zp::SegmentType::Line, 1.0, -2.0, 0.7, 25.0, 0.0, 0.0)) < 1e-13);
  CHECK_TRUE(worst_error(make(zp::SegmentType::Arc, 0.0, 0.0, 0.0, 30.0, 0.2, 0.0)) < 1e-13);
  CHECK_TRUE(worst_error(make(zp::SegmentType::Arc, 3.0, 4.0, -2.0, 30.0, -0.2, 0.0)) < 1e-13);
  CHECK_TRUE(worst_error(make(zp::SegmentType::Arc, 0.0, 0.0, 1.0, 10.0, 1e-7, 0.0)) < 1e-13);
  CHECK_TRUE(worst_error(make(zp::SegmentType::Arc, 0.0, 0.0, 1.0, 10.0, 1e-300, 0.0)) < 1e-13);
}

TEST(SegmentEval, PlannerClothoids) {
  // 0 -> kappa_max and kappa_max -> 0 with kappa = 0.2, sigma = 0.05 and kappa = sigma = 1, both signs.
  CHECK_TRUE(worst_error(make(zp::SegmentType::Clothoid, 0.0, 0.0, 0.0, 4.0, 0.0, 0.05)) < 1e-13);
  CHECK_TRUE(worst_error(make(zp::SegmentType::Clothoid, 2.0, 1.0, 0.3, 4.0, 0.2, -0.05)) < 1e-13);
  CHECK_TRUE(worst_error(make(zp::SegmentType::Clothoid, 0.0, 0.0, -1.0, 4.0, 0.0, -0.05)) < 1e-13);
  CHECK_TRUE(worst_error(make(zp::SegmentType::Clothoid, 0.0, 0.0, 0.0, 4.0, -0.2, 0.05)) < 1e-13);
  CHECK_TRUE(worst_error(make(zp::SegmentType::Clothoid, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0)) < 1e-13);
  CHECK_TRUE(worst_error(make(zp::SegmentType::Clothoid, 0.0, 0.0, 0.0, 1.0, 1.0, -1.0)) < 1e-13);
}

TEST(SegmentEval, GeneralClothoids) {
  // Inflection inside the segment, large sharpness (many turns), long near-circular spirals.
  CHECK_TRUE(worst_error(make(zp::SegmentType::Clothoid, 0.0, 0.0, 0.0, 20.0, -0.3, 0.04)) < 1e-12);
  CHECK_TRUE(worst_error(make(zp::SegmentType::Clothoid, 0.0, 0.0, 2.0, 6.0, 0.5, 2.0)) < 1e-12);
  CHECK_TRUE(worst_error(make(zp::SegmentType::Clothoid, 0.0, 0.0, 0.0, 50.0, 0.5, 1e-4)) < 1e-12);
  CHECK_TRUE(worst_error(make(zp::SegmentType::Clothoid, 0.0, 0.0, 0.0, 50.0, -0.5, 1e-4)) < 1e-12);
  CHECK_TRUE(worst_error(make(zp::SegmentType::Clothoid, 0.0, 0.0, 0.0, 40.0, 0.3, -0.015)) < 1e-12);
  CHECK_TRUE(worst_error(make(zp::SegmentType::Clothoid, 0.0, 0.0, 0.0, 30.0, 0.1, 0.02)) < 1e-12);
}

// Reverse segments (direction -1): dx/du = -cos psi, dy/du = -sin psi, dpsi/du = -kappa.
zp::Segment<double> reversed(zp::Segment<double> s) {
  s.direction = -1;
  return s;
}

TEST(SegmentEval, ReverseSegments) {
  CHECK_TRUE(worst_error(reversed(make(zp::SegmentType::Line, 1.0, -2.0, 0.7, 25.0, 0.0, 0.0))) < 1e-13);
  CHECK_TRUE(worst_error(reversed(make(zp::SegmentType::Arc, 3.0, 4.0, -2.0, 30.0, -0.2, 0.0))) < 1e-13);
  CHECK_TRUE(worst_error(reversed(make(zp::SegmentType::Arc, 0.0, 0.0, 1.0, 10.0, 1e-7, 0.0))) < 1e-13);
  CHECK_TRUE(worst_error(reversed(make(zp::SegmentType::Clothoid, 0.0, 0.0, 0.0, 4.0, 0.0, 0.05))) < 1e-13);
  CHECK_TRUE(worst_error(reversed(make(zp::SegmentType::Clothoid, 2.0, 1.0, 0.3, 4.0, 0.2, -0.05))) < 1e-13);
  CHECK_TRUE(worst_error(reversed(make(zp::SegmentType::Clothoid, 0.0, 0.0, 0.0, 20.0, -0.3, 0.04))) < 1e-12);
  CHECK_TRUE(worst_error(reversed(make(zp::SegmentType::Clothoid, 0.0, 0.0, 0.0, 50.0, 0.5, 1e-4))) < 1e-12);
  // Backing along a forward segment from its end (steering curvature at the end, sharpness
  // negated) retraces it: ends at its start pose.
  const zp::Segment<double> f = make(zp::SegmentType::Clothoid, 2.0, 1.0, 0.3, 6.0, 0.1, 0.03);
  zp::Segment<double> b = reversed(make(zp::SegmentType::Clothoid, 0.0, 0.0, 0.0, 6.0, 0.1 + 0.03 * 6.0, -0.03));
  b.start = zp::end_pose(f);
  const Pose2<double> back = zp::end_pose(b);
  DOUBLES_EQUAL(2.0, back.x_m, 1e-14);
  DOUBLES_EQUAL(1.0, back.y_m, 1e-14);
  DOUBLES_EQUAL(0.3, back.psi_rad, 1e-14);
  // The steering curvature does not depend on the direction.
  DOUBLES_EQUAL(zp::kappa_at(f, 2.0), zp::kappa_at(reversed(f), 2.0), 0.0);
  zp::Segment<double> bad = f;
  bad.direction = 0;
  CHECK_TRUE(zp::segment_status(bad) == ztrack::Status::InvalidArgument);
  CHECK_TRUE(zp::segment_status(b) == ztrack::Status::Ok);
}

TEST(SegmentEval, TinySharpnessIsRobust) {
  // |sigma| s^2 tiny: must agree with the arc (and the quadrature), no blow-up from 1/sqrt(sigma).
  for (double sg : {1e-9, -1e-9, 1e-13, 1e-200}) {
    CHECK_TRUE(worst_error(make(zp::SegmentType::Clothoid, 0.0, 0.0, 0.4, 3.0, 0.2, sg)) < 1e-13);
    CHECK_TRUE(worst_error(make(zp::SegmentType::Clothoid, 0.0, 0.0, 0.4, 30.0, 0.2, sg)) < 1e-13);
    CHECK_TRUE(worst_error(make(zp::SegmentType::Clothoid, 0.0, 0.0, 0.4, 30.0, 0.0, sg)) < 1e-12);
  }
}

// Subnormal sharpness: sqrt(|sigma|/pi) underflows to 0 (float: from |sigma| < ~4e-45), which
// gave 0/0 = NaN; such a clothoid is the arc to rounding.
TEST(SegmentEval, SubnormalSharpnessIsTheArc) {
  for (double sg : {1e-310, -1e-310, 4.9e-324}) {
    zp::Segment<double> c = make(zp::SegmentType::Clothoid, 0.0, 0.0, 0.4, 30.0, 0.2, sg);
    zp::Segment<double> a = c;
    a.type = zp::SegmentType::Arc;
    DOUBLES_EQUAL(zp::end_pose(a).x_m, zp::end_pose(c).x_m, 1e-14);
    DOUBLES_EQUAL(zp::end_pose(a).y_m, zp::end_pose(c).y_m, 1e-14);
  }
  for (float sg : {1e-41f, -1e-41f, 1.4e-45f}) {
    zp::Segment<float> c;
    c.type = zp::SegmentType::Clothoid;
    c.length_m = 10.0f;
    c.kappa_start_per_m = 0.2f;
    c.sigma_per_m2 = sg;
    zp::Segment<float> a = c;
    a.type = zp::SegmentType::Arc;
    DOUBLES_EQUAL(double(zp::end_pose(a).x_m), double(zp::end_pose(c).x_m), 1e-6);
    DOUBLES_EQUAL(double(zp::end_pose(a).y_m), double(zp::end_pose(c).y_m), 1e-6);
  }
}

TEST(SegmentEval, KappaAtAndTypeFields) {
  const zp::Segment<double> c = make(zp::SegmentType::Clothoid, 0.0, 0.0, 0.0, 4.0, 0.2, -0.05);
  DOUBLES_EQUAL(0.2, zp::kappa_at(c, 0.0), 0.0);
  DOUBLES_EQUAL(0.1, zp::kappa_at(c, 2.0), 1e-15);
  DOUBLES_EQUAL(0.0, zp::kappa_at(c, 4.0), 1e-15);
  DOUBLES_EQUAL(0.0, zp::kappa_at(c, 9.0), 1e-15);  // clamped to the end
  // An arc ignores sigma and a line ignores both, whatever the fields hold.
  const zp::Segment<double> a = make(zp::SegmentType::Arc, 0.0, 0.0, 0.0, 4.0, 0.2, 5.0);
  DOUBLES_EQUAL(0.2, zp::kappa_at(a, 3.0), 0.0);
  DOUBLES_EQUAL(0.8, zp::end_pose(a).psi_rad, 1e-15);
  const zp::Segment<double> l = make(zp::SegmentType::Line, 1.0, 1.0, 0.0, 4.0, 0.2, 5.0);
  DOUBLES_EQUAL(0.0, zp::kappa_at(l, 3.0), 0.0);
  DOUBLES_EQUAL(5.0, zp::end_pose(l).x_m, 1e-15);
  DOUBLES_EQUAL(1.0, zp::end_pose(l).y_m, 1e-15);
}

TEST(SegmentEval, BadArcLengthGivesSafePose) {
  const zp::Segment<double> c = make(zp::SegmentType::Clothoid, 1.0, 2.0, 0.5, 4.0, 0.0, 0.05);
  const Pose2<double> p0 = zp::pose_at(c, std::nan(""));
  DOUBLES_EQUAL(1.0, p0.x_m, 0.0);
  DOUBLES_EQUAL(2.0, p0.y_m, 0.0);
  DOUBLES_EQUAL(0.5, p0.psi_rad, 0.0);
  const Pose2<double> pn = zp::pose_at(c, -3.0);
  DOUBLES_EQUAL(1.0, pn.x_m, 0.0);
  const Pose2<double> pe = zp::pose_at(c, 1e9);
  const Pose2<double> e = zp::end_pose(c);
  DOUBLES_EQUAL(e.x_m, pe.x_m, 0.0);
  DOUBLES_EQUAL(e.psi_rad, 0.5 + 0.4, 1e-15);
  CHECK_TRUE(zp::segment_status(c) == ztrack::Status::Ok);
  zp::Segment<double> bad = c;
  bad.length_m = -1.0;
  CHECK_TRUE(zp::segment_status(bad) == ztrack::Status::InvalidArgument);
  bad = c;
  bad.sigma_per_m2 = std::nan("");
  CHECK_TRUE(zp::segment_status(bad) == ztrack::Status::InvalidArgument);
}

TEST(SegmentEval, FloatInstantiation) {
  zp::Segment<float> c;
  c.type = zp::SegmentType::Clothoid;
  c.start = Pose2<float>{1.0f, 2.0f, 0.5f};
  c.length_m = 4.0f;
  c.kappa_start_per_m = 0.0f;
  c.sigma_per_m2 = 0.05f;
  const zp::Segment<double> cd = make(zp::SegmentType::Clothoid, 1.0, 2.0, 0.5, 4.0, 0.0, 0.05);
  const Pose2<float> pf = zp::end_pose(c);
  const Pose2<double> pd = zp::end_pose(cd);
  DOUBLES_EQUAL(pd.x_m, static_cast<double>(pf.x_m), 2e-6);
  DOUBLES_EQUAL(pd.y_m, static_cast<double>(pf.y_m), 2e-6);
  DOUBLES_EQUAL(pd.psi_rad, static_cast<double>(pf.psi_rad), 1e-6);
  DOUBLES_EQUAL(0.1, static_cast<double>(zp::kappa_at(c, 2.0f)), 1e-7);
  c.length_m = 40.0f;
  c.kappa_start_per_m = 0.3f;
  c.sigma_per_m2 = -0.015f;
  const zp::Segment<double> cd2 = make(zp::SegmentType::Clothoid, 1.0, 2.0, 0.5, 40.0, 0.3, -0.015);
  DOUBLES_EQUAL(zp::end_pose(cd2).x_m, static_cast<double>(zp::end_pose(c).x_m), 2e-4);
  DOUBLES_EQUAL(zp::end_pose(cd2).y_m, static_cast<double>(zp::end_pose(c).y_m), 2e-4);
}
