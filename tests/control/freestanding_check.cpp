// Compile check: every control/model/reference header of the core builds with
// -fno-exceptions -fno-rtti and the project warnings, for double and float (this object is
// never linked; its compilation is the check).
#include "ztrack/control/bicycle_mapping.hpp"
#include "ztrack/control/eps_point.hpp"
#include "ztrack/control/eps_tracker.hpp"
#include "ztrack/control/eps_trajectory.hpp"
#include "ztrack/control/flat_states.hpp"
#include "ztrack/control/point_control.hpp"
#include "ztrack/control/tracker_output.hpp"
#include "ztrack/control/vehicle_state.hpp"
#include "ztrack/model/bicycle.hpp"
#include "ztrack/model/extended_dubins.hpp"
#include "ztrack/model/rk4.hpp"
#include "ztrack/model/trailer.hpp"
#include "ztrack/model/unicycle.hpp"
#include "ztrack/reference/analytic.hpp"
#include "ztrack/reference/reference.hpp"

#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
#error "freestanding_check must be compiled with -fno-exceptions"
#endif
#if defined(__cpp_rtti) || defined(__GXX_RTTI)
#error "freestanding_check must be compiled with -fno-rtti"
#endif

template class ztrack::control::ZeroErrorTracker<double>;
template class ztrack::control::ZeroErrorTracker<float>;
template class ztrack::control::PlainEpsTracker<double>;
template class ztrack::control::PlainEpsTracker<float>;

namespace ztrack_freestanding_check {

using namespace ztrack;

/// Instantiates every template once for Scalar S.
template <class S>
S exercise(S t_s) {
  control::ZeroErrorTracker<S> z;
  control::PlainEpsTracker<S> p;
  z.configure({S(5), S(4), S(4), S(0.1)});
  p.configure({S(1), S(1), S(2), S(0.1)});
  const control::VehicleState<S> x = control::bicycle_vehicle_state<S>(S(1), S(2), S(0.3), S(4),
                                                                        S(0.1), S(2.5));
  const reference::LineReference<S> line(Vec2<S>(S(0), S(0)), Vec2<S>(S(1), S(0)));
  const reference::CircleReference<S> circle(Vec2<S>(S(0), S(0)), S(20), S(0.2), S(0));
  const reference::CosineReference<S> cosine(Vec2<S>(S(0), S(0)), S(4), S(5), S(0.4));
  const reference::LemniscateReference<S> lem(Vec2<S>(S(0), S(0)), S(25), S(0.15));
  const reference::StationaryReference<S> stop(Vec2<S>(S(0), S(0)));
  S acc = S(0);
  acc += z.step(line, t_s, x).a_m_s2 + z.step(circle, t_s, x).a_m_s2;
  acc += z.step(cosine, t_s, x).a_m_s2 + z.step(lem, t_s, x).a_m_s2 + z.step(stop, t_s, x).a_m_s2;
  const control::TrackerOutput<S> o = p.step(lem, t_s, x);
  const control::BicycleCommand<S> b =
      control::map_to_bicycle<S>(o, x, control::BicycleParams<S>{S(2.5), S(0.5), S(0.6), S(1)});
  acc += b.xi_rad_s + control::bicycle_angular_accel<S>(S(1), S(0.1), S(3), S(0.1), S(2.5));
  const Result<control::PointControlGains<S>> g1 = control::gains_from_real_poles<S>(S(-1), S(-2));
  const Result<control::PointControlGains<S>> g2 = control::gains_from_wn_zeta<S>(S(2), S(1));
  acc += g1.value.k_p + g2.value.k_d;
  acc += model::rk4_step<S, 5>(model::UnicycleModel<S>{S(1), S(0)}, model::UnicycleStateVec<S>::Zero(),
                               S(0.01))(0);
  acc += model::rk4_step<S, 5>(model::BicycleModel<S>{S(2.5), S(1), S(0)},
                               model::BicycleStateVec<S>::Zero(), S(0.01))(0);
  acc += model::rk4_step<S, 4>(model::ExtendedDubinsModel<S>{S(1), S(0.1)},
                               model::ExtendedDubinsStateVec<S>::Zero(), S(0.01))(2);
  acc += model::rk4_step<S, 6>(model::TrailerModel<S>{S(5), S(0), S(0)},
                               model::TrailerStateVec<S>::Zero(), S(0.01))(3);
  return acc;
}

template double exercise<double>(double);
template float exercise<float>(float);

}  // namespace ztrack_freestanding_check
