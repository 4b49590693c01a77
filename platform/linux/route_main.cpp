// ztrack-route ROUTE.json [--interface IF] [--key FILE] [--counter FILE] [--freshness N] [--route-id N]
//              [--timeout S] [--dry-run | --hex] [--repeat N]
// ztrack-route --payload FILE.hex [--interface IF] [--route-id N]     (prepared bytes, sent as they are)
// ztrack-route --listen --route-id N [--interface IF]                 (wait for the answer only)
// ztrack-route --counter FILE --provision-counter N                   (end of line: the counter record)
//
// The planner node's route upload (docs/routes-tool.md): the route file encoded with the
// route codec, sealed with AES-128-CMAC (mbedTLS) and the next freshness value, sent over the
// kernel's CAN_ISOTP (tx 0x6A0, FC 0x6A8), the ECU's ROUTE_STATUS (0x212) answer printed,
// exit status by result (0 ACCEPTED, 10 + code for a rejection, 2 usage, 3 secrets,
// 4 transport, 5 no answer). This file only wires the command line to ztrack_route_tool.
#include "ztrack/cli/cli.hpp"
#include "ztrack/route_tool/exit_code.hpp"
#include "ztrack/route_tool/route_command.hpp"

namespace {

constexpr const char* kProgram = "ztrack-route";

int parse_args(int argc, char** argv, ztrack::route_tool::RouteArgs& a) {
  using ztrack::cli::add_number;
  using ztrack::cli::add_unsigned;
  CLI::App app{"Sends a route to the ztrack ECU over ISO-TP and prints its ROUTE_STATUS answer "
               "(docs/routes-tool.md).", kProgram};
  double timeout_s = 2.0, grace_ms = 250.0;
  bool no_pad = false;
  app.add_option("route", a.route_file, "route file (JSON): route_id, limits, waypoints, key_file, counter_file");
  app.add_option("-i,--interface", a.upload.interface, "SocketCAN interface (default vcan0)");
  app.add_option("--key", a.key_file, "key file (32 hex digits, mode 0600); overrides the route file's key_file");
  app.add_option("--counter", a.counter_file, "freshness counter file; overrides the route file's counter_file");
  add_unsigned(app, "--freshness", a.freshness, a.freshness_given,
               "use this freshness value instead of the counter file (which is left alone)");
  add_unsigned(app, "--route-id", a.route_id, a.route_id_given, "route id (overrides the file's; names --listen's route)");
  app.add_option("--payload", a.payload_file, "send the hex bytes of FILE ('-': stdin) as they are, no encoding");
  app.add_flag("--listen", a.listen, "send nothing: wait for the ROUTE_STATUS answer to --route-id");
  bool prov_given = false;
  add_unsigned(app, "--provision-counter", a.provision_value, prov_given,
               "write the counter file (--counter) with this value and exit");
  app.add_flag("--dry-run", a.dry_run, "print the decoded message and its hex; send nothing, counter not advanced");
  app.add_flag("--hex", a.hex, "print the message as hex for isotpsend; send nothing (the counter IS advanced)");
  add_number(app, "--timeout", timeout_s, {0.0, 60.0, true, "in (0, 60] s"},
             "wait this long for the answer after the transfer (default 2 s)");
  add_number(app, "--grace-ms", grace_ms, {0.0, 10000.0, false, "in [0, 10000] ms"},
             "take a status equal to the one before the upload only after this long (default 250 ms)");
  app.add_flag("--no-pad", no_pad, "do not pad ISO-TP frames to 8 bytes (default: pad with 0xCC)");
  bool repeat_given = false;
  add_unsigned(app, "--repeat", a.repeat, repeat_given,
               "N uploads of the route (ids id .. id + N - 1, a freshness each): one line per try and a summary; "
               "exit 0 if all were ACCEPTED, else the first other try's status");
  app.footer("Exit status: 0 ACCEPTED; 10 + ROUTE_RESULT code for a rejection (11 BAD_CRC, 12 BAD_LENGTH, "
             "13 TOO_MANY_WAYPOINTS, 14 OUT_OF_RANGE, 15 INFEASIBLE, 16 BUSY, 17 AUTH_FAILED, 18 REPLAYED, "
             "19 BAD_VERSION, 20 TRANSPORT_ERROR, 21 SECURITY_UNAVAILABLE); 2 bad argument or route file; "
             "3 key or counter file; 4 ISO-TP transfer failed; 5 no answer.");
  const int rc = ztrack::cli::parse(app, argc, argv, kProgram);
  if (rc >= 0) return rc;
  a.provision = prov_given;
  a.upload.timeout_us = static_cast<std::int64_t>(timeout_s * 1e6);
  a.upload.grace_us = static_cast<std::int64_t>(grace_ms * 1e3);
  if (no_pad) a.upload.isotp.pad_byte = -1;
  if (a.route_id_given && (a.route_id == 0 || a.route_id > 65535)) {
    return ztrack::cli::usage_error(kProgram, "--route-id must be in [1, 65535]");
  }
  const int modes = (a.provision ? 1 : 0) + (a.listen ? 1 : 0) + (!a.payload_file.empty() ? 1 : 0);
  if (modes > 1) return ztrack::cli::usage_error(kProgram, "--provision-counter, --listen and --payload exclude each other");
  if (modes == 0 && a.route_file.empty()) return ztrack::cli::usage_error(kProgram, "a route file is required");
  if (modes == 1 && !a.route_file.empty()) {
    return ztrack::cli::usage_error(kProgram, "no route file with --provision-counter, --listen or --payload");
  }
  if (a.dry_run && a.hex) return ztrack::cli::usage_error(kProgram, "--dry-run and --hex exclude each other");
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  ztrack::route_tool::RouteArgs a;
  if (const int rc = parse_args(argc, argv, a); rc >= 0) return rc;
  return ztrack::route_tool::run_route_command(a, stdout, stderr);
}
