#!/bin/sh
# fault_matrix.sh - runs INSIDE the QEMU VM (dash + busybox), started by run_fault_matrix.sh:
# one closed-loop run per row of /fault_rows.txt, the ECU on vcan0, the vehicle on vcan1,
# ztrack-fault-relay between them injecting the row's fault 1.5 s after engagement.
# Needs in /bin: ztrack-ecu ztrack-sim ztrack-fault-relay; /scenario.json, /ecu.json (same run).
# Leaves per row in /out/ROW: ecu.candump ecu.csv ecu.txt vehicle.candump sim/ sim.txt relay.txt time.txt.
AT=1.5
now_ms() { awk '{printf "%d\n", $1 * 1000}' /proc/uptime; }
wait_gone() {  # wait_gone PID SECS
  i=0
  while kill -0 "$1" 2>/dev/null && [ $i -lt $(($2 * 10)) ]; do sleep 0.1; i=$((i + 1)); done
  ! kill -0 "$1" 2>/dev/null
}
echo "vm: $(uname -r), faults at ${AT} s after engagement"
t_all=$(now_ms)
grep -v '^#' /fault_rows.txt | grep -v '^ *$' | while IFS='|' read -r name spec for_s expected what; do
  name=$(echo $name) spec=$(echo $spec) for_s=$(echo $for_s)
  d=/out/$name
  mkdir -p $d
  t0=$(now_ms)
  ztrack-ecu --can vcan0 --config /ecu.json --log $d/ecu.csv --candump $d/ecu.candump > $d/ecu.txt 2>&1 &
  ecu=$!
  ztrack-sim vehicle --can vcan1 --scenario /scenario.json --out $d/sim --candump $d/vehicle.candump \
    --engage-timeout 10 > $d/sim.txt 2>&1 &
  sim=$!
  ztrack-fault-relay --ecu-if vcan0 --vehicle-if vcan1 --fault "$spec" --at $AT --for "$for_s" \
    --ecu-pid $ecu --vehicle-pid $sim > $d/relay.txt 2>&1 &
  relay=$!
  wait_gone $sim 30 || kill -KILL $sim
  wait $sim 2>/dev/null; simrc=$?
  sleep 0.3
  kill -CONT $ecu 2>/dev/null
  kill -TERM $ecu
  wait_gone $ecu 8 || kill -KILL $ecu
  wait $ecu; ecurc=$?
  kill -TERM $relay; wait $relay
  ip link set vcan0 up 2>/dev/null
  echo "$(( $(now_ms) - t0 )) ms, ecu exit $ecurc, vehicle exit $simrc" > $d/time.txt
  echo "row $name ($spec): $(cat $d/time.txt); $(grep -o 'final state [A-Z_]* (reason [A-Z_]*)' $d/ecu.txt)"
done
echo "matrix time: $(( $(now_ms) - t_all )) ms" | tee /out/matrix_time.txt
