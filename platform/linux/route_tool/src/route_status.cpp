// ROUTE_STATUS decoding and the choice of the answer (see route_status.hpp).
#include "ztrack/route_tool/route_status.hpp"

#include "ztrack/can/messages.hpp"
#include "ztrack/can/signal.hpp"

namespace ztrack {
namespace route_tool {

namespace {
using Msg = can::gen::RouteStatus<double>;  // the DBC's layout (hal/dbc/ztrack.dbc)
static_assert(Msg::kMsg.id == kRouteStatusId, "ROUTE_STATUS id");
}  // namespace

const char* RouteStatus::result_name() const {
  return result_code < route::kRouteResultCount ? route::to_string(static_cast<route::RouteResult>(result_code))
                                                : "UNKNOWN";
}

bool decode_route_status(const can::Frame& f, RouteStatus& out) {
  if (f.id != kRouteStatusId || f.extended || f.len != 8 || !can::crc_ok(f)) return false;
  RouteStatus s;
  s.counter = can::alive_counter(f);
  s.result_code = static_cast<std::uint8_t>(can::get_raw(Msg::kRouteResult, f.data));
  s.route_id = static_cast<std::uint16_t>(can::get_raw(Msg::kRouteId, f.data));
  s.active_route_id = static_cast<std::uint16_t>(can::get_raw(Msg::kActiveRouteId, f.data));
  s.progress_raw = static_cast<std::uint8_t>(can::get_raw(Msg::kRouteProgress, f.data));
  s.t_us = f.timestamp_us;
  out = s;
  return true;
}

can::Frame encode_route_status(const RouteStatus& s) {
  can::Frame f;
  f.id = kRouteStatusId;
  f.len = 8;
  can::put_raw(Msg::kRouteResult, s.result_code, f.data);
  can::put_raw(Msg::kRouteId, s.route_id, f.data);
  can::put_raw(Msg::kActiveRouteId, s.active_route_id, f.data);
  can::put_raw(Msg::kRouteProgress, s.progress_raw, f.data);
  can::seal(f, static_cast<std::uint8_t>(s.counter & 0x0FU));
  f.timestamp_us = s.t_us;
  return f;
}

void AnswerPicker::before(const RouteStatus& s) {
  baseline_ = s;
  has_baseline_ = true;
}

bool AnswerPicker::is_answer(const RouteStatus& s) const {
  // route id 0: the ECU could not read the message's id (a failed ISO-TP reception)
  if (!started_ || (s.route_id != route_id_ && s.route_id != 0)) return false;
  const bool same_as_before = has_baseline_ && s.result_code == baseline_.result_code &&
                              s.route_id == baseline_.route_id && s.active_route_id == baseline_.active_route_id;
  return !same_as_before || s.t_us - sent_us_ >= grace_us_;
}

}  // namespace route_tool
}  // namespace ztrack
