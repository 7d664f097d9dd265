#!/usr/bin/env bash
# DEM-made lab recordings diagnosed against the adhesion-free simulation (issue 8): the
# bonded coating of scenarios/bonded/adhesion-probe.ron run with W = 0 (baseline and
# controls, four seeds) and with W in $WS (J/m²), each made into lab cases at three
# force-noise levels and two seeds (`tribodem make-case`), then `tribodem diagnose --simulation`. Prints one
# line per case and the attribution and false-positive rates.
#   bench/diagnose-dem.sh [WORKDIR]
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q
T=target/release/tribodem
S=scenarios/bonded/adhesion-probe.ron
DIR=${1:-$(mktemp -d)}
mkdir -p "$DIR"
WS="0 0.05 0.1 0.2 0.5 1.0"
$T run $S -q --law WC,LZO,work_of_adhesion=0 --out "$DIR/base.mcap"
hits=0; effects=0; fp=0; controls=0; i=0
printf "%-6s %-8s %-5s %-14s %-10s %s\n" W noise seed found W_fit "rms before → after"
for w in $WS; do
  i=$((i + 1))
  $T run $S -q --law WC,LZO,work_of_adhesion=$w --out "$DIR/lab-$i.mcap"
  for noise in 5e-7 1e-6 2e-6; do
    seeds="11 12"; [ "$w" = "0" ] && seeds="11 12 13 14"
    for seed in $seeds; do
      c="$DIR/case-$i-$noise-$seed"
      $T make-case "$DIR/lab-$i.mcap" --out "$c" --seed $seed --force-noise $noise \
        --drift=-0.05 --offset 1e-5 >/dev/null
      $T diagnose "$c/case.ron" --simulation "$DIR/base.mcap" --json "$c/d.json" >/dev/null
      read -r found wfit before after < <(python3 -c "
import json,sys; d=json.load(open('$c/d.json'))
print(','.join(d['mechanisms']) or '-', d['parameters'].get('work_of_adhesion', 0), d['rms_before'], d['rms_after'])")
      printf "%-6s %-8s %-5s %-14s %-10.4f %.3e → %.3e\n" $w $noise $seed "$found" $wfit $before $after
      if [ "$w" = "0" ]; then
        controls=$((controls + 1)); [ "$found" = "-" ] || fp=$((fp + 1))
      else
        effects=$((effects + 1))
        python3 -c "import sys; sys.exit(0 if '$found' == 'adhesion' and abs($wfit - $w) <= 0.2 * $w else 1)" \
          && hits=$((hits + 1))
      fi
    done
  done
done
echo "adhesion named with W within 20 %: $hits/$effects; false positives on controls: $fp/$controls"
