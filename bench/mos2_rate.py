#!/usr/bin/env python3
"""The rate-independence check of the reduced MoS2 case (README, issue 31).

Runs settle, indent 26 nm and retract 40 nm of scenarios/mos2/indent-reduced.ron at several
(bead speed, mass scaling, time step, NLGS cap) and prints the maximum and adhesive forces,
the steps that stopped at the cap and the Fig. 9 depth. A variant is the bundled scenario
with these five values replaced; the stages keep their physical duration (settle 100 ns).

    python3 bench/mos2_rate.py [--only NAME,...] [--binary target/release/tribodem]

The variants (NAME: speed m/s, mass scaling, time step s, max_checks of 10 sweeps):
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENARIO = os.path.join(ROOT, "scenarios", "mos2", "indent-reduced.ron")

# name: (bead speed, mass scaling, time step, max_checks)
VARIANTS = {
    "bundled": (0.1, 1e5, 1e-9, 30),
    "half-speed": (0.05, 1e4, 1e-9, 30),
    "bundled-cap3000": (0.1, 1e5, 1e-9, 300),
    "half-speed-cap3000": (0.05, 1e4, 1e-9, 300),
    "quarter-speed-cap3000": (0.025, 1e4, 1e-9, 300),
    # the time step cut with the mass scaling, h ∝ √scaling
    "ms1e4-h": (0.025, 1e4, 1e-9 * math.sqrt(0.1), 300),
    "ms1e3-h": (0.025, 1e3, 1e-10, 300),
    "ms1e2-h": (0.025, 1e2, 1e-9 * math.sqrt(1e-3), 300),
    "ms1e1-h": (0.025, 1e1, 1e-11, 300),
    "ms1e2-h-halved": (0.025, 1e2, 0.5e-9 * math.sqrt(1e-3), 300),
}
__doc__ += "".join(f"  {k}: {v}\n" for k, v in VARIANTS.items())


def variant(text, speed, scaling, h, checks):
    """The scenario text with the variant's values and stage lengths; the steps to run."""
    settle = round(1e-7 / h)
    indent = round(26e-9 / (speed * h))
    retract = round(40e-9 / (speed * h))
    replacements = [
        ("mass_scaling: 1.0e5,", f"mass_scaling: {scaling:.6e},"),
        ("time_step: 1.0e-9,", f"time_step: {h:.9e},"),
        ('(name: "settle", steps: 100),', f'(name: "settle", steps: {settle}),'),
        ('(name: "approach-indent", steps: 260,', f'(name: "approach-indent", steps: {indent},'),
        ('(name: "retract", steps: 400,', f'(name: "retract", steps: {retract},'),
        ("velocity(velocity: (0.0, -0.1))", f"velocity(velocity: (0.0, -{speed}))"),
        ("velocity(velocity: (0.0, 0.1))", f"velocity(velocity: (0.0, {speed}))"),
        ("max_checks: 30,", f"max_checks: {checks},"),
    ]
    for old, new in replacements:
        if old not in text:
            sys.exit(f"mos2_rate.py: `{old}` is not in {SCENARIO}; update the script")
        text = text.replace(old, new)
    return text, settle + indent + retract


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--only", help="comma-separated variant names")
    ap.add_argument("--binary", default=os.path.join(ROOT, "target", "release", "tribodem"))
    args = ap.parse_args()
    names = args.only.split(",") if args.only else list(VARIANTS)
    text = open(SCENARIO).read()
    print("| variant | speed (m/s) | mass scaling | time step (s) | cap (sweeps) | max force (N) | adhesive force (N) | steps at the cap | Fig. 9 depth (m) | s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            speed, scaling, h, checks = VARIANTS[name]
            ron, steps = variant(text, speed, scaling, h, checks)
            path = os.path.join(tmp, f"{name}.ron")
            out = os.path.join(tmp, f"{name}.json")
            open(path, "w").write(ron)
            subprocess.run(
                [args.binary, "run", path, "--threads", "1", "--steps", str(steps),
                 "--no-record", "--quiet", "--json", out],
                check=True,
            )
            v = json.load(open(out))
            print(
                f"| {name} | {speed} | {scaling:.0e} | {h:.3e} | {10 * checks} | {v['max_force']:.3e} "
                f"| {v['adhesive_force']:.3e} | {v['nscd']['unconverged_steps']} of {steps} "
                f"| {v.get('irreversible_depth_90', float('nan')):.3e} | {v['wall_seconds']:.0f} |",
                flush=True,
            )


if __name__ == "__main__":
    main()
