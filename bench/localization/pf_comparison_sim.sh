#!/bin/sh
# amr-localize vs MRPT pf-localization on a simulated rawlog with ground truth (per-step time and ATE).
# Usage: bench/localization/pf_comparison_sim.sh BUILD_DIR OUT_DIR [MAP.yaml]
set -e
B=${1:-build}/bin
O=${2:-/tmp/amr-pf-sim}
MAP=${3:-$(dirname "$0")/../../../shared/datasets/ros-occupancy-maps/warehouse.yaml}
mkdir -p "$O"
"$B/amr-simulate" laser --map "$MAP" -o "$O/sim.rawlog" --steps 600 --seed 3 > /dev/null
"$B/amr-map" convert "$MAP" "$O/map.gridmap"
# pf-localization: the demo ini, 40000 particles (KLD), initialised uniformly within +-0.3 m / +-10 deg of the truth.
python3 - "$O" <<'PY'
import math, re, sys
o = sys.argv[1]
l = [x for x in open(o + '/sim.gt.tum') if not x.startswith('#')][0].split()
x, y, yaw = float(l[1]), float(l[2]), math.degrees(2 * math.atan2(float(l[6]), float(l[7])))
s = open('/usr/share/mrpt/config_files/pf-localization/localization_demo.ini').read()
for k, v in [('map_file', o + '/map.gridmap'), ('rawlog_file', o + '/sim.rawlog'), ('logOutput_dir', o + '/pf'),
             ('3DSceneFrequency', '-1'), ('init_PDF_mode', '1'), ('init_PDF_min_x', x - 0.3), ('init_PDF_max_x', x + 0.3),
             ('init_PDF_max_y', y + 0.3)]:
    s = re.sub(r'\n%s *=.*' % k, '\n%s=%s' % (k, v), s)
s = re.sub(r'\ninit_PDF_min_y *=.*', '\ninit_PDF_min_y=%f\ninit_PDF_min_phi_deg=%f\ninit_PDF_max_phi_deg=%f' % (y - 0.3, yaw - 10, yaw + 10), s)
s = re.sub(r'SHOW_PROGRESS_3D_REAL_TIME *=.*', 'SHOW_PROGRESS_3D_REAL_TIME = false', s)
open(o + '/pf.ini', 'w').write(s)
PY
pf-localization "$O/pf.ini" > "$O/pf.log" 2>&1
grep "PDF estimation" "$O/pf.log" | sed 's/.*estimation: (\([^)]*\)).*/\1/; s/deg//' > "$O/pf_path.txt"
for NB in 120 20; do
  "$B/amr-localize" --rawlog "$O/sim.rawlog" --map "$MAP" --gt "$O/sim.gt.tum" -o "$O/ekf$NB" --range-std 0.035 \
      --beams $NB --init-offset 0.2,-0.2,5 --init-std 0.3,0.3,10 > /dev/null
done
python3 - "$O" <<'PY'
import json, math, sys
o = sys.argv[1]
pf = [list(map(float, l.split(','))) for l in open(o + '/pf_path.txt')]
gt = [list(map(float, l.split()[1:3])) for l in open(o + '/sim.gt.tum') if not l.startswith('#')]
d = [math.hypot(pf[i][0] - gt[i][0], pf[i][1] - gt[i][1]) for i in range(min(len(pf), len(gt)))]
import glob
times = [float(x) for f in glob.glob(o + '/pf*/exec_times.txt') for x in open(f)]
pf_ms = 1000 * sum(times) / len(times)
print("pf-localization: ATE RMSE %.4f m, mean step %.3f ms" % (math.sqrt(sum(x * x for x in d) / len(d)), pf_ms))
for nb in (120, 20):
    m = json.load(open('%s/ekf%d/run.json' % (o, nb)))['metrics']
    print("amr-localize (%d beams): ATE RMSE %.4f m, mean step %.3f ms -> %.0fx faster" %
          (nb, m['ate_rmse_m'], m['step_ms_mean'], pf_ms / m['step_ms_mean']))
PY
