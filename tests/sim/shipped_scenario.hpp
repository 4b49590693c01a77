// The repository's scenarios (scenarios/NAME.json) loaded for a test; a file that does not
// load fails the calling test with the loader's message. Include after CppUTest's header.
#pragma once

#include <string>

#include "ztrack/sim/scenario.hpp"

namespace ztrack_test {

/// scenarios/<name>.json of the source tree (ZTRACK_SOURCE_DIR), parsed and checked.
inline ztrack::sim::Scenario shipped_scenario(const char* name) {
  ztrack::sim::Scenario s;
  std::string err;
  CHECK_TRUE_TEXT(ztrack::sim::load_scenario(std::string(ZTRACK_SOURCE_DIR) + "/scenarios/" + name + ".json", s, err),
                  err.c_str());
  return s;
}

}  // namespace ztrack_test
