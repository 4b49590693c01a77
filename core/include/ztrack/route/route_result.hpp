// The result codes of a route upload: the RESULT signal of the ROUTE_STATUS frame
// (hal/dbc/route_frames.dbc.fragment, docs/protocol.md "Routes"). The numbers are the wire
// values; keep them and the DBC value table in step.
#pragma once

#include <cstdint>

namespace ztrack {
namespace route {

/// Outcome of checking (and later applying) one route message; ACCEPTED is zero.
enum class RouteResult : std::uint8_t {
  Accepted = 0,             ///< ACCEPTED: checked (and, on the ECU, planned and applied)
  BadCrc = 1,               ///< BAD_CRC: CRC-32 over the message does not match
  BadLength = 2,            ///< BAD_LENGTH: shorter than the minimum or not 50 + 13 n bytes
  TooManyWaypoints = 3,     ///< TOO_MANY_WAYPOINTS: n > kMaxWaypoints (message otherwise well formed)
  OutOfRange = 4,           ///< OUT_OF_RANGE: a field outside its range (incl. "not available" raw patterns), reserved bits set, n < 2
  Infeasible = 5,           ///< INFEASIBLE: well formed, but the planner finds no path under its limits (ECU)
  Busy = 6,                 ///< BUSY: a previous route is still being planned (ECU)
  AuthFailed = 7,           ///< AUTH_FAILED: the AES-128-CMAC tag does not verify
  Replayed = 8,             ///< REPLAYED: freshness (route counter) not greater than the last accepted one
  BadVersion = 9,           ///< BAD_VERSION: format version byte is not kFormatVersion
  TransportError = 10,      ///< TRANSPORT_ERROR: ISO-TP reception failed (sequence error, timeout, overflow)
  SecurityUnavailable = 11, ///< SECURITY_UNAVAILABLE: no key in the slot, or the freshness store cannot be read/written (fail closed)
};

/// Number of defined RouteResult values (0 .. kRouteResultCount - 1).
constexpr std::uint8_t kRouteResultCount = 12;

/// DBC name of a route result (ROUTE_STATUS.RESULT value table), "UNKNOWN" for an undefined value.
constexpr const char* to_string(RouteResult r) {
  switch (r) {
    case RouteResult::Accepted: return "ACCEPTED";
    case RouteResult::BadCrc: return "BAD_CRC";
    case RouteResult::BadLength: return "BAD_LENGTH";
    case RouteResult::TooManyWaypoints: return "TOO_MANY_WAYPOINTS";
    case RouteResult::OutOfRange: return "OUT_OF_RANGE";
    case RouteResult::Infeasible: return "INFEASIBLE";
    case RouteResult::Busy: return "BUSY";
    case RouteResult::AuthFailed: return "AUTH_FAILED";
    case RouteResult::Replayed: return "REPLAYED";
    case RouteResult::BadVersion: return "BAD_VERSION";
    case RouteResult::TransportError: return "TRANSPORT_ERROR";
    case RouteResult::SecurityUnavailable: return "SECURITY_UNAVAILABLE";
  }
  return "UNKNOWN";
}

}  // namespace route
}  // namespace ztrack
