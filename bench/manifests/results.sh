#!/bin/sh
# Runs bench/manifests/compare.yaml (resumable), reports on it and regenerates docs/results.md.
# Usage (from the repository root, after building): bench/manifests/results.sh [BUILD_DIR] [OUT_DIR]
# MRCLAM Dataset 6 (../shared/datasets/mrclam-utias) is imported into out/datasets/ first (the manifest's
# SLAM datasets); without it the manifest stops before any run, naming the missing file.
set -e
B=${1:-build}
O=${2:-out/compare}
M=../shared/datasets/mrclam-utias/MRCLAM_Dataset6
mkdir -p out/datasets
for r in 1 2 3 4 5; do
  if [ -d "$M" ] && [ ! -f "out/datasets/mrclam6_r$r.landmarks.csv" ]; then
    "$B/bin/amr-import" mrclam "$M" --robot "$r" -o "out/datasets/mrclam6_r$r.rawlog"
  fi
done
"$B/bin/amr-eval" batch bench/manifests/compare.yaml -o "$O" -j 2
"$B/bin/amr-eval" report "$O" -o "$O/report" --title "amr comparisons (bench/manifests/compare.yaml)"
/usr/bin/python3 bench/manifests/results.py "$O" > docs/results.md
echo "docs/results.md, $O/report/report.html"
