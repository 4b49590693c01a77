// hal::CounterStore on Linux: one small text record in a file, replaced atomically
// (write <path>.tmp, fsync, rename over <path>, fsync the directory), so a power loss leaves
// either the old or the new value, never a torn one. Record: "ztrack-counter 1 <value> <crc>\n",
// crc = CRC-32/ISO-HDLC of "<value>" in 8 hex digits.
#pragma once

#include <cstdint>
#include <string>

#include "ztrack/hal/counter_store.hpp"

namespace ztrack {
namespace platform {

class FileCounterStore final : public hal::CounterStore {
 public:
  explicit FileCounterStore(std::string path) : path_(std::move(path)) {}
  /// Ok with the stored value; NotReady if the file does not exist (never provisioned);
  /// CorruptInput if the record is malformed or its CRC does not match.
  Status load(std::uint64_t& value) const override;
  /// Atomic replace. InvalidArgument if value < the stored value; NotReady/CorruptInput if the
  /// stored record is corrupt (only provision() overwrites it); InvalidArgument on an I/O failure.
  Status store(std::uint64_t value) override;
  /// Writes value whatever is stored (provisioning / service: the only way to reset or repair).
  Status provision(std::uint64_t value);
  /// Reason of the last failure ("" if none).
  const char* last_error() const { return error_.c_str(); }
  const std::string& path() const { return path_; }

 private:
  Status write_atomically(std::uint64_t value);
  std::string path_;
  mutable std::string error_;
};

}  // namespace platform
}  // namespace ztrack
