// The supervisor's enums against the DBC value tables, entry by entry: every raw value
// 0..255 of the uint8 enum must have the same name on both sides (to_string() of the
// enum, the generated k...ValueTable of the DBC), or be unknown to both. A value added,
// renumbered or renamed on one side only fails the build.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ztrack/can/message_spec.hpp"
#include "ztrack/can/messages_generated.hpp"
#include "ztrack/ecu/supervisor.hpp"

namespace ztrack {
namespace ecu {
namespace detail {

/// constexpr strcmp(a, b) == 0.
constexpr bool same_name(const char* a, const char* b) {
  while (*a != '\0' && *a == *b) {
    ++a;
    ++b;
  }
  return *a == *b;
}

/// True if enum E (uint8, named by to_string(E), "UNKNOWN" outside it) and the DBC value table t
/// hold the same values with the same names: checked for every raw value 0..255 and every entry.
template <class E, std::size_t N>
constexpr bool enum_matches_value_table(const std::array<can::ValueName, N>& t) {
  for (const can::ValueName& e : t) {
    if (e.value < 0 || e.value > 255) return false;
  }
  for (int raw = 0; raw <= 255; ++raw) {
    const char* in_enum = to_string(static_cast<E>(raw));
    const char* in_dbc = "UNKNOWN";
    for (const can::ValueName& e : t) {
      if (e.value == raw) in_dbc = e.name;
    }
    if (!same_name(in_enum, in_dbc)) return false;
  }
  return true;
}

static_assert(enum_matches_value_table<SupervisorState>(can::gen::kSupervisorStateValueTable),
              "SupervisorState must equal the DBC table CONTROLLER_STATUS.SUPERVISOR_STATE");
static_assert(enum_matches_value_table<Reason>(can::gen::kFaultCodeValueTable),
              "Reason must equal the DBC table CONTROLLER_STATUS.FAULT_CODE");
static_assert(enum_matches_value_table<EngageRequest>(can::gen::kEngageReqValueTable),
              "EngageRequest must equal the DBC table ENGAGE_REQUEST.ENGAGE_REQ");

}  // namespace detail
}  // namespace ecu
}  // namespace ztrack
