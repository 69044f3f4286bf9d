#!/bin/sh
# Test R and MSE (mean over the four legs, min–max-scaled targets, chronological 80/20 split,
# reservoir seed 1, ridge 1e-3) of identity, tdl, esn and lsm (the paper's network) on every
# dataset given, plus the "gait phase only" reference (scripts/gait_phase_only.py).
# Usage: scripts/measure_datasets.sh datasets/*.csv
B=${RESBENCH:-target/release/resbench}
printf "%-34s" dataset; for m in identity tdl esn lsm phase; do printf " %16s" "$m R / MSE"; done; echo
for f in "$@"; do
  printf "%-34s" "$(basename "$f" .csv)"
  for m in identity tdl esn lsm; do
    $B run --dataset "$f" --model $m 2>/dev/null | awk '$1 == "test" && $2 == "mean" { printf " %7.4f / %.5f", $6, $3 }'
  done
  python3 "$(dirname "$0")/gait_phase_only.py" "$f" | awk 'NR == 2 { printf " %7.4f / %.5f", $2, $3 }'
  echo
done
