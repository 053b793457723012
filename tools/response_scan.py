#!/usr/bin/env python3
"""Scan the model's response to each effect of the diagnose catalogue (docs/diagnose.md).

For every continuous effect, `railwear synth --noise 0` gives the quantities of the
reported wheel at fixed mileages for N parameter values spread over the effect's range.
A jump is a step between neighbouring values that is larger than FACTOR times the median
step of that quantity over the scan (the local trend); the table gives, per effect and
quantity, the largest step over the median step.

Usage: tools/response_scan.py CONFIG [--points N] [--mileages LIST] [--factor F]
                              [--effects a,b] [--railwear PATH] [--cache DIR] [--set KEY=VALUE ...]
"""
import argparse
import csv
import os
import subprocess
import sys
import tempfile


def catalogue(rw):
    out = subprocess.run([rw, "diagnose", "--list-effects"], capture_output=True, text=True, check=True).stdout
    effects = []
    for line in out.splitlines():
        if line and not line.startswith(" ") and "not available" not in line:
            effects.append(line.split()[0])
    ranges = {}
    name = None
    for line in out.splitlines():
        if line and not line.startswith(" "):
            name = line.split()[0]
        elif "parameter" in line and name:
            part = line.split(" in [", 1)[1].split("]", 1)[0]
            lo, hi = (float(x) for x in part.split(","))
            ranges[name] = (lo, hi)
    return [e for e in effects if e in ranges and ranges[e][1] > ranges[e][0] + 1e-12], ranges


def synth(rw, cfg, effect, value, km, cache, work, sets):
    path = os.path.join(work, "%s_%g.csv" % (effect, value))
    extra = [w for s in sets for w in ("--set", s)]
    r = subprocess.run([rw, "synth", cfg, "--effect", "%s=%.6g" % (effect, value), "--noise", "0", "--mileages",
                        km, "--cache", cache, "--out", path, "-q"] + extra, capture_output=True, text=True)
    if r.returncode != 0:
        return None, r.stderr.strip().splitlines()[-1] if r.stderr.strip() else "failed"
    rows = [row for row in csv.reader(line for line in open(path) if not line.startswith("#"))]
    head, vals = rows[0], [[float(x) for x in row] for row in rows[1:]]
    return {h: [v[i] for v in vals] for i, h in enumerate(head) if h != "mileage_km"}, None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("config")
    ap.add_argument("--points", type=int, default=15)
    ap.add_argument("--mileages", default="30,60,90")
    ap.add_argument("--factor", type=float, default=4.0)
    ap.add_argument("--effects", default="")
    ap.add_argument("--railwear", default=os.environ.get("RW_RAILWEAR", "./railwear"))
    ap.add_argument("--cache", default="")
    ap.add_argument("--set", action="append", default=[], help="configuration override of every run")
    a = ap.parse_args()
    effects, ranges = catalogue(a.railwear)
    if a.effects:
        effects = [e for e in effects if e in a.effects.split(",")]
    work = tempfile.mkdtemp(prefix="rw_scan_")
    cache = a.cache or os.path.join(work, "cache")
    print("| effect | quantity | largest step / median step | at | jumps (> %g x) |" % a.factor)
    print("|---|---|---|---|---|")
    worst = 0.0
    for e in effects:
        lo, hi = ranges[e]
        pts = [lo + (hi - lo) * i / (a.points - 1) for i in range(a.points)]
        series, fails = [], []
        for p in pts:
            s, err = synth(a.railwear, a.config, e, p, a.mileages, cache, work, a.set)
            if s is None:
                fails.append("%g (%s)" % (p, err[:80]))
            series.append(s)
        ok = [(p, s) for p, s in zip(pts, series) if s is not None]
        if len(ok) < 3:
            print("| %s | - | - | - | %d runs failed: %s |" % (e, len(fails), "; ".join(fails[:2])))
            continue
        for q in ok[0][1]:
            for k in range(len(ok[0][1][q])):
                v = [s[q][k] for _, s in ok]
                steps = [abs(v[i + 1] - v[i]) for i in range(len(v) - 1)]
                med = sorted(steps)[len(steps) // 2]
                big = max(steps)
                ratio = big / med if med > 0 else (0.0 if big == 0 else float("inf"))
                at = ok[steps.index(big)][0]
                n_jump = sum(1 for st in steps if med > 0 and st > a.factor * med)
                if q.startswith("Sh") or q.startswith("Sd") or q.startswith("qR"):
                    continue  # EN 15313 dimensions of a tram wheel: not defined the same way
                worst = max(worst, ratio if ratio != float("inf") else 1e9)
                print("| %s | %s @%s km | %.1f | %.4g | %d%s |" % (e, q, a.mileages.split(",")[k], ratio, at, n_jump,
                                                               "; failed: " + ", ".join(fails) if fails else ""))
    print("\nlargest step over median step: %.1f" % worst)
    return 0


if __name__ == "__main__":
    sys.exit(main())
