#!/bin/sh
# Accuracy of amr-slam against MRPT's kf-slam filter (bench_slam_kfslam) on several large logs made by MRPT's
# simul-landmarks with different random seeds (400 landmarks in a 40 m square, 2400 steps, the simulator's sensor
# sigma in kf-slam's INI as in kfslam_comparison.sh): one log is one noise draw, the mean over seeds compares the
# filters. Prints each seed's landmark mean error (unaligned, by id) and aligned ATE for both.
# usage: bench/slam/kfslam_seeds.sh [WORKDIR] SEED...   (from the repository root, after building amr-slam and
#        bench_slam_kfslam; about 70 s per seed)
set -eu
W=${1:-/tmp/amr_bench_slam_seeds}
shift || true
BIN=${AMR_BIN:-$(pwd)/build/bin}  # AMR_BIN: another build's bin/
mkdir -p "$W"
sed -e 's/^SHOW_3D_LIVE.*/SHOW_3D_LIVE=false/' -e 's/^verbose=1/verbose=0/' \
    -e "s#^logOutput_dir=.*#logOutput_dir=$W/kflog#" -e 's/^SAVE_LOG_FREQUENCY.*/SAVE_LOG_FREQUENCY=1000000/' \
    -e 's/^std_sensor_range.*/std_sensor_range=0.01/' /usr/share/mrpt/config_files/kf-slam/EKF-SLAM_test_2d.ini > "$W/kf.ini"
for s in "$@"; do
  D=$W/s$s
  mkdir -p "$D"
  sed -e 's/^nSteps=.*/nSteps=2400/' -e 's/^squarePathLength=.*/squarePathLength=150/' -e 's/^outFile=.*/outFile=large.rawlog/' \
      -e "s#^outDir=.*#outDir=$D#" -e 's/^show_in_3d.*/show_in_3d = false/' -e 's/^nLandmarks=.*/nLandmarks=400/' \
      -e 's/^min_x=.*/min_x=-5/' -e 's/^max_x=.*/max_x=35/' -e 's/^min_y=.*/min_y=-5/' -e 's/^max_y=.*/max_y=35/' \
      -e "s/^random_seed.*/random_seed=$s/" \
      /usr/share/mrpt/config_files/simul-landmarks/simul_landmarks_demo_EKF-SLAM.ini > "$D/sim.ini"
  simul-landmarks "$D/sim.ini" > /dev/null 2>&1
  "$BIN/amr-slam" --rawlog "$D/large.rawlog" -o "$D/amr" --gt "$D/large.rawlog_ground_truth_robot_path.txt" \
      --gt-landmarks "$D/large.rawlog_ground_truth.txt" > "$D/amr.out" 2>&1
  sed "s#^ground_truth_file=.*#ground_truth_file=$D/large.rawlog_ground_truth.txt#" "$W/kf.ini" > "$D/kf.ini"
  "$BIN/bench_slam_kfslam" "$D/large.rawlog" "$D/kf.ini" "$D/kfb" "$D/large.rawlog_ground_truth.txt" \
      "$D/large.rawlog_ground_truth_robot_path.txt" > "$D/kfb.out" 2>&1
  a_lm=$(sed -n 's/.*landmark RMSE [^(]*(mean \([0-9.e-]*\),.*/\1/p' "$D/amr.out")
  a_ate=$(sed -n 's/^ATE RMSE \([0-9.e-]*\) m (SE(2)-aligned).*/\1/p' "$D/amr.out")
  k_lm=$(sed -n 's/^landmark mean error \([0-9.e-]*\) m.*/\1/p' "$D/kfb.out")
  k_ate=$(sed -n 's/^ATE RMSE \([0-9.e-]*\) m (SE(2)-aligned).*/\1/p' "$D/kfb.out")
  echo "seed $s: landmark mean amr-slam $a_lm kf-slam $k_lm m; ATE aligned amr-slam $a_ate kf-slam $k_ate m"
done
