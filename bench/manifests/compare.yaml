# The comparisons the docs claim, as one amr-eval batch (docs/results.md is generated from it):
#   amr-localize vs MRPT pf-localization (same simulated office log with ground truth),
#   amr-plan (4 planners) vs MRPT PlannerSimple2D (the bundled maps' queries, 0.2 m robot),
#   amr's raster GVD vs OpenCV thinning (Zhang-Suen, Guo-Hall) vs scikit-image medial_axis,
#   plus simulator seeds. 74 runs over amr-localize, amr-plan, amr-simulate and 4 peer tools.
# Run from the repository root after building (amr-eval, amr-localize, amr-plan, amr-simulate, amr-map,
# peer-mrpt-planner, peer-skeleton):
#   build/bin/amr-eval batch bench/manifests/compare.yaml -o out/compare -j 2
#   build/bin/amr-eval report out/compare -o out/compare/report
name: compare
root: ../..
bin: [build/bin, build/bench]
seeds: [1, 2, 3]
datasets:
  - name: office
    files: {rawlog: datasets/office_laser.rawlog, map: maps/office.yaml, gt: datasets/office_laser.gt.tum}
    values: {start: "1.5,3.0", goal: "18.0,10.5", repeat: 3}
  - name: polygons
    files: {map: maps/polygons.yaml}
    values: {start: "1.0,1.0", goal: "15.0,11.0"}
  - name: narrow_passage
    files: {map: maps/narrow_passage.yaml}
    values: {start: "2.0,2.0", goal: "10.0,2.0"}
  - name: u_trap
    files: {map: maps/u_trap.yaml}
    values: {start: "5.5,5.0", goal: "10.5,5.0"}
  - name: maze
    files: {map: maps/maze.yaml}
    values: {start: "0.5,0.5", goal: "9.5,9.5", repeat: 3}
  - name: warehouse
    files: {map: ../shared/datasets/ros-occupancy-maps/warehouse.yaml}
    values: {repeat: 1}   # OpenCV Guo-Hall takes ~20 s here: one build, not best of 3
methods:
  # Localization: EKF with 20 and 120 beams from three starts 0.2-0.27 m / 3-5 deg off, vs the particle filter.
  - name: amr-localize
    app: amr-localize
    datasets: [office]
    args: --rawlog {rawlog} --map {map} --gt {gt} --range-std 0.035 --init-std 0.3,0.3,10
    params:
      --beams: [20, 120]
    samples:
      --init-offset: ["0.2,-0.2,5", "-0.2,0.2,-5", "0.1,0.25,3"]
  - name: pf-localization
    app: /usr/bin/python3
    tool: pf-localization
    datasets: [office]
    args: ["{root}/bench/eval/pf_localization.py", "{rawlog}", "{map}", "{gt}", "{out}", "{bin}", "40000", "{seed}"]
  # Simulator: three seeds of a 300-step tour.
  - name: amr-simulate
    app: amr-simulate
    datasets: [office]
    args: laser --map {map} --steps 300 --seed {seed} -o {out}/sim.rawlog --log-dir {out}
  # Planning: one query per bundled map, for a 0.2 m robot and a 0.35 m one (too wide for the 0.6 m gap of
  # narrow_passage and the 0.7 m corridors of maze: no path, exit 3, counted in the success rate).
  - name: amr-plan
    app: amr-plan
    datasets: [office, polygons, narrow_passage, u_trap, maze]
    args: --map {map} --start {start} --goal {goal}
    params:
      --method: [astar, retraction, trapezoid, quadtree]
      --robot-radius: [0.2, 0.35]
  - name: mrpt-PlannerSimple2D
    app: peer-mrpt-planner
    tool: mrpt-PlannerSimple2D
    datasets: [office, polygons, narrow_passage, u_trap, maze]
    args: ["{map}", "{start}", "{goal}", "{robot-radius}", "{out}"]
    params:
      robot-radius: [0.2, 0.35]
  # Skeletons of the free space: best of {repeat} builds each.
  - name: skeleton
    app: peer-skeleton
    tool: skeleton
    datasets: [office, maze, warehouse]
    args: ["{map}", "{tool}", "{repeat}", "{out}"]
    params:
      tool: [amr, zhang-suen, guo-hall]
  - name: skimage-medial_axis
    app: /usr/bin/python3
    tool: skimage-medial_axis
    datasets: [office, maze, warehouse]
    args: ["{root}/bench/eval/skimage_skeleton.py", "{map}", "{repeat}", "{out}"]
