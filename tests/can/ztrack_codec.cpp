// ztrack-codec: host tool driving the core's table-driven codec from stdin/stdout,
// so tests/can/check_codec_canmatrix.py can compare it with canmatrix on the DBC.
//
// Usage: ztrack-codec [--float]      (double is the default Scalar)
// Input lines:
//   enc MSG_NAME COUNTER SIG=VALUE ...   -> "frame ID_HEX DATA_HEX16 SIG=STATUS ..."
//       physical values (nan/inf allowed); COUNTER is the alive counter; the frame is sealed.
//   dec ID_HEX DATA_HEX16                -> "crc_ok=0|1 counter=N SIG=VALUE:STATUS ..."
//   list                                 -> one "MSG_NAME ID_HEX" line per message, then "end"
// Any malformed line -> "error <why>".
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <sstream>
#include <string>

#include "ztrack/can/messages.hpp"
#include "ztrack/can/signal.hpp"

namespace zc = ztrack::can;

namespace {

template <class S>
const zc::MessageLayout<S>* find_by_name(const std::string& name) {
  static const auto all = zc::gen::all_messages<S>();
  for (const auto& m : all) {
    if (name == m.msg.name) return &m;
  }
  return nullptr;
}

template <class S>
const zc::MessageLayout<S>* find_by_id(std::uint32_t id) {
  static const auto all = zc::gen::all_messages<S>();
  for (const auto& m : all) {
    if (id == m.msg.id) return &m;
  }
  return nullptr;
}

std::string hex_data(const zc::Frame& f) {
  char buf[17];
  for (std::size_t i = 0; i < 8; ++i) std::snprintf(buf + 2 * i, 3, "%02X", f.data[i]);
  return std::string(buf, 16);
}

bool parse_hex_data(const std::string& s, zc::Frame& f) {
  if (s.size() != 16) return false;
  for (std::size_t i = 0; i < 8; ++i) {
    char* end = nullptr;
    const std::string b = s.substr(2 * i, 2);
    const unsigned long v = std::strtoul(b.c_str(), &end, 16);
    if (end == nullptr || *end != '\0') return false;
    f.data[i] = static_cast<std::uint8_t>(v);
  }
  return true;
}

bool is_e2e(const char* name) { return std::strcmp(name, "CRC8") == 0 || std::strcmp(name, "ALIVE_COUNTER") == 0; }

template <class S>
std::string do_enc(std::istringstream& in) {
  std::string name;
  int counter = 0;
  if (!(in >> name >> counter)) return "error usage: enc MSG COUNTER SIG=VALUE...";
  const zc::MessageLayout<S>* m = find_by_name<S>(name);
  if (m == nullptr) return "error unknown message " + name;
  zc::Frame f = zc::blank_frame(m->msg);
  std::ostringstream out;
  std::string tok;
  std::ostringstream statuses;
  while (in >> tok) {
    const std::size_t eq = tok.find('=');
    if (eq == std::string::npos) return "error bad token " + tok;
    const std::string sig = tok.substr(0, eq);
    const double v = std::strtod(tok.c_str() + eq + 1, nullptr);
    const zc::SignalSpec<S>* spec = nullptr;
    for (std::size_t i = 0; i < m->n_signals; ++i) {
      if (sig == m->signals[i].name) spec = &m->signals[i];
    }
    if (spec == nullptr || is_e2e(spec->name)) return "error unknown or reserved signal " + sig;
    const ztrack::Status st = zc::encode(*spec, static_cast<S>(v), f.data);
    statuses << ' ' << sig << '=' << ztrack::to_string(st);
  }
  zc::seal(f, static_cast<std::uint8_t>(counter));
  char id[16];
  std::snprintf(id, sizeof id, "%03" PRIX32, f.id);
  out << "frame " << id << ' ' << hex_data(f) << statuses.str();
  return out.str();
}

template <class S>
std::string do_dec(std::istringstream& in) {
  std::string id_s, data_s;
  if (!(in >> id_s >> data_s)) return "error usage: dec ID DATA";
  zc::Frame f{};
  f.id = static_cast<std::uint32_t>(std::strtoul(id_s.c_str(), nullptr, 16));
  f.len = 8;
  if (!parse_hex_data(data_s, f)) return "error bad data " + data_s;
  const zc::MessageLayout<S>* m = find_by_id<S>(f.id);
  if (m == nullptr) return "error unknown id " + id_s;
  std::ostringstream out;
  out << "crc_ok=" << (zc::crc_ok(f) ? 1 : 0) << " counter=" << static_cast<int>(zc::alive_counter(f));
  char buf[64];
  for (std::size_t i = 0; i < m->n_signals; ++i) {
    const auto r = zc::decode(m->signals[i], f.data);
    std::snprintf(buf, sizeof buf, "%.17g", static_cast<double>(r.value));
    out << ' ' << m->signals[i].name << '=' << buf << ':' << ztrack::to_string(r.status);
  }
  return out.str();
}

template <class S>
int run() {
  std::string line;
  while (std::getline(std::cin, line)) {
    std::istringstream in(line);
    std::string cmd;
    if (!(in >> cmd)) continue;
    if (cmd == "enc") {
      std::cout << do_enc<S>(in) << '\n';
    } else if (cmd == "dec") {
      std::cout << do_dec<S>(in) << '\n';
    } else if (cmd == "list") {
      for (const auto& m : zc::gen::all_messages<S>()) {
        char id[16];
        std::snprintf(id, sizeof id, "%03" PRIX32, m.msg.id);
        std::cout << m.msg.name << ' ' << id << '\n';
      }
      std::cout << "end\n";
    } else {
      std::cout << "error unknown command " << cmd << '\n';
    }
    std::cout.flush();
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--float") == 0) return run<float>();
  return run<double>();
}
