#!/bin/sh
# Per-step time and accuracy of amr-slam against MRPT's kf-slam (CRangeBearingKFSLAM2D, EKF-SLAM_test_2d.ini
# without display or per-step logs) on the same rawlog: kf-slam_demo (70 landmarks) and a large log made by
# MRPT's simul-landmarks (400 landmarks in a 40 m square, 2400 steps). The two apps alternate, best of N runs
# of each (user CPU seconds of the whole process, so both pay their rawlog reading), on a shared machine.
# usage: bench/slam/kfslam_comparison.sh [N] [WORKDIR]   (from the repository root, after building amr-slam)
set -eu
N=${1:-3}
W=${2:-/tmp/amr_bench_slam}
BIN=$(pwd)/build/bin
DS=/usr/share/mrpt/datasets
mkdir -p "$W"
ini() {  # ini GT OUT.ini STD_RANGE
  sed -e 's/^SHOW_3D_LIVE.*/SHOW_3D_LIVE=false/' -e 's/^verbose=1/verbose=0/' \
      -e "s#^ground_truth_file=.*#ground_truth_file=$1#" -e "s#^logOutput_dir=.*#logOutput_dir=$W/kflog#" \
      -e 's/^SAVE_LOG_FREQUENCY.*/SAVE_LOG_FREQUENCY=1000000/' -e "s/^std_sensor_range.*/std_sensor_range=$3/" \
      /usr/share/mrpt/config_files/kf-slam/EKF-SLAM_test_2d.ini > "$2"
}
if [ ! -f "$W/OUT/large.rawlog" ]; then
  sed -e 's/^nSteps=.*/nSteps=2400/' -e 's/^squarePathLength=.*/squarePathLength=150/' -e 's/^outFile=.*/outFile=large.rawlog/' \
      -e "s#^outDir=.*#outDir=$W/OUT#" -e 's/^show_in_3d.*/show_in_3d = false/' -e 's/^nLandmarks=.*/nLandmarks=400/' \
      -e 's/^min_x=.*/min_x=-5/' -e 's/^max_x=.*/max_x=35/' -e 's/^min_y=.*/min_y=-5/' -e 's/^max_y=.*/max_y=35/' \
      /usr/share/mrpt/config_files/simul-landmarks/simul_landmarks_demo_EKF-SLAM.ini > "$W/large_sim.ini"
  simul-landmarks "$W/large_sim.ini" > /dev/null
fi
ini "$DS/kf-slam_demo_ground_truth.txt" "$W/kf_demo.ini" 0.03
ini "$W/OUT/large.rawlog_ground_truth.txt" "$W/kf_large.ini" 0.01
best() { sort -g | head -1; }
run() {  # run NAME RAWLOG GT_PATH GT_LM KF_INI
  : > "$W/$1.amr"; : > "$W/$1.kf"
  i=0
  while [ $i -lt "$N" ]; do
    /usr/bin/time -f "%U" -o "$W/t" "$BIN/amr-slam" --rawlog "$2" -o "$W/amr_$1" --gt "$3" --gt-landmarks "$4" > "$W/amr_$1.out" 2>&1
    cat "$W/t" >> "$W/$1.amr"
    /usr/bin/time -f "%U" -o "$W/t" kf-slam "$5" "$2" > "$W/kf_$1.out" 2>&1 || true
    cat "$W/t" >> "$W/$1.kf"
    i=$((i + 1))
  done
  steps=$(grep -o '"steps": *[0-9]*' "$W/amr_$1/run.json" | grep -o '[0-9]*$')
  a=$(best < "$W/$1.amr"); k=$(best < "$W/$1.kf")
  echo "$1: $steps steps; amr-slam $a s ($(echo "1000*$a/$steps" | bc -l | cut -c1-6) ms/step), kf-slam $k s ($(echo "1000*$k/$steps" | bc -l | cut -c1-6) ms/step), ratio $(echo "$k/$a" | bc -l | cut -c1-5)"
  grep -E "landmark RMSE|ATE" "$W/amr_$1.out" | sed 's/^/  amr-slam: /'
  grep -E "Mean Error" "$W/kf_$1.out" | sed 's/.*\] /  kf-slam: landmark /'
}
run demo "$DS/kf-slam_demo.rawlog" "$DS/kf-slam_demo_ground_truth_robot_path.txt" "$DS/kf-slam_demo_ground_truth.txt" "$W/kf_demo.ini"
run large "$W/OUT/large.rawlog" "$W/OUT/large.rawlog_ground_truth_robot_path.txt" "$W/OUT/large.rawlog_ground_truth.txt" "$W/kf_large.ini"
