// One route upload and its answer on SocketCAN (see route_upload.hpp).
#include "ztrack/route_tool/route_upload.hpp"

#include <poll.h>

#include <cstdio>

#include "ztrack/platform/linux/linux_clock.hpp"
#include "ztrack/platform/linux/socket_can_bus.hpp"
#include "ztrack/route_tool/exit_code.hpp"

namespace ztrack {
namespace route_tool {

namespace {

// Waits up to wait_us for the status socket to become readable.
void wait_readable(int fd, std::int64_t wait_us) {
  if (wait_us <= 0) return;
  pollfd p{fd, POLLIN, 0};
  ::poll(&p, 1, static_cast<int>((wait_us + 999) / 1000));
}

}  // namespace

UploadOutcome upload_and_wait(const std::vector<std::uint8_t>& msg, std::uint16_t route_id, const UploadOptions& o) {
  UploadOutcome u;
  platform::SocketCanBus bus;
  if (bus.open(o.interface.c_str()) != Status::Ok) {
    u.error = std::string("cannot open ") + o.interface + ": " + bus.last_error();
    u.exit_code = kExitTransport;
    return u;
  }
  const hal::CanFilter only_status{kRouteStatusId, 0x7FF};
  bus.set_filters(&only_status, 1);
  AnswerPicker picker(route_id, o.grace_us);
  can::Frame f;
  RouteStatus s;

  // Baseline: the status the ECU repeats now (up to baseline_wait, or the first one).
  const std::int64_t t_listen = platform::monotonic_now_us();
  while (!picker.has_baseline()) {
    const std::int64_t left = t_listen + o.baseline_wait_us - platform::monotonic_now_us();
    if (left <= 0) break;
    wait_readable(bus.fd(), left);
    while (bus.poll(f)) {
      if (decode_route_status(f, s)) picker.before(s);
    }
  }
  if (picker.has_baseline()) {
    u.has_last = true;
    u.last = picker.baseline();
  }

  if (o.send) {
    KernelIsoTpSender tx;
    if (tx.open(o.interface.c_str(), o.isotp) != Status::Ok) {
      u.error = tx.last_error();
      u.exit_code = kExitTransport;
      return u;
    }
    // statuses that arrive during the transfer are still the old message's
    const std::int64_t t0 = platform::monotonic_now_us();
    const Status st = tx.send(msg.data(), msg.size());
    const std::int64_t t1 = platform::monotonic_now_us();
    u.transfer_ms = static_cast<double>(t1 - t0) / 1000.0;
    if (st != Status::Ok) {
      u.error = tx.last_error();
      u.exit_code = kExitTransport;
      return u;
    }
  }
  const std::int64_t t_sent = platform::monotonic_now_us();
  picker.sent(t_sent);
  const std::int64_t deadline = t_sent + o.timeout_us;
  for (;;) {
    while (bus.poll(f)) {
      if (!decode_route_status(f, s)) continue;
      u.has_last = true;
      u.last = s;
      if (picker.is_answer(s)) {
        u.answered = true;
        u.answer = s;
        u.answer_ms = static_cast<double>(s.t_us - t_sent) / 1000.0;
        u.exit_code = exit_for_result(s.result_code);
        return u;
      }
    }
    const std::int64_t now = platform::monotonic_now_us();
    if (now >= deadline) break;
    wait_readable(bus.fd(), deadline - now);
  }
  u.exit_code = kExitNoAnswer;
  u.error = "no ROUTE_STATUS answer for this route within the timeout";
  return u;
}

std::string format_outcome(const UploadOutcome& u, std::uint16_t route_id) {
  char b[400];
  if (u.answered) {
    std::snprintf(b, sizeof b,
                  "result=%s code=%u route_id=%u active_route_id=%u progress_pct=%.1f transfer_ms=%.1f "
                  "answer_ms=%.1f exit=%d",
                  u.answer.result_name(), u.answer.result_code, u.answer.route_id, u.answer.active_route_id,
                  u.answer.progress_pct(), u.transfer_ms, u.answer_ms, u.exit_code);
  } else if (u.has_last) {
    std::snprintf(b, sizeof b,
                  "result=NONE route_id=%u exit=%d error=\"%s\" last_status=%s/%u active_route_id=%u "
                  "progress_pct=%.1f",
                  route_id, u.exit_code, u.error.c_str(), u.last.result_name(), u.last.route_id,
                  u.last.active_route_id, u.last.progress_pct());
  } else {
    std::snprintf(b, sizeof b, "result=NONE route_id=%u exit=%d error=\"%s\" last_status=none", route_id,
                  u.exit_code, u.error.c_str());
  }
  return b;
}

}  // namespace route_tool
}  // namespace ztrack
