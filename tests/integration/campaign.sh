#!/usr/bin/env bash
# The main job end to end on a CI-sized variant of the Florence case (first 600 m of
# the line, 1 rail step x 2 wheel steps): outputs exist and are consistent, every wear
# sub-step removes D_step / 8 at its deepest point (and a step without sub-steps D_step),
# the reference dimensions move the right way, an
# interrupted run resumed with --resume reproduces the uninterrupted one, and a measured
# irregularity record's alignment reaches the wheelsets; fixed-mileage steps end where
# they are told and remove wear in proportion to their mileage.
# shellcheck source=../support/integration_common.sh
. "$(dirname "$0")/../support/integration_common.sh"
short=(--quiet --set dynamics.run_length=600 --set campaign.rail_steps=1 --set campaign.wheel_steps=2
       --set dynamics.y_range=10 --set output.plots=false --set campaign.wear_substeps=8
       --set campaign.operation=one_way --set campaign.step_scaling=deepest_wheel)

"$rw" "${short[@]}" --out "$tmp/a" config/florence_tram.yaml >"$tmp/a.log" 2>&1 || { fail "run a"; cat "$tmp/a.log"; }
for f in summary.json report.md run.json refdims.csv steps/r01_w02/wear.csv rail_steps/r01/rail_left.txt \
         checkpoint/state.txt; do
    [ -s "$tmp/a/$f" ] || fail "missing output $f"
done
ls "$tmp/a" | grep -q '\.tmp' && fail "temporary files left behind"

"$rw" "${short[@]}" --set campaign.wheel_steps=1 --set campaign.wear_substeps=1 --out "$tmp/one" \
    config/florence_tram.yaml >"$tmp/one.log" 2>&1 || { fail "run one"; cat "$tmp/one.log"; }
python3 - "$tmp/a" "$tmp/one/summary.json" <<'PY' || fails=$((fails + 1))
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
st = s["steps"]
assert len(st) == 2, "two wheel steps expected"
assert 0 < st[0]["mileage_km"] < st[1]["mileage_km"], "mileage must grow"
# one profile update per run: the step removes exactly D_step = 0.4 mm at the deepest
# point of the most worn wheel
one = json.load(open(sys.argv[2]))["steps"][0]
assert abs(one["max_wear_mm"] - 0.4) < 0.02, one["max_wear_mm"]
# 8 wear sub-steps: each removes 0.05 mm at its own deepest point, so the
# deepest cumulative wear grows in [0.05, 0.4] mm per step and in [0, 0.05] per sub-step
assert 0.05 - 1e-6 <= st[0]["max_wear_mm"] <= 0.4 + 0.02, st[0]["max_wear_mm"]
assert st[0]["max_wear_mm"] <= st[1]["max_wear_mm"] <= 0.8 + 0.02, st[1]["max_wear_mm"]
prev_km, prev_d = 0.0, 0.0
for k in (1, 2):
    rows = [l.split(",") for l in open(f"{sys.argv[1]}/steps/r01_w{k:02d}/substeps.csv") if l[0].isdigit()]
    assert len(rows) == 8, len(rows)
    for r in rows:
        km, dep = float(r[1]), float(r[2])
        assert km > prev_km and prev_d - 1e-9 <= dep <= prev_d + 0.05 + 0.002, (k, r, prev_km, prev_d)
        prev_km, prev_d = km, dep
    assert abs(prev_km - st[k - 1]["mileage_km"]) < 1e-3, (prev_km, st[k - 1]["mileage_km"])
first = [l.split(",") for l in open(f"{sys.argv[1]}/steps/r01_w01/substeps.csv") if l[0].isdigit()][0]
assert abs(float(first[2]) - 0.05) < 0.002, first
w1 = st[1]["wheels"]["leading_left"]
for k in ("Sh", "Sd", "qR", "Hb", "Lbe", "Qr"):
    assert k in w1
assert s["rail_steps"][0]["passes"] > 0
print("summary ok")
PY

# conservation: the area between the new and the worn profile of a wheel equals the
# integral of its removed depth over the arc length (wear.csv)
python3 - "$tmp/a" <<'PY' || fails=$((fails + 1))
import csv, sys
d = sys.argv[1]
def prof(path):
    pts = [tuple(map(float, l.split()[:2])) for l in open(path) if l.strip() and not l.startswith('#')]
    return pts
rows = [r for r in csv.DictReader(l for l in open(d + "/steps/r01_w01/wear.csv") if not l.startswith('#'))]
s = [float(r["s_mm"]) for r in rows]
ds = s[1] - s[0]
vol = ds * sum(float(r["wear_leading_left_mm"]) for r in rows)
new, worn = prof(d + "/profiles/wheel_new.txt"), prof(d + "/steps/r01_w01/wheel_leading_left.txt")
# both curves run from the flange back to the field side and coincide at their ends:
# the closed polygon new -> worn reversed has the removed area
poly = new + worn[::-1]
area = 0.5 * abs(sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(poly, poly[1:] + poly[:1])))
err = abs(area - vol) / vol
print(f"removed area {area:.5f} mm2, integral of the depth {vol:.5f} mm2, difference {100*err:.2f} %")
assert err < 0.02, err
# wear only removes material: the worn wheel never lies outside the new one (its
# radius, r0 - z, cannot grow anywhere on the common lateral range, within the few
# micrometres by which the spline rounds the sharp corner of the chamfer)
import bisect
ny = [p[0] for p in new]
for y, z in worn:
    i = bisect.bisect_left(ny, y)
    if 0 < i < len(ny):
        (y0, z0), (y1, z1) = new[i - 1], new[i]
        zn = z0 + (z1 - z0) * (y - y0) / (y1 - y0) if y1 > y0 else z0
        assert z >= zn - 5e-3, (y, z, zn)  # 5 um: the spline rounds sharp corners (chamfer)
PY

# interrupt during the second wheel step, then resume
"$rw" "${short[@]}" --out "$tmp/b" config/florence_tram.yaml >"$tmp/b.log" 2>&1 &
pid=$!
for _ in $(seq 1 600); do
    [ -s "$tmp/b/steps/r01_w01/wear.csv" ] && [ -s "$tmp/b/checkpoint/state.txt" ] && break
    sleep 0.1
done
kill -TERM $pid 2>/dev/null
wait $pid
rc=$?
if [ $rc -ne 143 ] && [ $rc -ne 0 ]; then fail "interrupted run exited $rc (expected 143, or 0 if it had finished)"; fi
"$rw" "${short[@]}" --resume --out "$tmp/b" config/florence_tram.yaml >"$tmp/b2.log" 2>&1 || { fail "resume"; cat "$tmp/b2.log"; }
python3 - "$tmp/a/summary.json" "$tmp/b/summary.json" <<'PY' || fails=$((fails + 1))
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert len(a["steps"]) == len(b["steps"]) == 2
for x, y in zip(a["steps"], b["steps"]):
    for k in ("mileage_km", "max_wear_mm"):
        assert x[k] == y[k], (k, x[k], y[k])  # bit for bit (as printed, 10 digits)
    for q in ("Hb", "Lbe", "Qr"):
        assert x["wheels"]["leading_left"][q] == y["wheels"]["leading_left"][q], q
print("resume ok")
for x, y in zip(a["steps"], b["steps"]):
    for w in x["wheels"]:
        for k in ("surface_ratchetting_share", "fi_surf_max", "p0_sigma_y_max"):
            assert x["wheels"][w][k] == y["wheels"][w][k], (w, k)
            assert x["wheels"][w][k] is not None
    assert x["rail_rcf"] == y["rail_rcf"]
print("rcf resume ok")
PY
for f in steps/r01_w01/rcf_indices.csv steps/r01_w02/rcf_indices.csv steps/r01_w02/shakedown_map.csv; do
    cmp "$tmp/a/$f" "$tmp/b/$f" || fail "differs after resume: $f"
done

# a measured irregularity record (tests/fixtures/irregularity/record.csv, alignment about
# 0.7 mm rms) under the first 250 m: with irregularity.lateral the wheelsets follow the
# alignment and the tread contact band of a trailing wheel widens; without it only the
# vertical model sees the record and the band is that of smooth rails
base=(--quiet --set dynamics.run_length=250 --set campaign.rail_steps=1 --set campaign.wheel_steps=1
      --set dynamics.y_range=10 --set output.plots=false --set campaign.operation=one_way)
record=(--set irregularity.measured="$PWD/tests/fixtures/irregularity/record.csv"
        --set irregularity.chainage_start=1030)
for l in true false; do
    "$rw" "${base[@]}" "${record[@]}" --set irregularity.lateral=$l --out "$tmp/irr_$l" config/florence_tram.yaml \
        >"$tmp/irr_$l.log" 2>&1 || { fail "irregularity run lateral=$l"; cat "$tmp/irr_$l.log"; }
done
"$rw" "${base[@]}" --out "$tmp/irr_none" config/florence_tram.yaml >"$tmp/irr_none.log" 2>&1 ||
    { fail "smooth run"; cat "$tmp/irr_none.log"; }
python3 - "$tmp" <<'PY' || fails=$((fails + 1))
import math, sys
def band(run, col=3):  # pair2_left: spread of the contact on the tread (|y| < 20 mm)
    rows = [l.split(",") for l in open(f"{sys.argv[1]}/{run}/steps/r01_w01/contact_points.csv") if l[0] in "-0123456789"]
    sel = [(float(r[0]), float(r[col])) for r in rows if abs(float(r[0])) < 20]
    w = sum(x for _, x in sel)
    m = sum(y * x for y, x in sel) / w
    return math.sqrt(sum(x * (y - m) ** 2 for y, x in sel) / w)
on, off, none = band("irr_true"), band("irr_false"), band("irr_none")
print(f"tread contact band sd: alignment on {on:.3f} mm, vertical only {off:.3f} mm, smooth {none:.3f} mm")
assert on > off + 0.1, (on, off)
assert abs(off - none) < 0.05, (off, none)
PY
# campaign.step_scaling fixed_mileage: the steps end at fixed mileages whatever they wear,
# and the wear removed in a step is the run's wear per km times the step's km (a step of
# 60 km removes exactly twice the depth of one of 30 km, bin by bin, on every wheel)
fixed=(--quiet --set campaign.step_scaling=fixed_mileage)
for k in 30 60; do
    "$rw" "${fixed[@]}" --set campaign.wheel_step_km=$k --set campaign.wheel_steps=1 --out "$tmp/fixed$k" \
        config/ci/diagnose_base.yaml >"$tmp/fixed$k.log" 2>&1 || { fail "fixed_mileage $k km"; cat "$tmp/fixed$k.log"; }
done
"$rw" "${fixed[@]}" --set campaign.wheel_step_km=30 --set campaign.wheel_steps=3 --out "$tmp/fixed3" \
    config/ci/diagnose_base.yaml >"$tmp/fixed3.log" 2>&1 || { fail "fixed_mileage 3 steps"; cat "$tmp/fixed3.log"; }
python3 - "$tmp" <<'PY' || fails=$((fails + 1))
import csv, json, sys
t = sys.argv[1]
km = [s["mileage_km"] for s in json.load(open(t + "/fixed3/summary.json"))["steps"]]
assert km == [30, 60, 90], km
def wear(run):
    return list(csv.DictReader(l for l in open(f"{t}/{run}/steps/r01_w01/wear.csv") if not l.startswith("#")))
a, b = wear("fixed30"), wear("fixed60")
cols = [c for c in a[0] if c.startswith("wear_")]
assert len(cols) == 12, cols
worst = max(abs(float(y[c]) - 2 * float(x[c])) for c in cols for x, y in zip(a, b))
deep = max(float(x[c]) for c in cols for x in a)
print(f"fixed_mileage: steps at {km} km; 60 km against twice 30 km: worst {worst:.2e} mm of {deep:.3f} mm")
assert deep > 0.05 and worst < 1e-5, (deep, worst)
PY
[ $fails -eq 0 ] && echo "campaign: all checks passed"
exit $fails
