#!/usr/bin/env bash
# Two-way running (campaign.operation shuttle) on a line that is its own return trip
# (config/ci/diagnose_line.yaml is symmetric about its middle; braking set equal to
# acceleration) with the fore-aft symmetric Sirio tram: the return trip is the way out
# with the wheels at mirrored places, so
#  - the wheel of pair k and the wheel of pair 7 - k (same side) wear alike,
#  - each wheel's worn area is the mean of the one-way areas of pairs k and 7 - k,
#  - the mean over the wheels, hence the mileage of a wheel_mean step, is the one-way one.
# And the options shuttle cannot run with are input errors.
# shellcheck source=../support/integration_common.sh
. "$(dirname "$0")/../support/integration_common.sh"
args=(--quiet --threads 1 --set line.speed.deceleration=1.2 --set campaign.wheel_steps=1
      --set campaign.step_scaling=wheel_mean)
"$rw" "${args[@]}" --out "$tmp/one" config/ci/diagnose_base.yaml >"$tmp/one.log" 2>&1 || { fail "one-way run"; cat "$tmp/one.log"; }
"$rw" "${args[@]}" --set campaign.operation=shuttle --out "$tmp/sh" config/ci/diagnose_base.yaml \
    >"$tmp/sh.log" 2>&1 || { fail "shuttle run"; cat "$tmp/sh.log"; }
python3 - "$tmp/one" "$tmp/sh" <<'PY' || fails=$((fails + 1))
import csv, json, sys
def areas(d):
    rows = list(csv.reader(l for l in open(d + "/steps/r01_w01/wear.csv") if not l.startswith("#")))
    h, data = rows[0], [[float(x) for x in r] for r in rows[1:]]
    ds = data[1][0] - data[0][0]
    return {c[5:-3]: sum(r[i] for r in data) * ds for i, c in enumerate(h) if c.startswith("wear_")}
def name(k, side):
    return ("leading" if k == 1 else f"pair{k}") + "_" + side
one, sh = areas(sys.argv[1]), areas(sys.argv[2])
km1 = json.load(open(sys.argv[1] + "/summary.json"))["steps"][0]["km_step"]
km2 = json.load(open(sys.argv[2] + "/summary.json"))["steps"][0]["km_step"]
print(f"km of the step: one way {km1:.6f}, shuttle {km2:.6f}")
ok = abs(km2 / km1 - 1) < 1e-3
for side in ("left", "right"):
    for k in range(1, 7):
        a, b = name(k, side), name(7 - k, side)
        want = 0.5 * (one[a] + one[b])
        print(f"{a:14s} one way {one[a]:8.4f}  shuttle {sh[a]:8.4f}  mean of {a} and {b} {want:8.4f} mm^2")
        ok &= abs(sh[a] / want - 1) < 1e-3 and abs(sh[a] / sh[b] - 1) < 1e-3
# the leading wheels lead only half of the time
ok &= sh["leading_left"] < 0.75 * one["leading_left"]
sys.exit(0 if ok else 1)
PY
# wear sub-steps with two-way running: each trip keeps its own record for the replays;
# the first part is the step's dynamics run, so it ends at half the one-part step's km;
# the wheels of pairs k and 7 - k wear alike within 10 % (measured <= 6 %, the replays
# amplify 1e-5 differences of the profiles, docs/dynamics.md; a trip replaying the other
# trip's record gives 20 - 37 %)
"$rw" "${args[@]}" --set campaign.operation=shuttle --set campaign.wear_substeps=2 --out "$tmp/sub" \
    config/ci/diagnose_base.yaml >"$tmp/sub.log" 2>&1 || { fail "shuttle with wear sub-steps"; cat "$tmp/sub.log"; }
python3 - "$tmp/sh" "$tmp/sub" <<'PY' || fails=$((fails + 1))
import csv, json, sys
km = json.load(open(sys.argv[1] + "/summary.json"))["steps"][0]["km_step"]
rows = [r for r in csv.reader(l for l in open(sys.argv[2] + "/steps/r01_w01/substeps.csv") if not l.startswith("#"))]
parts = [float(r[1]) for r in rows[1:]]
print(f"shuttle, 2 wear sub-steps: parts end at {parts} km; one-part step {km:.6f} km")
ok = len(parts) == 2 and abs(parts[0] / (0.5 * km) - 1) < 1e-6 and parts[1] > parts[0]
rows = list(csv.reader(l for l in open(sys.argv[2] + "/steps/r01_w01/wear.csv") if not l.startswith("#")))
h, data = rows[0], [[float(x) for x in r] for r in rows[1:]]
area = {c[5:-3]: sum(r[i] for r in data) for i, c in enumerate(h) if c.startswith("wear_")}
name = lambda k, side: ("leading" if k == 1 else f"pair{k}") + "_" + side
worst = max(abs(area[name(k, s)] / area[name(7 - k, s)] - 1) for s in ("left", "right") for k in range(1, 4))
print(f"shuttle, 2 wear sub-steps: pairs k and 7 - k differ by at most {100 * worst:.1f} %")
sys.exit(0 if ok and worst < 0.10 else 1)
PY
# shuttle with options it cannot run with: input errors naming the key
for bad in "thermal.enabled=true"; do
    "$rw" --quiet --set campaign.operation=shuttle --set "$bad" --out "$tmp/bad" config/ci/diagnose_base.yaml \
        >"$tmp/bad.log" 2>&1
    rc=$?
    [ $rc -eq 2 ] || fail "shuttle with $bad: exit $rc, expected 2"
    grep -q "campaign.operation" "$tmp/bad.log" || { fail "shuttle with $bad: message"; cat "$tmp/bad.log"; }
done
[ $fails -eq 0 ] && echo "shuttle: all checks passed"
exit $fails
