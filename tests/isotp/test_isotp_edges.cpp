// Edge cases of the ISO-TP (ISO 15765-2) sender and receiver, driven frame by frame with
// explicit time: every configure() refusal field by field, 29-bit ids, a flow control on the
// receiver's own id, the exact content of the flow-control frames, N_Cr / N_Bs at exactly the
// limit vs one microsecond after, block-size boundaries, reserved STmin values (127 ms), a
// malformed flow control, and start() while a transmission is in progress.
#include <cstdint>
#include <initializer_list>

#include "ztrack/isotp/isotp_rx.hpp"
#include "ztrack/isotp/isotp_tx.hpp"
#include "ztrack/status.hpp"
#include "CppUTest/TestHarness.h"

namespace {

namespace zi = ztrack::isotp;
namespace zc = ztrack::can;
using ztrack::Status;

constexpr std::uint32_t kReqId = 0x6A0;
constexpr std::uint32_t kFcId = 0x6A8;

// One instantiation of each template in this file (see gcov note in the helper brief).
using Rx = zi::Receiver<64>;
using Tx = zi::Sender<64>;

zi::RxConfig rx_config(std::uint8_t bs = 0, std::int64_t stmin_us = 0) {
  zi::RxConfig c;
  c.rx_id = kReqId;
  c.fc_id = kFcId;
  c.block_size = bs;
  c.stmin_us = stmin_us;
  return c;
}

zi::TxConfig tx_config() {
  zi::TxConfig c;
  c.tx_id = kReqId;
  c.fc_id = kFcId;
  return c;
}

/// A frame on id with the given bytes (DLC = their count).
zc::Frame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes, bool extended = false) {
  zc::Frame f{};
  f.id = id;
  f.extended = extended;
  for (std::uint8_t b : bytes) {
    if (f.len < 8) f.data[f.len++] = b;
  }
  return f;
}

/// bytes 0, 1, ..., n-1 (offset by base).
void fill(std::uint8_t* d, std::size_t n, std::uint8_t base = 0) {
  for (std::size_t i = 0; i < n; ++i) d[i] = static_cast<std::uint8_t>(base + i);
}

/// Sender configured with tx_config(), started on 20 bytes at t, FF taken: waits for a flow control.
void sender_waiting_fc(Tx& tx, std::int64_t t, zc::Frame& ff) {
  std::uint8_t d[20];
  fill(d, 20);
  CHECK(tx.start(d, 20, t) == Status::Ok);
  CHECK(tx.next_frame(t, ff));
  CHECK(tx.state() == zi::TxState::WaitFlowControl);
}

}  // namespace

TEST_GROUP(IsoTpEdges){};

// ---------------------------------------------------------------- receiver

// Receiver configure(): each invalid field alone is refused (11-bit id range, fc_id range, equal ids,
// N_Cr <= 0, STmin outside [0, 127 ms]) and the bounds themselves are accepted.
TEST(IsoTpEdges, RxConfigureRefusesEachFieldAtItsBound) {
  Rx rx;
  zi::RxConfig c = rx_config();
  c.rx_id = 0x7FF;
  CHECK(rx.configure(c) == Status::Ok);
  c = rx_config();
  c.fc_id = 0x7FF;
  CHECK(rx.configure(c) == Status::Ok);
  c.fc_id = 0x800;
  CHECK(rx.configure(c) == Status::InvalidArgument);
  c = rx_config();
  c.rx_id = 0x800;
  CHECK(rx.configure(c) == Status::InvalidArgument);
  c = rx_config();
  c.fc_id = kReqId;
  CHECK(rx.configure(c) == Status::InvalidArgument);
  c = rx_config();
  c.n_cr_us = 1;
  CHECK(rx.configure(c) == Status::Ok);
  c.n_cr_us = -1;
  CHECK(rx.configure(c) == Status::InvalidArgument);
  c = rx_config();
  c.stmin_us = 0;
  CHECK(rx.configure(c) == Status::Ok);
  c.stmin_us = -1;
  CHECK(rx.configure(c) == Status::InvalidArgument);
  c.stmin_us = 127000;
  CHECK(rx.configure(c) == Status::Ok);
  c.stmin_us = 127001;
  CHECK(rx.configure(c) == Status::InvalidArgument);
}

// A refused configure() leaves the previous configuration (and its reception) in force.
TEST(IsoTpEdges, RxRefusedConfigureKeepsThePreviousOne) {
  Rx rx;
  CHECK(rx.configure(rx_config(3, 5000)) == Status::Ok);
  CHECK(rx.on_frame(frame(kReqId, {0x10, 20, 1, 2, 3, 4, 5, 6}), 0));
  zi::RxConfig bad = rx_config();
  bad.stmin_us = -1;
  CHECK(rx.configure(bad) == Status::InvalidArgument);
  UNSIGNED_LONGS_EQUAL(kReqId, rx.config().rx_id);
  BYTES_EQUAL(3, rx.config().block_size);
  LONGS_EQUAL(5000, rx.config().stmin_us);
  CHECK(rx.receiving());
  UNSIGNED_LONGS_EQUAL(1, rx.statistics().frames);
}

// 29-bit ids: the 29-bit range is the limit for both ids, and an 11-bit value above 0x7FF is fine.
TEST(IsoTpEdges, RxExtendedIdRange) {
  Rx rx;
  zi::RxConfig c = rx_config();
  c.extended_ids = true;
  c.rx_id = 0x1FFFFFFF;
  c.fc_id = 0x18DAF100;
  CHECK(rx.configure(c) == Status::Ok);
  c.rx_id = 0x20000000;
  CHECK(rx.configure(c) == Status::InvalidArgument);
  c.rx_id = 0x800;
  c.fc_id = 0x20000000;
  CHECK(rx.configure(c) == Status::InvalidArgument);
  c.fc_id = 0x1FFFFFFF;
  CHECK(rx.configure(c) == Status::Ok);
}

// A 29-bit receiver consumes only extended frames on rx_id, and its flow control is an extended frame on fc_id.
TEST(IsoTpEdges, RxExtendedIdsReceiveAndAnswerExtended) {
  Rx rx;
  zi::RxConfig c = rx_config();
  c.extended_ids = true;
  c.rx_id = 0x18DA10F1;
  c.fc_id = 0x18DAF110;
  CHECK(rx.configure(c) == Status::Ok);
  CHECK_FALSE(rx.on_frame(frame(0x18DA10F1, {0x01, 0xAA}, false), 0));  // same number, 11-bit format
  CHECK_FALSE(rx.on_frame(frame(0x18DA10F2, {0x01, 0xAA}, true), 0));   // other extended id
  UNSIGNED_LONGS_EQUAL(0, rx.statistics().frames);
  CHECK(rx.on_frame(frame(0x18DA10F1, {0x10, 9, 1, 2, 3, 4, 5, 6}, true), 10));
  zc::Frame fc;
  CHECK(rx.take_flow_control(fc));
  CHECK(fc.extended);
  UNSIGNED_LONGS_EQUAL(0x18DAF110, fc.id);
  BYTES_EQUAL(0x30, fc.data[0]);
  CHECK(rx.on_frame(frame(0x18DA10F1, {0x21, 7, 8, 9}, true), 20));
  CHECK(rx.has_message());
  UNSIGNED_LONGS_EQUAL(9, rx.message_size());
  const std::uint8_t want[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  MEMCMP_EQUAL(want, rx.message(), 9);
}

// A flow-control frame on rx_id is for a sender sharing the id: consumed and counted, but neither an
// error nor a change to the reception in progress (ISO 15765-2 leaves it to the sender side).
TEST(IsoTpEdges, RxFlowControlOnOwnIdIsConsumedAndIgnored) {
  Rx rx;
  CHECK(rx.configure(rx_config()) == Status::Ok);
  CHECK(rx.on_frame(frame(kReqId, {0x30, 0, 0}), 0));  // idle
  CHECK(rx.take_error() == zi::Error::None);
  CHECK(rx.on_frame(frame(kReqId, {0x10, 10, 1, 2, 3, 4, 5, 6}), 0));
  zc::Frame fc;
  CHECK(rx.take_flow_control(fc));
  CHECK(rx.on_frame(frame(kReqId, {0x32, 0, 0}), 5));  // even an OVFLW
  CHECK(rx.receiving());
  CHECK(rx.take_error() == zi::Error::None);
  CHECK_FALSE(rx.take_flow_control(fc));
  CHECK(rx.on_frame(frame(kReqId, {0x21, 7, 8, 9, 10}), 10));  // SN 1 still expected
  CHECK(rx.has_message());
  UNSIGNED_LONGS_EQUAL(10, rx.message_size());
  UNSIGNED_LONGS_EQUAL(4, rx.statistics().frames);
  UNSIGNED_LONGS_EQUAL(0, rx.statistics().bad_frames + rx.statistics().unexpected + rx.statistics().interrupted);
}

// message_size() is 0 when no message is held: before any, during a reception, and after release().
TEST(IsoTpEdges, RxMessageSizeIsZeroWithoutMessage) {
  Rx rx;
  CHECK(rx.configure(rx_config()) == Status::Ok);
  CHECK_FALSE(rx.has_message());
  UNSIGNED_LONGS_EQUAL(0, rx.message_size());
  CHECK(rx.on_frame(frame(kReqId, {0x10, 10, 1, 2, 3, 4, 5, 6}), 0));
  UNSIGNED_LONGS_EQUAL(0, rx.message_size());
  CHECK(rx.on_frame(frame(kReqId, {0x21, 7, 8, 9, 10}), 1));
  UNSIGNED_LONGS_EQUAL(10, rx.message_size());
  rx.release();
  CHECK_FALSE(rx.has_message());
  UNSIGNED_LONGS_EQUAL(0, rx.message_size());
  UNSIGNED_LONGS_EQUAL(64, Rx::capacity());
}

// Flow-control bytes: CTS carries BS and the coded STmin (500 us -> 0xF5, 127 ms -> 0x7F), padded FC
// uses the configured padding byte; unpadded FC has DLC 3 and zeros beyond; OVFLW carries BS 0, STmin 0.
TEST(IsoTpEdges, RxFlowControlFrameBytes) {
  Rx rx;
  zi::RxConfig c = rx_config(5, 500);
  c.padding = 0x55;
  CHECK(rx.configure(c) == Status::Ok);
  CHECK(rx.on_frame(frame(kReqId, {0x10, 30, 1, 2, 3, 4, 5, 6}), 0));
  zc::Frame fc;
  CHECK(rx.take_flow_control(fc));
  CHECK_FALSE(rx.take_flow_control(fc));  // taken once
  UNSIGNED_LONGS_EQUAL(kFcId, fc.id);
  CHECK_FALSE(fc.extended);
  UNSIGNED_LONGS_EQUAL(8, fc.len);
  const std::uint8_t cts[8] = {0x30, 5, 0xF5, 0x55, 0x55, 0x55, 0x55, 0x55};
  MEMCMP_EQUAL(cts, fc.data.data(), 8);
  // FF of 65 bytes > capacity 64: OVFLW (the FF interrupts the reception first)
  CHECK(rx.on_frame(frame(kReqId, {0x10, 65, 1, 2, 3, 4, 5, 6}), 1));
  CHECK(rx.take_error() == zi::Error::Interrupted);
  CHECK(rx.take_flow_control(fc));
  const std::uint8_t ovf[8] = {0x32, 0, 0, 0x55, 0x55, 0x55, 0x55, 0x55};
  MEMCMP_EQUAL(ovf, fc.data.data(), 8);
  UNSIGNED_LONGS_EQUAL(1, rx.statistics().overflows);
  UNSIGNED_LONGS_EQUAL(2, rx.statistics().flow_controls);

  c = rx_config(0, 127000);
  c.pad_flow_control = false;
  CHECK(rx.configure(c) == Status::Ok);
  CHECK(rx.on_frame(frame(kReqId, {0x10, 64, 1, 2, 3, 4, 5, 6}), 0));  // exactly the capacity: accepted
  CHECK(rx.take_flow_control(fc));
  UNSIGNED_LONGS_EQUAL(3, fc.len);
  const std::uint8_t cts2[8] = {0x30, 0, 0x7F, 0, 0, 0, 0, 0};
  MEMCMP_EQUAL(cts2, fc.data.data(), 8);
  CHECK(rx.receiving());
}

// First-frame length bounds: 8 is the smallest valid 12-bit length (7 fits a SF: BadFrame); the 32-bit
// escape with 4096 (the smallest valid escaped length) above the capacity is answered OVFLW.
TEST(IsoTpEdges, RxFirstFrameLengthBounds) {
  Rx rx;
  CHECK(rx.configure(rx_config()) == Status::Ok);
  zc::Frame fc;
  CHECK(rx.on_frame(frame(kReqId, {0x10, 7, 1, 2, 3, 4, 5, 6}), 0));
  CHECK(rx.take_error() == zi::Error::BadFrame);
  CHECK_FALSE(rx.take_flow_control(fc));  // no FC for a malformed FF
  CHECK(rx.on_frame(frame(kReqId, {0x10, 0, 0, 0, 0x10, 0x00, 1, 2}), 0));  // 32-bit length 4096
  CHECK(rx.take_error() == zi::Error::Overflow);
  CHECK(rx.take_flow_control(fc));
  BYTES_EQUAL(0x32, fc.data[0]);
  CHECK_FALSE(rx.receiving());
  CHECK(rx.on_frame(frame(kReqId, {0x10, 8, 1, 2, 3, 4, 5, 6}), 0));
  CHECK(rx.take_error() == zi::Error::None);
  CHECK(rx.take_flow_control(fc));
  BYTES_EQUAL(0x30, fc.data[0]);
  CHECK(rx.on_frame(frame(kReqId, {0x21, 7, 8}), 1));  // last CF may be short: DLC 1 + 2
  CHECK(rx.has_message());
  UNSIGNED_LONGS_EQUAL(8, rx.message_size());
  const std::uint8_t want[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  MEMCMP_EQUAL(want, rx.message(), 8);
}

// Single-frame lengths: SF_DL 0 and 8..15 are malformed on classic CAN; 7 in a DLC-8 frame is valid.
TEST(IsoTpEdges, RxSingleFrameLengthNibble) {
  Rx rx;
  CHECK(rx.configure(rx_config()) == Status::Ok);
  for (unsigned n = 8; n <= 15; ++n) {
    CHECK(rx.on_frame(frame(kReqId, {static_cast<std::uint8_t>(n), 1, 2, 3, 4, 5, 6, 7}), 0));
    CHECK(rx.take_error() == zi::Error::BadFrame);
  }
  CHECK(rx.on_frame(frame(kReqId, {0x00, 1, 2, 3, 4, 5, 6, 7}), 0));
  CHECK(rx.take_error() == zi::Error::BadFrame);
  UNSIGNED_LONGS_EQUAL(9, rx.statistics().bad_frames);
  CHECK_FALSE(rx.has_message());
  CHECK(rx.on_frame(frame(kReqId, {0x07, 1, 2, 3, 4, 5, 6, 7}), 0));
  CHECK(rx.has_message());
  UNSIGNED_LONGS_EQUAL(7, rx.message_size());
  CHECK(rx.take_error() == zi::Error::None);
}

// Reserved PCI types 4..15 are BadFrame; during a reception such a frame is ignored as ISO 15765-2
// requires for an unknown N_PCI (the reception continues and completes), only the error is reported.
TEST(IsoTpEdges, RxReservedPciTypesAreBadFramesAndDoNotAbandon) {
  Rx rx;
  CHECK(rx.configure(rx_config()) == Status::Ok);
  CHECK(rx.on_frame(frame(kReqId, {0x10, 10, 1, 2, 3, 4, 5, 6}), 0));
  for (unsigned type = 4; type <= 15; ++type) {
    CHECK(rx.on_frame(frame(kReqId, {static_cast<std::uint8_t>(type << 4), 0xEE, 0xEE}), 1));
    CHECK(rx.take_error() == zi::Error::BadFrame);
    CHECK(rx.receiving());
  }
  UNSIGNED_LONGS_EQUAL(12, rx.statistics().bad_frames);
  CHECK(rx.on_frame(frame(kReqId, {0x21, 7, 8, 9, 10}), 2));
  CHECK(rx.has_message());
  const std::uint8_t want[10] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  MEMCMP_EQUAL(want, rx.message(), 10);
}

// Wrong sequence number on the first CF (0 or 2 instead of 1) abandons the reception: SequenceError.
TEST(IsoTpEdges, RxFirstConsecutiveFrameMustCarrySnOne) {
  Rx rx;
  CHECK(rx.configure(rx_config()) == Status::Ok);
  for (std::uint8_t pci : {std::uint8_t{0x20}, std::uint8_t{0x22}}) {
    CHECK(rx.on_frame(frame(kReqId, {0x10, 20, 1, 2, 3, 4, 5, 6}), 0));
    CHECK(rx.on_frame(frame(kReqId, {pci, 7, 8, 9, 10, 11, 12, 13}), 1));
    CHECK(rx.take_error() == zi::Error::SequenceError);
    CHECK_FALSE(rx.receiving());
  }
  UNSIGNED_LONGS_EQUAL(2, rx.statistics().sequence_errors);
  CHECK_FALSE(rx.has_message());
}

// N_Cr counts from the FF (its FC goes at once) and then from each CF: fresh at exactly n_cr_us,
// abandoned one microsecond later; poll() while idle does nothing.
TEST(IsoTpEdges, RxNcrExactlyAtTheLimitFromFirstAndConsecutiveFrames) {
  Rx rx;
  zi::RxConfig c = rx_config();
  c.n_cr_us = 5000;
  CHECK(rx.configure(c) == Status::Ok);
  rx.poll(1000000000);  // idle
  CHECK(rx.take_error() == zi::Error::None);
  CHECK(rx.on_frame(frame(kReqId, {0x10, 30, 1, 2, 3, 4, 5, 6}), 1000));
  rx.poll(6000);
  CHECK(rx.receiving());
  CHECK(rx.on_frame(frame(kReqId, {0x21, 7, 8, 9, 10, 11, 12, 13}), 6000));  // at the limit: accepted
  CHECK(rx.take_error() == zi::Error::None);
  rx.poll(11000);
  CHECK(rx.receiving());
  CHECK(rx.take_error() == zi::Error::None);
  rx.poll(11001);
  CHECK_FALSE(rx.receiving());
  CHECK(rx.take_error() == zi::Error::TimeoutCr);
  UNSIGNED_LONGS_EQUAL(1, rx.statistics().timeouts);
  rx.poll(20000);  // once only
  UNSIGNED_LONGS_EQUAL(1, rx.statistics().timeouts);
  CHECK(rx.on_frame(frame(kReqId, {0x22, 14, 15, 16, 17, 18, 19, 20}), 11002));  // rest of it: unexpected
  CHECK(rx.take_error() == zi::Error::UnexpectedFrame);
}

// Block size 2: an FC after every 2nd CF, but none when the message completes exactly on a block boundary.
TEST(IsoTpEdges, RxBlockSizeFlowControlsAndNoneAfterTheLastFrame) {
  Rx rx;
  CHECK(rx.configure(rx_config(2, 0)) == Status::Ok);
  zc::Frame fc;
  // 34 bytes = FF 6 + 4 CFs of 7: FC after FF, after CF2, and none after CF4 (the last)
  CHECK(rx.on_frame(frame(kReqId, {0x10, 34, 0, 1, 2, 3, 4, 5}), 0));
  CHECK(rx.take_flow_control(fc));
  std::uint8_t b = 6;
  for (std::uint8_t sn = 1; sn <= 4; ++sn) {
    zc::Frame cf = frame(kReqId, {static_cast<std::uint8_t>(0x20 | sn)});
    for (int i = 0; i < 7; ++i) cf.data[cf.len++] = b++;
    CHECK(rx.on_frame(cf, sn));
    CHECK_EQUAL(sn == 2, rx.take_flow_control(fc));
    if (sn == 2) BYTES_EQUAL(2, fc.data[1]);
  }
  CHECK(rx.has_message());
  UNSIGNED_LONGS_EQUAL(34, rx.message_size());
  for (std::size_t i = 0; i < 34; ++i) BYTES_EQUAL(i, rx.message()[i]);
  UNSIGNED_LONGS_EQUAL(2, rx.statistics().flow_controls);
}

// An SF during a reception abandons it even when the SF itself is malformed: first error Interrupted,
// the bad SF counted, nothing delivered.
TEST(IsoTpEdges, RxMalformedSingleFrameStillInterrupts) {
  Rx rx;
  CHECK(rx.configure(rx_config()) == Status::Ok);
  CHECK(rx.on_frame(frame(kReqId, {0x10, 20, 1, 2, 3, 4, 5, 6}), 0));
  CHECK(rx.on_frame(frame(kReqId, {0x00, 1}), 1));
  CHECK(rx.take_error() == zi::Error::Interrupted);
  CHECK_FALSE(rx.receiving());
  CHECK_FALSE(rx.has_message());
  UNSIGNED_LONGS_EQUAL(1, rx.statistics().interrupted);
  UNSIGNED_LONGS_EQUAL(1, rx.statistics().bad_frames);
}

// ---------------------------------------------------------------- sender

// Sender configure(): each invalid field alone is refused (ids beyond 11 / 29 bits, equal ids,
// N_Bs <= 0, negative separation); the bounds themselves are accepted.
TEST(IsoTpEdges, TxConfigureRefusesEachFieldAtItsBound) {
  Tx tx;
  zi::TxConfig c = tx_config();
  c.tx_id = 0x7FF;
  CHECK(tx.configure(c) == Status::Ok);
  c.tx_id = 0x800;
  CHECK(tx.configure(c) == Status::InvalidArgument);
  c = tx_config();
  c.fc_id = 0x7FF;
  CHECK(tx.configure(c) == Status::Ok);
  c.fc_id = 0x800;
  CHECK(tx.configure(c) == Status::InvalidArgument);
  c = tx_config();
  c.fc_id = c.tx_id;
  CHECK(tx.configure(c) == Status::InvalidArgument);
  c = tx_config();
  c.n_bs_us = 1;
  CHECK(tx.configure(c) == Status::Ok);
  c.n_bs_us = 0;
  CHECK(tx.configure(c) == Status::InvalidArgument);
  c = tx_config();
  c.min_separation_us = 0;
  CHECK(tx.configure(c) == Status::Ok);
  c.min_separation_us = -1;
  CHECK(tx.configure(c) == Status::InvalidArgument);
  c = tx_config();
  c.extended_ids = true;
  c.tx_id = 0x1FFFFFFF;
  c.fc_id = 0x800;
  CHECK(tx.configure(c) == Status::Ok);
  c.tx_id = 0x20000000;
  CHECK(tx.configure(c) == Status::InvalidArgument);
  c.tx_id = 0x18DA10F1;
  c.fc_id = 0x20000000;
  CHECK(tx.configure(c) == Status::InvalidArgument);
}

// start() is NotReady while Sending (not yet handed out) and while waiting for FC; null data is
// InvalidArgument; after Done it starts again.
TEST(IsoTpEdges, TxStartRefusedWhileInProgress) {
  Tx tx;
  CHECK(tx.configure(tx_config()) == Status::Ok);
  std::uint8_t d[20];
  fill(d, 20);
  CHECK(tx.start(nullptr, 5, 0) == Status::InvalidArgument);
  CHECK(tx.state() == zi::TxState::Idle);
  CHECK(tx.start(d, 3, 0) == Status::Ok);
  CHECK(tx.state() == zi::TxState::Sending);
  CHECK(tx.start(d, 4, 0) == Status::NotReady);
  zc::Frame f;
  CHECK(tx.next_frame(0, f));
  BYTES_EQUAL(0x03, f.data[0]);  // the first message, not the refused one
  CHECK(tx.state() == zi::TxState::Done);
  CHECK(tx.start(d, 20, 10) == Status::Ok);
  CHECK(tx.next_frame(10, f));
  CHECK(tx.state() == zi::TxState::WaitFlowControl);
  CHECK(tx.start(d, 4, 10) == Status::NotReady);
  CHECK(tx.state() == zi::TxState::WaitFlowControl);
  tx.abort();
  CHECK(tx.state() == zi::TxState::Idle);
  CHECK(tx.start(d, 4, 20) == Status::Ok);
}

// on_frame() consumes only frames on fc_id in the configured id format; unconfigured it consumes nothing.
TEST(IsoTpEdges, TxOnFrameFiltersIdAndFormat) {
  Tx tx;
  CHECK_FALSE(tx.on_frame(frame(kFcId, {0x30, 0, 0}), 0));  // unconfigured
  CHECK(tx.configure(tx_config()) == Status::Ok);
  zc::Frame ff;
  sender_waiting_fc(tx, 0, ff);
  CHECK_FALSE(tx.on_frame(frame(kReqId, {0x30, 0, 0}), 1));        // its own id
  CHECK_FALSE(tx.on_frame(frame(kFcId + 1, {0x30, 0, 0}), 1));     // another id
  CHECK_FALSE(tx.on_frame(frame(kFcId, {0x30, 0, 0}, true), 1));   // extended format
  CHECK(tx.state() == zi::TxState::WaitFlowControl);
  CHECK(tx.on_frame(frame(kFcId, {0x30, 0, 0}), 1));
  CHECK(tx.state() == zi::TxState::Sending);
}

// A flow control shorter than 3 bytes, or a frame on fc_id with another PCI type, fails the
// transmission with BadFrame.
TEST(IsoTpEdges, TxMalformedFlowControlFails) {
  Tx tx;
  CHECK(tx.configure(tx_config()) == Status::Ok);
  zc::Frame ff;
  sender_waiting_fc(tx, 0, ff);
  CHECK(tx.on_frame(frame(kFcId, {0x30, 0}), 1));  // DLC 2
  CHECK(tx.state() == zi::TxState::Failed);
  CHECK(tx.error() == zi::Error::BadFrame);
  zc::Frame f;
  CHECK_FALSE(tx.next_frame(2, f));
  for (std::uint8_t pci : {std::uint8_t{0x00}, std::uint8_t{0x10}, std::uint8_t{0x20}, std::uint8_t{0x40}}) {
    sender_waiting_fc(tx, 10, ff);
    CHECK(tx.on_frame(frame(kFcId, {pci, 0, 0}), 11));
    CHECK(tx.state() == zi::TxState::Failed);
    CHECK(tx.error() == zi::Error::BadFrame);
  }
}

// A flow control arriving while Sending (not awaited) is consumed and ignored; so is one after Done.
TEST(IsoTpEdges, TxUnsolicitedFlowControlIgnored) {
  Tx tx;
  CHECK(tx.configure(tx_config()) == Status::Ok);
  zc::Frame ff;
  sender_waiting_fc(tx, 0, ff);
  CHECK(tx.on_frame(frame(kFcId, {0x30, 0, 0}), 1));
  CHECK(tx.state() == zi::TxState::Sending);
  CHECK(tx.on_frame(frame(kFcId, {0x32, 0, 0}), 1));  // an OVFLW now is not ours
  CHECK(tx.state() == zi::TxState::Sending);
  CHECK(tx.error() == zi::Error::None);
  zc::Frame f;
  CHECK(tx.next_frame(1, f));
  CHECK(tx.next_frame(1, f));
  CHECK(tx.state() == zi::TxState::Done);
  CHECK(tx.on_frame(frame(kFcId, {0x32, 0, 0}), 2));
  CHECK(tx.state() == zi::TxState::Done);
  CHECK(tx.error() == zi::Error::None);
}

// STmin from the FC: 0x7F = 127 ms, 0xF1 = 100 us, 0xF9 = 900 us, and every reserved value
// (0x80..0xF0, 0xFA..0xFF) is taken as 127 ms (ISO 15765-2): the 2nd CF is due exactly then, not 1 us before.
TEST(IsoTpEdges, TxStminFromFlowControlIncludingReservedValues) {
  Tx tx;
  CHECK(tx.configure(tx_config()) == Status::Ok);
  struct Case {
    std::uint8_t code;
    std::int64_t us;
  };
  const Case cases[] = {{0x00, 0},      {0x01, 1000},   {0x7F, 127000}, {0xF1, 100},    {0xF9, 900},
                        {0x80, 127000}, {0xA5, 127000}, {0xF0, 127000}, {0xFA, 127000}, {0xFF, 127000}};
  std::int64_t t = 0;
  for (const Case& k : cases) {
    zc::Frame f;
    sender_waiting_fc(tx, t, f);
    CHECK(tx.on_frame(frame(kFcId, {0x30, 0, k.code}), t + 7));
    CHECK(tx.next_frame(t + 7, f));  // CF1 at once
    BYTES_EQUAL(0x21, f.data[0]);
    LONGS_EQUAL(t + 7 + k.us, tx.next_due_us());
    if (k.us > 0) CHECK_FALSE(tx.next_frame(t + 7 + k.us - 1, f));
    CHECK(tx.next_frame(t + 7 + k.us, f));
    BYTES_EQUAL(0x22, f.data[0]);
    CHECK(tx.state() == zi::TxState::Done);
    t += 1000000;
  }
}

// The sender's own floor wins over a smaller STmin but not over a larger one (the larger applies).
TEST(IsoTpEdges, TxSeparationIsTheLargerOfStminAndFloor) {
  Tx tx;
  zi::TxConfig c = tx_config();
  c.min_separation_us = 3000;
  CHECK(tx.configure(c) == Status::Ok);
  zc::Frame f;
  sender_waiting_fc(tx, 0, f);
  CHECK(tx.on_frame(frame(kFcId, {0x30, 0, 0x02}), 0));  // 2 ms < 3 ms
  CHECK(tx.next_frame(0, f));
  LONGS_EQUAL(3000, tx.next_due_us());
  CHECK_FALSE(tx.next_frame(2999, f));
  CHECK(tx.state() == zi::TxState::Sending);
  tx.abort();
  sender_waiting_fc(tx, 100000, f);
  CHECK(tx.on_frame(frame(kFcId, {0x30, 0, 0x04}), 100000));  // 4 ms > 3 ms
  CHECK(tx.next_frame(100000, f));
  LONGS_EQUAL(104000, tx.next_due_us());
}

// FC block size 2: after 2 CFs the sender waits again; N_Bs runs from the 2nd CF: still waiting at exactly
// n_bs_us, TimeoutBs one microsecond later.
TEST(IsoTpEdges, TxBlockSizeWaitsAgainAndNbsRunsFromTheBlockEnd) {
  Tx tx;
  zi::TxConfig c = tx_config();
  c.n_bs_us = 2000;
  CHECK(tx.configure(c) == Status::Ok);
  std::uint8_t d[40];
  fill(d, 40);
  CHECK(tx.start(d, 40, 0) == Status::Ok);
  zc::Frame f;
  CHECK(tx.next_frame(0, f));
  CHECK(tx.on_frame(frame(kFcId, {0x30, 2, 0}), 100));
  CHECK(tx.next_frame(100, f));
  BYTES_EQUAL(0x21, f.data[0]);
  CHECK(tx.state() == zi::TxState::Sending);
  CHECK(tx.next_frame(300, f));
  BYTES_EQUAL(0x22, f.data[0]);
  CHECK(tx.state() == zi::TxState::WaitFlowControl);
  CHECK_FALSE(tx.next_frame(400, f));
  tx.poll(2300);
  CHECK(tx.state() == zi::TxState::WaitFlowControl);
  // a second block then the rest: CF3, CF4, wait, CF5 (last: 40 - 6 - 4*7 = 6 bytes)
  CHECK(tx.on_frame(frame(kFcId, {0x30, 2, 0}), 2300));
  CHECK(tx.next_frame(2300, f));
  BYTES_EQUAL(0x23, f.data[0]);
  CHECK(tx.next_frame(2300, f));
  BYTES_EQUAL(0x24, f.data[0]);
  CHECK(tx.state() == zi::TxState::WaitFlowControl);
  tx.poll(4300);
  CHECK(tx.state() == zi::TxState::WaitFlowControl);
  tx.poll(4301);
  CHECK(tx.state() == zi::TxState::Failed);
  CHECK(tx.error() == zi::Error::TimeoutBs);
}

// FC.WAIT restarts N_Bs at its arrival: fresh at exactly n_bs_us after it, TimeoutBs 1 us later.
TEST(IsoTpEdges, TxWaitRestartsNbsExactly) {
  Tx tx;
  zi::TxConfig c = tx_config();
  c.n_bs_us = 1000;
  CHECK(tx.configure(c) == Status::Ok);
  zc::Frame f;
  sender_waiting_fc(tx, 0, f);
  CHECK(tx.on_frame(frame(kFcId, {0x31, 0, 0}), 900));
  tx.poll(1900);
  CHECK(tx.state() == zi::TxState::WaitFlowControl);
  tx.poll(1901);
  CHECK(tx.state() == zi::TxState::Failed);
  CHECK(tx.error() == zi::Error::TimeoutBs);
}

// max_wait_frames 0: no FC.WAIT is allowed (N_WFTmax = 0), the first fails with WaitLimit; a CTS between
// WAITs resets the count (limit 1: WAIT, CTS, block end, WAIT is fine, a 2nd WAIT in a row fails).
TEST(IsoTpEdges, TxWaitLimitZeroAndResetByCts) {
  Tx tx;
  zi::TxConfig c = tx_config();
  c.max_wait_frames = 0;
  CHECK(tx.configure(c) == Status::Ok);
  zc::Frame f;
  sender_waiting_fc(tx, 0, f);
  CHECK(tx.on_frame(frame(kFcId, {0x31, 0, 0}), 1));
  CHECK(tx.state() == zi::TxState::Failed);
  CHECK(tx.error() == zi::Error::WaitLimit);

  c.max_wait_frames = 1;
  CHECK(tx.configure(c) == Status::Ok);
  CHECK(tx.error() == zi::Error::None);
  std::uint8_t d[30];
  fill(d, 30);
  CHECK(tx.start(d, 30, 0) == Status::Ok);
  CHECK(tx.next_frame(0, f));
  CHECK(tx.on_frame(frame(kFcId, {0x31, 0, 0}), 1));
  CHECK(tx.state() == zi::TxState::WaitFlowControl);
  CHECK(tx.on_frame(frame(kFcId, {0x30, 1, 0}), 2));  // CTS, BS 1
  CHECK(tx.next_frame(2, f));
  CHECK(tx.state() == zi::TxState::WaitFlowControl);
  CHECK(tx.on_frame(frame(kFcId, {0x31, 0, 0}), 3));  // count restarted: allowed
  CHECK(tx.state() == zi::TxState::WaitFlowControl);
  CHECK(tx.on_frame(frame(kFcId, {0x31, 0, 0}), 4));
  CHECK(tx.state() == zi::TxState::Failed);
  CHECK(tx.error() == zi::Error::WaitLimit);
}

// 29-bit sender, unpadded: frames are extended on tx_id; SF DLC = 1 + n with zeros beyond; FF DLC 8;
// last CF DLC 1 + remainder; the flow control must be extended too.
TEST(IsoTpEdges, TxExtendedUnpaddedFrames) {
  Tx tx;
  zi::TxConfig c = tx_config();
  c.extended_ids = true;
  c.tx_id = 0x18DA10F1;
  c.fc_id = 0x18DAF110;
  c.pad = false;
  CHECK(tx.configure(c) == Status::Ok);
  std::uint8_t d[10];
  fill(d, 10, 0x40);
  CHECK(tx.start(d, 3, 0) == Status::Ok);
  zc::Frame f;
  CHECK(tx.next_frame(0, f));
  CHECK(f.extended);
  UNSIGNED_LONGS_EQUAL(0x18DA10F1, f.id);
  UNSIGNED_LONGS_EQUAL(4, f.len);
  const std::uint8_t sf[8] = {0x03, 0x40, 0x41, 0x42, 0, 0, 0, 0};
  MEMCMP_EQUAL(sf, f.data.data(), 8);
  CHECK(tx.start(d, 10, 10) == Status::Ok);
  CHECK(tx.next_frame(10, f));
  UNSIGNED_LONGS_EQUAL(8, f.len);
  const std::uint8_t ff[8] = {0x10, 10, 0x40, 0x41, 0x42, 0x43, 0x44, 0x45};
  MEMCMP_EQUAL(ff, f.data.data(), 8);
  CHECK_FALSE(tx.on_frame(frame(0x18DAF110, {0x30, 0, 0}, false), 11));
  CHECK(tx.state() == zi::TxState::WaitFlowControl);
  CHECK(tx.on_frame(frame(0x18DAF110, {0x30, 0, 0}, true), 11));
  CHECK(tx.next_frame(11, f));
  CHECK(f.extended);
  UNSIGNED_LONGS_EQUAL(5, f.len);
  const std::uint8_t cf[8] = {0x21, 0x46, 0x47, 0x48, 0x49, 0, 0, 0};
  MEMCMP_EQUAL(cf, f.data.data(), 8);
  CHECK(tx.state() == zi::TxState::Done);
}

// The sender and receiver of this file back to back with BS 3 and STmin 0xF5 (500 us): the 61-byte
// message arrives whole, in FF + 8 CFs, with the receiver's FCs after CF3 and CF6 only.
TEST(IsoTpEdges, SenderAndReceiverBackToBackWithBlocksAndStmin) {
  Rx rx;
  Tx tx;
  CHECK(rx.configure(rx_config(3, 500)) == Status::Ok);
  CHECK(tx.configure(tx_config()) == Status::Ok);
  std::uint8_t d[61];
  fill(d, 61, 0x80);
  CHECK(tx.start(d, 61, 0) == Status::Ok);
  int cfs = 0;
  int fcs = 0;
  std::int64_t last_cf = -1;
  for (std::int64_t t = 0; t <= 20000 && !rx.has_message(); t += 50) {
    zc::Frame f;
    while (tx.next_frame(t, f)) {
      if ((f.data[0] >> 4) == 2) {
        if (last_cf >= 0 && cfs % 3 != 0) CHECK(t - last_cf >= 500);
        last_cf = t;
        ++cfs;
      }
      CHECK(rx.on_frame(f, t));
      zc::Frame fc;
      while (rx.take_flow_control(fc)) {
        ++fcs;
        CHECK(tx.on_frame(fc, t));
      }
    }
    rx.poll(t);
    tx.poll(t);
  }
  CHECK(rx.has_message());
  CHECK(tx.state() == zi::TxState::Done);
  LONGS_EQUAL(8, cfs);  // ceil((61 - 6) / 7)
  LONGS_EQUAL(3, fcs);  // after FF, CF3, CF6
  UNSIGNED_LONGS_EQUAL(61, rx.message_size());
  MEMCMP_EQUAL(d, rx.message(), 61);
  CHECK(rx.take_error() == zi::Error::None);
}

// max_wait_frames = 255: 255 FC.WAIT in a row keep the sender waiting, the 256th fails it with
// WaitLimit. Found by this file: the uint8_t count wrapped 255 -> 0 and WAITs had no limit.
TEST(IsoTpEdges, TxWaitLimit255IsALimit) {
  Tx tx;
  zi::TxConfig c = tx_config();
  c.max_wait_frames = 255;
  CHECK(tx.configure(c) == Status::Ok);
  zc::Frame f;
  sender_waiting_fc(tx, 0, f);
  for (int i = 1; i <= 255; ++i) {
    CHECK(tx.on_frame(frame(kFcId, {0x31, 0, 0}), i));
    CHECK(tx.state() == zi::TxState::WaitFlowControl);
  }
  CHECK(tx.on_frame(frame(kFcId, {0x31, 0, 0}), 256));
  CHECK(tx.state() == zi::TxState::Failed);
  CHECK(tx.error() == zi::Error::WaitLimit);
}
