#!/usr/bin/env python3
"""Per-step filter time of two apps over N runs each of the same rawlog, from their steps.csv files (column
step_ms). For each app: the best run's mean (total / steps), the mean over steps of each step's fastest run (what
is left of a step when the machine's load is taken out) and the median step of the best run; then the ratios.
usage: step_times.py NAME_A 'A_run*.csv' NAME_B 'B_run*.csv'"""
import csv, glob, statistics, sys


def runs(pattern):
    out = []
    for f in sorted(glob.glob(pattern)):
        with open(f) as fh:
            out.append([float(r['step_ms']) for r in csv.DictReader(fh)])
    if not out:
        sys.exit('step_times.py: no file matches ' + pattern)
    return out


def summary(rs):
    n = min(len(r) for r in rs)
    best = min(rs, key=lambda r: sum(r) / len(r))
    return {'runs': len(rs), 'steps': len(best), 'best_mean': sum(best) / len(best),
            'min_per_step': sum(min(r[k] for r in rs) for k in range(n)) / n, 'median': statistics.median(best)}


def main():
    a, b = summary(runs(sys.argv[2])), summary(runs(sys.argv[4]))
    for name, s in ((sys.argv[1], a), (sys.argv[3], b)):
        print('  %-9s %d runs, %d steps: mean %.4f ms (best run), %.4f ms (fastest run of each step), median %.4f ms'
              % (name, s['runs'], s['steps'], s['best_mean'], s['min_per_step'], s['median']))
    print('  ratio %s / %s: %.2f (best-run means), %.2f (per-step minima), %.2f (medians)'
          % (sys.argv[3], sys.argv[1], b['best_mean'] / a['best_mean'], b['min_per_step'] / a['min_per_step'],
             b['median'] / a['median']))


if __name__ == '__main__':
    main()
