#!/usr/bin/env python3
"""Replays the method level's SURE decision with bnf-global's SURE x w (SelectOptions::
bnf_sure_weight) from `bench/auto_select --truth all` CSVs (every candidate's whole-mesh MSAE and,
for SURE's contenders, its SURE on the patches): per w, the geometric mean of the pick's MSAE over
the pick at w = 1, and the inputs that move by more than 5 %. A negative SURE is divided by w, as
in src/select_options.cpp. Inputs whose name contains one of --only's strings are kept, or those
that contain none with --except. docs/methods/auto.md, "bnf-global above the floor".
usage: sure-weight-study.py [--only S,...|--except S,...] [--weights W,...] CSV..."""
import argparse, csv, math
from collections import OrderedDict

ap = argparse.ArgumentParser()
ap.add_argument('--only')
ap.add_argument('--except', dest='exclude')
ap.add_argument('--weights', default='0.75,0.8,0.85,0.9,0.95')
ap.add_argument('csv', nargs='+')
args = ap.parse_args()

by = OrderedDict()
for f in args.csv:
    for r in csv.DictReader(open(f)):
        by.setdefault(r['input'], []).append(r)


def kept(name):
    if args.only:
        return any(s in name for s in args.only.split(','))
    if args.exclude:
        return not any(s in name for s in args.exclude.split(','))
    return True


inputs = []  # (name, contenders)
for name, rows in by.items():
    contenders = [r for r in rows if r['sure'] != '']
    if kept(name) and len(contenders) > 1 and all(float(r['msae']) > 0 for r in contenders):
        inputs.append((name, contenders))


def pick(contenders, w):
    def judged(r):
        x = float(r['sure'])
        if r['method'] != 'bnf-global':
            return x
        return x * w if x >= 0 else x / w
    return min(contenders, key=judged)  # the first smallest, in the trial's order


print(f'{len(inputs)} inputs with SURE contenders')
for w in [float(x) for x in args.weights.split(',')]:
    ratios, moved = [], []
    for name, contenders in inputs:
        x = float(pick(contenders, w)['msae']) / float(pick(contenders, 1.0)['msae'])
        ratios.append(x)
        if abs(x - 1) > 0.05:
            moved.append(f'{name} {x:.2f}')
    g = math.exp(sum(map(math.log, ratios)) / len(ratios))
    better, worse = sum(x < 0.95 for x in ratios), sum(x > 1.05 for x in ratios)
    print(f'w {w:g}: {g:.3f} ({better} better, {worse} worse) ' + '; '.join(moved))
