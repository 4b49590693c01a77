// Edge cases of the planner geometry (Fresnel integrals and their auxiliary function, segment
// evaluation, CC circle and CC turns), the analytic references and VehicleState::is_finite:
// refusals of bad input, rarely taken branches, float instantiations. Expected values come from
// long-double quadrature, closed forms or exact identities.
#include <cmath>
#include <limits>

#include "quadrature.hpp"
#include "ztrack/control/vehicle_state.hpp"
#include "ztrack/planner/cc_circle.hpp"
#include "ztrack/planner/cc_turn.hpp"
#include "ztrack/planner/fresnel.hpp"
#include "ztrack/planner/segment_eval.hpp"
#include "ztrack/reference/analytic.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

namespace zp = ztrack::planner;
namespace zr = ztrack::reference;
using ztrack::Pose2;
using ztrack::Status;
using ztrack::Vec2;

namespace {

const long double kPi = 3.141592653589793238462643383279502884L;
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();
const float kNaNf = std::numeric_limits<float>::quiet_NaN();
const float kInff = std::numeric_limits<float>::infinity();

// Normalised Fresnel integrals by long-double Gauss-Legendre quadrature.
long double ref_c(long double x) {
  const int panels = 20 + static_cast<int>(std::fabs(x) * std::fabs(x) * 4.0L);
  return ztrack_test::integrate([](long double t) { return std::cos(kPi * t * t / 2.0L); }, 0.0L, x, panels);
}
long double ref_s(long double x) {
  const int panels = 20 + static_cast<int>(std::fabs(x) * std::fabs(x) * 4.0L);
  return ztrack_test::integrate([](long double t) { return std::sin(kPi * t * t / 2.0L); }, 0.0L, x, panels);
}

// g(x) = ((0.5 - C) + i (0.5 - S)) e^(-i pi x^2 / 2) for x >= 0 from the quadrature.
void ref_aux(long double x, long double& g_re, long double& g_im) {
  const long double a_re = 0.5L - ref_c(x), a_im = 0.5L - ref_s(x);
  const long double ph = kPi * x * x / 2.0L;
  g_re = a_re * std::cos(ph) + a_im * std::sin(ph);
  g_im = a_im * std::cos(ph) - a_re * std::sin(ph);
}

// J(s) = int_0^s exp(i (k0 u + sigma u^2 / 2)) du by quadrature.
void ref_j(long double k0, long double sg, long double s, long double& re, long double& im) {
  const int panels = 20 + static_cast<int>(4.0L * s * (std::fabs(k0) + std::fabs(sg) * s));
  re = ztrack_test::integrate([=](long double u) { return std::cos(k0 * u + sg * u * u / 2.0L); }, 0.0L, s, panels);
  im = ztrack_test::integrate([=](long double u) { return std::sin(k0 * u + sg * u * u / 2.0L); }, 0.0L, s, panels);
}

zp::CcCircle<double> circle(double k, double sg) {
  zp::CcCircle<double> cc;
  CHECK_TRUE(zp::make_cc_circle(k, sg, cc) == Status::Ok);
  return cc;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
TEST_GROUP(FresnelEdges){};

// fresnel_aux: +-inf gives exactly 0, NaN gives NaN in both parts.
TEST(FresnelEdges, AuxNonFinite) {
  double gr = 1.0, gi = 1.0;
  zp::fresnel_aux(kInf, gr, gi);
  DOUBLES_EQUAL(0.0, gr, 0.0);
  DOUBLES_EQUAL(0.0, gi, 0.0);
  gr = 1.0;
  gi = 1.0;
  zp::fresnel_aux(-kInf, gr, gi);
  DOUBLES_EQUAL(0.0, gr, 0.0);
  DOUBLES_EQUAL(0.0, gi, 0.0);
  zp::fresnel_aux(kNaN, gr, gi);
  CHECK_TRUE(std::isnan(gr));
  CHECK_TRUE(std::isnan(gi));
}

// fresnel_aux above 1/eps: the leading asymptotic terms g = 1/(pi^2 x^3) + i/(pi x), also for -x.
TEST(FresnelEdges, AuxAsymptoticRegime) {
  for (double x : {1e17, -1e17, 1e100, 1e300}) {
    double gr = 0.0, gi = 0.0;
    zp::fresnel_aux(x, gr, gi);
    const long double ax = std::fabs(static_cast<long double>(x));
    const long double im = 1.0L / (kPi * ax);
    const long double re = im * im / ax;  // 1/(pi^2 x^3), may underflow to 0 for 1e300
    DOUBLES_EQUAL(static_cast<double>(im), gi, 1e-14 * static_cast<double>(im));
    DOUBLES_EQUAL(static_cast<double>(re), gr, 1e-14 * static_cast<double>(re) + 1e-320);
  }
}

// fresnel_aux at 1e6 (continued fraction, not yet asymptotic) matches the asymptotic series to 1e-14 relative.
TEST(FresnelEdges, AuxLargeContinuedFraction) {
  double gr = 0.0, gi = 0.0;
  zp::fresnel_aux(1e6, gr, gi);
  const long double x = 1e6L, p2 = kPi * kPi * x * x * x * x;
  const long double im = (1.0L - 3.0L / p2) / (kPi * x);
  const long double re = (1.0L - 15.0L / p2) / (kPi * kPi * x * x * x);
  DOUBLES_EQUAL(static_cast<double>(im), gi, 1e-14 * static_cast<double>(im));
  DOUBLES_EQUAL(static_cast<double>(re), gr, 1e-12 * static_cast<double>(re));
}

// fresnel_aux below the switch (series + phase) and above it, against quadrature; x < 0 acts as |x|.
TEST(FresnelEdges, AuxSeriesBranchAndNegativeArgument) {
  for (double x : {0.0, 0.3, 0.7, 1.2, 1.5, -0.7, -1.5, 2.5, -2.5}) {
    double gr = 0.0, gi = 0.0;
    zp::fresnel_aux(x, gr, gi);
    long double rr = 0.0L, ri = 0.0L;
    ref_aux(std::fabs(static_cast<long double>(x)), rr, ri);
    DOUBLES_EQUAL(static_cast<double>(rr), gr, 1e-14);
    DOUBLES_EQUAL(static_cast<double>(ri), gi, 1e-14);
  }
  // x = 0: g = (1 + i)/2 exactly.
  double gr = 0.0, gi = 0.0;
  zp::fresnel_aux(0.0, gr, gi);
  DOUBLES_EQUAL(0.5, gr, 1e-16);
  DOUBLES_EQUAL(0.5, gi, 1e-16);
}

// float fresnel: odd symmetry on both branches, and +-inf -> +-0.5, NaN -> NaN.
TEST(FresnelEdges, FloatNegativeAndNonFinite) {
  for (float x : {-0.5f, -1.25f, -2.0f, -3.7f, 2.0f, 0.5f}) {
    float c = 0.0f, s = 0.0f;
    zp::fresnel(x, c, s);
    const long double xl = static_cast<long double>(x);
    DOUBLES_EQUAL(static_cast<double>(ref_c(xl)), static_cast<double>(c), 2e-6);
    DOUBLES_EQUAL(static_cast<double>(ref_s(xl)), static_cast<double>(s), 2e-6);
  }
  float c = 0.0f, s = 0.0f;
  zp::fresnel(kInff, c, s);
  DOUBLES_EQUAL(0.5, static_cast<double>(c), 0.0);
  DOUBLES_EQUAL(0.5, static_cast<double>(s), 0.0);
  zp::fresnel(-kInff, c, s);
  DOUBLES_EQUAL(-0.5, static_cast<double>(c), 0.0);
  DOUBLES_EQUAL(-0.5, static_cast<double>(s), 0.0);
  zp::fresnel(kNaNf, c, s);
  CHECK_TRUE(std::isnan(c));
  CHECK_TRUE(std::isnan(s));
  // Above 1/eps_float (~8.4e6) the float result is (0.5, 0.5) exactly, with the sign of x.
  zp::fresnel(-1e8f, c, s);
  DOUBLES_EQUAL(-0.5, static_cast<double>(c), 0.0);
  DOUBLES_EQUAL(-0.5, static_cast<double>(s), 0.0);
}

// ---------------------------------------------------------------------------------------------
TEST_GROUP(SegmentEdges){};

// segment_status refuses each non-finite field, a negative length and a direction other than +-1 (double).
TEST(SegmentEdges, StatusRefusalsDouble) {
  zp::Segment<double> ok;
  ok.type = zp::SegmentType::Clothoid;
  ok.length_m = 2.0;
  ok.kappa_start_per_m = 0.1;
  ok.sigma_per_m2 = 0.05;
  CHECK_TRUE(zp::segment_status(ok) == Status::Ok);
  for (int f = 0; f < 6; ++f) {
    for (double bad : {kNaN, kInf, -kInf}) {
      zp::Segment<double> s = ok;
      double* fields[6] = {&s.start.x_m, &s.start.y_m, &s.start.psi_rad, &s.length_m, &s.kappa_start_per_m, &s.sigma_per_m2};
      *fields[f] = bad;
      CHECK_TRUE(zp::segment_status(s) == Status::InvalidArgument);
    }
  }
  zp::Segment<double> neg = ok;
  neg.length_m = -1e-300;
  CHECK_TRUE(zp::segment_status(neg) == Status::InvalidArgument);
  zp::Segment<double> zero = ok;
  zero.length_m = 0.0;
  CHECK_TRUE(zp::segment_status(zero) == Status::Ok);
  zp::Segment<double> dir = ok;
  dir.direction = 0;
  CHECK_TRUE(zp::segment_status(dir) == Status::InvalidArgument);
  dir.direction = -1;
  CHECK_TRUE(zp::segment_status(dir) == Status::Ok);
}

// segment_status refusals in float, and clamp_arc_length of a zero / negative length segment gives 0.
TEST(SegmentEdges, StatusRefusalsAndClampFloat) {
  zp::Segment<float> ok;
  ok.type = zp::SegmentType::Arc;
  ok.length_m = 3.0f;
  ok.kappa_start_per_m = 0.2f;
  CHECK_TRUE(zp::segment_status(ok) == Status::Ok);
  for (int f = 0; f < 6; ++f) {
    zp::Segment<float> s = ok;
    float* fields[6] = {&s.start.x_m, &s.start.y_m, &s.start.psi_rad, &s.length_m, &s.kappa_start_per_m, &s.sigma_per_m2};
    *fields[f] = (f % 2 == 0) ? kNaNf : kInff;
    CHECK_TRUE(zp::segment_status(s) == Status::InvalidArgument);
  }
  zp::Segment<float> neg = ok;
  neg.length_m = -0.5f;
  CHECK_TRUE(zp::segment_status(neg) == Status::InvalidArgument);
  DOUBLES_EQUAL(0.0, static_cast<double>(zp::clamp_arc_length(neg, 2.0f)), 0.0);
  neg.length_m = 0.0f;
  DOUBLES_EQUAL(0.0, static_cast<double>(zp::clamp_arc_length(neg, 2.0f)), 0.0);
  DOUBLES_EQUAL(3.0, static_cast<double>(zp::clamp_arc_length(ok, 7.0f)), 0.0);
  DOUBLES_EQUAL(0.0, static_cast<double>(zp::clamp_arc_length(ok, kNaNf)), 0.0);
  // Double: negative length clamps every s to 0 as well.
  zp::Segment<double> nd;
  nd.length_m = -2.0;
  DOUBLES_EQUAL(0.0, zp::clamp_arc_length(nd, 1.0), 0.0);
}

// Long clothoids whose both ends are far from the inflection point (g(w) branch): w0 >= 1.5 (sgn +1),
// w1 <= -1.5 (sgn -1) and the mirrored sigma < 0 cases, double, against quadrature.
TEST(SegmentEdges, FarFromInflectionBothSignsDouble) {
  const double cases[][3] = {{2.0, 0.01, 10.0}, {-2.0, 0.01, 10.0}, {2.0, -0.01, 10.0}, {-2.0, -0.01, 10.0},
                             {0.8, 0.05, 6.0},  {-0.8, 0.05, 6.0}};
  for (const auto& cs : cases) {
    double jr = 0.0, ji = 0.0;
    zp::clothoid_integral(cs[0], cs[1], cs[2], jr, ji);
    long double rr = 0.0L, ri = 0.0L;
    ref_j(cs[0], cs[1], cs[2], rr, ri);
    DOUBLES_EQUAL(static_cast<double>(rr), jr, 1e-12);
    DOUBLES_EQUAL(static_cast<double>(ri), ji, 1e-12);
  }
}

// (No float clothoid_integral here: it would instantiate fresnel_aux<float> next to fresnel_aux<double>,
// and gcov then records no branches of fresnel_aux for this file.)

// ---------------------------------------------------------------------------------------------
TEST_GROUP(CcCircleEdges){};

// make_cc_circle refuses NaN/inf limits and kappa or sigma <= 0, and resets `out` to zeros.
TEST(CcCircleEdges, RefusesBadLimits) {
  const double bad[][2] = {{kNaN, 1.0}, {kInf, 1.0}, {1.0, kNaN}, {1.0, kInf}, {1.0, 0.0},
                           {1.0, -1.0}, {0.0, 1.0},  {-1.0, 1.0}, {1.0, -kInf}};
  for (const auto& b : bad) {
    zp::CcCircle<double> cc = circle(1.0, 1.0);
    CHECK_TRUE(cc.r_m > 0.0);
    CHECK_TRUE(zp::make_cc_circle(b[0], b[1], cc) == Status::InvalidArgument);
    DOUBLES_EQUAL(0.0, cc.r_m, 0.0);
    DOUBLES_EQUAL(0.0, cc.mu_rad, 0.0);
    DOUBLES_EQUAL(0.0, cc.delta_min_rad, 0.0);
    DOUBLES_EQUAL(0.0, cc.kappa_max_per_m, 0.0);
  }
}

// Degenerate circles: theta_i = kappa^2/(2 sigma) overflows (r NaN), or mu = atan2(x_c, y_c)
// underflows to 0 (x_c ~ kappa/sigma ~ 1e-320 against y_c ~ 1/kappa = 1e20): InvalidArgument.
TEST(CcCircleEdges, RefusesDegenerateCircle) {
  zp::CcCircle<double> cc = circle(1.0, 1.0);
  CHECK_TRUE(zp::make_cc_circle(1e200, 1.0, cc) == Status::InvalidArgument);
  DOUBLES_EQUAL(0.0, cc.r_m, 0.0);
  cc = circle(1.0, 1.0);
  CHECK_TRUE(zp::make_cc_circle(1e-20, 1e300, cc) == Status::InvalidArgument);
  DOUBLES_EQUAL(0.0, cc.r_m, 0.0);
}

// ---------------------------------------------------------------------------------------------
TEST_GROUP(CcTurnEdges){};

// cc_turn wraps deflections outside [-4 pi, 6 pi) with the general wrap: -20 and 25 rad give the
// turns of -20 + 8 pi, 25 - 6 pi and -30 + 10 pi (long double); -inf is refused.
TEST(CcTurnEdges, WrapsLargeDeflections) {
  const zp::CcCircle<double> cc = circle(1.0, 1.0);
  const double ins[] = {-20.0, 25.0, -30.0};
  const long double wrapped[] = {-20.0L + 8.0L * kPi, 25.0L - 6.0L * kPi, -30.0L + 10.0L * kPi};
  for (int i = 0; i < 3; ++i) {
    zp::CcTurn<double> t;
    CHECK_TRUE(zp::cc_turn(cc, ins[i], t) == Status::Ok);
    DOUBLES_EQUAL(static_cast<double>(wrapped[i]), t.delta_rad, 1e-13);
    CHECK_TRUE(t.kind == zp::CcTurnKind::Full);  // all >= delta_min = 1
    DOUBLES_EQUAL(2.0 + (static_cast<double>(wrapped[i]) - 1.0), t.length_m, 1e-12);
  }
  zp::CcTurn<double> t;
  CHECK_TRUE(zp::cc_turn(cc, -kInf, t) == Status::InvalidArgument);
  CHECK_TRUE(t.kind == zp::CcTurnKind::Straight);
  DOUBLES_EQUAL(2.0 * cc.r_m * cc.sin_mu, t.length_m, 1e-15);
}

// A deflection exactly delta_min - 2 pi with no elementary path (D <= 0) loops to exactly delta_min:
// a full turn with no arc (limits 3, 0.75: delta_min = 12, clothoids of 4 m); 1e-9 rad less needs
// the next loop, delta + 4 pi.
TEST(CcTurnEdges, LoopLandsExactlyOnDeltaMin) {
  const zp::CcCircle<double> cc = circle(3.0, 0.75);
  DOUBLES_EQUAL(12.0, cc.delta_min_rad, 0.0);
  const double d = 12.0 - 2.0 * M_PI;  // exact in double
  double sig = 0.0, len = 0.0;
  CHECK_FALSE(zp::cc_elementary(cc, d, sig, len));
  zp::CcTurn<double> t;
  CHECK_TRUE(zp::cc_turn(cc, d, t) == Status::Ok);
  CHECK_TRUE(t.kind == zp::CcTurnKind::Full);
  DOUBLES_EQUAL(12.0, t.delta_rad, 0.0);
  DOUBLES_EQUAL(0.0, t.arc_length_m, 0.0);
  DOUBLES_EQUAL(8.0, t.length_m, 0.0);
  const double dl = d - 1e-9;
  CHECK_TRUE(zp::cc_turn(cc, dl, t) == Status::Ok);
  DOUBLES_EQUAL(static_cast<double>(static_cast<long double>(dl) + 4.0L * kPi), t.delta_rad, 1e-14);
  DOUBLES_EQUAL(t.delta_rad - 12.0, t.arc_length_m * 3.0, 1e-13);
}

// cc_elementary returns false for a circle left zeroed by a failed make_cc_circle (chord 0) and for
// limits tighter than the elementary sharpness / curvature (sigma' ~ 0.997, kappa' ~ 0.947 at 0.9 rad).
TEST(CcTurnEdges, ElementaryRefusesOutsideLimits) {
  zp::CcCircle<double> zero;
  CHECK_TRUE(zp::make_cc_circle(-1.0, 1.0, zero) == Status::InvalidArgument);
  double sig = -1.0, len = -1.0;
  CHECK_FALSE(zp::cc_elementary(zero, 0.5, sig, len));
  DOUBLES_EQUAL(-1.0, sig, 0.0);  // outputs untouched on refusal
  DOUBLES_EQUAL(-1.0, len, 0.0);
  zp::CcCircle<double> cc = circle(1.0, 1.0);
  const double d = 0.9;
  // Independent sigma' = pi D^2 / (r sin(d/2 + mu))^2, D = C(x) cos(d/2) + S(x) sin(d/2), x = sqrt(d/pi).
  const long double x = std::sqrt(static_cast<long double>(d) / kPi);
  const long double D = ref_c(x) * std::cos(0.45L) + ref_s(x) * std::sin(0.45L);
  const long double hc = static_cast<long double>(cc.r_m) * std::sin(0.45L + static_cast<long double>(cc.mu_rad));
  const long double sigp = kPi * D * D / (hc * hc);
  const long double kapp = std::sqrt(sigp * static_cast<long double>(d));
  CHECK_TRUE(zp::cc_elementary(cc, d, sig, len));
  DOUBLES_EQUAL(static_cast<double>(sigp), sig, 1e-13);
  DOUBLES_EQUAL(static_cast<double>(std::sqrt(static_cast<long double>(d) / sigp)), len, 1e-13);
  zp::CcCircle<double> tight = cc;
  tight.sigma_max_per_m2 = static_cast<double>(sigp) * 0.999;
  CHECK_FALSE(zp::cc_elementary(tight, d, sig, len));
  tight = cc;
  tight.kappa_max_per_m = static_cast<double>(kapp) * 0.999;
  CHECK_FALSE(zp::cc_elementary(tight, d, sig, len));
  tight.kappa_max_per_m = static_cast<double>(kapp) * 1.001;
  CHECK_TRUE(zp::cc_elementary(tight, d, sig, len));
}

// append_cc_turn of a straight turn: one line of 2 r sin(mu) along the start heading.
TEST(CcTurnEdges, AppendStraightTurn) {
  const zp::CcCircle<double> cc = circle(0.2, 0.05);
  zp::CcTurn<double> t;
  CHECK_TRUE(zp::cc_turn(cc, 0.0, t) == Status::Ok);
  CHECK_TRUE(t.kind == zp::CcTurnKind::Straight);
  zp::CcPath<double, 4> path;
  Pose2<double> end;
  const Pose2<double> start{1.0, -2.0, 0.6};
  CHECK_TRUE(zp::append_cc_turn(t, zp::TurnDir::Right, start, path, end) == Status::Ok);
  LONGS_EQUAL(1, path.size());
  CHECK_TRUE(path[0].type == zp::SegmentType::Line);
  const double L = 2.0 * cc.r_m * cc.sin_mu;
  DOUBLES_EQUAL(L, path[0].length_m, 1e-15);
  DOUBLES_EQUAL(1.0 + L * std::cos(0.6), end.x_m, 1e-12);
  DOUBLES_EQUAL(-2.0 + L * std::sin(0.6), end.y_m, 1e-12);
  DOUBLES_EQUAL(0.6, end.psi_rad, 0.0);
}

// A default (zero-length straight) turn appends nothing: Ok, path unchanged, end = start.
TEST(CcTurnEdges, AppendZeroLengthTurnOmitsSegment) {
  const zp::CcTurn<double> t{};
  zp::CcPath<double, 4> path;
  Pose2<double> end{9.0, 9.0, 9.0};
  const Pose2<double> start{1.0, 2.0, 3.0};
  CHECK_TRUE(zp::append_cc_turn(t, zp::TurnDir::Left, start, path, end) == Status::Ok);
  LONGS_EQUAL(0, path.size());
  DOUBLES_EQUAL(1.0, end.x_m, 0.0);
  DOUBLES_EQUAL(2.0, end.y_m, 0.0);
  DOUBLES_EQUAL(3.0, end.psi_rad, 0.0);
}

// A full turn (3 segments) into a path of capacity 4 already holding 2: CapacityExceeded, path unchanged,
// end = start; at delta = delta_min the two clothoids (no arc) fit.
TEST(CcTurnEdges, AppendCapacityExceeded) {
  const zp::CcCircle<double> cc = circle(1.0, 1.0);
  zp::CcTurn<double> t;
  CHECK_TRUE(zp::cc_turn(cc, 2.0, t) == Status::Ok);
  CHECK_TRUE(t.kind == zp::CcTurnKind::Full);
  zp::CcPath<double, 4> path;
  zp::Segment<double> line;
  line.length_m = 1.0;
  CHECK_TRUE(path.push(line) == Status::Ok);
  CHECK_TRUE(path.push(line) == Status::Ok);
  Pose2<double> end{9.0, 9.0, 9.0};
  const Pose2<double> start{0.5, 0.25, -1.0};
  CHECK_TRUE(zp::append_cc_turn(t, zp::TurnDir::Left, start, path, end) == Status::CapacityExceeded);
  LONGS_EQUAL(2, path.size());
  DOUBLES_EQUAL(0.5, end.x_m, 0.0);
  DOUBLES_EQUAL(0.25, end.y_m, 0.0);
  DOUBLES_EQUAL(-1.0, end.psi_rad, 0.0);
  // At delta = delta_min exactly the arc is empty: two clothoids fit, heading turns by delta_min.
  CHECK_TRUE(zp::cc_turn(cc, cc.delta_min_rad, t) == Status::Ok);
  DOUBLES_EQUAL(0.0, t.arc_length_m, 0.0);
  CHECK_TRUE(zp::append_cc_turn(t, zp::TurnDir::Left, start, path, end) == Status::Ok);
  LONGS_EQUAL(4, path.size());
  CHECK_TRUE(path[2].type == zp::SegmentType::Clothoid);
  CHECK_TRUE(path[3].type == zp::SegmentType::Clothoid);
  DOUBLES_EQUAL(-1.0 + cc.delta_min_rad, end.psi_rad, 1e-14);
}

// Appending an elementary right turn: two clothoids of +-sigma', peak curvature sigma' len, heading -delta.
TEST(CcTurnEdges, AppendElementaryRightTurn) {
  const zp::CcCircle<double> cc = circle(1.0, 1.0);
  zp::CcTurn<double> t;
  CHECK_TRUE(zp::cc_turn(cc, 0.5, t) == Status::Ok);
  CHECK_TRUE(t.kind == zp::CcTurnKind::Elementary);
  zp::CcPath<double, 4> path;
  Pose2<double> end;
  CHECK_TRUE(zp::append_cc_turn(t, zp::TurnDir::Right, Pose2<double>{}, path, end) == Status::Ok);
  LONGS_EQUAL(2, path.size());
  DOUBLES_EQUAL(-t.sigma_per_m2, path[0].sigma_per_m2, 0.0);
  DOUBLES_EQUAL(-t.sigma_per_m2 * t.clothoid_length_m, path[1].kappa_start_per_m, 0.0);
  DOUBLES_EQUAL(t.sigma_per_m2, path[1].sigma_per_m2, 0.0);
  DOUBLES_EQUAL(-0.5, end.psi_rad, 1e-14);
}

// ---------------------------------------------------------------------------------------------
TEST_GROUP(AnalyticEdges){};

// Every analytic reference refuses a non-finite time and each non-finite parameter (NotFinite,
// output reset to zeros), in double.
TEST(AnalyticEdges, NonFiniteRefusalsDouble) {
  using V = Vec2<double>;
  const V ok(1.0, 2.0), bad(kNaN, 0.0), bad2(0.0, kInf);
  ztrack::ReferenceDerivatives<double> out;
  auto expect_refused = [&](Status st) {
    CHECK_TRUE(st == Status::NotFinite);
    DOUBLES_EQUAL(0.0, out.p_m.x(), 0.0);
    DOUBLES_EQUAL(0.0, out.v_m_s.y(), 0.0);
  };
  expect_refused(zr::LineReference<double>(ok, ok).evaluate(kNaN, out));
  expect_refused(zr::LineReference<double>(bad, ok).evaluate(1.0, out));
  expect_refused(zr::LineReference<double>(ok, bad2).evaluate(1.0, out));
  CHECK_TRUE(zr::LineReference<double>(ok, ok).evaluate(1.0, out) == Status::Ok);
  DOUBLES_EQUAL(2.0, out.p_m.x(), 0.0);

  expect_refused(zr::CircleReference<double>(ok, 1.0, 1.0, 0.0).evaluate(kInf, out));
  expect_refused(zr::CircleReference<double>(bad2, 1.0, 1.0, 0.0).evaluate(1.0, out));
  expect_refused(zr::CircleReference<double>(ok, kNaN, 1.0, 0.0).evaluate(1.0, out));
  expect_refused(zr::CircleReference<double>(ok, 1.0, kInf, 0.0).evaluate(1.0, out));
  expect_refused(zr::CircleReference<double>(ok, 1.0, 1.0, kNaN).evaluate(1.0, out));

  expect_refused(zr::CosineReference<double>(ok, 1.0, 1.0, 1.0).evaluate(-kInf, out));
  expect_refused(zr::CosineReference<double>(bad, 1.0, 1.0, 1.0).evaluate(1.0, out));
  expect_refused(zr::CosineReference<double>(ok, kNaN, 1.0, 1.0).evaluate(1.0, out));
  expect_refused(zr::CosineReference<double>(ok, 1.0, kInf, 1.0).evaluate(1.0, out));
  expect_refused(zr::CosineReference<double>(ok, 1.0, 1.0, kNaN).evaluate(1.0, out));

  expect_refused(zr::LemniscateReference<double>(ok, 1.0, 1.0).evaluate(kNaN, out));
  expect_refused(zr::LemniscateReference<double>(bad2, 1.0, 1.0).evaluate(1.0, out));
  expect_refused(zr::LemniscateReference<double>(ok, kInf, 1.0).evaluate(1.0, out));
  expect_refused(zr::LemniscateReference<double>(ok, 1.0, kNaN).evaluate(1.0, out));

  expect_refused(zr::StationaryReference<double>(ok).evaluate(kInf, out));
  expect_refused(zr::StationaryReference<double>(bad).evaluate(0.0, out));
  CHECK_TRUE(zr::StationaryReference<double>(ok).evaluate(5.0, out) == Status::Ok);
  DOUBLES_EQUAL(2.0, out.p_m.y(), 0.0);
}

// The reverse wrapper passes the refusal through and still marks direction -1.
TEST(AnalyticEdges, ReverseWrapperPassesRefusal) {
  const zr::ReverseLineReference<double> r(zr::LineReference<double>(Vec2<double>(0.0, 0.0), Vec2<double>(kNaN, 1.0)));
  ztrack::ReferenceDerivatives<double> out;
  CHECK_TRUE(r.evaluate(1.0, out) == Status::NotFinite);
  LONGS_EQUAL(-1, out.direction);
}

// float circle and lemniscate: refusals and the closed form at t = 1 against long double.
TEST(AnalyticEdges, FloatCircleAndLemniscate) {
  using V = Vec2<float>;
  ztrack::ReferenceDerivatives<float> out;
  CHECK_TRUE(zr::CircleReference<float>(V(0.0f, 0.0f), 2.0f, kNaNf, 0.0f).evaluate(1.0f, out) == Status::NotFinite);
  CHECK_TRUE(zr::LemniscateReference<float>(V(0.0f, 0.0f), kInff, 1.0f).evaluate(1.0f, out) == Status::NotFinite);
  CHECK_TRUE(zr::CircleReference<float>(V(1.0f, -1.0f), 2.0f, 0.5f, 0.25f).evaluate(1.0f, out) == Status::Ok);
  DOUBLES_EQUAL(static_cast<double>(1.0L + 2.0L * std::cos(0.75L)), static_cast<double>(out.p_m.x()), 1e-6);
  DOUBLES_EQUAL(static_cast<double>(2.0L * 0.125L * std::sin(0.75L)), static_cast<double>(out.j_m_s3.x()), 1e-6);
  CHECK_TRUE(zr::LemniscateReference<float>(V(0.0f, 0.0f), 3.0f, 0.5f).evaluate(1.0f, out) == Status::Ok);
  DOUBLES_EQUAL(static_cast<double>(1.5L * std::sin(1.0L)), static_cast<double>(out.p_m.y()), 1e-6);
  DOUBLES_EQUAL(static_cast<double>(-4.0L * 3.0L * 0.125L * std::cos(1.0L)), static_cast<double>(out.j_m_s3.y()), 1e-6);
}

// ---------------------------------------------------------------------------------------------
TEST_GROUP(VehicleStateEdges){};

// is_finite is false as soon as any one of the six fields is NaN or +-inf (double only: a second
// instantiation of this function template in one file loses its branch records in gcov).
TEST(VehicleStateEdges, IsFiniteEachField) {
  ztrack::control::VehicleState<double> x{1.0, 2.0, 0.5, 3.0, 0.1, 0.05};
  CHECK_TRUE(ztrack::control::is_finite(x));
  for (int f = 0; f < 6; ++f) {
    for (double bad : {kNaN, kInf, -kInf}) {
      ztrack::control::VehicleState<double> y = x;
      double* fields[6] = {&y.x_m, &y.y_m, &y.psi_rad, &y.v_m_s, &y.omega_rad_s, &y.phi_rad};
      *fields[f] = bad;
      CHECK_FALSE(ztrack::control::is_finite(y));
    }
  }
}
