#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs an experiment.
#   scripts/run.sh [EXPERIMENT.yaml] [key=value ...] [--out DIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/bootstrap.sh"
"$root/scripts/build.sh"
cd "$root"
exec "$root/build/prunebench" run "$@"
