// candump -L log files of a CAN bus, as can-utils writes them and canplayer/python-can
// read them (docs/replay.md):
//
//   (1765900000.123456) vcan0 110#0011223344556677 R
//
// time in seconds with microseconds, interface, id (3 hex digits standard, 8 extended)
// '#' data bytes in hex, and the direction: R for a received frame (stamped with its
// receive time), T for a transmitted one (stamped with its send time). The direction
// suffix is the one python-can's CanutilsLogReader accepts; canplayer ignores it.
//
// Time base: the HAL clock (CLOCK_MONOTONIC, integer microseconds) plus a fixed offset
// taken when the file is opened (CLOCK_REALTIME - CLOCK_MONOTONIC), so stamps read like
// candump's wall-clock ones and line up with a `candump -L` of the same bus, while the
// exact HAL time of every line is recoverable: the file starts with a header record
// ("ZTRK" + format version) and a clock record (the HAL time of its own stamp, so
// offset = stamp - HAL time), both stamped at the time the file was opened.
//
// Records: lines on the pseudo interface "ztrack" carry what is not a bus frame (the
// header; the ECU's step records, docs/replay.md). canplayer skips them when given an
// interface assignment (`canplayer -I FILE vcan0=vcan0`); python-can yields them as
// messages on channel "ztrack". Host code (stdio), not for the MCU.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "ztrack/can/frame.hpp"
#include "ztrack/hal/can_bus.hpp"

namespace ztrack {
namespace platform {

/// The pseudo interface of the records.
constexpr const char* kCandumpRecordIface = "ztrack";
/// Record ids on the pseudo interface.
constexpr std::uint32_t kCandumpHeaderId = 0x000;    ///< data "ZTRK" + format version
constexpr std::uint32_t kCandumpIdentityId = 0x001;  ///< who wrote it (the ECU: configuration hash + period)
constexpr std::uint32_t kCandumpStepId = 0x002;      ///< one ECU step (docs/replay.md)
constexpr std::uint32_t kCandumpClockId = 0x003;     ///< the HAL time (int64 us, little endian) at the line's stamp
constexpr std::uint8_t kCandumpFormatVersion = 1;

/// Direction of a logged frame.
enum class CandumpDir : char { None = 0, Rx = 'R', Tx = 'T' };

/// CLOCK_REALTIME - CLOCK_MONOTONIC now, in microseconds (>= 0: clamped).
std::int64_t realtime_minus_monotonic_us();

/// The offset (stamp - HAL time) of a log from its first two lines, the header and the clock
/// record; false if they are not a ztrack header ("ZTRK", this format version) and clock record.
struct CandumpLine;
bool candump_time_offset(const CandumpLine& header, const CandumpLine& clock, std::int64_t& offset_us);

class CandumpWriter {
 public:
  CandumpWriter() = default;
  CandumpWriter(const CandumpWriter&) = delete;
  CandumpWriter& operator=(const CandumpWriter&) = delete;
  ~CandumpWriter() { close(); }

  /// Creates `path` and writes the header and clock records at HAL time t_open_us with
  /// stamps = HAL time + offset_us; offset_us < 0 takes realtime_minus_monotonic_us() and
  /// t_open_us < 0 CLOCK_MONOTONIC now. False with a message ("cannot write PATH: ...").
  bool open(const std::string& path, std::string& error, std::int64_t offset_us = -1, std::int64_t t_open_us = -1);
  bool is_open() const { return f_ != nullptr; }
  /// One frame line at HAL time t_us (microseconds) on interface `iface`.
  void frame(std::int64_t t_us, const char* iface, const can::Frame& f, CandumpDir dir);
  /// One record line (pseudo interface "ztrack") at HAL time t_us with len <= 8 data bytes.
  void record(std::int64_t t_us, std::uint32_t id, const std::uint8_t* data, std::uint8_t len);
  /// Hands the buffered lines to the kernel (call once per loop period: a killed process loses
  /// at most one period).
  void flush();
  /// Flushes and closes; false if a write failed at any time.
  bool close();
  std::int64_t offset_us() const { return offset_us_; }
  /// HAL time of the header and clock records (when the file was opened).
  std::int64_t t_open_us() const { return t_open_us_; }
  /// Lines written so far.
  std::uint64_t lines() const { return lines_; }

 private:
  std::FILE* f_{nullptr};
  std::int64_t offset_us_{0};
  std::int64_t t_open_us_{0};
  std::uint64_t lines_{0};
  bool failed_{false};
};

/// One parsed line of a candump -L file.
struct CandumpLine {
  std::int64_t stamp_us{0};  ///< the line's time in microseconds (as written: HAL time + offset)
  char iface[17]{};
  can::Frame frame{};        ///< id, extended, len, data (timestamp_us not set)
  CandumpDir dir{CandumpDir::None};
  bool remote{false};
};

/// Parses one line "(S.UUUUUU) IFACE ID#DATA [R|T]" (classic CAN data and remote frames);
/// false for anything else (CAN FD, malformed, empty).
bool parse_candump_line(const char* line, CandumpLine& out);

/// hal::CanBus decorator that logs what passes: every frame poll() hands out (R, at its
/// receive timestamp, else at the last service() time) and every frame send() accepted
/// (T, at the last service() time). The simulated vehicle records its bus with it.
class RecordingCanBus final : public hal::CanBus {
 public:
  RecordingCanBus(hal::CanBus& inner, CandumpWriter& log, const char* iface) : in_(inner), log_(log), iface_(iface) {}
  Status send(const can::Frame& frame) override;
  bool poll(can::Frame& out) override;
  Status set_filters(const hal::CanFilter* filters, std::size_t n) override { return in_.set_filters(filters, n); }
  hal::BusState state() const override { return in_.state(); }
  hal::BusStatistics statistics() const override { return in_.statistics(); }
  void service(std::int64_t now_us) override;
  const char* last_error() const override { return in_.last_error(); }

 private:
  hal::CanBus& in_;
  CandumpWriter& log_;
  const char* iface_;
  std::int64_t now_us_{0};
};

}  // namespace platform
}  // namespace ztrack
