#!/usr/bin/env bash
# Runs one CI config and checks it against its baseline: exit 0 ok, 3 regression, 2 bad input.
# Usage: run_ci_config.sh BENCH CONFIG BASELINE OUT_DIR
set -euo pipefail
bench=$1 config=$2 baseline=$3 out=$4
if [ ! -f "$baseline" ]; then
  echo "no baseline $baseline for $config: create it with" >&2
  echo "  bench run --config $config --out $out && bench check --update --baseline $baseline --results $out/results.json --reason '...'" >&2
  exit 2
fi
rm -rf "$out"
"$bench" run --config "$config" --out "$out"
"$bench" check --baseline "$baseline" --results "$out/results.json"
