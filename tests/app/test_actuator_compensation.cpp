// Pins app/actuator_compensation.hpp piece by piece: the model check, decay() (libm exp for the
// IEEE types, the halving / Taylor / squaring path for Fixed), the sampled-lag constants and the
// lag inversion, the command ring, and ActuatorCompensator's configuration, channel order and
// queue, estimate, prediction, step-3 command and history; double, float and Fixed (Q31.32).
// Every expected value is computed independently: long double libm, closed forms, hand values.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <type_traits>

#include "scalar_testing.hpp"
#include "ztrack/app/actuator_compensation.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_eigen.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;
using ztrack_test::is_fixed;
using ztrack_test::not_finite;
using ztrack_test::resolution;
using ztrack_test::scalar_name;
using ztrack_test::spacing_above;
using ztrack_test::to_double;
using ld = long double;

namespace {

constexpr ld kScale = 4294967296.0L;  // 2^32, Fixed's raw units per 1

/// x as long double (exact for every Scalar here).
template <class S>
ld L(S x) {
  return static_cast<ld>(to_double(x));
}

/// |actual - expected| <= tol, named by the Scalar.
#define NEAR(expected, actual, tol) \
  DOUBLES_EQUAL_TEXT(static_cast<double>(expected), to_double(actual), (tol), scalar_name<S>())
/// Exact equality of two S values (compared as double, which is exact for these magnitudes).
#define SAME(expected, actual) DOUBLES_EQUAL_TEXT(to_double(expected), to_double(actual), 0.0, scalar_name<S>())

template <class S>
app::ActuatorModel<S> act_model(double delay_steer_s, double tau_steer_s, double delay_accel_s, double tau_accel_s) {
  app::ActuatorModel<S> a;
  a.delay_steer_s = S(delay_steer_s);
  a.tau_steer_s = S(tau_steer_s);
  a.delay_accel_s = S(delay_accel_s);
  a.tau_accel_s = S(tau_accel_s);
  return a;
}

template <class S>
app::VehicleLimits<S> limits() {
  app::VehicleLimits<S> v;
  v.wheelbase_m = S(2.5);
  v.max_steer_rad = S(0.6);
  v.max_steer_rate_rad_s = S(2);
  v.max_accel_m_s2 = S(4);
  v.brake_accel_m_s2 = S(2);
  return v;
}

/// The i-th field of the model (the order of validate_actuator_model's array).
template <class S>
S& field(app::ActuatorModel<S>& a, int i) {
  return i == 0 ? a.delay_steer_s : (i == 1 ? a.tau_steer_s : (i == 2 ? a.delay_accel_s : a.tau_accel_s));
}

/// The extended state with only the actuator outputs set (what command_for reads).
template <class S>
app::ActuatedStateVec<S> outputs(S xi_rad_s, S accel_m_s2) {
  app::ActuatedStateVec<S> z = app::ActuatedStateVec<S>::Constant(S(0));
  z[5] = xi_rad_s;
  z[6] = accel_m_s2;
  return z;
}

/// A command of one channel and the time it starts to act (send time + dead time).
struct Acting {
  ld from_s;
  ld value;
};
/// Output at t of the lag tau started at rest at t0 under piecewise-constant commands
/// (superposition of the steps: every jump of the command acting before t contributes
/// jump (1 - e^(-(t - max(from, t0)) / tau))); independent of the compensator's piecewise update.
ld lag_from_rest(const Acting* c, int n, ld tau_s, ld t0_s, ld t_s) {
  ld y = 0.0L, prev = 0.0L;
  for (int j = 0; j < n; ++j) {
    if (!(c[j].from_s < t_s)) break;
    const ld start = c[j].from_s > t0_s ? c[j].from_s : t0_s;
    y += (c[j].value - prev) * (1.0L - std::exp(-(t_s - start) / tau_s));
    prev = c[j].value;
  }
  return y;
}

ld clampl(ld x, ld lim) { return x > lim ? lim : (x < -lim ? -lim : x); }

}  // namespace

TEST_GROUP(ActuatorCompensation) {
  void setup() override { fixed::clear_flags(); }
};

// ---- validate_actuator_model --------------------------------------------------------------

// A model with every field in [0, 1] s (both ends included) is accepted.
template <class S>
static void valid_models_ok() {
  CHECK_EQUAL(int(Status::Ok), int(app::validate_actuator_model<S>(act_model<S>(0, 0, 0, 0))));
  CHECK_EQUAL(int(Status::Ok), int(app::validate_actuator_model<S>(act_model<S>(1, 1, 1, 1))));
  CHECK_EQUAL(int(Status::Ok), int(app::validate_actuator_model<S>(act_model<S>(0.03, 0.05, 0.02, 0.1))));
}
TEST(ActuatorCompensation, ValidModelIsOkDouble) { valid_models_ok<double>(); }
TEST(ActuatorCompensation, ValidModelIsOkFloat) { valid_models_ok<float>(); }
TEST(ActuatorCompensation, ValidModelIsOkFixed) { valid_models_ok<Fixed>(); }

// Each field alone is refused when non-finite (NaN; Fixed: +-inf, it has no NaN), negative
// (down to the smallest negative value) or above 1 s (from the next value above 1).
template <class S>
static void each_bad_field_refused() {
  const S bad[] = {not_finite<S>(), -not_finite<S>(), -spacing_above(S(0)), S(-0.5),
                   S(1) + spacing_above(S(1)), S(2)};
  for (int i = 0; i < 4; ++i) {
    for (S b : bad) {
      app::ActuatorModel<S> a = act_model<S>(0.03, 0.05, 0.02, 0.1);
      field(a, i) = b;
      CHECK_EQUAL_TEXT(int(Status::InvalidArgument), int(app::validate_actuator_model<S>(a)), scalar_name<S>());
    }
  }
}
TEST(ActuatorCompensation, EachBadFieldIsInvalidDouble) { each_bad_field_refused<double>(); }
TEST(ActuatorCompensation, EachBadFieldIsInvalidFloat) { each_bad_field_refused<float>(); }
TEST(ActuatorCompensation, EachBadFieldIsInvalidFixed) { each_bad_field_refused<Fixed>(); }

// ---- decay ---------------------------------------------------------------------------------

// IEEE types: decay is libm's exp(-x), within 1 ulp of the long double value.
TEST(ActuatorCompensation, DecayIeeeIsExp) {
  const double xs[] = {0.0, 0.01, 0.5, 0.7, 3.0, 10.0, 40.0};
  for (double x : xs) {
    const ld exact = std::exp(-static_cast<ld>(x));
    DOUBLES_EQUAL(static_cast<double>(exact), app::decay<double>(x), 2.3e-16 * static_cast<double>(exact));
    const float xf = static_cast<float>(x);
    const ld exact_f = std::exp(-static_cast<ld>(xf));
    DOUBLES_EQUAL(static_cast<double>(exact_f), static_cast<double>(app::decay<float>(xf)),
                  1.2e-7 * static_cast<double>(exact_f));
  }
  DOUBLES_EQUAL(1.0, app::decay<double>(0.0), 0.0);
}

// Fixed (no exp: halvings to x <= 1/2, 12-term Taylor series, squaring back): within 2 ulp
// (2^-31 = 4.7e-10) of exp(-x) at the listed points, exactly 1 at 0, no arithmetic flag.
// Measured (x86-64, long double reference): 0 / 0.68 / 0.51 / 1.44 / 0.40 / 0.21 / 0.00 ulp at
// x = 0 / 0.01 / 0.5 / 0.7 / 3 / 10 / 40. The series alone (x <= 1/2, no halving: 0.01 and 0.5)
// is 12 products and 12 quotients each rounded (0.5 ulp) on terms below 1/2 in magnitude, so a
// few ulp at most; each squaring s -> s^2 scales the absolute error by 2s (relative by 2), i.e.
// 2^h relatively after h halvings, but absolute errors shrink with s, which is why 10 and 40
// (5 and 7 halvings) are as close as the short ones; exp(-40) = 4e-18 rounds to 0.
TEST(ActuatorCompensation, DecayFixedSeriesAtListedPoints) {
  const double xs[] = {0.0, 0.01, 0.5, 0.7, 3.0, 10.0, 40.0};
  for (double x : xs) {
    const Fixed q(x);
    const Fixed d = app::decay<Fixed>(q);
    const ld exact = std::exp(-static_cast<ld>(q.raw()) / kScale);
    const double err_ulp = static_cast<double>(std::fabs(static_cast<ld>(d.raw()) - exact * kScale));
    CHECK_TEXT(err_ulp <= 2.0, "decay<Fixed> off by more than 2 ulp");
  }
  CHECK(app::decay<Fixed>(Fixed(0)) == Fixed(1));
  CHECK(app::decay<Fixed>(Fixed(40)) == Fixed(0));
  CHECK(fixed::flags() == 0u);
}

// Fixed over every halving count 0..7 (x in (0, 64], 4,000 pseudo-random raw values per binade
// (2^(h-2), 2^(h-1)]): within 8 ulp (1.9e-9) of exp(-x). Measured over 300,000 points per
// binade: worst 3.6 / 5.5 / 6.8 / 4.2 / 1.5 / 0.54 / 0.50 / 0 ulp for 0..7 halvings (6.8 ulp
// at x = 1.0998, two halvings: series error ~3.6 ulp times 2s ~ 1.5 per squaring); these 32,000
// points: 4.7 ulp (printed).
TEST(ActuatorCompensation, DecayFixedSweepEveryHalvingCount) {
  std::uint64_t state = 0x5EEDull;
  auto next = [&state]() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
  double worst = 0.0, at = 0.0;
  for (int h = 0; h <= 7; ++h) {
    const std::int64_t lo = h == 0 ? 0 : (Fixed::kOneRaw >> 1) << (h - 1);  // 2^(h-2)
    const std::int64_t hi = (Fixed::kOneRaw >> 1) << h;                      // 2^(h-1)
    for (int i = 0; i < 4000; ++i) {
      const std::int64_t r = lo + 1 + static_cast<std::int64_t>(next() % static_cast<std::uint64_t>(hi - lo));
      const Fixed d = app::decay<Fixed>(Fixed::from_raw(r));
      const ld exact = std::exp(-static_cast<ld>(r) / kScale);
      const double e = static_cast<double>(std::fabs(static_cast<ld>(d.raw()) - exact * kScale));
      if (e > worst) {
        worst = e;
        at = static_cast<double>(static_cast<ld>(r) / kScale);
      }
    }
  }
  std::printf("\n  decay<Fixed> worst %.3f ulp at x = %.9g (32000 points)", worst, at);
  CHECK(worst <= 8.0);
  CHECK(fixed::flags() == 0u);
}

// ---- sampled_lag, invert_lag ---------------------------------------------------------------

// tau = 0: e = 0 and rho = 1 exactly (no lag: the inversion is the identity).
template <class S>
static void sampled_lag_zero_tau() {
  const app::SampledLag<S> l = app::sampled_lag<S>(S(0), S(0.01));
  SAME(S(0), l.e);
  SAME(S(1), l.rho);
}
TEST(ActuatorCompensation, SampledLagZeroTauDouble) { sampled_lag_zero_tau<double>(); }
TEST(ActuatorCompensation, SampledLagZeroTauFloat) { sampled_lag_zero_tau<float>(); }
TEST(ActuatorCompensation, SampledLagZeroTauFixed) { sampled_lag_zero_tau<Fixed>(); }

// tau > 0: e = exp(-T/tau), rho = (1 - beta)/(1 - e) with beta = (tau/T)(1 - e), against long
// double from the same S inputs. Tolerance: e within 2 units of resolution (relative for IEEE,
// e ~ 1; absolute 2^-32 for Fixed); rho within 2 (1 + (tau/T)^2) units: 1 - beta cancels (beta
// -> 1 - T/(2 tau)), so the error of e times tau/T, divided by 1 - e ~ T/tau. Measured for Fixed
// at T = 0.01: rho off 8.2e-10 / 2.1e-9 / 8.8e-9 / 3.8e-7 / 1.6e-6 for tau = 0.02 / 0.05 / 0.1
// / 0.5 / 1 s (0.4 to 0.9 of the bound; at tau = 1 s only ~6 significant digits); double 5e-13
// at tau = 1 s.
template <class S>
static void sampled_lag_positive_tau() {
  const double taus[] = {0.02, 0.05, 0.1, 0.5, 1.0};
  for (double tau : taus) {
    const S tau_s = S(tau), T = S(0.01);
    const app::SampledLag<S> l = app::sampled_lag<S>(tau_s, T);
    const ld e = std::exp(-L(T) / L(tau_s));
    const ld beta = L(tau_s) / L(T) * (1.0L - e);
    const ld rho = (1.0L - beta) / (1.0L - e);
    const double ratio = tau / 0.01;
    NEAR(e, l.e, 2.0 * resolution<S>());
    NEAR(rho, l.rho, 2.0 * (1.0 + ratio * ratio) * resolution<S>());
  }
}
TEST(ActuatorCompensation, SampledLagPositiveTauDouble) { sampled_lag_positive_tau<double>(); }
TEST(ActuatorCompensation, SampledLagPositiveTauFloat) { sampled_lag_positive_tau<float>(); }
TEST(ActuatorCompensation, SampledLagPositiveTauFixed) { sampled_lag_positive_tau<Fixed>(); }

// invert_lag by hand: e = 1/2, rho = 3/4, m_k = 2, m_prev = 1, y0 = 1: target 2 + 1/4 = 9/4,
// c = (9/4 - 1/2) / (1/2) = 7/2 (every step exact in all three Scalars); tau = 0 gives m_k.
template <class S>
static void invert_lag_by_hand() {
  app::SampledLag<S> l;
  l.e = S(0.5);
  l.rho = S(0.75);
  SAME(S(3.5), app::invert_lag<S>(l, S(2), S(1), S(1)));
  SAME(S(-3.5), app::invert_lag<S>(l, S(-2), S(-1), S(-1)));
  // Constant input (m_k = m_prev): the command that takes y0 = 0 to m_k in one period, 2 m_k.
  SAME(S(3), app::invert_lag<S>(l, S(1.5), S(1.5), S(0)));
  const app::SampledLag<S> none{};
  SAME(S(1.25), app::invert_lag<S>(none, S(1.25), S(-7), S(3)));
}
TEST(ActuatorCompensation, InvertLagByHandDouble) { invert_lag_by_hand<double>(); }
TEST(ActuatorCompensation, InvertLagByHandFloat) { invert_lag_by_hand<float>(); }
TEST(ActuatorCompensation, InvertLagByHandFixed) { invert_lag_by_hand<Fixed>(); }

// The inversion's claim on a ramp input m_k = r (k + 1/2) T (the held means of u = r t): driven
// by c_k = invert_lag(m_k, m_{k-1}, y_k) from y_0 = 0, the exact lag (y_{k+1} = c + (y_k - c) e)
// is deadbeat on the target after one period, and its mean over an interval, c + (y_k - c)
// (tau/T)(1 - e), equals m_k from the third interval on (the first step has no previous input,
// so its target is off the ramp's). Simulation and means in long double; only the
// compensator's constants and commands in S. The mean is off by the error of rho times the
// target step r T = 0.02 (Fixed: 9e-9 x 0.02 = 1.8e-10). Measured 5.6e-17 (double), 2.7e-8
// (float), 1.75e-10 (Fixed); tolerance 1e-15, 1e-7, 1e-9.
template <class S>
static void invert_lag_ramp_mean_exact(double tol) {
  const S T = S(0.01), tau = S(0.05);
  const app::SampledLag<S> l = app::sampled_lag<S>(tau, T);
  const ld e = std::exp(-L(T) / L(tau)), beta = L(tau) / L(T) * (1.0L - e);
  const double r = 2.0;  // rad/s^2 (a steering-rate ramp)
  ld y = 0.0L;
  S m_prev = S(0);
  for (int k = 0; k < 30; ++k) {
    const S m_k = S(r * (k + 0.5) * 0.01);
    const S cmd = app::invert_lag<S>(l, m_k, k == 0 ? m_k : m_prev, S(static_cast<double>(y)));
    const ld c = L(cmd);
    const ld mean = c + (y - c) * beta;
    if (k >= 2) NEAR(L(m_k), mean, tol);
    y = c + (y - c) * e;
    m_prev = m_k;
  }
}
TEST(ActuatorCompensation, InvertLagRampMeanExactDouble) { invert_lag_ramp_mean_exact<double>(1e-15); }
TEST(ActuatorCompensation, InvertLagRampMeanExactFloat) { invert_lag_ramp_mean_exact<float>(1e-7); }
TEST(ActuatorCompensation, InvertLagRampMeanExactFixed) { invert_lag_ramp_mean_exact<Fixed>(1e-9); }

// ---- CommandHistory ------------------------------------------------------------------------

// The ring of N = 4: empty after clear, the i-th oldest, full at N, a push when full drops the
// oldest (size stays N) over several wrap-arounds, and clear() empties it again.
template <class S>
static void history_ring() {
  app::CommandHistory<S, 4> h;
  CHECK_EQUAL(0u, h.size());
  for (int i = 0; i < 4; ++i) h.push(S(i), S(10 + i));
  CHECK_EQUAL(4u, h.size());
  for (std::size_t i = 0; i < 4; ++i) {
    SAME(S(static_cast<int>(i)), h.at(i).t_s);
    SAME(S(10 + static_cast<int>(i)), h.at(i).value);
  }
  h.push(S(4), S(14));  // drops (0, 10)
  CHECK_EQUAL(4u, h.size());
  SAME(S(1), h.at(0).t_s);
  SAME(S(11), h.at(0).value);
  SAME(S(14), h.at(3).value);
  for (int i = 5; i < 11; ++i) h.push(S(i), S(10 + i));  // wraps the ring twice more
  CHECK_EQUAL(4u, h.size());
  for (std::size_t i = 0; i < 4; ++i) SAME(S(17 + static_cast<int>(i)), h.at(i).value);
  // The dropped commands are forgotten: before the oldest held one, nothing was sent.
  SAME(S(0), h.sent_at(S(6.5)));
  SAME(S(17), h.sent_at(S(7)));
  h.clear();
  CHECK_EQUAL(0u, h.size());
  SAME(S(0), h.sent_at(S(100)));
  h.push(S(3), S(-1));
  CHECK_EQUAL(1u, h.size());
  SAME(S(-1), h.at(0).value);
}
TEST(ActuatorCompensation, HistoryRingDouble) { history_ring<double>(); }
TEST(ActuatorCompensation, HistoryRingFixed) { history_ring<Fixed>(); }

// sent_at: 0 before the first command, the command at exactly its send time, the last one
// between and after; the later of two with one send time. next_after: the first send time
// strictly after t, `none` after the last one and on an empty history.
template <class S>
static void history_lookup() {
  app::CommandHistory<S, 4> h;
  const S none = S(-1);
  SAME(S(0), h.sent_at(S(1)));
  SAME(none, h.next_after(S(0), none));
  h.push(S(0.1), S(1));
  h.push(S(0.2), S(2));
  h.push(S(0.4), S(4));
  SAME(S(0), h.sent_at(S(0.05)));
  SAME(S(1), h.sent_at(S(0.1)));
  SAME(S(1), h.sent_at(S(0.15)));
  SAME(S(2), h.sent_at(S(0.2)));
  SAME(S(2), h.sent_at(S(0.3)));
  SAME(S(4), h.sent_at(S(0.4)));
  SAME(S(4), h.sent_at(S(9)));
  SAME(S(0.1), h.next_after(S(0.05), none));
  SAME(S(0.2), h.next_after(S(0.1), none));
  SAME(S(0.2), h.next_after(S(0.15), none));
  SAME(S(0.4), h.next_after(S(0.3), none));
  SAME(none, h.next_after(S(0.4), none));
  SAME(none, h.next_after(S(5), none));
  h.push(S(0.4), S(5));  // same send time: the later push wins
  SAME(S(5), h.sent_at(S(0.4)));
  SAME(S(0.4), h.next_after(S(0.3), none));
}
TEST(ActuatorCompensation, HistoryLookupDouble) { history_lookup<double>(); }
TEST(ActuatorCompensation, HistoryLookupFixed) { history_lookup<Fixed>(); }

// ---- ActuatorCompensator: configuration ----------------------------------------------------

// configure: InvalidArgument for a bad model or a period of 0, negative, NaN or +-inf; Ok
// otherwise, and model() is the stored one. A period of +inf was accepted (found by this test):
// double/float passed d/inf + 3 <= N and then looped forever in `while (queue + inf <= inf)`;
// Fixed saturated d/inf and answered CapacityExceeded.
template <class S>
static void configure_rejects_bad_input() {
  app::ActuatorCompensator<S, 16> c;
  const app::VehicleLimits<S> v = limits<S>();
  app::ActuatorModel<S> a = act_model<S>(0.03, 0.05, 0.02, 0.1);
  CHECK_EQUAL(int(Status::Ok), int(c.configure(a, v, S(0.01))));
  SAME(S(0.03), c.model().delay_steer_s);
  SAME(S(0.05), c.model().tau_steer_s);
  SAME(S(0.02), c.model().delay_accel_s);
  SAME(S(0.1), c.model().tau_accel_s);
  CHECK_EQUAL(int(Status::InvalidArgument), int(c.configure(a, v, S(0))));
  CHECK_EQUAL(int(Status::InvalidArgument), int(c.configure(a, v, S(-0.01))));
  CHECK_EQUAL(int(Status::InvalidArgument), int(c.configure(a, v, -Eigen::NumTraits<S>::infinity())));
  CHECK_EQUAL(int(Status::InvalidArgument), int(c.configure(a, v, Eigen::NumTraits<S>::infinity())));
  if (!is_fixed<S>()) {
    CHECK_EQUAL(int(Status::InvalidArgument), int(c.configure(a, v, not_finite<S>())));  // NaN
  }
  for (int i = 0; i < 4; ++i) {
    app::ActuatorModel<S> b = a;
    field(b, i) = S(1.5);
    CHECK_EQUAL(int(Status::InvalidArgument), int(c.configure(b, v, S(0.01))));
  }
}
TEST(ActuatorCompensation, ConfigureRejectsBadInputDouble) { configure_rejects_bad_input<double>(); }
TEST(ActuatorCompensation, ConfigureRejectsBadInputFloat) { configure_rejects_bad_input<float>(); }
TEST(ActuatorCompensation, ConfigureRejectsBadInputFixed) { configure_rejects_bad_input<Fixed>(); }

/// The smallest step above d that configure's test d/T + 3 > N sees: 1 ulp for Fixed (exact
/// sum), 8 ulp for the IEEE types (the sum d/T + 3 rounds to the spacing of N, 4 to 8 times d/T's:
/// a dead time 1 ulp above (N - 3) T is accepted there, harmlessly).
template <class S>
S just_above(S d) {
  return is_fixed<S>() ? d + spacing_above(d) : d + S(8) * spacing_above(d);
}

// CapacityExceeded exactly when the longest dead time spans more than N - 3 periods, on either
// channel: N = 4, T = 1/4 s: d = T is Ok, just above is not; N = 8, T = 1/8 s: d = 5 T
// (0.625 s) is Ok, just above is not; N = 128 (the product's), T = 0.01 s, d = 1 s is Ok.
template <class S>
static void configure_capacity_boundary() {
  const app::VehicleLimits<S> v = limits<S>();
  {
    app::ActuatorCompensator<S, 4> c;
    const S T = S(0.25);
    CHECK_EQUAL(int(Status::Ok), int(c.configure(act_model<S>(0.25, 0, 0, 0), v, T)));
    CHECK_EQUAL(int(Status::Ok), int(c.configure(act_model<S>(0, 0, 0.25, 0), v, T)));
    app::ActuatorModel<S> a = act_model<S>(0, 0, 0, 0);
    a.delay_steer_s = just_above(T);
    CHECK_EQUAL(int(Status::CapacityExceeded), int(c.configure(a, v, T)));
    a = act_model<S>(0.1, 0, 0, 0);
    a.delay_accel_s = just_above(T);
    CHECK_EQUAL(int(Status::CapacityExceeded), int(c.configure(a, v, T)));
  }
  {
    app::ActuatorCompensator<S, 8> c;
    const S T = S(0.125), d = S(0.625);
    CHECK_EQUAL(int(Status::Ok), int(c.configure(act_model<S>(0.625, 0.2, 0.3, 0.1), v, T)));
    CHECK_EQUAL(int(Status::Ok), int(c.configure(act_model<S>(0.3, 0.2, 0.625, 0.1), v, T)));
    app::ActuatorModel<S> a = act_model<S>(0.3, 0.2, 0.3, 0.1);
    a.delay_steer_s = just_above(d);
    CHECK_EQUAL(int(Status::CapacityExceeded), int(c.configure(a, v, T)));
    a.delay_steer_s = S(0.3);
    a.delay_accel_s = just_above(d);
    CHECK_EQUAL(int(Status::CapacityExceeded), int(c.configure(a, v, T)));
    CHECK_EQUAL(int(Status::CapacityExceeded), int(c.configure(act_model<S>(1, 0, 1, 0), v, T)));
  }
  {
    app::ActuatorCompensator<S> c;
    CHECK_EQUAL(int(Status::Ok), int(c.configure(act_model<S>(1, 1, 1, 1), v, S(0.01))));
  }
}
TEST(ActuatorCompensation, ConfigureCapacityBoundaryDouble) { configure_capacity_boundary<double>(); }
TEST(ActuatorCompensation, ConfigureCapacityBoundaryFloat) { configure_capacity_boundary<float>(); }
TEST(ActuatorCompensation, ConfigureCapacityBoundaryFixed) { configure_capacity_boundary<Fixed>(); }

// ---- ActuatorCompensator: channel order, queue, design and send times ---------------------

// first_channel is the shorter dead time (accel when equal); the first channel's commands are
// queued k = floor(|d_s - d_a| / T) whole periods (a gap of exactly k T counts k, also when the
// sum of k periods is a few ulp above it); design times t + d1 + k T and t + d2, send times
// t + k T and t. By hand, T = 0.01 s, t = 1.5 s.
template <class S>
static void channel_order_and_queue() {
  const app::VehicleLimits<S> v = limits<S>();
  const S t = S(1.5);
  const double tol = is_fixed<S>() ? 2e-9 : (std::is_same<S, float>::value ? 1e-6 : 1e-14);
  struct Case {
    double ds, da;
    app::ActuatorChannel first;
    int k;  // periods queued
  };
  const Case cases[] = {
      {0.05, 0.02, app::ActuatorChannel::Accel, 3},    // gap 3 T exactly
      {0.02, 0.055, app::ActuatorChannel::Steer, 3},   // gap 3.5 T
      {0.03, 0.03, app::ActuatorChannel::Accel, 0},    // equal: accel first, no queue
      {0.0295, 0.02, app::ActuatorChannel::Accel, 0},  // gap 0.95 T
      {0.03, 0.02, app::ActuatorChannel::Accel, 1},    // gap 1 T
      {0.0, 0.1, app::ActuatorChannel::Steer, 10},
      {0.5, 0.0, app::ActuatorChannel::Accel, 50},  // Fixed: 50 c(0.01) is 2 ulp above c(0.5)
  };
  for (const Case& cs : cases) {
    app::ActuatorCompensator<S, 64> c;
    CHECK_EQUAL(int(Status::Ok), int(c.configure(act_model<S>(cs.ds, 0.05, cs.da, 0.1), v, S(0.01))));
    CHECK_EQUAL(int(cs.first), int(c.first_channel()));
    const app::ActuatorChannel second =
        cs.first == app::ActuatorChannel::Accel ? app::ActuatorChannel::Steer : app::ActuatorChannel::Accel;
    CHECK_EQUAL(int(second), int(c.second_channel()));
    const double d1 = cs.first == app::ActuatorChannel::Accel ? cs.da : cs.ds;
    const double d2 = cs.first == app::ActuatorChannel::Accel ? cs.ds : cs.da;
    NEAR(1.5 + d1 + 0.01 * cs.k, c.design_time_s(cs.first, t), tol);
    NEAR(1.5 + d2, c.design_time_s(second, t), tol);
    NEAR(1.5 + 0.01 * cs.k, c.send_time_s(cs.first, t), tol);
    SAME(t, c.send_time_s(second, t));
    SAME(S(d1), c.delay_s(cs.first));
    SAME(S(d2), c.delay_s(second));
    // Both design points within one period, the first one not later.
    const double gap = to_double(c.design_time_s(second, t)) - to_double(c.design_time_s(cs.first, t));
    CHECK(gap > -tol && gap < 0.01);
  }
}
TEST(ActuatorCompensation, ChannelOrderAndQueueDouble) { channel_order_and_queue<double>(); }
TEST(ActuatorCompensation, ChannelOrderAndQueueFloat) { channel_order_and_queue<float>(); }
TEST(ActuatorCompensation, ChannelOrderAndQueueFixed) { channel_order_and_queue<Fixed>(); }

// ---- ActuatorCompensator: record, to_send, history, reset ---------------------------------

// record() stores the first channel's command at its queued send time (here accel, k = 2: the
// command computed at step j is sent at step j + 2, 0 before), the second's at the step time;
// history_size grows to N and stays there; reset() forgets everything.
template <class S>
static void record_and_to_send() {
  app::ActuatorCompensator<S, 8> c;
  CHECK_EQUAL(int(Status::Ok), int(c.configure(act_model<S>(0.035, 0.05, 0.012, 0.1), limits<S>(), S(0.01))));
  CHECK_EQUAL(int(app::ActuatorChannel::Accel), int(c.first_channel()));
  const S T = S(0.01);
  for (int k = 0; k < 12; ++k) {
    const S t = S(k) * T;
    c.record(app::ActuatorChannel::Accel, t, S(100 + k));
    c.record(app::ActuatorChannel::Steer, t, S(200 + k));
    SAME(S(200 + k), c.to_send(app::ActuatorChannel::Steer, t));
    SAME(k >= 2 ? S(100 + k - 2) : S(0), c.to_send(app::ActuatorChannel::Accel, t));
    const std::size_t n = k + 1 < 8 ? static_cast<std::size_t>(k + 1) : 8u;
    CHECK_EQUAL(n, c.history_size(app::ActuatorChannel::Accel));
    CHECK_EQUAL(n, c.history_size(app::ActuatorChannel::Steer));
  }
  // Between steps: the command of the last step at or before.
  SAME(S(208), c.to_send(app::ActuatorChannel::Steer, S(0.087)));
  SAME(S(106), c.to_send(app::ActuatorChannel::Accel, S(0.087)));
  // Older than the N = 8 held (steps 4 to 11): forgotten, 0.
  SAME(S(0), c.to_send(app::ActuatorChannel::Accel, S(0.057)));
  c.reset();
  CHECK_EQUAL(0u, c.history_size(app::ActuatorChannel::Accel));
  CHECK_EQUAL(0u, c.history_size(app::ActuatorChannel::Steer));
  SAME(S(0), c.to_send(app::ActuatorChannel::Steer, S(0.05)));
  SAME(S(0), c.to_send(app::ActuatorChannel::Accel, S(0.05)));
}
TEST(ActuatorCompensation, RecordAndToSendDouble) { record_and_to_send<double>(); }
TEST(ActuatorCompensation, RecordAndToSendFixed) { record_and_to_send<Fixed>(); }

// ---- ActuatorCompensator: update_estimate ---------------------------------------------------

// Run like the controller (each step: update_estimate(t_k), then record both channels) with
// d_s = 35 ms, tau_s = 50 ms, d_a = 12 ms (first channel, queued 2 periods), tau_a = 80 ms,
// T = 10 ms, so the commands switch between steps: the estimates equal the exact lag response
// from rest at t = 0 to the delayed commands (steer 0.4 then -0.2 rad/s; accel 1.5, then 6 and
// -5 m/s^2, clamped to +-4), computed by superposition in long double. state_now() carries them.
// Measured worst 1.8e-15 (double), 7.4e-7 (float), 8.2e-9 (Fixed, ~35 ulp: 40 steps of decay()
// and the S(k) T times); tolerance 1e-14, 2e-6, 1.5e-8.
template <class S>
static void estimate_follows_lag(double tol) {
  app::ActuatorCompensator<S, 16> c;
  const S T = S(0.01);
  CHECK_EQUAL(int(Status::Ok), int(c.configure(act_model<S>(0.035, 0.05, 0.012, 0.08), limits<S>(), T)));
  m::clear_arith_status<S>();
  const app::ActuatorModel<S>& a = c.model();
  constexpr int kSteps = 40;
  Acting steer[kSteps]{}, accel[kSteps]{};
  double worst = 0.0;
  for (int k = 0; k < kSteps; ++k) {
    const S t = S(k) * T;
    c.update_estimate(t);
    const ld xi_exp = lag_from_rest(steer, k, L(a.tau_steer_s), 0.0L, L(t));
    const ld acc_exp = lag_from_rest(accel, k, L(a.tau_accel_s), 0.0L, L(t));
    NEAR(xi_exp, c.steer_rate_rad_s(), tol);
    NEAR(acc_exp, c.accel_m_s2(), tol);
    const double e1 = std::fabs(static_cast<double>(xi_exp) - to_double(c.steer_rate_rad_s()));
    const double e2 = std::fabs(static_cast<double>(acc_exp) - to_double(c.accel_m_s2()));
    worst = e1 > worst ? e1 : worst;
    worst = e2 > worst ? e2 : worst;
    const app::ActuatedStateVec<S> z = c.state_now(S(1), S(2), S(0.3), S(4), S(0.1));
    SAME(c.steer_rate_rad_s(), z[5]);
    SAME(c.accel_m_s2(), z[6]);
    SAME(S(0.3), z[2]);
    SAME(c.steer_rate_rad_s(), c.output(app::ActuatorChannel::Steer, z));
    SAME(c.accel_m_s2(), c.output(app::ActuatorChannel::Accel, z));
    const double xi_cmd = k < 10 ? 0.4 : -0.2;
    const double ac_cmd = k < 8 ? 1.5 : (k < 14 ? 6.0 : -5.0);
    c.record(app::ActuatorChannel::Accel, t, S(ac_cmd));
    c.record(app::ActuatorChannel::Steer, t, S(xi_cmd));
    // Acting from send time + dead time: accel sent 2 periods after its step (exact sums in S).
    steer[k] = Acting{L(t) + L(a.delay_steer_s), L(S(xi_cmd))};
    accel[k] = Acting{L(t) + L(T) + L(T) + L(a.delay_accel_s), clampl(L(S(ac_cmd)), 4.0L)};
  }
  std::printf("\n  estimate (%s) worst %.3g", scalar_name<S>(), worst);
  CHECK(m::arith_status<S>() == Status::Ok);
}
TEST(ActuatorCompensation, EstimateFollowsLagDouble) { estimate_follows_lag<double>(1e-14); }
TEST(ActuatorCompensation, EstimateFollowsLagFloat) { estimate_follows_lag<float>(2e-6); }
TEST(ActuatorCompensation, EstimateFollowsLagFixed) { estimate_follows_lag<Fixed>(1.5e-8); }

// The first update_estimate starts at rest (0, 0) whatever was recorded, and the next one follows
// the lag from there (here the held 1 rad/s and 2 m/s^2, acting since before the start:
// 1 - e^(-50 ms/tau)); after reset() the next call starts at rest again.
template <class S>
static void estimate_starts_at_rest(double tol) {
  app::ActuatorCompensator<S, 16> c;
  CHECK_EQUAL(int(Status::Ok), int(c.configure(act_model<S>(0.03, 0.05, 0.02, 0.1), limits<S>(), S(0.01))));
  c.record(app::ActuatorChannel::Accel, S(0), S(2));
  c.record(app::ActuatorChannel::Steer, S(0), S(1));
  c.update_estimate(S(0.1));
  SAME(S(0), c.steer_rate_rad_s());
  SAME(S(0), c.accel_m_s2());
  c.update_estimate(S(0.15));
  NEAR(1.0L - std::exp(-0.05L / 0.05L), c.steer_rate_rad_s(), tol);
  NEAR(2.0L * (1.0L - std::exp(-0.05L / 0.1L)), c.accel_m_s2(), tol);
  c.reset();
  c.record(app::ActuatorChannel::Steer, S(0), S(1));
  c.update_estimate(S(0.2));
  SAME(S(0), c.steer_rate_rad_s());
  c.update_estimate(S(0.25));
  NEAR(1.0L - std::exp(-0.05L / 0.05L), c.steer_rate_rad_s(), tol);
}
TEST(ActuatorCompensation, EstimateStartsAtRestDouble) { estimate_starts_at_rest<double>(1e-15); }
TEST(ActuatorCompensation, EstimateStartsAtRestFixed) { estimate_starts_at_rest<Fixed>(1e-8); }

// tau = 0 on both channels: the estimate is the delayed command itself (accel clamped to +-4),
// exactly; d_s = 25 ms (switches between steps), d_a = 20 ms: at t_k both are step k - 3's.
template <class S>
static void estimate_without_lag() {
  app::ActuatorCompensator<S, 16> c;
  const S T = S(0.01);
  CHECK_EQUAL(int(Status::Ok), int(c.configure(act_model<S>(0.025, 0, 0.02, 0), limits<S>(), T)));
  double xi_cmd[30]{}, ac_cmd[30]{};
  for (int k = 0; k < 30; ++k) {
    const S t = S(k) * T;
    c.update_estimate(t);
    SAME(k >= 3 ? S(xi_cmd[k - 3]) : S(0), c.steer_rate_rad_s());
    const double ac = k >= 3 ? (ac_cmd[k - 3] > 4.0 ? 4.0 : (ac_cmd[k - 3] < -4.0 ? -4.0 : ac_cmd[k - 3])) : 0.0;
    SAME(S(ac), c.accel_m_s2());
    xi_cmd[k] = k < 5 ? 0.3 : (k < 15 ? -0.7 : 1.9);
    ac_cmd[k] = k < 6 ? 2.0 : (k < 12 ? 9.0 : (k < 20 ? -9.0 : -1.25));
    c.record(app::ActuatorChannel::Accel, t, S(ac_cmd[k]));
    c.record(app::ActuatorChannel::Steer, t, S(xi_cmd[k]));
  }
}
TEST(ActuatorCompensation, EstimateWithoutLagDouble) { estimate_without_lag<double>(); }
TEST(ActuatorCompensation, EstimateWithoutLagFloat) { estimate_without_lag<float>(); }
TEST(ActuatorCompensation, EstimateWithoutLagFixed) { estimate_without_lag<Fixed>(); }

// ---- ActuatorCompensator: predict ----------------------------------------------------------

// predict without lags (d = 25 ms on both channels, so the delayed commands switch within a
// period, where predict must split its RK4 pieces; RK4 is exact on each held piece here):
// straight ahead from v = 2 m/s over 0.1 s, accel 0 until 25 ms, 1 m/s^2 until 75 ms, then 9
// clamped to 4: v = 2 + 0.05 + 4 * 0.025 = 2.15, x = 0.2 + (0.05^2/2 + 0.05 * 0.025) +
// 4 * 0.025^2/2 = 0.20375. Steering at rest (v = 0: only phi moves): 0.5 rad/s from 25 ms,
// phi = 0.1 + 0.5 * 0.075 = 0.1375; 1.5 rad/s from phi = 0.55 reaches max_steer = 0.6 and stays.
template <class S>
static void predict_without_lag(double tol) {
  app::ActuatorCompensator<S, 16> c;
  CHECK_EQUAL(int(Status::Ok), int(c.configure(act_model<S>(0.025, 0, 0.025, 0), limits<S>(), S(0.01))));
  c.record(app::ActuatorChannel::Accel, S(0), S(1));
  c.record(app::ActuatorChannel::Steer, S(0), S(0));
  c.record(app::ActuatorChannel::Accel, S(0.05), S(9));
  c.record(app::ActuatorChannel::Steer, S(0.05), S(0));
  app::ActuatedStateVec<S> z0 = app::ActuatedStateVec<S>::Constant(S(0));
  z0[3] = S(2);
  const app::ActuatedStateVec<S> z = c.predict(z0, S(0), S(0.1));
  NEAR(2.15, z[3], tol);
  NEAR(0.20375, z[0], tol);
  NEAR(0.0, z[1], 0.0);
  NEAR(0.0, z[2], 0.0);
  NEAR(4.0, z[6], 0.0);  // tau = 0: the clamped command itself
  c.reset();
  c.record(app::ActuatorChannel::Accel, S(0), S(0));
  c.record(app::ActuatorChannel::Steer, S(0), S(0.5));
  app::ActuatedStateVec<S> w0 = app::ActuatedStateVec<S>::Constant(S(0));
  w0[4] = S(0.1);
  const app::ActuatedStateVec<S> w = c.predict(w0, S(0), S(0.1));
  NEAR(0.1375, w[4], tol);
  NEAR(0.5, w[5], 0.0);
  NEAR(0.0, w[0], 0.0);
  c.reset();
  c.record(app::ActuatorChannel::Accel, S(0), S(0));
  c.record(app::ActuatorChannel::Steer, S(0), S(1.5));
  w0[4] = S(0.55);
  const app::ActuatedStateVec<S> sat = c.predict(w0, S(0), S(0.1));
  SAME(S(0.6), sat[4]);
}
TEST(ActuatorCompensation, PredictWithoutLagDouble) { predict_without_lag<double>(1e-14); }
TEST(ActuatorCompensation, PredictWithoutLagFixed) { predict_without_lag<Fixed>(1e-8); }

// predict with the lags (tau_s = 50 ms, tau_a = 100 ms, d = 25 ms), at rest but for the
// actuators: from xi = a = 0, commands 1 rad/s and 1 m/s^2 acting from 25 ms: at 0.1 s,
// xi = 1 - e^(-0.075/0.05), a = 1 - e^(-0.75), v = 0.075 - 0.1 (1 - e^(-0.75)),
// phi = 0.075 - 0.05 (1 - e^(-1.5)). Not exact: RK4's step factor on a lag differs from
// e^(-h/tau) by ~(h/tau)^5/120 (2.7e-6 for the steering's h/tau = 0.2, 8.3e-8 for the accel's
// 0.1) times the remaining transient (0.22, 0.47), over 7 full pieces after the switch: 4.2e-6 and
// 2.7e-7. Measured, double and Fixed alike: xi 4.9e-6, a 3.0e-7, v 3.0e-8, phi 2.5e-7;
// tolerance 6e-6, 4e-7, 5e-8, 3e-7.
template <class S>
static void predict_with_lag() {
  app::ActuatorCompensator<S, 16> c;
  CHECK_EQUAL(int(Status::Ok), int(c.configure(act_model<S>(0.025, 0.05, 0.025, 0.1), limits<S>(), S(0.01))));
  c.record(app::ActuatorChannel::Accel, S(0), S(1));
  c.record(app::ActuatorChannel::Steer, S(0), S(1));
  const app::ActuatedStateVec<S> z = c.predict(app::ActuatedStateVec<S>::Constant(S(0)), S(0), S(0.1));
  NEAR(1.0L - std::exp(-1.5L), z[5], 6e-6);
  NEAR(1.0L - std::exp(-0.75L), z[6], 4e-7);
  NEAR(0.075L - 0.1L * (1.0L - std::exp(-0.75L)), z[3], 5e-8);
  NEAR(0.075L - 0.05L * (1.0L - std::exp(-1.5L)), z[4], 3e-7);
}
TEST(ActuatorCompensation, PredictWithLagDouble) { predict_with_lag<double>(); }
TEST(ActuatorCompensation, PredictWithLagFixed) { predict_with_lag<Fixed>(); }

// ---- ActuatorCompensator: command_for (step 3) ---------------------------------------------

// command_for inverts each channel's lag (tau_s = 50 ms, tau_a = 100 ms, T = 10 ms): on the first
// step m_prev = m_k, c = (m_k - e y0)/(1 - e); after record() of both channels the previous m_k
// enters, c = (m_k + (1 - rho)(m_k - m_prev) - e y0)/(1 - e); clipped to +-4 m/s^2 and to
// +-2 (1 + e)/(1 - e) rad/s. With tau = 0: the input itself (y0 ignored), clipped to +-max.
// Constants e, rho from long double. Measured worst 7.1e-15 (double), 3.3e-6 (float), 1.0e-8
// (Fixed), at the clip and just inside it, ~20 rad/s (d lim / d e = 4 / (1 - e)^2 = 122 amplifies
// e's error); tolerance 2e-14, 6e-6, 2e-8.
template <class S>
static void command_for_inverts_and_clips(double tol) {
  using app::ActuatorChannel;
  app::ActuatorCompensator<S, 16> c;
  CHECK_EQUAL(int(Status::Ok), int(c.configure(act_model<S>(0, 0.05, 0, 0.1), limits<S>(), S(0.01))));
  const ld es = std::exp(-0.2L), ea = std::exp(-0.1L);
  const ld rho_s = (1.0L - 5.0L * (1.0L - es)) / (1.0L - es);
  const ld rho_a = (1.0L - 10.0L * (1.0L - ea)) / (1.0L - ea);
  // First step.
  NEAR((1.0L - es * 0.5L) / (1.0L - es), c.command_for(ActuatorChannel::Steer, S(1), outputs<S>(S(0.5), S(0))), tol);
  NEAR((0.3L - ea * 0.25L) / (1.0L - ea),
       c.command_for(ActuatorChannel::Accel, S(0.3), outputs<S>(S(0), S(0.25))), tol);
  c.record(ActuatorChannel::Accel, S(0), S(0));
  c.record(ActuatorChannel::Steer, S(0), S(0));
  // Second step: m_prev = 1 (steer), 0.3 (accel).
  NEAR((1.2L + (1.0L - rho_s) * 0.2L - es * 0.9L) / (1.0L - es),
       c.command_for(ActuatorChannel::Steer, S(1.2), outputs<S>(S(0.9), S(0))), tol);
  NEAR((0.35L + (1.0L - rho_a) * 0.05L - ea * 0.3L) / (1.0L - ea),
       c.command_for(ActuatorChannel::Accel, S(0.35), outputs<S>(S(0), S(0.3))), tol);
  // Clipping.
  const ld lim = 2.0L * (1.0L + es) / (1.0L - es);  // 20.07 rad/s
  NEAR(lim, c.command_for(ActuatorChannel::Steer, S(50), outputs<S>(S(0), S(0))), tol);
  NEAR(-lim, c.command_for(ActuatorChannel::Steer, S(-50), outputs<S>(S(0), S(0))), tol);
  SAME(S(4), c.command_for(ActuatorChannel::Accel, S(30), outputs<S>(S(0), S(0))));
  SAME(S(-4), c.command_for(ActuatorChannel::Accel, S(-30), outputs<S>(S(0), S(0))));
  // m_prev = -50: a target of 27 rad/s, clipped; then m_prev = 2 and a command of 19.8 rad/s, just
  // inside the clip.
  NEAR(lim, c.command_for(ActuatorChannel::Steer, S(2), outputs<S>(S(0), S(0))), tol);
  const ld c_in = (3.4L + (1.0L - rho_s) * 1.4L - es * 0.6L) / (1.0L - es);
  CHECK(c_in > 19.7L && c_in < lim);
  NEAR(c_in, c.command_for(ActuatorChannel::Steer, S(3.4), outputs<S>(S(0.6), S(0))), tol);
  // The previous step's input enters only once the second channel (steer) is recorded too.
  c.reset();
  NEAR((1.0L - es * 0.5L) / (1.0L - es), c.command_for(ActuatorChannel::Steer, S(1), outputs<S>(S(0.5), S(0))), tol);
  c.record(ActuatorChannel::Accel, S(0), S(0));
  NEAR((1.2L - es * 0.9L) / (1.0L - es), c.command_for(ActuatorChannel::Steer, S(1.2), outputs<S>(S(0.9), S(0))), tol);
  c.record(ActuatorChannel::Steer, S(0), S(0));
  NEAR((1.3L + (1.0L - rho_s) * 0.1L - es * 0.9L) / (1.0L - es),
       c.command_for(ActuatorChannel::Steer, S(1.3), outputs<S>(S(0.9), S(0))), tol);
  // No lag: the input itself, clipped to +-max_rate / +-max_accel.
  CHECK_EQUAL(int(Status::Ok), int(c.configure(act_model<S>(0, 0, 0, 0), limits<S>(), S(0.01))));
  SAME(S(1.7), c.command_for(ActuatorChannel::Steer, S(1.7), outputs<S>(S(123), S(0))));
  SAME(S(-1.7), c.command_for(ActuatorChannel::Accel, S(-1.7), outputs<S>(S(0), S(5))));
  c.record(ActuatorChannel::Accel, S(0), S(0));
  c.record(ActuatorChannel::Steer, S(0), S(0));
  SAME(S(0.25), c.command_for(ActuatorChannel::Steer, S(0.25), outputs<S>(S(-3), S(0))));
  SAME(S(2), c.command_for(ActuatorChannel::Steer, S(3), outputs<S>(S(0), S(0))));
  SAME(S(-2), c.command_for(ActuatorChannel::Steer, S(-3), outputs<S>(S(0), S(0))));
  SAME(S(4), c.command_for(ActuatorChannel::Accel, S(4.5), outputs<S>(S(0), S(0))));
  SAME(S(-4), c.command_for(ActuatorChannel::Accel, S(-4.5), outputs<S>(S(0), S(0))));
}
TEST(ActuatorCompensation, CommandForInvertsAndClipsDouble) { command_for_inverts_and_clips<double>(2e-14); }
TEST(ActuatorCompensation, CommandForInvertsAndClipsFloat) { command_for_inverts_and_clips<float>(6e-6); }
TEST(ActuatorCompensation, CommandForInvertsAndClipsFixed) { command_for_inverts_and_clips<Fixed>(2e-8); }
