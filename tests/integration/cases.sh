#!/usr/bin/env bash
# CI-sized runs of the four non-Florence validation cases (docs/validation.md): the real
# case files on the first few hundred metres to kilometres of their lines (the stretch that
# holds what the case is about: a station start and a curve, a braking, a curve at speed),
# one wheel step each, checked against physics and the papers' numbers, not against the
# program's own earlier output:
#   every case  no NaN in summary.json, the first step removes exactly D_step at the deepest
#               point, reference dimensions of the S1002 / LMA wheels in their physical ranges
#   metro 000   0 degC vs 20 degC and Hr 1.2 vs 0.93 scale the km per step by 000's f(T) and
#               f(Hr) worked by hand from 000 Table 3 (the factors are uniform over the patch)
#   ERRI 001    tread braking with the energy-consistent brake force wears like disc braking
#               (tread below 100 degC: E unchanged), 001's f = mu N premise wears more (hot,
#               softer steel slips more); the tread temperature rise of a stop lies between
#               0.2 and 1 times the loss-free closed form for a linearly falling flux
#   CRH2 002    wear on the tread, worn band inside 002's measured -20 ... +25 mm (+-5 mm)
#   Vietnam 003 the vehicle is stable at 350 km/h (linear critical speed > 385 km/h: guards
#               the primary-stiffness reading of data/vehicles/erri_hsr.yaml), the outer wheel's
#               deepest wear on the tread within 15 mm of the nominal rolling circle (003: "the
#               nominal contact region", taken as +-15 mm)
# About 1 min on the 2-core machine.
set -u
cd "$(dirname "$0")/../.."
rw=${RW_RAILWEAR:-./railwear}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL $*"; fails=$((fails + 1)); }
# D_step on the deepest wheel, so that the first step removes exactly D_step there (the
# case files' wheel_mean spreads it over the wheels: tests/integration/shuttle.sh)
one=(--quiet -j 1 --set campaign.rail_steps=1 --set campaign.wheel_steps=1 --set output.plots=false
     --set output.profiles_csv=false --set campaign.step_scaling=deepest_wheel)
noschedule=(--set "temperature_schedule.at=[]" --set "temperature_schedule.temperature=[]")

run() { # NAME CONFIG ARGS...
    local name=$1 cfg=$2
    shift 2
    local t0=$SECONDS
    if ! "$rw" "${one[@]}" "$@" --out "$tmp/$name" "$cfg" >"$tmp/$name.log" 2>&1; then
        fail "run $name"
        tail -5 "$tmp/$name.log"
        return 1
    fi
    echo "ran $name in $((SECONDS - t0)) s"
}

# metro (000): the first station interval (start, R 300 m curve, stop), 711 m
m=(--set dynamics.run_length=711 "${noschedule[@]}")
run metro_20 config/metro_temperature.yaml "${m[@]}" --set damage.ambient_temperature=20
run metro_0 config/metro_temperature.yaml "${m[@]}" --set damage.ambient_temperature=0
run metro_hr12 config/metro_temperature.yaml "${m[@]}" --set damage.ambient_temperature=20 \
    --set damage.hardness_ratio=1.2
# ERRI (001): the first 1.7 km, with the braking before the first speed limit (0.3 m/s^2
# from 81 to 74 km/h) and the start of the R 1000 m curve
e=(--set dynamics.run_length=1700 --set indices.nonlinear=false)
run erri_tread config/erri_tread_brake.yaml "${e[@]}"
run erri_disc config/erri_tread_brake.yaml "${e[@]}" --set thermal.enabled=false
run erri_adh config/erri_tread_brake.yaml "${e[@]}" --set thermal.brake_force=adhesion
# CRH2 (002): to the end of the first curve (R 2500 m at 200 km/h), 4.6 km
run crh2 config/crh2_wuhan_guangzhou.yaml --set dynamics.run_length=4600
# Vietnam (003): the straight, the clothoid and 600 m of the R 5000 m curve at 350 km/h
run vietnam config/vietnam_hsr.yaml --set dynamics.run_length=3300 --set indices.nonlinear=false

python3 - "$tmp" <<'PY' || fails=$((fails + 1))
import json, math, os, sys
d = sys.argv[1]
bad = []

def check(cond, msg):
    print(("ok   " if cond else "FAIL ") + msg)
    if not cond:
        bad.append(msg)

def load(name):
    p = os.path.join(d, name, "summary.json")
    if not os.path.exists(p):
        check(False, f"{name}: summary.json missing")
        return None
    def nan(x):
        raise ValueError(f"{name}: {x} in summary.json")
    return json.load(open(p), parse_constant=nan)

def finite_numbers(o, path=""):
    if isinstance(o, dict):
        for k, v in o.items():
            yield from finite_numbers(v, path + "." + k)
    elif isinstance(o, list):
        for i, v in enumerate(o):
            yield from finite_numbers(v, f"{path}[{i}]")
    elif isinstance(o, float):
        yield path, math.isfinite(o)

def wear_rows(name):
    p = os.path.join(d, name, "steps", "r01_w01", "wear.csv")
    lines = [l for l in open(p) if not l.startswith("#")]
    head = lines[0].strip().split(",")
    return [dict(zip(head, map(float, l.strip().split(",")))) for l in lines[1:] if l.strip()]

runs = {}
D = {"metro": 0.4, "erri": 0.1, "crh2": 0.025, "vietnam": 0.1}
for name in ("metro_20", "metro_0", "metro_hr12", "erri_tread", "erri_disc", "erri_adh", "crh2", "vietnam"):
    try:
        s = load(name)
    except ValueError as e:
        check(False, str(e))
        continue
    if s is None:
        continue
    runs[name] = s
    st = s["steps"][0]
    nonfinite = [p for p, ok in finite_numbers(s) if not ok]
    check(not nonfinite, f"{name}: all numbers finite {nonfinite[:3]}")
    dstep = D[name.split("_")[0]]
    # 002 eq. 28 / 004 eq. 15: the step's km are chosen so that the deepest wear is D_step
    check(abs(st["max_wear_mm"] - dstep) < 0.005 * dstep,
          f"{name}: deepest wear of the step {st['max_wear_mm']:.5f} mm = D_step {dstep} mm")
    check(st["mileage_km"] > 0, f"{name}: {st['mileage_km']:.1f} km to D_step")
    # reference dimensions (EN 15313 quantities): new S1002 Sh 28, Sd 32.5, qR 10.8; LMA close;
    # one step of <= 0.4 mm moves none of them by more than 1 mm
    for w, v in st["wheels"].items():
        n = s["new_wheel"]
        ok = 26 <= v["Sh"] <= 36 and 20 <= v["Sd"] <= 35 and 6.5 <= v["qR"] <= 13 and \
            all(abs(v[k] - n[k]) <= 1.0 for k in ("Sh", "Sd", "qR"))
        if not ok:
            check(False, f"{name} {w}: Sh {v['Sh']:.2f} Sd {v['Sd']:.2f} qR {v['qR']:.2f} out of range")
            break
    else:
        check(True, f"{name}: Sh, Sd, qR of every wheel in range and within 1 mm of new")

# 000 Table 3, wheel: f(Hr) = a (1 - b exp(-c Hr)); f(T) = 1 + m(Hr) (T - 20) / (f(Hr) K1_0),
# m = 0.4671 Hr - 0.5302 (Hr < 1.2); Hr = 280 / 301 (R260Mn / B6T)
def f_hr(hr):
    return 4.6185 * (1 - 3.5597 * math.exp(-1.6554 * hr))

def f_t(hr, T):
    m = 0.4671 * hr - 0.5302 if hr < 1.2 else 0.0303
    return 1 + m * (T - 20) / (f_hr(hr) * 5.1135)

hr0 = 280 / 301
if all(k in runs for k in ("metro_20", "metro_0", "metro_hr12")):
    k20 = runs["metro_20"]["steps"][0]["km_step"]
    k0 = runs["metro_0"]["steps"][0]["km_step"]
    k12 = runs["metro_hr12"]["steps"][0]["km_step"]
    hand = f_t(hr0, 20) / f_t(hr0, 0)
    check(k0 < k20, f"metro: colder wears faster at Hr 0.93 (000 f(T), m < 0): {k0:.2f} < {k20:.2f} km")
    check(abs(k0 / k20 / hand - 1) < 0.01, f"metro: km(0 C) / km(20 C) = {k0 / k20:.4f}, 000 f(T) {hand:.4f} (1 %)")
    hand = f_hr(hr0) / f_hr(1.2)
    check(abs(k12 / k20 / hand - 1) < 0.01, f"metro: km(Hr 1.2) / km(Hr 0.93) = {k12 / k20:.4f}, "
          f"000 f(Hr) {hand:.4f} (1 %)")

if all(k in runs for k in ("erri_tread", "erri_disc", "erri_adh")):
    kt, kd, ka = (runs[k]["steps"][0]["km_step"] for k in ("erri_tread", "erri_disc", "erri_adh"))
    # below 100 degC E is unchanged (EN 1993-1-2) and nu rises by < 0.003: within 1 %, never less wear
    check(0.99 * kd <= kt <= kd * (1 + 1e-6), f"erri: tread (speed-profile force) {kt:.3f} km vs disc {kd:.3f} km")
    check(ka < kt, f"erri: 001's f = mu N heats the tread and wears more: {ka:.3f} < {kt:.3f} km")

if "crh2" in runs:
    s = runs["crh2"]
    rows = wear_rows("crh2")
    w = max(s["steps"][0]["wheels"], key=lambda k: s["steps"][0]["wheels"][k]["max_wear_mm"])
    key = "wear_" + w + "_mm"
    m = max(r[key] for r in rows)
    ys = [r["y_mm"] for r in rows if r[key] > 0.1 * m]
    check(s["steps"][0]["wheels"][w]["wear_zone"] == "tread", f"crh2: deepest wear of {w} on the tread")
    check(min(ys) >= -25 and max(ys) <= 30, f"crh2: worn band {min(ys):+.1f} ... {max(ys):+.1f} mm "
          "inside 002's -20 ... +25 mm (+-5 mm)")

if "vietnam" in runs:
    s = runs["vietnam"]
    lin = s["steps"][0]["indices"]["critical_speed_linear_kmh"]
    check(lin is not None and lin > 385, f"vietnam: linear critical speed {lin} km/h > 350 km/h + 10 %")
    rows = wear_rows("vietnam")
    key = "wear_leading_right_mm"
    pk = max(rows, key=lambda r: r[key])
    check(pk["zone"] == 0 and abs(pk["y_mm"]) <= 15, f"vietnam: outer wheel's deepest wear at y = "
          f"{pk['y_mm']:+.1f} mm on the tread (003: nominal contact region)")
sys.exit(1 if bad else 0)
PY

# tread temperature of the stop at the terminal (last 600 m, 0.3 m/s^2 from 19 m/s): the
# thermal model against the loss-free closed form for a linearly falling flux q0 (1 - t/t_s)
# on a semi-infinite body, dT_max = (4/3) (q0 / e) sqrt(t_s / (2 pi)), e = sqrt(lambda rho c),
# q0 = beta F V0 / A_w (001 eq. 1 beta, block 2 x 320 x 80 mm, band 2 pi R x 80 mm), F the
# wheel's share of (M + rotating) x 0.3 m/s^2.  Convection and rail chill only lower it: the
# model must lie in [0.2, 1.0] of the closed form (001's conductance chill takes most of it).
bench=${RW_BUILD:-build}/bench/bench_thermal
if make -s "$bench" >"$tmp/bench_make.log" 2>&1; then
    "$bench" --mode line --length 600 >"$tmp/bench.txt" 2>&1 || fail "bench_thermal"
    python3 - "$tmp/bench.txt" <<'PY' || fails=$((fails + 1))
import math, sys
peak = None
for line in open(sys.argv[1]):
    w = line.split()
    if line.strip().startswith("wheel 0: peak"):
        peak = float(w[3])
assert peak is not None, "no peak in the benchmark output"
lam, rho, c = 51.9, 7850.0, 460.0                       # 001 Table 2
kw, kb = lam / (rho * c), 5.0 / (2670.0 * 1500.0)       # composite block
R, Hb, Lb = 0.46, 0.08, 0.32
Aw, Ab = 2 * math.pi * R * Hb, 2 * Lb * Hb
beta = 1 / (1 + math.sqrt(kw / kb) * 5.0 * Ab / (lam * Aw))
M = 32000 + 2 * 2615 + 4 * 1813                         # data/vehicles/erri_wagon.yaml
J = 112 / 2                                             # one wheel's spin inertia, Iy / 2
a, L = 0.3, 600.0
V0 = math.sqrt(2 * a * L)
F = (M / 8 + J / R ** 2) * a
q0 = beta * F * V0 / Aw
ts = V0 / a
dT = 4 / 3 * q0 / math.sqrt(lam * rho * c) * math.sqrt(ts / (2 * math.pi))
rise = peak - 30.0
print(f"tread rise {rise:.1f} K, loss-free closed form {dT:.1f} K (beta {beta:.4f}, q0 {q0 / 1e3:.1f} kW/m2), "
      f"ratio {rise / dT:.3f}")
assert 0.2 * dT <= rise <= dT, "tread temperature rise outside [0.2, 1] x the closed form"
print("ok   erri: tread temperature rise of the stop in the band of the closed form")
PY
else
    fail "build of $bench"
    tail -5 "$tmp/bench_make.log"
fi

[ "$fails" -eq 0 ] && echo "cases: all checks passed" || echo "cases: $fails check group(s) failed"
exit $((fails > 0))
