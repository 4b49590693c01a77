#include "ztrack/platform/linux/socket_can_bus.hpp"

#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>

#include "ztrack/platform/linux/error_frame.hpp"
#include "ztrack/platform/linux/linux_clock.hpp"

namespace ztrack {
namespace platform {
namespace {

// errno values that mean "the interface or the socket is gone", not "try again".
bool is_down_errno(int err) {
  return err == ENETDOWN || err == ENXIO || err == ENODEV || err == EBADF || err == EBADFD ||
         err == ENETUNREACH || err == EPIPE;
}

std::int64_t clock_ns(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + static_cast<std::int64_t>(ts.tv_nsec);
}

}  // namespace

std::int64_t kernel_rx_to_monotonic_us(std::int64_t rx_real_ns, std::int64_t real_now_ns,
                                       std::int64_t mono_now_ns, std::int64_t floor_us) {
  const std::int64_t real_minus_mono_ns = real_now_ns - mono_now_ns;
  const std::int64_t rx_mono_us = (rx_real_ns - real_minus_mono_ns) / 1000;
  const std::int64_t now_us = mono_now_ns / 1000;
  if (rx_mono_us > now_us) return now_us < floor_us ? floor_us : now_us;
  return rx_mono_us < floor_us ? floor_us : rx_mono_us;
}

SocketCanBus::SocketCanBus() : SocketCanBus(Options{}) {}
SocketCanBus::SocketCanBus(const Options& options) : options_(options) {}
SocketCanBus::~SocketCanBus() { close_socket(); }

void SocketCanBus::set_error(const char* where, int err) {
  std::snprintf(last_error_.data(), last_error_.size(), "%s: %s", where, std::strerror(err));
}

Status SocketCanBus::open(const char* ifname) {
  close_socket();
  wanted_open_ = false;
  state_ = hal::BusState::Down;
  if (ifname == nullptr || ifname[0] == '\0' || std::strlen(ifname) >= IFNAMSIZ ||
      std::strlen(ifname) >= ifname_.size()) {
    std::snprintf(last_error_.data(), last_error_.size(), "open: bad interface name");
    return Status::InvalidArgument;
  }
  std::snprintf(ifname_.data(), ifname_.size(), "%s", ifname);
  if (if_nametoindex(ifname) == 0U) {
    set_error("if_nametoindex", errno);
    return Status::InvalidArgument;
  }
  wanted_open_ = true;
  last_attempt_us_ = monotonic_now_us();
  return open_socket();
}

void SocketCanBus::close() {
  wanted_open_ = false;
  close_socket();
  state_ = hal::BusState::Down;
}

void SocketCanBus::close_socket() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

Status SocketCanBus::open_socket() {
  close_socket();
  const unsigned int index = if_nametoindex(ifname_.data());
  if (index == 0U) {
    set_error("if_nametoindex", errno);
    return Status::NotReady;
  }
  const int s = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (s < 0) {
    const int err = errno;
    can_unsupported_ = err == EAFNOSUPPORT || err == EPROTONOSUPPORT;
    set_error("socket(PF_CAN)", err);
    return Status::NotReady;
  }
  can_unsupported_ = false;
  // Only an interface that is administratively up counts as usable.
  ifreq ifr{};
  std::snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", ifname_.data());
  if (::ioctl(s, SIOCGIFFLAGS, &ifr) < 0) {
    set_error("SIOCGIFFLAGS", errno);
    ::close(s);
    return Status::NotReady;
  }
  if ((ifr.ifr_flags & IFF_UP) == 0) {
    set_error("open", ENETDOWN);
    ::close(s);
    return Status::NotReady;
  }
  can_err_mask_t err_mask = subscribed_error_mask();
  const int own = options_.receive_own ? 1 : 0;
  const int one = 1;
  if (::setsockopt(s, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) < 0 ||
      ::setsockopt(s, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own) < 0) {
    set_error("setsockopt", errno);
    ::close(s);
    return Status::NotReady;
  }
  // Kernel drop counter in every received message (best effort: old kernels lack it).
  (void)::setsockopt(s, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one);
  // Kernel receive timestamp (CLOCK_REALTIME, ns) in every received message; best effort:
  // without it poll() stamps frames with the poll time.
  (void)::setsockopt(s, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) {
    set_error("bind", errno);
    ::close(s);
    return Status::NotReady;
  }
  fd_ = s;
  last_drop_count_ = 0;  // SO_RXQ_OVFL counts per socket: a re-opened one starts again at 0
  const Status fs = apply_filters();
  if (fs != Status::Ok) {
    close_socket();
    return Status::NotReady;
  }
  state_ = hal::BusState::Ok;
  last_error_[0] = '\0';
  return Status::Ok;
}

Status SocketCanBus::apply_filters() {
  if (fd_ < 0 || !filters_set_) {
    return Status::Ok;  // default: the kernel's "receive everything" filter
  }
  std::array<can_filter, hal::CanBus::kMaxFilters> kf{};
  for (std::size_t i = 0; i < n_filters_; ++i) {
    // RTR frames never pass (the HAL has no remote frames); EFF and SFF both match.
    kf[i].can_id = filters_[i].id & CAN_EFF_MASK;
    kf[i].can_mask = (filters_[i].mask & CAN_EFF_MASK) | CAN_RTR_FLAG;
  }
  const socklen_t len = static_cast<socklen_t>(n_filters_ * sizeof(can_filter));
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, n_filters_ > 0 ? kf.data() : nullptr, len) < 0) {
    set_error("setsockopt(CAN_RAW_FILTER)", errno);
    return Status::InvalidArgument;
  }
  return Status::Ok;
}

Status SocketCanBus::set_filters(const hal::CanFilter* filters, std::size_t n) {
  if (n > hal::CanBus::kMaxFilters || (n > 0 && filters == nullptr)) {
    return Status::InvalidArgument;
  }
  for (std::size_t i = 0; i < n; ++i) {
    filters_[i] = filters[i];
  }
  n_filters_ = n;
  filters_set_ = true;
  return apply_filters();
}

void SocketCanBus::go_down(const char* where, int err) {
  set_error(where, err);
  close_socket();
  if (state_ != hal::BusState::Down) {
    ++stats_.down_events;
  }
  state_ = hal::BusState::Down;
  last_attempt_us_ = monotonic_now_us();
}

void SocketCanBus::maybe_reopen() { service(monotonic_now_us()); }

bool SocketCanBus::interface_up() const {
  if (fd_ < 0) {
    return false;
  }
  ifreq ifr{};
  std::snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", ifname_.data());
  return ::ioctl(fd_, SIOCGIFFLAGS, &ifr) == 0 && (ifr.ifr_flags & IFF_UP) != 0;
}

void SocketCanBus::service(std::int64_t now_us) {
  if (!wanted_open_ || fd_ >= 0) {
    return;
  }
  if (now_us - last_attempt_us_ < options_.reopen_interval_us) {
    return;
  }
  last_attempt_us_ = now_us;
  if (open_socket() == Status::Ok) {
    ++stats_.reopens;
  }
}

Status SocketCanBus::send(const can::Frame& frame) {
  const std::uint32_t max_id = frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK;
  if (frame.id > max_id || frame.len > CAN_MAX_DLEN) {
    ++stats_.tx_invalid;
    return Status::InvalidArgument;
  }
  if (fd_ < 0) {
    maybe_reopen();
    if (fd_ < 0) {
      ++stats_.tx_failed;
      return Status::NotReady;
    }
  }
  can_frame kf{};
  kf.can_id = frame.id | (frame.extended ? CAN_EFF_FLAG : 0U);
  kf.can_dlc = frame.len;
  std::memcpy(kf.data, frame.data.data(), frame.len);
  for (;;) {
    const ssize_t n = ::write(fd_, &kf, sizeof kf);
    if (n == static_cast<ssize_t>(sizeof kf)) {
      ++stats_.tx_frames;
      return Status::Ok;
    }
    const int err = n < 0 ? errno : EIO;
    if (err == EINTR) {
      continue;
    }
    if (err == EAGAIN || err == EWOULDBLOCK || err == ENOBUFS) {
      ++stats_.tx_full;
      return Status::CapacityExceeded;
    }
    ++stats_.tx_failed;
    if (is_down_errno(err)) {
      go_down("send", err);
      return Status::NotReady;
    }
    set_error("send", err);
    return Status::InvalidArgument;
  }
}

bool SocketCanBus::poll(can::Frame& out) {
  if (fd_ < 0) {
    maybe_reopen();
    if (fd_ < 0) {
      return false;
    }
  }
  bool blip_seen = false;
  for (;;) {
    can_frame kf{};
    iovec iov{&kf, sizeof kf};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(std::uint32_t)) + CMSG_SPACE(sizeof(timespec))];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) {
      const int err = errno;
      if (err == EINTR) {
        continue;
      }
      if (err == EAGAIN || err == EWOULDBLOCK) {
        return false;
      }
      if (err == ENETDOWN && !blip_seen && interface_up()) {
        // down and up again since the last poll: the socket is still bound, keep it
        // (and the frames queued since) but count the loss of the bus
        blip_seen = true;
        ++stats_.down_events;
        set_error("recv", err);
        continue;
      }
      go_down("recv", err);  // ENETDOWN after `ip link set down`, ENODEV when deleted
      return false;
    }
    bool have_rx_stamp = false;
    std::int64_t rx_real_ns = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec ts{};
        std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
        rx_real_ns = static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + static_cast<std::int64_t>(ts.tv_nsec);
        have_rx_stamp = true;
      } else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
        stats_.rx_dropped += static_cast<std::uint32_t>(drops - last_drop_count_);
        last_drop_count_ = drops;
      }
    }
    if (n != static_cast<ssize_t>(sizeof kf)) {
      continue;  // not a classic CAN frame (cannot happen without CAN_RAW_FD_FRAMES)
    }
    if ((kf.can_id & CAN_ERR_FLAG) != 0U) {
      ++stats_.error_frames;
      const hal::BusState before = state_;
      state_ = bus_state_after_error_frame(kf.can_id, kf.data, kf.can_dlc, state_);
      if (state_ == hal::BusState::BusOff && before != hal::BusState::BusOff) {
        ++stats_.bus_off_events;
      }
      continue;
    }
    if ((kf.can_id & CAN_RTR_FLAG) != 0U) {
      continue;
    }
    out.extended = (kf.can_id & CAN_EFF_FLAG) != 0U;
    out.id = kf.can_id & (out.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
    out.len = kf.can_dlc > CAN_MAX_DLEN ? std::uint8_t{CAN_MAX_DLEN} : kf.can_dlc;
    out.data = {};
    std::memcpy(out.data.data(), kf.data, out.len);
    // CLOCK_REALTIME -> CLOCK_MONOTONIC: one reading of each clock, the monotonic one
    // taken twice around the real one so the offset is that of their midpoint.
    const std::int64_t mono_before_ns = clock_ns(CLOCK_MONOTONIC);
    const std::int64_t real_now_ns = clock_ns(CLOCK_REALTIME);
    const std::int64_t mono_after_ns = clock_ns(CLOCK_MONOTONIC);
    const std::int64_t mono_mid_ns = mono_before_ns + (mono_after_ns - mono_before_ns) / 2;
    out.timestamp_us = have_rx_stamp
                           ? kernel_rx_to_monotonic_us(rx_real_ns, real_now_ns, mono_mid_ns, last_rx_us_)
                           : (mono_after_ns / 1000 < last_rx_us_ ? last_rx_us_ : mono_after_ns / 1000);
    last_rx_us_ = out.timestamp_us;
    ++stats_.rx_frames;
    return true;
  }
}

}  // namespace platform
}  // namespace ztrack
