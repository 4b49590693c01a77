// ztrack-route's exit status (docs/routes-tool.md "Exit status"): 0 ACCEPTED, 10 + the
// ROUTE_RESULT code for every rejection the ECU answers (one status per result, grouped in
// classes by the code), and the local failures below 10.
#pragma once

#include <cstdint>

#include "ztrack/route/route_result.hpp"

namespace ztrack {
namespace route_tool {

constexpr int kExitAccepted = 0;        ///< ROUTE_STATUS ACCEPTED for this route
constexpr int kExitUsage = 2;           ///< bad argument or route file (the project's convention)
constexpr int kExitSecrets = 3;         ///< key or counter file unusable (nothing sent)
constexpr int kExitTransport = 4;       ///< the ISO-TP transfer failed on the sender's side (no FC, N_Bs, interface)
constexpr int kExitNoAnswer = 5;        ///< sent, but no ROUTE_STATUS for this route within --timeout
constexpr int kExitRejectedBase = 10;   ///< 10 + result code: 11 BAD_CRC ... 21 SECURITY_UNAVAILABLE
constexpr int kExitUnknownResult = 30;  ///< a result code beyond the table

/// Exit status for the ECU's answer code: 0, 10 + code, or kExitUnknownResult.
constexpr int exit_for_result(std::uint8_t code) {
  return code == 0 ? kExitAccepted : code < route::kRouteResultCount ? kExitRejectedBase + code : kExitUnknownResult;
}

}  // namespace route_tool
}  // namespace ztrack
