#!/usr/bin/python3
"""MRPT pf-localization on a rawlog with ground truth, as a peer run of amr-localize in amr-eval manifests.
Usage: pf_localization.py RAWLOG MAP GT.tum OUT_DIR BIN_DIR [PARTICLES [REPEAT]]
The map is converted to .gridmap with amr-map; pf-localization runs its demo ini (KLD, likelihood field)
initialised uniformly within +-0.3 m / +-10 deg of the first ground-truth pose (as
bench/localization/pf_comparison_sim.sh). Writes OUT_DIR/metrics.json with amr-localize's names:
ate_rmse_m (position error against the ground truth, step by step, no alignment) and step_ms_mean."""
import glob
import math
import os
import re
import subprocess
import sys

rawlog, mapfile, gt, out, bindir = sys.argv[1:6]  # argv[7], if any, is a repeat index (pf-localization is unseeded)
particles = int(sys.argv[6]) if len(sys.argv) > 6 else 40000
os.makedirs(out, exist_ok=True)
conv = subprocess.run([os.path.join(bindir, "amr-map"), "convert", mapfile, os.path.join(out, "map.gridmap")],
                      check=True, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True).stdout
# MRPT grids put the origin on a multiple of the cell size: the shift amr-map reports is undone on pf's path.
sh = re.search(r"origin moved from \(([-\d.e]+), ([-\d.e]+)\) to \(([-\d.e]+), ([-\d.e]+)\)", conv)
dx, dy = (float(sh.group(1)) - float(sh.group(3)), float(sh.group(2)) - float(sh.group(4))) if sh else (0.0, 0.0)
rows = [x.split() for x in open(gt) if x.strip() and not x.startswith("#")]
x0, y0 = float(rows[0][1]), float(rows[0][2])
yaw0 = math.degrees(2 * math.atan2(float(rows[0][6]), float(rows[0][7])))
ini = open("/usr/share/mrpt/config_files/pf-localization/localization_demo.ini").read()
for k, v in [("map_file", out + "/map.gridmap"), ("rawlog_file", rawlog), ("logOutput_dir", out + "/pf"),
             ("3DSceneFrequency", -1), ("init_PDF_mode", 1), ("init_PDF_min_x", x0 - 0.3),
             ("init_PDF_max_x", x0 + 0.3), ("init_PDF_max_y", y0 + 0.3), ("sampleSize", 1)]:
    ini = re.sub(r"\n%s *=.*" % k, "\n%s=%s" % (k, v), ini)
ini = re.sub(r"\ninit_PDF_min_y *=.*", "\ninit_PDF_min_y=%f\ninit_PDF_min_phi_deg=%f\ninit_PDF_max_phi_deg=%f"
             % (y0 - 0.3, yaw0 - 10, yaw0 + 10), ini)
ini = re.sub(r"SHOW_PROGRESS_3D_REAL_TIME *=.*", "SHOW_PROGRESS_3D_REAL_TIME = false", ini)
ini = re.sub(r"\nparticles_count *=.*", "\nparticles_count=%d" % particles, ini)
open(out + "/pf.ini", "w").write(ini)
log = subprocess.run(["pf-localization", out + "/pf.ini"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                     text=True, check=True).stdout
est = [tuple(map(float, m.group(1).replace("deg", "").split(",")))
       for m in re.finditer(r"PDF estimation: \(([^)]*)\)", log)]
est = [(e[0] + dx, e[1] + dy) + tuple(e[2:]) for e in est]
# pf-localization prints one estimate per action / sensory-frame pair: a rawlog that starts with a sensory frame
# without an action (MRPT's graphslam-engine demos) has more reference rows than estimates. Estimate i is paired
# with row i + s, s the leading rows skipped; of the offsets possible the one with the smallest error is taken
# (in pf-localization's favour).
def errors(s):
    return [math.hypot(e[0] - float(g[1]), e[1] - float(g[2])) for e, g in zip(est, rows[s:])]
offset = min(range(0, max(0, len(rows) - len(est)) + 1), key=lambda s: sum(x * x for x in errors(s)) / len(errors(s)))
d = errors(offset)
times = [float(t) for f in glob.glob(out + "/pf*/exec_times.txt") for t in open(f) if t.strip()]
metrics = {"ate_rmse_m": math.sqrt(sum(x * x for x in d) / len(d)), "step_ms_mean": 1000 * sum(times) / len(times),
           "steps": len(est), "particles": particles, "reference_rows_skipped": offset}
with open(out + "/metrics.json.tmp", "w") as f:
    import json
    json.dump(metrics, f, indent=2)
os.replace(out + "/metrics.json.tmp", out + "/metrics.json")
print("pf-localization: ATE RMSE %.4f m, %.3f ms/step over %d steps" % (metrics["ate_rmse_m"], metrics["step_ms_mean"], len(est)))
