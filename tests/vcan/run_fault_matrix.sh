#!/usr/bin/env bash
# run_fault_matrix.sh - the fault-injection matrix (docs/fault-injection.md): boots ONE QEMU
# VM (toolchain/vm/run-in-vm.sh, vcan0 + vcan1, instruction-counted time) that runs
# tests/vcan/fault_matrix.sh, one closed loop per row of tests/vcan/fault_rows.txt (ztrack-ecu
# on vcan0, ztrack-sim vehicle on vcan1, ztrack-fault-relay between them injecting the
# row's fault), then judges every row on the host from the candump logs
# (fault_matrix_check.py: expected vs measured reaction, tracking error, invariants on
# every logged frame) and writes the table. Prints PASS/FAIL lines and "N passed, M failed".
#
# usage: run_fault_matrix.sh [--build-dir DIR] [--out DIR] [--doc FILE] [--rows FILE]
#   --doc FILE   also write the table there (docs/fault-injection.md is this file's output)
#   --rows FILE  the rows (default tests/vcan/fault_rows.txt)
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=$ROOT/build/host-release
OUT= DOC= ROWS=$ROOT/tests/vcan/fault_rows.txt
QEMU_ARGS=${VCAN_QEMU_ARGS--icount shift=2,sleep=off}
while [ $# -gt 0 ]; do
  case $1 in
    --build-dir) BUILD=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    --doc) DOC=$2; shift 2 ;;
    --rows) ROWS=$2; shift 2 ;;
    -h|--help) sed -n '2,/^set -uo/{/^set -uo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
    *) echo "run_fault_matrix: unknown argument $1" >&2; exit 2 ;;
  esac
done
BUILD=$(cd "$BUILD" && pwd) || { echo "run_fault_matrix: no build dir" >&2; exit 2; }
OUT=${OUT:-$BUILD/fault-artifacts}
ECU=$BUILD/platform/linux/ztrack-ecu
SIM=$BUILD/sim/ztrack-sim
RELAY=$BUILD/tests/vcan/ztrack-fault-relay
for b in "$ECU" "$SIM" "$RELAY"; do
  [ -x "$b" ] || { echo "FAIL: missing $b (build the project first)"; echo "0 passed, 1 failed"; exit 1; }
done
PY=/usr/bin/python3
"$PY" -c 'import canmatrix.formats, can' 2>/dev/null ||
  { echo "FAIL: python3-canmatrix or python3-can missing"; echo "0 passed, 1 failed"; exit 1; }

rm -rf "$OUT" && mkdir -p "$OUT/vm"
# the paper's trajectory with the vehicle starting on it at the reference speed, 4.5 s of
# tracking: the tracking error before a fault is the controller's steady state (mm), so
# what a fault does to it stands out; the ECU's trip level is then 2 m (docs/ecu-config.md)
"$PY" - "$ROOT/scenarios/paper.json" "$OUT/scenario.json" <<'PYEOF'
import json, sys
d = json.load(open(sys.argv[1]))
d["name"] = "paper-on-path"
d["duration_s"] = 4.5
d["initial_state"] = {"x_m": 0.0, "y_m": 0.0, "psi_rad": 0.0, "v_m_s": d["trajectory"]["speed_m_s"]}
json.dump(d, open(sys.argv[2], "w"), indent=1)
PYEOF
"$SIM" ecu-config "$OUT/scenario.json" --can vcan0 --out "$OUT/ecu.json" ||
  { echo "FAIL: ztrack-sim ecu-config"; echo "0 passed, 1 failed"; exit 1; }

echo "VM timing: ${QEMU_ARGS:-plain TCG (guest time = host time)}"
t0=$(date +%s.%N)
VCAN_QEMU_ARGS=$QEMU_ARGS "$ROOT/toolchain/vm/run-in-vm.sh" -t 900 -i "vcan0 vcan1" \
  -b "$ECU" -b "$SIM" -b "$RELAY" \
  -f "$OUT/scenario.json:/scenario.json" -f "$OUT/ecu.json:/ecu.json" -f "$ROWS:/fault_rows.txt" \
  -f "$ROOT/tests/vcan/fault_matrix.sh:/fault_matrix.sh" \
  -o "$OUT/vm" sh /fault_matrix.sh > "$OUT/console.log" 2>&1
vmrc=$?
t1=$(date +%s.%N)
grep -E "^(row |matrix time|vm:)" "$OUT/console.log"
vm_s=$(awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.1f", b - a}')
echo "VM run (boot + matrix + copy-out + power-off): $vm_s s wall, run-in-vm exit $vmrc"
fail=0
[ "$vmrc" = 0 ] || { echo "FAIL: the VM run ended with $vmrc (see $OUT/console.log)"; fail=1; }
"$PY" "$ROOT/tests/vcan/fault_matrix_check.py" --dbc "$ROOT/hal/dbc/ztrack.dbc" --rows "$ROWS" --dir "$OUT/vm" \
  --ecu-config "$OUT/ecu.json" --vm-wall-s "$vm_s" --table "$OUT/fault-injection.md" ${DOC:+--doc "$DOC"} |
  tee "$OUT/checks.txt"
read -r pass _ nfail _ < <(tail -n 1 "$OUT/checks.txt")
pass=${pass:-0} nfail=${nfail:-1}
nfail=$((nfail + fail))
echo "artefacts: $OUT"
echo "$pass passed, $nfail failed"
[ "$nfail" = 0 ]
