// The ECU's received messages as a receive table (can/rx_table.hpp): one row per message
// the DBC addresses to ZTRACK_ECU, id, length and timeout from the generated tables, and
// the decoder of its signals. Adding an input to the DBC: one row here (the static_assert
// below fails until it exists), its field in EcuRxValues, and its use in EcuApp.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ztrack/can/messages_generated.hpp"
#include "ztrack/can/rx_table.hpp"
#include "ztrack/can/signal.hpp"
#include "ztrack/ecu/pose_pairing.hpp"
#include "ztrack/ecu/supervisor.hpp"

namespace ztrack {
namespace ecu {

/// Decoded VEHICLE_STATE: measured speed and front-wheel steering angle.
template <class S>
struct VehicleStateValues {
  S v_m_s{};
  S steer_rad{};
};

/// The last decoded value of every ECU input.
template <class S>
struct EcuRxValues {
  PoseXyValues<S> pose_xy{};
  PoseHeadingValues<S> pose_heading{};
  VehicleStateValues<S> vehicle{};
  EngageRequest engage{EngageRequest::None};
};

/// Row indices of the ECU's receive table.
enum EcuRxRow : std::size_t { kRxEngageRequest = 0, kRxPoseXy = 1, kRxPoseHeading = 2, kRxVehicleState = 3 };

/// The ECU's receive table (rows in id order, as the generated tables).
template <class S>
struct EcuRxSpec {
  using Values = EcuRxValues<S>;
  using Engage = can::gen::EngageRequest<S>;
  using PoseXy = can::gen::PoseXy<S>;
  using PoseHd = can::gen::PoseHeading<S>;
  using VehState = can::gen::VehicleState<S>;

  /// ENGAGE_REQUEST.ENGAGE_REQ.
  static bool decode_engage(const std::array<std::uint8_t, 8>& d, Values& v) {
    const auto r = can::decode_raw(Engage::kEngageReq, d);
    if (!r.ok()) return false;
    v.engage = static_cast<EngageRequest>(r.value);
    return true;
  }
  /// POSE_XY: x, y and epoch.
  static bool decode_pose_xy(const std::array<std::uint8_t, 8>& d, Values& v) {
    const auto x = can::decode(PoseXy::kPoseX, d);
    const auto y = can::decode(PoseXy::kPoseY, d);
    const auto e = can::decode_raw(PoseXy::kPoseEpoch, d);
    if (!x.ok() || !y.ok() || !e.ok()) return false;
    v.pose_xy = PoseXyValues<S>{x.value, y.value, e.value};
    return true;
  }
  /// POSE_HEADING: heading, epoch and POSE_VALID.
  static bool decode_pose_heading(const std::array<std::uint8_t, 8>& d, Values& v) {
    const auto h = can::decode(PoseHd::kPoseHeading, d);
    const auto e = can::decode_raw(PoseHd::kPoseEpoch, d);
    const auto ok = can::decode_raw(PoseHd::kPoseValid, d);
    if (!h.ok() || !e.ok() || !ok.ok()) return false;
    v.pose_heading = PoseHeadingValues<S>{
        h.value, e.value, ok.value == static_cast<std::int64_t>(can::gen::PoseValidValue::kValid)};
    return true;
  }
  /// VEHICLE_STATE: speed and steering angle.
  static bool decode_vehicle_state(const std::array<std::uint8_t, 8>& d, Values& v) {
    const auto sp = can::decode(VehState::kVehicleSpeed, d);
    const auto st = can::decode(VehState::kSteerAngle, d);
    if (!sp.ok() || !st.ok()) return false;
    v.vehicle = VehicleStateValues<S>{sp.value, st.value};
    return true;
  }

  static constexpr std::array<can::RxRow<Values>, 4> kRows{{
      {Engage::kMsg, &decode_engage},
      {PoseXy::kMsg, &decode_pose_xy},
      {PoseHd::kMsg, &decode_pose_heading},
      {VehState::kMsg, &decode_vehicle_state},
  }};
};

namespace detail {
/// True if the rows are exactly the generated messages with a receive timeout (those the ECU
/// receives), in id order, and each EcuRxRow index names its message.
template <class S>
constexpr bool ecu_rows_match_dbc() {
  constexpr auto all = can::gen::all_messages<S>();
  const auto& rows = EcuRxSpec<S>::kRows;
  std::size_t k = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all[i].msg.rx_timeout_us <= 0) continue;
    if (k >= rows.size() || rows[k].msg.id != all[i].msg.id) return false;
    ++k;
  }
  return k == rows.size() && rows[kRxEngageRequest].msg.id == can::gen::EngageRequest<S>::kMsg.id &&
         rows[kRxPoseXy].msg.id == can::gen::PoseXy<S>::kMsg.id &&
         rows[kRxPoseHeading].msg.id == can::gen::PoseHeading<S>::kMsg.id &&
         rows[kRxVehicleState].msg.id == can::gen::VehicleState<S>::kMsg.id;
}
static_assert(ecu_rows_match_dbc<float>(), "one EcuRxSpec row per DBC message received by ZTRACK_ECU");
}  // namespace detail

/// The ECU's receive stage.
template <class S>
using EcuRxTable = can::RxTable<EcuRxSpec<S>>;

}  // namespace ecu
}  // namespace ztrack
