// Linux SocketCAN backend of the HAL CAN bus: one non-blocking CAN_RAW socket with
// kernel acceptance filters, kernel receive timestamps (SO_TIMESTAMPNS, converted to
// CLOCK_MONOTONIC), error frames mapped to the bus state, and automatic re-open after
// the interface went down (ip link set IFACE down/up, driver restart).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ztrack/hal/can_bus.hpp"

namespace ztrack {
namespace platform {

class SocketCanBus final : public hal::CanBus {
 public:
  struct Options {
    std::int64_t reopen_interval_us{100000};  ///< how often a Down bus tries to re-open
    bool receive_own{false};                  ///< CAN_RAW_RECV_OWN_MSGS (tests only)
  };

  SocketCanBus();
  explicit SocketCanBus(const Options& options);
  ~SocketCanBus() override;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  /// Opens CAN_RAW on `ifname`: Ok; InvalidArgument if the name is empty, too long or
  /// unknown; NotReady if the socket cannot be made or the interface is down (the bus is
  /// then Down and keeps retrying every reopen_interval_us from send()/poll()/service()).
  Status open(const char* ifname);
  /// Closes the socket; state() becomes Down and no re-open is attempted.
  void close();

  /// Writes one frame without blocking: Ok, CapacityExceeded (kernel queue full),
  /// NotReady (bus Down: interface down, socket lost), InvalidArgument (bad id/len).
  Status send(const can::Frame& frame) override;
  /// Takes one received data frame if any, stamped with the kernel's receive time on
  /// CLOCK_MONOTONIC (see kernel_rx_to_monotonic_us; the poll time if the kernel gave no
  /// stamp); error frames met on the way update state() and are consumed.
  bool poll(can::Frame& out) override;
  /// Installs kernel CAN_RAW_FILTERs (kept and re-applied on re-open); n == 0 blocks all.
  /// A filter matches standard and extended frames with (id & mask) == (f.id & f.mask).
  Status set_filters(const hal::CanFilter* filters, std::size_t n) override;
  /// Ok / ErrorPassive / BusOff from error frames, Down while the socket is unusable.
  hal::BusState state() const override { return state_; }

  /// If Down and the retry interval has passed, tries to re-open (monotonic time, us).
  /// Error frames share the socket's queue with data frames and are folded in by poll().
  void service(std::int64_t now_us) override;

  /// Totals since construction, never reset by re-opens. tx_failed: NotReady and other
  /// errors; rx_dropped: the kernel's SO_RXQ_OVFL count; rx_filtered stays 0 (the kernel
  /// filters, user space never sees the rejected frames); down_events also counts a
  /// down/up blip between two polls.
  hal::BusStatistics statistics() const override { return stats_; }
  /// Human-readable reason of the last failure ("" if none), e.g. "recv: Network is down".
  const char* last_error() const override { return last_error_.data(); }
  /// The interface name given to open().
  const char* interface_name() const { return ifname_.data(); }
  /// True if the kernel has no SocketCAN at all (socket(PF_CAN) failed with
  /// EAFNOSUPPORT/EPROTONOSUPPORT): retrying cannot help.
  bool can_unsupported() const { return can_unsupported_; }
  /// The socket (or -1), e.g. for poll(2) in a caller's event loop.
  int fd() const { return fd_; }

 private:
  Status open_socket();
  void close_socket();
  void go_down(const char* where, int err);
  void set_error(const char* where, int err);
  Status apply_filters();
  void maybe_reopen();
  bool interface_up() const;

  Options options_;
  int fd_{-1};
  bool wanted_open_{false};
  hal::BusState state_{hal::BusState::Down};
  std::int64_t last_attempt_us_{0};
  std::array<char, 16> ifname_{};
  std::array<char, 128> last_error_{};
  std::array<hal::CanFilter, hal::CanBus::kMaxFilters> filters_{};
  std::size_t n_filters_{0};
  bool filters_set_{false};
  bool can_unsupported_{false};
  std::uint32_t last_drop_count_{0};
  std::int64_t last_rx_us_{0};  ///< last receive stamp handed out (keeps them monotonic)
  hal::BusStatistics stats_{};
};

/// The kernel's receive stamp of a frame (CLOCK_REALTIME, ns) on CLOCK_MONOTONIC in us.
/// Both clocks run at the same (NTP-slewed) rate and differ by an offset that changes only
/// when the wall clock is stepped (settimeofday, NTP step, leap second); the offset is taken
/// from one reading of both clocks at poll time, real_now_ns against mono_now_ns (any
/// interleaving error is at most the time between the two readings, well under 1 us). A
/// step between the frame's arrival and the poll would misplace it by the step, so the
/// result is clamped to [floor_us, mono_now_ns / 1000]: never in the future, never before
/// the previous frame's stamp. Pure function, O(1).
std::int64_t kernel_rx_to_monotonic_us(std::int64_t rx_real_ns, std::int64_t real_now_ns,
                                       std::int64_t mono_now_ns, std::int64_t floor_us);

}  // namespace platform
}  // namespace ztrack
