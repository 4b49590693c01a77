#!/bin/sh
# route_vm.sh - runs INSIDE the QEMU VM (dash + busybox; run-in-vm.sh -m can-isotp, vcan0 +
# vcan1), started by run_route_tests.sh: route uploads with ztrack-route, can-utils isotpsend
# and raw cansend frames. Needs in /bin: ztrack-ecu ztrack-sim ztrack-route ztrack-fault-relay
# isotpsend cansend candump; /rt (fixtures of run_route_tests.sh: route.key, *.json, *.hex,
# *.frames, bad_routes.txt). Leaves everything in /out for the host-side judge (route_check.py).
#
# Phase "goal": ztrack-ecu waiting in INIT for a route and ztrack-sim vehicle on vcan0; route A from isotpsend, driven to its goal. Phase "drive": the
# ECU restarted (same freshness file), route B from ztrack-route, route C joined mid-drive,
# the bad routes while C is driven, then N_LOSS uploads through ztrack-fault-relay with 2 %
# loss (planner on vcan1, ECU and vehicle on vcan0); candump -L of vcan0 throughout.
RT=/rt
O=/out
N_LOSS=${N_LOSS:-200}
now_ms() { awk '{printf "%d\n", $1 * 1000}' /proc/uptime; }
cp $RT/route.key /tmp/route.key && chmod 600 /tmp/route.key
K=/tmp/route.key
echo "vm: $(uname -r)"

# (c) the bad routes: NAME|KIND|INPUT|ID|... (bad_routes.txt, written by route_fixtures.py)
bad_routes() {  # bad_routes DIR
  grep -v '^#' $RT/bad_routes.txt | while IFS='|' read -r name kind arg id expect what; do
    f=$1/bad_$name.txt
    case $kind in
      payload) ztrack-route --payload $RT/$arg -i vcan0 > $f 2>&1; echo "rc=$?" >> $f ;;
      route) ztrack-route $RT/$arg --key $K --counter /tmp/planner.counter -i vcan0 > $f 2>&1; echo "rc=$?" >> $f ;;
      frames)
        ztrack-route --listen --route-id $id -i vcan0 --timeout 4 > $f 2>&1 &
        l=$!
        sleep 0.2
        while read -r fr; do cansend vcan0 "$fr"; sleep 0.01; done < $RT/$arg
        wait $l; echo "rc=$?" >> $f ;;
    esac
    sleep 0.2
  done
}

# ---------------------------------------------------------------- phase goal
wait_gone() {  # wait_gone PID SECS
  i=0
  while kill -0 "$1" 2>/dev/null && [ $i -lt $(($2 * 10)) ]; do sleep 0.1; i=$((i + 1)); done
  ! kill -0 "$1" 2>/dev/null
}
stop_ecu() {  # stop_ecu PID
  kill -TERM $1 2>/dev/null
  wait_gone $1 8 || kill -KILL $1
  wait $1 2>/dev/null
}
cp $RT/route.key /tmp/ecu.key && chmod 600 /tmp/ecu.key
ztrack-route --counter /tmp/ecu.counter --provision-counter 0 > /dev/null
mkdir -p $O/goal
t0=$(now_ms)
ztrack-ecu --can vcan0 --config $RT/ecu.json --log $O/goal/ecu.csv > $O/goal/ecu.txt 2>&1 &
ecu=$!
ztrack-sim vehicle --can vcan0 --scenario $RT/scenario_goal.json --out $O/goal/sim --engage-timeout 20 \
  > $O/goal/sim.txt 2>&1 &
sim=$!
sleep 1
ztrack-route --listen --route-id 1 -i vcan0 --timeout 3 > $O/goal/a_isotpsend.txt 2>&1 &
l=$!
sleep 0.2
isotpsend -s 6A0 -d 6A8 -p CC:CC vcan0 < $RT/a_isotpsend.hex
wait $l; echo "rc=$?" >> $O/goal/a_isotpsend.txt
wait_gone $sim 40 || kill -KILL $sim
wait $sim 2>/dev/null; echo "vehicle exit $?" >> $O/goal/sim.txt
stop_ecu $ecu
echo "phase goal: $(( $(now_ms) - t0 )) ms" | tee $O/goal/time.txt

# ---------------------------------------------------------------- phase drive
D=$O/drive
mkdir -p $D
t0=$(now_ms)
ztrack-route --counter /tmp/planner.counter --provision-counter 1 > /dev/null
candump -L vcan0 > $D/vcan0.candump 2>/dev/null &
dump=$!
ztrack-ecu --can vcan0 --config $RT/ecu.json --log $D/ecu.csv > $D/ecu.txt 2>&1 &
ecu=$!
ztrack-sim vehicle --can vcan0 --scenario $RT/scenario_drive.json --out $D/sim --engage-timeout 20 \
  > $D/sim.txt 2>&1 &
sim=$!
sleep 1
ztrack-route $RT/b_second.json --key $K --counter /tmp/planner.counter -i vcan0 > $D/b_first.txt 2>&1
echo "rc=$?" >> $D/b_first.txt
sleep ${QUIET_S:-3}   # engagement, then a stretch without uploads (the period's baseline)
ztrack-route $RT/c_join.json --key $K --counter /tmp/planner.counter -i vcan0 > $D/c_join.txt 2>&1
echo "rc=$?" >> $D/c_join.txt
sleep ${JOIN_S:-9}   # C's join leg driven: on C's line
bad_routes $D
ztrack-fault-relay --ecu-if vcan0 --vehicle-if vcan1 --fault loss=0.02 --ids 6A0,6A8 --from-start --at 0 --seed 7 \
  > $D/loss_relay.txt 2>&1 &
relay=$!
sleep 0.3
ztrack-route $RT/loss.json --key $K --counter /tmp/planner.counter --route-id 1000 --repeat $N_LOSS -i vcan1 \
  --timeout 2.5 > $D/loss.txt 2>&1
kill -TERM $relay; wait $relay
sleep 0.5
kill -TERM $sim; wait_gone $sim 10 || kill -KILL $sim
wait $sim 2>/dev/null; echo "vehicle exit $?" >> $D/sim.txt
stop_ecu $ecu
kill $dump; wait $dump 2>/dev/null
echo "phase drive: $(( $(now_ms) - t0 )) ms" | tee $D/time.txt
