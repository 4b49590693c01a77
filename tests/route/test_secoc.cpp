// Route authentication on Linux: the mbedTLS AES-128-CMAC backend of
// hal::MessageAuthenticator against RFC 4493's four AES-128 examples, key files, the
// file-backed freshness counter (atomic replace, survives a restart, only grows), and the
// whole SecOC-style route check (verify_route) with the real CMAC: AUTH_FAILED, REPLAYED,
// SECURITY_UNAVAILABLE, and the order of the checks.
#include "CppUTest/TestHarness.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "route_samples.hpp"
#include "ztrack/platform/linux/file_counter_store.hpp"
#include "ztrack/platform/linux/mbedtls_cmac_authenticator.hpp"
#include "ztrack/route/route_codec.hpp"

namespace zr = ztrack::route;
using ztrack::Status;
using ztrack::platform::FileCounterStore;
using ztrack::platform::MbedTlsCmacAuthenticator;

namespace {
// RFC 4493 section 4: K and the 64-byte M of which examples 1..4 take 0, 16, 40 and 64 bytes.
const std::uint8_t kKey[16] = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                               0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};
const std::uint8_t kM[64] = {0x6b, 0xc1, 0xbe, 0xe2, 0x2e, 0x40, 0x9f, 0x96, 0xe9, 0x3d, 0x7e, 0x11, 0x73,
                             0x93, 0x17, 0x2a, 0xae, 0x2d, 0x8a, 0x57, 0x1e, 0x03, 0xac, 0x9c, 0x9e, 0xb7,
                             0x6f, 0xac, 0x45, 0xaf, 0x8e, 0x51, 0x30, 0xc8, 0x1c, 0x46, 0xa3, 0x5c, 0xe4,
                             0x11, 0xe5, 0xfb, 0xc1, 0x19, 0x1a, 0x0a, 0x52, 0xef, 0xf6, 0x9f, 0x24, 0x45,
                             0xdf, 0x4f, 0x9b, 0x17, 0xad, 0x2b, 0x41, 0x7b, 0xe6, 0x6c, 0x37, 0x10};
struct Vector {
  std::size_t len;
  std::uint8_t tag[16];
};
const Vector kVectors[4] = {
    {0, {0xbb, 0x1d, 0x69, 0x29, 0xe9, 0x59, 0x37, 0x28, 0x7f, 0xa3, 0x7d, 0x12, 0x9b, 0x75, 0x67, 0x46}},
    {16, {0x07, 0x0a, 0x16, 0xb4, 0x6b, 0x4d, 0x41, 0x44, 0xf7, 0x9b, 0xdd, 0x9d, 0xd0, 0x4a, 0x28, 0x7c}},
    {40, {0xdf, 0xa6, 0x67, 0x47, 0xde, 0x9a, 0xe6, 0x30, 0x30, 0xca, 0x32, 0x61, 0x14, 0x97, 0xc8, 0x27}},
    {64, {0x51, 0xf0, 0xbe, 0xbf, 0x7e, 0x3b, 0x9d, 0x92, 0xfc, 0x49, 0x74, 0x17, 0x79, 0x36, 0x3c, 0xfe}},
};

std::string temp_dir() {
  char tmpl[] = "/tmp/ztrack_secoc_XXXXXX";
  const char* d = ::mkdtemp(tmpl);
  return d != nullptr ? std::string(d) : std::string("/tmp");
}
void write_file(const std::string& path, const std::string& text, mode_t mode) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  ::chmod(path.c_str(), mode);
}
constexpr zr::SecOcParams kParams{1, 0x6A0};
}  // namespace

TEST_GROUP(Cmac) {
  MbedTlsCmacAuthenticator auth;
  void setup() override { CHECK(auth.set_key(1, kKey) == Status::Ok); }
};

TEST(Cmac, Rfc4493AesExamples1To4) {
  for (const Vector& v : kVectors) {
    std::uint8_t tag[16] = {};
    const zr::ConstBytes part{kM, v.len};
    CHECK(auth.compute(1, &part, 1, tag) == Status::Ok);
    MEMCMP_EQUAL(v.tag, tag, 16);
    CHECK(auth.verify(1, &part, 1, v.tag, 16) == Status::Ok);
  }
}

TEST(Cmac, GatheredPartsEqualOneBuffer) {
  const std::size_t cuts[] = {0, 1, 15, 16, 17, 33, 63, 64};
  for (std::size_t c : cuts) {
    const zr::ConstBytes parts[3] = {{kM, c}, {nullptr, 0}, {kM + c, 64 - c}};
    CHECK(auth.verify(1, parts, 3, kVectors[3].tag, 16) == Status::Ok);
  }
}

TEST(Cmac, WrongTagTruncatedTagAndBadArguments) {
  const zr::ConstBytes part{kM, 40};
  std::uint8_t bad[16];
  for (std::size_t i = 0; i < 16; ++i) {
    for (std::size_t k = 0; k < 16; ++k) bad[k] = kVectors[2].tag[k];
    bad[i] = static_cast<std::uint8_t>(bad[i] ^ 0x01);
    CHECK(auth.verify(1, &part, 1, bad, 16) == Status::CorruptInput);
  }
  CHECK(auth.verify(1, &part, 1, kVectors[2].tag, 8) == Status::Ok);  // SecOC-style truncation to 64 bits
  CHECK(auth.verify(1, &part, 1, kVectors[2].tag, 0) == Status::InvalidArgument);
  CHECK(auth.verify(1, &part, 1, kVectors[2].tag, 17) == Status::InvalidArgument);
  CHECK(auth.verify(0, &part, 1, kVectors[2].tag, 16) == Status::NotReady);  // empty slot
  CHECK(auth.verify(9, &part, 1, kVectors[2].tag, 16) == Status::NotReady);  // no such slot
  const zr::ConstBytes shorter{kM, 39};
  CHECK(auth.verify(1, &shorter, 1, kVectors[2].tag, 16) == Status::CorruptInput);
  CHECK(auth.clear_key(1) == Status::Ok);
  CHECK(auth.verify(1, &part, 1, kVectors[2].tag, 16) == Status::NotReady);
}

TEST(Cmac, KeyFileMustBePrivateAndHoldOneKey) {
  const std::string dir = temp_dir();
  const std::string path = dir + "/route.key";
  MbedTlsCmacAuthenticator a;
  write_file(path, "2b7e151628aed2a6abf7158809cf4f3c\n", 0600);
  CHECK(a.load_key_file(2, path) == Status::Ok);
  const zr::ConstBytes part{kM, 16};
  CHECK(a.verify(2, &part, 1, kVectors[1].tag, 16) == Status::Ok);
  write_file(path, "2b7e151628aed2a6abf7158809cf4f3c\n", 0644);
  CHECK(a.load_key_file(3, path) == Status::InvalidArgument);
  STRCMP_CONTAINS("chmod 600", a.last_error());
  CHECK_FALSE(a.has_key(3));
  write_file(path, "2b7e151628aed2a6abf7158809cf4f3", 0600);  // 31 digits
  CHECK(a.load_key_file(3, path) == Status::InvalidArgument);
  write_file(path, "2b7e151628aed2a6abf7158809cf4f3x", 0600);
  CHECK(a.load_key_file(3, path) == Status::InvalidArgument);
  CHECK(a.load_key_file(3, dir + "/missing.key") == Status::InvalidArgument);
  CHECK(a.load_key_file(7, dir) == Status::InvalidArgument);
  ::unlink(path.c_str());
  ::rmdir(dir.c_str());
}

TEST_GROUP(CounterStore) {
  std::string dir, path;
  void setup() override {
    dir = temp_dir();
    path = dir + "/route_counter";
  }
  void teardown() override {
    ::unlink(path.c_str());
    ::unlink((path + ".tmp").c_str());
    ::rmdir(dir.c_str());
  }
};

TEST(CounterStore, MissingIsNotReadyThenProvisionStoreAndReloadAfterRestart) {
  std::uint64_t v = 99;
  {
    FileCounterStore s(path);
    CHECK(s.load(v) == Status::NotReady);
    CHECK(s.store(1) == Status::NotReady);  // only provisioning creates the record
    CHECK(s.provision(0) == Status::Ok);
    CHECK(s.load(v) == Status::Ok);
    UNSIGNED_LONGS_EQUAL(0, v);
    CHECK(s.store(5) == Status::Ok);
    CHECK(s.store(5) == Status::Ok);
    CHECK(s.store(4) == Status::InvalidArgument);  // only grows
    CHECK(s.store(0xFFFFFFFFFFFFULL) == Status::Ok);
  }
  FileCounterStore again(path);  // a restart: a new object on the same file
  CHECK(again.load(v) == Status::Ok);
  CHECK(v == 0xFFFFFFFFFFFFULL);
  CHECK(::access((path + ".tmp").c_str(), F_OK) != 0);  // nothing left behind by the atomic replace
}

TEST(CounterStore, CorruptRecordIsRefusedUntilProvisioned) {
  FileCounterStore s(path);
  CHECK(s.provision(41) == Status::Ok);
  std::ifstream in(path);
  std::string rec((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string tampered = rec;
  tampered[17] = '9';  // the first digit: 41 -> 91, CRC no longer matches
  write_file(path, tampered, 0600);
  std::uint64_t v = 0;
  CHECK(s.load(v) == Status::CorruptInput);
  CHECK(s.store(100) == Status::CorruptInput);
  write_file(path, "garbage", 0600);
  CHECK(s.load(v) == Status::CorruptInput);
  write_file(path, rec + "x", 0600);
  CHECK(s.load(v) == Status::CorruptInput);
  CHECK(s.provision(41) == Status::Ok);
  CHECK(s.load(v) == Status::Ok);
  UNSIGNED_LONGS_EQUAL(41, v);
}

TEST_GROUP(SecuredRoute) {
  MbedTlsCmacAuthenticator auth;
  std::uint8_t m[zr::kMaxDescribableBytes] = {};
  std::size_t n = 0;
  void setup() override {
    CHECK(auth.set_key(1, kKey) == Status::Ok);
    seal(route_samples::paper_route(), 7);
  }
  void seal(const zr::RouteRaw& r, std::uint32_t fv) {
    CHECK(zr::encode_route(r, fv, m, sizeof m, n) == zr::RouteResult::Accepted);
    CHECK(zr::seal_route(m, n, auth, kParams) == Status::Ok);
  }
  zr::RouteResult check(std::uint32_t last_fv, const zr::SecOcParams& p = kParams) {
    zr::RouteRaw out = route_samples::paper_route();
    out.route_id = 777;
    std::uint32_t fv = 0xDEADBEEF;
    const zr::RouteResult res = zr::verify_route(m, n, auth, p, last_fv, out, fv);
    if (res != zr::RouteResult::Accepted) {
      UNSIGNED_LONGS_EQUAL(777, out.route_id);  // a rejected route writes nothing
      UNSIGNED_LONGS_EQUAL(0xDEADBEEFUL, fv);
    } else {
      UNSIGNED_LONGS_EQUAL(zr::get_u32_le(m + n - 24), fv);
    }
    return res;
  }
};

TEST(SecuredRoute, AcceptedWhenFresherThanTheLastCounter) {
  STRCMP_EQUAL("ACCEPTED", zr::to_string(check(0)));
  STRCMP_EQUAL("ACCEPTED", zr::to_string(check(6)));
}

TEST(SecuredRoute, OldOrEqualCounterIsReplayed) {
  STRCMP_EQUAL("REPLAYED", zr::to_string(check(7)));
  STRCMP_EQUAL("REPLAYED", zr::to_string(check(0xFFFFFFFFU)));
}

TEST(SecuredRoute, EveryTagBitFlipIsAuthFailed) {
  for (std::size_t i = n - 16; i < n; ++i) {
    for (int b = 0; b < 8; ++b) {
      m[i] = static_cast<std::uint8_t>(m[i] ^ (1U << b));
      STRCMP_EQUAL("AUTH_FAILED", zr::to_string(check(0)));
      m[i] = static_cast<std::uint8_t>(m[i] ^ (1U << b));
    }
  }
  STRCMP_EQUAL("ACCEPTED", zr::to_string(check(0)));
}

TEST(SecuredRoute, ChangedPayloadWithRecomputedCrcIsAuthFailed) {
  m[zr::offset::kWaypoints + 13] = static_cast<std::uint8_t>(m[zr::offset::kWaypoints + 13] + 1);  // x of waypoint 1
  zr::put_u32_le(m + n - 20, zr::crc32_iso_hdlc(m, n - 20));
  STRCMP_EQUAL("AUTH_FAILED", zr::to_string(check(0)));
}

TEST(SecuredRoute, RaisedCounterWithRecomputedCrcIsAuthFailed) {
  zr::put_u32_le(m + n - 24, 1000);  // an attacker replays with a higher counter
  zr::put_u32_le(m + n - 20, zr::crc32_iso_hdlc(m, n - 20));
  STRCMP_EQUAL("AUTH_FAILED", zr::to_string(check(7)));
}

TEST(SecuredRoute, OtherKeyOrOtherDataIdIsAuthFailed) {
  std::uint8_t other[16];
  for (std::size_t i = 0; i < 16; ++i) other[i] = static_cast<std::uint8_t>(kKey[i] ^ (i == 5 ? 0x80 : 0));
  MbedTlsCmacAuthenticator a2;
  CHECK(a2.set_key(1, other) == Status::Ok);
  zr::RouteRaw out{};
  std::uint32_t fv = 0;
  STRCMP_EQUAL("AUTH_FAILED", zr::to_string(zr::verify_route(m, n, a2, kParams, 0, out, fv)));
  STRCMP_EQUAL("AUTH_FAILED", zr::to_string(check(0, zr::SecOcParams{1, 0x6A1})));
}

TEST(SecuredRoute, NoKeyIsSecurityUnavailable) {
  STRCMP_EQUAL("SECURITY_UNAVAILABLE", zr::to_string(check(0, zr::SecOcParams{0, kParams.data_id})));
}

TEST(SecuredRoute, CrcAndLengthAreCheckedBeforeTheMac) {
  m[3] = static_cast<std::uint8_t>(m[3] ^ 0x10);
  STRCMP_EQUAL("BAD_CRC", zr::to_string(check(0)));
  m[3] = static_cast<std::uint8_t>(m[3] ^ 0x10);
  const std::size_t full = n;
  n = full - 1;
  STRCMP_EQUAL("BAD_LENGTH", zr::to_string(check(0)));
  n = full;
}

TEST(SecuredRoute, AuthenticOutOfRangeRouteIsOutOfRangeAndSeventeenIsTooMany) {
  zr::RouteRaw r = route_samples::paper_route();
  r.speed_mm_s = 0xFFFF;
  n = zr::detail::write_message(r, r.waypoints.data(), r.n_waypoints, 8, m, sizeof m);
  CHECK(zr::seal_route(m, n, auth, kParams) == Status::Ok);
  STRCMP_EQUAL("OUT_OF_RANGE", zr::to_string(check(7)));
  zr::WaypointRaw wps[17] = {};
  n = zr::detail::write_message(route_samples::paper_route(), wps, 17, 8, m, sizeof m);
  CHECK(zr::seal_route(m, n, auth, kParams) == Status::Ok);
  STRCMP_EQUAL("TOO_MANY_WAYPOINTS", zr::to_string(check(7)));
}

TEST(SecuredRoute, ReplayAfterRestartThroughTheCounterStore) {
  const std::string dir = temp_dir();
  const std::string path = dir + "/route_counter";
  {
    FileCounterStore s(path);
    CHECK(s.provision(0) == Status::Ok);
    std::uint64_t last = 0;
    CHECK(s.load(last) == Status::Ok);
    zr::RouteRaw out{};
    std::uint32_t fv = 0;
    CHECK(zr::verify_route(m, n, auth, kParams, static_cast<std::uint32_t>(last), out, fv) ==
          zr::RouteResult::Accepted);
    CHECK(s.store(fv) == Status::Ok);  // the ECU persists the counter when it applies the route
  }
  FileCounterStore after_restart(path);
  std::uint64_t last = 0;
  CHECK(after_restart.load(last) == Status::Ok);
  UNSIGNED_LONGS_EQUAL(7, last);
  zr::RouteRaw out{};
  std::uint32_t fv = 0;
  STRCMP_EQUAL("REPLAYED", zr::to_string(zr::verify_route(m, n, auth, kParams, static_cast<std::uint32_t>(last), out, fv)));
  ::unlink(path.c_str());
  ::rmdir(dir.c_str());
}
