#!/usr/bin/env bash
# Configures (Release) and builds prunebench into build/. Used by run.sh and
# test.sh; safe to call repeatedly (incremental).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${PB_JOBS:-$(nproc)}"
if [ ! -f "$root/build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$root/build" -j "$jobs"
