#!/usr/bin/env bash
# Whole-run checkpoint benchmark (figures, not a test; docs/resume.md),
# inside a private network namespace: for the pendulum and the half-cheetah
# good groups (16 members), a short lockstep run that writes a set after
# every learning episode, then
#   - the size of a set: each kind of part, the whole set, and the shared
#     transition record per 100 000 transitions (from its record size);
#   - how long each set paused the run (hbf-sim's "checkpoint set S written
#     ... in X s" lines): mean and max over the run's sets.
#
#   tests/benchmark/whole/bench_checkpoint.sh [--episodes N] [--build-dir DIR]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)
build="${HBF_BUILD_DIR:-$root/build}"
episodes=6
while [ $# -gt 0 ]; do
  case "$1" in
    --episodes) episodes=$2; shift ;;
    --build-dir) build=$2; shift ;;
    *) echo "bench_checkpoint.sh: unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done
[[ "$episodes" =~ ^[1-9][0-9]*$ ]] || { echo "bench_checkpoint.sh: --episodes needs a positive whole number" >&2; exit 2; }
if [ -z "${HBF_IN_NETNS:-}" ]; then
  exec "$root/tests/tools/run_in_netns.sh" "$0" --episodes "$episodes" --build-dir "$build"
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "bench_checkpoint.sh: $(date -u +%Y-%m-%dT%H:%MZ), $(nproc) CPUs, $episodes learning episodes per group"
for group in pendulum half_cheetah; do
  case "$group" in
    pendulum) steps=$((episodes * 100)); transition_bytes=$((4 * (2 * 3 + 1) + 9)) ;;
    half_cheetah) steps=$((episodes * 1000)); transition_bytes=$((4 * (2 * 17 + 6) + 9)) ;;
  esac
  out="$work/$group"
  HBF_BUILD_DIR="$build" "$root/launch_scripts/run_local.sh" "$root/configs/$group/good.ini" \
    --run.steps "$steps" --run.test_interval 1000 --run.checkpoint_every_episodes 1 \
    --run.progress false --run.out "$out" >"$work/$group.log" 2>&1 || {
      echo "bench_checkpoint.sh: the $group run failed:"; tail -20 "$work/$group.log"; exit 1; }
  set_file=$(ls "$out/resume"/set_*.manifest | tail -n 1)
  set=$(basename "$set_file" .manifest)
  awk -v group="$group" -v per="$transition_bytes" '
    $1 == "file" { bytes += $3; n++
                   if ($2 ~ /^member_/) { member += $3; members++ }
                   else if ($2 ~ /^sim/) sim = $3; else arbiter = $3 }
    END { printf "%s: a set holds %d files, %.1f MB: %d member parts of %.2f MB on average, the sim %d B, the arbiter %d B; the record grows by %d B per transition (%.1f MB per 100 000)\n",
                 group, n, bytes / 1e6, members, member / members / 1e6, sim, arbiter, per, per * 1e5 / 1e6 }' "$set_file"
  grep -a "checkpoint set .* written" "$out/logs/sim.log" | sed -E 's/.* in ([0-9.]+) s$/\1/' |
    awk -v group="$group" '{ s += $1; if ($1 > m) m = $1; n++ }
      END { printf "%s: %d sets paused the run for %.3f s on average, %.3f s at most\n", group, n, s / n, m }'
done
