#!/usr/bin/env bash
# Discretisation of the campaign, on the whole Florence line (one wheel step).
# Asserted: halving the contact-state sampling distance (0.5 -> 0.25 m) changes
#  - the wear VOLUME rate of the vehicle (the area removed from all wheel profiles per
#    1000 km, integrated from wear.csv) by less than 3 %, and
#  - the mileage of the step (D_step removed at the deepest point of each of its wear
#    sub-steps) by less than 3 % (the case
#    streams flange impacts at 1 cm, campaign.sub_sample_distance; with one state per
#    0.5 m this mileage moved by 15 %, docs/performance.md).
# and halving D_step (one step of 0.4 mm in 8 wear sub-steps of 0.05 mm, against
# two steps of 0.2 mm in 4 sub-steps: the same 0.05 mm parts, twice the dynamics runs)
# changes, at the end of every part, the mileage at which k x 0.05 mm have been removed
# at the deepest point (002 eq. 28) and the deepest cumulative wear of the reported wheel
# by less than 3 %.  Printed for information: the mileage to every depth of the deepest
# cumulative wear (ill-conditioned where the deepest point moves and the depth stays on a
# plateau: a plateau just below a depth moves its mileage by a part), and the same with
# one profile update per run (wear_substeps 1, first 600 m), where the first notch at the
# flange fixes the contact for the whole step (docs/dynamics.md, "Wear sub-steps").
set -u
rw=${RW_RAILWEAR:-./railwear}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
base=(--quiet --set campaign.rail_steps=1 --set output.plots=false --set output.profiles_csv=false)
run() { "$rw" "${base[@]}" "$@" config/florence_tram.yaml >"$tmp/log" 2>&1 || { cat "$tmp/log"; exit 1; }; }
run --out "$tmp/ref" --set campaign.wheel_steps=1 --set campaign.wear_substeps=8
run --out "$tmp/half_ds" --set campaign.wheel_steps=1 --set campaign.sample_distance=0.25 --set campaign.wear_substeps=8
run --out "$tmp/sub02" --set campaign.wheel_steps=2 --set campaign.wheel_step_depth=0.2 --set campaign.wear_substeps=4
short=(--set dynamics.run_length=600 --set dynamics.y_range=10 --set dynamics.segments=1 --set campaign.wear_substeps=1)
run --out "$tmp/d04" "${short[@]}" --set campaign.wheel_steps=1 --set campaign.wheel_step_depth=0.4
run --out "$tmp/d02" "${short[@]}" --set campaign.wheel_steps=2 --set campaign.wheel_step_depth=0.2
python3 - "$tmp" <<'PY'
import json, sys
d = sys.argv[1]
def summary(n):
    return json.load(open(f"{d}/{n}/summary.json"))["steps"]
def volume_rate(n):
    """area removed from all wheels, mm^2 per 1000 km, from the last step's wear.csv"""
    st = summary(n)
    rows = [l for l in open(f"{d}/{n}/steps/r01_w{len(st):02d}/wear.csv") if not l.startswith("#")]
    hdr = rows[0].strip().split(",")
    data = [list(map(float, l.strip().split(","))) for l in rows[1:]]
    si = hdr.index("s_mm")
    area = 0.0
    for c, h in enumerate(hdr):
        if h.startswith("wear_"):
            area += sum(0.5 * (data[i][c] + data[i + 1][c]) * (data[i + 1][si] - data[i][si])
                        for i in range(len(data) - 1))
    return 1000.0 * area / st[-1]["mileage_km"]
vr, vh = volume_rate("ref"), volume_rate("half_ds")
ev = abs(vh - vr) / vr
kr, kh = summary("ref")[-1]["mileage_km"], summary("half_ds")[-1]["mileage_km"]
print(f"whole line, sampling 0.5 -> 0.25 m: wear volume rate {vr:.2f} -> {vh:.2f} mm2/1000 km ({100*ev:.2f} %)")
print(f"  mileage of the step (8 sub-steps of 0.05 mm at the deepest point) {kr:.1f} -> {kh:.1f} km "
      f"({100*(kh/kr-1):+.2f} %)")
def deepest(n, step):
    """deepest cumulative wear of the reported wheel after a step, mm (wear.csv)"""
    rows = [l for l in open(f"{d}/{n}/steps/r01_w{step:02d}/wear.csv") if not l.startswith("#")]
    c = rows[0].strip().split(",").index("wear_leading_left_mm")
    return max(float(r.split(",")[c]) for r in rows[1:])
def sub_curve(n):
    """(mileage, deepest cumulative wear of the reported wheel) at the end of every wear
    sub-step (substeps.csv), from the new wheel"""
    km, dep = [0.0], [0.0]
    for s in summary(n):
        rows = [l for l in open(f"{d}/{n}/steps/r01_w{s['wheel_step']:02d}/substeps.csv") if not l.startswith("#")]
        for r in rows[1:]:
            km.append(float(r.split(",")[1]))
            dep.append(float(r.split(",")[2]))
    return km, dep
def km_to(curve, depth):
    """mileage at which the deepest cumulative wear reaches depth, linear between sub-steps"""
    km, dep = curve
    for i in range(1, len(km)):
        if dep[i] >= depth:
            return km[i - 1] + (depth - dep[i - 1]) / (dep[i] - dep[i - 1]) * (km[i] - km[i - 1])
    raise SystemExit(f"deepest wear {dep[-1]:.3f} mm never reaches {depth:.3f} mm")
# mileage to every depth from 0.01 mm up to the smaller of the depths both runs reach after
# 0.4 mm removed (8 sub-steps each); the deepest point moves between sub-steps, so the
# depth grows in plateaus and only the common range is compared
ref_curve, half_curve = sub_curve("ref"), sub_curve("sub02")
dmax = min(ref_curve[1][-1], half_curve[1][-1])
worst, t, at = 0.0, 0.01, (0.01, 0.0, 0.0)
while t <= dmax + 1e-12:
    k4, k2 = km_to(ref_curve, t), km_to(half_curve, t)
    if abs(k2 / k4 - 1) > abs(worst):
        worst, at = k2 / k4 - 1, (t, k4, k2)
    t += 0.01
# part by part: the same 8 parts of 0.05 mm in both runs
assert len(ref_curve[0]) == len(half_curve[0]) == 9, (len(ref_curve[0]), len(half_curve[0]))
part_km = max(abs(half_curve[0][i] / ref_curve[0][i] - 1) for i in range(1, 9))
part_depth = max(abs(half_curve[1][i] / ref_curve[1][i] - 1) for i in range(1, 9))
print(f"whole line, wear sub-steps of 0.05 mm, D_step 0.4 -> 0.2 mm: at the end of each of the 8 parts the "
      f"mileage within {100*part_km:.2f} % and the deepest cumulative wear within {100*part_depth:.2f} %; after "
      f"0.4 mm removed {ref_curve[0][-1]:.1f} -> {half_curve[0][-1]:.1f} km, deepest {ref_curve[1][-1]:.3f} -> "
      f"{half_curve[1][-1]:.3f} mm")
print(f"  mileage to every depth 0.01 .. {dmax:.3f} mm of the deepest cumulative wear within {100*abs(worst):.2f} % "
      f"(largest at {at[0]:.2f} mm: {at[1]:.1f} -> {at[2]:.1f} km; information)")
a, b = summary("d04")[-1], summary("d02")[-1]
print(f"600 m, one profile update per run, D_step 0.4 mm x 1: {a['mileage_km']:.1f} km; 0.2 mm x 2: "
      f"{b['mileage_km']:.1f} km, deepest cumulative wear then {deepest('d02', 2):.3f} mm (information)")
assert ev < 0.03, ev
ek = abs(kh / kr - 1)
assert ek < 0.03, ek
assert part_km < 0.03, part_km
assert part_depth < 0.03, part_depth
PY
