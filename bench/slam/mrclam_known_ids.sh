#!/bin/sh
# amr-slam against MRPT's kf-slam with known ids on MRCLAM Dataset 6, robots 1-5: the same rawlogs
# (`amr-import mrclam --robot N`), kf-slam's filter through bench_slam_kfslam (EKF-SLAM_test_2d.ini, range / bearing
# sigma set to the importer's 0.15 m / 1 deg). ATE against Vicon, SE(2)-aligned (kf-slam's step k at the time of
# amr-slam's step k, bench/slam/kfslam_ate.py's alignment); landmark RMSE after the SE(2) alignment of the map
# (15 surveyed landmarks, by id), and after a similarity alignment (with its scale). Extra amr-slam options (e.g. --huber 0) go after the directories.
# usage: bench/slam/mrclam_known_ids.sh [BUILD_DIR] [WORKDIR] [amr-slam options]   (from the repository root)
# MRCLAM_DIR=.../MRCLAM_DatasetN runs another dataset of the same layout (default: the shared Dataset 6); without a
# robot's RobotN_Groundtruth.dat only the landmark figures are given (ATE "-"), and a robot without odometry is skipped.
set -eu
B=${1:-build}/bin
W=${2:-/tmp/amr_bench_mrclam_known}
[ $# -ge 2 ] && shift 2 || shift $#
HERE=$(cd "$(dirname "$0")" && pwd)
D=${MRCLAM_DIR:-$HERE/../../../shared/datasets/mrclam-utias/MRCLAM_Dataset6}
[ -d "$D" ] || { echo "skipped: MRCLAM dataset not found at $D"; exit 0; }
mkdir -p "$W"
sed -e 's/^SHOW_3D_LIVE.*/SHOW_3D_LIVE=false/' -e 's/^verbose=1/verbose=0/' \
    -e 's/^SAVE_LOG_FREQUENCY.*/SAVE_LOG_FREQUENCY=1000000/' -e 's/^std_sensor_range.*/std_sensor_range=0.15/' \
    -e 's/^std_sensor_yaw_deg.*/std_sensor_yaw_deg=1/' \
    /usr/share/mrpt/config_files/kf-slam/EKF-SLAM_test_2d.ini > "$W/kf.ini"
for r in 1 2 3 4 5; do
  [ -e "$D/Robot${r}_Odometry.dat" ] || [ -e "$D/Robot${r}_Odometry.dat.gz" ] || { echo "robot $r | skipped: no odometry"; continue; }
  "$B/amr-import" mrclam "$D" --robot $r -o "$W/k$r.rawlog" > /dev/null 2>&1
  gt=""; [ -f "$W/k$r.gt.tum" ] && gt="--gt $W/k$r.gt.tum"
  "$B/amr-slam" --rawlog "$W/k$r.rawlog" $gt --gt-landmarks "$W/k$r.landmarks.csv" \
      -o "$W/amr_$r" "$@" > /dev/null 2>&1
  # MRPT's landmark file (x y z . . . id) and a path file for bench_slam_kfslam (only its landmark figures are used).
  python3 - "$W" $r <<'PY'
import sys
w, r = sys.argv[1], sys.argv[2]
with open('%s/k%s.lm.txt' % (w, r), 'w') as f:
    for l in open('%s/k%s.landmarks.csv' % (w, r)).readlines()[1:]:
        i, x, y = l.strip().split(',')
        f.write('%s %s 0 0 0 0 %s\n' % (x, y, i))
with open('%s/k%s.path.txt' % (w, r), 'w') as f:
    try:
        for l in open('%s/k%s.gt.tum' % (w, r)):
            if l.strip() and not l.startswith('#'):
                f.write('%s %s 0 0\n' % tuple(l.split()[1:3]))
    except FileNotFoundError:  # no Vicon: a placeholder path (bench_slam_kfslam's ATE is then not used)
        f.write('0 0 0 0\n1 0 0 0\n0 1 0 0\n')
PY
  "$B/bench_slam_kfslam" "$W/k$r.rawlog" "$W/kf.ini" "$W/kf_$r" "$W/k$r.lm.txt" "$W/k$r.path.txt" > "$W/kf_$r.out" 2>&1
  python3 - "$W" $r "$HERE" <<'PY'
import bisect, json, re, sys
w, r, here = sys.argv[1:4]
sys.path.insert(0, here)
from kfslam_ate import aligned_ate, tum
m = json.load(open('%s/amr_%s/run.json' % (w, r)))['metrics']
stamps = [p[0] for p in tum('%s/amr_%s/trajectory.tum' % (w, r))]
kf = tum('%s/kf_%s/trajectory.tum' % (w, r))
import os
gt = sorted(tum('%s/k%s.gt.tum' % (w, r))) if os.path.exists('%s/k%s.gt.tum' % (w, r)) else []
gts = [g[0] for g in gt]
est, ref = [], []
for k, p in enumerate(kf):
    if k >= len(stamps) or not gt:
        break
    i = bisect.bisect_left(gts, stamps[k])
    j = min((j for j in (i - 1, i) if 0 <= j < len(gt)), key=lambda j: abs(gts[j] - stamps[k]))
    if abs(gts[j] - stamps[k]) <= 0.02:
        est.append(p[1:3])
        ref.append(gt[j][1:3])
lm = re.search(r'\(([0-9.]+) m aligned\)', open('%s/kf_%s.out' % (w, r)).read())
def similarity(path):  # landmark RMSE after the least-squares similarity (2-D Umeyama in complex numbers), scale
    load = lambda p: {int(l.split(',')[0]): complex(float(l.split(',')[1]), float(l.split(',')[2]))
                      for l in open(p).readlines()[1:]}
    e, g = load(path), load('%s/k%s.landmarks.csv' % (w, r))
    ids = sorted(set(e) & set(g))
    me, mg = sum(e[i] for i in ids) / len(ids), sum(g[i] for i in ids) / len(ids)
    a = sum((e[i] - me).conjugate() * (g[i] - mg) for i in ids) / sum(abs(e[i] - me) ** 2 for i in ids)
    return (sum(abs(a * (e[i] - me) + mg - g[i]) ** 2 for i in ids) / len(ids)) ** 0.5, abs(a)
sa, sk = similarity('%s/amr_%s/landmarks.csv' % (w, r)), similarity('%s/kf_%s/landmarks.csv' % (w, r))
ate = lambda v: '%.3f' % v if gt else '-'
print('robot %s | amr-slam ATE %s m, landmark RMSE %.4f m aligned (%.4f m, scale %.3f similarity) | kf-slam ATE %s m, '
      'landmark RMSE %s m aligned (%.4f m, scale %.3f similarity)'
      % (r, ate(m.get('ate_rmse_m')), m['landmark_rmse_aligned_m'], sa[0], sa[1],
         ate(aligned_ate(est, ref)[0] if gt else 0), lm.group(1) if lm else '?', sk[0], sk[1]))
PY
done
