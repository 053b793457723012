#!/usr/bin/env bash
# Build the libFuzzer harnesses of tests/fuzz/ with clang (ASan + UBSan) and run
# each for a bounded time.  Exit status 0 when no harness found a crash, leak,
# timeout or sanitizer report; 1 otherwise (the reproducer is in
# build-fuzz/artifacts/).
#
# Usage: tools/fuzz/run.sh [--build-only] [SECONDS] [HARNESS...]
#   SECONDS  per harness (default $RW_FUZZ_TIME or 60); HARNESS: config profile csv irrmeas linegeo.
#   RW_FUZZ_JOBS harnesses run at once (default: the number of cores).
# Corpora: tests/fuzz/corpus/<name>/ holds the seeds (copied here from config/,
# data/ and tests/fixtures/ when missing) and the regression inputs of past
# findings; new inputs found during a run go to build-fuzz/corpus/<name>/.
set -u
cd "$(dirname "$0")/../.."
build_only=0
if [ "${1:-}" = --build-only ]; then build_only=1; shift; fi
secs=${RW_FUZZ_TIME:-60}
case "${1:-}" in [0-9]*) secs=$1; shift ;; esac
names=("$@")
[ ${#names[@]} -eq 0 ] && names=(config profile csv irrmeas linegeo)

CLANG=${CLANG:-clang}
if ! command -v "$CLANG" >/dev/null 2>&1; then
    echo "fuzz: $CLANG not found (install the Debian packages clang and libclang-rt-dev)" >&2
    exit 2
fi
B=build-fuzz
SAN="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
# The library, instrumented for coverage, through the Makefile's own rules.
if ! make -s -j2 CC="$CLANG" BUILD=$B OPT=-O1 \
        EXTRA_CFLAGS="-fsanitize=fuzzer-no-link $SAN -Wno-unknown-warning-option" \
        EXTRA_LDFLAGS="$SAN" $B/librailwear.a; then
    echo "fuzz: library build failed" >&2; exit 2
fi
PKG_CFLAGS=$(pkg-config --cflags gsl yaml-0.1 osmesa libpng freetype2)
PKG_LIBS=$(pkg-config --libs gsl yaml-0.1 osmesa libpng freetype2)
mkdir -p $B/fuzz $B/artifacts
for n in "${names[@]}"; do
    src=tests/fuzz/fuzz_$n.c bin=$B/fuzz/fuzz_$n
    if [ ! -x "$bin" ] || [ "$src" -nt "$bin" ] || [ $B/librailwear.a -nt "$bin" ]; then
        # shellcheck disable=SC2086
        "$CLANG" -std=c11 -O1 -g -Wall -Wextra -Werror -D_XOPEN_SOURCE=700 -D_DEFAULT_SOURCE -Iinclude \
            $PKG_CFLAGS -fsanitize=fuzzer $SAN -fopenmp -o "$bin" "$src" $B/librailwear.a \
            $PKG_LIBS -lcholmod -lumfpack -lamd -lcolamd -lsuitesparseconfig -lm || { echo "fuzz: cannot build $bin" >&2; exit 2; }
    fi
done
[ $build_only = 1 ] && exit 0

# Seeds: one file per source file; the profile and CSV harnesses take a leading
# selector byte (extension/kind, min_cols), 0 = plain text, automatic kind.
seed() { # seed NAME PREFIX_BYTE FILE...
    local n=$1 pre=$2 f d; shift 2
    d=tests/fuzz/corpus/$n; mkdir -p "$d"
    for f in "$@"; do
        [ -f "$f" ] || continue
        local out="$d/seed_$(echo "$f" | tr '/' '_')"
        [ -e "$out" ] && continue
        { [ -n "$pre" ] && printf "\\$pre"; cat "$f"; } >"$out"
    done
}
seed config "" config/*.yaml data/*/*.yaml tests/fixtures/config/*.yaml tests/fixtures/config/*/*.yaml \
    tests/fixtures/damage/*.yaml
seed profile 000 data/profiles/*.txt tests/fixtures/profiles/*.txt tests/fixtures/profiles/*.dat
seed profile 001 tests/fixtures/profiles/*.prw
seed profile 002 tests/fixtures/profiles/*.prr
seed profile 003 tests/fixtures/profiles/*.whl
seed irrmeas 000 tests/fixtures/irregularity/*.csv
seed csv 000 data/measured/*.csv tests/fixtures/*/*.csv
seed linegeo 000 tests/fixtures/lines/*.geojson
seed linegeo 001 data/lines/*.geojson tests/fixtures/lines/*.geojson
seed linegeo 002 tests/fixtures/lines/*.csv

status=0
# The profile harness writes its inputs below TMPDIR: keep them in the build tree.
export TMPDIR="$PWD/$B/tmp"
rm -rf "$TMPDIR"; mkdir -p "$TMPDIR"
# One harness: its log, and its exit status in $B/fuzz/fuzz_NAME.rc.
run_one() { # run_one NAME
    local n=$1 rc=0
    mkdir -p $B/corpus/$n
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
        $B/fuzz/fuzz_$n $B/corpus/$n tests/fuzz/corpus/$n -max_total_time="$secs" -timeout=10 \
        -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 \
        -artifact_prefix=$B/artifacts/$n- >$B/fuzz/fuzz_$n.log 2>&1 || rc=$?
    echo $rc >$B/fuzz/fuzz_$n.rc
}
# The harnesses are single-threaded: as many at once as there are cores
# (RW_FUZZ_JOBS to change it), each for its full time.
jobs_max=${RW_FUZZ_JOBS:-$(nproc 2>/dev/null || echo 1)}
running=0
for n in "${names[@]}"; do
    if [ "$running" -ge "$jobs_max" ]; then wait -n; running=$((running - 1)); fi
    echo "fuzz: $n for ${secs} s"
    run_one "$n" &
    running=$((running + 1))
done
wait
for n in "${names[@]}"; do
    log=$B/fuzz/fuzz_$n.log
    rc=$(cat $B/fuzz/fuzz_$n.rc 2>/dev/null || echo 1)
    grep -E '^stat::number_of_executed_units|^stat::peak_rss_mb' "$log" | sed "s/^/fuzz: $n: /"
    grep -Eo 'cov: [0-9]+ ft: [0-9]+ corp: [0-9]+/[^ ]+' "$log" | tail -1 | sed "s/^/fuzz: $n: /"
    if [ "$rc" -ne 0 ]; then
        status=1
        echo "fuzz: $n FAILED (exit $rc); see $log"
        grep -E 'ERROR|SUMMARY|runtime error|Test unit written' "$log" | head -10
    else
        echo "fuzz: $n ok"
    fi
done
rm -rf "$TMPDIR"
exit $status
