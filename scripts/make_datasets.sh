#!/bin/sh
# Regenerate every committed dataset (docs/robot.md §7). Each CSV's sidecar records the same
# configuration, so `resbench reproduce --regenerate-datasets` rebuilds them byte for byte too.
set -e
B=${RESBENCH:-target/release/resbench}
for t in flat downhill uphill; do
  $B simulate --terrain $t --samples 5000 --seed 1 --out datasets/lilibot_$t.csv
done
$B simulate --terrain flat --samples 5000 --seed 1 --torque-noise-pct 2 --freq-change 0.15 --speed-change 0.3 --out datasets/lilibot_flat_hard.csv
for t in flat downhill uphill rough; do
  for s in 1 2; do
    $B simulate --terrain $t --samples 5000 --seed $s --commands --friction-patches \
      --torque-sampling instant --grf-sampling instant --out datasets/realistic_${t}_run$s.csv
  done
done
for s in 1 2; do
  $B simulate --terrain flat --samples 5000 --seed $s --commands --friction-patches --payload-steps \
    --torque-sampling instant --grf-sampling instant --out datasets/realistic_payload_run$s.csv
done
