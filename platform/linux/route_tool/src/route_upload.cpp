// One route upload and its answer on SocketCAN (see route_upload.hpp).
#include "ztrack/route_tool/route_upload.hpp"

#include <poll.h>

#include <cstdio>
#include <memory>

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

bool UploadSession::open(const UploadOptions& o, std::string& error) {
  o_ = o;
  bus_ = std::make_unique<platform::SocketCanBus>();
  if (bus_->open(o.interface.c_str()) != Status::Ok) {
    error = std::string("cannot open ") + o.interface + ": " + bus_->last_error();
    bus_.reset();
    return false;
  }
  const hal::CanFilter only_status{kRouteStatusId, 0x7FF};
  bus_->set_filters(&only_status, 1);
  if (o.send) {
    tx_ = std::make_unique<KernelIsoTpSender>();
    if (tx_->open(o.interface.c_str(), o.isotp) != Status::Ok) {
      error = tx_->last_error();
      tx_.reset();
      bus_.reset();
      return false;
    }
  }
  return true;
}

UploadSession::~UploadSession() = default;
UploadSession::UploadSession() = default;

void UploadSession::drain() {
  can::Frame f;
  RouteStatus s;
  while (bus_->poll(f)) {
    if (decode_route_status(f, s)) {
      has_last_ = true;
      last_ = s;
    }
  }
}

void UploadSession::drain_until_differs(const AnswerPicker& picker, UploadOutcome& u) {
  can::Frame f;
  RouteStatus s;
  while (bus_->poll(f)) {
    if (!decode_route_status(f, s)) continue;
    has_last_ = true;
    last_ = s;
    const bool differs = !picker.has_baseline() || s.result_code != picker.baseline().result_code ||
                         s.route_id != picker.baseline().route_id ||
                         s.active_route_id != picker.baseline().active_route_id;
    if (differs && !u.has_after_failure) {
      u.has_after_failure = true;
      u.after_failure = s;
    }
  }
}

UploadOutcome UploadSession::upload(const std::vector<std::uint8_t>& msg, std::uint16_t route_id) {
  UploadOutcome u;
  if (!bus_) {
    u.error = "session not open";
    u.exit_code = kExitTransport;
    return u;
  }
  // Baseline: the status the ECU repeats now: the last one this session saw, or (first upload)
  // the first one within baseline_wait.
  drain();
  const std::int64_t t_listen = platform::monotonic_now_us();
  while (!has_last_) {
    const std::int64_t left = t_listen + o_.baseline_wait_us - platform::monotonic_now_us();
    if (left <= 0) break;
    wait_readable(bus_->fd(), left);
    drain();
  }
  AnswerPicker picker(route_id, o_.grace_us);
  if (has_last_) {
    picker.before(last_);
    u.has_last = true;
    u.last = last_;
  }
  if (o_.send) {
    // statuses that arrive during the transfer are still the old message's
    const std::int64_t t0 = platform::monotonic_now_us();
    const Status st = tx_->send(msg.data(), msg.size());
    const std::int64_t t1 = platform::monotonic_now_us();
    u.transfer_ms = static_cast<double>(t1 - t0) / 1000.0;
    if (st != Status::Ok) {
      u.error = tx_->last_error();
      u.exit_code = kExitTransport;
      // The receiver may still hold the first frame: its N_Cr runs out about when our N_Bs did
      // (both 1 s). Wait for its answer (a status that differs from the baseline) so that it
      // is not taken for the next upload's.
      const std::int64_t until = platform::monotonic_now_us() + o_.failed_settle_us;
      for (;;) {
        drain_until_differs(picker, u);
        const std::int64_t now = platform::monotonic_now_us();
        if (u.has_after_failure || now >= until) break;
        wait_readable(bus_->fd(), until - now);
      }
      return u;
    }
  }
  const std::int64_t t_sent = platform::monotonic_now_us();
  picker.sent(t_sent);
  const std::int64_t deadline = t_sent + o_.timeout_us;
  can::Frame f;
  RouteStatus s;
  for (;;) {
    while (bus_->poll(f)) {
      if (!decode_route_status(f, s)) continue;
      has_last_ = true;
      last_ = s;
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
    wait_readable(bus_->fd(), deadline - now);
  }
  u.exit_code = kExitNoAnswer;
  u.error = "no ROUTE_STATUS answer for this route within the timeout";
  return u;
}

UploadOutcome upload_and_wait(const std::vector<std::uint8_t>& msg, std::uint16_t route_id, const UploadOptions& o) {
  UploadSession session;
  std::string error;
  if (!session.open(o, error)) {
    UploadOutcome u;
    u.error = error;
    u.exit_code = kExitTransport;
    return u;
  }
  return session.upload(msg, route_id);
}

std::string format_outcome(const UploadOutcome& u, std::uint16_t route_id) {
  char b[400];
  if (u.answered) {
    std::snprintf(b, sizeof b,
                  "result=%s code=%u route_id=%u active_route_id=%u progress_pct=%.1f transfer_ms=%.1f "
                  "answer_ms=%.1f exit=%d",
                  u.answer.result_name(), u.answer.result_code, u.answer.route_id, u.answer.active_route_id,
                  u.answer.progress_pct(), u.transfer_ms, u.answer_ms, u.exit_code);
  } else if (u.has_after_failure) {
    std::snprintf(b, sizeof b,
                  "result=NONE route_id=%u exit=%d error=\"%s\" ecu_answer=%s/%u active_route_id=%u progress_pct=%.1f",
                  route_id, u.exit_code, u.error.c_str(), u.after_failure.result_name(), u.after_failure.route_id,
                  u.after_failure.active_route_id, u.after_failure.progress_pct());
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
