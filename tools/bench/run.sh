#!/usr/bin/env bash
# make bench: every kernel benchmark, then the campaign benchmarks (tools/bench/campaign.py).
# Results are printed and kept in build/bench/results.txt.  Benchmarks measure; they
# never fail a build.  BENCH_FULL=1 adds the full Florence 5 x 5 campaign (minutes).
set -u
out=build/bench/results.txt
mkdir -p build/bench
: > "$out"
run() { echo "== $*" | tee -a "$out"; "$@" 2>&1 | tee -a "$out"; echo | tee -a "$out"; }
for b in "$@"; do
    case "$(basename "$b")" in
        bench_dynamics) run "$b" sirio erri ;;
        bench_indices) run "$b" data/vehicles/erri_wagon.yaml data/profiles/s1002.txt data/profiles/60e1.txt 40 120 800 ;;
        bench_thermal) run "$b" --length 5000 ;;
        *) run "$b" ;;
    esac
done
run python3 tools/bench/campaign.py
[ -n "${RW_SCALING_PLOT:-}" ] && run "$RW_SCALING_PLOT" build/bench/campaign.csv build/bench/scaling.png
echo "bench: results in $out"
