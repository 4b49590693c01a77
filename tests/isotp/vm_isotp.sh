#!/bin/sh
# vm_isotp.sh - runs INSIDE the QEMU VM (toolchain/vm/run-in-vm.sh -m can-isotp): the core's
# ISO-TP receiver and sender (isotp_kernel_peer, raw CAN socket) against the kernel's
# CAN_ISOTP stack (can-utils isotpsend / isotprecv) on vcan0. Prints PASS/FAIL lines and
# "isotp vm: N passed, M failed".
IF=vcan0
pass=0 fail=0
ok()  { echo "PASS: $*"; pass=$((pass + 1)); }
bad() { echo "FAIL: $*"; fail=$((fail + 1)); }
ROUTE=$(isotp_kernel_peer route-hex)

# kernel sender -> core receiver: peer_recv NAME BS STMIN_US "ISOTPSEND OPTIONS" -> /tmp/NAME.txt, rc
peer_recv() {
  isotp_kernel_peer recv $IF "$2" "$3" > /tmp/$1.txt 2>&1 &
  p=$!
  sleep 0.3
  echo "$ROUTE" | isotpsend $4 -s 6A0 -d 6A8 $IF
  wait $p
  echo $?
}

rc=$(peer_recv a 0 0 "")
if [ "$rc" = 0 ] && grep -q "route=ACCEPTED fc=1" /tmp/a.txt && [ "$(sed -n 2p /tmp/a.txt)" = "$ROUTE" ]; then
  ok "a: isotpsend (kernel) -> core receiver, 258-byte route, BS 0: whole, decodes ACCEPTED, 1 FC"
else bad "a: isotpsend -> core receiver (rc $rc)"; cat /tmp/a.txt; fi

rc=$(peer_recv b 4 2000 "")
if [ "$rc" = 0 ] && grep -q "route=ACCEPTED fc=9" /tmp/b.txt && [ "$(sed -n 2p /tmp/b.txt)" = "$ROUTE" ]; then
  ok "b: isotpsend -> core receiver, BS 4, STmin 2 ms: whole, 9 FCs (36 CFs)"
else bad "b: isotpsend -> core receiver BS 4 STmin 2 ms (rc $rc)"; cat /tmp/b.txt; fi

rc=$(peer_recv c 0 0 "-p CC:CC -P a")
if [ "$rc" = 0 ] && grep -q "route=ACCEPTED" /tmp/c.txt; then
  ok "c: isotpsend with padding and its rx padding check (-P a) accepts the core's padded FC"
else bad "c: padded isotpsend (rc $rc)"; cat /tmp/c.txt; fi

isotp_kernel_peer recv $IF 0 0 > /tmp/d.txt 2>&1 &
p=$!
sleep 0.3
isotpsend -s 6A0 -d 6A8 -D 600 $IF 2> /tmp/d_send.txt
wait $p; rc=$?
if [ "$rc" = 1 ] && grep -q "isotp_error=overflow" /tmp/d.txt; then
  ok "d: 600 bytes into the 512-byte core receiver: overflow reported, FC.OVFLW"
else bad "d: overflow (rc $rc)"; cat /tmp/d.txt; fi

# core sender -> kernel receiver
core_send() {  # core_send NAME "ISOTPRECV OPTIONS"
  isotprecv $2 -s 6A8 -d 6A0 $IF > /tmp/$1.txt 2>&1 &
  p=$!
  sleep 0.3
  echo "$ROUTE" | isotp_kernel_peer send $IF > /tmp/$1_send.txt 2>&1
  s=$?
  wait $p
  echo $s
}
rc=$(core_send e "")
if [ "$rc" = 0 ] && [ "$(tr -d '\n' < /tmp/e.txt | sed 's/ *$//')" = "$ROUTE" ]; then
  ok "e: core sender -> isotprecv (kernel): 258 bytes whole"
else bad "e: core sender -> isotprecv (rc $rc)"; cat /tmp/e.txt /tmp/e_send.txt; fi

rc=$(core_send f "-b 3 -m 05")
if [ "$rc" = 0 ] && [ "$(tr -d '\n' < /tmp/f.txt | sed 's/ *$//')" = "$ROUTE" ]; then
  ok "f: core sender -> isotprecv BS 3, STmin 5 ms: whole"
else bad "f: core sender -> isotprecv BS 3 STmin 5 ms (rc $rc)"; cat /tmp/f.txt /tmp/f_send.txt; fi

echo "isotp vm: $pass passed, $fail failed"
[ $fail = 0 ]
