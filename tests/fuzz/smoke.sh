#!/bin/sh
# CTest smoke run of one fuzzer: smoke.sh FUZZER SECONDS WORK_DIR SEED_CORPUS_DIR
# Runs every seed, then fuzzes for SECONDS (new inputs into WORK_DIR, the seed corpus is only
# read); fails on a crash, a sanitizer report or a violated property. A fixed -seed makes the
# mutation sequence the same in every run (CI explores the same inputs first, no random flake).
set -e
mkdir -p "$3"
exec "$1" -seed=1 -max_total_time="$2" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 "$3" "$4"
