// The kernel's CAN_ISOTP socket for one receive channel (see isotp_socket.hpp).
#include "ztrack/platform/linux/isotp_socket.hpp"

#include "ztrack/platform/linux/isotp_open.hpp"

#include <linux/can.h>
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
  IsoTpOpenOptions o;
  o.rx_id = rx_id;  // what this node receives (the planner's SF/FF/CF)
  o.tx_id = tx_id;  // what it sends (its flow control)
  o.pad_byte = 0xCC;
  o.nonblocking = true;
  o.set_flow_control = true;
  o.fc_block_size = block_size;
  o.fc_stmin_code = isotp_stmin_code(stmin_us);
  int fd = -1;
  const Status st = open_isotp_socket(iface, o, fd, error_);
  if (st != Status::Ok) return st;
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
