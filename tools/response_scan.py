#!/usr/bin/env python3
"""Scan the model's response to each effect of the diagnose catalogue (docs/diagnose.md).

For every continuous effect, `railwear synth --noise 0` gives the quantities of the
reported wheel at fixed mileages for N parameter values spread evenly over the effect's
range.  The local trend of the step between neighbouring values i and i+1 is the median
size of the (up to four) nearest other steps, floored at 2 % of the quantity's range over
the scan divided by the number of steps and at 1e-5 mm (below that the CSV's rounding and
the solvers' tolerances speak); a jump is a step larger than FACTOR times its local
trend.  A smooth response, however curved, changes its step slowly and stays near 1; a
kink of slope s1 -> s2 gives about s2 / s1; a jump, its height over the trend.  The table
gives, per effect and quantity, the largest step over its local trend and where it is.

With --check the exit status is 1 when a quantity has a jump, except those named with
--allow EFFECT:QUANTITY:RATIO, which may reach RATIO (a known non-smoothness, stated).

Usage: tools/response_scan.py CONFIG [--points N] [--mileages LIST] [--factor F]
                              [--effects a,b] [--railwear PATH] [--cache DIR] [--jobs N]
                              [--set KEY=VALUE ...] [--check] [--allow E:Q:R ...]
"""
import argparse
import csv
import os
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

# EN 15313 dimensions of a tram wheel are not defined the same way: not scanned
SKIP_PREFIXES = ("Sh", "Sd", "qR")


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
                        km, "--cache", cache, "--out", path, "-q"] + extra, capture_output=True, text=True,
                       env=dict(os.environ, OMP_NUM_THREADS="1"))
    if r.returncode != 0:
        return None, r.stderr.strip().splitlines()[-1] if r.stderr.strip() else "failed"
    rows = [row for row in csv.reader(line for line in open(path) if not line.startswith("#"))]
    head, vals = rows[0], [[float(x) for x in row] for row in rows[1:]]
    return {h: [v[i] for v in vals] for i, h in enumerate(head) if h != "mileage_km"}, None


def local_ratios(v):
    """Each step's size over its local trend (see the top)."""
    steps = [abs(v[i + 1] - v[i]) for i in range(len(v) - 1)]
    n = len(steps)
    floor = max(0.02 * (max(v) - min(v)) / max(n, 1), 1e-5)
    out = []
    for i, st in enumerate(steps):
        near = sorted(range(n), key=lambda j: (abs(j - i), j))
        others = [steps[j] for j in near if j != i][:4]
        others.sort()
        m = len(others)
        med = 0.0 if m == 0 else (others[m // 2] if m % 2 else 0.5 * (others[m // 2 - 1] + others[m // 2]))
        out.append(st / max(med, floor))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("config")
    ap.add_argument("--points", type=int, default=15)
    ap.add_argument("--mileages", default="30,60,90")
    ap.add_argument("--factor", type=float, default=5.0)
    ap.add_argument("--effects", default="")
    ap.add_argument("--railwear", default=os.environ.get("RW_RAILWEAR", "./railwear"))
    ap.add_argument("--cache", default="")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--set", action="append", default=[], help="configuration override of every run")
    ap.add_argument("--check", action="store_true", help="exit 1 on a jump not allowed by --allow")
    ap.add_argument("--allow", action="append", default=[], help="EFFECT:QUANTITY:RATIO, a stated exception")
    a = ap.parse_args()
    effects, ranges = catalogue(a.railwear)
    if a.effects:
        effects = [e for e in effects if e in a.effects.split(",")]
    allow = {}
    for s in a.allow:
        e, q, r = s.rsplit(":", 2)
        allow[(e, q)] = float(r)
    work = tempfile.mkdtemp(prefix="rw_scan_")
    cache = a.cache or os.path.join(work, "cache")
    jobs = [(e, ranges[e][0] + (ranges[e][1] - ranges[e][0]) * i / (a.points - 1))
            for e in effects for i in range(a.points)]
    with ThreadPoolExecutor(max_workers=max(1, a.jobs)) as ex:
        results = list(ex.map(lambda j: synth(a.railwear, a.config, j[0], j[1], a.mileages, cache, work, a.set),
                              jobs))
    print("| effect | quantity | largest step / local trend | at | jumps (> %g x) |" % a.factor)
    print("|---|---|---|---|---|")
    worst, bad, unscanned = 0.0, [], []
    for e in effects:
        runs = [(p, r) for (ee, p), r in zip(jobs, results) if ee == e]
        fails = ["%g (%s)" % (p, r[1][:80]) for p, r in runs if r[0] is None]
        ok = [(p, r[0]) for p, r in runs if r[0] is not None]
        if fails:
            unscanned.append(e)
            print("| %s | - | - | - | %d runs failed: %s |" % (e, len(fails), "; ".join(fails[:2])))
            continue
        for q in ok[0][1]:
            if q.startswith(SKIP_PREFIXES):
                continue
            for k in range(len(ok[0][1][q])):
                v = [s[q][k] for _, s in ok]
                rat = local_ratios(v)
                big = max(rat)
                i = rat.index(big)
                at = 0.5 * (ok[i][0] + ok[i + 1][0])
                n_jump = sum(1 for r in rat if r > a.factor)
                label = "%s@%s" % (q, a.mileages.split(",")[k])
                worst = max(worst, big)
                limit = allow.get((e, label), allow.get((e, q), a.factor))
                flag = ""
                if big > limit:
                    bad.append("%s %s: %.1f at %.4g" % (e, label, big, at))
                    flag = " (over %g)" % limit
                elif big > a.factor:
                    flag = " (allowed up to %g)" % limit
                print("| %s | %s km | %.1f | %.4g | %d%s |" % (e, label, big, at, n_jump, flag))
    print("\nlargest step over its local trend: %.1f" % worst)
    if a.check:
        for b in bad:
            print("JUMP " + b)
        for e in unscanned:
            print("FAILED RUNS " + e)
        print("smoothness: %d quantities over the factor, %d effects with failed runs" % (len(bad), len(unscanned)))
        return 1 if bad or unscanned else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
