# Shared by scripts/*: repository root, logging and Debian package set-up.
# shellcheck shell=bash
ZT_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
zt_log() { printf '[ztrack] %s\n' "$*" >&2; }

# Debian packages the host build, tests, demo and VM tests need.
ZT_PACKAGES=(
  cmake make g++ pkg-config
  cpputest libeigen3-dev nlohmann-json3-dev libbenchmark-dev
  python3 python3-matplotlib python3-can python3-canmatrix
  can-utils gcovr
  qemu-system-x86 busybox-static cpio kmod xz-utils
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
