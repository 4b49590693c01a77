// Linux SocketCAN backend of the HAL CAN bus: one non-blocking CAN_RAW socket with
// kernel acceptance filters, error frames mapped to the bus state, and automatic
// re-open after the interface went down (ip link set IFACE down/up, driver restart).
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
  /// Totals since construction (never reset by re-opens).
  struct Counters {
    std::uint64_t tx_frames{0};        ///< frames accepted by the kernel
    std::uint64_t tx_full{0};          ///< sends refused: queue full (EAGAIN/ENOBUFS)
    std::uint64_t tx_failed{0};        ///< sends refused: interface down or other error
    std::uint64_t rx_frames{0};        ///< data frames handed to the caller
    std::uint64_t rx_error_frames{0};  ///< error frames seen (folded into state())
    std::uint64_t rx_kernel_drops{0};  ///< frames the kernel dropped (SO_RXQ_OVFL)
    std::uint64_t down_events{0};      ///< transitions into Down (and down/up blips between polls)
    std::uint64_t reopens{0};          ///< successful re-opens after Down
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
  /// Takes one received data frame if any; error frames update state() and are consumed.
  bool poll(can::Frame& out) override;
  /// Installs kernel CAN_RAW_FILTERs (kept and re-applied on re-open); n == 0 blocks all.
  /// A filter matches standard and extended frames with (id & mask) == (f.id & f.mask).
  Status set_filters(const hal::CanFilter* filters, std::size_t n) override;
  /// Ok / ErrorPassive / BusOff from error frames, Down while the socket is unusable.
  hal::BusState state() const override { return state_; }

  /// If Down and the retry interval has passed, tries to re-open (monotonic time, us).
  void service(std::int64_t now_us);

  const Counters& counters() const { return counters_; }
  /// Human-readable reason of the last failure ("" if none), e.g. "recv: Network is down".
  const char* last_error() const { return last_error_.data(); }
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
  Counters counters_{};
};

}  // namespace platform
}  // namespace ztrack
