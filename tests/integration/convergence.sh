#!/usr/bin/env bash
# Discretisation of the campaign, on the whole Florence line (one wheel step).
# Asserted: halving the contact-state sampling distance (0.5 -> 0.25 m) changes
#  - the wear VOLUME rate of the vehicle (the area removed from all wheel profiles per
#    1000 km, integrated from wear.csv) by less than 3 %, and
#  - the mileage at which the DEEPEST point reaches D_step by less than 3 % (the case
#    streams flange impacts at 1 cm, campaign.sub_sample_distance; with one state per
#    0.5 m this mileage moved by 15 %, docs/performance.md).
# Measured and printed, not asserted (issue 7: not converged): the sensitivity to
# D_step (two steps of 0.2 mm instead of one of 0.4 mm, on the first 600 m): the
# first 0.4 mm notch at the flange moves the contact, so smaller steps spread the wear.
set -u
rw=${RW_RAILWEAR:-./railwear}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
base=(--quiet --set campaign.rail_steps=1 --set output.plots=false --set output.profiles_csv=false)
run() { "$rw" "${base[@]}" "$@" config/florence_tram.yaml >"$tmp/log" 2>&1 || { cat "$tmp/log"; exit 1; }; }
run --out "$tmp/ref" --set campaign.wheel_steps=1
run --out "$tmp/half_ds" --set campaign.wheel_steps=1 --set campaign.sample_distance=0.25
short=(--set dynamics.run_length=600 --set dynamics.y_range=10 --set dynamics.segments=1)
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
print(f"  mileage to D_step at the deepest point {kr:.1f} -> {kh:.1f} km ({100*(kh/kr-1):+.2f} %)")
a, b = summary("d04")[-1], summary("d02")[-1]
print(f"600 m, D_step 0.4 mm x 1: {a['mileage_km']:.1f} km; 0.2 mm x 2: {b['mileage_km']:.1f} km, "
      f"deepest cumulative wear then {b['max_wear_mm']:.3f} mm (information)")
assert ev < 0.03, ev
ek = abs(kh / kr - 1)
assert ek < 0.03, ek
PY
