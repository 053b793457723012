#!/usr/bin/env python3
"""Campaign benchmarks: wall time and peak memory of the main job against line length,
FASTSIM grid, number of wheel steps and thread count (CI-sized Florence variants), and,
with BENCH_FULL=1, the full Florence 5 x 5 campaign and its ETA against the time it
then took.  Writes a table to stdout and the
scaling data to build/bench/campaign.csv (drawn by tools/bench/scaling_plot.c)."""
import json
import os
import re
import subprocess
import sys
import tempfile
import time

RW = os.environ.get("RW_RAILWEAR", "./railwear")
PAIRS = int(os.environ.get("BENCH_PAIRS", "5"))
BASE = ["--quiet", "--set", "output.plots=false", "--set", "campaign.rail_steps=1"]


def finish(p, t0, d):
    """Wait for run p started at t0 into d: wall and processor time and the peak resident
    memory of that process alone (os.wait4 gives each child's own rusage); None if it
    failed."""
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.monotonic() - t0
    if os.waitstatus_to_exitcode(status) != 0:
        return None
    s = json.load(open(os.path.join(d, "summary.json")))
    return {"wall": wall, "cpu": ru.ru_utime + ru.ru_stime, "rss_mb": ru.ru_maxrss / 1024.0,
            "km": s["steps"][-1]["mileage_km"] if s["steps"] else float("nan")}


def run(extra, threads=1):
    """One run and its figures (finish)."""
    with tempfile.TemporaryDirectory() as d:
        t0 = time.monotonic()
        p = subprocess.Popen([RW, *BASE, *extra, "--threads", str(threads), "--out", d, "config/florence_tram.yaml"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        return finish(p, t0, d)


def parse_eta(text):
    """Seconds of an ETA as the progress line prints it ("1h02m", "3m05s", "12s")."""
    t = 0.0
    for num, unit in re.findall(r"(\d+)([hms])", text):
        t += int(num) * {"h": 3600, "m": 60, "s": 1}[unit]
    return t


def run_eta(extra, threads=2):
    """The full campaign with its progress lines (stderr, not a terminal: one line every
    ~5 s) read as they come: the ETA each line predicts against the time the run then
    still took.  Returns the run's figures and [(elapsed, predicted, actual remaining)]."""
    with tempfile.TemporaryDirectory() as d:
        t0 = time.monotonic()
        p = subprocess.Popen([RW, "--set", "output.plots=false", *extra, "--threads", str(threads), "--out", d,
                              "config/florence_tram.yaml"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                             text=True)
        seen = []
        for line in p.stderr:
            m = re.match(r"campaign: .* ETA (\S+)", line)
            if m:
                seen.append((time.monotonic() - t0, parse_eta(m.group(1))))
        r = finish(p, t0, d)
        if r is None:
            return None, []
        return r, [(t, eta, r["wall"] - t) for t, eta in seen]


def eta_table(trace, wall):
    """The predicted and the actual remaining time at every tenth of the run, and the
    largest relative error from 10 % of the wall time on."""
    print("\n| elapsed | predicted remaining | actual remaining | error |")
    print("|---|---|---|---|")
    for q in range(1, 10):
        near = [x for x in trace if x[0] >= q * wall / 10]
        if near:
            t, eta, act = near[0]
            print(f"| {t:.0f} s ({100 * t / wall:.0f} %) | {eta:.0f} s | {act:.0f} s | {100 * (eta - act) / act:+.0f} % |")
    late = [(eta - act) / act for t, eta, act in trace if t >= 0.1 * wall and act >= 30]
    if late:
        worst = max(late, key=abs)
        print(f"\nETA from 10 % of the run on (remaining >= 30 s): worst error {100 * worst:+.0f} %, "
              f"{sum(abs(e) <= 0.3 for e in late)} of {len(late)} progress lines within +-30 %")


def main():
    rows = []
    print("| case | wall s | cpu s | peak RSS MB |")
    print("|---|---|---|---|")

    def row(name, r, series, x):
        if r is None:
            print(f"| {name} | failed | | |")
            return
        rows.append((series, x, r))
        print(f"| {name} | {r['wall']:.1f} | {r['cpu']:.1f} | {r['rss_mb']:.0f} |")
        sys.stdout.flush()

    for L in (300, 600, 1200, 2400, 4800):
        row(f"line {L} m, 1 wheel step", run(["--set", f"dynamics.run_length={L}", "--set", "campaign.wheel_steps=1"]),
            0, L / 1000.0)
    for g in (10, 20, 40):
        row(f"600 m, FASTSIM {g}x{g}", run(["--set", "dynamics.run_length=600", "--set", "campaign.wheel_steps=1",
                                            "--set", f"damage.nx={g}", "--set", f"damage.ny={g}"]), 1, g * g)
    for w in (1, 2, 4):
        row(f"600 m, {w} wheel steps", run(["--set", "dynamics.run_length=600", "--set", f"campaign.wheel_steps={w}"]),
            2, w)
    # thread scaling on the whole line (the case's dynamics.segments runs share the threads).
    # One-thread wall times on the shared 2-core machine vary by up to 30 % from run to run,
    # so the runs alternate (1, 2, 1, 2, ...) and the speed-up is the median of the pairs.
    pairs = []
    for i in range(PAIRS):
        t1 = run(["--set", "campaign.wheel_steps=1"], threads=1)
        t2 = run(["--set", "campaign.wheel_steps=1"], threads=2)
        row(f"whole line, 1 wheel step, 1 thread (pair {i + 1})", t1, 3, 1)
        row(f"whole line, 1 wheel step, 2 threads (pair {i + 1})", t2, 3, 2)
        if t1 and t2:
            pairs.append((t1["wall"] / t2["wall"], t1["km"] == t2["km"]))
    if pairs:
        ratios = sorted(r for r, _ in pairs)
        m = len(ratios)
        median = ratios[m // 2] if m % 2 else 0.5 * (ratios[m // 2 - 1] + ratios[m // 2])
        print(f"\nspeed-up on 2 threads: median {median:.2f} of {m} alternating pairs (range {ratios[0]:.2f} .. "
              f"{ratios[-1]:.2f}; identical results: {all(same for _, same in pairs)})")
    if os.environ.get("BENCH_FULL"):
        r, trace = run_eta(["--set", "campaign.rail_steps=5"], threads=2)
        row("Florence 5 x 5, 2 threads", r, 4, 2)
        if r:
            eta_table(trace, r["wall"])
    with open("build/bench/campaign.csv", "w") as f:
        # series: 0 line length (x km), 1 FASTSIM grid (x cells), 2 wheel steps, 3 threads,
        # 4 the full campaign; read by tools/bench/scaling_plot.c
        f.write("series,x,wall_s,cpu_s,rss_mb\n")
        for series, x, r in rows:
            f.write(f"{series},{x},{r['wall']:.3f},{r['cpu']:.3f},{r['rss_mb']:.1f}\n")


if __name__ == "__main__":
    main()
