// ISO-TP receiver and sender tested against each other with explicit time
// (isotp_link.hpp): single and multi-frame transfers, block size and STmin, every
// receive error (sequence, N_Cr timeout, overflow, unexpected/interrupted/malformed
// frames, busy), the sender's N_Bs, FC.WAIT and FC.OVFLW handling, and a route message.
#include <cstdint>
#include <vector>

#include "isotp_link.hpp"  // before CppUTest: <functional> and CppUTest's operator new macros do not mix
#include "CppUTest/TestHarness.h"
#include "ztrack/route/route_codec.hpp"

using namespace isotp_test;
using ztrack::Status;

TEST_GROUP(IsoTp){};

TEST(IsoTp, StminCoding) {
  BYTES_EQUAL(0x00, zi::encode_stmin(0));
  BYTES_EQUAL(0xF1, zi::encode_stmin(1));
  BYTES_EQUAL(0xF1, zi::encode_stmin(100));
  BYTES_EQUAL(0xF3, zi::encode_stmin(300));
  BYTES_EQUAL(0xF9, zi::encode_stmin(900));
  BYTES_EQUAL(0x01, zi::encode_stmin(901));
  BYTES_EQUAL(0x05, zi::encode_stmin(5000));
  BYTES_EQUAL(0x7F, zi::encode_stmin(127000));
  BYTES_EQUAL(0x7F, zi::encode_stmin(500000));
  LONGS_EQUAL(0, zi::decode_stmin_us(0x00));
  LONGS_EQUAL(127000, zi::decode_stmin_us(0x7F));
  LONGS_EQUAL(100, zi::decode_stmin_us(0xF1));
  LONGS_EQUAL(900, zi::decode_stmin_us(0xF9));
  for (unsigned b : {0x80U, 0xA0U, 0xF0U, 0xFAU, 0xFFU}) LONGS_EQUAL(127000, zi::decode_stmin_us(static_cast<std::uint8_t>(b)));
}

// The error names logs and the CLI print: one stable name per error (ISO 15765-2 N_Result in the
// enum's comments), and "unknown" for a value outside the enum.
TEST(IsoTp, ErrorNamesAreStable) {
  const char* const names[] = {"none",  "sequence_error",   "timeout_cr", "timeout_bs", "overflow",
                               "unexpected_frame", "interrupted", "bad_frame", "wait_limit", "busy"};
  for (unsigned i = 0; i < sizeof(names) / sizeof(names[0]); ++i) {
    STRCMP_EQUAL(names[i], zi::to_string(static_cast<zi::Error>(i)));
  }
  STRCMP_EQUAL("busy", zi::to_string(zi::Error::Busy));
  volatile std::uint8_t raw = 10;  // read at run time, not folded
  STRCMP_EQUAL("unknown", zi::to_string(static_cast<zi::Error>(raw)));
  raw = 0xFF;
  STRCMP_EQUAL("unknown", zi::to_string(static_cast<zi::Error>(raw)));
}

TEST(IsoTp, ConfigureRejectsBadValues) {
  zi::Receiver<64> rx;
  zi::RxConfig c = Link<64, 64>::rx_config();
  c.rx_id = 0x800;
  CHECK(rx.configure(c) == Status::InvalidArgument);
  c = Link<64, 64>::rx_config();
  c.fc_id = c.rx_id;
  CHECK(rx.configure(c) == Status::InvalidArgument);
  c = Link<64, 64>::rx_config();
  c.n_cr_us = 0;
  CHECK(rx.configure(c) == Status::InvalidArgument);
  c = Link<64, 64>::rx_config();
  c.stmin_us = 128000;
  CHECK(rx.configure(c) == Status::InvalidArgument);
  CHECK_FALSE(rx.on_frame(frame(kReqId, {0x01, 0xAA}), 0));  // unconfigured: nothing consumed
  zi::Sender<64> tx;
  const std::uint8_t b[1] = {1};
  CHECK(tx.start(b, 1, 0) == Status::NotReady);
  zi::TxConfig t = Link<64, 64>::tx_config();
  t.n_bs_us = -1;
  CHECK(tx.configure(t) == Status::InvalidArgument);
  CHECK(tx.configure(Link<64, 64>::tx_config()) == Status::Ok);
  CHECK(tx.start(b, 0, 0) == Status::InvalidArgument);
  std::uint8_t big[65] = {};
  CHECK(tx.start(big, 65, 0) == Status::CapacityExceeded);
}

TEST(IsoTp, SingleFramesOneToSevenBytes) {
  for (std::size_t n = 1; n <= 7; ++n) {
    Link<64, 64> l;
    CHECK(l.configure(l.rx_config(), l.tx_config()));
    CHECK(l.transfer(pattern(n, static_cast<std::uint32_t>(n))));
    UNSIGNED_LONGS_EQUAL(1, l.wire.size());
    BYTES_EQUAL(n, l.wire[0].frame.data[0]);
    UNSIGNED_LONGS_EQUAL(8, l.wire[0].frame.len);  // padded
    CHECK(l.tx.state() == zi::TxState::Done);
    UNSIGNED_LONGS_EQUAL(1, l.rx.statistics().messages);
  }
}

TEST(IsoTp, MultiFrameLengthsRoundTripWithOneFlowControl) {
  for (std::size_t n : {8UL, 13UL, 14UL, 20UL, 62UL, 63UL, 258UL, 271UL, 1000UL, 4095UL}) {
    Link<4095, 4095> l;
    CHECK(l.configure(l.rx_config(), l.tx_config()));
    CHECK(l.transfer(pattern(n, static_cast<std::uint32_t>(n))));
    UNSIGNED_LONGS_EQUAL(1, l.count(true, 1));
    UNSIGNED_LONGS_EQUAL((n - 6 + 6) / 7, l.count(true, 2));  // ceil((n - 6) / 7)
    UNSIGNED_LONGS_EQUAL(1, l.count(false, 3));
    BYTES_EQUAL((n >> 8) | 0x10, l.wire[0].frame.data[0]);
    BYTES_EQUAL(n & 0xFF, l.wire[0].frame.data[1]);
    // sequence numbers 1, 2, ..., 15, 0, 1, ...
    std::uint8_t sn = 1;
    for (const Logged& w : l.wire) {
      if (w.from_sender && (w.frame.data[0] >> 4) == 2) {
        BYTES_EQUAL(0x20 | sn, w.frame.data[0]);
        sn = static_cast<std::uint8_t>((sn + 1) & 0x0F);
      }
    }
  }
}

TEST(IsoTp, BlockSizeGivesAFlowControlEveryBsFrames) {
  Link<256, 256> l;
  CHECK(l.configure(l.rx_config(3, 0), l.tx_config()));
  CHECK(l.transfer(pattern(100)));
  const std::size_t cfs = l.count(true, 2);
  UNSIGNED_LONGS_EQUAL(14, cfs);
  UNSIGNED_LONGS_EQUAL(1 + (cfs - 1) / 3, l.count(false, 3));
  // each FC follows exactly 3 CFs, and reads CTS, BS 3, STmin 0, padded with 0xCC
  std::size_t since_fc = 0;
  bool first = true;
  for (const Logged& w : l.wire) {
    if (!w.from_sender) {
      const std::uint8_t expect[8] = {0x30, 3, 0, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC};
      MEMCMP_EQUAL(expect, w.frame.data.data(), 8);
      UNSIGNED_LONGS_EQUAL(kFcId, w.frame.id);
      if (!first) UNSIGNED_LONGS_EQUAL(3, since_fc);
      first = false;
      since_fc = 0;
    } else if ((w.frame.data[0] >> 4) == 2) {
      ++since_fc;
    }
  }
}

TEST(IsoTp, StminSpacesConsecutiveFrames) {
  for (std::int64_t st : {300LL, 5000LL}) {
    Link<256, 256> l;
    l.step_us = 50;
    CHECK(l.configure(l.rx_config(0, st), l.tx_config()));
    CHECK(l.transfer(pattern(60)));
    BYTES_EQUAL(zi::encode_stmin(st), l.wire[1].frame.data[2]);
    std::int64_t last = -1;
    for (const Logged& w : l.wire) {
      if (w.from_sender && (w.frame.data[0] >> 4) == 2) {
        if (last >= 0) CHECK(w.t_us - last >= st);
        if (last >= 0) CHECK(w.t_us - last < st + 100);  // and not much later
        last = w.t_us;
      }
    }
  }
}

TEST(IsoTp, SenderFloorOnSeparationApplies) {
  Link<256, 256> l;
  zi::TxConfig t = l.tx_config();
  t.min_separation_us = 2000;
  CHECK(l.configure(l.rx_config(), t));
  CHECK(l.transfer(pattern(30)));
  CHECK(l.wire.back().t_us - l.wire[2].t_us >= 2000 * 2);  // CF2, CF3, CF4 after CF1
}

TEST(IsoTp, DroppedConsecutiveFrameIsASequenceErrorAndNothingIsDelivered) {
  Link<256, 256> l;
  CHECK(l.configure(l.rx_config(), l.tx_config()));
  l.filter = [](std::size_t i, zc::Frame&) { return i != 3; };  // FF, CF1, CF2, (CF3 lost), CF4 ...
  CHECK_FALSE(l.transfer(pattern(100), 200000));
  CHECK(l.rx.take_error() == zi::Error::SequenceError);
  CHECK(l.rx.take_error() == zi::Error::None);
  CHECK_FALSE(l.rx.has_message());
  UNSIGNED_LONGS_EQUAL(1, l.rx.statistics().sequence_errors);
  CHECK(l.rx.statistics().unexpected >= 1);  // the rest of the abandoned message
  UNSIGNED_LONGS_EQUAL(0, l.rx.statistics().messages);
  l.filter = nullptr;
  CHECK(l.transfer(pattern(100, 7)));  // the next message is received whole
}

TEST(IsoTp, RepeatedConsecutiveFrameIsASequenceError) {
  zi::Receiver<64> rx;
  CHECK(rx.configure(Link<64, 64>::rx_config()) == Status::Ok);
  CHECK(rx.on_frame(frame(kReqId, {0x10, 20, 1, 2, 3, 4, 5, 6}), 0));
  zc::Frame fc;
  CHECK(rx.take_flow_control(fc));
  CHECK(rx.on_frame(frame(kReqId, {0x21, 7, 8, 9, 10, 11, 12, 13}), 10));
  CHECK(rx.on_frame(frame(kReqId, {0x21, 7, 8, 9, 10, 11, 12, 13}), 20));
  CHECK(rx.take_error() == zi::Error::SequenceError);
  CHECK_FALSE(rx.receiving());
  CHECK_FALSE(rx.has_message());
}

TEST(IsoTp, SenderStoppingMidMessageTimesOutAfterNcr) {
  Link<256, 256> l;
  CHECK(l.configure(l.rx_config(), l.tx_config()));
  l.filter = [&l](std::size_t i, zc::Frame&) {
    if (i == 4) l.tx.abort();  // the sender goes silent after CF3
    return i < 4;
  };
  const std::vector<std::uint8_t> d = pattern(100);
  CHECK(l.tx.start(d.data(), d.size(), 0) == Status::Ok);
  l.step_us = 1000;
  for (int i = 0; i < 10; ++i) l.step();
  CHECK(l.rx.receiving());
  // the last CF arrived at t = 0 (all frames of the first step): fresh at exactly N_Cr, timed out 1 us later
  l.rx.poll(1000000);
  CHECK(l.rx.receiving());
  CHECK(l.rx.take_error() == zi::Error::None);
  l.rx.poll(1000001);
  CHECK_FALSE(l.rx.receiving());
  CHECK(l.rx.take_error() == zi::Error::TimeoutCr);
  UNSIGNED_LONGS_EQUAL(1, l.rx.statistics().timeouts);
  CHECK_FALSE(l.rx.has_message());
}

TEST(IsoTp, NoFlowControlFailsTheSenderAfterNbs) {
  zi::Sender<64> tx;
  CHECK(tx.configure(Link<64, 64>::tx_config()) == Status::Ok);
  const std::vector<std::uint8_t> d = pattern(20);
  CHECK(tx.start(d.data(), d.size(), 500) == Status::Ok);
  zc::Frame f;
  CHECK(tx.next_frame(500, f));
  CHECK(tx.state() == zi::TxState::WaitFlowControl);
  CHECK_FALSE(tx.next_frame(600, f));
  tx.poll(1000500);
  CHECK(tx.state() == zi::TxState::WaitFlowControl);
  tx.poll(1000501);
  CHECK(tx.state() == zi::TxState::Failed);
  CHECK(tx.error() == zi::Error::TimeoutBs);
  CHECK(tx.start(d.data(), d.size(), 2000000) == Status::Ok);  // a failed sender starts again
}

TEST(IsoTp, LongerThanCapacityIsAnsweredOverflow) {
  Link<64, 256> l;
  CHECK(l.configure(l.rx_config(), l.tx_config()));
  CHECK(l.transfer(pattern(64)));  // exactly the capacity fits
  l.rx.release();
  CHECK_FALSE(l.transfer(pattern(65)));
  CHECK(l.tx.state() == zi::TxState::Failed);
  CHECK(l.tx.error() == zi::Error::Overflow);
  CHECK(l.rx.take_error() == zi::Error::Overflow);
  BYTES_EQUAL(0x32, l.wire.back().frame.data[0]);  // FC.OVFLW
  UNSIGNED_LONGS_EQUAL(1, l.rx.statistics().overflows);
  UNSIGNED_LONGS_EQUAL(0, l.count(true, 2) - (64 - 6 + 6) / 7);  // no CF of the refused message
}

TEST(IsoTp, ConsecutiveFrameWithoutFirstFrameIsUnexpected) {
  zi::Receiver<64> rx;
  CHECK(rx.configure(Link<64, 64>::rx_config()) == Status::Ok);
  CHECK(rx.on_frame(frame(kReqId, {0x21, 1, 2, 3, 4, 5, 6, 7}), 0));
  CHECK(rx.take_error() == zi::Error::UnexpectedFrame);
  CHECK_FALSE(rx.has_message());
  zc::Frame fc;
  CHECK_FALSE(rx.take_flow_control(fc));
}

TEST(IsoTp, NewFirstFrameInterruptsAndReplacesTheReception) {
  zi::Receiver<64> rx;
  CHECK(rx.configure(Link<64, 64>::rx_config()) == Status::Ok);
  CHECK(rx.on_frame(frame(kReqId, {0x10, 20, 1, 2, 3, 4, 5, 6}), 0));
  CHECK(rx.on_frame(frame(kReqId, {0x21, 7, 8, 9, 10, 11, 12, 13}), 10));
  CHECK(rx.on_frame(frame(kReqId, {0x10, 9, 0xA, 0xB, 0xC, 0xD, 0xE, 0xF}), 20));
  CHECK(rx.take_error() == zi::Error::Interrupted);
  CHECK(rx.on_frame(frame(kReqId, {0x21, 0x10, 0x11, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC}), 30));
  CHECK(rx.has_message());
  const std::uint8_t want[9] = {0xA, 0xB, 0xC, 0xD, 0xE, 0xF, 0x10, 0x11, 0xCC};
  UNSIGNED_LONGS_EQUAL(9, rx.message_size());
  MEMCMP_EQUAL(want, rx.message(), 8);
  UNSIGNED_LONGS_EQUAL(1, rx.statistics().interrupted);
  // a single frame interrupts too
  rx.release();
  CHECK(rx.on_frame(frame(kReqId, {0x10, 20, 1, 2, 3, 4, 5, 6}), 40));
  CHECK(rx.on_frame(frame(kReqId, {0x02, 0x55, 0x66}), 50));
  CHECK(rx.take_error() == zi::Error::Interrupted);
  UNSIGNED_LONGS_EQUAL(2, rx.message_size());
}

TEST(IsoTp, MalformedFramesAreBadFramesAndOtherIdsAreNotConsumed) {
  zi::Receiver<64> rx;
  CHECK(rx.configure(Link<64, 64>::rx_config()) == Status::Ok);
  const zc::Frame bad[] = {
      frame(kReqId, {0x00, 1, 2}),                    // SF length 0 (CAN FD escape, not on classic CAN)
      frame(kReqId, {0x08, 1, 2, 3, 4, 5, 6, 7}),     // SF length 8
      frame(kReqId, {0x07, 1, 2, 3, 4}),              // SF length 7 in a DLC 5 frame
      frame(kReqId, {0x10, 7, 1, 2, 3, 4, 5, 6}),     // FF length 7 fits a SF
      frame(kReqId, {0x10, 20, 1, 2, 3, 4, 5}),       // FF with DLC 7
      frame(kReqId, {0x10, 0, 0, 0, 0x0F, 0xFF, 1, 2}),  // 32-bit FF length 4095 (must use 12 bits)
      frame(kReqId, {0x45, 1, 2, 3, 4, 5, 6, 7}),     // reserved PCI type 4
      frame(kReqId, {}),                              // DLC 0
  };
  for (const zc::Frame& f : bad) {
    CHECK(rx.on_frame(f, 0));
    CHECK(rx.take_error() == zi::Error::BadFrame);
    CHECK_FALSE(rx.has_message());
    CHECK_FALSE(rx.receiving());
  }
  UNSIGNED_LONGS_EQUAL(8, rx.statistics().bad_frames);
  CHECK_FALSE(rx.on_frame(frame(0x6A1, {0x01, 1}), 0));
  zc::Frame ext = frame(kReqId, {0x01, 1});
  ext.extended = true;
  CHECK_FALSE(rx.on_frame(ext, 0));
  // a short CF in the middle of a message abandons it
  CHECK(rx.on_frame(frame(kReqId, {0x10, 30, 1, 2, 3, 4, 5, 6}), 0));
  CHECK(rx.on_frame(frame(kReqId, {0x21, 1, 2, 3}), 1));
  CHECK(rx.take_error() == zi::Error::BadFrame);
  CHECK_FALSE(rx.receiving());
}

TEST(IsoTp, FlowControlWaitDelaysThenContinuesAndTooManyWaitsFail) {
  zi::Sender<64> tx;
  zi::TxConfig c = Link<64, 64>::tx_config();
  c.max_wait_frames = 2;
  CHECK(tx.configure(c) == Status::Ok);
  const std::vector<std::uint8_t> d = pattern(20);
  CHECK(tx.start(d.data(), d.size(), 0) == Status::Ok);
  zc::Frame f;
  CHECK(tx.next_frame(0, f));
  CHECK(tx.on_frame(frame(kFcId, {0x31, 0, 0}), 900000));  // WAIT restarts N_Bs
  tx.poll(1500000);
  CHECK(tx.state() == zi::TxState::WaitFlowControl);
  CHECK_FALSE(tx.next_frame(1500000, f));
  CHECK(tx.on_frame(frame(kFcId, {0x30, 0, 0}), 1600000));
  CHECK(tx.next_frame(1600000, f));
  BYTES_EQUAL(0x21, f.data[0]);
  CHECK(tx.next_frame(1600000, f));
  BYTES_EQUAL(0x22, f.data[0]);
  CHECK(tx.state() == zi::TxState::Done);
  CHECK(tx.start(d.data(), d.size(), 2000000) == Status::Ok);
  CHECK(tx.next_frame(2000000, f));
  for (int i = 0; i < 3; ++i) CHECK(tx.on_frame(frame(kFcId, {0x31, 0, 0}), 2000001 + i));
  CHECK(tx.state() == zi::TxState::Failed);
  CHECK(tx.error() == zi::Error::WaitLimit);
  CHECK(tx.start(d.data(), d.size(), 3000000) == Status::Ok);
  CHECK(tx.next_frame(3000000, f));
  CHECK(tx.on_frame(frame(kFcId, {0x35, 0, 0}), 3000001));  // reserved flow status
  CHECK(tx.error() == zi::Error::BadFrame);
}

TEST(IsoTp, UnreleasedMessageMakesTheReceiverBusy) {
  Link<64, 64> l;
  CHECK(l.configure(l.rx_config(), l.tx_config()));
  CHECK(l.transfer(pattern(30, 1)));
  CHECK_FALSE(l.transfer(pattern(30, 2)));
  CHECK(l.tx.error() == zi::Error::Overflow);  // FC.OVFLW: the sender gives up at once
  CHECK(l.rx.take_error() == zi::Error::Busy);
  CHECK(l.rx.on_frame(frame(kReqId, {0x01, 9}), l.t_us));
  CHECK(l.rx.take_error() == zi::Error::Busy);
  const std::vector<std::uint8_t> first = pattern(30, 1);
  CHECK(std::equal(first.begin(), first.end(), l.rx.message()));  // the held message is intact
  l.rx.release();
  CHECK(l.transfer(pattern(30, 3)));
}

TEST(IsoTp, UnpaddedFramesBothWays) {
  Link<64, 64> l;
  zi::RxConfig r = l.rx_config();
  r.pad_flow_control = false;
  zi::TxConfig t = l.tx_config();
  t.pad = false;
  CHECK(l.configure(r, t));
  CHECK(l.transfer(pattern(17)));  // FF (6) + CF (7) + CF (4)
  UNSIGNED_LONGS_EQUAL(4, l.wire.size());
  UNSIGNED_LONGS_EQUAL(3, l.wire[1].frame.len);  // FC
  UNSIGNED_LONGS_EQUAL(5, l.wire[3].frame.len);  // last CF: PCI + 4 bytes
  l.rx.release();
  CHECK(l.transfer(pattern(3)));
  UNSIGNED_LONGS_EQUAL(4, l.wire.back().frame.len);
}

TEST(IsoTp, EscapedFirstFrameLengthBeyond4095) {
  Link<5000, 5000> l;
  CHECK(l.configure(l.rx_config(8, 0), l.tx_config()));
  CHECK(l.transfer(pattern(4500)));
  const std::uint8_t ff[6] = {0x10, 0x00, 0x00, 0x00, 0x11, 0x94};  // 4500 = 0x1194
  MEMCMP_EQUAL(ff, l.wire[0].frame.data.data(), 6);
}

TEST(IsoTp, RandomisedLengthsBlockSizesAndStmin) {
  std::uint32_t s = 99;
  auto rnd = [&s](std::uint32_t n) {
    s = s * 1664525U + 1013904223U;
    return (s >> 8) % n;
  };
  for (int rep = 0; rep < 200; ++rep) {
    Link<600, 600> l;
    l.step_us = 100;
    const std::uint8_t bs = static_cast<std::uint8_t>(rnd(5) == 0 ? 0 : rnd(20));
    const std::int64_t st = rnd(3) == 0 ? static_cast<std::int64_t>(rnd(2000)) : 0;
    CHECK(l.configure(l.rx_config(bs, st), l.tx_config()));
    const std::size_t n = 1 + rnd(600);
    CHECK(l.transfer(pattern(n, static_cast<std::uint32_t>(rep))));
    const std::size_t cfs = n <= 7 ? 0 : (n - 6 + 6) / 7;
    UNSIGNED_LONGS_EQUAL(cfs, l.count(true, 2));
    UNSIGNED_LONGS_EQUAL(n <= 7 ? 0 : (bs == 0 ? 1 : 1 + (cfs - 1) / bs), l.count(false, 3));
  }
}

TEST(IsoTp, ARouteMessageCrossesWholeAndDecodes) {
  namespace zr = ztrack::route;
  zr::RouteRaw r{};
  r.route_id = 5;
  r.kappa_max_1e6_per_m = 200000;
  r.sigma_max_1e6_per_m2 = 50000;
  r.speed_mm_s = 5000;
  r.n_waypoints = zr::kMaxWaypoints;
  for (std::size_t i = 0; i < zr::kMaxWaypoints; ++i) r.waypoints[i].x_mm = static_cast<std::int32_t>(i * 10000);
  std::vector<std::uint8_t> m(zr::kMaxMessageBytes);
  std::size_t n = 0;
  CHECK(zr::encode_route(r, 3, m.data(), m.size(), n) == zr::RouteResult::Accepted);
  Link<512, 512> l;
  CHECK(l.configure(l.rx_config(8, 1000), l.tx_config()));
  CHECK(l.transfer(m));
  zr::RouteRaw back{};
  std::uint32_t fv = 0;
  CHECK(zr::decode_route(l.rx.message(), l.rx.message_size(), back, fv) == zr::RouteResult::Accepted);
  UNSIGNED_LONGS_EQUAL(5, back.route_id);
  UNSIGNED_LONGS_EQUAL(150000, back.waypoints[15].x_mm);
  UNSIGNED_LONGS_EQUAL(3, fv);
}
