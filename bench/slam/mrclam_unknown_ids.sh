#!/bin/sh
# amr-slam against MRPT's kf-slam with unknown association on MRCLAM Dataset 6, robots 1-5: the same rawlogs,
# imported without ids (`amr-import mrclam --ids unknown`), kf-slam with assocNN and assocJCBB
# (EKF-SLAM_test_2d.ini, range / bearing sigma set to the importer's 0.15 m / 1 deg), amr-slam with --association nn
# and jcbb and its defaults. ATE against Vicon, SE(2)-aligned (bench/slam/kfslam_ate.py for kf-slam); landmarks in
# the map (15 surveyed); the map's OSPA (c = 1 m, order 2; `amr-eval landmarks --ids unknown`, each map aligned by
# its own path's ATE alignment; kf-slam's map from bench_slam_kfslam, the same filter) and its parts; amr-slam's
# association precision against the truth within 0.5 m.
# usage: bench/slam/mrclam_unknown_ids.sh [BUILD_DIR] [WORKDIR] [amr-slam options]   (from the repository root)
# MRCLAM_DIR=.../MRCLAM_DatasetN runs another dataset of the same layout (default: the shared Dataset 6).
set -eu
B=${1:-build}/bin
W=${2:-/tmp/amr_bench_mrclam_unknown}
[ $# -ge 2 ] && shift 2 || shift $#
D=${MRCLAM_DIR:-$(dirname "$0")/../../../shared/datasets/mrclam-utias/MRCLAM_Dataset6}
[ -d "$D" ] || { echo "skipped: MRCLAM dataset not found at $D"; exit 0; }
mkdir -p "$W"
for a in assocNN assocJCBB; do
  sed -e 's/\r$//' -e 's/^SHOW_3D_LIVE.*/SHOW_3D_LIVE=false/' -e 's/^verbose=1/verbose=0/' \
      -e 's/^SAVE_LOG_FREQUENCY.*/SAVE_LOG_FREQUENCY=1000000/' -e 's/^std_sensor_range.*/std_sensor_range=0.15/' \
      -e 's/^std_sensor_yaw_deg.*/std_sensor_yaw_deg=1/' -e "s/^\[RangeBearingKFSLAM\]/&\ndata_assoc_method=$a/" \
      /usr/share/mrpt/config_files/kf-slam/EKF-SLAM_test_2d.ini > "$W/kf_$a.ini"
done
# "OSPA x m (localisation y, cardinality z)" of a map DIR/landmarks.csv aligned by the path DIR/TRAJ.
ospa() {
  "$B/amr-eval" landmarks --est "$1/landmarks.csv" --gt "$W/u$r.landmarks.csv" --ids unknown \
      --traj "$1/$2" --gt-traj "$W/u$r.gt.tum" -o "$1/eval" > /dev/null
  python3 -c "import json;m=json.load(open('$1/eval/metrics.json'));print('OSPA %.3f m (localisation %.3f, cardinality %.3f)' % (m['ospa'], m['ospa_localisation'], m['ospa_cardinality']))"
}
for r in 1 2 3 4 5; do
  "$B/amr-import" mrclam "$D" --robot $r --ids unknown -o "$W/u$r.rawlog" > /dev/null
  line="robot $r"
  for a in nn jcbb; do
    "$B/amr-slam" --rawlog "$W/u$r.rawlog" --gt "$W/u$r.gt.tum" --gt-landmarks "$W/u$r.landmarks.csv" \
        --association $a -o "$W/amr_${a}_$r" "$@" > /dev/null 2>&1
    line="$line | amr-slam $a $(python3 -c "import json;m=json.load(open('$W/amr_${a}_$r/run.json'))['metrics'];print('ATE %.3f m, %d landmarks, precision %.2f' % (m['ate_rmse_m'], m['landmarks'], m['association_precision']))"), $(ospa "$W/amr_${a}_$r" trajectory.tum)"
  done
  for a in assocNN assocJCBB; do
    python3 "$(dirname "$0")/../eval/kf_slam.py" "$W/u$r.rawlog" "$W/kf_${a}_$r" --gt "$W/u$r.gt.tum" \
        --range-std 0.15 --bearing-std-deg 1 --assoc $a > /dev/null
    "$B/bench_slam_kfslam" "$W/u$r.rawlog" "$W/kf_$a.ini" "$W/kfmap_${a}_$r" > /dev/null 2>&1
    # Its path is indexed by step: give it the steps' stamps (amr-slam's path of the same rawlog, a row a step).
    python3 - "$W/amr_nn_$r/trajectory.tum" "$W/kfmap_${a}_$r/trajectory.tum" "$W/kfmap_${a}_$r/stamped.tum" <<'PY'
import sys
rows = lambda f: [l.split() for l in open(f) if l.strip() and not l.startswith('#')]
with open(sys.argv[3], 'w') as f:
    for s, p in zip(rows(sys.argv[1]), rows(sys.argv[2])):
        f.write(' '.join([s[0]] + p[1:]) + '\n')
PY
    line="$line | kf-slam $a $(python3 -c "import json;m=json.load(open('$W/kf_${a}_$r/metrics.json'));print('ATE %.3f m, %d landmarks' % (m['ate_rmse_m'], m['landmarks']))"), $(ospa "$W/kfmap_${a}_$r" stamped.tum)"
  done
  echo "$line"
done
