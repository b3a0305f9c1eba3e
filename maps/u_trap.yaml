# U-shaped trap: start (5.5, 5) inside the U, goal (10.5, 5) behind it
image: u_trap.png
mode: trinary
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
