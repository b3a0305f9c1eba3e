#!/usr/bin/env python3
"""Independent reference for amr-eval traj (pure Python, no numpy): a ground-truth trajectory,
an estimate = a known rigid offset of it plus seeded noise, and the ATE/RPE computed here with the
closed-form 2-D alignment theta = atan2(sum cross, sum dot) of the centred point sets.
Writes data/traj_gt.tum, data/traj_est.tum, data/traj_expected.json."""
import json, math, random, os

random.seed(42)
here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")
os.makedirs(here, exist_ok=True)
n = 400
gt = []
x = y = yaw = 0.0
for k in range(n):
    t = 1000.0 + 0.1 * k
    gt.append((t, x, y, yaw))
    v, w = 0.5, 0.3 * math.sin(0.02 * k)
    x += v * 0.1 * math.cos(yaw); y += v * 0.1 * math.sin(yaw); yaw += w * 0.1
# Estimate frame: est = T^-1 (gt) + noise, T = (3, -2, 0.7)
tx, ty, th = 3.0, -2.0, 0.7
c, s = math.cos(th), math.sin(th)
est = []
for (t, gx, gy, gyaw) in gt:
    dx, dy = gx - tx, gy - ty
    ex, ey = c * dx + s * dy, -s * dx + c * dy
    est.append((t, ex + random.gauss(0, 0.05), ey + random.gauss(0, 0.05), gyaw - th + random.gauss(0, 0.01)))

def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))

def write(name, rows):
    with open(os.path.join(here, name), "w") as f:
        f.write("# t x y z qx qy qz qw\n")
        for (t, px, py, pyaw) in rows:
            f.write("%.17g %.17g %.17g 0 0 0 %.17g %.17g\n" % (t, px, py, math.sin(pyaw / 2), math.cos(pyaw / 2)))

write("traj_gt.tum", gt); write("traj_est.tum", est)

def ate(align):
    if align:
        mex = sum(p[1] for p in est) / n; mey = sum(p[2] for p in est) / n
        mgx = sum(p[1] for p in gt) / n; mgy = sum(p[2] for p in gt) / n
        sd = sc = 0.0
        for e, g in zip(est, gt):
            ax, ay = e[1] - mex, e[2] - mey; bx, by = g[1] - mgx, g[2] - mgy
            sd += ax * bx + ay * by; sc += ax * by - ay * bx
        a = math.atan2(sc, sd); ca, sa = math.cos(a), math.sin(a)
        T = (mgx - (ca * mex - sa * mey), mgy - (sa * mex + ca * mey), a)
    else:
        T = (0.0, 0.0, 0.0)
    ca, sa = math.cos(T[2]), math.sin(T[2])
    al = [(e[0], T[0] + ca * e[1] - sa * e[2], T[1] + sa * e[1] + ca * e[2], e[3] + T[2]) for e in est]
    errs = [math.hypot(a[1] - g[1], a[2] - g[2]) for a, g in zip(al, gt)]
    srt = sorted(errs)
    med = 0.5 * (srt[n // 2 - 1] + srt[n // 2]) if n % 2 == 0 else srt[n // 2]
    # RPE over 1 frame
    def rel(p, q):
        dx, dy = q[1] - p[1], q[2] - p[2]; cp, sp = math.cos(p[3]), math.sin(p[3])
        return (cp * dx + sp * dy, -sp * dx + cp * dy, wrap(q[3] - p[3]))
    rt = []; rr = []
    for i in range(n - 1):
        dg = rel(gt[i], gt[i + 1]); de = rel(al[i], al[i + 1])
        err = rel((0, dg[0], dg[1], dg[2]), (0, de[0], de[1], de[2]))
        rt.append(math.hypot(err[0], err[1])); rr.append(abs(math.degrees(err[2])))
    rms = lambda v: math.sqrt(sum(x * x for x in v) / len(v))
    return {"ate_rmse": rms(errs), "ate_mean": sum(errs) / n, "ate_median": med, "ate_max": max(errs),
            "rpe_trans_rmse": rms(rt), "rpe_rot_rmse_deg": rms(rr), "matched": n, "alignment": list(T)}

with open(os.path.join(here, "traj_expected.json"), "w") as f:
    json.dump({"se2": ate(True), "none": ate(False)}, f, indent=2)
print(json.dumps(ate(True)))
