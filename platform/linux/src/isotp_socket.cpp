// The kernel's CAN_ISOTP socket for one receive channel (see isotp_socket.hpp).
#include "ztrack/platform/linux/isotp_socket.hpp"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/isotp.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace ztrack {
namespace platform {

Status IsoTpSocket::open(const char* iface, std::uint32_t rx_id, std::uint32_t tx_id, std::uint8_t block_size,
                         std::int64_t stmin_us) {
  close();
  error_.clear();
  if (rx_id > CAN_SFF_MASK || tx_id > CAN_SFF_MASK || rx_id == tx_id || stmin_us < 0 || stmin_us > 127000) {
    error_ = "bad ISO-TP ids or STmin";
    return Status::InvalidArgument;
  }
  const unsigned idx = iface != nullptr ? if_nametoindex(iface) : 0U;
  if (idx == 0) {
    error_ = std::string("no interface ") + (iface != nullptr ? iface : "(null)");
    return Status::NotReady;
  }
  const int fd = ::socket(PF_CAN, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_ISOTP);
  if (fd < 0) {
    error_ = std::string("CAN_ISOTP socket: ") + std::strerror(errno) + " (is the can-isotp module loaded?)";
    return Status::NotReady;
  }
  can_isotp_options opts{};
  opts.flags = CAN_ISOTP_TX_PADDING;
  opts.txpad_content = 0xCC;
  can_isotp_fc_options fc{};
  fc.bs = block_size;
  // STmin coding of ISO 15765-2: 0..127 ms as 0x00..0x7F, 100..900 us as 0xF1..0xF9.
  const std::int64_t stmin_code =
      stmin_us == 0 ? 0 : (stmin_us <= 900 ? 0xF0 + (stmin_us + 99) / 100 : (stmin_us + 999) / 1000);
  fc.stmin = static_cast<__u8>(stmin_code);
  fc.wftmax = 0;
  if (setsockopt(fd, SOL_CAN_ISOTP, CAN_ISOTP_OPTS, &opts, sizeof opts) != 0 ||
      setsockopt(fd, SOL_CAN_ISOTP, CAN_ISOTP_RECV_FC, &fc, sizeof fc) != 0) {
    error_ = std::string("CAN_ISOTP options: ") + std::strerror(errno);
    ::close(fd);
    return Status::NotReady;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(idx);
  addr.can_addr.tp.rx_id = rx_id;  // what this node receives (the planner's SF/FF/CF)
  addr.can_addr.tp.tx_id = tx_id;  // what it sends (its flow control)
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    error_ = std::string("CAN_ISOTP bind: ") + std::strerror(errno);
    ::close(fd);
    return Status::NotReady;
  }
  fd_ = fd;
  return Status::Ok;
}

Status IsoTpSocket::receive(std::uint8_t* buf, std::size_t cap, std::size_t& n) {
  n = 0;
  if (fd_ < 0) return Status::NotReady;
  const ssize_t r = ::recv(fd_, buf, cap, MSG_TRUNC);
  if (r >= 0) {
    n = static_cast<std::size_t>(r) < cap ? static_cast<std::size_t>(r) : cap;
    if (static_cast<std::size_t>(r) > cap) {
      error_ = "message longer than the buffer";
      return Status::CorruptInput;
    }
    return Status::Ok;
  }
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return Status::NotReady;
  error_ = std::string("ISO-TP reception: ") + std::strerror(errno);
  return Status::CorruptInput;
}

void IsoTpSocket::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

}  // namespace platform
}  // namespace ztrack
