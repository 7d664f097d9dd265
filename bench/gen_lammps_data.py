#!/usr/bin/env python3
"""Write the LAMMPS data file of tribodem's settling benchmark (scenarios/bench/settle2d.ron).

The recipe, as the scenario's `jittered_lattice` generator implements it: a square lattice of
spacing A, site (i, j) at ((i+1/2)A, (j+1/2)A), i fastest; per particle one splitmix64 stream
gives u1 (diameter d = dmin + (dmax-dmin) u1) and u2, u3 (centre offset (u-1/2)(A-d) along x, y),
u = (next >> 11) * 2^-53. Discs of areal density 1: LAMMPS 2D (2021+) takes mass =
density*(4/3)*pi*r^3 from the density column, so the column holds 1.5/d to give m = pi d^2/4.

usage: gen_lammps_data.py COLUMNS ROWS OUTFILE [SEED]
"""
import sys

MASK = (1 << 64) - 1


def splitmix64(seed):
    state = seed & MASK
    while True:
        state = (state + 0x9E3779B97F4A7C15) & MASK
        z = state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
        yield (z ^ (z >> 31)) >> 11


def main():
    columns, rows, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
    seed = int(sys.argv[4]) if len(sys.argv) > 4 else 20240607
    spacing, dmin, dmax = 1.25, 0.8, 1.2
    stream = splitmix64(seed)
    uniform = lambda: next(stream) * (1.0 / 9007199254740992.0)
    lines = []
    for j in range(rows):
        for i in range(columns):
            d = dmin + (dmax - dmin) * uniform()
            gap = spacing - d
            x = (i + 0.5) * spacing + (uniform() - 0.5) * gap
            y = (j + 0.5) * spacing + (uniform() - 0.5) * gap
            lines.append(f"{len(lines) + 1} 1 {d:.17g} {1.5 / d:.17g} {x:.17g} {y:.17g} 0")
    with open(out, "w") as f:
        f.write(f"# tribodem settling benchmark {columns}x{rows} seed {seed}\n\n{len(lines)} atoms\n1 atom types\n\n")
        f.write(f"0 {columns * spacing:.17g} xlo xhi\n0 {2 * rows * spacing + 50:.17g} ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms\n\n")
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
