# Shared by scripts/*: repository root, logging and Debian package set-up.
# shellcheck shell=bash
ZT_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
zt_log() { printf '[ztrack] %s\n' "$*" >&2; }

# zt_use_ccache: every build of the scripts goes through ccache when it is installed (it is in
# ZT_PACKAGES; call this after zt_ensure_packages), keyed relative to the checkout
# (CCACHE_BASEDIR), so a rerun or a second clone on the same machine recompiles only what
# changed. ZT_NO_CCACHE=1 turns it off.
zt_use_ccache() {
  if [ -z "${ZT_NO_CCACHE:-}" ] && command -v ccache >/dev/null 2>&1; then
    export CMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}
    export CMAKE_C_COMPILER_LAUNCHER=${CMAKE_C_COMPILER_LAUNCHER:-ccache}
    export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$ZT_ROOT}
  fi
}

# Debian packages the host build, tests, demo and VM tests need.
ZT_PACKAGES=(
  cmake make g++ pkg-config ccache
  cpputest libeigen3-dev nlohmann-json3-dev libcli11-dev libbenchmark-dev
  python3 python3-matplotlib python3-can python3-canmatrix
  can-utils gcovr libmbedtls-dev
  qemu-system-x86 busybox-static cpio kmod xz-utils
  g++-aarch64-linux-gnu qemu-user
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm
  clang-14 libclang-rt-14-dev clang-tidy-14 cppcheck
)

# zt_ensure_packages PKG...: install what is missing. As root: apt-get update once,
# then apt-get install -y. Not root: print the exact command and fail.
zt_ensure_packages() {
  local missing=() p
  for p in "$@"; do
    dpkg-query -W -f='${db:Status-Abbrev}' "$p" 2>/dev/null | grep -q '^ii' || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" -ne 0 ]; then
    zt_log "missing Debian packages: ${missing[*]}"
    zt_log "run: sudo apt-get update && sudo apt-get install -y ${missing[*]}"
    return 1
  fi
  zt_log "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  if [ -z "${ZT_APT_UPDATED:-}" ]; then
    apt-get update -q >/dev/null || return 1
    export ZT_APT_UPDATED=1
  fi
  apt-get install -y -q --no-install-recommends "${missing[@]}" >/dev/null || return 1
}

# zt_ensure_arm64_cpputest: CppUTest for the aarch64 build from Debian multiarch
# (libcpputest-dev:arm64). As root: add the arm64 architecture, apt-get update, install.
zt_ensure_arm64_cpputest() {
  dpkg-query -W -f='${db:Status-Abbrev}' libcpputest-dev:arm64 2>/dev/null | grep -q '^ii' && return 0
  if [ "$(id -u)" -ne 0 ]; then
    zt_log "missing libcpputest-dev:arm64; run: sudo dpkg --add-architecture arm64 &&" \
      "sudo apt-get update && sudo apt-get install -y libcpputest-dev:arm64"
    return 1
  fi
  zt_log "installing libcpputest-dev:arm64 (dpkg multiarch)"
  export DEBIAN_FRONTEND=noninteractive
  dpkg --print-foreign-architectures | grep -qx arm64 || dpkg --add-architecture arm64 || return 1
  apt-get update -q >/dev/null || return 1
  apt-get install -y -q --no-install-recommends libcpputest-dev:arm64 >/dev/null || return 1
}

# zt_run_cross_suites: the aarch64 Linux ECU build with its tests under qemu-aarch64
# (preset aarch64), the Cortex-M4F firmware in QEMU mps2-an386 (preset cortex-m4f) and the
# fixed-point Cortex-M3 firmware in QEMU mps2-an385 (preset cortex-m3).
# Runs both, times each, returns non-zero if either failed.
zt_run_cross_suites() {
  local rc=0 t0
  t0=$(date +%s)
  zt_log "aarch64: configure, build, test under qemu-aarch64 (preset aarch64)"
  if zt_ensure_arm64_cpputest && cmake --preset aarch64 >/dev/null && cmake --build --preset aarch64; then
    zt_log "aarch64: built in $(( $(date +%s) - t0 )) s"
    zt_ctest aarch64 --preset aarch64 || rc=1
  else
    zt_log "aarch64: configure or build FAILED"
    rc=1
  fi
  zt_log "aarch64: finished in $(( $(date +%s) - t0 )) s"
  t0=$(date +%s)
  zt_log "cortex-m4f: firmware build and QEMU mps2-an386 tests (preset cortex-m4f)"
  if cmake --preset cortex-m4f >/dev/null && cmake --build --preset cortex-m4f; then
    zt_ctest cortex-m4f --preset cortex-m4f || rc=1
  else
    zt_log "cortex-m4f: configure or build FAILED"
    rc=1
  fi
  zt_log "cortex-m4f: finished in $(( $(date +%s) - t0 )) s"
  t0=$(date +%s)
  zt_log "cortex-m3: fixed-point firmware build and QEMU mps2-an385 tests (preset cortex-m3)"
  if cmake --preset cortex-m3 >/dev/null && cmake --build --preset cortex-m3; then
    zt_ctest cortex-m3 --preset cortex-m3 || rc=1
  else
    zt_log "cortex-m3: configure or build FAILED"
    rc=1
  fi
  zt_log "cortex-m3: finished in $(( $(date +%s) - t0 )) s"
  return $rc
}

# zt_ctest NAME ARGS...: runs ctest ARGS, shows its output, and adds its counts to
# ZT_PASSED / ZT_FAILED and a "NAME: P/T" entry to ZT_SUITES. A ctest run that does
# not report its counts (configure error, no tests) counts as one failure.
ZT_PASSED=0 ZT_FAILED=0 ZT_SUITES=()
zt_ctest() {
  local name=$1 log rc=0 total failed
  shift
  log=$(mktemp)
  { ctest "$@" 2>&1; echo "$?" > "$log.rc"; } | tee "$log"
  rc=$(cat "$log.rc")
  if read -r failed total < <(sed -n 's/.*tests passed, \([0-9]*\) tests\{0,1\} failed out of \([0-9]*\).*/\1 \2/p' "$log" | tail -n1); then
    ZT_PASSED=$((ZT_PASSED + total - failed)); ZT_FAILED=$((ZT_FAILED + failed))
    ZT_SUITES+=("$name: $((total - failed))/$total")
  else
    ZT_FAILED=$((ZT_FAILED + 1)); ZT_SUITES+=("$name: no result"); rc=1
  fi
  rm -f "$log" "$log.rc"
  return "$rc"
}

# zt_run_fuzz_smoke: builds the libFuzzer targets (preset host-fuzz) and runs their CTest smoke
# runs (label fuzz: every seed, then a few seconds of fuzzing each; docs/fuzzing.md).
zt_run_fuzz_smoke() {
  local rc=0 t0
  t0=$(date +%s)
  zt_log "fuzz: build the fuzzers and run the smoke tests (preset host-fuzz, ctest -L fuzz)"
  if cmake --preset host-fuzz >/dev/null && cmake --build --preset host-fuzz; then
    zt_ctest fuzz --preset host-fuzz || rc=1
  else
    zt_log "fuzz: configure or build FAILED"
    ZT_FAILED=$((ZT_FAILED + 1)); ZT_SUITES+=("fuzz: no result"); rc=1
  fi
  zt_log "fuzz: finished in $(( $(date +%s) - t0 )) s"
  return $rc
}

# zt_run_host_asan: THE host suite of scripts/test: every host test (label vcan aside) built
# with AddressSanitizer + UndefinedBehaviorSanitizer (-fno-sanitize-recover=all: a report fails
# its test) and gcov (preset host-asan), then the coverage gate scripts/coverage-gate over the
# same run (core/ + hal/ lines and branches, can/ and ecu/ lines; counting rules in the script).
# One instrumented build serves both: the sanitizers and the coverage figure see the same tests.
# Report: build/host-asan/coverage/index.html.
zt_run_host_asan() {
  local rc=0 t0 out=build/host-asan
  t0=$(date +%s)
  zt_log "host: the host suite under ASan + UBSan with gcov (preset host-asan)"
  if cmake --preset host-asan >/dev/null && cmake --build --preset host-asan >/dev/null; then
    zt_log "host: built in $(( $(date +%s) - t0 )) s"
    find "$out" -name '*.gcda' -delete
    zt_ctest "host (ASan+UBSan)" --preset host-asan -LE vcan || rc=1
    # The gate's floors are the issue's targets: 98 % lines, 90 % branches (read from gcov's
    # JSON; gcovr's text reading is printed beside it), 100 % of can/ and ecu/ lines.
    if "$ZT_ROOT/scripts/coverage-gate" "$out"; then
      ZT_PASSED=$((ZT_PASSED + 1)); ZT_SUITES+=("coverage gate: 1/1")
    else
      zt_log "coverage: below the gate (scripts/coverage-gate)"
      ZT_FAILED=$((ZT_FAILED + 1)); ZT_SUITES+=("coverage gate: 0/1"); rc=1
    fi
  else
    zt_log "host: host-asan configure or build FAILED"
    ZT_FAILED=$((ZT_FAILED + 1)); ZT_SUITES+=("host (ASan+UBSan): no result"); rc=1
  fi
  zt_log "host: finished in $(( $(date +%s) - t0 )) s (coverage report: $out/coverage/index.html)"
  return $rc
}

# zt_build_release_programs: the optimised host programs the later suites run (preset
# host-release with the VM tests registered: target ztrack_vm_programs) and the benchmarks
# (ztrack_bench, so that they keep compiling); not the unit tests, which run in host-asan.
zt_build_release_programs() {
  local t0
  t0=$(date +%s)
  zt_log "host-release: the programs of the VM suites and the benchmarks (preset host-release)"
  cmake --preset host-release -DZTRACK_VCAN_TESTS=ON >/dev/null &&
    cmake --build --preset host-release --target ztrack_vm_programs ztrack_bench || {
      zt_log "host-release: configure or build FAILED"
      return 1
    }
  zt_log "host-release: built in $(( $(date +%s) - t0 )) s"
}

# zt_run_vm_suites: the SocketCAN suites inside a QEMU VM (label vcan: vcan.suite, the ISO-TP
# test against the kernel's CAN_ISOTP, the fault-injection matrix vcan.faults) over the
# host-release programs they run (target ztrack_vm_programs; already built by the host step).
zt_run_vm_suites() {
  local rc=0 t0
  t0=$(date +%s)
  zt_log "vcan: SocketCAN suites in a QEMU VM (tests/vcan, ctest -L vcan)"
  if cmake --preset host-release -DZTRACK_VCAN_TESTS=ON >/dev/null &&
     cmake --build --preset host-release --target ztrack_vm_programs; then
    zt_ctest vcan --preset host-release -L vcan || rc=1
  else
    zt_log "vcan: configure or build FAILED"
    ZT_FAILED=$((ZT_FAILED + 1)); ZT_SUITES+=("vcan: no result"); rc=1
  fi
  zt_log "vcan: finished in $(( $(date +%s) - t0 )) s"
  return $rc
}
