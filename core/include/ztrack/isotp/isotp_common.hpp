// ISO 15765-2 (ISO-TP) on classic CAN, normal addressing: the protocol control
// information (PCI) of the four frame types, STmin coding, and the error codes shared by
// the receiver (isotp_rx.hpp) and the sender (isotp_tx.hpp). docs/protocol.md "ISO-TP".
#pragma once

#include <cstddef>
#include <cstdint>

namespace ztrack {
namespace isotp {

/// PCI type, high nibble of data[0].
enum class FrameType : std::uint8_t { Single = 0, First = 1, Consecutive = 2, FlowControl = 3 };
/// Flow status of a flow-control frame (low nibble of data[0]).
enum class FlowStatus : std::uint8_t { ContinueToSend = 0, Wait = 1, Overflow = 2 };

/// Why a reception or transmission ended without a message (ISO 15765-2 N_Result names in brackets).
enum class Error : std::uint8_t {
  None = 0,
  SequenceError,    ///< consecutive frame with the wrong sequence number [N_WRONG_SN]
  TimeoutCr,        ///< receiver: no consecutive frame within N_Cr [N_TIMEOUT_Cr]
  TimeoutBs,        ///< sender: no flow control within N_Bs [N_TIMEOUT_Bs]
  Overflow,         ///< message longer than the receiver's capacity [N_BUFFER_OVFLW]
  UnexpectedFrame,  ///< consecutive frame without reception in progress, or an unsolicited flow control [N_UNEXP_PDU]
  Interrupted,      ///< a further single/first frame arrived during a reception, which was abandoned [N_UNEXP_PDU]
  BadFrame,         ///< malformed PCI: reserved type, bad length for the DLC, first frame <= 7 bytes [N_ERROR]
  WaitLimit,        ///< sender: more consecutive FC.WAIT than allowed [N_WFT_OVRN]
  Busy,             ///< receiver: a completed message was not yet released; the arriving one was refused
};

/// Short stable name of an ISO-TP error (logs, CLIs).
constexpr const char* to_string(Error e) {
  switch (e) {
    case Error::None: return "none";
    case Error::SequenceError: return "sequence_error";
    case Error::TimeoutCr: return "timeout_cr";
    case Error::TimeoutBs: return "timeout_bs";
    case Error::Overflow: return "overflow";
    case Error::UnexpectedFrame: return "unexpected_frame";
    case Error::Interrupted: return "interrupted";
    case Error::BadFrame: return "bad_frame";
    case Error::WaitLimit: return "wait_limit";
    case Error::Busy: return "busy";
  }
  return "unknown";
}

/// Largest message length a 12-bit first-frame length can state; longer ones use the 32-bit escape.
constexpr std::size_t kMaxShortFfLength = 4095;
constexpr std::uint8_t kSingleFrameMax = 7;       ///< classic CAN, normal addressing
constexpr std::uint8_t kFirstFramePayload = 6;    ///< 12-bit length form
constexpr std::uint8_t kConsecutivePayload = 7;

/// STmin byte for a minimum separation of stmin_us (rounded up to the next codable value):
/// 0..127 ms as 0x00..0x7F, 100..900 us as 0xF1..0xF9; above 127 ms: 0x7F.
constexpr std::uint8_t encode_stmin(std::int64_t stmin_us) {
  if (stmin_us <= 0) return 0x00;
  if (stmin_us <= 900) return static_cast<std::uint8_t>(0xF0 + (stmin_us + 99) / 100);
  const std::int64_t ms = (stmin_us + 999) / 1000;
  return static_cast<std::uint8_t>(ms > 127 ? 127 : ms);
}

/// Separation in microseconds that an STmin byte requests; reserved values (0x80..0xF0,
/// 0xFA..0xFF) mean 127 ms, as ISO 15765-2 tells a sender to assume.
constexpr std::int64_t decode_stmin_us(std::uint8_t b) {
  if (b <= 0x7F) return static_cast<std::int64_t>(b) * 1000;
  if (b >= 0xF1 && b <= 0xF9) return static_cast<std::int64_t>(b - 0xF0) * 100;
  return 127000;
}

}  // namespace isotp
}  // namespace ztrack
