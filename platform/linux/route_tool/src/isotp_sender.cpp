// The kernel CAN_ISOTP sender (see isotp_sender.hpp).
#include "ztrack/route_tool/isotp_sender.hpp"

#include "ztrack/platform/linux/isotp_open.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace ztrack {
namespace route_tool {

KernelIsoTpSender::~KernelIsoTpSender() {
  if (fd_ >= 0) ::close(fd_);
}

Status KernelIsoTpSender::open(const char* ifname, const Options& o) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  platform::IsoTpOpenOptions oo;
  oo.rx_id = o.rx_id;  // the receiver's flow control
  oo.tx_id = o.tx_id;  // the message's SF/FF/CF
  oo.pad_byte = o.pad_byte;
  oo.wait_tx_done = true;
  return platform::open_isotp_socket(ifname, oo, fd_, error_);
}

Status KernelIsoTpSender::send(const std::uint8_t* msg, std::size_t len) {
  if (fd_ < 0) {
    error_ = "not open";
    return Status::NotReady;
  }
  if (msg == nullptr || len == 0 || len > 4095) {
    error_ = "message size must be 1..4095 bytes";
    return Status::InvalidArgument;
  }
  const ssize_t n = ::write(fd_, msg, len);
  if (n != static_cast<ssize_t>(len)) {
    error_ = std::string("ISO-TP transfer failed: ") + (n < 0 ? std::strerror(errno) : "short write") +
             (n < 0 && errno == ECOMM ? " (no flow control within N_Bs, or FC.OVFLW)" : "");
    return Status::CorruptInput;
  }
  error_.clear();
  return Status::Ok;
}

}  // namespace route_tool
}  // namespace ztrack
