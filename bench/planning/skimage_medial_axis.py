#!/usr/bin/python3
"""Times scikit-image's medial_axis on free-space masks (PGM, free = 255) written by bench_planning_gvd.
Usage: /usr/bin/python3 bench/planning/skimage_medial_axis.py /tmp/amr_gvd_free_1.pgm [...]"""
import sys
import time

import numpy as np
from skimage.io import imread
from skimage.morphology import medial_axis

for f in sys.argv[1:]:
    free = imread(f) > 127
    best = 1e300
    for _ in range(3):
        t0 = time.perf_counter()
        skel = medial_axis(free)
        best = min(best, time.perf_counter() - t0)
    print(f"{f}: {free.shape[1]}x{free.shape[0]} medial_axis {best * 1000:.1f} ms, {int(np.count_nonzero(skel))} pixels")
