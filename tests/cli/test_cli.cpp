// The programs' command-line library (platform/linux/cli): the one strict number parser,
// the non-negative integer parser, range-checked options with messages naming the flag,
// and parse()'s exit statuses (0 help, 2 bad argument, -1 go on). The same rejections
// the hand-written parsers of ztrack-ecu, ztrack-sim and ztrack-plan made (nan, inf,
// 1e999, trailing characters, a sign on an integer) are pinned here.
#include <cstdint>
#include <string>
#include <vector>

#include "ztrack/cli/cli.hpp"

// last: its memory-leak macros must not see the standard headers
#include "CppUTest/TestHarness.h"

using ztrack::cli::parse_finite;
using ztrack::cli::parse_unsigned;

namespace {

/// Runs cli::parse on `args` (program name prepended); returns its result.
int run_cli(CLI::App& app, std::vector<std::string> args) {
  args.insert(args.begin(), "prog");
  std::vector<const char*> av;
  for (const std::string& a : args) av.push_back(a.c_str());
  return ztrack::cli::parse(app, static_cast<int>(av.size()), av.data(), "prog");
}

}  // namespace

TEST_GROUP(CliNumbers){};

TEST(CliNumbers, ParseFiniteTakesWholeFiniteStringsOnly) {
  double v = -1.0;
  CHECK_TRUE(parse_finite("100", v));
  DOUBLES_EQUAL(100.0, v, 0.0);
  CHECK_TRUE(parse_finite("2.5e-3", v));
  DOUBLES_EQUAL(2.5e-3, v, 1e-18);
  CHECK_TRUE(parse_finite("-7", v));
  DOUBLES_EQUAL(-7.0, v, 0.0);
  CHECK_TRUE(parse_finite("1e300", v));  // finite: the option's range decides
  DOUBLES_EQUAL(1e300, v, 0.0);
  v = 42.0;
  CHECK_FALSE(parse_finite("", v));
  CHECK_FALSE(parse_finite("10Hz", v));
  CHECK_FALSE(parse_finite("abc", v));
  CHECK_FALSE(parse_finite("1 ", v));
  CHECK_FALSE(parse_finite(" ", v));
  CHECK_FALSE(parse_finite("inf", v));
  CHECK_FALSE(parse_finite("-inf", v));
  CHECK_FALSE(parse_finite("nan", v));
  CHECK_FALSE(parse_finite("1e999", v));   // overflow (ERANGE)
  CHECK_FALSE(parse_finite("1e-999", v));  // underflow (ERANGE)
  DOUBLES_EQUAL(42.0, v, 0.0);             // unchanged on failure
}

TEST(CliNumbers, ParseUnsignedTakesDigitsOnly) {
  std::uint64_t v = 7;
  CHECK_TRUE(parse_unsigned("0", v));
  CHECK_EQUAL(0U, v);
  CHECK_TRUE(parse_unsigned("18446744073709551615", v));
  CHECK(v == UINT64_MAX);
  v = 7;
  CHECK_FALSE(parse_unsigned("-1", v));  // strtoull would wrap it to 2^64 - 1
  CHECK_FALSE(parse_unsigned("+1", v));
  CHECK_FALSE(parse_unsigned(" 1", v));
  CHECK_FALSE(parse_unsigned("1.0", v));
  CHECK_FALSE(parse_unsigned("", v));
  CHECK_FALSE(parse_unsigned("18446744073709551616", v));  // 2^64
  CHECK_EQUAL(7U, v);
}

TEST_GROUP(CliParse) {
  CLI::App app{"test", "prog"};
  double rate{-1.0};
  std::uint64_t seed{0};
  bool seed_given{false};
  std::string name;
  void setup() override {
    ztrack::cli::add_number(app, "--rate", rate, {1.0, 10000.0, false, "in [1, 10000] Hz"}, "rate");
    ztrack::cli::add_unsigned(app, "--seed", seed, seed_given, "seed");
    app.add_option("--name", name, "name");
  }
};

TEST(CliParse, GoodArgumentsGoOn) {
  CHECK_EQUAL(-1, run_cli(app, {"--rate", "100", "--seed", "5", "--name=x"}));
  DOUBLES_EQUAL(100.0, rate, 0.0);
  CHECK_EQUAL(5U, seed);
  CHECK_TRUE(seed_given);
  STRCMP_EQUAL("x", name.c_str());
}

TEST(CliParse, EqualsFormAndNegativeValues) {
  CHECK_EQUAL(-1, run_cli(app, {"--rate=1"}));
  DOUBLES_EQUAL(1.0, rate, 0.0);
  CHECK_EQUAL(2, run_cli(app, {"--rate", "-5"}));  // the value of --rate, refused by its range
}

TEST(CliParse, AnOptionGivenTwiceKeepsTheLastValue) {
  CHECK_EQUAL(-1, run_cli(app, {"--rate", "50", "--rate", "100", "--name", "a", "--name", "b"}));
  DOUBLES_EQUAL(100.0, rate, 0.0);
  STRCMP_EQUAL("b", name.c_str());
}

TEST(CliParse, EveryBadNumberExitsTwo) {
  for (const char* bad : {"nan", "inf", "1e300", "0", "10001", "1e999", "abc", "100Hz", ""}) {
    CLI::App a{"t", "prog"};
    double r = -1.0;
    ztrack::cli::add_number(a, "--rate", r, {1.0, 10000.0, false, "in [1, 10000] Hz"}, "rate");
    CHECK_EQUAL_TEXT(2, run_cli(a, {"--rate", bad}), bad);
    DOUBLES_EQUAL(-1.0, r, 0.0);
  }
}

TEST(CliParse, SignedOrFractionalSeedExitsTwo) {
  for (const char* bad : {"-1", "+1", "1.5", "x"}) {
    CLI::App a{"t", "prog"};
    std::uint64_t s = 0;
    bool given = false;
    ztrack::cli::add_unsigned(a, "--seed", s, given, "seed");
    CHECK_EQUAL_TEXT(2, run_cli(a, {"--seed", bad}), bad);
    CHECK_FALSE(given);
  }
}

TEST(CliParse, UnknownOptionMissingValueAndExtraArgumentExitTwo) {
  CHECK_EQUAL(2, run_cli(app, {"--frobnicate"}));
  CLI::App b{"t", "prog"};
  std::string n;
  b.add_option("--name", n, "name");
  CHECK_EQUAL(2, run_cli(b, {"--name"}));
  CLI::App c{"t", "prog"};
  CHECK_EQUAL(2, run_cli(c, {"stray"}));
}

TEST(CliParse, HelpExitsZero) { CHECK_EQUAL(0, run_cli(app, {"--help"})); }

TEST(CliParse, RangeMessageNamesTheFlagAndTheValue) {
  try {
    CLI::App a{"t", "prog"};
    double r = 0.0;
    ztrack::cli::add_number(a, "--rate", r, {1.0, 10000.0, false, "in [1, 10000] Hz"}, "rate");
    const char* argv[] = {"prog", "--rate", "nan"};
    a.parse(3, argv);
    FAIL("no error for --rate nan");
  } catch (const CLI::ValidationError& e) {
    STRCMP_EQUAL("--rate must be in [1, 10000] Hz (got 'nan')", e.what());
  }
}
