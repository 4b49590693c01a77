// Routes over CAN in the Linux ECU (see ecu_routes.hpp).
#include "ztrack/ecu_program/ecu_routes.hpp"

#include <time.h>

#include <chrono>

namespace ztrack {
namespace ecu_program {

namespace {

long long monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

}  // namespace

bool EcuRoutes::open(const config::EcuProgramConfig& c, const Trajectory* start_up, const std::string& iface,
                     std::string& error, std::string& warning) {
  const config::RoutesConfig& q = c.routes;
  if (auth_.load_key_file(0, q.key_file) != Status::Ok) {
    warning += "routes.key_file " + q.key_file + " refused (" + auth_.last_error() +
               "): every route is SECURITY_UNAVAILABLE; ";
  }
  ecu::RouteNodeConfig<double> nc;
  nc.plan = q.plan;
  nc.isotp.block_size = q.block_size;
  nc.isotp.stmin_us = q.stmin_us;
  if (node_->configure(nc, auth_, store_) != Status::Ok) {
    error = "routes: parameters refused by the route channel";
    return false;
  }
  if (!node_->security_available()) {
    std::uint64_t v = 0;
    (void)store_.load(v);
    warning += "routes.counter_file " + q.counter_file + " unreadable (" + store_.last_error() +
               "): every route is SECURITY_UNAVAILABLE until it is provisioned; ";
  }
  node_->adopt(start_up);
  const Status st = sock_.open(iface.c_str(), ecu::kRouteRequestId, ecu::kRouteFlowControlId, q.block_size, q.stmin_us);
  if (st != Status::Ok) {
    error = std::string("routes: cannot open the ISO-TP channel on ") + iface + ": " + sock_.last_error();
    return false;
  }
  return true;
}

void EcuRoutes::start() {
  if (thread_.joinable()) return;
  stop_ = false;
  thread_ = std::thread([this] { run(); });
}

void EcuRoutes::stop() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lk(m_);
    stop_ = true;
  }
  cv_.notify_one();
  thread_.join();
}

void EcuRoutes::run() {
  std::unique_lock<std::mutex> lk(m_);
  while (!stop_) {
    // Woken by after_step() when a route waits; the timeout only bounds a lost wake-up.
    cv_.wait_for(lk, std::chrono::milliseconds(20), [this] { return stop_ || node_->work_pending(); });
    if (stop_) break;
    lk.unlock();
    const long long t0 = monotonic_ns();
    if (node_->plan_pending()) {
      const long long dt = monotonic_ns() - t0;
      plan_last_ns_.store(dt);
      if (dt > plan_max_ns_.load()) plan_max_ns_.store(dt);
      plans_.fetch_add(1);
    }
    lk.lock();
  }
}

void EcuRoutes::before_step(Ecu& ecu, std::int64_t now_us) {
  node_->begin_step(ecu, now_us);
  for (int k = 0; k < 4; ++k) {  // at most a few messages per period (a flood changes nothing but costs)
    std::size_t n = 0;
    const Status st = sock_.receive(buf_.get(), kBufBytes, n);
    if (st == Status::NotReady) break;
    if (st == Status::Ok) {
      node_->submit(buf_.get(), n, now_us);
    } else {
      node_->report_transport_error();
    }
  }
}

std::size_t EcuRoutes::after_step(const Ecu& ecu, std::int64_t now_us, can::Frame* tx, std::size_t cap) {
  node_->end_step(ecu, now_us);
  const std::size_t n = node_->transmit(now_us, tx, cap);
  if (node_->work_pending()) cv_.notify_one();
  return n;
}

void EcuRoutes::print_summary(std::FILE* out) const {
  const ecu::RouteNodeStatistics& s = node_->statistics();
  std::fprintf(out,
               "routes: %u messages, %u accepted, %u rejected (%u transport errors), %u approaches, active route %u; "
               "%lld plannings, last %.1f us, max %.1f us\n",
               s.messages, s.accepted, s.rejected, s.transport_errors, s.approaches,
               static_cast<unsigned>(node_->active_route_id()), plans_.load(),
               static_cast<double>(plan_last_ns_.load()) * 1e-3, static_cast<double>(plan_max_ns_.load()) * 1e-3);
}

}  // namespace ecu_program
}  // namespace ztrack
