// ztrack-fault-relay: the bus between the ECU (on one vcan interface) and the simulated
// vehicle (on another), forwarding every frame both ways and injecting ONE fault, for the
// fault-injection matrix (tests/vcan/fault_matrix.sh, docs/fault-injection.md). Test tool,
// runs inside the VM; Linux only (raw CAN sockets, ppoll, ioctl).
//
//   ztrack-fault-relay --ecu-if vcan0 --vehicle-if vcan1 --fault SPEC [--at S] [--for S]
//                      [--seed N] [--ecu-pid PID] [--vehicle-pid PID] [--ids ID,ID...] [--from-start]
//
// The fault starts --at seconds after the first CONTROLLER_STATUS reporting TRACKING
// (engagement), or after the relay's start with --from-start, and lasts --for seconds (0:
// until the relay ends, on SIGTERM). --ids (hex) limits the frame faults to those ids, the
// others pass untouched (the route tests: loss=0.02 --ids 6A0,6A8 on the ISO-TP frames of the
// upload path, tests/vcan/route_vm.sh). SPEC:
//   none            forward only
//   loss=P          drop each frame of every stream, both directions, with probability P
//   delay=MS        delay each frame by MS ms; delay=A-B by a uniform random A..B ms (jitter; order kept per id)
//   duplicate       forward each frame twice
//   reorder         swap consecutive frames of each id (a held frame is released after 15 ms)
//   crc=ID          flip the CRC byte of every frame of ID (hex)
//   freeze=ID       freeze the alive counter of ID at its value at onset (CRC recomputed)
//   babble=ID       a babbling node: frames of ID back to back at the bit rate of a 500 kbit/s bus
//                   (one per 250 us) on both interfaces; the saturated bus lets no frame of a
//                   lower priority (higher id) through meanwhile
//   jump=DX         add DX metres to POSE_X (CRC recomputed): a jump of the localisation
//   locinvalid      POSE_VALID = 0 in POSE_HEADING (CRC recomputed)
//   busdown         set the ECU's interface down for --for seconds, then up
//   busoff          error frame CAN_ERR_BUSOFF on the ECU's interface; CAN_ERR_RESTARTED after --for
//   killvehicle     SIGKILL to --vehicle-pid
//   stopecu         SIGSTOP to --ecu-pid, SIGCONT after --for seconds (CPU starvation)
// stdout: "relay: engaged_us=T", "relay: fault_start_us=T", "relay: fault_end_us=T" (CLOCK_MONOTONIC
// microseconds, the HAL clock of both programs) and the counters at exit.
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "ztrack/can/frame.hpp"
#include "ztrack/can/messages.hpp"
#include "ztrack/can/signal.hpp"

namespace {

using ztrack::can::Frame;
using PoseXy = ztrack::can::gen::PoseXy<double>;
using PoseHeading = ztrack::can::gen::PoseHeading<double>;
using ControllerStatus = ztrack::can::gen::ControllerStatus<double>;

volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

std::int64_t now_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

enum class Kind { None, Loss, Delay, Duplicate, Reorder, Crc, Freeze, Babble, Jump, LocInvalid, BusDown, BusOff,
                  KillVehicle, StopEcu };

struct Spec {
  Kind kind{Kind::None};
  double p{0.0};
  double ms{0.0};
  double ms_min{0.0};
  std::uint32_t id{0};
  double dx_m{0.0};
};

bool parse_spec(const std::string& s, Spec& out) {
  const auto eq = s.find('=');
  const std::string name = s.substr(0, eq);
  const std::string arg = eq == std::string::npos ? "" : s.substr(eq + 1);
  const auto num = [&](double& v) {
    char* end = nullptr;
    v = std::strtod(arg.c_str(), &end);
    return !arg.empty() && end != nullptr && *end == '\0' && std::isfinite(v);
  };
  const auto hex = [&](std::uint32_t& v) {
    char* end = nullptr;
    const unsigned long x = std::strtoul(arg.c_str(), &end, 16);
    v = static_cast<std::uint32_t>(x);
    return !arg.empty() && end != nullptr && *end == '\0' && x <= 0x7FFUL;
  };
  if (name == "none") out.kind = Kind::None;
  else if (name == "loss") { out.kind = Kind::Loss; return num(out.p) && out.p >= 0 && out.p <= 1; }
  else if (name == "delay") {
    out.kind = Kind::Delay;
    const auto dash = arg.find('-');
    if (dash != std::string::npos) {
      char* end = nullptr;
      out.ms_min = std::strtod(arg.substr(0, dash).c_str(), &end);
      if (end == nullptr || *end != '\0') return false;
      const std::string hi = arg.substr(dash + 1);
      out.ms = std::strtod(hi.c_str(), &end);
      return !hi.empty() && *end == '\0' && out.ms_min >= 0 && out.ms >= out.ms_min && out.ms <= 1000;
    }
    out.ms_min = -1;  // constant
    return num(out.ms) && out.ms >= 0 && out.ms <= 1000;
  }
  else if (name == "duplicate") out.kind = Kind::Duplicate;
  else if (name == "reorder") out.kind = Kind::Reorder;
  else if (name == "crc") { out.kind = Kind::Crc; return hex(out.id); }
  else if (name == "freeze") { out.kind = Kind::Freeze; return hex(out.id); }
  else if (name == "babble") { out.kind = Kind::Babble; return hex(out.id); }
  else if (name == "jump") { out.kind = Kind::Jump; return num(out.dx_m) && std::fabs(out.dx_m) < 100; }
  else if (name == "locinvalid") out.kind = Kind::LocInvalid;
  else if (name == "busdown") out.kind = Kind::BusDown;
  else if (name == "busoff") out.kind = Kind::BusOff;
  else if (name == "killvehicle") out.kind = Kind::KillVehicle;
  else if (name == "stopecu") out.kind = Kind::StopEcu;
  else return false;
  return arg.empty();
}

int open_can(const char* ifname, bool errors) {
  const int s = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK, CAN_RAW);
  if (s < 0) return -1;
  if (errors) {
    const can_err_mask_t m = CAN_ERR_MASK;
    setsockopt(s, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &m, sizeof m);
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex(ifname));
  if (addr.can_ifindex == 0 || bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) {
    close(s);
    return -1;
  }
  return s;
}

bool set_if_up(const char* ifname, bool up) {
  const int s = socket(AF_INET, SOCK_DGRAM, 0);
  if (s < 0) return false;
  ifreq ifr{};
  std::snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", ifname);
  bool ok = ioctl(s, SIOCGIFFLAGS, &ifr) == 0;
  if (ok) {
    if (up) ifr.ifr_flags = static_cast<short>(ifr.ifr_flags | IFF_UP);
    else ifr.ifr_flags = static_cast<short>(ifr.ifr_flags & ~IFF_UP);
    ok = ioctl(s, SIOCSIFFLAGS, &ifr) == 0;
  }
  close(s);
  return ok;
}

Frame from_can(const can_frame& c) {
  Frame f;
  f.extended = (c.can_id & CAN_EFF_FLAG) != 0;
  f.id = c.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  f.len = c.can_dlc <= 8 ? c.can_dlc : 8;
  for (std::size_t i = 0; i < f.len; ++i) f.data[i] = c.data[i];
  return f;
}

struct Counters {
  unsigned long long forwarded{0}, dropped{0}, duplicated{0}, reordered{0}, modified{0}, babbled{0}, blocked{0},
      write_errors{0}, error_frames{0}, selected{0};
};

class Relay {
 public:
  Relay(int ecu_fd, int veh_fd, const Spec& spec, std::uint32_t seed) : fd_{ecu_fd, veh_fd}, spec_(spec), rng_(seed) {}

  bool active() const { return active_; }
  void set_active(bool a, std::int64_t t) {
    active_ = a;
    if (!a) release_held(t);
  }
  const Counters& counters() const { return c_; }

  /// A frame read from side `from` (0 ECU, 1 vehicle) at time t: forwarded to the other side.
  void on_frame(int from, const can_frame& raw, std::int64_t t) {
    const int to = 1 - from;
    if (from == 0 && (raw.can_id & CAN_ERR_FLAG) == 0) note_status(raw, t);
    if ((raw.can_id & CAN_ERR_FLAG) != 0) {
      ++c_.error_frames;  // never forwarded: each side has its own controller
      return;
    }
    if (!active_ || !selected(raw)) {
      write(to, raw);
      return;
    }
    ++c_.selected;
    can_frame f = raw;
    const Frame zf = from_can(raw);
    switch (spec_.kind) {
      case Kind::Loss:
        if (uni_(rng_) < spec_.p) {
          ++c_.dropped;
          return;
        }
        break;
      case Kind::Delay: {
        const double d_ms = spec_.ms_min < 0 ? spec_.ms : spec_.ms_min + uni_(rng_) * (spec_.ms - spec_.ms_min);
        std::int64_t at = t + static_cast<std::int64_t>(d_ms * 1000.0);
        auto& last = last_release_[(static_cast<std::uint64_t>(to) << 32) | zf.id];
        if (at < last) at = last;  // order kept per id
        last = at;
        delayed_.emplace(std::make_pair(at, seq_++), Pending{to, f});
        return;
      }
      case Kind::Duplicate:
        write(to, f);
        ++c_.duplicated;
        break;
      case Kind::Reorder: {
        const std::uint64_t key = (static_cast<std::uint64_t>(to) << 32) | zf.id;
        auto it = held_.find(key);
        if (it == held_.end()) {
          held_.emplace(key, Held{t, f});
          return;
        }
        write(to, f);  // the later frame first
        write(to, it->second.f);
        held_.erase(it);
        ++c_.reordered;
        return;
      }
      case Kind::Crc:
        if (zf.id == spec_.id && f.can_dlc >= 1) {
          f.data[0] = static_cast<std::uint8_t>(f.data[0] ^ 0xA5U);
          ++c_.modified;
        }
        break;
      case Kind::Freeze:
        if (zf.id == spec_.id && f.can_dlc == 8) {
          if (frozen_ < 0) frozen_ = ztrack::can::alive_counter(zf);
          reseal(f, static_cast<std::uint8_t>(frozen_), [](Frame&) {});
        }
        break;
      case Kind::Babble:
        if (zf.id > spec_.id) {
          ++c_.blocked;  // lost arbitration on a saturated bus
          return;
        }
        break;
      case Kind::Jump:
        if (zf.id == PoseXy::kMsg.id && f.can_dlc == 8) {
          const double dx = spec_.dx_m;
          reseal(f, ztrack::can::alive_counter(zf), [dx](Frame& g) {
            const std::int64_t raw_x = ztrack::can::get_raw(PoseXy::kPoseX, g.data);
            ztrack::can::put_raw(PoseXy::kPoseX, raw_x + static_cast<std::int64_t>(std::llround(dx / 0.001)), g.data);
          });
        }
        break;
      case Kind::LocInvalid:
        if (zf.id == PoseHeading::kMsg.id && f.can_dlc == 8) {
          reseal(f, ztrack::can::alive_counter(zf),
                 [](Frame& g) { ztrack::can::put_raw(PoseHeading::kPoseValid, 0, g.data); });
        }
        break;
      default:
        break;
    }
    write(to, f);
  }

  /// Time-driven work at t: delayed frames due, held frames too old, babble frames.
  void tick(std::int64_t t) {
    while (!delayed_.empty() && delayed_.begin()->first.first <= t) {
      write(delayed_.begin()->second.to, delayed_.begin()->second.f);
      delayed_.erase(delayed_.begin());
    }
    for (auto it = held_.begin(); it != held_.end();) {
      if (t - it->second.t_us >= 15000) {
        write(static_cast<int>(it->first >> 32), it->second.f);
        it = held_.erase(it);
      } else {
        ++it;
      }
    }
    if (active_ && spec_.kind == Kind::Babble) {
      if (next_babble_us_ == 0) next_babble_us_ = t;
      while (next_babble_us_ <= t) {
        can_frame b{};
        b.can_id = spec_.id;
        b.can_dlc = 8;
        std::memset(b.data, 0xFF, 8);
        write(0, b);
        write(1, b);
        ++c_.babbled;
        next_babble_us_ += 250;
      }
    }
  }

  /// The next time tick() has work (INT64_MAX: none).
  std::int64_t next_event_us() const {
    std::int64_t n = INT64_MAX;
    if (!delayed_.empty()) n = delayed_.begin()->first.first;
    for (const auto& h : held_) n = std::min(n, h.second.t_us + 15000);
    if (active_ && spec_.kind == Kind::Babble) n = std::min(n, next_babble_us_);
    return n;
  }

  std::int64_t engaged_us() const { return engaged_us_; }
  /// Limits the frame faults to these ids (none given: every frame).
  void select_ids(const std::vector<std::uint32_t>& ids) { ids_ = ids; }

  void write(int side, const can_frame& f) {
    if (::write(fd_[side], &f, sizeof f) != static_cast<ssize_t>(sizeof f)) {
      ++c_.write_errors;
    } else {
      ++c_.forwarded;
    }
  }

 private:
  struct Pending {
    int to;
    can_frame f;
  };
  struct Held {
    std::int64_t t_us;
    can_frame f;
  };

  template <class Edit>
  void reseal(can_frame& f, std::uint8_t counter, Edit edit) {
    Frame g = from_can(f);
    edit(g);
    ztrack::can::seal(g, counter);
    for (std::size_t i = 0; i < 8; ++i) f.data[i] = g.data[i];
    ++c_.modified;
  }

  bool selected(const can_frame& raw) const {
    if (ids_.empty()) return true;
    const std::uint32_t id = raw.can_id & CAN_SFF_MASK;
    return (raw.can_id & CAN_EFF_FLAG) == 0 && std::find(ids_.begin(), ids_.end(), id) != ids_.end();
  }

  void note_status(const can_frame& raw, std::int64_t t) {
    const Frame f = from_can(raw);
    if (engaged_us_ >= 0 || f.id != ControllerStatus::kMsg.id || f.len != 8) return;
    if (ztrack::can::get_raw(ControllerStatus::kSupervisorState, f.data) == 2) engaged_us_ = t;
  }

  void release_held(std::int64_t t) {
    (void)t;
    for (auto& h : held_) write(static_cast<int>(h.first >> 32), h.second.f);
    held_.clear();
  }

  int fd_[2];
  Spec spec_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uni_{0.0, 1.0};
  std::map<std::pair<std::int64_t, std::uint64_t>, Pending> delayed_;
  std::map<std::uint64_t, std::int64_t> last_release_;
  std::map<std::uint64_t, Held> held_;
  std::uint64_t seq_{0};
  int frozen_{-1};
  bool active_{false};
  std::int64_t next_babble_us_{0};
  std::int64_t engaged_us_{-1};
  std::vector<std::uint32_t> ids_;
  Counters c_{};
};

void error_frame(int fd, canid_t cls) {
  can_frame f{};
  f.can_id = CAN_ERR_FLAG | cls;
  f.can_dlc = CAN_ERR_DLC;
  if (::write(fd, &f, sizeof f) != static_cast<ssize_t>(sizeof f)) std::perror("relay: error frame");
}

int usage(const char* msg) {
  std::fprintf(stderr, "ztrack-fault-relay: %s\nusage: ztrack-fault-relay --ecu-if IF --vehicle-if IF --fault SPEC "
               "[--at S] [--for S] [--seed N] [--ecu-pid PID] [--vehicle-pid PID] [--ids ID,ID...] [--from-start]\n", msg);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string ecu_if = "vcan0", veh_if = "vcan1", fault = "none";
  double at_s = 2.0, for_s = 0.0;
  unsigned long seed = 1;
  long ecu_pid = 0, veh_pid = 0;
  bool from_start = false;
  std::vector<std::uint32_t> ids;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--from-start") {
      from_start = true;
      continue;
    }
    if (i + 1 >= argc) return usage(("missing value of " + a).c_str());
    const char* v = argv[++i];
    if (a == "--ecu-if") ecu_if = v;
    else if (a == "--vehicle-if") veh_if = v;
    else if (a == "--fault") fault = v;
    else if (a == "--at") at_s = std::atof(v);
    else if (a == "--for") for_s = std::atof(v);
    else if (a == "--seed") seed = std::strtoul(v, nullptr, 10);
    else if (a == "--ecu-pid") ecu_pid = std::atol(v);
    else if (a == "--vehicle-pid") veh_pid = std::atol(v);
    else if (a == "--ids") {
      for (const char* p = v; *p != '\0';) {
        char* end = nullptr;
        const unsigned long id = std::strtoul(p, &end, 16);
        if (end == p || id > 0x7FFUL || (*end != ',' && *end != '\0')) return usage("bad --ids (hex ids, comma-separated)");
        ids.push_back(static_cast<std::uint32_t>(id));
        p = *end == ',' ? end + 1 : end;
      }
    }
    else return usage(("unknown argument " + a).c_str());
  }
  Spec spec;
  if (!parse_spec(fault, spec)) return usage(("bad --fault " + fault).c_str());
  const int ecu_fd = open_can(ecu_if.c_str(), true);
  const int veh_fd = open_can(veh_if.c_str(), true);
  if (ecu_fd < 0 || veh_fd < 0) {
    std::fprintf(stderr, "ztrack-fault-relay: cannot open %s / %s: %s\n", ecu_if.c_str(), veh_if.c_str(),
                 std::strerror(errno));
    return 1;
  }
  struct sigaction sa{};
  sa.sa_handler = on_signal;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);

  Relay relay(ecu_fd, veh_fd, spec, static_cast<std::uint32_t>(seed));
  relay.select_ids(ids);
  std::int64_t start_us = from_start ? now_us() + static_cast<std::int64_t>(at_s * 1e6) : -1, end_us = -1;
  bool started = false, ended = false;
  while (g_stop == 0) {
    const std::int64_t t = now_us();
    if (!started && relay.engaged_us() >= 0 && start_us < 0) {
      start_us = relay.engaged_us() + static_cast<std::int64_t>(at_s * 1e6);
      std::printf("relay: engaged_us=%lld\n", static_cast<long long>(relay.engaged_us()));
    }
    if (!started && start_us >= 0 && t >= start_us) {
      started = true;
      std::printf("relay: fault_start_us=%lld fault=%s\n", static_cast<long long>(t), fault.c_str());
      relay.set_active(true, t);
      switch (spec.kind) {
        case Kind::BusDown: set_if_up(ecu_if.c_str(), false); break;
        case Kind::BusOff: error_frame(ecu_fd, CAN_ERR_BUSOFF); break;
        case Kind::KillVehicle: if (veh_pid > 0) kill(static_cast<pid_t>(veh_pid), SIGKILL); break;
        case Kind::StopEcu: if (ecu_pid > 0) kill(static_cast<pid_t>(ecu_pid), SIGSTOP); break;
        default: break;
      }
      if (for_s > 0) end_us = t + static_cast<std::int64_t>(for_s * 1e6);
    }
    if (started && !ended && end_us >= 0 && t >= end_us) {
      ended = true;
      relay.set_active(false, t);
      switch (spec.kind) {
        case Kind::BusDown: set_if_up(ecu_if.c_str(), true); break;
        case Kind::BusOff: error_frame(ecu_fd, CAN_ERR_RESTARTED); break;
        case Kind::StopEcu: if (ecu_pid > 0) kill(static_cast<pid_t>(ecu_pid), SIGCONT); break;
        default: break;
      }
      std::printf("relay: fault_end_us=%lld\n", static_cast<long long>(t));
    }
    relay.tick(t);
    std::int64_t next = relay.next_event_us();
    if (!started && start_us >= 0) next = std::min(next, start_us);
    if (started && !ended && end_us >= 0) next = std::min(next, end_us);
    std::int64_t wait_us = next == INT64_MAX ? 100000 : next - now_us();
    if (wait_us < 0) wait_us = 0;
    if (wait_us > 100000) wait_us = 100000;
    pollfd p[2] = {{ecu_fd, POLLIN, 0}, {veh_fd, POLLIN, 0}};
    const timespec ts{static_cast<time_t>(wait_us / 1000000), static_cast<long>((wait_us % 1000000) * 1000)};
    if (ppoll(p, 2, &ts, nullptr) < 0) continue;
    for (int side = 0; side < 2; ++side) {
      if ((p[side].revents & (POLLIN | POLLERR)) == 0) continue;
      can_frame f{};
      for (int k = 0; k < 64; ++k) {
        const ssize_t n = read(p[side].fd, &f, sizeof f);
        if (n != static_cast<ssize_t>(sizeof f)) break;  // EAGAIN, ENETDOWN while down: next round
        relay.on_frame(side, f, now_us());
      }
    }
  }
  if (spec.kind == Kind::StopEcu && started && !ended && ecu_pid > 0) kill(static_cast<pid_t>(ecu_pid), SIGCONT);
  if (spec.kind == Kind::BusDown && started && !ended) set_if_up(ecu_if.c_str(), true);
  const Counters& c = relay.counters();
  std::printf("relay: counters forwarded=%llu dropped=%llu duplicated=%llu reordered=%llu modified=%llu "
              "babbled=%llu blocked=%llu write_errors=%llu error_frames=%llu selected=%llu\n",
              c.forwarded, c.dropped, c.duplicated, c.reordered, c.modified, c.babbled, c.blocked, c.write_errors,
              c.error_frames, c.selected);
  close(ecu_fd);
  close(veh_fd);
  return 0;
}
