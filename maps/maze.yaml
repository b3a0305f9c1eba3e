# 10 x 10 maze of 1 m cells (0.7 m corridors), seeded DFS; start (0.5, 0.5), goal (9.5, 9.5)
image: maze.png
mode: trinary
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
