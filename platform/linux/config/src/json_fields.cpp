// Field-naming JSON readers (see json_fields.hpp).
#include "ztrack/config/json_fields.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace ztrack {
namespace config {

namespace {
// What an absent optional sub-object reads as (built once, at start-up).
const nlohmann::json kEmptyObject = nlohmann::json::object();
}  // namespace

JsonFields::JsonFields(const nlohmann::json& obj, std::string path, const char* kind, std::string& err)
    : obj_(obj), path_(std::move(path)), kind_(kind), err_(err) {}

std::string JsonFields::name(const char* key) const { return path_.empty() ? key : path_ + "." + key; }

bool JsonFields::has(const char* key) const { return obj_.is_object() && obj_.contains(key); }

void JsonFields::fail(const std::string& text) {
  if (err_.empty()) err_ = std::string(kind_) + ": " + text;
}

bool JsonFields::number(const char* key, double& out, bool required, double lo, double hi, bool lo_open,
                        const char* range_text) {
  if (!ok()) return false;
  if (!has(key)) {
    if (required) fail(name(key) + " is missing");
    return !required;
  }
  const nlohmann::json& v = obj_.at(key);
  if (!v.is_number()) {
    fail(name(key) + " must be a number");
    return false;
  }
  const double x = v.get<double>();
  const bool in_range = std::isfinite(x) && (lo_open ? x > lo : x >= lo) && x <= hi;
  if (!in_range) {
    fail(name(key) + " must be " + range_text);
    return false;
  }
  out = x;
  return true;
}

bool JsonFields::integer(const char* key, double& out, bool required, double lo, double hi, const char* range_text) {
  double x = out;
  if (!number(key, x, required, lo, hi, false, range_text)) return false;
  if (x != std::floor(x)) {
    fail(name(key) + " must be " + range_text);
    return false;
  }
  out = x;
  return true;
}

bool JsonFields::string(const char* key, std::string& out, bool required) {
  if (!ok()) return false;
  if (!has(key)) {
    if (required) fail(name(key) + " is missing");
    return !required;
  }
  const nlohmann::json& v = obj_.at(key);
  if (!v.is_string()) {
    fail(name(key) + " must be a string");
    return false;
  }
  out = v.get<std::string>();
  return true;
}

bool JsonFields::boolean(const char* key, bool& out, bool required) {
  if (!ok()) return false;
  if (!has(key)) {
    if (required) fail(name(key) + " is missing");
    return !required;
  }
  const nlohmann::json& v = obj_.at(key);
  if (!v.is_boolean()) {
    fail(name(key) + " must be true or false");
    return false;
  }
  out = v.get<bool>();
  return true;
}

const nlohmann::json* JsonFields::object(const char* key, bool required) {
  if (!ok()) return nullptr;
  if (!has(key)) {
    if (required) {
      fail(name(key) + " is missing");
      return nullptr;
    }
    return &kEmptyObject;
  }
  const nlohmann::json& v = obj_.at(key);
  if (!v.is_object()) {
    fail(name(key) + " must be an object");
    return nullptr;
  }
  return &v;
}

JsonFields JsonFields::child(const nlohmann::json& sub, const char* key) const {
  return JsonFields(sub, name(key), kind_, err_);
}

bool parse_json_object(const std::string& text, const char* kind, nlohmann::json& out, std::string& error) {
  try {
    out = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    error = std::string(kind) + ": not valid JSON (" + e.what() + ")";
    return false;
  }
  if (!out.is_object()) {
    error = std::string(kind) + ": the top level must be an object";
    return false;
  }
  return true;
}

bool read_text_file(const std::string& path, const char* kind, std::string& out, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = std::string(kind) + ": cannot open " + path;
    return false;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return true;
}

}  // namespace config
}  // namespace ztrack
