// What ztrack-route does for one command line (docs/routes-tool.md): read the route file,
// take the next freshness value from the planner's counter file, encode and seal the route
// with the key file's key, then print it (--hex, --dry-run) or upload it and report the
// ECU's answer; or send a prepared payload (--payload), or only wait for an answer
// (--listen), or provision the counter file. Returns the exit status (exit_code.hpp). Host code.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "ztrack/route_tool/route_upload.hpp"

namespace ztrack {
namespace route_tool {

struct RouteArgs {
  std::string route_file;       ///< ROUTE.json (not with --payload / --listen / --provision-counter)
  std::string key_file;         ///< overrides the route file's key_file
  std::string counter_file;     ///< overrides the route file's counter_file
  bool freshness_given{false};
  std::uint64_t freshness{0};   ///< --freshness: use this value, leave the counter file alone
  bool route_id_given{false};
  std::uint64_t route_id{0};    ///< --route-id: overrides the file's route_id (or names the route of --listen)
  std::string payload_file;     ///< --payload FILE: send these hex bytes as they are ("-": stdin)
  bool listen{false};           ///< --listen: send nothing, wait for the answer to --route-id
  bool provision{false};
  std::uint64_t provision_value{0};  ///< --provision-counter N: write the counter record, send nothing
  bool dry_run{false};          ///< print the decoded message and its hex; counter not advanced, nothing sent
  bool hex{false};              ///< print the message's hex (isotpsend's input) only; the counter IS advanced
  std::uint64_t repeat{1};      ///< --repeat N: N uploads of the route, route ids id, id + 1, ..., one line each + a summary
  UploadOptions upload{};
};

/// Runs one command; results on out, messages on err. Returns the exit status.
int run_route_command(const RouteArgs& a, std::FILE* out, std::FILE* err);

/// Reads the next freshness value: the counter file's value + 1, persisted before the route
/// is sent when `advance` (a crash then burns a value, never reuses one). False with a
/// message (not provisioned, corrupt, exhausted at 2^32 - 1, write failure).
bool next_freshness(const std::string& counter_file, bool advance, std::uint32_t& out, std::string& error);

}  // namespace route_tool
}  // namespace ztrack
