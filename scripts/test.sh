#!/usr/bin/env bash
# Installs what is missing, builds, runs every test, then a smoke run of
# `prunebench run` whose summary is checked.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/bootstrap.sh"
"$root/scripts/build.sh"
cd "$root/build"
ctest --output-on-failure -j "${PB_JOBS:-2}"

echo "smoke run: scenes/experiments/smoke.yaml"
cd "$root"
out="$(mktemp -d)/smoke"
"$root/build/prunebench" run scenes/experiments/smoke.yaml --out "$out"
"$root/scripts/check_summary.py" "$out/summary.json" --min cut_precision=0.95 --min cut_recall=0.95 \
  --max cut_error_mm_median=3.0
rm -rf "$(dirname "$out")"
