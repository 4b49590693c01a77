// One secured route message as ztrack-route sends it: the codec's encoding, the CMAC tag
// through a hal::MessageAuthenticator (slot 0, SecOC Data ID = ROUTE_REQUEST's id), the hex
// text can-utils isotpsend reads, and a readable summary of a message (--dry-run). Host code.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ztrack/hal/message_authenticator.hpp"
#include "ztrack/route/route_codec.hpp"

namespace ztrack {
namespace route_tool {

constexpr std::uint8_t kRouteKeySlot = 0;  ///< key slot of the route key in the authenticator

/// The SecOC parameters of the route channel: slot kRouteKeySlot, Data ID 0x06A0.
route::SecOcParams route_secoc_params();

/// Encodes r with freshness and seals it with auth (route::encode_route, route::seal_route) into
/// out; false with a message in error (range check, no key). O(size).
bool build_message(const route::RouteRaw& r, std::uint32_t freshness, const hal::MessageAuthenticator& auth,
                   std::vector<std::uint8_t>& out, std::string& error);

/// Bytes as lower-case hex pairs separated by single spaces ("01 00 07 00"), isotpsend's input.
std::string to_hex(const std::vector<std::uint8_t>& bytes);

/// Parses hex pairs, optionally separated by white space (both isotpsend's and a plain
/// "0100..." string); false (out unchanged) on any other character or an odd digit count.
bool parse_hex(const std::string& text, std::vector<std::uint8_t>& out);

/// Multi-line summary of a message: size, decode result (route::decode_route), header fields
/// in physical units, waypoints, freshness, CRC, tag. Never fails (undecodable bytes are said so).
std::string describe_message(const std::vector<std::uint8_t>& msg);

}  // namespace route_tool
}  // namespace ztrack
