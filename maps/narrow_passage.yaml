# two halves joined by a 0.6 m passage at y 5.0-5.6
image: narrow_passage.png
mode: trinary
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
