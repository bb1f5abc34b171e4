#!/usr/bin/env bash
# Nightly regression job: runs each experiment that has a committed baseline
# in results/baseline/<name>/summary.json and compares the metrics.
# Exit 0: no regression; 1: a regression (listed); 2: usage or input error.
#   scripts/nightly.sh [--tolerances FILE]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/bootstrap.sh"
"$root/scripts/build.sh"
cd "$root"
status=0
out="results/runs/nightly-$(date -u +%Y%m%dT%H%M%SZ)"
for base in results/baseline/*/summary.json; do
  [ -f "$base" ] || continue
  name="$(basename "$(dirname "$base")")"
  exp="scenes/experiments/$name.yaml"
  echo "nightly: $name"
  "$root/build/prunebench" run "$exp" --out "$out/$name"
  rc=0
  "$root/build/prunebench" compare "$base" "$out/$name/summary.json" "$@" || rc=$?
  [ $rc -gt $status ] && status=$rc
done
exit $status
