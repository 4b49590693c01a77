// The programs' command lines (ztrack-ecu, ztrack-sim, ztrack-plan) on CLI11: the one
// strict number parser, options that parse and range-check into a variable with a
// message naming the flag ("--rate must be in [1, 10000] Hz (got '0')"), and one
// parse-and-report function: exit status 0 for --help, 2 with "<program>: <message>" on
// stderr for every bad argument (unknown option, missing value, bad number, unexpected
// argument). Host code.
#pragma once

#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

namespace ztrack {
namespace cli {

/// Parses all of `text` as a finite number (strtod); false (out unchanged) for an empty
/// string, trailing characters, inf, nan, or a value out of double's range (ERANGE).
bool parse_finite(const std::string& text, double& out);

/// Parses all of `text` as a non-negative decimal integer (digits only: no sign, no
/// spaces); false (out unchanged) otherwise or on overflow of 64 bits.
bool parse_unsigned(const std::string& text, std::uint64_t& out);

/// Range of a numeric option: lo < x (lo_open) or lo <= x, and x <= hi.
struct Range {
  double lo;
  double hi;
  bool lo_open;
  const char* text;  ///< what the message says the value must be: "in [1, 10000] Hz", "> 0"
};

/// Option `flag` taking one finite number in `range` into `out`; a non-number or a value
/// outside gives "<flag> must be <range.text> (got '<value>')".
CLI::Option* add_number(CLI::App& app, const std::string& flag, double& out, Range range,
                        const std::string& description);

/// Option `flag` taking one non-negative integer into `out` (sets `given`); anything else
/// gives "<flag> must be a non-negative integer (got '<value>')".
CLI::Option* add_unsigned(CLI::App& app, const std::string& flag, std::uint64_t& out, bool& given,
                          const std::string& description);

/// Parses argv into `app` (extras allowed, then refused here with a message naming them).
/// Returns -1 to go on, 0 after printing the help (--help), 2 after printing
/// "<program>: <message>" and a hint to --help on stderr.
int parse(CLI::App& app, int argc, const char* const* argv, const char* program);

/// Prints "<program>: <message>" and the hint to --help on stderr; returns 2.
int usage_error(const char* program, const std::string& message);

}  // namespace cli
}  // namespace ztrack
