#!/usr/bin/env bash
# Bad input and faults at the command line: each case must give its documented
# exit status (2 bad input, 3 numerical failure, 4 I/O failure, 143 SIGTERM), a
# message naming the file / line / key, and leave no temporary (*.tmp.*) files and
# no truncated outputs.  The catalogue is docs/reliability.md.
# Run from the repository root; RW_RAILWEAR names the binary (default ./railwear).
set -u
rw=${RW_RAILWEAR:-./railwear}
fix=tests/fixtures/badinput
fails=0
tmp=$(mktemp -d)
mnt="" immutable=""
cleanup() {
    [ -n "$mnt" ] && umount "$mnt" 2>/dev/null
    [ -n "$immutable" ] && chattr -i "$immutable" 2>/dev/null
    rm -rf "$tmp"
}
trap cleanup EXIT
short=(--quiet --set dynamics.run_length=200 --set campaign.rail_steps=1 --set campaign.wheel_steps=1
       --set output.plots=false)

check() { # check NAME EXPECTED_RC COMMAND...  (stdout+stderr in $tmp/out)
    local name=$1 want=$2; shift 2
    "$@" >"$tmp/out" 2>&1
    local rc=$?
    if [ "$rc" -ne "$want" ]; then
        echo "FAIL $name: exit $rc, expected $want"; sed 's/^/    /' "$tmp/out" | tail -20; fails=$((fails + 1)); return 1
    fi
    echo "ok   $name"
}
has() { # has NAME TEXT: the last output contains TEXT
    if ! grep -qF -- "$2" "$tmp/out"; then
        echo "FAIL $1: output lacks '$2'"; sed 's/^/    /' "$tmp/out" | tail -20; fails=$((fails + 1))
    fi
}
lacks() { # lacks NAME TEXT: the last output does not contain TEXT (e.g. nan)
    if grep -qiF -- "$2" "$tmp/out"; then
        echo "FAIL $1: output contains '$2'"; sed 's/^/    /' "$tmp/out" | tail -20; fails=$((fails + 1))
    fi
}
no_tmp() { # no_tmp NAME DIR: no temporary files anywhere below DIR
    if [ -d "$2" ] && find "$2" -name '*.tmp*' | grep -q .; then
        echo "FAIL $1: temporary files left:"; find "$2" -name '*.tmp*' | sed 's/^/    /'; fails=$((fails + 1))
    fi
}
outputs_whole() { # outputs_whole NAME DIR: every JSON parses, every CSV/text ends with a newline
    [ -d "$2" ] || return 0
    python3 - "$2" <<'PY' || { echo "FAIL $1: a truncated output"; fails=$((fails + 1)); }
import json, os, sys
bad = 0
for root, _, files in os.walk(sys.argv[1]):
    for f in files:
        p = os.path.join(root, f)
        data = open(p, "rb").read()
        if f.endswith(".json"):
            try:
                json.loads(data)
            except ValueError as e:
                print("    %s: %s" % (p, e)); bad = 1
        elif f.endswith((".csv", ".txt", ".md")) and data and not data.endswith(b"\n"):
            print("    %s: no final newline" % p); bad = 1
sys.exit(bad)
PY
}

# A copy of the shipped case with its includes made absolute, so that it can be
# edited in $tmp: case_edit NAME SED_EXPR
case_edit() {
    sed -e "s#\.\./data/#$PWD/data/#g" -e "$2" config/florence_tram.yaml >"$tmp/$1.yaml"
}

# ---------------------------------------------------------------- configuration
check "missing config" 2 "$rw" --check "$fix/no_such_case.yaml"
has "missing config" "cannot read configuration '$fix/no_such_case.yaml'"

check "empty config" 2 "$rw" --check "$fix/empty.yaml"
has "empty config" "$fix/empty.yaml"

check "binary garbage config" 2 "$rw" --check "$fix/garbage.yaml"
has "binary garbage config" "$fix/garbage.yaml"

case_edit syntax 's/^  nx: 20/  nx: [20/'
check "YAML syntax error" 2 "$rw" --check "$tmp/syntax.yaml"
has "YAML syntax error" "$tmp/syntax.yaml:"

case_edit wrongtype 's/^  wheel_steps: 5/  wheel_steps: five/'
check "wrong type" 2 "$rw" --check "$tmp/wrongtype.yaml"
has "wrong type" "campaign.wheel_steps"
line=$(grep -n 'wheel_steps: five' "$tmp/wrongtype.yaml" | cut -d: -f1)
has "wrong type" "$tmp/wrongtype.yaml:$line:"

case_edit wrongunit 's/^  wheel_step_depth: 0.4 .*/  wheel_step_depth: 0.0004 m/'
check "wrong unit" 2 "$rw" --check "$tmp/wrongunit.yaml"
has "wrong unit" "in mm"

check "out of range (--set)" 2 "$rw" --check config/florence_tram.yaml --set damage.nx=100000
has "out of range (--set)" "damage.nx"

check "NaN (--set)" 2 "$rw" --check config/florence_tram.yaml --set update.sigma=.nan
has "NaN (--set)" "update.sigma"

check "Inf (--set)" 2 "$rw" --check config/florence_tram.yaml --set campaign.wheel_step_depth=inf
has "Inf (--set)" "campaign.wheel_step_depth"

check "unknown key (--set)" 2 "$rw" --check config/florence_tram.yaml --set campaign.wheel_stepz=2
has "unknown key (--set)" "wheel_stepz"

# names handed to the dynamics are checked by --check, with the file position
printf 'segments: 1\nstepper: rk9\n' > "$tmp/dynamics.yaml"
check "unknown stepper (--check)" 2 "$rw" --check config/florence_tram.yaml --set "dynamics=$tmp/dynamics.yaml"
has "unknown stepper (--check)" "$tmp/dynamics.yaml:2:10: dynamics.stepper: unknown value 'rk9'; allowed: msbdf,"
has "unknown stepper (--check)" "did you mean 'rk4'?"
check "unknown creep law (--check)" 2 "$rw" --check config/florence_tram.yaml --set dynamics.creep_law=kalkr
has "unknown creep law (--check)" "dynamics.creep_law: unknown value 'kalkr'; allowed: linear, she, polach, fastsim"
check "misspelt creep law" 2 "$rw" --check config/florence_tram.yaml --set dynamics.creep_law=polah
has "misspelt creep law" "dynamics.creep_law: unknown value 'polah'; allowed: linear, she, polach, fastsim; did you mean 'polach'?"
check "misspelt stepper" 2 "$rw" --check config/florence_tram.yaml --set dynamics.stepper=rk45
has "misspelt stepper" "dynamics.stepper: unknown value 'rk45'; allowed: msbdf, rk4imp, rk2imp, bsimp, rkf45, rkck, rk8pd, rk4; did you mean 'rkf45'?"
check "sub-sample distance below 1 mm" 2 "$rw" --check config/florence_tram.yaml --set campaign.sub_sample_distance=1e-6
has "sub-sample distance below 1 mm" "sub_sample_distance 1e-06 m must be 0 (off) or at least 0.001 m"

case_edit noinclude 's#tracks/rigid.yaml#tracks/no_such_track.yaml#'
check "missing include" 2 "$rw" --check "$tmp/noinclude.yaml"
has "missing include" "no_such_track.yaml"

check "include cycle" 2 "$rw" --check "$fix/case_cycle.yaml"
has "include cycle" "include cycle"

# ---------------------------------------------------------------- data files
case_edit badprofile "s#profile: .*sirio_tram_wheel.txt#profile: $PWD/$fix/prof_nonmono.txt#"
check "non-monotonic wheel profile" 2 "$rw" "${short[@]}" --out "$tmp/o_prof" "$tmp/badprofile.yaml"
has "non-monotonic wheel profile" "prof_nonmono.txt:"
no_tmp "non-monotonic wheel profile" "$tmp/o_prof"

case_edit selfint "s#profile: .*60r2.txt#profile: $PWD/$fix/prof_selfint.txt#"
check "self-intersecting rail profile" 2 "$rw" "${short[@]}" --out "$tmp/o_self" "$tmp/selfint.yaml"
has "self-intersecting rail profile" "prof_selfint.txt"

case_edit badcsv "s#^measured: .*#measured: $PWD/$fix/garbage.csv#"
check "binary garbage measured CSV" 2 "$rw" "${short[@]}" --out "$tmp/o_csv" "$tmp/badcsv.yaml"
has "binary garbage measured CSV" "garbage.csv"

# ---------------------------------------------------------------- output
: >"$tmp/afile"
check "output under a regular file" 4 "$rw" "${short[@]}" --out "$tmp/afile/out" config/florence_tram.yaml
has "output under a regular file" "$tmp/afile/out"

# A read-only output directory.  Permission bits do not stop root, so as root it is a
# read-only tmpfs, else (no mount permission) an immutable directory (chattr +i, which
# root respects too); as another user, mode 0555.
mkdir -p "$tmp/ro"
if [ "$(id -u)" != 0 ]; then
    chmod 0555 "$tmp/ro"; how="mode 0555"
elif mount -t tmpfs -o size=64k,ro tmpfs "$tmp/ro" 2>/dev/null; then
    mnt="$tmp/ro"; how="read-only tmpfs"
elif chattr +i "$tmp/ro" 2>/dev/null; then
    immutable="$tmp/ro"; how="chattr +i"
else
    how=""
fi
if [ -z "$how" ]; then
    echo "FAIL read-only output directory: as root neither a read-only tmpfs nor chattr +i is possible here"
    fails=$((fails + 1))
else
    check "read-only output directory ($how)" 4 "$rw" "${short[@]}" --out "$tmp/ro" config/florence_tram.yaml
    has "read-only output directory ($how)" "$tmp/ro"
fi
[ -n "$mnt" ] && { umount "$mnt"; mnt=""; }
[ -n "$immutable" ] && { chattr -i "$immutable"; immutable=""; }

# Full disk: a 64 kB tmpfs when we may mount one, else a 64 kB file-size limit
# (writes then fail with EFBIG).  A previous complete summary.json must survive.
full="$tmp/full"
mkdir -p "$full"
if [ "$(id -u)" = 0 ] && mount -t tmpfs -o size=64k tmpfs "$full" 2>/dev/null; then
    mnt="$full"; how="64 kB tmpfs"; limit=""
else
    how="ulimit -f 64"; limit=64
fi
printf '{"old": true}\n' >"$full/summary.json"
if [ -n "$limit" ]; then
    (trap '' XFSZ; ulimit -f "$limit"; exec "$rw" "${short[@]}" --out "$full" config/florence_tram.yaml) >"$tmp/out" 2>&1
else
    "$rw" "${short[@]}" --out "$full" config/florence_tram.yaml >"$tmp/out" 2>&1
fi
rc=$?
if [ $rc -eq 4 ]; then echo "ok   full disk ($how)"; else
    echo "FAIL full disk ($how): exit $rc, expected 4"; tail -5 "$tmp/out"; fails=$((fails + 1)); fi
has "full disk" "cannot write"
no_tmp "full disk" "$full"
outputs_whole "full disk" "$full"
[ -n "$mnt" ] && { umount "$mnt"; mnt=""; }

# SIGTERM in the middle of a run: exit 143, run.json says "interrupted", nothing
# half-written, and the checkpoint lets --resume finish.
# (a run long enough that the signal lands inside a wheel step on a fast machine)
"$rw" "${short[@]}" --set dynamics.run_length=2000 --set campaign.wheel_steps=3 --out "$tmp/term" \
    config/florence_tram.yaml >"$tmp/out" 2>&1 &
pid=$!
for _ in $(seq 1 300); do # wait until the first wheel step is on disk
    [ -e "$tmp/term/steps/r01_w01/wear.csv" ] && break
    sleep 0.1
done
kill -TERM $pid
wait $pid
rc=$?
if [ $rc -eq 143 ]; then echo "ok   SIGTERM during a run"; else
    echo "FAIL SIGTERM during a run: exit $rc, expected 143"; tail -5 "$tmp/out"; fails=$((fails + 1)); fi
no_tmp "SIGTERM" "$tmp/term"
outputs_whole "SIGTERM" "$tmp/term"
if [ -f "$tmp/term/run.json" ]; then
    grep -q '"interrupted"' "$tmp/term/run.json" || { echo "FAIL SIGTERM: run.json status is not interrupted"; fails=$((fails + 1)); }
fi

# ---------------------------------------------------------------- numerical faults
# A wheel step of 5 mm with no smoothing: the result is a number or a reported
# numerical failure (exit 3, naming the step and the wheel), never NaN.
"$rw" "${short[@]}" --set campaign.wheel_step_depth=5 --set update.sigma=0 --out "$tmp/deep" \
    config/florence_tram.yaml >"$tmp/out" 2>&1
rc=$?
if [ $rc -eq 0 ] || [ $rc -eq 3 ]; then echo "ok   5 mm wheel step (exit $rc)"; else
    echo "FAIL 5 mm wheel step: exit $rc, expected 0 or 3"; tail -5 "$tmp/out"; fails=$((fails + 1)); fi
[ $rc -eq 3 ] && has "5 mm wheel step" "step"
lacks "5 mm wheel step" "nan"
[ -f "$tmp/deep/summary.json" ] && { grep -qi 'nan' "$tmp/deep/summary.json" && { echo "FAIL 5 mm wheel step: NaN in summary.json"; fails=$((fails + 1)); }; }
no_tmp "5 mm wheel step" "$tmp/deep"

echo
[ $fails -eq 0 ] && echo "badinput: all cases passed" || echo "badinput: $fails failure(s)"
[ $fails -eq 0 ]
