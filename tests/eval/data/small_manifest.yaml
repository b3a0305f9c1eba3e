# A small experiment over three apps (test_eval_batch): 2 localization methods, 3 planners x 2 radii,
# a simulator over 2 seeds, a peer tool that is not an amr app, and one run that finds no path (exit 3).
name: small
root: ../../..
seeds: [1, 2]
datasets:
  - name: office
    files: {rawlog: datasets/office_laser_obs.rawlog, map: maps/office.yaml, gt: datasets/office_laser_obs.gt.tum}
    values: {start: "1.5,3.0", goal: "18.0,10.5"}
  - name: u_trap
    files: {map: maps/u_trap.yaml}
    values: {start: "5.5,5", goal: "10.5,5"}
  - name: narrow
    files: {map: maps/narrow_passage.yaml}
    values: {start: "2,2", goal: "10,2"}
methods:
  - name: ekf
    app: amr-localize
    datasets: [office]
    args: --rawlog {rawlog} --map {map} --gt {gt}
    params: {--beams: [20, 60]}
  - name: plan
    app: amr-plan
    args: --map {map} --start {start} --goal {goal}
    datasets: [office, u_trap]
    params: {--method: [astar, retraction, trapezoid], --robot-radius: [0.1]}
  - name: too-wide
    app: amr-plan
    datasets: [narrow]
    args: --map {map} --start {start} --goal {goal} --robot-radius 0.35
  - name: sim
    app: amr-simulate
    datasets: [u_trap]
    args: laser --map {map} --steps 20 --seed {seed} -o {out}/sim.rawlog --log-dir {out}
  - name: peer
    app: python3
    datasets: [u_trap]
    args: ["-c", "import json,sys; json.dump(dict(answer=42, seed={seed}), open(sys.argv[1] + '/metrics.json', 'w'))", "{out}"]
