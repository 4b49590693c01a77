#!/bin/sh
# hex_matches_script.sh ZTRACK_ROUTE MAKE_ROUTE_PAYLOAD DATA_DIR WORK_DIR: the same route files,
# freshness values and key through ztrack-route --hex (C++, the route codec + mbedTLS) and
# scripts/make-route-payload (python, from docs/protocol.md only) give identical bytes.
ZR=$1 PY=$2 DATA=$3 W=$4/hex_matches
rm -rf "$W" && mkdir -p "$W" || exit 1
echo 000102030405060708090a0b0c0d0e0f > "$W/route.key" && chmod 600 "$W/route.key"
same=0 diff=0
check() {  # check NAME ROUTE FRESHNESS [ROUTE_ID]
  if [ -n "$4" ]; then ra="--route-id $4"; else ra=; fi
  "$ZR" "$2" --key "$W/route.key" --freshness "$3" $ra --hex > "$W/$1.cpp.hex" || { echo "FAIL: $1 ztrack-route"; diff=$((diff + 1)); return; }
  "$PY" "$2" --key "$W/route.key" --freshness "$3" $ra --out "$W/$1.py.hex" || { echo "FAIL: $1 script"; diff=$((diff + 1)); return; }
  if cmp -s "$W/$1.cpp.hex" "$W/$1.py.hex"; then
    echo "ok: $1 ($(wc -w < "$W/$1.cpp.hex") bytes)"; same=$((same + 1))
  else
    echo "FAIL: $1 differs"; cat "$W/$1.cpp.hex" "$W/$1.py.hex"; diff=$((diff + 1))
  fi
}
check paper "$DATA/route_paper.json" 1
check profile_reverse "$DATA/route_profile.json" 77
check paper_id_max_counter "$DATA/route_paper.json" 4294967295 65535
echo "hex_matches: $same identical, $diff different"
[ "$diff" = 0 ]
