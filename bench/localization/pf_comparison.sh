#!/bin/sh
# amr-localize vs MRPT pf-localization on MRPT's localization_demo (same rawlog, same MRPT-built map).
# Usage: bench/localization/pf_comparison.sh BUILD_DIR OUT_DIR
set -e
B=${1:-build}/bin
O=${2:-/tmp/amr-pf-comparison}
D=/usr/share/mrpt/datasets
mkdir -p "$O"
"$B/amr-bench-simplemap2grid" $D/localization_demo.simplemap.gz "$O/demo_map.gridmap" 0.06
# pf-localization with the demo ini (40000 particles, KLD), without its 3-D window.
sed -e "s|map_file=.*|map_file=$D/localization_demo.simplemap.gz|; s|rawlog_file=.*|rawlog_file=$D/localization_demo.rawlog|" \
    -e "s|logOutput_dir=.*|logOutput_dir=$O/pf|; s|SHOW_PROGRESS_3D_REAL_TIME *=.*|SHOW_PROGRESS_3D_REAL_TIME = false|" \
    -e "s|3DSceneFrequency=.*|3DSceneFrequency=-1|" /usr/share/mrpt/config_files/pf-localization/localization_demo.ini > "$O/demo.ini"
pf-localization "$O/demo.ini" > "$O/pf.log" 2>&1
grep "PDF estimation" "$O/pf.log" | sed 's/.*estimation: (\([^)]*\)).*/\1/; s/deg//' > "$O/pf_path.txt"
awk '{s+=$1;n++} END{printf "pf-localization: %d steps, mean step %.3f ms\n", n, 1000*s/n}' "$O"/pf_000_0040000/exec_times.txt 2>/dev/null ||
  awk '{s+=$1;n++} END{printf "pf-localization: %d steps, mean step %.3f ms\n", n, 1000*s/n}' "$O"/pf*/exec_times.txt
# EKF initial pose: pf-localization's (converged) estimate at step 5, taken back to step 0 by the odometry
# of steps 1..5 (the EKF is a local method; the PF starts from a uniform prior over a 20 m x 10 m box).
INIT=3.711,-10.378,-0.5056
"$B/amr-localize" --rawlog $D/localization_demo.rawlog --map "$O/demo_map.gridmap" --init $INIT --init-std 0.3,0.3,10 \
    -o "$O/ekf" > "$O/ekf.txt"
# pf path as TUM with the EKF's time stamps (one estimate per step), then both on one picture.
grep -v '^#' "$O/ekf/trajectory.tum" | awk '{print $1}' > "$O/t.txt"
awk -F, '{printf "%s %s 0 0 0 %.9f %.9f\n",$1,$2,sin($3*3.14159265/360),cos($3*3.14159265/360)}' "$O/pf_path.txt" |
  paste -d' ' "$O/t.txt" - > "$O/pf_path.tum"
"$B/amr-localize" --rawlog $D/localization_demo.rawlog --map "$O/demo_map.gridmap" --init $INIT --init-std 0.3,0.3,10 \
    --other "$O/pf_path.tum" --other-label pf-localization -o "$O/ekf" | tail -1
python3 - "$O" <<'PY'
import math, sys
o = sys.argv[1]
pf = [list(map(float, l.split(','))) for l in open(o + '/pf_path.txt')]
ek = [list(map(float, l.split()[1:4])) for l in open(o + '/ekf/trajectory.tum') if not l.startswith('#')]
d = [math.hypot(pf[i][0] - ek[i][0], pf[i][1] - ek[i][1]) for i in range(5, min(len(pf), len(ek)))]
print("EKF vs pf-localization (steps >= 5): rms %.3f m, max %.3f m" % (math.sqrt(sum(x * x for x in d) / len(d)), max(d)))
PY
echo "picture: $O/ekf/localization.png"
