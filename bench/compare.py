#!/usr/bin/env python3
"""Side-by-side benchmark of tribodem and LAMMPS on the 2D settling benchmark.

Runs, alternating, LAMMPS (`mpirun -np 1` and `-np 2`, Debian's `lammps`, installed with
apt-get when missing) and tribodem (`--threads 1` and `--threads 2`) on the same experiment
(scenarios/bench/settle2d.ron, bench/in.settle2d.lmp), prints particle-steps/s, the median of
--repeats runs and the ratio tribodem/LAMMPS; then tribodem's cost per particle-step at
N = 5,000, 20,000 and 80,000, its peak memory per particle, and the physics check: the
centre-of-mass height and the top of the pile at the thermo steps beside LAMMPS's.

usage: python3 bench/compare.py [--repeats 3] [--steps 20000] [--skip-scaling] [--out BENCH.json]
                                [--baseline OTHER_TRIBODEM_BINARY] [--scaling-repeats 1]

--baseline runs a second tribodem binary (a build of another commit) after this one in every
round, so that a change is measured against LAMMPS and its baseline in the same phase of a
noisy host.
"""
import argparse, json, os, re, shutil, statistics, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "target", "release", "tribodem")


def sh(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def ensure_lammps():
    if shutil.which("lmp") and shutil.which("mpirun"):
        return
    print("installing Debian's lammps and openmpi-bin ...", flush=True)
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    subprocess.run(["apt-get", "update", "-qq"], check=True, env=env)
    subprocess.run(["apt-get", "install", "-y", "-qq", "lammps", "openmpi-bin"], check=True, env=env)


def scenario(columns, rows, work):
    """The bench scenario for another lattice size, box widened to the lattice."""
    text = open(os.path.join(ROOT, "scenarios", "bench", "settle2d.ron")).read()
    text = text.replace("columns: 400, rows: 50", f"columns: {columns}, rows: {rows}")
    text = text.replace("point: (500.0, 0.0)", f"point: ({columns * 1.25}, 0.0)")
    path = os.path.join(work, f"settle2d-{columns}x{rows}.ron")
    open(path, "w").write(text)
    return path


def run_tribodem(ron, threads, steps, work, record=False, binary=None):
    summary = os.path.join(work, "summary.json")
    cmd = ["/usr/bin/time", "-v", binary or BIN, "run", ron, "--threads", str(threads), "--steps", str(steps), "-q", "--json", summary]
    cmd += ["--out", os.path.join(work, "tribodem.mcap")] if record else ["--no-record"]
    p = sh(cmd)
    if p.returncode != 0:
        sys.exit(f"tribodem failed:\n{p.stderr}")
    s = json.load(open(summary))
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stderr).group(1)) * 1024
    return s["particle_steps_per_second"], rss, s["particles"]


def run_lammps(ranks, steps, data, xhi, work):
    p = sh(["/usr/bin/time", "-v", "mpirun", "--allow-run-as-root", "-np", str(ranks), "lmp", "-in", os.path.join(ROOT, "bench", "in.settle2d.lmp"),
            "-var", "data", data, "-var", "nsteps", str(steps), "-var", "xhi", str(xhi), "-log", "none"], cwd=work)
    if p.returncode != 0:
        sys.exit(f"LAMMPS failed:\n{p.stdout}\n{p.stderr}")
    m = re.search(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", p.stdout)
    loop, nsteps, atoms = float(m.group(1)), int(m.group(2)), int(m.group(3))
    # the largest single process of the run (for 2 ranks: one rank, not their sum)
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stderr).group(1)) * 1024
    thermo = {}
    for line in p.stdout.splitlines():
        f = line.split()
        if len(f) == 6 and f[0].isdigit() and f[1] == str(atoms):
            thermo[int(f[0])] = (float(f[4]), float(f[5]))
    return atoms * nsteps / loop, thermo, rss


def ensure_mcap():
    """Python's `mcap` reader, installed from PyPI when missing; False if that fails."""
    try:
        import mcap  # noqa: F401
        return True
    except ImportError:
        print("installing Python's mcap (the independent reader of the physics check) ...", flush=True)
        subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "mcap"])
        try:
            import mcap  # noqa: F401
            return True
        except ImportError:
            return False


def tribodem_thermo(mcap_path):
    """Centre-of-mass height and top of the pile (max y + r... LAMMPS bound(ymax) is max y) per frame."""
    import base64, struct
    from mcap.reader import make_reader
    out = {}
    with open(mcap_path, "rb") as f:
        for _, _, m in make_reader(f).iter_messages(topics=["/particles"]):
            d = json.loads(m.data)
            raw = base64.b64decode(d["data"])
            n = len(raw) // 104
            ys, ms, ymax = 0.0, 0.0, -1e300
            for k in range(n):
                row = struct.unpack_from("<13d", raw, 104 * k)
                mass = 3.141592653589793 * row[4] ** 2
                ys += mass * row[2]
                ms += mass
                ymax = max(ymax, row[2])
            out[d["step"]] = (ys / ms, ymax)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--skip-scaling", action="store_true")
    ap.add_argument("--scaling-repeats", type=int, default=1, help="rounds of the 5k / 20k / 80k runs (median per size)")
    ap.add_argument("--out")
    ap.add_argument("--baseline", help="another tribodem binary, run after this one in every round")
    a = ap.parse_args()
    ensure_lammps()
    subprocess.run(["cargo", "build", "--release", "-q"], cwd=ROOT, check=True)
    work = tempfile.mkdtemp(prefix="tribodem-bench-")
    data = os.path.join(work, "data.settle2d")
    subprocess.run([sys.executable, os.path.join(ROOT, "bench", "gen_lammps_data.py"), "400", "50", data], check=True)
    ron = scenario(400, 50, work)
    rates = {k: [] for k in ["lammps-1", "tribodem-1", "lammps-2", "tribodem-2"]}
    if a.baseline:
        rates.update({"baseline-1": [], "baseline-2": []})
    rss = {}
    thermo_lammps = None
    for rep in range(a.repeats):
        for ranks in (1, 2):
            r, thermo, mem = run_lammps(ranks, a.steps, data, 500.0, work)
            rates[f"lammps-{ranks}"].append(r)
            rss[f"lammps-{ranks}"] = max(rss.get(f"lammps-{ranks}", 0), mem)
            thermo_lammps = thermo_lammps or thermo
            t, mem, _ = run_tribodem(ron, ranks, a.steps, work)
            rates[f"tribodem-{ranks}"].append(t)
            rss[f"tribodem-{ranks}"] = max(rss.get(f"tribodem-{ranks}", 0), mem)
            line = f"run {rep + 1}: LAMMPS {ranks} rank(s) {r / 1e6:6.2f} M, tribodem {ranks} thread(s) {t / 1e6:6.2f} M"
            if a.baseline:
                b, _, _ = run_tribodem(ron, ranks, a.steps, work, binary=a.baseline)
                rates[f"baseline-{ranks}"].append(b)
                line += f", baseline {b / 1e6:6.2f} M"
            print(line + " particle-steps/s", flush=True)
    med = {k: statistics.median(v) for k, v in rates.items()}
    print("\nmedian particle-steps/s (20,000 discs, %d steps, %d runs each)" % (a.steps, a.repeats))
    print(f"{'':10} {'LAMMPS':>10} {'tribodem':>10} {'ratio':>7}")
    for n in (1, 2):
        print(f"{n} core(s) {med[f'lammps-{n}'] / 1e6:9.2f}M {med[f'tribodem-{n}'] / 1e6:9.2f}M {med[f'tribodem-{n}'] / med[f'lammps-{n}']:7.2f}")
        if a.baseline:
            print(f"  baseline {'':8} {med[f'baseline-{n}'] / 1e6:9.2f}M {med[f'baseline-{n}'] / med[f'lammps-{n}']:7.2f}")
    per_particle = {k: v / 20000 for k, v in rss.items()}
    result = {"median": med, "runs": rates, "peak_rss_bytes_per_particle": per_particle}
    print("peak memory, largest max RSS of the runs / N (bytes per particle; LAMMPS 2 ranks: one rank's):")
    print("  " + ", ".join(f"{k} {v:.0f}" for k, v in sorted(per_particle.items())))

    # same physics: ycm and ymax at the thermo steps
    physics = []
    if ensure_mcap():
        run_tribodem(ron, 2, a.steps, work, record=True)
        ours = tribodem_thermo(os.path.join(work, "tribodem.mcap"))
        print("\nstep    ycm LAMMPS  ycm tribodem   ymax LAMMPS  ymax tribodem")
        for step in sorted(thermo_lammps):
            if step in ours:
                (yl, ml), (yt, mt) = thermo_lammps[step], ours[step]
                print(f"{step:6d} {yl:11.4f} {yt:13.4f} {ml:13.4f} {mt:14.4f}")
                physics.append({"step": step, "ycm_lammps": yl, "ycm_tribodem": yt, "ymax_lammps": ml, "ymax_tribodem": mt})
    else:
        print("\nphysics check skipped: Python's mcap could not be installed (pip install mcap)")
    result["physics"] = physics

    if not a.skip_scaling:
        # --scaling-repeats rounds over the three sizes (the sizes alternate, so that a slow
        # phase of the host does not fall on one size only); the median per size
        print(f"\ncost per particle-step, tribodem 1 thread (median of {a.scaling_repeats})")
        sizes = ((100, 50), (400, 50), (800, 100))
        runs = {size: [] for size in sizes}
        for _ in range(a.scaling_repeats):
            for size in sizes:
                runs[size].append(run_tribodem(scenario(*size, work), 1, a.steps, work))
        scaling = []
        for size in sizes:
            r = statistics.median(x[0] for x in runs[size])
            mem, n = max(x[1] for x in runs[size]), runs[size][0][2]
            each = ", ".join(f"{1e9 / x[0]:.1f}" for x in runs[size])
            scaling.append({"particles": n, "particle_steps_per_second": r, "ns_per_particle_step": 1e9 / r,
                            "ns_per_particle_step_runs": [1e9 / x[0] for x in runs[size]], "peak_rss_bytes_per_particle": mem / n})
            print(f"N = {n:6d}: {1e9 / r:6.1f} ns per particle-step ({each}), {mem / n:6.0f} bytes per particle")
        result["scaling"] = scaling
    if a.out:
        json.dump(result, open(a.out, "w"), indent=2)


if __name__ == "__main__":
    main()
