// Field-by-field reading of one JSON object with messages that name the field
// ("scenario: trajectory.speed_m_s must be > 0 (and <= 50)", "ecu-config: route.waypoints
// is missing"). Host code, shared by the scenario loader (sim/) and the ECU configuration
// (ecu_config.hpp). The first error wins: once one is recorded every further read fails.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace ztrack {
namespace config {

/// Reads fields of one JSON object `obj` at `path` ("" for the top level) of a document
/// of kind `kind` ("scenario", "ecu-config"); errors go to `err` (shared by all readers
/// of one document).
class JsonFields {
 public:
  JsonFields(const nlohmann::json& obj, std::string path, const char* kind, std::string& err);

  /// Full dotted name of a field of this object ("trajectory.speed_m_s").
  std::string name(const char* key) const;
  /// True if this object has the field.
  bool has(const char* key) const;
  /// The field's JSON value (call only after has()).
  const nlohmann::json& at(const char* key) const { return obj_.at(key); }
  /// True while no error has been recorded.
  bool ok() const { return err_.empty(); }
  /// Records "<kind>: <text>" unless an error is already recorded.
  void fail(const std::string& text);

  /// A number in [lo, hi] ((lo, hi] if lo_open); absent and not required keeps `out`.
  /// Error: "<field> is missing", "must be a number", "must be <range_text>".
  bool number(const char* key, double& out, bool required, double lo, double hi, bool lo_open,
              const char* range_text);
  /// An integer in [lo, hi]; error "<field> must be <range_text>" for a fraction or out of range.
  bool integer(const char* key, double& out, bool required, double lo, double hi, const char* range_text);
  /// A boolean; absent and not required keeps `out`. Error: "<field> is missing", "must be true or false".
  bool boolean(const char* key, bool& out, bool required);
  /// A string; absent and not required keeps `out`.
  bool string(const char* key, std::string& out, bool required);
  /// A sub-object; absent and not required gives an empty object; nullptr on error.
  const nlohmann::json* object(const char* key, bool required);
  /// The reader of sub-object `sub` (from object(key, ...)) of this object.
  JsonFields child(const nlohmann::json& sub, const char* key) const;

 private:
  const nlohmann::json& obj_;
  std::string path_;
  const char* kind_;
  std::string& err_;
};

/// Parses `text` as a JSON object; false with "<kind>: not valid JSON (...)" or
/// "<kind>: the top level must be an object".
bool parse_json_object(const std::string& text, const char* kind, nlohmann::json& out, std::string& error);

/// Reads the whole file at `path`; false with "<kind>: cannot open <path>".
bool read_text_file(const std::string& path, const char* kind, std::string& out, std::string& error);

}  // namespace config
}  // namespace ztrack
