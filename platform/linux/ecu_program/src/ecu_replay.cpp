// Offline replay of an ECU candump log (see ecu_replay.hpp).
#include "ztrack/ecu_program/ecu_replay.hpp"

#include <cstring>

#include "ztrack/ecu_program/ecu_candump.hpp"
#include "ztrack/platform/linux/candump_log.hpp"

namespace ztrack {
namespace ecu_program {

namespace {

std::string frame_text(const can::Frame& f) {
  char buf[40];
  int n = std::snprintf(buf, sizeof buf, f.extended ? "%08X#" : "%03X#", static_cast<unsigned>(f.id));
  for (std::size_t i = 0; i < f.len && i < 8 && n > 0; ++i) {
    n += std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), "%02X", f.data[i]);
  }
  return buf;
}

bool same_frame(const can::Frame& a, const can::Frame& b) {
  if (a.id != b.id || a.extended != b.extended || a.len != b.len) return false;
  return std::memcmp(a.data.data(), b.data.data(), a.len) == 0;
}

/// The replay state machine over the lines of one log.
class Replayer {
 public:
  Replayer(Ecu& ecu, std::uint32_t identity, std::FILE* out) : ecu_(ecu), identity_(identity), out_(out) {}

  bool line(const char* text) {
    ++r_.lines;
    platform::CandumpLine l;
    if (!platform::parse_candump_line(text, l)) return fail("not a candump -L frame line");
    const bool record = std::strcmp(l.iface, platform::kCandumpRecordIface) == 0;
    if (r_.lines == 1) {
      header_ = l;
      if (!record || l.frame.id != platform::kCandumpHeaderId) {
        return fail("no ztrack header record (is this a ztrack-ecu --candump log?)");
      }
      if (out_ != nullptr) w_.record_raw(out_, l);
      return true;
    }
    if (r_.lines == 2) {
      if (!platform::candump_time_offset(header_, l, offset_us_)) {
        return fail("no ztrack header and clock record of this format version");
      }
      if (out_ != nullptr) w_.record_raw(out_, l);
      return true;
    }
    if (record) return on_record(l);
    if (l.dir == platform::CandumpDir::Rx) return on_rx(l);
    if (l.dir == platform::CandumpDir::Tx) return on_tx(l);
    return true;  // an undirected bus line: not the ECU's
  }

  ReplayReport finish() {
    if (r_.error.empty()) {
      end_step();
      if (r_.lines == 0) fail("empty log");
    }
    r_.log_ok = r_.error.empty();
    return r_;
  }

 private:
  /// Writes lines of the replayed log exactly as CandumpWriter would.
  struct RawOut {
    void record_raw(std::FILE* f, const platform::CandumpLine& l) { put(f, l.stamp_us, l.iface, l.frame, l.dir); }
    void put(std::FILE* f, std::int64_t stamp_us, const char* iface, const can::Frame& fr, platform::CandumpDir dir) {
      std::fprintf(f, "(%010lld.%06lld) %s %s", static_cast<long long>(stamp_us / 1000000),
                   static_cast<long long>(stamp_us % 1000000), iface, frame_text(fr).c_str());
      if (dir != platform::CandumpDir::None) std::fprintf(f, " %c", static_cast<char>(dir));
      std::fputc('\n', f);
    }
  };

  bool fail(const char* why) {
    if (r_.error.empty()) r_.error = "line " + std::to_string(r_.lines) + ": " + why;
    return false;
  }

  void mismatch(const std::string& what) {
    if (step_mismatch_) return;
    step_mismatch_ = true;
    ++r_.mismatches;
    if (r_.first_mismatch_step == 0) {
      r_.first_mismatch_step = r_.steps;
      char head[96];
      std::snprintf(head, sizeof head, "step %llu (t=%.6f s, line %llu): ", static_cast<unsigned long long>(r_.steps),
                    static_cast<double>(now_us_ - first_step_us_) * 1e-6, static_cast<unsigned long long>(r_.lines));
      r_.first_difference = head + what;
    }
  }

  bool on_record(const platform::CandumpLine& l) {
    if (l.frame.id == platform::kCandumpIdentityId) {
      if (l.frame.len != 8) return fail("identity record of wrong length");
      std::uint32_t id = 0;
      for (int i = 0; i < 4; ++i) id |= static_cast<std::uint32_t>(l.frame.data[static_cast<std::size_t>(i)]) << (8 * i);
      if (identity_ != 0 && id != identity_) {
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "the log was recorded with another ECU configuration (identity %08X, this one %08X): "
                      "give the same --config, --rate and --error-limit as the recording",
                      id, identity_);
        return fail(buf);
      }
      if (out_ != nullptr) w_.put(out_, l.stamp_us, l.iface, l.frame, l.dir);
      return true;
    }
    if (l.frame.id != platform::kCandumpStepId) return true;  // a record of a later format: skipped
    end_step();
    StepRecord rec;
    if (!decode_step_record(l.frame.data.data(), l.frame.len, l.stamp_us - offset_us_, rec)) {
      return fail("malformed step record");
    }
    if (rec.n_rx != n_rx_) return fail("step record's frame count differs from the R lines before it");
    ++r_.steps;
    now_us_ = rec.in.now_us;
    if (r_.steps == 1) first_step_us_ = now_us_;
    step_mismatch_ = false;
    n_tx_ = run_ecu_step(ecu_, rec.in, rx_, n_rx_, tx_, Ecu::kMaxTxPerStep);
    failed_ = rec.tx_failed_mask;
    next_tx_ = 0;
    if (n_tx_ != rec.n_tx) {
      mismatch("recorded " + std::to_string(rec.n_tx) + " frames, replayed " + std::to_string(n_tx_));
    }
    if (out_ != nullptr) {
      StepRecord mine = rec;
      mine.n_tx = static_cast<std::uint8_t>(n_tx_);
      can::Frame f = l.frame;
      encode_step_record(mine, f.data.data());
      w_.put(out_, l.stamp_us, l.iface, f, l.dir);
    }
    step_stamp_us_ = l.stamp_us;
    n_rx_ = 0;
    in_step_ = true;
    return true;
  }

  bool on_rx(const platform::CandumpLine& l) {
    end_step();
    if (n_rx_ >= kMaxRx) return fail("more R lines before a step record than the ECU drains per step");
    rx_[n_rx_] = l.frame;
    rx_[n_rx_].timestamp_us = l.stamp_us - offset_us_;
    ++n_rx_;
    ++r_.rx_frames;
    std::memcpy(iface_, l.iface, sizeof iface_);
    if (out_ != nullptr) w_.put(out_, l.stamp_us, l.iface, l.frame, l.dir);
    return true;
  }

  bool on_tx(const platform::CandumpLine& l) {
    std::memcpy(iface_, l.iface, sizeof iface_);
    if (!in_step_) {
      mismatch("a recorded frame " + frame_text(l.frame) + " outside a step");
      return true;
    }
    while (next_tx_ < n_tx_ && (failed_ & (1U << next_tx_)) != 0) ++next_tx_;
    ++r_.tx_compared;
    if (next_tx_ >= n_tx_) {
      mismatch("recorded " + frame_text(l.frame) + ", replayed nothing");
      return true;
    }
    if (!same_frame(tx_[next_tx_], l.frame)) {
      mismatch("recorded " + frame_text(l.frame) + ", replayed " + frame_text(tx_[next_tx_]));
    }
    ++next_tx_;
    return true;
  }

  /// Closes the current step: every produced (and sent) frame must have had its T line.
  void end_step() {
    if (!in_step_) return;
    in_step_ = false;
    while (next_tx_ < n_tx_ && (failed_ & (1U << next_tx_)) != 0) ++next_tx_;
    if (next_tx_ < n_tx_) mismatch("recorded nothing, replayed " + frame_text(tx_[next_tx_]));
    if (out_ == nullptr) return;
    for (std::size_t i = 0; i < n_tx_; ++i) {  // the replayed frames, on the interface of the recorded ones
      if ((failed_ & (1U << i)) == 0) w_.put(out_, step_stamp_us_, iface_, tx_[i], platform::CandumpDir::Tx);
    }
  }

  static constexpr std::size_t kMaxRx = 64;
  Ecu& ecu_;
  std::uint32_t identity_;
  std::FILE* out_;
  RawOut w_{};
  platform::CandumpLine header_{};
  ReplayReport r_{};
  std::int64_t offset_us_{0};
  std::int64_t now_us_{0};
  std::int64_t first_step_us_{0};
  std::int64_t step_stamp_us_{0};
  can::Frame rx_[kMaxRx]{};
  std::size_t n_rx_{0};
  can::Frame tx_[Ecu::kMaxTxPerStep]{};
  std::size_t n_tx_{0};
  std::size_t next_tx_{0};
  std::uint8_t failed_{0};
  bool in_step_{false};
  bool step_mismatch_{false};
  char iface_[17]{"can"};
};

}  // namespace

ReplayReport replay_ecu_log(std::FILE* in, Ecu& ecu, std::uint32_t identity, std::FILE* out) {
  Replayer rp(ecu, identity, out);
  char line[256];
  while (std::fgets(line, sizeof line, in) != nullptr) {
    if (line[0] == '\n' || line[0] == '\0') continue;
    if (!rp.line(line)) break;
  }
  return rp.finish();
}

}  // namespace ecu_program
}  // namespace ztrack
