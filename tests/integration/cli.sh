#!/usr/bin/env bash
# Command-line behaviour: help, version, exit codes, --check, error messages, --set.
# Run from the repository root; RW_RAILWEAR names the binary (default ./railwear).
set -u
rw=${RW_RAILWEAR:-./railwear}
fix=tests/fixtures/config
fails=0
tmp=$(mktemp -d)
bad="config/.cli_test_misspelt_$$.yaml"
trap 'rm -rf "$tmp" "$bad"' EXIT

check() { # check NAME EXPECTED_RC COMMAND...  (stdout+stderr in $tmp/out)
    local name=$1 want=$2; shift 2
    "$@" >"$tmp/out" 2>&1
    local rc=$?
    if [ "$rc" -ne "$want" ]; then
        echo "FAIL $name: exit $rc, expected $want"; sed 's/^/    /' "$tmp/out"; fails=$((fails + 1)); return 1
    fi
    echo "ok   $name"
}
has() { # has NAME TEXT: the last output contains TEXT
    if ! grep -qF -- "$2" "$tmp/out"; then
        echo "FAIL $1: output lacks '$2'"; sed 's/^/    /' "$tmp/out"; fails=$((fails + 1))
    fi
}

check "--help" 0 "$rw" --help
has "--help" "Usage:"
has "--help" "Exit status:"
has "--help" "contact"
has "--help" "--set KEY=VALUE"
check "-h" 0 "$rw" -h
check "help" 0 "$rw" help
has "help" "Usage:"
check "--version" 0 "$rw" --version
grep -Eq '^railwear [0-9]+\.[0-9]+\.[0-9]+' "$tmp/out" || { echo "FAIL --version format"; fails=$((fails + 1)); }

check "bad option" 1 "$rw" --no-such-option
has "bad option" "railwear: error: unknown option '--no-such-option'"
check "no config" 1 "$rw"
check "two configs" 1 "$rw" a.yaml b.yaml
check "--set without =" 1 "$rw" --check "$fix/case_good.yaml" --set name
has "--set without =" "no '='"
check "--threads 0" 1 "$rw" --threads 0 "$fix/case_good.yaml"
check "-j1 --check" 0 "$rw" -j1 --check config/florence_tram.yaml
check "-j0" 1 "$rw" -j0 "$fix/case_good.yaml"
has "-j0 message" "whole number from 1 to 4096"
check "misspelt command" 1 "$rw" contcat
has "misspelt command" "did you mean 'contact'?"

check "--help-config" 0 "$rw" --help-config
has "--help-config" "description"
check "--help-config --markdown" 0 "$rw" --help-config --markdown
has "--help-config --markdown" "| key | type | unit | range | default | description |"

check "missing config file" 2 "$rw" --check "$fix/no_such_case.yaml"
has "missing config file" "railwear: error: cannot read configuration"

# The good cases: the shipped Florence case and the fixture (the required sections
# from the shipped data).
good=config/florence_tram.yaml
check "--check $good" 0 "$rw" --check "$good"
has "--check $good" "configuration OK"
check "--check $fix/case_good.yaml" 0 "$rw" --check "$fix/case_good.yaml"
has "--check $fix/case_good.yaml" "configuration OK"

# One key misspelt: exit 2, file:line:column and a suggestion.  Unknown keys are
# reported before missing ones, so the fixture works whatever the schema requires.
check "--check misspelt" 2 "$rw" --check "$fix/case_misspelt.yaml"
has "--check misspelt" "$fix/case_misspelt.yaml:3:1: descripton: unknown key 'descripton'; did you mean 'description'?"
# Misspell the first top-level key of the shipped case in a copy next to it (so its
# includes still resolve).
key=$(grep -Em1 '^[a-z_]+:' "$good" | cut -d: -f1)
sed "0,/^$key:/s//${key}x:/" "$good" >"$bad"
check "--check misspelt florence" 2 "$rw" --check "$bad"
has "--check misspelt florence" "did you mean '$key'?"
grep -Eq "$bad:[0-9]+:[0-9]+: " "$tmp/out" || { echo "FAIL misspelt florence: no file:line:column"; fails=$((fails + 1)); }
rm -f "$bad"

# --set of an unknown key and of a value out of range: exit 2 naming the key / the
# range.  Overrides are checked before keys the file lacks, so the fixture works too.
check "--set unknown key" 2 "$rw" --check "$good" --set descripton=x
has "--set unknown key" "--set descripton=x: descripton: unknown key 'descripton'; did you mean 'description'?"
# The first bounded real number outside any list, taken from the schema itself (an
# integer key says that 1e30 does not fit in an integer, also exit 2).
key=$("$rw" --help-config | grep -E '^[a-z_.]+  \(number[^)]*range \[' | grep -v '\[\]' | head -1 | cut -d' ' -f1)
[ -n "$key" ] || { echo "FAIL --help-config lists no bounded number"; fails=$((fails + 1)); key=no_bounded_number; }
check "--set out of range ($key)" 2 "$rw" --check "$good" --set "$key=1e30"
has "--set out of range ($key)" "--set $key=1e30: $key: value 1e30"
has "--set out of range ($key)" "is out of range ["
check "--set integer too large" 2 "$rw" --check "$good" --set "vehicle.train.vehicles=1e30"
has "--set integer too large" "vehicle.train.vehicles: value '1e30' does not fit in an integer"
check "--set string" 0 "$rw" --check "$good" --set "description=set from the command line"
has "--set string" "set from the command line"
# A malformed --set is a usage error whatever the case holds.
check "--set malformed path" 1 "$rw" --check "$good" --set "a..b"
has "--set malformed path" "no '='"

# Subcommands are dispatched (each prints its usage for --help).
for cmd in contact profile; do
    check "$cmd --help" 0 "$rw" "$cmd" --help
    has "$cmd --help" "railwear $cmd "
done

# railwear contact --maps: the CSV maps and the PNG of the patch (a real PNG file)
check "contact --maps" 0 "$rw" contact --N 50000 --R 0.46 --r-wheel inf --r-rail 0.3 --mu 0.3 \
    --xi 0.001 --eta 0.0005 --phi 0.2 --law fastsim --grid 20x20 --maps "$tmp/maps"
for f in pressure.csv traction.csv slip.csv stick.csv contact_maps.png; do
    [ -s "$tmp/maps/$f" ] || { echo "FAIL contact --maps: no $f"; fails=$((fails + 1)); }
done
if [ -s "$tmp/maps/contact_maps.png" ] && ! head -c 8 "$tmp/maps/contact_maps.png" | od -An -tx1 | grep -q "89 50 4e 47"; then
    echo "FAIL contact --maps: contact_maps.png is not a PNG"; fails=$((fails + 1))
fi

# railwear contact --wheel --rail: the patches of a wheelset from real profiles
prof="--wheel data/profiles/s1002.txt --rail data/profiles/60e1.txt"
check "contact patches" 0 "$rw" contact $prof --y 0
has "contact patches" "Kik-Piotrowski contact"
has "contact patches" "p_max"
check "contact patches --json" 0 "$rw" contact $prof --y 7 --yaw 16.8 --json --maps "$tmp/kp"
has "contact patches --json" '"p_max_MPa"'
has "contact patches --json" '"load_share"'
# the approach solved for each wheel carries its load: sum of N cos(angle) = load_N
python3 - "$tmp/out" <<'PY' || { echo "FAIL contact patches --json: wheel loads not carried"; fails=$((fails + 1)); }
import json, math, sys
t = open(sys.argv[1]).read()
r = json.loads(t[t.index("{"):])
for side in ("left", "right"):
    w = r[side]
    q = sum(p["N"] * math.cos(p["contact_angle_rad"]) for p in w["points"])
    assert abs(q - w["load_N"]) <= 1e-6 * w["load_N"], (side, q, w["load_N"])
PY
if ! head -c 8 "$tmp/kp/contact_patches.png" 2>/dev/null | od -An -tx1 | grep -q "89 50 4e 47"; then
    echo "FAIL contact patches --maps: no PNG"; fails=$((fails + 1))
fi
check "contact patches hertz" 0 "$rw" contact $prof --y 3 --model hertz
has "contact patches hertz" "Hertz contact"
check "contact patches bad model" 1 "$rw" contact $prof --model foo
has "contact patches bad model" "neither kik_piotrowski nor hertz"
check "contact patches missing file" 4 "$rw" contact --wheel data/profiles/s1002.txt --rail "$tmp/none.txt"
has "contact patches missing file" "cannot open"

# railwear profile: the formats of measured profiles, and the orientation faults
pf=tests/fixtures/profiles
for f in s1002_plain.txt s1002.csv s1002_ref.txt s1002.whl s1002.prw; do
    check "profile $f" 0 "$rw" profile --kind wheel "$pf/$f"
    has "profile $f" "flange vertex at y = -55.000 mm, z = -28.000 mm"
done
check "profile upside down" 2 "$rw" profile --kind wheel "$pf/s1002_zdown.txt"
has "profile upside down" "s1002_zdown.txt:28: wheel profile upside down"
check "profile --z-down" 0 "$rw" profile --kind wheel --z-down "$pf/s1002_zdown.txt"
has "profile --z-down" "flange vertex at y = -55.000 mm, z = -28.000 mm"
check "profile --mirror-y" 0 "$rw" profile --kind wheel --mirror-y "$pf/s1002_mirrored.txt"
check "profile --format" 0 "$rw" profile --kind wheel --format miniprof "$pf/s1002.whl"
check "profile bad --format" 1 "$rw" profile --format kalker "$pf/s1002.whl"

# railwear irregularity: a measured record checked, band-passed and plotted
irr=tests/fixtures/irregularity
check "irregularity --help" 0 "$rw" irregularity --help
has "irregularity --help" "--band"
check "irregularity record" 0 "$rw" irregularity "$irr/record.csv" --plot "$tmp/irr.png"
has "irregularity record" "1201 rows, grid of 1201 points from chainage 1000.000 m, step 0.25 m, 300.0 m long"
has "irregularity record" "band: d1, 3 .. 25 m"
# the 12 m sine of 1.5 mm amplitude has an rms of 1.5/sqrt(2) = 1.061 mm (D1 keeps it)
has "irregularity record" "level              rms 1.06"
[ -s "$tmp/irr.png" ] || { echo "FAIL irregularity record: no $tmp/irr.png"; fails=$((fails + 1)); }
check "irregularity d2" 0 "$rw" irregularity "$irr/record.csv" --band d2
has "irregularity d2" "band: d2, 25 .. 70 m"
has "irregularity d2" "level              rms 0.0" # the 12 m sine is outside D2
check "irregularity backwards" 2 "$rw" irregularity "$irr/backwards.csv"
has "irregularity backwards" "backwards.csv:22: chainage 9 m runs backwards (previous row 9.5 m)"
check "irregularity bad band" 1 "$rw" irregularity "$irr/record.csv" --band d3
has "irregularity bad band" "--band: 'd3' is not one of d1, d2, d1_d2, raw"

# railwear line: sections from a survey (curvature CSV) or a map (GeoJSON)
lf=tests/fixtures/lines
check "line --help" 0 "$rw" line --help
has "line --help" "Usage: railwear line FILE"
has "--help" "line "
check "line survey" 0 "$rw" line "$lf/curv_good.csv"
has "line survey" "5 sections from 161 curvature samples"
has "line survey" "curve           60.0      50.0      50.0 left       60"
check "line --json" 0 "$rw" line data/lines/tram_loop.geojson --json
has "line --json" '"rms_1pm"'
has "line --json" '"Piazza Bra"'
check "line backwards chainage" 2 "$rw" line "$lf/curv_backwards.csv"
has "line backwards chainage" "curv_backwards.csv:33: chainage 225 m is not greater than 229 m"
check "line polygon" 2 "$rw" line "$lf/gj_polygon.geojson"
has "line polygon" "features[3].geometry: geometry type Polygon"
check "line bad option" 1 "$rw" line "$lf/curv_good.csv" --tolerance -1
has "line bad option" "--tolerance"
check "line no file" 2 "$rw" line "$tmp/none.csv"
check "tram loop --check" 0 "$rw" --check config/tram_loop.yaml
has "tram loop --check" "4 stations"

echo "cli: $fails failure(s)"
[ "$fails" -eq 0 ]
