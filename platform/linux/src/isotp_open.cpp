// Opening one kernel CAN_ISOTP socket (see isotp_open.hpp).
#include "ztrack/platform/linux/isotp_open.hpp"

#include <linux/can.h>
#include <linux/can/isotp.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace ztrack {
namespace platform {

std::uint8_t isotp_stmin_code(std::int64_t stmin_us) {
  if (stmin_us <= 0) return 0;
  if (stmin_us <= 900) return static_cast<std::uint8_t>(0xF0 + (stmin_us + 99) / 100);
  return static_cast<std::uint8_t>(stmin_us >= 127000 ? 127 : (stmin_us + 999) / 1000);
}

Status open_isotp_socket(const char* iface, const IsoTpOpenOptions& o, int& fd, std::string& error) {
  fd = -1;
  const unsigned idx = iface != nullptr ? if_nametoindex(iface) : 0U;
  if (idx == 0) {
    error = std::string("no interface ") + (iface != nullptr ? iface : "(null)");
    return Status::NotReady;
  }
  const int s = ::socket(PF_CAN, SOCK_DGRAM | SOCK_CLOEXEC | (o.nonblocking ? SOCK_NONBLOCK : 0), CAN_ISOTP);
  if (s < 0) {
    error = std::string("CAN_ISOTP socket: ") + std::strerror(errno) + " (is the can-isotp module loaded?)";
    return Status::NotReady;
  }
  can_isotp_options opts{};
  if (o.wait_tx_done) opts.flags |= CAN_ISOTP_WAIT_TX_DONE;
  if (o.pad_byte >= 0 && o.pad_byte <= 0xFF) {
    opts.flags |= CAN_ISOTP_TX_PADDING;
    opts.txpad_content = static_cast<__u8>(o.pad_byte);
  }
  can_isotp_fc_options fc{};
  fc.bs = o.fc_block_size;
  fc.stmin = o.fc_stmin_code;
  fc.wftmax = 0;
  if (setsockopt(s, SOL_CAN_ISOTP, CAN_ISOTP_OPTS, &opts, sizeof opts) != 0 ||
      (o.set_flow_control && setsockopt(s, SOL_CAN_ISOTP, CAN_ISOTP_RECV_FC, &fc, sizeof fc) != 0)) {
    error = std::string("CAN_ISOTP options: ") + std::strerror(errno);
    ::close(s);
    return Status::NotReady;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(idx);
  addr.can_addr.tp.rx_id = o.rx_id;
  addr.can_addr.tp.tx_id = o.tx_id;
  if (::bind(s, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    error = std::string("CAN_ISOTP bind on ") + iface + ": " + std::strerror(errno);
    ::close(s);
    return Status::NotReady;
  }
  fd = s;
  error.clear();
  return Status::Ok;
}

}  // namespace platform
}  // namespace ztrack
