// hal::MessageAuthenticator on Linux with mbedTLS (AES-128-CMAC, RFC 4493): a few key
// slots in process memory, provisioned from key files (docs/protocol.md, "Key provisioning").
// The keys are wiped when the object is destroyed. Not thread-safe (one ECU loop uses it).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "ztrack/hal/message_authenticator.hpp"

namespace ztrack {
namespace platform {

class MbedTlsCmacAuthenticator final : public hal::MessageAuthenticator {
 public:
  static constexpr std::size_t kSlots = 4;
  static constexpr std::size_t kKeyBytes = 16;
  MbedTlsCmacAuthenticator() = default;
  ~MbedTlsCmacAuthenticator() override;
  MbedTlsCmacAuthenticator(const MbedTlsCmacAuthenticator&) = delete;
  MbedTlsCmacAuthenticator& operator=(const MbedTlsCmacAuthenticator&) = delete;

  /// Puts a 128-bit AES key into slot (replacing any). Ok; InvalidArgument for a slot >= kSlots.
  Status set_key(std::uint8_t slot, const std::uint8_t (&key)[kKeyBytes]);
  /// Reads slot's key from a file holding 32 hex digits (optionally followed by a newline).
  /// Refused (InvalidArgument, last_error() says why) if the file is readable or writable by
  /// group or others, is not a regular file, or does not hold exactly one 128-bit hex key.
  Status load_key_file(std::uint8_t slot, const std::string& path);
  /// Empties slot (wipes the key). Ok; InvalidArgument for a slot >= kSlots.
  Status clear_key(std::uint8_t slot);
  /// True if slot holds a key.
  bool has_key(std::uint8_t slot) const { return slot < kSlots && present_[slot]; }

  Status compute(std::uint8_t slot, const route::ConstBytes* parts, std::size_t n_parts,
                 std::uint8_t* tag) const override;
  Status verify(std::uint8_t slot, const route::ConstBytes* parts, std::size_t n_parts, const std::uint8_t* tag,
                std::size_t tag_len) const override;
  /// Reason of the last refused call ("" if none).
  const char* last_error() const { return error_.c_str(); }

 private:
  std::array<std::array<std::uint8_t, kKeyBytes>, kSlots> keys_{};
  std::array<bool, kSlots> present_{};
  mutable std::string error_;
};

}  // namespace platform
}  // namespace ztrack
