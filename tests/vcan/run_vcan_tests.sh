#!/usr/bin/env bash
# run_vcan_tests.sh - the SocketCAN suite: boots ONE QEMU VM (toolchain/vm/run-in-vm.sh,
# Debian's kernel with vcan) that runs tests/vcan/vm_suite.sh (backend tests, the
# ztrack-ecu <-> ztrack-sim vehicle closed loop over vcan0, candump/cansend as peers,
# bad CRC + stale stream, simulator killed), then checks the recorded CAN traffic on the
# host with the DBC through canmatrix (check_vcan_run.py). Prints PASS/FAIL lines and a
# final "N passed, M failed"; exit 0 only if everything passed.
#
# Timing: by default the VM runs with instruction-counted time (qemu -icount shift=2,
# sleep=off): guest time advances with the instructions executed and skips idle time,
# so host load (other builds on the machine) cannot stall the guest's 10 ms loops past
# the 50 ms receive timeouts. --realtime boots plain TCG instead (guest time = host
# time; on a loaded host expect spurious timeouts). docs/linux-platform.md has figures.
#
# usage: run_vcan_tests.sh [--build-dir DIR] [--out DIR] [--track-s S] [--realtime]
#   --build-dir DIR  where ztrack-ecu, ztrack-sim, test_socketcan_vm were built
#                    (default build/host-release)
#   --out DIR        artefacts: console log, candump logs, ECU logs, sim outputs
#                    (default DIR/vcan-artifacts under the build dir)
#   --track-s S      tracking time of the closed-loop run (default 25 s; the paper
#                    scenario settles below 1 cm after about 12 s)
#   --realtime       plain TCG, guest clock = host clock (no -icount)
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=$ROOT/build/host-release
OUT=
TRACK_S=25
QEMU_ARGS=${VCAN_QEMU_ARGS--icount shift=2,sleep=off}
while [ $# -gt 0 ]; do
  case $1 in
    --build-dir) BUILD=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    --track-s) TRACK_S=$2; shift 2 ;;
    --realtime) QEMU_ARGS=; shift ;;
    -h|--help) sed -n '2,/^set -uo/{/^set -uo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
    *) echo "run_vcan_tests: unknown argument $1" >&2; exit 2 ;;
  esac
done
BUILD=$(cd "$BUILD" && pwd) || { echo "run_vcan_tests: no build dir" >&2; exit 2; }
OUT=${OUT:-$BUILD/vcan-artifacts}
ECU=$BUILD/platform/linux/ztrack-ecu
SIM=$BUILD/sim/ztrack-sim
UT=$BUILD/tests/vcan/test_socketcan_vm
REPLAY=$BUILD/platform/linux/ztrack-replay
for b in "$ECU" "$SIM" "$UT" "$REPLAY"; do
  [ -x "$b" ] || { echo "FAIL: missing $b (build the project first)"; echo "0 passed, 1 failed"; exit 1; }
done
PY=/usr/bin/python3   # Debian's python3: python3-canmatrix lives there
if ! "$PY" -c 'import canmatrix.formats' 2>/dev/null; then
  if [ "$(id -u)" = 0 ]; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends python3-canmatrix >/dev/null 2>&1 ||
      { apt-get update -q >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends python3-canmatrix >/dev/null; }
  fi
  "$PY" -c 'import canmatrix.formats' 2>/dev/null || { echo "FAIL: python3-canmatrix missing"; echo "0 passed, 1 failed"; exit 1; }
fi

rm -rf "$OUT" && mkdir -p "$OUT/vm"
# the paper scenario with a bounded tracking time
"$PY" - "$ROOT/scenarios/paper.json" "$OUT/scenario.json" "$TRACK_S" <<'PYEOF'
import json, sys
d = json.load(open(sys.argv[1]))
d["duration_s"] = float(sys.argv[3])
json.dump(d, open(sys.argv[2], "w"), indent=1)
PYEOF
# the ECU's configuration of the same run (docs/ecu-config.md: derived from the scenario,
# so the two agree; config/ecu/paper.json is the same file with 60 s of tracking)
"$SIM" ecu-config "$OUT/scenario.json" --can vcan0 --out "$OUT/ecu.json" ||
  { echo "FAIL: ztrack-sim ecu-config"; echo "0 passed, 1 failed"; exit 1; }

echo "VM timing: ${QEMU_ARGS:-plain TCG (guest time = host time)}"
t0=$(date +%s.%N)
VCAN_QEMU_ARGS=$QEMU_ARGS "$ROOT/toolchain/vm/run-in-vm.sh" -t 600 -p can-utils \
  -b "$ECU" -b "$SIM" -b "$UT" -b candump -b cansend -b canplayer \
  -f "$OUT/scenario.json:/scenario.json" -f "$OUT/ecu.json:/ecu.json" -f "$ROOT/tests/vcan/vm_suite.sh:/vm_suite.sh" \
  -o "$OUT/vm" sh /vm_suite.sh > "$OUT/console.log" 2>&1
vmrc=$?
t1=$(date +%s.%N)
grep -E "^(PASS|FAIL|  |time |vm|[0-9]+ passed)" "$OUT/console.log" | grep -v "^\[ *[0-9.]*\]"
vm_pass=0 vm_fail=0
if [ -f "$OUT/vm/vm_result.txt" ]; then
  read -r vm_pass _ vm_fail _ < "$OUT/vm/vm_result.txt"
else
  echo "FAIL: the VM suite left no result (run-in-vm exit $vmrc; see $OUT/console.log)"
  tail -n 20 "$OUT/console.log"
  vm_fail=$((vm_fail + 1))
fi
vm_s=$(awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.1f", b - a}')
echo "VM run (boot + suite + power-off): $vm_s s, run-in-vm exit $vmrc"

"$PY" "$ROOT/tests/vcan/check_vcan_run.py" --dbc "$ROOT/hal/dbc/ztrack.dbc" --dir "$OUT/vm" | tee "$OUT/host_checks.txt"
read -r h_pass _ h_fail _ < <(tail -n 1 "$OUT/host_checks.txt")
h_pass=${h_pass:-0} h_fail=${h_fail:-1}
# The ECU's candump log of run e, replayed offline through the ECU step (docs/replay.md):
# the frames it produces must equal the recorded ones bit for bit; python-can reads both logs.
if [ -s "$OUT/vm/run4_ecu.candump" ] &&
   "$REPLAY" --config "$OUT/ecu.json" --candump "$OUT/vm/run4_ecu.candump" > "$OUT/replay.txt" 2>&1; then
  echo "PASS: replay: $(head -n 1 "$OUT/replay.txt" | sed 's/^ztrack-replay: //')"; h_pass=$((h_pass + 1))
else
  echo "FAIL: replay of run e's ECU log: $(tail -n 1 "$OUT/replay.txt" 2>/dev/null)"; h_fail=$((h_fail + 1))
fi
if "$PY" -c 'import can' 2>/dev/null; then
  while read -r line; do
    echo "$line"
    case $line in PASS:*) h_pass=$((h_pass + 1)) ;; *) h_fail=$((h_fail + 1)) ;; esac
  done < <("$PY" "$ROOT/tests/vcan/candump_python_can.py" "$OUT/vm/run4_ecu.candump" "$OUT/vm/run4_vehicle.candump")
fi
pass=$((vm_pass + h_pass)) fail=$((vm_fail + h_fail))
[ "$vmrc" = 0 ] || [ "$vm_fail" -gt 0 ] || fail=$((fail + 1))
echo "artefacts: $OUT"
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
