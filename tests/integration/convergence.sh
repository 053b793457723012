#!/usr/bin/env bash
# pass: native (eight whole-line dynamics runs: the sanitizer pass leaves it to make test)
# Discretisation of the campaign, on the whole Florence line (one wheel step).
# Asserted: halving the contact-state sampling distance (0.5 -> 0.25 m) changes
#  - the wear VOLUME rate of the vehicle (the area removed from all wheel profiles per
#    1000 km, integrated from wear.csv) by less than 3 %, and
#  - the mileage of the step (D_step removed at the deepest point of each of its wear
#    sub-steps) by less than 3 % (the case
#    streams flange impacts at 1 cm, campaign.sub_sample_distance; with one state per
#    0.5 m this mileage moved by 15 %, docs/performance.md).
# and halving D_step where the dynamics runs are dense enough (one step of 0.1 mm in 2
# wear sub-steps of 0.05 mm, four steps for 0.4 mm, against a dynamics run for every
# 0.05 mm: the same 0.05 mm parts, twice the dynamics runs) changes, at the end of every
# part, the mileage at which k x 0.05 mm have been removed at the deepest point (002 eq.
# 28) and the deepest cumulative wear of the reported wheel by less than 3 %.  The first
# part is the same computation in both runs (the same first dynamics run), parts 2-8
# carry the comparison; and there the mileage to every depth 0.01, 0.02, ... mm of the
# deepest cumulative wear by less than 3 %.  Printed for information: the same comparison for D_step 0.4 ->
# 0.2 mm (8 and 4 sub-steps; there parts 1-4 are the same computation) and 0.2 -> 0.1 mm,
# where the replays are not yet converged (docs/dynamics.md, "Wear sub-steps"), with
# their mileage to every depth (ill-conditioned while unconverged: where the deepest
# point moves the depth stays on a plateau, and a plateau just below a depth moves its
# mileage by a part); and one profile update per run (wear_substeps 1, first 600 m),
# where the first notch at the flange fixes the contact for the whole step.
set -u
rw=${RW_RAILWEAR:-./railwear}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# one-way running and D_step on the deepest wheel: the convergence of the scheme itself
# (wear sub-steps run one way only).  Without the contact lead in the lateral creepage:
# with it the flange wear of the Hertz patch on one flank point goes catastrophic (16 km
# for the first 0.4 mm instead of 287 km) and the scheme is not converged at 0.05 mm parts
# (D_step 0.1 -> 0.05 mm: mileage within 12 %, deepest wear within 15 %; docs/dynamics.md):
# what this test asserts is the scheme on the physics whose convergence was measured.
base=(--quiet --set campaign.rail_steps=1 --set output.plots=false --set output.profiles_csv=false
      --set campaign.operation=one_way --set campaign.step_scaling=deepest_wheel
      --set dynamics.contact_lead=false)
run() { "$rw" "${base[@]}" "$@" config/florence_tram.yaml >"$tmp/log" 2>&1 || { cat "$tmp/log"; exit 1; }; }
run --out "$tmp/ref" --set campaign.wheel_steps=1 --set campaign.wear_substeps=8
run --out "$tmp/half_ds" --set campaign.wheel_steps=1 --set campaign.sample_distance=0.25 --set campaign.wear_substeps=8
run --out "$tmp/sub02" --set campaign.wheel_steps=2 --set campaign.wheel_step_depth=0.2 --set campaign.wear_substeps=4
run --out "$tmp/sub01" --set campaign.wheel_steps=4 --set campaign.wheel_step_depth=0.1 --set campaign.wear_substeps=2
run --out "$tmp/sub005" --set campaign.wheel_steps=8 --set campaign.wheel_step_depth=0.05 --set campaign.wear_substeps=1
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
    sub-step (substeps.csv; a step without sub-steps is one part), from the new wheel"""
    km, dep = [0.0], [0.0]
    for s in summary(n):
        p = f"{d}/{n}/steps/r01_w{s['wheel_step']:02d}/substeps.csv"
        try:
            rows = [l for l in open(p) if not l.startswith("#")]
        except FileNotFoundError:
            km.append(s["mileage_km"])
            dep.append(deepest(n, s["wheel_step"]))
            continue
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
def parts(a, b):
    """largest relative change of the mileage and of the deepest cumulative wear at the
    end of the 8 parts of 0.05 mm from run a to run b"""
    assert len(a[0]) == len(b[0]) == 9, (len(a[0]), len(b[0]))
    return (max(abs(b[0][i] / a[0][i] - 1) for i in range(1, 9)),
            max(abs(b[1][i] / a[1][i] - 1) for i in range(1, 9)))
def worst_depth(a, b):
    """mileage to every depth from 0.01 mm up to the smaller of the depths both runs reach
    after 0.4 mm removed: the largest relative change (the deepest point moves between
    parts, so the depth grows in plateaus and only the common range is compared)"""
    dmax = min(a[1][-1], b[1][-1])
    worst, t, at = 0.0, 0.01, (0.01, 0.0, 0.0)
    while t <= dmax + 1e-12:
        ka, kb = km_to(a, t), km_to(b, t)
        if abs(kb / ka - 1) > abs(worst):
            worst, at = kb / ka - 1, (t, ka, kb)
        t += 0.01
    return dmax, worst, at
curves = {n: sub_curve(n) for n in ("ref", "sub02", "sub01", "sub005")}
def report(a, b, label):
    pk, pd = parts(curves[a], curves[b])
    ca, cb = curves[a], curves[b]
    dmax, worst, at = worst_depth(ca, cb)
    print(f"whole line, parts of 0.05 mm, {label}: at the end of each of the 8 parts the mileage within "
          f"{100*pk:.2f} % and the deepest cumulative wear within {100*pd:.2f} %; after 0.4 mm removed "
          f"{ca[0][-1]:.1f} -> {cb[0][-1]:.1f} km, deepest {ca[1][-1]:.3f} -> {cb[1][-1]:.3f} mm")
    print(f"  mileage to every depth 0.01 .. {dmax:.3f} mm of the deepest cumulative wear within "
          f"{100*abs(worst):.2f} % (largest at {at[0]:.2f} mm: {at[1]:.1f} -> {at[2]:.1f} km)")
    return pk, pd, abs(worst)
report("ref", "sub02", "D_step 0.4 -> 0.2 mm (information)")
report("sub02", "sub01", "D_step 0.2 -> 0.1 mm (information)")
part_km, part_depth, depth_km = report("sub01", "sub005", "D_step 0.1 -> 0.05 mm")
a, b = summary("d04")[-1], summary("d02")[-1]
print(f"600 m, one profile update per run, D_step 0.4 mm x 1: {a['mileage_km']:.1f} km; 0.2 mm x 2: "
      f"{b['mileage_km']:.1f} km, deepest cumulative wear then {deepest('d02', 2):.3f} mm (information)")
assert ev < 0.03, ev
ek = abs(kh / kr - 1)
assert ek < 0.03, ek
assert part_km < 0.03, part_km
assert part_depth < 0.03, part_depth
assert depth_km < 0.03, depth_km
PY
