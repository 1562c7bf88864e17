#!/usr/bin/env bash
# Installs what is missing, builds hbf and runs its whole test suite.
#   launch_scripts/test.sh [ctest arguments...]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/launch_scripts/setup.sh"
cd "$root/build"
jobs=$(nproc 2>/dev/null || echo 2)
ctest --output-on-failure -j"$jobs" "$@"
