// candump -L log files (see candump_log.hpp).
#include "ztrack/platform/linux/candump_log.hpp"

#include <cerrno>
#include <cstring>
#include <ctime>

namespace ztrack {
namespace platform {

namespace {

std::int64_t clock_us(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

/// Reads a run of decimal digits into v (at most 18); false if none.
bool read_digits(const char*& p, std::int64_t& v, int& n) {
  v = 0;
  n = 0;
  while (*p >= '0' && *p <= '9' && n < 18) {
    v = v * 10 + (*p - '0');
    ++p;
    ++n;
  }
  return n > 0 && !(*p >= '0' && *p <= '9');
}

}  // namespace

std::int64_t realtime_minus_monotonic_us() {
  const std::int64_t m0 = clock_us(CLOCK_MONOTONIC);
  const std::int64_t r = clock_us(CLOCK_REALTIME);
  const std::int64_t m1 = clock_us(CLOCK_MONOTONIC);
  const std::int64_t d = r - (m0 + (m1 - m0) / 2);
  return d > 0 ? d : 0;
}

bool CandumpWriter::open(const std::string& path, std::string& error, std::int64_t offset_us, std::int64_t t_open_us) {
  close();
  f_ = std::fopen(path.c_str(), "w");
  if (f_ == nullptr) {
    error = "cannot write " + path + ": " + std::strerror(errno);
    return false;
  }
  std::setvbuf(f_, nullptr, _IOFBF, 1 << 16);
  offset_us_ = offset_us >= 0 ? offset_us : realtime_minus_monotonic_us();
  lines_ = 0;
  failed_ = false;
  const std::int64_t t0 = t_open_us >= 0 ? t_open_us : clock_us(CLOCK_MONOTONIC);
  t_open_us_ = t0;
  const std::uint8_t hdr[5] = {'Z', 'T', 'R', 'K', kCandumpFormatVersion};
  record(t0, kCandumpHeaderId, hdr, 5);
  std::uint8_t clk[8];
  for (int i = 0; i < 8; ++i) clk[i] = static_cast<std::uint8_t>(static_cast<std::uint64_t>(t0) >> (8 * i));
  record(t0, kCandumpClockId, clk, 8);
  return true;
}

void CandumpWriter::frame(std::int64_t t_us, const char* iface, const can::Frame& f, CandumpDir dir) {
  if (f_ == nullptr) return;
  const std::int64_t s = offset_us_ + t_us;
  const std::int64_t sec = s >= 0 ? s / 1000000 : 0;
  const std::int64_t usec = s >= 0 ? s % 1000000 : 0;
  char data[17];
  static const char* const kHex = "0123456789ABCDEF";
  const std::size_t len = f.len <= 8 ? f.len : 8;
  for (std::size_t i = 0; i < len; ++i) {
    data[2 * i] = kHex[f.data[i] >> 4];
    data[2 * i + 1] = kHex[f.data[i] & 0xF];
  }
  data[2 * len] = '\0';
  int n;
  if (f.extended) {
    n = std::fprintf(f_, "(%010lld.%06lld) %s %08X#%s", static_cast<long long>(sec), static_cast<long long>(usec),
                     iface, static_cast<unsigned>(f.id & 0x1FFFFFFFU), data);
  } else {
    n = std::fprintf(f_, "(%010lld.%06lld) %s %03X#%s", static_cast<long long>(sec), static_cast<long long>(usec),
                     iface, static_cast<unsigned>(f.id & 0x7FFU), data);
  }
  if (n < 0) failed_ = true;
  if (dir != CandumpDir::None && std::fprintf(f_, " %c", static_cast<char>(dir)) < 0) failed_ = true;
  if (std::fputc('\n', f_) == EOF) failed_ = true;
  ++lines_;
}

void CandumpWriter::record(std::int64_t t_us, std::uint32_t id, const std::uint8_t* data, std::uint8_t len) {
  can::Frame f;
  f.id = id;
  f.len = len <= 8 ? len : 8;
  for (std::size_t i = 0; i < f.len; ++i) f.data[i] = data[i];
  frame(t_us, kCandumpRecordIface, f, CandumpDir::None);
}

void CandumpWriter::flush() {
  if (f_ != nullptr && std::fflush(f_) != 0) failed_ = true;
}

bool CandumpWriter::close() {
  if (f_ == nullptr) return !failed_;
  if (std::fclose(f_) != 0) failed_ = true;
  f_ = nullptr;
  return !failed_;
}

bool parse_candump_line(const char* line, CandumpLine& out) {
  out = CandumpLine{};
  const char* p = line;
  if (*p++ != '(') return false;
  std::int64_t sec = 0, usec = 0;
  int nd = 0;
  if (!read_digits(p, sec, nd) || *p++ != '.') return false;
  if (!read_digits(p, usec, nd) || nd != 6 || *p++ != ')') return false;
  out.stamp_us = sec * 1000000 + usec;
  if (*p++ != ' ') return false;
  std::size_t k = 0;
  while (*p != '\0' && *p != ' ' && *p != '\n' && *p != '\r') {
    if (k + 1 >= sizeof out.iface) return false;
    out.iface[k++] = *p++;
  }
  out.iface[k] = '\0';
  if (k == 0 || *p++ != ' ') return false;
  std::uint32_t id = 0;
  int idlen = 0;
  for (int d; (d = hex_digit(*p)) >= 0; ++p, ++idlen) {
    if (idlen == 8) return false;
    id = (id << 4) | static_cast<std::uint32_t>(d);
  }
  if ((idlen != 3 && idlen != 8) || *p++ != '#') return false;
  out.frame.extended = idlen == 8;
  if (out.frame.extended ? id > 0x1FFFFFFFU : id > 0x7FFU) return false;
  out.frame.id = id;
  if (*p == '#') return false;  // CAN FD
  if (*p == 'R' || *p == 'r') {  // remote frame, optional length digit
    out.remote = true;
    ++p;
    if (*p >= '0' && *p <= '8') out.frame.len = static_cast<std::uint8_t>(*p++ - '0');
  } else {
    std::size_t n = 0;
    for (int hi; (hi = hex_digit(*p)) >= 0;) {
      const int lo = hex_digit(p[1]);
      if (lo < 0 || n == 8) return false;
      out.frame.data[n++] = static_cast<std::uint8_t>((hi << 4) | lo);
      p += 2;
    }
    out.frame.len = static_cast<std::uint8_t>(n);
  }
  if (*p == ' ') {
    ++p;
    if (*p == 'R' || *p == 'T') {
      out.dir = static_cast<CandumpDir>(*p);
      ++p;
    } else {
      return false;
    }
  }
  while (*p == '\r' || *p == '\n') ++p;
  return *p == '\0';
}

bool candump_time_offset(const CandumpLine& header, const CandumpLine& clock, std::int64_t& offset_us) {
  const auto& h = header.frame;
  if (std::strcmp(header.iface, kCandumpRecordIface) != 0 || h.id != kCandumpHeaderId || h.len != 5 ||
      std::memcmp(h.data.data(), "ZTRK", 4) != 0 || h.data[4] != kCandumpFormatVersion) {
    return false;
  }
  if (std::strcmp(clock.iface, kCandumpRecordIface) != 0 || clock.frame.id != kCandumpClockId || clock.frame.len != 8) {
    return false;
  }
  std::uint64_t t = 0;
  for (int i = 0; i < 8; ++i) t |= static_cast<std::uint64_t>(clock.frame.data[static_cast<std::size_t>(i)]) << (8 * i);
  offset_us = clock.stamp_us - static_cast<std::int64_t>(t);
  return true;
}

Status RecordingCanBus::send(const can::Frame& frame) {
  const Status s = in_.send(frame);
  if (s == Status::Ok) log_.frame(now_us_, iface_, frame, CandumpDir::Tx);
  return s;
}

bool RecordingCanBus::poll(can::Frame& out) {
  if (!in_.poll(out)) return false;
  log_.frame(out.timestamp_us != can::kNoTimestamp ? out.timestamp_us : now_us_, iface_, out, CandumpDir::Rx);
  return true;
}

void RecordingCanBus::service(std::int64_t now_us) {
  log_.flush();  // the previous period's lines
  now_us_ = now_us;
  in_.service(now_us);
}

}  // namespace platform
}  // namespace ztrack
