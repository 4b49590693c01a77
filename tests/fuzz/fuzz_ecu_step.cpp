// libFuzzer target: the ECU step (ecu::HostEcuApp = EcuApp over app::TrackingController on the
// paper's route, config/ecu/paper.json) fed an arbitrary sequence of steps: step times, received
// frames (any id, length, stamp and payload; optionally sealed with a correct CRC and the next
// alive counter, or synthesised from the reference so the tracker really runs), and the
// platform's inputs (bus-off, local stop, service reset, overrun count).
//
// Properties checked after EVERY step (docs/protocol.md), independently of the code under test:
//  * every sent frame: an ECU id in the documented order, length 8, CRC-8/SAE-J1850 over
//    (id low, id high, data 1..7) recomputed here bit by bit, alive counter = previous + 1 mod 16;
//    every signal of the message (kSignals of the generated tables) inside its DBC raw and
//    physical [min, max], finite; active commands inside the configured actuator limits,
//    the steering slew within the rate limit; no actuator request in INIT or READY; the
//    status frame's state equals the supervisor's; no codec saturation;
//  * never TRACKING with a stale input: the newest CRC-valid frame of POSE_XY, POSE_HEADING,
//    VEHICLE_STATE (50 ms) and ENGAGE_REQUEST (100 ms) at its documented receive time (a
//    superset of the accepted frames) is within its timeout; no TRACKING while bus-off or a
//    local stop is requested; entering TRACKING needs a CRC-valid ENGAGE within 100 ms;
//  * supervisor transitions only along the documented edges (kEdges below).
//
// Input format: 8 header bytes, then steps (see Reader uses in LLVMFuzzerTestOneInput).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "fuzz_support.hpp"
#include "ztrack/app/tracking_controller_instances.hpp"
#include "ztrack/can/messages.hpp"
#include "ztrack/config/ecu_config.hpp"
#include "ztrack/config/route.hpp"
#include "ztrack/ecu/ecu_app_instances.hpp"

namespace zc = ztrack::can;
namespace g = ztrack::can::gen;
using ztrack::Status;
using ztrack::ecu::Reason;
using ztrack::ecu::SupervisorState;
using ztrack_fuzz::Reader;

namespace {

using Ecu = ztrack::ecu::HostEcuApp<double>;
using Controller = ztrack::app::HostTrackingController<double>;
using Trajectory = ztrack::app::HostTrajectory<double>;

/// The documented supervisor edges (docs/protocol.md, "Supervisor"), self-loops included.
struct Edge {
  SupervisorState from, to;
};
constexpr Edge kEdges[] = {
    {SupervisorState::Init, SupervisorState::Init},         {SupervisorState::Ready, SupervisorState::Ready},
    {SupervisorState::Tracking, SupervisorState::Tracking}, {SupervisorState::SafeStop, SupervisorState::SafeStop},
    {SupervisorState::Fault, SupervisorState::Fault},       {SupervisorState::Init, SupervisorState::Ready},
    {SupervisorState::Ready, SupervisorState::Init},        {SupervisorState::Ready, SupervisorState::Tracking},
    {SupervisorState::Tracking, SupervisorState::SafeStop}, {SupervisorState::SafeStop, SupervisorState::Init},
    {SupervisorState::SafeStop, SupervisorState::Fault},    {SupervisorState::Init, SupervisorState::Fault},
    {SupervisorState::Ready, SupervisorState::Fault},
};

bool edge_allowed(SupervisorState a, SupervisorState b, Reason r) {
  for (const Edge& e : kEdges) {
    if (e.from == a && e.to == b) return true;
  }
  // READY -> TRACKING -> SAFE_STOP within one step: the controller refused to start, or its first
  // output was judged unusable (EcuApp trips the supervisor after its step).
  if (a == SupervisorState::Ready && b == SupervisorState::SafeStop &&
      (r == Reason::TrackerError || r == Reason::CommandNotFinite)) {
    return true;
  }
  // TRACKING -> SAFE_STOP -> FAULT within one step: a step gap or a pose jump ends TRACKING before
  // the supervisor's step (EcuApp::supervise), which then finds the vehicle at standstill.
  return a == SupervisorState::Tracking && b == SupervisorState::Fault &&
         (r == Reason::StepDeadlineMissed || r == Reason::PoseJump);
}

/// The route, the ECU configuration and its limits: built once from config/ecu/paper.json.
struct World {
  ztrack::config::EcuProgramConfig cfg;
  ztrack::ecu::EcuConfig<double> ecu_cfg;
  std::unique_ptr<Trajectory> trajectory{new Trajectory()};
  World() {
    std::string err;
    if (!ztrack::config::load_ecu_config(ZTRACK_FUZZ_SOURCE_DIR "/config/ecu/paper.json", cfg, err)) {
      std::fprintf(stderr, "fuzz_ecu_step: %s\n", err.c_str());
      std::abort();
    }
    if (!ztrack::config::plan_route(cfg.route, *trajectory).ok()) std::abort();
    ecu_cfg = ztrack::config::ecu_app_config(cfg);
  }
};

const World& world() {
  static const World w;
  return w;
}

constexpr std::uint32_t kRxIds[4] = {0x100U, 0x110U, 0x111U, 0x120U};  // ENGAGE, XY, HEADING, VS
constexpr std::uint32_t kTxIds[3] = {0x180U, 0x181U, 0x210U};

int rx_index(std::uint32_t id) {
  for (int i = 0; i < 4; ++i) {
    if (kRxIds[i] == id) return i;
  }
  return -1;
}

/// Every signal of message M in `f` inside its DBC ranges (raw and physical), finite.
template <class M>
void check_signals(const zc::Frame& f) {
  for (const auto& s : M::kSignals) {
    const std::int64_t raw = zc::get_raw(s, f.data);
    ZT_FUZZ_CHECK(raw >= s.raw_min && raw <= s.raw_max, "signal %s raw %lld outside [%lld, %lld]", s.name,
                  static_cast<long long>(raw), static_cast<long long>(s.raw_min), static_cast<long long>(s.raw_max));
    const double phys = static_cast<double>(raw) * s.factor + s.offset;
    ZT_FUZZ_CHECK(std::isfinite(phys) && phys >= s.min - 1e-9 && phys <= s.max + 1e-9, "signal %s = %g outside [%g, %g]",
                  s.name, phys, s.min, s.max);
  }
}

double phys(const zc::SignalSpec<double>& s, const zc::Frame& f) {
  return static_cast<double>(zc::get_raw(s, f.data)) * s.factor + s.offset;
}

/// The fuzzer's side of the bus: counters, the oracle's receive times, the synthesised vehicle.
struct Harness {
  std::uint8_t next_ctr[4]{};                 // next alive counter per rx id (sealed frames)
  std::int64_t newest_valid_us[4] = {-1, -1, -1, -1};  // newest CRC-valid frame, documented receive time
  std::int64_t newest_engage_us{-1};          // newest CRC-valid ENGAGE_REQUEST carrying ENGAGE
  int tx_ctr[3] = {-1, -1, -1};
  bool prev_active{false};
  double prev_steer{0};
  std::uint8_t epoch{0};
  std::int64_t track_t0_us{-1};
};

/// Receive time of f at step time now (docs/protocol.md, "Receive checks" 6).
std::int64_t documented_rx_time(const zc::Frame& f, std::int64_t now_us) {
  return (f.timestamp_us >= 0 && f.timestamp_us <= now_us) ? f.timestamp_us : now_us;
}

void note_rx(Harness& h, const zc::Frame& f, std::int64_t now_us) {
  const int i = rx_index(f.id);
  if (i < 0 || f.extended || f.len != 8 || ztrack_fuzz::crc8_j1850(f) != f.data[0]) return;
  const std::int64_t t = documented_rx_time(f, now_us);
  if (t > h.newest_valid_us[i]) h.newest_valid_us[i] = t;
  if (f.id == 0x100U && zc::get_raw(g::EngageRequest<double>::kEngageReq, f.data) == 1 && t > h.newest_engage_us) {
    h.newest_engage_us = t;
  }
}

void seal(Harness& h, zc::Frame& f, int idx, bool counter_from_data) {
  if (!counter_from_data) {
    f.data[1] = static_cast<std::uint8_t>((f.data[1] & 0xF0U) | h.next_ctr[idx]);
  }
  h.next_ctr[idx] = static_cast<std::uint8_t>(((f.data[1] & 0x0FU) + 1U) & 0x0FU);
  zc::seal(f, static_cast<std::uint8_t>(f.data[1] & 0x0FU));
}

/// The vehicle and localisation on the reference (plus a perturbation): VEHICLE_STATE, POSE_XY,
/// POSE_HEADING and ENGAGE_REQUEST, sealed correctly.
std::size_t synth_frames(Harness& h, Reader& in, std::int64_t now_us, bool tracking, zc::Frame* out) {
  const std::uint8_t e0 = in.u8();
  const std::uint8_t e1 = in.u8();
  const double t_s = tracking && h.track_t0_us >= 0 ? static_cast<double>(now_us - h.track_t0_us) * 1e-6 : 0.0;
  ztrack::trajectory::TrajectorySample<double> s;
  if (world().trajectory->sample(t_s, s) != Status::Ok) return 0;
  const double scale = static_cast<double>(e0 >> 4) * 0.05;  // up to 0.75 m / 0.75 rad off
  const double dx = scale * (static_cast<double>(in.i8()) / 128.0);
  const double dy = scale * (static_cast<double>(in.i8()) / 128.0);
  const double dpsi = scale * (static_cast<double>(in.i8()) / 128.0);
  const double v_ref = std::hypot(s.d.v_m_s.x(), s.d.v_m_s.y());
  double v = v_ref;
  switch (e1 & 3U) {
    case 1: v = 0.0; break;
    case 2: v = 0.5 * v_ref; break;
    case 3: v = static_cast<double>(in.i8()) * 0.1; break;
    default: break;
  }
  const double steer = std::atan(world().cfg.app.vehicle.wheelbase_m * s.kappa_per_m);
  std::size_t n = 0;
  using VS = g::VehicleState<double>;
  using PX = g::PoseXy<double>;
  using PH = g::PoseHeading<double>;
  using EN = g::EngageRequest<double>;
  zc::Frame f = zc::blank_frame(VS::kMsg);
  zc::encode(VS::kVehicleSpeed, v, f.data);
  zc::encode(VS::kSteerAngle, steer, f.data);
  seal(h, f, 3, false);
  out[n++] = f;
  f = zc::blank_frame(PX::kMsg);
  zc::encode_raw(PX::kPoseEpoch, h.epoch, f.data);
  zc::encode(PX::kPoseX, s.d.p_m.x() + dx, f.data);
  zc::encode(PX::kPoseY, s.d.p_m.y() + dy, f.data);
  seal(h, f, 1, false);
  out[n++] = f;
  f = zc::blank_frame(PH::kMsg);
  zc::encode_raw(PH::kPoseEpoch, (e1 & 4U) ? (h.epoch + 1U) & 15U : h.epoch, f.data);
  zc::encode(PH::kPoseHeading, ztrack::m::wrap_pi(s.psi_rad + dpsi), f.data);
  zc::encode_raw(PH::kPoseValid, (e0 & 8U) ? 0 : 1, f.data);
  seal(h, f, 2, false);
  out[n++] = f;
  h.epoch = static_cast<std::uint8_t>((h.epoch + 1U) & 15U);
  if (!(e0 & 4U)) {
    f = zc::blank_frame(EN::kMsg);
    zc::encode_raw(EN::kEngageReq, e0 & 3U, f.data);
    seal(h, f, 0, false);
    out[n++] = f;
  }
  return n;
}

/// One raw frame from the input: any id (the DBC's or not), length, stamp and payload.
zc::Frame raw_frame(Harness& h, Reader& in, std::int64_t now_us) {
  static constexpr std::uint32_t kIds[7] = {0x100U, 0x110U, 0x111U, 0x120U, 0x180U, 0x181U, 0x210U};
  const std::uint8_t f0 = in.u8();
  zc::Frame f{};
  f.len = 8;
  if ((f0 & 7U) < 7U) {
    f.id = kIds[f0 & 7U];
  } else {
    f.id = in.u16() & 0x7FFU;
    f.extended = (f0 & 0x80U) != 0 && (f0 & 0x40U) != 0;
  }
  if (f0 & 0x20U) f.len = in.u8() & 15U;
  for (std::size_t k = 1; k < 8; ++k) f.data[k] = in.u8();
  if (f0 & 0x40U) {  // stamped: up to 255 ms in the past, or in the future
    const std::int64_t age_us = static_cast<std::int64_t>(in.u8()) * 1000;
    f.timestamp_us = (f0 & 0x80U) ? now_us + age_us : now_us - age_us;
  }
  const int idx = rx_index(f.id);
  if ((f0 & 0x08U) && idx >= 0) {
    seal(h, f, idx, (f0 & 0x10U) != 0);
  } else {
    f.data[0] = in.u8();
  }
  return f;
}

void check_tx(Harness& h, const Ecu& ecu, const zc::Frame* tx, std::size_t n, std::uint32_t status_every,
              std::uint32_t step) {
  const auto& lim = world().ecu_cfg.limits;
  ZT_FUZZ_CHECK(n >= 2 && n <= 3, "%zu frames sent", n);
  ZT_FUZZ_CHECK(n == 3 || status_every > 1, "no CONTROLLER_STATUS at status_every_n_steps = 1 (step %u)", step);
  const SupervisorState st = ecu.state();
  bool steer_active = false;
  double steer = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const zc::Frame& f = tx[i];
    ZT_FUZZ_CHECK(f.id == kTxIds[i] && !f.extended && f.len == 8, "frame %zu: id 0x%x len %u", i, f.id, f.len);
    ZT_FUZZ_CHECK(ztrack_fuzz::crc8_j1850(f) == f.data[0], "frame 0x%x: CRC 0x%02x, expected 0x%02x", f.id, f.data[0],
                  ztrack_fuzz::crc8_j1850(f));
    const int ctr = f.data[1] & 0x0F;
    ZT_FUZZ_CHECK(h.tx_ctr[i] < 0 || ctr == (h.tx_ctr[i] + 1) % 16, "frame 0x%x: counter %d after %d", f.id, ctr,
                  h.tx_ctr[i]);
    h.tx_ctr[i] = ctr;
    if (i == 0) {
      using M = g::SteeringCmd<double>;
      check_signals<M>(f);
      steer_active = zc::get_raw(M::kSteerReqActive, f.data) == 1;
      steer = phys(M::kSteerAngleCmd, f);
      if (steer_active) {
        ZT_FUZZ_CHECK(std::fabs(steer) <= lim.max_steer_rad + 1e-5, "steer %g beyond %g", steer, lim.max_steer_rad);
        const double rate = phys(M::kSteerRateCmd, f);
        ZT_FUZZ_CHECK(std::fabs(rate) <= lim.max_steer_rate_rad_s + 1e-4, "steer rate %g beyond %g", rate,
                      lim.max_steer_rate_rad_s);
        if (h.prev_active) {
          const double slew = lim.max_steer_rate_rad_s * static_cast<double>(world().ecu_cfg.period_us) * 1e-6;
          ZT_FUZZ_CHECK(std::fabs(steer - h.prev_steer) <= slew + 2e-5, "steering slew %g beyond %g per period",
                        steer - h.prev_steer, slew);
        }
      }
    } else if (i == 1) {
      using M = g::AccelCmd<double>;
      check_signals<M>(f);
      const bool accel_active = zc::get_raw(M::kAccelReqActive, f.data) == 1;
      const double a = phys(M::kAccelReq, f);
      if (accel_active) {
        ZT_FUZZ_CHECK(a <= lim.max_accel_m_s2 + 1e-3 && a >= lim.min_accel_m_s2 - 1e-3, "accel %g outside [%g, %g]", a,
                      lim.min_accel_m_s2, lim.max_accel_m_s2);
      }
      ZT_FUZZ_CHECK(!((st == SupervisorState::Init || st == SupervisorState::Ready) && (accel_active || steer_active)),
                    "actuator request active in %s", ztrack::ecu::to_string(st));
    } else {
      using M = g::ControllerStatus<double>;
      check_signals<M>(f);
      const auto reported = static_cast<SupervisorState>(zc::get_raw(M::kSupervisorState, f.data));
      ZT_FUZZ_CHECK(reported == st, "status frame says %s, supervisor %s", ztrack::ecu::to_string(reported),
                    ztrack::ecu::to_string(st));
      ZT_FUZZ_CHECK(zc::get_raw(M::kFaultCode, f.data) == static_cast<std::int64_t>(ecu.reason()), "fault code");
      if (st == SupervisorState::Tracking) {
        ZT_FUZZ_CHECK(zc::get_raw(M::kPoseOk, f.data) == 1 && zc::get_raw(M::kVehicleStateOk, f.data) == 1 &&
                          zc::get_raw(M::kEngageRequestOk, f.data) == 1,
                      "TRACKING reported with an input not ok");
      }
    }
  }
  h.prev_active = steer_active;
  h.prev_steer = steer;
  ZT_FUZZ_CHECK(ecu.diagnostics().encode_saturations == 0, "%u codec saturations",
                ecu.diagnostics().encode_saturations);
}

/// ZT_FUZZ_ORACLE_MARGIN_US=n tightens the staleness oracle by n us (the self-test
/// fuzz.fuzz_ecu_step.oracle_fires shows that the property fails on a seed then); 0 normally.
std::int64_t oracle_margin_us() {
  static const std::int64_t m = [] {
    const char* e = std::getenv("ZT_FUZZ_ORACLE_MARGIN_US");
    return e != nullptr ? std::atoll(e) : 0LL;
  }();
  return m;
}

/// ZT_FUZZ_TRACE=1 in the environment prints every state change (to inspect a seed or a crash).
bool trace() {
  static const bool on = std::getenv("ZT_FUZZ_TRACE") != nullptr;
  return on;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const World& w = world();
  Reader in(data, size);
  // Header: status period, start time.
  const std::uint8_t h0 = in.u8();
  ztrack::ecu::EcuConfig<double> ecu_cfg = w.ecu_cfg;
  static constexpr std::uint32_t kStatusEvery[4] = {1, 1, 2, 5};
  ecu_cfg.status_every_n_steps = kStatusEvery[h0 & 3U];
  std::int64_t now_us = static_cast<std::int64_t>(in.u32());
  if (h0 & 4U) now_us += std::int64_t{1} << 40;  // about 12.7 days after boot
  auto ctl = std::make_unique<Controller>();
  if (ctl->configure(w.cfg.app) != Status::Ok) std::abort();
  auto ecu = std::make_unique<Ecu>(*ctl);
  ZT_FUZZ_CHECK(ecu->configure(ecu_cfg) == Status::Ok, "paper configuration refused");
  const std::int64_t duration_us = (h0 & 8U) ? 2000000 : static_cast<std::int64_t>(std::llround(w.cfg.tracking_s * 1e6));
  ZT_FUZZ_CHECK(ecu->load_trajectory(*w.trajectory, duration_us) == Status::Ok, "trajectory refused");

  Harness h;
  bool bus_off = false;
  SupervisorState prev = ecu->state();
  const std::int64_t period = ecu_cfg.period_us;
  zc::Frame rx[16];
  zc::Frame tx[4];
  for (std::uint32_t step = 0; step < 3000 && !in.empty(); ++step) {
    const std::uint8_t s0 = in.u8();
    switch (s0 & 7U) {
      case 4: now_us += period / 2; break;
      case 5: break;  // same time again
      case 6: now_us += static_cast<std::int64_t>(in.u16()) * 100; break;
      case 7: now_us += static_cast<std::int64_t>(in.u32()); break;
      default: now_us += period; break;
    }
    bool reset = false;
    if (s0 & 0x40U) {  // platform inputs
      const std::uint8_t a = in.u8();
      if (a & 1U) bus_off = !bus_off;
      ecu->set_bus_off(bus_off);
      if (a & 2U) ZT_FUZZ_CHECK(ecu->request_safe_stop(Reason::LocalStopRequest) == Status::Ok, "local stop refused");
      if ((a & 0x0CU) == 0x0CU) ZT_FUZZ_CHECK(ecu->request_safe_stop(Reason::Shutdown) == Status::Ok, "shutdown refused");
      if (a & 0x10U) {
        const Status st = ecu->clear_safe_stop_request();
        ZT_FUZZ_CHECK((st == Status::Ok) == (ecu->safe_stop_request() != Reason::Shutdown), "clear: %s",
                      ztrack::to_string(st));
      }
      if ((a & 0x20U) && ecu->state() == SupervisorState::Fault) {
        ecu->reset_fault();
        reset = true;
      }
      if (a & 0x40U) ecu->set_overrun_count(in.u32());
      if (a & 0x80U) ZT_FUZZ_CHECK(ecu->request_safe_stop(Reason::TrackerError) == Status::InvalidArgument, "bad reason");
    }
    const Reason local_stop = ecu->safe_stop_request();
    std::size_t n_rx = 0;
    if (s0 & 0x80U) n_rx = synth_frames(h, in, now_us, prev == SupervisorState::Tracking, rx);
    const std::size_t n_raw = (s0 >> 3) & 7U;
    for (std::size_t k = 0; k < n_raw && n_rx < 16; ++k) rx[n_rx++] = raw_frame(h, in, now_us);
    for (std::size_t k = 0; k < n_rx; ++k) note_rx(h, rx[k], now_us);

    const std::size_t n_tx = ecu->step(now_us, rx, n_rx, tx, 3);
    const SupervisorState cur = ecu->state();
    const Reason reason = ecu->reason();
    const SupervisorState from = reset ? SupervisorState::Init : prev;
    ZT_FUZZ_CHECK(edge_allowed(from, cur, reason), "step %u: %s -> %s (reason %s) is not a documented edge", step,
                  ztrack::ecu::to_string(from), ztrack::ecu::to_string(cur), ztrack::ecu::to_string(reason));
    // PoseJump is the last enumerator of Reason (supervisor.hpp): a value past it is not a DBC reason.
    ZT_FUZZ_CHECK(static_cast<unsigned>(reason) <= static_cast<unsigned>(Reason::PoseJump), "reason %u",
                  static_cast<unsigned>(reason));
    if (cur == SupervisorState::Fault) ZT_FUZZ_CHECK(ztrack::ecu::is_fault(reason), "FAULT with reason %s",
                                                     ztrack::ecu::to_string(reason));
    if (cur == SupervisorState::Tracking) {
      static constexpr std::int64_t kTimeout[4] = {100000, 50000, 50000, 50000};
      for (int i = 0; i < 4; ++i) {
        ZT_FUZZ_CHECK(h.newest_valid_us[i] >= 0 && now_us - h.newest_valid_us[i] <= kTimeout[i] - oracle_margin_us(),
                      "step %u: TRACKING with 0x%x %lld us old", step, kRxIds[i],
                      static_cast<long long>(now_us - h.newest_valid_us[i]));
      }
      ZT_FUZZ_CHECK(!bus_off, "TRACKING while bus-off");
      ZT_FUZZ_CHECK(local_stop == Reason::None, "TRACKING with a local stop request");
      if (prev != SupervisorState::Tracking) {
        ZT_FUZZ_CHECK(h.newest_engage_us >= 0 && now_us - h.newest_engage_us <= 100000,
                      "TRACKING entered without a fresh ENGAGE");
        h.track_t0_us = now_us;
      }
    }
    check_tx(h, *ecu, tx, n_tx, ecu_cfg.status_every_n_steps, step);
    if (trace() && cur != prev) {
      std::fprintf(stderr, "step %u t=%lld us: %s -> %s (%s)\n", step, static_cast<long long>(now_us),
                   ztrack::ecu::to_string(prev), ztrack::ecu::to_string(cur), ztrack::ecu::to_string(reason));
    }
    prev = cur;
  }
  return 0;
}
