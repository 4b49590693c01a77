// One ztrack-route command (see route_command.hpp).
#include "ztrack/route_tool/route_command.hpp"

#include <fstream>
#include <iostream>
#include <iterator>
#include <map>

#include "ztrack/platform/linux/file_counter_store.hpp"
#include "ztrack/platform/linux/mbedtls_cmac_authenticator.hpp"
#include "ztrack/route_tool/exit_code.hpp"
#include "ztrack/route_tool/route_file.hpp"
#include "ztrack/route_tool/route_message.hpp"

namespace ztrack {
namespace route_tool {

namespace {

constexpr const char* kProgram = "ztrack-route";

bool read_payload(const std::string& path, std::vector<std::uint8_t>& out, std::string& error) {
  std::string text;
  if (path == "-") {
    text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  } else {
    std::ifstream in(path);
    if (!in) {
      error = "cannot open payload file " + path;
      return false;
    }
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  if (!parse_hex(text, out) || out.empty() || out.size() > 4095) {
    error = "payload " + path + " must be 1..4095 bytes of hex";
    return false;
  }
  return true;
}

int report(const UploadOutcome& u, std::uint16_t route_id, std::FILE* out) {
  std::fprintf(out, "%s\n", format_outcome(u, route_id).c_str());
  return u.exit_code;
}

}  // namespace

bool next_freshness(const std::string& counter_file, bool advance, std::uint32_t& out, std::string& error) {
  platform::FileCounterStore store(counter_file);
  std::uint64_t v = 0;
  const Status s = store.load(v);
  if (s == Status::NotReady) {
    error = "counter file " + counter_file + " is not provisioned (ztrack-route --counter " + counter_file +
            " --provision-counter 0)";
    return false;
  }
  if (s != Status::Ok) {
    error = "counter file " + counter_file + " is unusable: " + store.last_error();
    return false;
  }
  if (v >= 0xFFFFFFFFULL) {
    error = "route counter exhausted (2^32 - 1): provision a new key and counter";
    return false;
  }
  const std::uint64_t next = v + 1;
  if (advance && store.store(next) != Status::Ok) {
    error = "cannot persist the route counter in " + counter_file + ": " + store.last_error();
    return false;
  }
  out = static_cast<std::uint32_t>(next);
  return true;
}

int run_route_command(const RouteArgs& a, std::FILE* out, std::FILE* err) {
  std::string e;
  if (a.provision) {
    if (a.counter_file.empty()) {
      std::fprintf(err, "%s: --provision-counter needs --counter FILE\n", kProgram);
      return kExitUsage;
    }
    platform::FileCounterStore store(a.counter_file);
    if (a.provision_value > 0xFFFFFFFFULL || store.provision(a.provision_value) != Status::Ok) {
      std::fprintf(err, "%s: cannot provision %s: %s\n", kProgram, a.counter_file.c_str(),
                   a.provision_value > 0xFFFFFFFFULL ? "value beyond 2^32 - 1" : store.last_error());
      return kExitSecrets;
    }
    std::fprintf(out, "counter %s = %llu\n", a.counter_file.c_str(), static_cast<unsigned long long>(a.provision_value));
    return kExitAccepted;
  }
  if (a.listen || !a.payload_file.empty()) {
    std::vector<std::uint8_t> msg;
    std::uint16_t id = static_cast<std::uint16_t>(a.route_id);
    if (!a.payload_file.empty()) {
      if (!read_payload(a.payload_file, msg, e)) {
        std::fprintf(err, "%s: %s\n", kProgram, e.c_str());
        return kExitUsage;
      }
      // the route id of the bytes (offset 2, LE) unless --route-id names it
      if (!a.route_id_given) id = static_cast<std::uint16_t>(msg.size() >= 4 ? (msg[2] | (msg[3] << 8)) : 0);
    } else if (!a.route_id_given) {
      std::fprintf(err, "%s: --listen needs --route-id N\n", kProgram);
      return kExitUsage;
    }
    UploadOptions o = a.upload;
    o.send = !a.listen;
    return report(upload_and_wait(msg, id, o), id, out);
  }

  RouteFile rf;
  if (!load_route_file(a.route_file, rf, e)) {
    std::fprintf(err, "%s: %s\n", kProgram, e.c_str());
    return kExitUsage;
  }
  if (a.route_id_given) rf.raw.route_id = static_cast<std::uint16_t>(a.route_id);
  const std::string key = a.key_file.empty() ? rf.key_file : a.key_file;
  const std::string counter = a.counter_file.empty() ? rf.counter_file : a.counter_file;
  if (key.empty()) {
    std::fprintf(err, "%s: no key: give --key FILE or key_file in %s\n", kProgram, a.route_file.c_str());
    return kExitUsage;
  }
  platform::MbedTlsCmacAuthenticator auth;
  if (auth.load_key_file(kRouteKeySlot, key) != Status::Ok) {
    std::fprintf(err, "%s: key file %s refused: %s\n", kProgram, key.c_str(), auth.last_error());
    return kExitSecrets;
  }
  if (a.repeat == 0 || (a.repeat > 1 && (a.freshness_given || a.dry_run || a.hex))) {
    std::fprintf(err, "%s: --repeat needs N >= 1 and the counter file (not --freshness, --dry-run, --hex)\n", kProgram);
    return kExitUsage;
  }
  if (a.repeat > 1 && static_cast<std::uint64_t>(rf.raw.route_id) + a.repeat - 1 > 65535) {
    std::fprintf(err, "%s: --repeat %llu from route id %u passes 65535\n", kProgram,
                 static_cast<unsigned long long>(a.repeat), rf.raw.route_id);
    return kExitUsage;
  }
  const std::uint16_t first_id = rf.raw.route_id;
  UploadSession session;  // --repeat: one connection, each answer the next upload's baseline
  if (a.repeat > 1 && !session.open(a.upload, e)) {
    std::fprintf(err, "%s: %s\n", kProgram, e.c_str());
    return kExitTransport;
  }
  int first_bad = kExitAccepted;
  std::map<std::string, unsigned> by_code;
  for (std::uint64_t k = 0; k < a.repeat; ++k) {
    rf.raw.route_id = static_cast<std::uint16_t>(first_id + k);
    std::uint32_t fv = 0;
    if (a.freshness_given) {
      if (a.freshness == 0 || a.freshness > 0xFFFFFFFFULL) {
        std::fprintf(err, "%s: --freshness must be in [1, 4294967295]\n", kProgram);
        return kExitUsage;
      }
      fv = static_cast<std::uint32_t>(a.freshness);
    } else if (counter.empty()) {
      std::fprintf(err, "%s: no freshness: give --counter FILE, counter_file in %s, or --freshness N\n", kProgram,
                   a.route_file.c_str());
      return kExitUsage;
    } else if (!next_freshness(counter, !a.dry_run, fv, e)) {
      std::fprintf(err, "%s: %s\n", kProgram, e.c_str());
      return kExitSecrets;
    }
    std::vector<std::uint8_t> msg;
    if (!build_message(rf.raw, fv, auth, msg, e)) {
      std::fprintf(err, "%s: %s\n", kProgram, e.c_str());
      return kExitUsage;
    }
    if (a.hex) {
      std::fprintf(out, "%s\n", to_hex(msg).c_str());
      return kExitAccepted;
    }
    if (a.dry_run) {
      std::fprintf(out, "%s%s\n", describe_message(msg).c_str(), to_hex(msg).c_str());
      return kExitAccepted;
    }
    if (a.repeat == 1) return report(upload_and_wait(msg, rf.raw.route_id, a.upload), rf.raw.route_id, out);
    const UploadOutcome u = session.upload(msg, rf.raw.route_id);
    std::fprintf(out, "try=%llu rc=%d %s\n", static_cast<unsigned long long>(k), u.exit_code,
                 format_outcome(u, rf.raw.route_id).c_str());
    std::fflush(out);
    ++by_code[u.answered ? u.answer.result_name() : (u.exit_code == kExitTransport ? "SENDER_TRANSFER_FAILED"
                                                                                    : "NO_ANSWER")];
    if (first_bad == kExitAccepted && u.exit_code != kExitAccepted) first_bad = u.exit_code;
  }
  std::fprintf(out, "summary: tries=%llu", static_cast<unsigned long long>(a.repeat));
  for (const auto& kv : by_code) std::fprintf(out, " %s=%u", kv.first.c_str(), kv.second);
  std::fprintf(out, "\n");
  return first_bad;
}

}  // namespace route_tool
}  // namespace ztrack
