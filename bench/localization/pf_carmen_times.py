#!/usr/bin/env python3
"""Per-step times, amr-localize vs pf-localization, on the outputs of pf_carmen.sh (same rawlogs, maps, pf inis).
Rounds alternate the programs on each log so that both see the same machine load; the best round per program
(lowest mean) is kept, and the mean of each step's fastest time over the rounds (a step slowed by another process
taking the core in one round, ~4 ms, counts at its time in another). pf: its exec_times.txt, else the gaps between
its "Step N" log lines; amr: steps.csv step_ms.
Usage: bench/localization/pf_carmen_times.py BUILD_DIR OUT_DIR ROUNDS log... [--amr NAME=BINARY ...]
"""
import csv, glob, os, re, statistics, subprocess, sys

args = sys.argv[1:]
amrs = [('now', os.path.join(args[0], 'bin', 'amr-localize'))]
while '--amr' in args:
    i = args.index('--amr')
    n, b = args[i + 1].split('=', 1)
    amrs.insert(0, (n, b))
    del args[i:i + 2]
o, rounds, logs = args[1], int(args[2]), args[3:]


def pf_times(L):
    for d in glob.glob('%s/pf_%s_*' % (o, L)):
        if os.path.exists(d + '/exec_times.txt'):
            os.remove(d + '/exec_times.txt')
    subprocess.run(['pf-localization', '%s/pf_%s.ini' % (o, L)], stdout=open('%s/pf_%s.log' % (o, L), 'w'),
                   stderr=subprocess.STDOUT)
    t = [1000 * float(x) for f in glob.glob('%s/pf_%s_*/exec_times.txt' % (o, L)) for x in open(f) if x.strip()]
    if t:
        return t
    ts = []
    for l in open('%s/pf_%s.log' % (o, L)):
        m = re.match(r'\[(\d+):(\d+):([\d.]+)\|INFO \|MonteCarloLocalization_Rawlog\] Step \d+\.', l)
        if m:
            ts.append(int(m.group(1)) * 3600 + int(m.group(2)) * 60 + float(m.group(3)))
    return [1000 * (b - a) for a, b in zip(ts, ts[1:])]


def amr_times(L, binary, tag):
    out = '%s/time_%s_%s' % (o, tag, L)
    subprocess.run([binary, '--rawlog', '%s/%s.rawlog' % (o, L), '--map', '%s/%s.map.yaml' % (o, L), '--gt',
                    '%s/%s.ref.tum' % (o, L), '-o', out, '--init-offset', '0.3,0,10', '--init-std', '0.3,0.3,10'],
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return [float(r['step_ms']) for r in csv.DictReader(open(out + '/steps.csv'))]


best, fastest = {}, {}
for r in range(rounds):
    for L in logs:
        runs = [('pf', pf_times(L))] + [(n, amr_times(L, b, n)) for n, b in amrs]
        for n, t in runs:
            k = (L, n)
            s = (statistics.mean(t), statistics.median(t))
            if k not in best or s[0] < best[k][0]:
                best[k] = s
            f = fastest.get(k)
            fastest[k] = t if f is None else [min(a, b) for a, b in zip(f, t)]
for L in logs:
    pf, pff = best[(L, 'pf')], statistics.mean(fastest[(L, 'pf')])
    line = '%-13s pf %.2f / %.2f / %.2f ms' % (L, pf[0], pff, pf[1])
    for n, _ in amrs:
        a, af = best[(L, n)], statistics.mean(fastest[(L, n)])
        line += ' | %s %.3f / %.3f / %.3f ms, ratio %.0fx / %.0fx / %.0fx' % (n, a[0], af, a[1], pf[0] / a[0], pff / af,
                                                                            pf[1] / a[1])
    print(line + '   (best round mean / mean of per-step minima / median, %d rounds)' % rounds)
