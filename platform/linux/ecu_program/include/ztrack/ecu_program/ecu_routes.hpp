// Routes over CAN in the Linux ECU (docs/routes.md): the kernel's CAN_ISOTP socket on
// ROUTE_REQUEST 0x6A0 (the kernel sends the flow control on 0x6A8), the core route channel
// (ecu::RouteNode) with the mbedTLS AES-128-CMAC (key from routes.key_file) and the
// file-backed route counter (routes.counter_file), and the planning thread: a normal-priority
// (SCHED_OTHER) thread that runs RouteNode::plan_pending() when a route is waiting, outside
// the SCHED_FIFO control loop. The control loop calls before_step() and after_step() around
// EcuApp::step (EcuTask); they never verify, plan or write a file.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "ztrack/can/frame.hpp"
#include "ztrack/config/ecu_config.hpp"
#include "ztrack/ecu/route_node.hpp"
#include "ztrack/ecu_program/ecu_stack.hpp"
#include "ztrack/ecu_program/ecu_task.hpp"
#include "ztrack/platform/linux/file_counter_store.hpp"
#include "ztrack/platform/linux/isotp_socket.hpp"
#include "ztrack/platform/linux/mbedtls_cmac_authenticator.hpp"

namespace ztrack {
namespace ecu_program {

using RouteChannel = ecu::RouteNode<double, Trajectory, platform::MbedTlsCmacAuthenticator, platform::FileCounterStore>;

class EcuRoutes final : public StepExtension {
 public:
  static_assert(RouteChannel::kMaxTxPerStep <= StepExtension::kMaxTx, "room for the route channel's frames");

  explicit EcuRoutes(const std::string& counter_file) : store_(counter_file) {}
  EcuRoutes(const EcuRoutes&) = delete;
  EcuRoutes& operator=(const EcuRoutes&) = delete;
  ~EcuRoutes() override { stop(); }

  /// Loads the key (a missing or refused key file is a warning: every route is then
  /// SECURITY_UNAVAILABLE), configures the route channel over the start-up trajectory (may be
  /// null) and opens the CAN_ISOTP socket on iface; false with a message if the channel or the
  /// socket cannot be set up. `warning` collects the fail-closed conditions (key, counter).
  bool open(const config::EcuProgramConfig& c, const Trajectory* start_up, const std::string& iface,
            std::string& error, std::string& warning);
  /// Starts the planning thread (call before the loop raises its own priority).
  void start();
  /// Stops and joins the planning thread (idempotent).
  void stop();

  /// Control loop, before EcuApp::step: the swap of a finished planning at this step boundary,
  /// then the messages the socket holds (each submitted, or TRANSPORT_ERROR). O(messages).
  void before_step(Ecu& ecu, std::int64_t now_us) override;
  /// Control loop, after EcuApp::step: the route channel's snapshot, its ROUTE_STATUS frames into
  /// tx[0..cap) (returned count), and a wake-up of the planning thread if a route waits.
  std::size_t after_step(const Ecu& ecu, std::int64_t now_us, can::Frame* tx, std::size_t cap) override;

  /// The route channel (statistics, active route).
  const RouteChannel& channel() const { return *node_; }
  /// One line: messages, accepted, rejected, transport errors, approaches, planning times.
  void print_summary(std::FILE* out) const;

 private:
  void run();

  platform::MbedTlsCmacAuthenticator auth_;
  platform::FileCounterStore store_;
  std::unique_ptr<RouteChannel> node_ = std::make_unique<RouteChannel>();
  platform::IsoTpSocket sock_;
  std::unique_ptr<std::uint8_t[]> buf_ = std::make_unique<std::uint8_t[]>(kBufBytes);
  static constexpr std::size_t kBufBytes = 4096;
  std::thread thread_;
  std::mutex m_;
  std::condition_variable cv_;
  bool stop_{false};
  std::atomic<long long> plans_{0};
  std::atomic<long long> plan_last_ns_{0};
  std::atomic<long long> plan_max_ns_{0};
};

}  // namespace ecu_program
}  // namespace ztrack
