#!/bin/sh
# Regenerates the C++ message tables from the DBC into a temporary directory and
# fails if they differ from the committed core/include/ztrack/can/messages_generated.hpp.
# Usage: check_generated_tables.sh PYTHON GEN_SCRIPT DBC COMMITTED_HPP
set -eu
py="$1"; gen="$2"; dbc="$3"; committed="$4"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$py" "$gen" "$dbc" "$tmp/messages_generated.hpp"
if diff -u "$committed" "$tmp/messages_generated.hpp"; then
  echo "messages_generated.hpp is in sync with $(basename "$dbc")"
else
  echo "messages_generated.hpp differs from the DBC: run hal/dbc/gen_tables.py" >&2
  exit 1
fi
