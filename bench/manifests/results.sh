#!/bin/sh
# Runs bench/manifests/compare.yaml (resumable), reports on it and regenerates docs/results.md.
# Usage (from the repository root, after building): bench/manifests/results.sh [BUILD_DIR] [OUT_DIR]
set -e
B=${1:-build}
O=${2:-out/compare}
"$B/bin/amr-eval" batch bench/manifests/compare.yaml -o "$O" -j 2
"$B/bin/amr-eval" report "$O" -o "$O/report" --title "amr comparisons (bench/manifests/compare.yaml)"
/usr/bin/python3 bench/manifests/results.py "$O" > docs/results.md
echo "docs/results.md, $O/report/report.html"
