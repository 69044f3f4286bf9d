#!/usr/bin/env bash
# Fuzz the dataset loader and the config parser with cargo-fuzz (libFuzzer), seeded from the
# bad-input corpus and the configs.   usage: fuzz/run.sh [seconds per target, default 300]
# Needs `cargo install cargo-fuzz`; on a stable toolchain RUSTC_BOOTSTRAP=1 lets it pass its -Z flags.
set -euo pipefail
cd "$(dirname "$0")"
secs=${1:-300}
mkdir -p corpus/dataset_csv corpus/config_toml
cp ../tests/bad_inputs/datasets/*.csv ../tests/bad_inputs/good/*.csv corpus/dataset_csv/ 2>/dev/null || true
rm -f corpus/dataset_csv/huge_header.csv
cp ../configs/*.toml corpus/config_toml/
export RUSTC_BOOTSTRAP=1
for t in dataset_csv config_toml; do
  cargo fuzz run -O -s none "$t" "corpus/$t" -- -max_total_time="$secs" -max_len=65536 -rss_limit_mb=4096 2>&1 | tee "fuzz-$t.log" | grep -E "^#[0-9]+ +DONE|Done [0-9]+ runs|crash|panicked" || true
done
