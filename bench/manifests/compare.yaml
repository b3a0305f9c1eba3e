# The comparisons the docs claim, as one amr-eval batch (docs/results.md is generated from it):
#   amr-localize vs MRPT pf-localization (same simulated office log with ground truth),
#   amr-slam vs MRPT kf-slam (kf-slam_demo.rawlog; MRCLAM Dataset 6 robots 1-5, imported by results.sh),
#   amr-plan (4 planners) vs MRPT PlannerSimple2D (the bundled maps' queries, 0.2 m robot),
#   amr-plan bench prm / rrt / birrt vs OMPL PRM / RRT / RRTConnect (50 queries per bundled map),
#   amr's raster GVD vs OpenCV thinning (Zhang-Suen, Guo-Hall) vs scikit-image medial_axis,
#   plus simulator seeds. Over amr-localize, amr-slam, amr-plan, amr-simulate and 6 peer tools.
# Run from the repository root after building (amr-eval, amr-localize, amr-slam, amr-plan, amr-simulate, amr-map,
# amr-import, peer-mrpt-planner, peer-skeleton, peer-ompl-planner) with bench/manifests/results.sh, which first
# imports the MRCLAM robots into out/datasets/ (amr-import), then runs:
#   build/bin/amr-eval batch bench/manifests/compare.yaml -o out/compare -j 2
#   build/bin/amr-eval report out/compare -o out/compare/report
name: compare
root: ../..
bin: [build/bin, build/bench]
seeds: [1, 2, 3]
datasets:
  - name: office
    files: {rawlog: datasets/office_laser.rawlog, map: maps/office.yaml, gt: datasets/office_laser.gt.tum,
            queries: bench/manifests/queries/office.csv}
    values: {start: "1.5,3.0", goal: "18.0,10.5", repeat: 3}
  - name: polygons
    files: {map: maps/polygons.yaml, queries: bench/manifests/queries/polygons.csv}
    values: {start: "1.0,1.0", goal: "15.0,11.0"}
  - name: narrow_passage
    files: {map: maps/narrow_passage.yaml, queries: bench/manifests/queries/narrow_passage.csv}
    values: {start: "2.0,2.0", goal: "10.0,2.0"}
  - name: u_trap
    files: {map: maps/u_trap.yaml, queries: bench/manifests/queries/u_trap.csv}
    values: {start: "5.5,5.0", goal: "10.5,5.0"}
  - name: maze
    files: {map: maps/maze.yaml, queries: bench/manifests/queries/maze.csv}
    values: {start: "0.5,0.5", goal: "9.5,9.5", repeat: 3}
  - name: warehouse
    files: {map: ../shared/datasets/ros-occupancy-maps/warehouse.yaml}
    values: {repeat: 1}   # OpenCV Guo-Hall takes ~20 s here: one build, not best of 3
  # SLAM: MRPT's demo log (70 landmarks, known ids, MRPT's ground-truth files), kf-slam with range sigma 0.03 m and
  # its ini's 0.1 deg (as bench/slam/kfslam_comparison.sh); MRCLAM (amr-import, Vicon) with the importer's 0.15 m / 1 deg.
  - name: kfdemo
    files: {rawlog: /usr/share/mrpt/datasets/kf-slam_demo.rawlog,
            gt: /usr/share/mrpt/datasets/kf-slam_demo_ground_truth_robot_path.txt,
            gtlm: /usr/share/mrpt/datasets/kf-slam_demo_ground_truth.txt}
    values: {range_std: 0.03, bearing_std: 0.1}
  - name: mrclam6_r1
    files: {rawlog: out/datasets/mrclam6_r1.rawlog, gt: out/datasets/mrclam6_r1.gt.tum, gtlm: out/datasets/mrclam6_r1.landmarks.csv}
    values: {range_std: 0.15, bearing_std: 1}
  - name: mrclam6_r2
    files: {rawlog: out/datasets/mrclam6_r2.rawlog, gt: out/datasets/mrclam6_r2.gt.tum, gtlm: out/datasets/mrclam6_r2.landmarks.csv}
    values: {range_std: 0.15, bearing_std: 1}
  - name: mrclam6_r3
    files: {rawlog: out/datasets/mrclam6_r3.rawlog, gt: out/datasets/mrclam6_r3.gt.tum, gtlm: out/datasets/mrclam6_r3.landmarks.csv}
    values: {range_std: 0.15, bearing_std: 1}
  - name: mrclam6_r4
    files: {rawlog: out/datasets/mrclam6_r4.rawlog, gt: out/datasets/mrclam6_r4.gt.tum, gtlm: out/datasets/mrclam6_r4.landmarks.csv}
    values: {range_std: 0.15, bearing_std: 1}
  - name: mrclam6_r5
    files: {rawlog: out/datasets/mrclam6_r5.rawlog, gt: out/datasets/mrclam6_r5.gt.tum, gtlm: out/datasets/mrclam6_r5.landmarks.csv}
    values: {range_std: 0.15, bearing_std: 1}
methods:
  # Localization: EKF with 20 and 120 beams from three starts 0.2-0.27 m / 3-5 deg off, vs the particle filter.
  - name: amr-localize
    app: amr-localize
    datasets: [office]
    args: --rawlog {rawlog} --map {map} --gt {gt} --range-std 0.035 --init-std 0.3,0.3,10
    params:
      --beams: [20, 120]
      --model: [raycast, field]   # docs/localization.md's pf-localization comparison is ray casting; field = the default
    samples:
      --init-offset: ["0.2,-0.2,5", "-0.2,0.2,-5", "0.1,0.25,3"]
  - name: pf-localization
    app: /usr/bin/python3
    tool: pf-localization
    datasets: [office]
    args: ["{root}/bench/eval/pf_localization.py", "{rawlog}", "{map}", "{gt}", "{out}", "{bin}", "40000", "{seed}"]
  # SLAM: known ids, defaults (the noise stored in the rawlog), against kf-slam on the same rawlog.
  - name: amr-slam
    app: amr-slam
    datasets: [kfdemo, mrclam6_r1, mrclam6_r2, mrclam6_r3, mrclam6_r4, mrclam6_r5]
    args: --rawlog {rawlog} --gt {gt} --gt-landmarks {gtlm}
  - name: kf-slam
    app: /usr/bin/python3
    tool: kf-slam
    datasets: [kfdemo, mrclam6_r1, mrclam6_r2, mrclam6_r3, mrclam6_r4, mrclam6_r5]
    args: ["{root}/bench/eval/kf_slam.py", "{rawlog}", "{out}", "--gt", "{gt}", "--gt-landmarks", "{gtlm}",
           "--range-std", "{range_std}", "--bearing-std-deg", "{bearing_std}"]
  # Simulator: three seeds of a 300-step tour.
  - name: amr-simulate
    app: amr-simulate
    datasets: [office]
    args: laser --map {map} --steps 300 --seed {seed} -o {out}/sim.rawlog --log-dir {out}
  # Planning: one query per bundled map, for a 0.2 m robot and a 0.35 m one (too wide for the 0.6 m gap of
  # narrow_passage: no path, exit 3, counted in the success rate). On maze a 0.35 m robot cannot stand at the
  # start (0.7 m corridors): amr-plan rejects the query (exit 2, found by the batch's --check before any run),
  # so that pair is left out for amr-plan; MRPT, which grows obstacles its own way, still runs it.
  - name: amr-plan
    app: amr-plan
    datasets: [office, polygons, narrow_passage, u_trap, maze]
    args: --map {map} --start {start} --goal {goal}
    params:
      --method: [astar, retraction, trapezoid, quadtree]
      --robot-radius: [0.2]
  - name: amr-plan
    app: amr-plan
    datasets: [office, polygons, narrow_passage, u_trap]
    args: --map {map} --start {start} --goal {goal}
    params:
      --method: [astar, retraction, trapezoid, quadtree]
      --robot-radius: [0.35]
  - name: mrpt-PlannerSimple2D
    app: peer-mrpt-planner
    tool: mrpt-PlannerSimple2D
    datasets: [office, polygons, narrow_passage, u_trap, maze]
    args: ["{map}", "{start}", "{goal}", "{robot-radius}", "{out}"]
    params:
      robot-radius: [0.2, 0.35]
  # Sampling planners on 50 random connected queries per map (bench/manifests/queries/, made by
  # peer-ompl-planner --make-queries MAP 0 50 2024), point robot, 0.5 m step, 5 s limit, first solution.
  - name: amr-plan-sampling
    app: amr-plan
    datasets: [office, polygons, narrow_passage, u_trap, maze]
    args: bench --queries {queries} --map {map} --robot-radius 0 --step 0.5 --max-time 5000
    params:
      --method: [prm, rrt, birrt]
  - name: OMPL
    app: peer-ompl-planner
    tool: OMPL
    datasets: [office, polygons, narrow_passage, u_trap, maze]
    args: ["{queries}", "{map}", "0", "{planner}", "1", "{out}", "5"]
    params:
      planner: [PRM, RRT, RRTConnect]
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
