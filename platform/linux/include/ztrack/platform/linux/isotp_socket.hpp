// The kernel's ISO 15765-2 stack (CAN_ISOTP socket, module can-isotp) for one receive
// channel: the ECU's route channel, messages on rx_id (ROUTE_REQUEST 0x6A0), flow control
// sent by the kernel on tx_id (ROUTE_FLOW_CONTROL 0x6A8) with the configured block size and
// STmin, padded to 8 bytes. Non-blocking: receive() returns a whole message, nothing, or the
// reception error the kernel reported (sequence error, N_Cr timeout, ...). Linux only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "ztrack/status.hpp"

namespace ztrack {
namespace platform {

class IsoTpSocket {
 public:
  IsoTpSocket() = default;
  IsoTpSocket(const IsoTpSocket&) = delete;
  IsoTpSocket& operator=(const IsoTpSocket&) = delete;
  ~IsoTpSocket() { close(); }

  /// Opens and binds the socket on iface (11-bit ids): Ok; NotReady if the kernel has no
  /// CAN_ISOTP (module can-isotp not loaded) or the interface does not exist; InvalidArgument
  /// for ids beyond 11 bits or stmin_us outside [0, 127000]. last_error() says why.
  Status open(const char* iface, std::uint32_t rx_id, std::uint32_t tx_id, std::uint8_t block_size,
              std::int64_t stmin_us);
  /// One received message into buf[0..cap): Ok and n its length; NotReady if none is waiting;
  /// CorruptInput if the kernel abandoned a reception (errno EILSEQ, ETIMEDOUT, ECOMM, EBADMSG,
  /// EPROTO, EMSGSIZE) or the message was longer than cap (n then the part read). One recv() call.
  Status receive(std::uint8_t* buf, std::size_t cap, std::size_t& n);
  /// Closes the socket (idempotent).
  void close();
  /// True while open.
  bool is_open() const { return fd_ >= 0; }
  /// The file descriptor (poll()), -1 when closed.
  int fd() const { return fd_; }
  /// The last failure in words ("" if none).
  const char* last_error() const { return error_.c_str(); }

 private:
  int fd_{-1};
  std::string error_;
};

}  // namespace platform
}  // namespace ztrack
