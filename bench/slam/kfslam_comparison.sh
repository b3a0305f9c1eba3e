#!/bin/sh
# Per-step time and accuracy of amr-slam against MRPT's kf-slam (CRangeBearingKFSLAM2D, EKF-SLAM_test_2d.ini
# without display or per-step logs) on the same rawlog: kf-slam_demo (70 landmarks) and a large log made by
# MRPT's simul-landmarks (400 landmarks in a 40 m square, 2400 steps).
#  - filter only: amr-slam's step_ms (predict + update of each step) against bench_slam_kfslam's step_ms
#    (CRangeBearingKFSLAM2D::processActionObservation of each step), both with std::chrono::steady_clock around
#    the filter calls only; N runs of each, alternating, summarised by step_times.py;
#  - whole process: user + system CPU seconds of amr-slam and of MRPT's kf-slam app, best of the same runs.
# Accuracy of both on the same files: landmark mean error and RMSE (by id, no alignment) and ATE.
# usage: bench/slam/kfslam_comparison.sh [N] [N_LARGE] [WORKDIR]   (from the repository root, after building
#        amr-slam and bench_slam_kfslam)
set -eu
N=${1:-5}
NL=${2:-2}
W=${3:-/tmp/amr_bench_slam}
BIN=$(pwd)/build/bin
HERE=$(cd "$(dirname "$0")" && pwd)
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
cpu() { sed -n 1p "$W/t" | awk '{print $1 + $2}'; }
run() {  # run NAME RAWLOG GT_PATH GT_LM KF_INI RUNS
  rm -f "$W/$1".amr_* "$W/$1".kf_*
  : > "$W/$1.amr_cpu"; : > "$W/$1.kf_cpu"
  i=1
  while [ $i -le "$6" ]; do
    /usr/bin/time -f "%U %S" -o "$W/t" "$BIN/amr-slam" --rawlog "$2" -o "$W/amr_$1" --gt "$3" --gt-landmarks "$4" > "$W/amr_$1.out" 2>&1
    cpu >> "$W/$1.amr_cpu"
    cp "$W/amr_$1/steps.csv" "$W/$1.amr_run$i.csv"
    "$BIN/bench_slam_kfslam" "$2" "$5" "$W/kfb_$1" "$4" "$3" > "$W/kfb_$1.out" 2>&1
    cp "$W/kfb_$1/steps.csv" "$W/$1.kf_run$i.csv"
    /usr/bin/time -f "%U %S" -o "$W/t" kf-slam "$5" "$2" > "$W/kf_$1.out" 2>&1 || true
    cpu >> "$W/$1.kf_cpu"
    i=$((i + 1))
  done
  echo "$1: filter time per step"
  python3 "$HERE/step_times.py" amr-slam "$W/$1.amr_run*.csv" kf-slam "$W/$1.kf_run*.csv"
  a=$(sort -g "$W/$1.amr_cpu" | head -1); k=$(sort -g "$W/$1.kf_cpu" | head -1)
  echo "  whole process (user + sys CPU, best of $6): amr-slam $a s, kf-slam $k s, ratio $(echo "$k/$a" | bc -l | cut -c1-5)"
  grep -E "landmark RMSE|ATE" "$W/amr_$1.out" | sed 's/^/  amr-slam: /'
  grep -E "landmark mean|ATE" "$W/kfb_$1.out" | sed 's/^/  kf-slam (bench_slam_kfslam): /'
  grep -E "Mean Error" "$W/kf_$1.out" | sed 's/.*\] /  kf-slam app: landmark /'
}
run demo "$DS/kf-slam_demo.rawlog" "$DS/kf-slam_demo_ground_truth_robot_path.txt" "$DS/kf-slam_demo_ground_truth.txt" "$W/kf_demo.ini" "$N"
if [ "$NL" -gt 0 ]; then
  run large "$W/OUT/large.rawlog" "$W/OUT/large.rawlog_ground_truth_robot_path.txt" "$W/OUT/large.rawlog_ground_truth.txt" "$W/kf_large.ini" "$NL"
fi
