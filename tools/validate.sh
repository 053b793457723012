#!/usr/bin/env bash
# Rerun every validation case and regenerate docs/validation.md.
# Usage: tools/validate.sh [case ...]   (default: every case listed below that exists)
#
# Each case runs its config file as it stands (out/validation/<case>/) and then the
# variants its comparison needs (out/validation/<case>__<variant>/): the same file with
# a few --set overrides, named and explained in docs/validation.md.  The document is
# written from every out/validation/*/summary.json present, so rerunning one case
# keeps the sections of the others.  Threads: RW_VALIDATE_THREADS (default: railwear's);
# RW_RAILWEAR: the binary (default ./railwear).
set -eu
cd "$(dirname "$0")/.."
rw=${RW_RAILWEAR:-./railwear}
[ -x "$rw" ] || make railwear
jobs=()
[ -n "${RW_VALIDATE_THREADS:-}" ] && jobs=(-j "$RW_VALIDATE_THREADS")
cases=("$@")
if [ ${#cases[@]} -eq 0 ]; then
    cases=(florence_tram erri_tread_brake crh2_wuhan_guangzhou metro_temperature vietnam_hsr)
fi
root=out/validation
mkdir -p "$root"

# run NAME CONFIG [--set ...]: one railwear run into $root/NAME, timed
run() {
    local name=$1 cfg=$2
    shift 2
    echo "validate: $name ($cfg $*)"
    local start
    start=$(date +%s)
    rm -rf "${root:?}/$name"
    "$rw" --quiet "${jobs[@]}" --out "$root/$name" "$@" "$cfg"
    echo "validate: $name done in $(( $(date +%s) - start )) s"
}

# figures of a run next to the document
figures() {
    local name=$1
    mkdir -p "docs/validation/$name"
    for f in refdims wheel_profiles wheel_wear wheel_crack rail_profiles rail_wear contact_points; do
        [ -f "$root/$name/plots/$f.png" ] && cp "$root/$name/plots/$f.png" "docs/validation/$name/"
    done
    return 0
}

# a short run whose only product is the critical speed of its first step's profiles
crit() {
    local name=$1 cfg=$2
    shift 2
    run "$name" "$cfg" --set dynamics.run_length=100 --set campaign.rail_steps=1 --set campaign.wheel_steps=1 \
        --set output.plots=false --set output.profiles_csv=false --set indices.nonlinear=true "$@"
}

variants_erri_tread_brake() {
    local c=erri_tread_brake cfg=config/erri_tread_brake.yaml
    # 001 §5: disc braking = the same wagon without tread heating
    local quick=(--set output.plots=false --set indices.nonlinear=false)
    run "${c}__disc" "$cfg" --set thermal.enabled=false "${quick[@]}"
    # 001 §3.3's own premise for the rail force of a braked wheel, f = mu N
    run "${c}__adhesion" "$cfg" --set thermal.brake_force=adhesion "${quick[@]}"
    # tread temperature of the leading wheel over the line with 001's terminal stop
    make -s build/bench/bench_thermal
    for m in line adhesion paper001; do
        build/bench/bench_thermal --mode "$m" > "$root/${c}__thermal_$m.txt"
    done
    # 001's own assumptions (brake_force paper001), one term switched at a time
    # (docs/notes/erri_tread_brake.md): NAME then the bench switches
    local terms=("beta1 --beta 1" "betablock --beta 0.753647" "noconv --alpha-v 0" "nochill --h-wr 0"
                 "mu04 --mu0 0.4 --A0 1" "mu055 --A0 1" "nostop --no-stop" "decel06 --decel 0.6"
                 "decel10 --decel 1.0")
    local t
    for t in "${terms[@]}"; do
        # shellcheck disable=SC2086
        build/bench/bench_thermal --mode paper001 ${t#* } > "$root/${c}__thermal_paper001_${t%% *}.txt"
    done

    # new-wheel critical speed against the anti-yaw damping (an assumption of the vehicle file),
    # by the continuation of the case file; a scan from 50 to 400 kN s/m, 139/140 where the
    # perturbation search jumped, 275-300 in steps of 3 where the fold of the large cycle rises
    # steeply and the fold of a smaller cycle takes over
    for cx in 50 100 135 140 200 250 275 278 281 284 287 290 300 350 400; do
        local plots=()
        case $cx in 135 | 250 | 300) plots=(--set output.plots=true) ;; esac
        crit "${c}__cx$cx" "$cfg" --set "vehicle.elements[3].cx=${cx}e3" --set "vehicle.elements[7].cx=${cx}e3" \
            "${plots[@]}"
    done
    # the bifurcation diagrams of the new wheel next to the document
    cp "$root/${c}__cx135/plots/bifurcation_r01_w01.png" "docs/validation/$c/bifurcation_new_cx135.png"
    cp "$root/${c}__cx250/plots/bifurcation_r01_w01.png" "docs/validation/$c/bifurcation_new_cx250.png"
    cp "$root/${c}__cx300/plots/bifurcation_r01_w01.png" "docs/validation/$c/bifurcation_new_cx300.png"
    # the same two speeds by 001's perturbation method, for the comparison
    for cx in 139 140; do
        crit "${c}__pert_cx$cx" "$cfg" --set indices.critical_speed_method=perturbation \
            --set "vehicle.elements[3].cx=${cx}e3" --set "vehicle.elements[7].cx=${cx}e3"
    done
    # sensitivity of the new-wheel critical speed to the parameters 001 does not give: 0.5x and 2x
    # (docs/notes/erri_tread_brake.md); elements: 0,1,4,5 primary, 2,6 secondary, 3,7 anti-yaw
    # (a coarser continuation: from 540 km/h in 36 km/h steps, the bisection to 1.8 km/h as
    # before; sens_base is the assumed vehicle with the same settings)
    sens() {
        local name=$1 key=$2 val=$3
        shift 3
        local a=(--set indices.v_max=540 --set indices.continuation_step=36)
        for e in "$@"; do a+=(--set "vehicle.elements[$e].$key=$val"); done
        crit "${c}__sens_$name" "$cfg" "${a[@]}"
    }
    sens base cx 250e3 3 7
    # (the anti-yaw damping itself is the cx scan above: 125 and 500 kN s/m bracket by 100/140, 400)
    sens ky2_x0.5 ky 0.08e6 2 6
    sens ky2_x2 ky 0.32e6 2 6
    sens cy2_x0.5 cy 16e3 2 6
    sens cy2_x2 cy 64e3 2 6
    sens cx1_x0.5 cx 7.5e3 0 1 4 5
    sens cx1_x2 cx 30e3 0 1 4 5
    sens y1_x0.5 y 0.5 0 1 4 5
    sens y1_x2 y 2.0 0 1 4 5
    sens yaw_arm_x0.5 y 0.625 3 7
    sens yaw_arm_x2 y 2.5 3 7
    # critical speed of the worn leading-left profile (on all wheels) at 135 kN s/m (the trend
    # of 001 Fig. 19 at a second damping; the case itself gives it at 250 kN s/m)
    for w in 05 10; do
        local prof="$root/$c/steps/r01_w$w/wheel_leading_left.txt"
        [ -f "$prof" ] || continue
        crit "${c}__worn_w$w" "$cfg" --set "wheel.profile=$PWD/$prof" \
            --set "vehicle.elements[3].cx=135e3" --set "vehicle.elements[7].cx=135e3"
    done
}

variants_metro_temperature() {
    local c=metro_temperature cfg=config/metro_temperature.yaml
    local one="--set campaign.rail_steps=1 --set output.plots=false"
    # f(T) scales the wear rate uniformly, so the profiles of these variants evolve as in the
    # case itself and only their km differ: three wheel steps show it at a third of the cost
    local three="--set campaign.wheel_steps=3"
    # the six months mapped on the wheel steps instead of the (never reached) mileages
    # shellcheck disable=SC2086
    run "${c}__by_step" "$cfg" $one $three --set temperature_schedule.by=step \
        "--set" "temperature_schedule.at=[1,2,3,4,5,6]" \
        "--set" "temperature_schedule.temperature=[23.5,19.0,13.5,7.5,3.0,2.5]"
    # constant 20 degC, the reference temperature of 000's f(T)
    # shellcheck disable=SC2086
    run "${c}__20C" "$cfg" $one $three "--set" "temperature_schedule.at=[]" "--set" "temperature_schedule.temperature=[]" \
        --set damage.ambient_temperature=20
    # one wheel step at other temperatures and hardness ratios (f(T), f(Hr) of 000)
    local t hr
    for t in 0 40; do
        # shellcheck disable=SC2086
        run "${c}__T$t" "$cfg" $one --set campaign.wheel_steps=1 "--set" "temperature_schedule.at=[]" \
            "--set" "temperature_schedule.temperature=[]" --set damage.ambient_temperature=$t
    done
    for hr in 1.0 1.2; do
        # shellcheck disable=SC2086
        run "${c}__Hr$hr" "$cfg" $one --set campaign.wheel_steps=1 "--set" "temperature_schedule.at=[]" \
            "--set" "temperature_schedule.temperature=[]" --set damage.ambient_temperature=20 \
            --set damage.hardness_ratio=$hr
    done
    # shellcheck disable=SC2086
    run "${c}__Hr0.93" "$cfg" $one --set campaign.wheel_steps=1 "--set" "temperature_schedule.at=[]" \
        "--set" "temperature_schedule.temperature=[]" --set damage.ambient_temperature=20
}

variants_vietnam_hsr() {
    local c=vietnam_hsr cfg=config/vietnam_hsr.yaml
    # the primary stiffness as 003 prints it (6.17e5 N/m), for the record of the fix
    local args=()
    for e in 0 1 4 5; do
        args+=(--set "vehicle.elements[$e].kx=0.617e6" --set "vehicle.elements[$e].ky=0.617e6")
    done
    crit "${c}__printed_kxy" "$cfg" "${args[@]}"
}

for c in "${cases[@]}"; do
    cfg="config/$c.yaml"
    [ -f "$cfg" ] || { echo "validate: $cfg not present, skipped"; continue; }
    run "$c" "$cfg"
    figures "$c"
    if declare -F "variants_$c" > /dev/null; then
        "variants_$c"
    fi
done
# the wear-rate budget of the cases with measured mileages (docs/validation/budget.md)
RW_RAILWEAR=$rw tools/budget.sh
python3 tools/validation_report.py "$root" docs/validation.md
echo "validate: wrote docs/validation.md"
