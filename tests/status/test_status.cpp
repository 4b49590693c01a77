// Pins ztrack::to_string(Status): the short names the CLIs, logs and JSON summaries print are
// stable, distinct, and a value outside the enum (a corrupted byte) reads "unknown", not garbage.
#include <cstdint>
#include <cstring>

#include "ztrack/status.hpp"

#include "CppUTest/TestHarness.h"

using ztrack::Status;

TEST_GROUP(Status){};

TEST(Status, EveryStatusHasItsStableName) {
  struct Row {
    Status s;
    const char* name;
  };
  const Row rows[] = {
      {Status::Ok, "ok"},
      {Status::InvalidArgument, "invalid_argument"},
      {Status::NotFinite, "not_finite"},
      {Status::ReferenceSpeedTooLow, "reference_speed_too_low"},
      {Status::SpeedTooLowForSteering, "speed_too_low_for_steering"},
      {Status::OutsideProvenRegion, "outside_proven_region"},
      {Status::CapacityExceeded, "capacity_exceeded"},
      {Status::Infeasible, "infeasible"},
      {Status::OutOfRange, "out_of_range"},
      {Status::NotReady, "not_ready"},
      {Status::StaleInput, "stale_input"},
      {Status::CorruptInput, "corrupt_input"},
  };
  for (const Row& r : rows) STRCMP_EQUAL(r.name, ztrack::to_string(r.s));
  // Values 0..11 in declaration order, each name once.
  for (unsigned i = 0; i < sizeof(rows) / sizeof(rows[0]); ++i) {
    CHECK_EQUAL(i, static_cast<unsigned>(rows[i].s));
    for (unsigned j = 0; j < i; ++j) CHECK(std::strcmp(rows[i].name, rows[j].name) != 0);
  }
  static_assert(ztrack::to_string(Status::Ok)[0] == 'o', "to_string is usable at compile time");
}

TEST(Status, AValueOutsideTheEnumIsUnknown) {
  // Through volatile: a value read at run time (a constant argument would be folded at compile time).
  volatile std::uint8_t raw = 12;
  STRCMP_EQUAL("unknown", ztrack::to_string(static_cast<Status>(raw)));
  raw = 255;
  STRCMP_EQUAL("unknown", ztrack::to_string(static_cast<Status>(raw)));
}

TEST(Status, ResultIsOkOnlyWithStatusOk) {
  ztrack::Result<int> r{42, Status::Ok};
  CHECK_TRUE(r.ok());
  r.status = Status::NotFinite;
  CHECK_FALSE(r.ok());
  const ztrack::Result<double> d{};
  CHECK_TRUE(d.ok());
  DOUBLES_EQUAL(0.0, d.value, 0.0);
}
