// The ECU's candump -L log (see ecu_candump.hpp).
#include "ztrack/ecu_program/ecu_candump.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace ztrack {
namespace ecu_program {

namespace {

std::uint32_t fnv1a(std::uint32_t h, const char* p, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<std::uint8_t>(p[i]);
    h *= 16777619U;
  }
  return h;
}

}  // namespace

void encode_step_record(const StepRecord& r, std::uint8_t out[8]) {
  out[0] = static_cast<std::uint8_t>((r.in.bus_off ? 1U : 0U) | ((r.tx_failed_mask & 0x7U) << 1));
  out[1] = static_cast<std::uint8_t>(r.in.local_stop);
  for (int i = 0; i < 4; ++i) out[2 + i] = static_cast<std::uint8_t>(r.in.overruns >> (8 * i));
  out[6] = r.n_rx;
  out[7] = r.n_tx;
}

bool decode_step_record(const std::uint8_t* d, std::uint8_t len, std::int64_t now_us, StepRecord& out) {
  if (len != 8) return false;
  const auto stop = static_cast<ecu::Reason>(d[1]);
  if (stop != ecu::Reason::None && !ecu::is_local_stop(stop)) return false;
  out = StepRecord{};
  out.in.now_us = now_us;
  out.in.bus_off = (d[0] & 1U) != 0;
  out.tx_failed_mask = static_cast<std::uint8_t>((d[0] >> 1) & 0x7U);
  out.in.local_stop = stop;
  for (int i = 0; i < 4; ++i) out.in.overruns |= static_cast<std::uint32_t>(d[2 + i]) << (8 * i);
  out.n_rx = d[6];
  out.n_tx = d[7];
  return true;
}

std::uint32_t ecu_log_identity(const std::string& config_text, const config::EcuProgramConfig& cfg) {
  std::uint32_t h = fnv1a(2166136261U, config_text.data(), config_text.size());
  char eff[64];
  const int n = std::snprintf(eff, sizeof eff, "|%lld|%.17g", static_cast<long long>(cfg.app.period_us),
                              cfg.tracking_error_limit_m);
  return fnv1a(h, eff, n > 0 ? static_cast<std::size_t>(n) : 0U);
}

bool read_text_file(const std::string& path, std::string& text, std::string& error) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    error = "cannot read " + path + ": " + std::strerror(errno);
    return false;
  }
  text.clear();
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  const bool ok = std::ferror(f) == 0;
  std::fclose(f);
  if (!ok) error = "cannot read " + path;
  return ok;
}

void EcuCandumpRecorder::begin(std::uint32_t identity, std::int64_t period_us) {
  std::uint8_t d[8];
  const auto p = static_cast<std::uint32_t>(period_us);
  for (int i = 0; i < 4; ++i) {
    d[i] = static_cast<std::uint8_t>(identity >> (8 * i));
    d[4 + i] = static_cast<std::uint8_t>(p >> (8 * i));
  }
  w_.record(w_.t_open_us(), platform::kCandumpIdentityId, d, 8);
}

void EcuCandumpRecorder::step(const StepInputs& in, const can::Frame* rx, std::size_t n_rx, const can::Frame* tx,
                              std::size_t n_tx, std::uint8_t tx_failed_mask) {
  for (std::size_t i = 0; i < n_rx; ++i) {
    w_.frame(rx[i].timestamp_us, iface_, rx[i], platform::CandumpDir::Rx);
  }
  StepRecord r;
  r.in = in;
  r.n_rx = static_cast<std::uint8_t>(n_rx);
  r.n_tx = static_cast<std::uint8_t>(n_tx);
  r.tx_failed_mask = tx_failed_mask;
  std::uint8_t d[8];
  encode_step_record(r, d);
  w_.record(in.now_us, platform::kCandumpStepId, d, 8);
  for (std::size_t i = 0; i < n_tx; ++i) {
    if ((tx_failed_mask & (1U << i)) == 0) w_.frame(in.now_us, iface_, tx[i], platform::CandumpDir::Tx);
  }
  w_.flush();
}

}  // namespace ecu_program
}  // namespace ztrack
