#!/bin/sh
# route_vm.sh - runs INSIDE the QEMU VM (dash + busybox; run-in-vm.sh -m can-isotp, vcan0 +
# vcan1), started by run_route_tests.sh: route uploads with ztrack-route, can-utils isotpsend
# and raw cansend frames. Needs in /bin: ztrack-route ztrack-route-peer ztrack-fault-relay
# isotpsend cansend candump; /rt (fixtures of run_route_tests.sh: route.key, *.json, *.hex,
# *.frames, bad_routes.txt). Leaves everything in /out for the host-side judge (route_check.py).
#
# Phase "peer": ztrack-route against ztrack-route-peer (the kernel's ISO-TP receiver + the
# route check, no planning): the answers and exit status of every bad route, and the 2 %
# loss test through ztrack-fault-relay (planner on vcan1, receiver on vcan0).
RT=/rt
O=/out
N_LOSS=${N_LOSS:-200}
now_ms() { awk '{printf "%d\n", $1 * 1000}' /proc/uptime; }
cp $RT/route.key /tmp/route.key && chmod 600 /tmp/route.key
K=/tmp/route.key
echo "vm: $(uname -r)"

# ---------------------------------------------------------------- phase peer
mkdir -p $O/peer
t0=$(now_ms)
candump -L vcan0 > $O/peer/vcan0.candump 2>/dev/null &
dump=$!
ztrack-route-peer --if vcan0 --key $K > $O/peer/peer.txt 2>&1 &
peer=$!
sleep 0.3
# (a) isotpsend with the script's payload (freshness 1)
ztrack-route --listen --route-id 1 -i vcan0 --timeout 3 > $O/peer/a_isotpsend.txt 2>&1 &
l=$!
sleep 0.2
isotpsend -s 6A0 -d 6A8 -p CC:CC vcan0 < $RT/a_isotpsend.hex
wait $l; echo "rc=$?" >> $O/peer/a_isotpsend.txt
# (b) ztrack-route with the counter file (provisioned at 1)
ztrack-route --counter /tmp/planner.counter --provision-counter 1 > /dev/null
ztrack-route $RT/b_second.json --key $K --counter /tmp/planner.counter -i vcan0 > $O/peer/b_second.txt 2>&1
echo "rc=$?" >> $O/peer/b_second.txt
# (c) the bad routes: NAME|KIND|ARG|... (bad_routes.txt, written by run_route_tests.sh)
grep -v '^#' $RT/bad_routes.txt | while IFS='|' read -r name kind arg id expect what; do
  f=$O/peer/bad_$name.txt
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
done
kill $peer; wait $peer 2>/dev/null
# (d) 2 % loss on the upload path: planner on vcan1, relay, receiver on vcan0
ztrack-route-peer --if vcan0 --key $K > $O/peer/loss_peer.txt 2>&1 &
peer=$!
ztrack-fault-relay --ecu-if vcan0 --vehicle-if vcan1 --fault loss=0.02 --ids 6A0,6A8 --from-start --at 0 --seed 7 \
  > $O/peer/loss_relay.txt 2>&1 &
relay=$!
sleep 0.3
i=0
: > $O/peer/loss.txt
while [ $i -lt $N_LOSS ]; do
  id=$((1000 + i))
  out=$(ztrack-route $RT/loss.json --key $K --counter /tmp/planner.counter --route-id $id -i vcan1 --timeout 2.5 2>&1)
  echo "try=$i rc=$? $out" >> $O/peer/loss.txt
  i=$((i + 1))
done
kill -TERM $relay; wait $relay
kill $peer; wait $peer 2>/dev/null
kill $dump; wait $dump 2>/dev/null
echo "phase peer: $(( $(now_ms) - t0 )) ms" | tee $O/peer/time.txt
