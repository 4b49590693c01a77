#!/usr/bin/env bash
# run_route_tests.sh - routes over CAN in the VM (docs/routes-vm.md): writes the fixtures
# (key, route files, payloads of scripts/make-route-payload, raw ISO-TP frame lists, the
# bad-route rows), boots ONE QEMU VM (toolchain/vm/run-in-vm.sh -m can-isotp, vcan0 + vcan1,
# instruction-counted time) running tests/vcan/route_vm.sh, then judges the logs on the host
# (tests/vcan/route_check.py) and writes the table. Prints PASS/FAIL lines and "N passed, M failed".
#
# usage: run_route_tests.sh [--build-dir DIR] [--out DIR] [--doc FILE] [--loss-tries N]
#   --doc FILE       also write the table there (docs/routes-vm.md is this file's output)
#   --loss-tries N   uploads of the 2 % loss test (default 200)
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=$ROOT/build/host-release
OUT= DOC= N_LOSS=200
QEMU_ARGS=${VCAN_QEMU_ARGS--icount shift=2,sleep=off}
while [ $# -gt 0 ]; do
  case $1 in
    --build-dir) BUILD=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    --doc) DOC=$2; shift 2 ;;
    --loss-tries) N_LOSS=$2; shift 2 ;;
    -h|--help) sed -n '2,/^set -uo/{/^set -uo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
    *) echo "run_route_tests: unknown argument $1" >&2; exit 2 ;;
  esac
done
BUILD=$(cd "$BUILD" && pwd) || { echo "run_route_tests: no build dir" >&2; exit 2; }
OUT=${OUT:-$BUILD/route-artifacts}
ROUTE=$BUILD/platform/linux/ztrack-route
ECU=$BUILD/platform/linux/ztrack-ecu
SIM=$BUILD/sim/ztrack-sim
RELAY=$BUILD/tests/vcan/ztrack-fault-relay
for b in "$ROUTE" "$RELAY" "$ECU" "$SIM"; do
  [ -x "$b" ] || { echo "FAIL: missing $b (build the project first)"; echo "0 passed, 1 failed"; exit 1; }
done
PY=/usr/bin/python3
MK=$ROOT/scripts/make-route-payload
rm -rf "$OUT" && mkdir -p "$OUT/vm" "$OUT/rt"
RT=$OUT/rt

# ---------------------------------------------------------------- fixtures
echo 2b7e151628aed2a6abf7158809cf4f3c > "$RT/route.key"
"$PY" "$ROOT/tests/vcan/route_fixtures.py" --out "$RT" --make-route-payload "$MK" \
  --scenario "$ROOT/scenarios/paper.json" --sim "$SIM" ||
  { echo "FAIL: route fixtures"; echo "0 passed, 1 failed"; exit 1; }

echo "VM timing: ${QEMU_ARGS:-plain TCG (guest time = host time)}"
t0=$(date +%s.%N)
VCAN_QEMU_ARGS=$QEMU_ARGS "$ROOT/toolchain/vm/run-in-vm.sh" -t 600 -m can-isotp -i "vcan0 vcan1" -p can-utils \
  -b "$ROUTE" -b "$RELAY" -b "$ECU" -b "$SIM" -b isotpsend -b cansend -b candump \
  -f "$RT:/rt" -f "$ROOT/tests/vcan/route_vm.sh:/route_vm.sh" \
  -o "$OUT/vm" sh -c "N_LOSS=$N_LOSS sh /route_vm.sh" > "$OUT/console.log" 2>&1
vmrc=$?
t1=$(date +%s.%N)
grep -E "^(phase |vm:)" "$OUT/console.log"
vm_s=$(awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.1f", b - a}')
echo "VM run (boot + routes + copy-out + power-off): $vm_s s wall, run-in-vm exit $vmrc"
fail=0
[ "$vmrc" = 0 ] || { echo "FAIL: the VM run ended with $vmrc (see $OUT/console.log)"; fail=1; }
"$PY" "$ROOT/tests/vcan/route_check.py" --dir "$OUT/vm" --rt "$RT" --loss-tries "$N_LOSS" --vm-wall-s "$vm_s" \
  --table "$OUT/routes-vm.md" ${DOC:+--doc "$DOC"} | tee "$OUT/checks.txt"
read -r pass _ nfail _ < <(tail -n 1 "$OUT/checks.txt")
pass=${pass:-0} nfail=${nfail:-1}
nfail=$((nfail + fail))
echo "artefacts: $OUT"
echo "$pass passed, $nfail failed"
[ "$nfail" = 0 ]
