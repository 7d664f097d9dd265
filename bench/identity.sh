#!/usr/bin/env bash
# Byte-identity check for refactors: runs every bundled scenario for a fixed
# number of steps and prints the SHA-256 of each recording and JSON summary.
# Usage: bench/identity.sh [BINARY] > hashes.txt ; diff two such files.
# The step counts add up to more than 14,000 steps over the bundled scenarios.
set -euo pipefail
bin=${1:-target/release/tribodem}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# The summary without the fields that depend on the machine or the path.
summary_hash() {
  python3 -c 'import json,sys; d=json.load(open(sys.argv[1]))
for k in ("wall_seconds","particle_steps_per_second","recording","scenario"): d.pop(k,None)
for v in d.values():
  if isinstance(v,dict): v.pop("contact_iterations_per_second",None)
print(json.dumps(d,sort_keys=True))' "$1" | sha256sum | cut -c1-16
}
run() { # scenario steps
  local name
  name=$(echo "$1" | tr '/' '_')
  "$bin" run "$1" --steps "$2" --threads 2 -q --out "$out/$name.mcap" --json "$out/$name.json" >/dev/null
  printf '%s %s %s\n' "$(sha256sum <"$out/$name.mcap" | cut -c1-16)" "$(summary_hash "$out/$name.json")" "$1:$2"
}
run scenarios/default.ron 4000
run scenarios/bench/settle2d.ron 4000
run scenarios/bonded/adhesion-probe.ron 500
run scenarios/bonded/hertz-line.ron 2000
run scenarios/bonded/indentation.ron 2000
for f in scenarios/chung-ooi/*.ron; do run "$f" 600; done
run scenarios/mos2/indent-reduced.ron 200
run scenarios/mos2/indent-full.ron 20
run scenarios/tbc/wear-reduced.ron 2000
run scenarios/tbc/wear-full.ron 1000
