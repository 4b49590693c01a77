// CLI11 front end shared by the programs (see cli.hpp).
#include "ztrack/cli/cli.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace ztrack {
namespace cli {

bool parse_finite(const std::string& text, double& out) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) return false;
  out = v;
  return true;
}

bool parse_unsigned(const std::string& text, std::uint64_t& out) {
  if (text.empty() || text.size() > 20) return false;
  std::uint64_t v = 0;
  for (const char ch : text) {
    if (ch < '0' || ch > '9') return false;
    const auto d = static_cast<std::uint64_t>(ch - '0');
    if (v > (UINT64_MAX - d) / 10U) return false;  // would overflow
    v = v * 10U + d;
  }
  out = v;
  return true;
}

CLI::Option* add_number(CLI::App& app, const std::string& flag, double& out, Range range,
                        const std::string& description) {
  return app.add_option_function<std::string>(
      flag,
      [&out, flag, range](const std::string& value) {
        double x = 0.0;
        const bool in_range = parse_finite(value, x) && (range.lo_open ? x > range.lo : x >= range.lo) && x <= range.hi;
        if (!in_range) throw CLI::ValidationError(flag + " must be " + range.text + " (got '" + value + "')");
        out = x;
      },
      description)
      ->type_name("NUMBER");
}

CLI::Option* add_unsigned(CLI::App& app, const std::string& flag, std::uint64_t& out, bool& given,
                          const std::string& description) {
  return app.add_option_function<std::string>(
      flag,
      [&out, &given, flag](const std::string& value) {
        if (!parse_unsigned(value, out)) {
          throw CLI::ValidationError(flag + " must be a non-negative integer (got '" + value + "')");
        }
        given = true;
      },
      description)
      ->type_name("UINT");
}

int usage_error(const char* program, const std::string& message) {
  std::fprintf(stderr, "%s: %s\nRun '%s --help' for the usage.\n", program, message.c_str(), program);
  return 2;
}

namespace {

/// Extras are collected (and refused by first_extra with the project's message); an option
/// of one value given twice keeps the last, as the hand-written parsers did.
void prepare(CLI::App& app) {
  app.allow_extras();
  for (CLI::Option* opt : app.get_options()) {
    if (opt->get_type_size_max() == 1 && opt->get_items_expected_max() == 1) {
      opt->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    }
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) prepare(*sub);
}

/// The first argument nobody took, with the (sub)command it was given to; "" if none.
std::string first_extra(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands()) {
    const std::string e = first_extra(*sub);
    if (!e.empty()) return e;
  }
  const std::vector<std::string> rest = app.remaining();
  if (rest.empty()) return "";
  const std::string& a = rest.front();
  const std::string where = app.get_parent() != nullptr ? app.get_name() + ": " : "";
  return where + (a.size() > 1 && a[0] == '-' ? "unknown option '" : "unexpected argument '") + a + "'";
}

/// CLI11's "--sample: 1 required TEXT missing" said the project's way: "--sample: missing value".
std::string mismatch_message(const CLI::ArgumentMismatch& e) {
  const std::string m = e.what();
  const std::size_t colon = m.find(": ");
  if (colon != std::string::npos && m.find(" missing", colon) != std::string::npos) {
    return m.substr(0, colon) + ": missing value";
  }
  return m;
}

}  // namespace

int parse(CLI::App& app, int argc, const char* const* argv, const char* program) {
  prepare(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::fputs(app.help("", CLI::AppFormatMode::All).c_str(), stdout);
    return 0;
  } catch (const CLI::ArgumentMismatch& e) {
    return usage_error(program, mismatch_message(e));
  } catch (const CLI::ParseError& e) {
    return usage_error(program, e.what());
  }
  const std::string extra = first_extra(app);
  if (!extra.empty()) return usage_error(program, extra);
  return -1;
}

}  // namespace cli
}  // namespace ztrack
