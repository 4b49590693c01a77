// Shared by fuzz_scenario and fuzz_ecu_config: the form of a rejection message and the range
// checks, written here independently of the parsers (docs/scenario-parameters.md,
// docs/ecu-config.md).
#pragma once

#include <cmath>
#include <cstddef>
#include <string>

#include "fuzz_support.hpp"

namespace ztrack_fuzz {

/// True if x is finite and in [lo, hi] ((lo, hi] if lo_open).
inline bool in_range(double x, double lo, double hi, bool lo_open = false) {
  return std::isfinite(x) && (lo_open ? x > lo : x >= lo) && x <= hi;
}

/// Checks that a rejection message of document kind `kind` is "<kind>: not valid JSON (...)",
/// "<kind>: the top level must be an object", or "<kind>: <field> ..." where <field> (matching
/// [a-z_.\[\]0-9]+, indices removed) is one of `fields` (null-terminated list).
inline void check_rejection(const std::string& msg, const char* kind, const char* const* fields) {
  const std::string prefix = std::string(kind) + ": ";
  ZT_FUZZ_CHECK(msg.compare(0, prefix.size(), prefix) == 0, "rejection without the kind: '%s'", msg.c_str());
  const std::string rest = msg.substr(prefix.size());
  if (rest.compare(0, 16, "not valid JSON (") == 0 && rest.back() == ')') return;
  if (rest == "the top level must be an object") return;
  std::size_t n = 0;
  while (n < rest.size() && ((rest[n] >= 'a' && rest[n] <= 'z') || rest[n] == '_' || rest[n] == '.' ||
                             rest[n] == '[' || rest[n] == ']' || (rest[n] >= '0' && rest[n] <= '9'))) {
    ++n;
  }
  ZT_FUZZ_CHECK(n > 0 && n < rest.size() && rest[n] == ' ', "rejection does not start with a field: '%s'", msg.c_str());
  std::string field;
  for (std::size_t i = 0; i < n; ++i) {
    if (rest[i] == '[') {
      std::size_t j = i + 1;
      while (j < n && rest[j] >= '0' && rest[j] <= '9') ++j;
      ZT_FUZZ_CHECK(j > i + 1 && j < n && rest[j] == ']', "bad index in '%s'", msg.c_str());
      i = j;
      continue;
    }
    field += rest[i];
  }
  for (const char* const* f = fields; *f != nullptr; ++f) {
    if (field == *f) return;
  }
  ZT_FUZZ_CHECK(false, "rejection names an unknown field '%s': '%s'", field.c_str(), msg.c_str());
}

}  // namespace ztrack_fuzz
