// HAL: a small persistent value that survives restarts - the route freshness counter
// (SecOC freshness value, docs/protocol.md "Routes"). File-backed with atomic replace on
// Linux (platform/linux, FileCounterStore), an NVM/EEPROM record on an MCU.
#pragma once

#include <cstdint>

#include "ztrack/status.hpp"

namespace ztrack {
namespace hal {

class CounterStore {
 public:
  virtual ~CounterStore() = default;
  /// Reads the stored value. Ok; NotReady if nothing was ever provisioned (the caller must
  /// fail closed: refuse routes); CorruptInput if the record does not verify.
  virtual Status load(std::uint64_t& value) const = 0;
  /// Replaces the stored value; after Ok the new value survives a restart or power loss,
  /// after any other status the old value is still the stored one (all-or-nothing).
  /// InvalidArgument if value is below the stored one (the counter only grows).
  virtual Status store(std::uint64_t value) = 0;
};

}  // namespace hal
}  // namespace ztrack
