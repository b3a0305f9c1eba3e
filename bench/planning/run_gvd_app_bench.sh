#!/bin/sh
# The GVD inside amr-plan (what the user runs) against the exact EDT of the same C-space, alternating in one
# script so that the machine load affects both alike. Each round: (1) `amr-plan --method retraction` once, its
# `gvd_build_ms` and `gvd_build_cpu_ms` read from run.json (one cold build per process); (2) `bench_planning_gvd --app`
# (same map, radius and memory set-up as amr-plan): CPU time of the cold first build and of warm rebuilds, and of
# the exact EDT. Usage: bench/planning/run_gvd_app_bench.sh [BUILD_DIR] [ROUNDS] [MAP] [RADIUS]
set -e
B=${1:-build}
ROUNDS=${2:-5}
MAP=${3:-$(dirname "$0")/../../../shared/datasets/ros-occupancy-maps/warehouse.yaml}
R=${4:-0.2}
OUT=$(mktemp -d)
for round in $(seq "$ROUNDS"); do
  "$B/bin/amr-plan" --map "$MAP" --start 0,0 --goal 5,15 --robot-radius "$R" --method retraction -o "$OUT/plan" \
    > /dev/null
  app=$(/usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1]))['metrics']['stats']; print(s['gvd_build_ms'], s['gvd_build_cpu_ms'])" \
    "$OUT/plan/run.json")
  "$B/bench/bench_planning_gvd" --app "$MAP" "$R" > "$OUT/bench.txt"
  # run 0 = cold: GVD wall, GVD cpu, EDT wall, EDT cpu; runs 1-4 = warm: best GVD cpu.
  set -- $(sed -n 's/^run 0: setup \([0-9.]*\) ms wall \/ \([0-9.]*\) ms cpu, .*exact EDT \([0-9.]*\) ms wall \/ \([0-9.]*\) ms cpu.*/\1 \2 \3 \4/p' "$OUT/bench.txt")
  warm=$(sed -n 's/^run [1-4]: .* \/ \([0-9.]*\) ms cpu, .*/\1/p' "$OUT/bench.txt" | sort -n | head -1)
  edtbest=$(sed -n 's/^run .*exact EDT [0-9.]* ms wall \/ \([0-9.]*\) ms cpu.*/\1/p' "$OUT/bench.txt" | sort -n | head -1)
  /usr/bin/python3 -c "
import sys
app, appc, gw, gc, ew, ec, warm, eb = map(float, sys.argv[1:])
print('round %s: amr-plan gvd_build %.1f ms wall / %.1f ms cpu (/ best EDT cpu: %.2f) | bench: cold GVD %.1f ms cpu '
      '(/ EDT %.1f: %.2f; / best EDT: %.2f), best warm GVD %.1f ms cpu (/ best EDT %.1f: %.2f)'
      % ('$round', app, appc, appc / eb, gc, ec, gc / ec, gc / eb, warm, eb, warm / eb))
" $app "$1" "$2" "$3" "$4" "$warm" "$edtbest"
done
rm -rf "$OUT"
