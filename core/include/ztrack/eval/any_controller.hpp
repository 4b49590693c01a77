// Any of the four controllers behind the one interface, chosen by ControllerType at
// configure(): the product (app::TrackingController: zero_error_eps, plain_eps) or an
// evaluation baseline (pure_pursuit, stanley). For the simulator's run/compare and the
// tests; the ECU instantiates app::TrackingController directly. Holds all three
// controllers (no heap); step() costs one switch over the selected one's step.
#pragma once

#include <cstdint>

#include "ztrack/app/command_saturation.hpp"
#include "ztrack/app/control_types.hpp"
#include "ztrack/app/tracking_controller.hpp"
#include "ztrack/eval/baseline_params.hpp"
#include "ztrack/eval/pure_pursuit_controller.hpp"
#include "ztrack/eval/stanley_controller.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace eval {

/// The controller p.controller names, over reference Ref.
template <class S, class Ref>
class AnyController {
 public:
  /// Configures the controller p.controller names (the baselines with b); InvalidArgument
  /// (unconfigured) if it refuses the parameters or the type is unknown.
  Status configure(const app::ControllerParams<S>& p, const BaselineParams<S>& b = BaselineParams<S>{}) {
    configured_ = false;
    type_ = p.controller;
    Status st = Status::InvalidArgument;
    switch (p.controller) {
      case app::ControllerType::ZeroErrorEps:
      case app::ControllerType::PlainEps: st = tracking_.configure(p); break;
      case app::ControllerType::PurePursuit: st = pure_pursuit_.configure(p, b); break;
      case app::ControllerType::Stanley: st = stanley_.configure(p, b); break;
    }
    if (st != Status::Ok) return Status::InvalidArgument;
    limits_ = p.vehicle;
    period_us_ = p.period_us;
    configured_ = true;
    return Status::Ok;
  }

  /// Starts the selected controller on ref at t0_us, accepting steps from t0_us - lead_in_us
  /// on (the product only: InvalidArgument for a baseline with a lead-in); NotReady if unconfigured.
  Status start(const Ref& ref, std::int64_t t0_us, std::int64_t lead_in_us = 0) {
    if (!configured_) return Status::NotReady;
    switch (type_) {
      case app::ControllerType::PurePursuit:
        return lead_in_us == 0 ? pure_pursuit_.start(ref, t0_us) : Status::InvalidArgument;
      case app::ControllerType::Stanley:
        return lead_in_us == 0 ? stanley_.start(ref, t0_us) : Status::InvalidArgument;
      default: return tracking_.start(ref, t0_us, lead_in_us);
    }
  }

  /// Task period T in microseconds of the configured controller.
  std::int64_t period_us() const { return period_us_; }
  /// True after a successful configure().
  bool configured() const { return configured_; }

  /// The selected controller's step; unconfigured: the safe command with NotReady
  /// (limits of the last successful configure, or the defaults).
  app::ControllerOutput<S> step(std::int64_t t_us, const app::Measurement<S>& meas) {
    if (!configured_) {
      app::ControllerOutput<S> out;
      return app::safe_command<S>(limits_, meas, last_steer_rad_, Status::NotReady, out);
    }
    switch (type_) {
      case app::ControllerType::PurePursuit: return pure_pursuit_.step(t_us, meas);
      case app::ControllerType::Stanley: return stanley_.step(t_us, meas);
      default: return tracking_.step(t_us, meas);
    }
  }

 private:
  app::TrackingController<S, Ref> tracking_{};
  PurePursuitController<S, Ref> pure_pursuit_{};
  StanleyController<S, Ref> stanley_{};
  app::VehicleLimits<S> limits_{};
  S last_steer_rad_{};
  app::ControllerType type_{app::ControllerType::ZeroErrorEps};
  std::int64_t period_us_{10000};
  bool configured_{false};
};

}  // namespace eval
}  // namespace ztrack
