#!/bin/sh
# vm_suite.sh - runs INSIDE the QEMU VM (dash + busybox), started by run_vcan_tests.sh.
# Needs in /bin: test_socketcan_vm ztrack-ecu ztrack-sim candump cansend canplayer, /scenario.json
# (the tracking scenario, for the vehicle) and /ecu.json (the ECU configuration of the
# same run, written from it by `ztrack-sim ecu-config`). Everything the host-side checks need is left in /out
# (copied out by run-in-vm.sh -o). Prints PASS/FAIL lines and "N passed, M failed".
IF=vcan0
pass=0 fail=0
ok()  { echo "PASS: $*"; pass=$((pass + 1)); }
bad() { echo "FAIL: $*"; fail=$((fail + 1)); }
now_ms() { awk '{printf "%d\n", $1 * 1000}' /proc/uptime; }

# candump has no ready signal: wait until its receiver shows in rcvlist_all
nrx() { grep -c "^ *$IF " /proc/net/can/rcvlist_all; }
wait_rx() {
  i=0
  while [ "$(nrx)" -le "$1" ] && [ $i -lt 100 ]; do sleep 0.05; i=$((i + 1)); done
}
start_dump() {  # start_dump FILE: candump -L of everything until 2 s of silence
  n0=$(nrx)
  candump -L -T 2000 "$IF" > "$1" 2>/dev/null &
  dump_pid=$!
  wait_rx "$n0"
}
# wait_gone PID SECS: wait for a background process to end (max SECS); 0 if it did
wait_gone() {
  i=0
  while kill -0 "$1" 2>/dev/null && [ $i -lt $(($2 * 10)) ]; do sleep 0.1; i=$((i + 1)); done
  ! kill -0 "$1" 2>/dev/null
}

echo "vm: $(uname -r), $(nproc) cpu, $(grep -c . /proc/net/can/rcvlist_all) rcvlist lines"
t_start=$(now_ms)

# ---------------------------------------------------------------- a. backend
t0=$(now_ms)
if test_socketcan_vm -v -xg CanBusContract > /out/socketcan.txt 2>&1; then
  ok "a: SocketCAN backend on $IF ($(grep -o '[0-9]* ran' /out/socketcan.txt) tests)"
else
  bad "a: SocketCAN backend on $IF"
fi
grep -E "^(TEST|OK|Errors|.*error:)" /out/socketcan.txt | sed 's/^/  /'
# the CanBus contract (tests/hal/can_bus_contract.hpp), the suite the loopback passes on the host
if test_socketcan_vm -v -g CanBusContract > /out/contract.txt 2>&1; then
  ok "a: CanBus contract on SocketCAN $IF ($(grep -o '[0-9]* ran' /out/contract.txt) tests)"
else
  bad "a: CanBus contract on SocketCAN $IF"
fi
grep -E "^(TEST|OK|Errors|.*error:)" /out/contract.txt | sed 's/^/  /'
echo "time a: $(( $(now_ms) - t0 )) ms" | tee /out/time_a.txt

# ---------------------------------------------------------------- b/c. closed loop
t0=$(now_ms)
start_dump /out/run1.candump
ztrack-ecu --can "$IF" --config /ecu.json --log /out/run1_ecu.csv > /out/run1_ecu.txt 2>&1 &
ecu=$!
sleep 0.3
ztrack-sim vehicle --can "$IF" --scenario /scenario.json --out /out/run1 > /out/run1_sim.txt 2>&1
simrc=$?
kill -TERM $ecu
wait $ecu; ecurc=$?
wait $dump_pid
sed 's/^/  ecu: /' /out/run1_ecu.txt | tail -n 12
sed 's/^/  sim: /' /out/run1_sim.txt | tail -n 8
if [ $simrc = 0 ]; then ok "b: ztrack-sim vehicle: ECU engaged over $IF (exit 0)"; else bad "b: ztrack-sim vehicle exit $simrc"; fi
if [ $ecurc = 0 ]; then ok "b: ztrack-ecu ended cleanly on SIGTERM"; else bad "b: ztrack-ecu exit $ecurc"; fi
echo "time b: $(( $(now_ms) - t0 )) ms" | tee /out/time_b.txt

# ---------------------------------------------------------------- c. bad CRC, stale state
# The vehicle stops publishing VEHICLE_STATE at 4 s (POSE continues); before that a
# VEHICLE_STATE frame with a wrong CRC is injected by cansend: the ECU must ignore it.
t0=$(now_ms)
start_dump /out/run2.candump
ztrack-ecu --can "$IF" --config /ecu.json --log /out/run2_ecu.csv > /out/run2_ecu.txt 2>&1 &
ecu=$!
sleep 0.3
ztrack-sim vehicle --can "$IF" --scenario /scenario.json --stop-state-at 4 --duration 6 \
  --out /out/run2 > /out/run2_sim.txt 2>&1 &
sim=$!
sleep 3
cansend "$IF" 120#00A1B2C3D4E5F607   # CRC byte 0x00 is wrong for this payload
wait $sim; simrc=$?
kill -TERM $ecu
wait $ecu; ecurc=$?
wait $dump_pid
sed 's/^/  ecu: /' /out/run2_ecu.txt | tail -n 10
if grep -q "SAFE_STOP" /out/run2_ecu.txt && grep -q "VEHICLE_STATE_TIMEOUT" /out/run2_ecu.txt; then
  ok "c: ECU log reports SAFE_STOP with VEHICLE_STATE_TIMEOUT after the state stream stopped"
else
  bad "c: ECU log has no SAFE_STOP / VEHICLE_STATE_TIMEOUT line"
fi
echo "time c: $(( $(now_ms) - t0 )) ms" | tee /out/time_c.txt

# ---------------------------------------------------------------- d. simulator killed
t0=$(now_ms)
start_dump /out/run3.candump
ztrack-ecu --can "$IF" --config /ecu.json --log /out/run3_ecu.csv > /out/run3_ecu.txt 2>&1 &
ecu=$!
sleep 0.3
ztrack-sim vehicle --can "$IF" --scenario /scenario.json --out /out/run3 > /out/run3_sim.txt 2>&1 &
sim=$!
sleep 4
kill -KILL $sim
wait $sim 2>/dev/null
sleep 1.5
if kill -0 $ecu 2>/dev/null; then ok "d: ECU still alive after the simulator was killed"; else bad "d: ECU died with the simulator"; fi
kill -TERM $ecu
if wait_gone $ecu 10; then ok "d: ECU ended within 10 s of SIGTERM"; else bad "d: ECU did not end"; kill -KILL $ecu; fi
wait $ecu; ecurc=$?
wait $dump_pid
sed 's/^/  ecu: /' /out/run3_ecu.txt | tail -n 10
if grep -q "SAFE_STOP" /out/run3_ecu.txt && grep -Eq "POSE_TIMEOUT|VEHICLE_STATE_TIMEOUT|ENGAGE_REQUEST_TIMEOUT" /out/run3_ecu.txt; then
  ok "d: ECU log says SAFE_STOP and why ($(grep -Eo 'POSE_TIMEOUT|VEHICLE_STATE_TIMEOUT|ENGAGE_REQUEST_TIMEOUT' /out/run3_ecu.txt | head -n 1))"
else
  bad "d: ECU log has no SAFE_STOP line with a timeout reason"
fi
echo "time d: $(( $(now_ms) - t0 )) ms" | tee /out/time_d.txt

# ---------------------------------------------------------------- e. SIGTERM while tracking
# The ECU is stopped mid-run: it must safe-stop (reason SHUTDOWN), brake the vehicle to standstill and exit 0.
t0=$(now_ms)
start_dump /out/run4.candump
ztrack-ecu --can "$IF" --config /ecu.json --log /out/run4_ecu.csv --candump /out/run4_ecu.candump > /out/run4_ecu.txt 2>&1 &
ecu=$!
sleep 0.3
ztrack-sim vehicle --can "$IF" --scenario /scenario.json --out /out/run4 --candump /out/run4_vehicle.candump > /out/run4_sim.txt 2>&1 &
sim=$!
sleep 4
kill -TERM $ecu
if wait_gone $ecu 8; then ok "e: ECU ended within 8 s of SIGTERM while tracking"; else bad "e: ECU still running 8 s after SIGTERM"; kill -KILL $ecu; fi
wait $ecu; ecurc=$?
wait $sim; simrc=$?
wait $dump_pid
sed 's/^/  ecu: /' /out/run4_ecu.txt | tail -n 8
if [ $ecurc = 0 ]; then ok "e: ztrack-ecu exit 0 after the safe stop"; else bad "e: ztrack-ecu exit $ecurc"; fi
if grep -q "TRACKING -> SAFE_STOP (reason SHUTDOWN" /out/run4_ecu.txt && grep -q "SAFE_STOP -> INIT" /out/run4_ecu.txt; then
  ok "e: ECU log: TRACKING -> SAFE_STOP (SHUTDOWN) -> INIT at standstill"
else
  bad "e: ECU log lacks the SHUTDOWN safe stop to INIT"
fi
echo "time e: $(( $(now_ms) - t0 )) ms" | tee /out/time_e.txt

# ---------------------------------------------------------------- f. interface down and up
# vcan0 goes down for 0.5 s under a running loop: both ends see the bus Down, re-open when
# it is back; the ECU leaves TRACKING for SAFE_STOP with reason BUS_OFF (a fault).
t0=$(now_ms)
start_dump /out/run5.candump
ztrack-ecu --can "$IF" --config /ecu.json --log /out/run5_ecu.csv > /out/run5_ecu.txt 2>&1 &
ecu=$!
sleep 0.3
ztrack-sim vehicle --can "$IF" --scenario /scenario.json --duration 6 --out /out/run5 > /out/run5_sim.txt 2>&1 &
sim=$!
sleep 3
ip link set "$IF" down
sleep 0.5
ip link set "$IF" up
wait $sim
sleep 0.5
kill -TERM $ecu
wait_gone $ecu 8 || kill -KILL $ecu
wait $ecu
kill $dump_pid 2>/dev/null; wait $dump_pid
sed 's/^/  ecu: /' /out/run5_ecu.txt | grep -E "bus|BUS_OFF|summary" | tail -n 6
if grep -q "bus ok -> down" /out/run5_ecu.txt && grep -q "bus down -> ok" /out/run5_ecu.txt; then
  ok "f: ECU saw its bus go down and re-opened it ($(grep -o 'reopens [0-9]*' /out/run5_ecu.txt | tail -n 1))"
else
  bad "f: ECU did not report bus down / re-open"
fi
if grep -q "bus ok -> down" /out/run5_sim.txt && grep -q "bus down -> ok" /out/run5_sim.txt; then
  ok "f: the simulator saw the bus go down and re-opened it"
else
  bad "f: the simulator did not report bus down / re-open"
fi
if grep -q "SAFE_STOP because BUS_OFF" /out/run5_ecu.txt; then ok "f: ECU left TRACKING with reason BUS_OFF"; else bad "f: no SAFE_STOP because BUS_OFF"; fi
echo "time f: $(( $(now_ms) - t0 )) ms" | tee /out/time_f.txt

# ---------------------------------------------------------------- g. start with the bus down
# ztrack-ecu started while vcan0 is down waits for it instead of giving up.
t0=$(now_ms)
ip link set "$IF" down
ztrack-ecu --can "$IF" --config /ecu.json > /out/run6_ecu.txt 2>&1 &
ecu=$!
sleep 1
ip link set "$IF" up
sleep 1
kill -TERM $ecu
wait_gone $ecu 8 || kill -KILL $ecu
wait $ecu; ecurc=$?
sed 's/^/  ecu: /' /out/run6_ecu.txt | grep -E "not ready|bus" | head -n 3
if [ $ecurc = 0 ] && grep -q "not ready" /out/run6_ecu.txt && grep -q "bus down -> ok" /out/run6_ecu.txt; then
  ok "g: ztrack-ecu started on a down interface waited and opened it when it came up"
else
  bad "g: ztrack-ecu on a down interface (exit $ecurc)"
fi
echo "time g: $(( $(now_ms) - t0 )) ms" | tee /out/time_g.txt

# ---------------------------------------------------------------- h. canplayer reads our logs
# The first 300 lines of the vehicle's candump log of run e (its --candump) played back
# onto vcan0 by can-utils' canplayer (the assignment vcan0=vcan0 skips the "ztrack"
# records) while candump records: every frame line comes back. The ECU's log of run e is
# replayed offline on the host (run_vcan_tests.sh: ztrack-replay, python-can).
t0=$(now_ms)
head -n 300 /out/run4_vehicle.candump > /tmp/play.candump
want=$(grep -c " $IF " /tmp/play.candump)
start_dump /out/played.candump
canplayer -I /tmp/play.candump "$IF=$IF"; prc=$?
wait $dump_pid
got=$(grep -c " $IF " /out/played.candump)
if [ $prc = 0 ] && [ "$got" = "$want" ] && [ "$want" -gt 200 ]; then
  ok "h: canplayer played the vehicle's --candump log: $got of $want frames on the bus"
else
  bad "h: canplayer on the vehicle's --candump log (exit $prc, $got of $want frames)"
fi
echo "time h: $(( $(now_ms) - t0 )) ms" | tee /out/time_h.txt

echo "vm suite time: $(( $(now_ms) - t_start )) ms"
echo "$pass passed, $fail failed" | tee /out/vm_result.txt
[ $fail = 0 ]
