#!/usr/bin/python3
"""Draws the project's own maps in maps/ (PNG + ROS map_server YAML), deterministically.

Run from the repository root: /usr/bin/python3 scripts/draw_maps.py
Needs Debian's python3-opencv and python3-numpy. Pixel values: 254 free, 0 occupied, 205 unknown.
"""
import os
import random

import cv2
import numpy as np

RES = 0.05  # metres per pixel
FREE, OCC, UNKNOWN = 254, 0, 205
OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "maps")


def canvas(w_m, h_m):
    img = np.full((int(round(h_m / RES)), int(round(w_m / RES))), FREE, np.uint8)
    return img


def px(x, y, img):
    """World metres (origin lower-left) -> pixel (col, row) with row 0 at the top."""
    return int(round(x / RES)), img.shape[0] - 1 - int(round(y / RES))


def rect(img, x0, y0, x1, y1, value=OCC):
    a, b = px(x0, y0, img), px(x1, y1, img)
    cv2.rectangle(img, (min(a[0], b[0]), min(a[1], b[1])), (max(a[0], b[0]), max(a[1], b[1])), value, -1)


def poly(img, pts, value=OCC):
    cv2.fillPoly(img, [np.array([px(x, y, img) for x, y in pts], np.int32)], value, lineType=cv2.LINE_8)


def border(img, t=0.15):
    h, w = img.shape
    W, H = w * RES, h * RES
    rect(img, 0, 0, W, t)
    rect(img, 0, H - t, W, H)
    rect(img, 0, 0, t, H)
    rect(img, W - t, 0, W, H)


def save(name, img, note):
    cv2.imwrite(os.path.join(OUT, name + ".png"), img)
    with open(os.path.join(OUT, name + ".yaml"), "w") as f:
        f.write(f"# {note}\nimage: {name}.png\nmode: trinary\nresolution: {RES}\norigin: [0.0, 0.0, 0.0]\n"
                "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")


def office():
    """20 m x 12 m floor: a corridor, six rooms with 1 m doors, furniture, an unmapped outside strip."""
    img = canvas(20, 12)
    border(img)
    rect(img, 0, 4.5, 20, 4.65)   # corridor walls at y 4.5 and 7.5
    rect(img, 0, 7.5, 20, 7.65)
    for x in (6.5, 13.5):         # room dividers
        rect(img, x, 0, x + 0.15, 4.5)
        rect(img, x, 7.5, x + 0.15, 12)
    for x in (2.5, 9.5, 16.5):    # doors, 1 m wide
        rect(img, x, 4.5, x + 1.0, 4.65, FREE)
        rect(img, x + 1.0, 7.5, x + 2.0, 7.65, FREE)
    rect(img, 1.0, 1.0, 3.0, 2.0)      # desks and tables
    rect(img, 8.0, 1.5, 9.0, 3.0)
    rect(img, 15.0, 0.8, 18.5, 1.6)
    rect(img, 2.0, 9.5, 4.5, 10.5)
    cv2.circle(img, px(10.5, 10.0, img), int(0.6 / RES), OCC, -1)
    rect(img, 16.0, 9.0, 17.0, 11.0)
    rect(img, 19.0, 0.15, 19.85, 4.5, UNKNOWN)  # a strip never seen
    save("office", img, "office floor: corridor, six rooms with 1 m doors, furniture")


def polygons():
    """16 m x 12 m world of straight-edged obstacles (convex and not) for exact cell decomposition."""
    img = canvas(16, 12)
    border(img)
    poly(img, [(2, 2), (5, 2.5), (3.5, 5)])
    poly(img, [(7, 1.5), (10, 1.5), (10, 3), (8.5, 3), (8.5, 5), (7, 5)])  # L shape
    poly(img, [(12, 2), (14.5, 3), (14, 5.5), (11.5, 5)])
    poly(img, [(2, 7), (4, 6.5), (5.5, 8), (4.5, 10), (2.5, 9.5)])      # pentagon
    poly(img, [(7, 7), (9.5, 7.5), (8, 10.5)])
    poly(img, [(11, 7), (14.5, 7), (14.5, 10.5), (13.5, 10.5), (13.5, 8), (11, 8)])
    save("polygons", img, "polygonal world for trapezoidal decomposition")


def narrow_passage():
    """12 m x 8 m, a wall across the middle with one 0.6 m gap."""
    img = canvas(12, 8)
    border(img)
    rect(img, 5.8, 0, 6.2, 8)
    rect(img, 5.8, 5.0, 6.2, 5.6, FREE)
    save("narrow_passage", img, "two halves joined by a 0.6 m passage at y 5.0-5.6")


def u_trap():
    """12 m x 10 m, a U-shaped obstacle open towards the start: the local-minimum trap."""
    img = canvas(12, 10)
    border(img)
    rect(img, 7.0, 2.5, 7.4, 7.5)   # bottom of the U (between start and goal)
    rect(img, 4.0, 2.5, 7.4, 2.9)   # arms
    rect(img, 4.0, 7.1, 7.4, 7.5)
    save("u_trap", img, "U-shaped trap: start (5.5, 5) inside the U, goal (10.5, 5) behind it")


def maze():
    """10 m x 10 m maze of 1 m corridors, drawn from a seeded depth-first search."""
    n, cell = 10, 1.0
    img = np.full((int(n * cell / RES), int(n * cell / RES)), OCC, np.uint8)
    rng = random.Random(12)
    seen = {(0, 0)}
    stack = [(0, 0)]
    wall = 0.15

    def carve(i, j):
        rect(img, i * cell + wall, j * cell + wall, (i + 1) * cell - wall, (j + 1) * cell - wall, FREE)

    carve(0, 0)
    while stack:
        i, j = stack[-1]
        nbrs = [(i + di, j + dj) for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1))
                if 0 <= i + di < n and 0 <= j + dj < n and (i + di, j + dj) not in seen]
        if not nbrs:
            stack.pop()
            continue
        a, b = rng.choice(nbrs)
        carve(a, b)
        x0, y0 = min(i, a) * cell + wall, min(j, b) * cell + wall
        x1, y1 = (max(i, a) + 1) * cell - wall, (max(j, b) + 1) * cell - wall
        rect(img, x0, y0, x1, y1, FREE)
        seen.add((a, b))
        stack.append((a, b))
    save("maze", img, "10 x 10 maze of 1 m cells (0.7 m corridors), seeded DFS; start (0.5, 0.5), goal (9.5, 9.5)")


if __name__ == "__main__":
    office()
    polygons()
    narrow_passage()
    u_trap()
    maze()
