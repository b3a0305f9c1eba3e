#!/bin/sh
# amr-slam against MRPT's kf-slam with unknown association on MRCLAM Dataset 6, robots 1-5: the same rawlogs,
# imported without ids (`amr-import mrclam --ids unknown`), kf-slam with assocNN and assocJCBB
# (EKF-SLAM_test_2d.ini, range / bearing sigma set to the importer's 0.15 m / 1 deg), amr-slam with --association nn
# and jcbb and its defaults. ATE against Vicon, SE(2)-aligned (bench/slam/kfslam_ate.py for kf-slam); landmarks in
# the map (15 surveyed); amr-slam's association precision against the truth within 0.5 m.
# usage: bench/slam/mrclam_unknown_ids.sh [BUILD_DIR] [WORKDIR] [amr-slam options]   (from the repository root)
# MRCLAM_DIR=.../MRCLAM_DatasetN runs another dataset of the same layout (default: the shared Dataset 6).
set -eu
B=${1:-build}/bin
W=${2:-/tmp/amr_bench_mrclam_unknown}
[ $# -ge 2 ] && shift 2 || shift $#
D=${MRCLAM_DIR:-$(dirname "$0")/../../../shared/datasets/mrclam-utias/MRCLAM_Dataset6}
[ -d "$D" ] || { echo "skipped: MRCLAM dataset not found at $D"; exit 0; }
mkdir -p "$W"
for r in 1 2 3 4 5; do
  "$B/amr-import" mrclam "$D" --robot $r --ids unknown -o "$W/u$r.rawlog" > /dev/null
  line="robot $r"
  for a in nn jcbb; do
    "$B/amr-slam" --rawlog "$W/u$r.rawlog" --gt "$W/u$r.gt.tum" --gt-landmarks "$W/u$r.landmarks.csv" \
        --association $a -o "$W/amr_${a}_$r" "$@" > /dev/null 2>&1
    line="$line | amr-slam $a $(python3 -c "import json;m=json.load(open('$W/amr_${a}_$r/run.json'))['metrics'];print('ATE %.3f m, %d landmarks, precision %.2f' % (m['ate_rmse_m'], m['landmarks'], m['association_precision']))")"
  done
  for a in assocNN assocJCBB; do
    python3 "$(dirname "$0")/../eval/kf_slam.py" "$W/u$r.rawlog" "$W/kf_${a}_$r" --gt "$W/u$r.gt.tum" \
        --range-std 0.15 --bearing-std-deg 1 --assoc $a > /dev/null
    line="$line | kf-slam $a $(python3 -c "import json;m=json.load(open('$W/kf_${a}_$r/metrics.json'));print('ATE %.3f m, %d landmarks' % (m['ate_rmse_m'], m['landmarks']))")"
  done
  echo "$line"
done
