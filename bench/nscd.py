#!/usr/bin/env python3
"""NLGS throughput of the NSCD solver, one and two threads, alternating.

Runs the bundled reduced MoS2 coating (scenarios/mos2/indent-reduced.ron, ~2,900 rigid discs,
~6,500 contacts) for --steps steps with `--threads 1` and `--threads 2`, alternating, --repeats
times each, and prints the contact-iterations per second (local 2×2 solves per second of wall
time, from the run summary) for each, their medians and the two-thread / one-thread ratio.

usage: python3 bench/nscd.py [--repeats 3] [--steps 400] [--scenario FILE] [--out BENCH.json]
(`--scenario scenarios/mos2/indent-full.ron --steps 20`: the full 47,840-disc coating, whose
colour groups are large enough to be solved in parallel.)
"""
import argparse, json, os, statistics, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "target", "release", "tribodem")
SCENARIO = os.path.join(ROOT, "scenarios", "mos2", "indent-reduced.ron")


def run(scenario, threads, steps, tmp):
    out = os.path.join(tmp, f"nscd-{threads}.json")
    cmd = [BIN, "run", scenario, "--no-record", "--quiet", "--threads", str(threads),
           "--steps", str(steps), "--json", out]
    subprocess.run(cmd, check=True)
    with open(out) as f:
        s = json.load(f)
    return s["nscd"]["contact_iterations_per_second"], s["wall_seconds"]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--steps", type=int, default=400)
    p.add_argument("--scenario", default=SCENARIO)
    p.add_argument("--out")
    a = p.parse_args()
    subprocess.run(["cargo", "build", "--release", "-q"], cwd=ROOT, check=True)
    rates = {1: [], 2: []}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(a.repeats):
            for threads in (1, 2):
                rate, wall = run(a.scenario, threads, a.steps, tmp)
                rates[threads].append(rate)
                print(f"run {r + 1}, {threads} thread(s): {rate:.3e} contact-iterations/s ({wall:.1f} s)", flush=True)
    med = {t: statistics.median(v) for t, v in rates.items()}
    print(f"median: 1 thread {med[1]:.3e}/s, 2 threads {med[2]:.3e}/s, ratio 2/1 = {med[2] / med[1]:.2f}")
    if a.out:
        with open(a.out, "w") as f:
            json.dump({"scenario": a.scenario, "steps": a.steps, "rates": rates, "median": med, "ratio": med[2] / med[1]}, f, indent=2)


if __name__ == "__main__":
    sys.exit(main())
