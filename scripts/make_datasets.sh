#!/bin/sh
# Regenerate every committed dataset (docs/robot.md §7, §8). Each CSV's sidecar records the same
# configuration, so `resbench reproduce --regenerate-datasets` rebuilds them byte for byte too.
# JOBS=2 runs two simulations at a time (each is single-threaded).
set -e
B=${RESBENCH:-target/release/resbench}
{
  # The paper's conditions (the ladder's first rung) on the paper's three terrains, and a second
  # run of the flat one for the ladder's unseen-run test.
  for t in flat downhill uphill; do
    echo "--rung paper --terrain $t --samples 5000 --seed 1 --out datasets/lilibot_$t.csv"
  done
  echo "--rung paper --samples 5000 --seed 2 --out datasets/lilibot_flat_run2.csv"
  # The ladder's rungs 1–8 (flat ground), two runs each; rungs 9 and 10 are the realistic flat
  # and rough sets below.
  k=1
  for r in servo present_current gear_friction backlash rubber_feet grf_sensor read_instants command_schedule; do
    for s in 1 2; do
      echo "--rung $r --samples 5000 --seed $s --out datasets/ladder_0${k}_${r}_run$s.csv"
    done
    k=$((k + 1))
  done
  echo "--terrain flat --samples 5000 --seed 1 --torque-noise-pct 2 --freq-change 0.15 --speed-change 0.3 --out datasets/lilibot_flat_hard.csv"
  for t in flat downhill uphill rough; do
    for s in 1 2; do
      echo "--terrain $t --samples 5000 --seed $s --commands --friction-patches --torque-sampling instant --grf-sampling instant --out datasets/realistic_${t}_run$s.csv"
    done
  done
  for s in 1 2; do
    echo "--terrain flat --samples 5000 --seed $s --commands --friction-patches --payload-steps --torque-sampling instant --grf-sampling instant --out datasets/realistic_payload_run$s.csv"
  done
} | xargs -P "${JOBS:-1}" -L 1 "$B" simulate
