#!/usr/bin/python3
"""MRPT kf-slam (CRangeBearingKFSLAM2D, EKF-SLAM_test_2d.ini without display or per-step logs) on a rawlog, as a
peer run of amr-slam in amr-eval manifests; takes amr-slam's ground-truth options and uses what kf-slam can:
Writes OUT_DIR/metrics.json with amr-slam's metric names:
  landmark_mean_m   kf-slam's own "Mean Error" (in its frame) when --gt-landmarks is MRPT's x y z ... id file
                    (not amr's landmarks .csv, which kf-slam cannot read)
  ate_rmse_m, ate_rmse_unaligned_m   when --gt is a .tum file: step k's "Mean pose" against row k (one row per
                    rawlog step, as amr-import writes it), SE(2)-aligned (bench/slam/kfslam_ate.py) and not
  steps, landmarks, cpu_s (user CPU seconds of the kf-slam process: reading the rawlog and the filter), wall_s
Usage: kf_slam.py RAWLOG OUT_DIR [--gt F] [--gt-landmarks F] [--range-std S] [--bearing-std-deg D] [--assoc M]"""
import argparse
import json
import os
import re
import resource
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "slam"))
from kfslam_ate import aligned_ate, tum  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("rawlog")
ap.add_argument("out")
ap.add_argument("--gt", default="")
ap.add_argument("--gt-landmarks", default="")
ap.add_argument("--range-std", type=float, default=0.03)
ap.add_argument("--bearing-std-deg", type=float, default=0.1)
ap.add_argument("--assoc", default="", help="data association for observations without ids: assocNN | assocJCBB")
a = ap.parse_args()
gt_lm = "" if a.gt_landmarks.endswith(".csv") else a.gt_landmarks
gt_tum = a.gt if a.gt.endswith(".tum") else ""
os.makedirs(a.out, exist_ok=True)
ini = open("/usr/share/mrpt/config_files/kf-slam/EKF-SLAM_test_2d.ini").read()
for k, v in [("SHOW_3D_LIVE", "false"), ("verbose", 0), ("ground_truth_file", gt_lm),
             ("logOutput_dir", os.path.join(a.out, "kflog")), ("SAVE_LOG_FREQUENCY", 1000000),
             ("std_sensor_range", a.range_std), ("std_sensor_yaw_deg", a.bearing_std_deg)]:
    ini = re.sub(r"\n%s[ \t]*=[^\n]*" % k, "\n%s=%s" % (k, v), ini)
if a.assoc:
    if "\n[RangeBearingKFSLAM]\n" not in ini:
        sys.exit("kf_slam.py: EKF-SLAM_test_2d.ini has no [RangeBearingKFSLAM] section for data_assoc_method")
    ini = ini.replace("\n[RangeBearingKFSLAM]\n", "\n[RangeBearingKFSLAM]\ndata_assoc_method=%s\n" % a.assoc)
open(os.path.join(a.out, "kf.ini"), "w").write(ini)
cpu0 = resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime
t0 = time.monotonic()
log = subprocess.run(["kf-slam", os.path.join(a.out, "kf.ini"), a.rawlog], stdout=subprocess.PIPE,
                     stderr=subprocess.STDOUT, text=True).stdout
wall = time.monotonic() - t0
cpu = resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime - cpu0
open(os.path.join(a.out, "kf-slam.log"), "w").write(log)
if "KF-SLAM finished" not in log:
    sys.exit("kf-slam did not finish: " + log.strip().splitlines()[-1] if log.strip() else "kf-slam: no output")
poses = [tuple(float(x) for x in m.group(1).replace("deg", "").split(","))
         for m in re.finditer(r"Mean pose: \(([^)]*)\)", log)]
nlm = re.findall(r"# of landmarks in the map: (\d+)", log)
metrics = {"steps": len(poses), "landmarks": int(nlm[-1]) if nlm else 0, "cpu_s": cpu, "wall_s": wall}
err = re.search(r"Mean Error: ([0-9.eE+-]+) meters", log)
if gt_lm and err:
    metrics["landmark_mean_m"] = float(err.group(1))
if gt_tum:
    gt = tum(gt_tum)
    n = min(len(gt), len(poses))
    metrics["ate_rmse_m"], metrics["ate_rmse_unaligned_m"] = aligned_ate([p[:2] for p in poses[:n]],
                                                                       [g[1:3] for g in gt[:n]])
    metrics["gt_matched_steps"] = n
with open(os.path.join(a.out, "metrics.json.tmp"), "w") as f:
    json.dump(metrics, f, indent=2)
os.replace(os.path.join(a.out, "metrics.json.tmp"), os.path.join(a.out, "metrics.json"))
print("kf-slam: " + ", ".join("%s %.6g" % kv for kv in metrics.items()))
