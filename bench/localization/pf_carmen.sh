#!/bin/sh
# amr-localize (defaults) vs MRPT pf-localization (2000 particles, fixed count) on the CARMEN corrected logs:
# import -> map from the corrected poses (amr-map from-rawlog --poses) -> both localize the same rawlog on the
# same map from the same start box (uniform +-0.3 m / +-10 deg around the first reference pose for the particle
# filter; four starts 0.3 m / 10 deg off for the EKF). ATE RMSE against the corrected poses, mean per-step time.
# Usage: bench/localization/pf_carmen.sh BUILD_DIR OUT_DIR [log names...]   (names: intel aces freiburg-079 ...)
# CARMEN_DIR=dir reads NAME-corrected.log.gz from another folder (other buildings' logs).
set -e
B=${1:-build}/bin
O=${2:-/tmp/amr-pf-carmen}
shift 2 || true
LOGS=${*:-intel aces freiburg-079 seattle belgioioso orebro}
D=${CARMEN_DIR:-$(dirname "$0")/../../../shared/datasets/radish-carmen-corrected-logs}
mkdir -p "$O"
for L in $LOGS; do
  "$B/amr-import" carmen "$D/$L-corrected.log.gz" -o "$O/$L.rawlog" > /dev/null 2>&1
  "$B/amr-map" from-rawlog "$O/$L.rawlog" --poses "$O/$L.ref.tum" -o "$O/$L.map.yaml" --resolution 0.05 > /dev/null
  # MRPT grids put the origin on a multiple of the cell size: the shift it reports is undone on pf's path below.
  "$B/amr-map" convert "$O/$L.map.yaml" "$O/$L.gridmap" > "$O/$L.convert.txt" 2>&1
  mkdir -p "$O/pf_$L"
  python3 - "$O" "$L" <<'PY'
import math, re, sys
o, L = sys.argv[1], sys.argv[2]
l = [x for x in open('%s/%s.ref.tum' % (o, L)) if not x.startswith('#')][0].split()
x, y, yaw = float(l[1]), float(l[2]), math.degrees(2 * math.atan2(float(l[6]), float(l[7])))
s = open('/usr/share/mrpt/config_files/pf-localization/localization_demo.ini').read()
for k, v in [('map_file', '%s/%s.gridmap' % (o, L)), ('rawlog_file', '%s/%s.rawlog' % (o, L)),
             ('logOutput_dir', '%s/pf_%s' % (o, L)), ('3DSceneFrequency', '-1'), ('particles_count', 2000),
             ('adaptiveSampleSize', 0), ('init_PDF_mode', '1'), ('init_PDF_min_x', x - 0.3),
             ('init_PDF_max_x', x + 0.3), ('init_PDF_max_y', y + 0.3)]:
    s = re.sub(r'\n%s *=.*' % k, '\n%s=%s' % (k, v), s)
s = re.sub(r'\ninit_PDF_min_y *=.*', '\ninit_PDF_min_y=%f\ninit_PDF_min_phi_deg=%f\ninit_PDF_max_phi_deg=%f' % (y - 0.3, yaw - 10, yaw + 10), s)
s = re.sub(r'SHOW_PROGRESS_3D_REAL_TIME *=.*', 'SHOW_PROGRESS_3D_REAL_TIME = false', s)
open('%s/pf_%s.ini' % (o, L), 'w').write(s)
PY
  pf-localization "$O/pf_$L.ini" > "$O/pf_$L.log" 2>&1 || true
  grep "PDF estimation" "$O/pf_$L.log" | sed 's/.*estimation: (\([^)]*\)).*/\1/; s/deg//' > "$O/pf_$L.path"
  for off in 0.3,0,10 0,0.3,-10 -0.3,0,10 0.21,-0.21,-10; do
    "$B/amr-localize" --rawlog "$O/$L.rawlog" --map "$O/$L.map.yaml" --gt "$O/$L.ref.tum" -o "$O/ekf_$L/$off" \
        --init-offset $off --init-std 0.3,0.3,10 > /dev/null 2>&1
  done
  python3 - "$O" "$L" <<'PY'
import glob, json, math, sys
o, L = sys.argv[1], sys.argv[2]
gt = [list(map(float, l.split()[1:3])) for l in open('%s/%s.ref.tum' % (o, L)) if not l.startswith('#')]
import re
sh = re.search(r'origin moved from \(([-\d.e]+), ([-\d.e]+)\) to \(([-\d.e]+), ([-\d.e]+)\)', open('%s/%s.convert.txt' % (o, L)).read())
dx, dy = (float(sh.group(1)) - float(sh.group(3)), float(sh.group(2)) - float(sh.group(4))) if sh else (0, 0)
try:
    pf = [list(map(float, l.split(','))) for l in open('%s/pf_%s.path' % (o, L))]
    pf = [[p[0] + dx, p[1] + dy] for p in pf]
    d = [math.hypot(pf[i][0] - gt[i][0], pf[i][1] - gt[i][1]) for i in range(min(len(pf), len(gt)))]
    times = [float(x) for f in glob.glob('%s/pf_%s_*/exec_times.txt' % (o, L)) for x in open(f)]
    if not times:  # total run time over the steps (includes loading the map and the rawlog: an upper bound)
        t = float(re.search(r'Total execution time: ([\d.]+)', open('%s/pf_%s.log' % (o, L)).read()).group(1))
        times = [t / len(pf)] * len(pf)
    pf_ate, pf_ms = math.sqrt(sum(x * x for x in d) / len(d)), 1000 * sum(times) / len(times)
except Exception:
    pf_ate, pf_ms = float('nan'), float('nan')
ekf = [json.load(open(f))['metrics'] for f in sorted(glob.glob('%s/ekf_%s/*/run.json' % (o, L)))]
ate = [m['ate_rmse_m'] for m in ekf]
ms = sum(m['step_ms_mean'] for m in ekf) / len(ekf)
print('%-13s pf-localization ATE %.3f m, %.2f ms/step | amr-localize ATE %s m, %.3f ms/step | %.0fx' %
      (L, pf_ate, pf_ms, '/'.join('%.3f' % a for a in ate), ms, pf_ms / ms))
PY
done
