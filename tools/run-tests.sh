#!/usr/bin/env bash
# Run every cmocka test binary, then the integration scripts; print one total line,
# "N passed, M failed, K skipped", and exit non-zero when M > 0 or K > 0: a skipped
# check is a check that did not run, and CI counts it as a failure.
# Usage: tools/run-tests.sh BUILD_DIR TEST_BIN...   (RW_VALGRIND=1 runs under memcheck)
# A unit test skips with cmocka's skip() ("[  SKIPPED ]" lines); an integration
# script that cannot run its checks prints a line starting "SKIP:" with the reason
# and exits 77.
# RW_SANITIZER_PASS=1 (make asan-test): the integration scripts marked with a line
# "# pass: native" (the long discretisation and validation-size runs) are left to the
# native pass and listed as such; every other script and every unit test runs.
set -u
build=$1; shift
passed=0; failed=0; skipped=0; failed_names=(); skipped_names=()
export RW_RAILWEAR=${RW_RAILWEAR:-./railwear}
export RW_BUILD=$build
native_only=()
for t in "$@"; do
    name=$(basename "$t")
    log="$build/tests/$name.log"
    if [ "${RW_VALGRIND:-0}" = 1 ]; then
        runner=(valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite "$t")
    else
        runner=("$t")
    fi
    CMOCKA_MESSAGE_OUTPUT=stdout "${runner[@]}" >"$log" 2>&1
    rc=$?
    p=$(grep -Eo '^\[  PASSED  \] [0-9]+' "$log" | awk '{s+=$4} END {print s+0}')
    f=$(grep -Eo '^\[  FAILED  \] [0-9]+' "$log" | awk '{s+=$4} END {print s+0}')
    k=$(grep -Eo '^\[  SKIPPED \] [0-9]+' "$log" | awk '{s+=$4} END {print s+0}')
    passed=$((passed + p)); failed=$((failed + f)); skipped=$((skipped + k))
    if [ $rc -ne 0 ] && [ "$f" -eq 0 ]; then failed=$((failed + 1)); fi
    if [ $rc -ne 0 ]; then
        failed_names+=("$name"); echo "FAIL  $name (see $log)"; sed -n '1,400p' "$log" | grep -E 'FAILED|ERROR|error|Error|expected|Sanitizer|==[0-9]+==' | head -20
    else
        echo "ok    $name ($p tests)"
    fi
    if [ "$k" -gt 0 ]; then
        skipped_names+=("$name")
        echo "SKIP  $name: $k test(s): $(grep -E '^\[  SKIPPED \] [a-z_]' "$log" | awk '{print $4}' | sort -u | tr '\n' ' ')"
    fi
done
# the structure: no files of src/ that call or include each other in a circle
mkdir -p "$build/tests"
if python3 tools/check-cycles.py "$build" >"$build/tests/check-cycles.log" 2>&1; then
    passed=$((passed + 1)); echo "ok    structure/cycles"
else
    failed=$((failed + 1)); failed_names+=("structure/cycles"); echo "FAIL  structure/cycles"; cat "$build/tests/check-cycles.log"
fi
for s in tests/integration/*.sh; do
    [ -e "$s" ] || continue
    name=$(basename "$s" .sh)
    if [ "${RW_SANITIZER_PASS:-0}" = 1 ] && grep -q '^# pass: native' "$s"; then
        native_only+=("integration/$name"); continue
    fi
    log="$build/tests/integration_$name.log"
    mkdir -p "$build/tests"
    t0=$SECONDS
    bash "$s" >"$log" 2>&1
    rc=$?
    if [ $rc -eq 0 ]; then passed=$((passed + 1)); echo "ok    integration/$name ($((SECONDS - t0)) s)"
    elif [ $rc -eq 77 ]; then
        skipped=$((skipped + 1)); skipped_names+=("integration/$name")
        echo "SKIP  integration/$name (see $log): $(grep -m1 '^SKIP:' "$log" | sed 's/^SKIP: *//')"
    else failed=$((failed + 1)); failed_names+=("integration/$name"); echo "FAIL  integration/$name (see $log)"; tail -20 "$log"; fi
done
echo
[ ${#native_only[@]} -gt 0 ] && echo "run by the native pass only (make test): ${native_only[*]}"
[ ${#failed_names[@]} -gt 0 ] && echo "failed: ${failed_names[*]}"
[ ${#skipped_names[@]} -gt 0 ] && echo "skipped: ${skipped_names[*]}"
echo "$passed passed, $failed failed, $skipped skipped"
[ "$failed" -eq 0 ] && [ "$skipped" -eq 0 ]
