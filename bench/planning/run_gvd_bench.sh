#!/bin/sh
# GVD build time, amr raster GVD vs OpenCV thinning vs scikit-image medial_axis, on the same free masks,
# run side by side (alternating, 3 rounds) so that machine load affects both alike.
# Usage: bench/planning/run_gvd_bench.sh [BUILD_DIR]
set -e
B=${1:-build}
HERE=$(dirname "$0")
WAREHOUSE=$(dirname "$0")/../../../shared/datasets/ros-occupancy-maps/warehouse.yaml
MALAGA=/usr/share/mrpt/datasets/2006-MalagaCampus.gridmap.gz
for round in 1 2 3; do
  echo "== round $round"
  "$B/bench/bench_planning_gvd" "$WAREHOUSE" "$MALAGA"
  /usr/bin/python3 "$HERE/skimage_medial_axis.py" /tmp/amr_gvd_free_1.pgm /tmp/amr_gvd_free_2.pgm
done
