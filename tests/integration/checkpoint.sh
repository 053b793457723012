#!/usr/bin/env bash
# The checkpoint file (checkpoint/state.txt) is versioned text: a checkpoint of
# another format version (an older railwear, or a file written by a newer one), a
# damaged or truncated one and a file that is no checkpoint are refused with exit 2
# and a message that says which and what to do; a good one is read back (that a
# resumed run reproduces the uninterrupted one is tests/integration/campaign.sh).
# shellcheck source=../support/integration_common.sh
. "$(dirname "$0")/../support/integration_common.sh"
cfg=config/ci/diagnose_base.yaml
args=(--quiet --threads 1 --set campaign.wheel_steps=1)
"$rw" "${args[@]}" --out "$tmp/a" "$cfg" >"$tmp/a.log" 2>&1 || { fail "first run"; cat "$tmp/a.log"; }
state=$tmp/a/checkpoint/state.txt
head -2 "$state" | grep -q "^railwear-checkpoint 2$" || fail "format line"
grep -q "^written_by railwear " "$state" || fail "writer line"
cp "$state" "$tmp/good.txt"
cp "$tmp/a/summary.json" "$tmp/s1.json"

# resume reads it back
"$rw" "${args[@]}" --resume --out "$tmp/a" "$cfg" >"$tmp/r.log" 2>&1 || { fail "resume of a good checkpoint"; cat "$tmp/r.log"; }

expect() { # NAME TEXT: --resume must exit 2 and print TEXT
    "$rw" "${args[@]}" --resume --out "$tmp/a" "$cfg" >"$tmp/out" 2>&1
    local rc=$?
    [ $rc -eq 2 ] || { fail "$1: exit $rc, expected 2"; cat "$tmp/out"; return; }
    grep -qF "$2" "$tmp/out" && echo "ok   $1" || { fail "$1: message lacks '$2'"; cat "$tmp/out"; }
}
{ echo "railwear-checkpoint 1"; tail -n +2 "$tmp/good.txt"; } >"$state"
expect "old format" "checkpoint format 1 (an older or newer railwear); this railwear"
{ echo "railwear-checkpoint 3"; tail -n +2 "$tmp/good.txt"; } >"$state"
expect "newer format" "reads format 2: remove"
head -c $(( $(wc -c <"$tmp/good.txt") / 2 )) "$tmp/good.txt" >"$state"
expect "truncated" "checkpoint"
grep -q "truncated\|damaged" "$tmp/out" || fail "truncated: message names the damage"
sed 's/^indices \([0-9.e+-]*\) /indices x /' "$tmp/good.txt" >"$state"
expect "damaged indices" "damaged checkpoint (indices of step 1)"
echo "not a checkpoint" >"$state"
expect "not a checkpoint" "not a railwear checkpoint"
# a good checkpoint again: resumed to the same summary as the first run
cp "$tmp/good.txt" "$state"
"$rw" "${args[@]}" --resume --out "$tmp/a" "$cfg" >"$tmp/r2.log" 2>&1 || { fail "resume after the bad ones"; cat "$tmp/r2.log"; }
cmp -s <(grep -v wall_s "$tmp/a/summary.json") <(grep -v wall_s "$tmp/s1.json") && echo "ok   same summary" \
    || fail "resumed summary differs from the first run's"
# the summary reads the steps' rcf_indices.csv back: a damaged one is an error naming file and line
rcf=$tmp/a/steps/r01_w01/rcf_indices.csv
line=$(grep -n '^fi_surf_max,' "$rcf" | cut -d: -f1)
sed -i 's/^fi_surf_max,,,,[^,]*,/fi_surf_max,,,,/' "$rcf"
expect "damaged rcf_indices.csv" "rcf_indices.csv:$line: "
[ $fails -eq 0 ] && echo "checkpoint: all checks passed"
exit $fails
