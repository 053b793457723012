#!/usr/bin/env python3
"""Railpad study of paper 002 §3.2 with config/crh2_railpad.yaml.

Runs the CRH2 case once per railpad case (data/tracks/railpad_case1..5.yaml) and once on
the rigid track, one after the other with one thread, and prints per case:
  N max / N rms: normal contact force of all wheels' contact points in the curve (kN),
  DLR max:       largest normal force over the mean static point load,
  km:            running distance to the wheel wear step (0.1 mm, summary.json),
  centroid:      wear-weighted lateral wheel coordinate of the leading outer wheel
                 (mm, y_wheel of wear.csv; more negative = nearer the flange),
  flange %:      share of that wheel's wear in the flange-root, flange and tip zones.

Usage (from the repository root, after make):
  tools/railpad_study.py [--out DIR] [--curve-from M]
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

CASES = [("case %d" % i, "data/tracks/railpad_case%d.yaml" % i) for i in range(1, 6)]
CASES.append(("rigid", "data/tracks/rigid.yaml"))


def run_case(track, out):
    cmd = ["./railwear", "-j", "1", "--set", "track=" + track, "--out", out, "config/crh2_railpad.yaml"]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


def analyse(out, curve_from, outer):
    step = os.path.join(out, "steps", "r01_w01")
    ns = []
    with open(os.path.join(step, "contact_states.csv")) as f:
        for row in csv.DictReader(f):
            if float(row["distance_m"]) >= curve_from and float(row["N"]) > 0:
                ns.append(float(row["N"]))
    nmax = max(ns)
    nrms = math.sqrt(sum(n * n for n in ns) / len(ns))
    nmean = sum(ns) / len(ns)
    ys, ws, zs = [], [], []
    with open(os.path.join(step, "wear.csv")) as f:
        lines = [ln for ln in f if not ln.startswith("#")]
    for row in csv.DictReader(lines):
        ys.append(float(row["y_mm"]))
        ws.append(float(row["wear_%s_mm" % outer]))
        zs.append(int(row["zone"]))
    tot = sum(ws)
    centroid = sum(y * w for y, w in zip(ys, ws)) / tot if tot > 0 else float("nan")
    flange = 100 * sum(w for w, z in zip(ws, zs) if z >= 1) / tot if tot > 0 else float("nan")
    with open(os.path.join(out, "summary.json")) as f:
        km = json.load(f)["steps"][0]["km_step"]
    return nmax, nrms, nmax / nmean, km, centroid, flange


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/railpad_study")
    ap.add_argument("--curve-from", type=float, default=200.0, help="m: statistics from here (curve start)")
    ap.add_argument("--outer", default="leading_left", help="wheel of wear.csv for the centroid")
    a = ap.parse_args()
    print("| case | pad kv MN/m | N max kN | N rms kN | DLR max | km to 0.1 mm | wear centroid mm | flange-side wear % |")
    print("|---|---|---|---|---|---|---|---|")
    for name, track in CASES:
        out = os.path.join(a.out, name.replace(" ", ""))
        run_case(track, out)
        kv = ""
        with open(track) as f:
            for ln in f:
                if ln.strip().startswith("k_vertical:"):
                    kv = ln.split(":")[1].split("#")[0].strip()
        r = analyse(out, a.curve_from, a.outer)
        print("| %s | %s | %.1f | %.1f | %.3f | %.0f | %.2f | %.1f |" % (name, kv, r[0] / 1e3, r[1] / 1e3, r[2], r[3], r[4], r[5]))
        sys.stdout.flush()


if __name__ == "__main__":
    main()
