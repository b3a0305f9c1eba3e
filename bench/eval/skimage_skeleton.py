#!/usr/bin/python3
"""scikit-image medial_axis on a map's free space, as a peer run in amr-eval manifests (best of REPEAT).
Usage: skimage_skeleton.py MAP.yaml REPEAT OUT_DIR -> OUT_DIR/metrics.json {build_ms, skeleton_pixels, cells}
Free = occupancy below the YAML's free_thresh (ROS map_server trinary semantics), as amr::maps reads it."""
import json
import os
import sys
import time

import numpy as np
import yaml
from skimage.io import imread
from skimage.morphology import medial_axis

meta_file, repeat, out = sys.argv[1], max(1, int(sys.argv[2])), sys.argv[3]
meta = yaml.safe_load(open(meta_file))
img = imread(os.path.join(os.path.dirname(meta_file), meta["image"]))
if img.ndim == 3:
    img = img[..., :3].mean(axis=2)
p = (255.0 - img) / 255.0
if meta.get("negate", 0):
    p = 1.0 - p
free = p < float(meta.get("free_thresh", 0.196))
best = 1e300
for _ in range(repeat):
    t0 = time.perf_counter()
    skel = medial_axis(free)
    best = min(best, time.perf_counter() - t0)
os.makedirs(out, exist_ok=True)
with open(os.path.join(out, "metrics.json.tmp"), "w") as f:
    json.dump({"build_ms": best * 1000, "skeleton_pixels": int(np.count_nonzero(skel)), "cells": int(free.size)}, f)
os.replace(os.path.join(out, "metrics.json.tmp"), os.path.join(out, "metrics.json"))
print("medial_axis %.1f ms on %d cells" % (best * 1000, free.size))
