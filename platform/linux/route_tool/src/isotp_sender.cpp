// The kernel CAN_ISOTP sender (see isotp_sender.hpp).
#include "ztrack/route_tool/isotp_sender.hpp"

#include <linux/can.h>
#include <linux/can/isotp.h>
#include <net/if.h>
#include <sys/socket.h>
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
  fd_ = ::socket(PF_CAN, SOCK_DGRAM, CAN_ISOTP);
  if (fd_ < 0) {
    error_ = std::string("socket(CAN_ISOTP): ") + std::strerror(errno) + " (is the can-isotp module loaded?)";
    return Status::NotReady;
  }
  can_isotp_options opts{};
  opts.flags = CAN_ISOTP_WAIT_TX_DONE;
  if (o.pad_byte >= 0) {
    opts.flags |= CAN_ISOTP_TX_PADDING;
    opts.txpad_content = static_cast<__u8>(o.pad_byte);
  }
  if (::setsockopt(fd_, SOL_CAN_ISOTP, CAN_ISOTP_OPTS, &opts, sizeof opts) < 0) {
    error_ = std::string("setsockopt(CAN_ISOTP_OPTS): ") + std::strerror(errno);
    return Status::NotReady;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex(ifname));
  addr.can_addr.tp.tx_id = o.tx_id;
  addr.can_addr.tp.rx_id = o.rx_id;
  if (addr.can_ifindex == 0) {
    error_ = std::string("unknown interface ") + ifname;
    return Status::NotReady;
  }
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) {
    error_ = std::string("bind(CAN_ISOTP ") + ifname + "): " + std::strerror(errno);
    return Status::NotReady;
  }
  error_.clear();
  return Status::Ok;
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
