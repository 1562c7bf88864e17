#!/usr/bin/env bash
# Installs what is missing, builds hbf and runs its whole test suite.
#   launch_scripts/test.sh [ctest arguments...]
#   e.g. launch_scripts/test.sh -R Pendulum   (--help prints this)
# Two phases: first every test without the ctest label `timing`, in
# parallel (one job per core); then the `timing` tests (real-time runs,
# whose figures need the machine to themselves), one at a time. The ctest
# arguments apply to both. The last line counts both phases:
# "suite: N passed, M failed". Exit 0 only when no test failed.
set -euo pipefail
usage() { awk 'NR == 1 { next } /^#/ { sub(/^# ?/, ""); print; next } { exit }' "$0"; }
case "${1:-}" in -h|--help) usage; exit 0 ;; esac
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/launch_scripts/setup.sh"
cd "$root/build"
jobs=$(nproc 2>/dev/null || echo 2)
logs=$(mktemp -d)
trap 'rm -rf "$logs"' EXIT

# Runs phase NAME, saying WHAT it is, with its ctest arguments; its output
# also goes into $logs/NAME.
status=0
phase() {
  local name=$1 what=$2
  shift 2
  echo "test.sh: $what"
  ctest --output-on-failure "$@" 2>&1 | tee "$logs/$name" || status=1
}
phase 1-untimed "the tests without the label timing, $jobs at a time" -j"$jobs" -LE timing "$@"
phase 2-timing "the tests labelled timing, one at a time" -j1 -L timing "$@"

# ctest's "NN% tests passed, F tests failed out of T" of each phase.
passed=0 failed=0
for log in "$logs"/*; do
  line=$(grep -a -E '^[0-9]+% tests passed, [0-9]+ tests? failed out of [0-9]+' "$log" | tail -n 1 || true)
  [ -n "$line" ] || continue
  f=$(sed -E 's/.* ([0-9]+) tests? failed out of.*/\1/' <<<"$line")
  t=$(sed -E 's/.*out of ([0-9]+).*/\1/' <<<"$line")
  failed=$((failed + f))
  passed=$((passed + t - f))
done
echo "suite: $passed passed, $failed failed"
[ "$failed" -eq 0 ] || status=1
exit "$status"
