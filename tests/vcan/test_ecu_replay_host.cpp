// candump -L logs and the offline ECU replay (docs/replay.md): the line format as
// can-utils and python-can use it; the ECU program's EcuTask recording a closed-loop run
// against the simulated vehicle on a loopback bus in virtual time, and that log replayed
// through a freshly built ECU giving the same frames bit for bit (and a byte-identical
// replayed log); a changed frame, a changed configuration and a malformed log are each
// detected; and the committed log of a real run over vcan (tests/data/replay/, recorded
// in the VM) still replays identically: the regression check of the ECU step.
#include <cstdint>
#include <cstdio>
#include <memory>
#include <cstdlib>
#include <string>

#include <unistd.h>

#include "vehicle_can_node.hpp"
#include "ztrack/ecu_program/ecu_candump.hpp"
#include "ztrack/ecu_program/ecu_replay.hpp"
#include "ztrack/ecu_program/ecu_stack.hpp"
#include "ztrack/ecu_program/ecu_task.hpp"
#include "ztrack/hal/loopback_bus.hpp"
#include "ztrack/hal/manual_clock.hpp"
#include "ztrack/platform/linux/candump_log.hpp"
#include "ztrack/sim/ecu_config_from_scenario.hpp"
#include "ztrack/sim/reference_build.hpp"
#include "ztrack/sim/scenario.hpp"

// last: its memory-leak macros must not see the standard headers
#include "CppUTest/TestHarness.h"

using namespace ztrack;

namespace {

const std::string kSrc = ZTRACK_SOURCE_DIR;
constexpr std::int64_t kOffsetUs = 1765900000000000;  // a wall-clock-like origin for the stamps

std::string read_all(std::FILE* f) {
  std::string s;
  std::rewind(f);
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  return s;
}

std::FILE* from_text(const std::string& text) {
  std::FILE* f = std::tmpfile();
  std::fwrite(text.data(), 1, text.size(), f);
  std::rewind(f);
  return f;
}

/// An ECU configuration derived from the paper scenario and the stack built from it.
struct Ecu {
  config::EcuProgramConfig cfg;
  ecu_program::EcuStack stack;
  explicit Ecu(double error_limit_m = 0.0) {
    sim::Scenario s;
    std::string err;
    CHECK_TEXT(sim::load_scenario(kSrc + "/scenarios/paper.json", s, err), err.c_str());
    s.duration_s = 25.0;
    CHECK_TEXT(sim::ecu_config_from_scenario(s, "", cfg, err), err.c_str());
    if (error_limit_m > 0) cfg.tracking_error_limit_m = error_limit_m;
    CHECK_TEXT(ecu_program::build_ecu_stack(cfg, stack, err), err.c_str());
  }
  std::uint32_t identity() const { return ecu_program::ecu_log_identity("", cfg); }
};

/// EcuTask recording into a tmpfile, against the vehicle on a loopback link in virtual
/// time (vehicle tick 1 ms, ECU activations at 4.321 ms + k 10 ms); stops at `stop_us`
/// (SHUTDOWN safe stop) or `end_us`. Returns the log's text.
std::string record_run(std::int64_t stop_us, std::int64_t end_us, int* steps_out) {
  Ecu e;
  sim::Scenario s;
  std::string err;
  CHECK(sim::load_scenario(kSrc + "/scenarios/paper.json", s, err));
  s.duration_s = 25.0;
  auto traj = std::make_unique<sim::SimTrajectory>();
  CHECK(sim::build_reference(s, *traj, err));
  hal::ManualClock clock(0);
  auto link = std::make_unique<hal::LoopbackLink<256>>(static_cast<const hal::MonotonicClock&>(clock));
  sim::VehicleCanNode vehicle;
  sim::VehicleCanOptions vo;
  vo.ecu_period_us = s.app.period_us;
  vo.publish_period_us = s.app.period_us;
  CHECK_TEXT(vehicle.configure(s, *traj, vo, err), err.c_str());
  CHECK(vehicle.set_filters(link->b()) == Status::Ok);
  CHECK(ecu_program::set_ecu_filters(link->a()) == Status::Ok);

  char path[] = "/tmp/ztrack-replay-test-XXXXXX";
  const int fd = mkstemp(path);
  CHECK(fd >= 0);
  close(fd);
  platform::CandumpWriter w;
  CHECK_TEXT(w.open(path, err, kOffsetUs, 0), err.c_str());
  ecu_program::EcuCandumpRecorder rec(w, "vcan0");
  rec.begin(e.identity(), e.cfg.app.period_us);
  ecu_program::EcuTask task(*e.stack.ecu, link->a(), e.cfg.app.period_us, 5000000, nullptr, "test-ecu");
  task.set_candump(&rec);
  task.set_deadline(stop_us);
  bool vehicle_done = false, ecu_done = false, tracked = false;
  int steps = 0;
  for (std::int64_t t = 0; t < end_us && !ecu_done; t += 1000) {
    clock.set_us(t);
    if (!vehicle_done) vehicle_done = !vehicle.tick(t, link->b());
    const std::int64_t te = (t + 1000 - 4321) / 10000 * 10000 + 4321;
    if (te > t && te <= t + 1000) {
      clock.set_us(te);
      ++steps;
      ecu_done = !task.step(te);
      tracked = tracked || e.stack.ecu->state() == ecu::SupervisorState::Tracking;
    }
  }
  CHECK(tracked);
  CHECK(w.close());
  if (steps_out != nullptr) *steps_out = steps;
  std::FILE* f = std::fopen(path, "r");
  CHECK(f != nullptr);
  const std::string text = read_all(f);
  std::fclose(f);
  std::remove(path);
  return text;
}

ecu_program::ReplayReport replay_text(const std::string& text, Ecu& e, std::uint32_t identity, std::string* out) {
  std::FILE* in = from_text(text);
  std::FILE* o = out != nullptr ? std::tmpfile() : nullptr;
  const ecu_program::ReplayReport r = ecu_program::replay_ecu_log(in, *e.stack.ecu, identity, o);
  if (o != nullptr) {
    *out = read_all(o);
    std::fclose(o);
  }
  std::fclose(in);
  return r;
}

}  // namespace

TEST_GROUP(CandumpLine){};

TEST(CandumpLine, ParsesStandardExtendedRemoteAndDirection) {
  platform::CandumpLine l;
  CHECK(platform::parse_candump_line("(1700000000.123456) vcan0 123#DEADBEEF\n", l));
  CHECK_EQUAL(1700000000123456LL, l.stamp_us);
  STRCMP_EQUAL("vcan0", l.iface);
  CHECK_EQUAL(0x123U, l.frame.id);
  CHECK_FALSE(l.frame.extended);
  CHECK_EQUAL(4, l.frame.len);
  CHECK_EQUAL(0xEF, l.frame.data[3]);
  CHECK(l.dir == platform::CandumpDir::None);
  CHECK(platform::parse_candump_line("(0000000001.000001) can1 1ABCDEF0# T", l));
  CHECK(l.frame.extended);
  CHECK_EQUAL(0x1ABCDEF0U, l.frame.id);
  CHECK_EQUAL(0, l.frame.len);
  CHECK(l.dir == platform::CandumpDir::Tx);
  CHECK(platform::parse_candump_line("(1.000000) vcan0 7FF#R R", l));
  CHECK(l.remote);
  CHECK(l.dir == platform::CandumpDir::Rx);
  // refused: CAN FD, odd hex, 9 bytes, id out of range, bad time, junk after the frame
  CHECK_FALSE(platform::parse_candump_line("(1.000000) vcan0 123##1AA", l));
  CHECK_FALSE(platform::parse_candump_line("(1.000000) vcan0 123#ABC", l));
  CHECK_FALSE(platform::parse_candump_line("(1.000000) vcan0 123#000000000000000000", l));
  CHECK_FALSE(platform::parse_candump_line("(1.000000) vcan0 800#00", l));
  CHECK_FALSE(platform::parse_candump_line("(1.00000) vcan0 123#00", l));
  CHECK_FALSE(platform::parse_candump_line("(1.000000) vcan0 123#00 X", l));
  CHECK_FALSE(platform::parse_candump_line("", l));
}

TEST(CandumpLine, WriterLinesParseBackToTheSameFrames) {
  char path[] = "/tmp/ztrack-candump-test-XXXXXX";
  const int fd = mkstemp(path);
  CHECK(fd >= 0);
  close(fd);
  platform::CandumpWriter w;
  std::string err;
  CHECK(w.open(path, err, kOffsetUs, 2000000));
  can::Frame a;
  a.id = 0x110;
  a.len = 8;
  for (std::uint8_t i = 0; i < 8; ++i) a.data[i] = static_cast<std::uint8_t>(0x11 * i);
  can::Frame b;
  b.id = 0x18DAF110;
  b.extended = true;
  b.len = 2;
  b.data[0] = 0xAB;
  w.frame(2500123, "vcan0", a, platform::CandumpDir::Rx);
  w.frame(2510000, "vcan1", b, platform::CandumpDir::Tx);
  CHECK(w.close());
  std::FILE* f = std::fopen(path, "r");
  const std::string text = read_all(f);
  std::fclose(f);
  std::remove(path);
  STRCMP_EQUAL(
      "(1765900002.000000) ztrack 000#5A54524B01\n"
      "(1765900002.000000) ztrack 003#80841E0000000000\n"
      "(1765900002.500123) vcan0 110#0011223344556677 R\n"
      "(1765900002.510000) vcan1 18DAF110#AB00 T\n",
      text.c_str());
  platform::CandumpLine l;
  CHECK(platform::parse_candump_line("(1765900002.500123) vcan0 110#0011223344556677 R", l));
  CHECK_EQUAL(kOffsetUs + 2500123, l.stamp_us);
  CHECK(l.frame.data == a.data);
}

TEST(CandumpLine, StepRecordRoundTrips) {
  ecu_program::StepRecord r;
  r.in.bus_off = true;
  r.in.overruns = 0x01020304U;
  r.in.local_stop = ecu::Reason::Shutdown;
  r.n_rx = 7;
  r.n_tx = 3;
  r.tx_failed_mask = 5;
  std::uint8_t d[8];
  ecu_program::encode_step_record(r, d);
  ecu_program::StepRecord back;
  CHECK(ecu_program::decode_step_record(d, 8, 123456, back));
  CHECK_EQUAL(123456, back.in.now_us);
  CHECK(back.in.bus_off);
  CHECK_EQUAL(0x01020304U, back.in.overruns);
  CHECK(back.in.local_stop == ecu::Reason::Shutdown);
  CHECK_EQUAL(7, back.n_rx);
  CHECK_EQUAL(3, back.n_tx);
  CHECK_EQUAL(5, back.tx_failed_mask);
  d[1] = static_cast<std::uint8_t>(ecu::Reason::PoseTimeout);  // not a local stop reason
  CHECK_FALSE(ecu_program::decode_step_record(d, 8, 0, back));
  CHECK_FALSE(ecu_program::decode_step_record(d, 7, 0, back));
}

TEST_GROUP(EcuReplay){};

TEST(EcuReplay, RecordedClosedLoopRunReplaysBitForBit) {
  int steps = 0;
  // tracking, then the SHUTDOWN safe stop at 6 s to standstill and INIT
  const std::string log = record_run(6000000, 20000000, &steps);
  Ecu e;
  std::string replayed;
  const ecu_program::ReplayReport r = replay_text(log, e, e.identity(), &replayed);
  CHECK_TEXT(r.log_ok, r.error.c_str());
  CHECK_TEXT(r.identical(), r.first_difference.c_str());
  CHECK_EQUAL(static_cast<std::uint64_t>(steps), r.steps);
  CHECK(r.rx_frames > 4U * 500U);
  CHECK(r.tx_compared >= 3U * r.steps);
  CHECK(e.stack.ecu->state() == ecu::SupervisorState::Init);
  CHECK(e.stack.ecu->reason() == ecu::Reason::Shutdown);
  CHECK(replayed == log);  // the replayed log is the recorded one, byte for byte
}

TEST(EcuReplay, ChangedFrameConfigurationAndMalformedLogAreDetected) {
  const std::string log = record_run(3000000, 6000000, nullptr);
  // one bit of one sent STEERING_CMD (id 180) flipped, late in the run
  std::string bad = log;
  const std::size_t at = bad.rfind(" vcan0 180#");
  CHECK(at != std::string::npos);
  const std::size_t hex = at + 11 + 4;  // a payload digit
  bad[hex] = bad[hex] == '0' ? '1' : '0';
  {
    Ecu e;
    const ecu_program::ReplayReport r = replay_text(bad, e, e.identity(), nullptr);
    CHECK(r.log_ok);
    CHECK_FALSE(r.identical());
    CHECK_EQUAL(1U, r.mismatches);
    CHECK(r.first_mismatch_step > 100U);
    STRCMP_CONTAINS("recorded 180#", r.first_difference.c_str());
    STRCMP_CONTAINS("replayed 180#", r.first_difference.c_str());
  }
  {  // an ECU with another trip level: refused by the identity record
    Ecu other(3.5);
    const ecu_program::ReplayReport r = replay_text(log, other, other.identity(), nullptr);
    CHECK_FALSE(r.log_ok);
    STRCMP_CONTAINS("another ECU configuration", r.error.c_str());
  }
  {  // ... and without the identity check the replay itself diverges or agrees honestly:
     // the trip level only matters once exceeded, so run a step-changing config instead
    Ecu e;
    e.stack.ecu_config.limits.max_steer_rate_rad_s *= 0.5;
    CHECK(e.stack.ecu->configure(e.stack.ecu_config) == Status::Ok);
    const ecu_program::ReplayReport r = replay_text(log, e, 0, nullptr);
    CHECK(r.log_ok);
    CHECK_FALSE(r.identical());
  }
  {  // not a ztrack log / a truncated line
    Ecu e;
    ecu_program::ReplayReport r = replay_text("(1.000000) vcan0 123#00\n", e, 0, nullptr);
    CHECK_FALSE(r.log_ok);
    STRCMP_CONTAINS("no ztrack header", r.error.c_str());
    r = replay_text(log.substr(0, log.size() / 2) + "(17659\n", e, 0, nullptr);
    CHECK_FALSE(r.log_ok);
    STRCMP_CONTAINS("not a candump -L frame line", r.error.c_str());
  }
}

// The regression check of the ECU step: a run of ztrack-ecu against ztrack-sim vehicle
// over vcan0 in the VM, recorded with --candump (tests/data/replay/README.md), must
// replay identically. A change of the step's behaviour fails here; re-record the log
// deliberately (docs/replay.md) when the change is intended.
TEST(EcuReplay, CommittedVcanLogReplaysIdentically) {
  const std::string dir = kSrc + "/tests/data/replay/";
  std::string err, text;
  config::EcuProgramConfig cfg;
  CHECK_TEXT(config::load_ecu_config(dir + "ecu.json", cfg, err), err.c_str());
  CHECK_TEXT(ecu_program::read_text_file(dir + "ecu.json", text, err), err.c_str());
  ecu_program::EcuStack stack;
  CHECK_TEXT(ecu_program::build_ecu_stack(cfg, stack, err), err.c_str());
  std::FILE* in = std::fopen((dir + "ecu.candump").c_str(), "r");
  CHECK(in != nullptr);
  const ecu_program::ReplayReport r =
      ecu_program::replay_ecu_log(in, *stack.ecu, ecu_program::ecu_log_identity(text, cfg), nullptr);
  std::fclose(in);
  CHECK_TEXT(r.log_ok, r.error.c_str());
  CHECK_TEXT(r.identical(), r.first_difference.c_str());
  CHECK(r.steps >= 200U);
  CHECK(r.tx_compared >= 2U * r.steps);
}
