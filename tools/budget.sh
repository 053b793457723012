#!/usr/bin/env bash
# Wear-rate budget (docs/validation/budget.md): for the Florence, metro and CRH2 cases,
# the mileage of the first wheel step of the case with the model's causes of a
# too-fast wear rate switched on one at a time and all together, against the
# uncorrected model:
#   base        one_way running, D_step on the deepest wheel, no contact lead in the
#               lateral creepage, the elastic Hertz pressure, CRH2's running resistance
#               of the whole car on its own four axles (the model before the fixes)
#   resistance  the train's running resistance over the train's motored axles (CRH2)
#   lead        the contact lead of a yawed wheel in the lateral creepage
#   cut         the Hertz pressure cut at the hardness of the softer body (HZ-P)
#   shuttle     two-way running (tram and metro)
#   mean        D_step on the wear averaged over the wheels (002 eq. 26)
#   all         the case file as it stands
#   all_sigma3  the case with 3 mm profile smoothing instead of 1 mm (the sensitivity of
#               the step to the concentration of the Hertz patch on one flank point)
# and, for the tram and the metro, where their wear comes from (inputs, not fixes; the
# case file with):
#   all_rN      every curve of the line below N m laid at N m (tram 50 and 100 m, metro
#               300 and 600 m)
#   all_nolead  no contact lead (tram)
#   all_rN_nolead    both, N the larger floor (tram)
#   all_straight     every curve at 5000 m (the stops' traction and braking remain)
# A case given alone replaces its own section of budget.md and keeps the others.
# The mileage to D_step scales as 1 / wear rate: factor = km(variant) / km(base).
# CRH2 runs every variant with 002's D_step of 0.1 mm (the case file steps 0.025 mm).
# Usage: tools/budget.sh [case ...]; RW_RAILWEAR: the binary (default ./railwear).
set -eu
cd "$(dirname "$0")/.."
rw=${RW_RAILWEAR:-./railwear}
[ -x "$rw" ] || make railwear
root=out/budget
mkdir -p "$root" docs/validation
cases=("$@")
[ ${#cases[@]} -eq 0 ] && cases=(florence_tram metro_temperature crh2_wuhan_guangzhou)
one=(--quiet --set campaign.rail_steps=1 --set campaign.wheel_steps=1 --set output.plots=false
     --set output.profiles_csv=false --set indices.enabled=false)
old=(--set campaign.operation=one_way --set campaign.step_scaling=deepest_wheel --set dynamics.contact_lead=false
     --set damage.pressure_cut=none)
# CRH2's resistance as it was: the car's 2500 + 40 V + 8 V^2 N on its own 4 motored axles
car=(--set vehicle.train.vehicles=1 --set vehicle.train.motored_axles=4 --set vehicle.train.resistance_a=2500
     --set vehicle.train.resistance_b=40 --set vehicle.train.resistance_c=8)
# --set overrides that lay every curve of the case's line below $2 m at $2 m
floor_curves() {
    python3 - "$1" "$2" <<'PY'
import os, re, sys
cfg, floor = sys.argv[1], float(sys.argv[2])
line = re.search(r"^line:\s*(\S+)", open(cfg).read(), re.M).group(1)
text = open(os.path.join(os.path.dirname(cfg), line)).read().split("\nsections:\n", 1)[1]
i = -1
for row in text.split("\n"):
    if not row.startswith("  - "):
        if row and not row.startswith(" ") and not row.startswith("#"):
            break
        continue
    i += 1
    m = re.search(r"type:\s*curve\b.*radius:\s*([0-9.]+)", row)
    if m and float(m.group(1)) < floor:
        print(f"--set line.sections[{i}].radius={floor:g}")
PY
}
run() {
    local name=$1 cfg=$2
    shift 2
    echo "budget: $name"
    rm -rf "${root:?}/$name"
    "$rw" "${one[@]}" "${cfg_step[@]}" --out "$root/$name" "$@" "$cfg"
}
for c in "${cases[@]}"; do
    cfg=config/$c.yaml
    res=()
    cfg_step=()
    [ "$c" = crh2_wuhan_guangzhou ] && res=("${car[@]}") && cfg_step=(--set campaign.wheel_step_depth=0.1)
    run "${c}__base" "$cfg" "${old[@]}" "${res[@]}"
    [ "$c" = crh2_wuhan_guangzhou ] && run "${c}__resistance" "$cfg" "${old[@]}"
    run "${c}__lead" "$cfg" "${old[@]}" "${res[@]}" --set dynamics.contact_lead=true
    run "${c}__cut" "$cfg" "${old[@]}" "${res[@]}" --set damage.pressure_cut=hardness
    [ "$c" != crh2_wuhan_guangzhou ] && run "${c}__shuttle" "$cfg" "${old[@]}" --set campaign.operation=shuttle
    run "${c}__mean" "$cfg" "${old[@]}" "${res[@]}" --set campaign.step_scaling=wheel_mean
    run "${c}__all" "$cfg"
    run "${c}__all_sigma3" "$cfg" --set update.sigma=3
    floors=()
    [ "$c" = florence_tram ] && floors=(50 100)
    [ "$c" = metro_temperature ] && floors=(300 600)
    if [ ${#floors[@]} -gt 0 ]; then
        for f in "${floors[@]}"; do
            mapfile -t rf < <(floor_curves "$cfg" "$f" | tr ' ' '\n')
            run "${c}__all_r$f" "$cfg" "${rf[@]}"
        done
        if [ "$c" = florence_tram ]; then
            run "${c}__all_nolead" "$cfg" --set dynamics.contact_lead=false
            run "${c}__all_r${f}_nolead" "$cfg" "${rf[@]}" --set dynamics.contact_lead=false
        fi
        mapfile -t r5000 < <(floor_curves "$cfg" 5000 | tr ' ' '\n')
        run "${c}__all_straight" "$cfg" "${r5000[@]}"
    fi
done
python3 - "$root" "${cases[@]}" <<'PY'
import json, os, re, sys
root, cases = sys.argv[1], sys.argv[2:]
what = {"resistance": "train running resistance over the train's motored axles",
        "lead": "contact lead in the lateral creepage",
        "cut": "Hertz pressure cut at the hardness (HZ-P)", "shuttle": "two-way running",
        "mean": "D_step on the mean over the wheels (002 eq. 26)", "all": "all of them (the case file)",
        "all_sigma3": "all, profile smoothing 3 mm instead of 1 mm"}
def input_label(v):
    m = re.fullmatch(r"all_r(\d+)(_nolead)?", v)
    if m:
        f = m.group(1)
        return (f"curves below {f} m at {f} m, without the contact lead" if m.group(2)
                else f"every curve below {f} m laid at {f} m")
    return {"all_nolead": "without the contact lead",
            "all_straight": "every curve at 5000 m (the stops' traction and braking remain)"}.get(v)
path = "docs/validation/budget.md"
kept = {}
if os.path.exists(path):
    for sec in open(path).read().split("\n## ")[1:]:
        kept[sec.split("\n", 1)[0].strip()] = "## " + sec.rstrip("\n")
out = ["# Wear-rate budget", "",
       "Generated by `tools/budget.sh`: the mileage of the first wheel step (km until D_step is removed) "
       "with each cause switched on alone and all together, against the uncorrected model (one-way "
       "running, D_step on the deepest wheel, no contact lead, the elastic Hertz pressure, CRH2 "
       "resistance of the car on its own axles).  Factor = km / km of the base: above 1 the wear is "
       "slower (closer to the field).  CRH2 runs every variant with 002's D_step of 0.1 mm.", ""]
done = {}
for c in cases:
    def km(v):
        p = os.path.join(root, f"{c}__{v}", "summary.json")
        if not os.path.exists(p):
            return None
        return json.load(open(p))["steps"][0]["km_step"]
    base = km("base")
    if not base:
        continue
    sec = [f"## {c}", "", "| variant | first wheel step km | factor on the wear rate |", "|---|---|---|",
           f"| base (uncorrected) | {base:.1f} | 1 |"]
    for v in ("resistance", "lead", "cut", "shuttle", "mean", "all", "all_sigma3"):
        k = km(v)
        if k is not None:
            sec.append(f"| {what[v]} | {k:.1f} | {k / base:.2f} |")
    variants = sorted((v for v in (os.path.basename(p).split("__", 1)[1] for p in
                       (os.path.join(root, d) for d in os.listdir(root) if d.startswith(c + "__")))
                       if input_label(v)), key=lambda v: (v == "all_straight", "nolead" in v,
                                                          int(re.sub(r"\D", "", v) or 0)))
    if variants and km("all"):
        allk = km("all")
        sec += ["", "Where the wear of the case file comes from (inputs, not fixes): the first wheel step "
                "of the case file with its line's curves or its creepage changed; factor = km / km of the "
                "case file.", "", "| the case file with | first wheel step km | factor |", "|---|---|---|"]
        for v in variants:
            k = km(v)
            if k is not None:
                sec.append(f"| {input_label(v)} | {k:.1f} | {k / allk:.2f} |")
    done[c] = "\n".join(sec)
order = list(kept) + [c for c in done if c not in kept]
for c in order:
    out += [done.get(c, kept.get(c)), ""]
open(path, "w").write("\n".join(out) + "\n")
print("\n".join(out))
PY
