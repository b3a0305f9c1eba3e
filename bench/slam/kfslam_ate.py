#!/usr/bin/env python3
"""ATE (RMSE, after the least-squares SE(2) alignment, as amr-eval) of MRPT kf-slam's path against a TUM ground
truth. kf-slam writes robot_pose_NNNNN.txt (x, y, phi) per step when SAVE_LOG_FREQUENCY=1; step k is matched to the
k-th stamp of a trajectory of the same rawlog (e.g. amr-slam's trajectory.tum), then to the ground truth by time.
usage: kfslam_ate.py KF_LOG_DIR STEPS.tum GT.tum [max_dt]"""
import bisect, glob, math, os, sys

def tum(f):
    out = []
    for l in open(f):
        if l.strip() and not l.startswith('#'):
            v = list(map(float, l.split()))
            out.append((v[0], v[1], v[2]))
    return out

def aligned_ate(est, ref):
    """RMSE of the position error after the least-squares SE(2) alignment (closed form), and unaligned."""
    n = len(est)
    me = [sum(p[i] for p in est) / n for i in (0, 1)]
    mr = [sum(p[i] for p in ref) / n for i in (0, 1)]
    sxx = sum((a[0] - me[0]) * (b[0] - mr[0]) + (a[1] - me[1]) * (b[1] - mr[1]) for a, b in zip(est, ref))
    sxy = sum((a[0] - me[0]) * (b[1] - mr[1]) - (a[1] - me[1]) * (b[0] - mr[0]) for a, b in zip(est, ref))
    th = math.atan2(sxy, sxx)
    c, s = math.cos(th), math.sin(th)
    se = se0 = 0.0
    for a, b in zip(est, ref):
        x = c * (a[0] - me[0]) - s * (a[1] - me[1]) + mr[0]
        y = s * (a[0] - me[0]) + c * (a[1] - me[1]) + mr[1]
        se += (x - b[0]) ** 2 + (y - b[1]) ** 2
        se0 += (a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2
    return math.sqrt(se / n), math.sqrt(se0 / n)

def main():
    logdir, steps, gtf = sys.argv[1:4]
    max_dt = float(sys.argv[4]) if len(sys.argv) > 4 else 0.02
    stamps = [s[0] for s in tum(steps)]
    gt = sorted(tum(gtf))
    gts = [g[0] for g in gt]
    est, ref = [], []
    for f in sorted(glob.glob(os.path.join(logdir, 'robot_pose_*.txt'))):
        k = int(os.path.basename(f)[11:16])
        v = [float(x) for x in open(f).read().split()]
        if k >= len(stamps):
            continue
        t = stamps[k]
        i = bisect.bisect_left(gts, t)
        best = min((j for j in (i - 1, i) if 0 <= j < len(gt)), key=lambda j: abs(gts[j] - t), default=None)
        if best is None or abs(gts[best] - t) > max_dt:
            continue
        est.append((v[0], v[1]))
        ref.append(gt[best][1:3])
    n = len(est)
    al, un = aligned_ate(est, ref)
    print('matched %d ate_rmse_aligned %.4f ate_rmse_unaligned %.4f' % (n, al, un))

if __name__ == '__main__':
    main()
