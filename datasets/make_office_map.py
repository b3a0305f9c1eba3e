#!/usr/bin/env python3
"""Draws the small office map the bundled simulated datasets are made on (pure Python):
20 m x 14 m at 0.05 m/cell, outer walls, a corridor with rooms and doors, two pillars.
Writes office.pgm (254 free, 0 occupied) and office.yaml (ROS map_server)."""
import os

RES, W, H = 0.05, 400, 280
grid = [[254] * W for _ in range(H)]  # row 0 = top of the image

def box(x0, y0, x1, y1):  # metres, y up; fills occupied
    for r in range(H):
        y = (H - 1 - r + 0.5) * RES
        if not (y0 <= y < y1):
            continue
        for c in range(W):
            x = (c + 0.5) * RES
            if x0 <= x < x1:
                grid[r][c] = 0

T = 0.15  # wall thickness
box(0, 0, 20, T); box(0, 14 - T, 20, 14); box(0, 0, T, 14); box(20 - T, 0, 20, 14)
# corridor walls at y = 5 and y = 9 with doors
for (a, b) in [(0, 2), (3.2, 7), (8.2, 12), (13.2, 20)]:
    box(a, 5 - T / 2, b, 5 + T / 2)
for (a, b) in [(0, 4), (5.2, 10), (11.2, 15), (16.2, 20)]:
    box(a, 9 - T / 2, b, 9 + T / 2)
# room partitions
for x in (7.5, 12.5):
    box(x - T / 2, 0, x + T / 2, 5)
for x in (6, 14):
    box(x - T / 2, 9, x + T / 2, 14)
# pillars / furniture
box(3, 11, 4, 12); box(16.5, 2, 17.5, 2.6); box(9.5, 1.2, 10.5, 2.2)

here = os.path.dirname(os.path.abspath(__file__))
with open(os.path.join(here, "office.pgm"), "wb") as f:
    f.write(b"P5\n%d %d\n255\n" % (W, H))
    f.write(bytes(v for row in grid for v in row))
with open(os.path.join(here, "office.yaml"), "w") as f:
    f.write("image: office.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n")
