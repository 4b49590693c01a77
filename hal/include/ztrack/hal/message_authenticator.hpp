// HAL: message authentication (AES-128-CMAC, RFC 4493) by key slot, as an HSM offers it:
// the application names a slot, never sees the key. The Linux backend is mbedTLS
// (platform/linux, MbedTlsCmacAuthenticator); an MCU backend would call its HSM/crypto
// accelerator. The route check (core/include/ztrack/route/route_codec.hpp, verify_route)
// uses any type with these two members; this interface is the one the platforms implement.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ztrack/route/bytes.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace hal {

class MessageAuthenticator {
 public:
  static constexpr std::size_t kTagBytes = 16;  ///< full AES-128-CMAC tag
  virtual ~MessageAuthenticator() = default;
  /// CMAC with the key in slot over the concatenation of parts[0..n_parts) into tag (16 bytes).
  /// Ok; NotReady if the slot holds no key; InvalidArgument for a null tag or part. Cost: one AES block per 16 input bytes.
  virtual Status compute(std::uint8_t slot, const route::ConstBytes* parts, std::size_t n_parts,
                         std::uint8_t* tag) const = 0;
  /// Verifies the first tag_len bytes (1..16; SecOC truncation) of the CMAC over the parts, in constant time.
  /// Ok if equal; CorruptInput if not; NotReady if the slot holds no key; InvalidArgument for tag_len 0 or > 16.
  virtual Status verify(std::uint8_t slot, const route::ConstBytes* parts, std::size_t n_parts, const std::uint8_t* tag,
                        std::size_t tag_len) const = 0;
};

}  // namespace hal
}  // namespace ztrack
