#!/bin/sh
# The NSCD peer comparison: tribodem's NLGS against Siconos' 2D friction-contact solvers on
# the same contact problems (issue 31; numbers in BENCHMARKS.md).
#
#   bench/siconos.sh [SCENARIO] [STEPS] [--cpg]
#
# Runs SCENARIO (default the reduced MoS2 case) on one thread up to the last of STEPS
# (default 145,250,350: first bead contact, mid-indentation, deepest point), writes those
# steps' contact problems with tribodem's own solutions at three tolerances
# (`run --dump-nscd-steps`), and solves each with Siconos' NSGS from the same warm start to
# the same natural-map residual (bench/siconos_fc2d.c). Needs Debian's
# libsiconos-numerics-dev (apt-get install libsiconos-numerics-dev) and gcc.
set -eu
cd "$(dirname "$0")/.."
scenario=${1:-scenarios/mos2/indent-reduced.ron}
steps=${2:-145,250,350}
extra=${3:-}
out=${OUT:-target/siconos-bench}
if [ ! -f /usr/include/siconos/numerics/fc2d_Solvers.h ]; then
    echo "bench/siconos.sh: Siconos' C library is missing: apt-get install libsiconos-numerics-dev" >&2
    exit 1
fi
mkdir -p "$out"
rm -f "$out"/step-*.fc2d
cargo build --release --quiet
gcc -O2 -I/usr/include/siconos -I/usr/include/siconos/numerics -o "$out/siconos_fc2d" \
    bench/siconos_fc2d.c -lsiconos_numerics -lm
last=$(echo "$steps" | tr , '\n' | sort -n | tail -1)
target/release/tribodem run "$scenario" --threads 1 --steps "$last" --no-record --quiet \
    --dump-nscd-steps "$steps" --dump-nscd "$out"
echo "Siconos $(dpkg-query -W -f '${Version}' libsiconos-numerics7 2>/dev/null || echo '?'), $(nproc) cores, one thread each"
# shellcheck disable=SC2086
"$out/siconos_fc2d" $extra "$out"/step-*.fc2d
