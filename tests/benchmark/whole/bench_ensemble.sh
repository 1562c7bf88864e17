#!/usr/bin/env bash
# Whole-ensemble benchmark (figures, not a test), inside a private network
# namespace:
#   1. the per-step overhead of messaging and arbitration alone: 16 pendulum
#      members that answer at once without training (learning off), without
#      and with the kernel-side channel filter (HBF_KERNEL_FILTER), then
#      with the filter and a run key (authenticated traffic: every message
#      signed and verified, docs/security.md);
#   2. environment steps per second of the 16-member good pendulum group,
#      training, after the 1000-step warm-up;
#   3. the compute bound of one step (bench_member_updates: every member's
#      update time measured alone x its updates per step / the cores) and the
#      ratio of the measured step time to it; and the same bound from the
#      members' own CPU time in updates during step 2 (learner_NN.csv).
#
#   tests/benchmark/whole/bench_ensemble.sh [--steps N] [--config FILE]
#                                           [--build-dir DIR] [--overhead-only]
#                                           [--auth-repeats R]
#   --overhead-only   stage 1 only
#   --auth-repeats R  stage 1's runs with the filter on: R without and R
#                     with a run key, alternating (default 1), and the mean
#                     of each
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)
build="${HBF_BUILD_DIR:-$root/build}"
steps=1500
overhead_only=()
auth_repeats=1
config="$root/configs/pendulum/good.ini"
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) steps=$2; shift ;;
    --config) config=$2; shift ;;
    --build-dir) build=$2; shift ;;
    --overhead-only) overhead_only=(--overhead-only) ;;
    --auth-repeats)
      [[ "${2:-}" =~ ^[1-9][0-9]*$ ]] || { echo "bench_ensemble.sh: --auth-repeats needs a positive whole number" >&2; exit 2; }
      auth_repeats=$2; shift ;;
    *) echo "bench_ensemble.sh: unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done
if [ -z "${HBF_IN_NETNS:-}" ]; then
  exec "$root/tests/tools/run_in_netns.sh" "$0" --steps "$steps" --config "$config" --build-dir "$build" \
    --auth-repeats "$auth_repeats" "${overhead_only[@]}"
fi
export HBF_BUILD_DIR=$build
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
[ -n "${HBF_BENCH_KEEP:-}" ] && trap - EXIT

# Seconds per step over the episodes of episodes.csv whose learning_steps
# exceed $2 (the warm-up), learning and test steps alike.
per_step() {
  awk -F, -v after="$2" 'NR > 1 {
      if ($7 > after) { if (!started) { t0 = prev; started = 1 } n += $3; t1 = $8 }
      prev = $8 }
    END { if (n > 0) printf "%.3f %d\n", 1000 * (t1 - t0) / n, n; else print "nan 0" }' "$1"
}

n=$("$build/sim/hbf-sim" --check --config "$config" | awk -F' = ' '$1 == "members" { print $2 }')
off_args=()
for m in $(seq 0 $((n - 1))); do off_args+=(--member.$m.learning false); done

echo "== 1. messaging + arbitration, $n members answering at once (learning off)"
# Without the kernel-side channel filter (docs/protocol.md), then with it,
# without and with a run key, alternating --auth-repeats times.
HBF_KERNEL_FILTER=0 "$root/launch_scripts/run_local.sh" "$config" --run.steps 2000 \
  --run.out "$out/overhead0" --run.progress false "${off_args[@]}" \
  > "$out/overhead0.log" 2>&1
read -r ms count < <(per_step "$out/overhead0/episodes.csv" 0)
echo "overhead (kernel filter off): $ms ms per step over $count steps"
"$build/common/hbf-keygen" "$out/run.key" > /dev/null
plain_ms=() auth_ms=()
for r in $(seq 1 "$auth_repeats"); do
  HBF_KERNEL_FILTER=1 "$root/launch_scripts/run_local.sh" "$config" --run.steps 2000 \
    --run.out "$out/overhead1_$r" --run.progress false "${off_args[@]}" \
    > "$out/overhead1_$r.log" 2>&1
  read -r ms count < <(per_step "$out/overhead1_$r/episodes.csv" 0)
  plain_ms+=("$ms")
  echo "overhead (kernel filter on): $ms ms per step over $count steps"
  HBF_KERNEL_FILTER=1 "$root/launch_scripts/run_local.sh" "$config" --run.steps 2000 --key-file "$out/run.key" \
    --run.out "$out/overhead_auth_$r" --run.progress false "${off_args[@]}" \
    > "$out/overhead_auth_$r.log" 2>&1
  read -r ms count < <(per_step "$out/overhead_auth_$r/episodes.csv" 0)
  auth_ms+=("$ms")
  echo "overhead (kernel filter on, authenticated): $ms ms per step over $count steps"
done
if [ "$auth_repeats" -gt 1 ]; then
  mean() { printf '%s\n' "$@" | awk '{ s += $1 } END { printf "%.3f", s / NR }'; }
  echo "mean over $auth_repeats runs each: $(mean "${plain_ms[@]}") ms without a key, $(mean "${auth_ms[@]}") ms with one"
fi
[ "${#overhead_only[@]}" -gt 0 ] && exit 0

echo "== 2. $n training members ($(basename "$config")), after the warm-up"
"$root/launch_scripts/run_local.sh" "$config" --run.steps $((1000 + steps)) \
  --run.out "$out/full" --run.progress false > "$out/full.log" 2>&1
read -r full_ms full_count < <(per_step "$out/full/episodes.csv" 1000)
echo "training: $full_ms ms per step over $full_count steps ($(awk -v m="$full_ms" 'BEGIN { printf "%.1f", 1000 / m }') steps/s)"

echo "== 3. compute bound"
cores=$(nproc)
"$build/tests/benchmark/whole/bench_member_updates" --config "$config" --cores "$cores" | tee "$out/bound.txt"
bound=$(awk '/compute bound/ { print $6 }' "$out/bound.txt")
awk -v f="$full_ms" -v b="$bound" 'BEGIN { printf "measured / bound = %.2f (target <= 1.25)\n", f / b }'
# The same bound from the run itself: the CPU time the members' threads
# spent in updates during stage 2's window (learner_NN.csv update_cpu_us),
# per step, over the cores. It includes what running 16 learners side by
# side costs each update (caches), and excludes messaging and scheduling.
in_run=$(python3 - "$out/full" 1000 "$cores" <<'PY'
import csv, glob, sys
run, after, cores = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
episodes = list(csv.DictReader(open(run + "/episodes.csv")))
window = {int(r["episode"]) for r in episodes if int(r["learning_steps"]) > after}
steps = sum(int(r["steps"]) for r in episodes if int(r["episode"]) in window)
cpu_us = 0.0
for name in glob.glob(run + "/learner_*.csv"):
    for r in csv.DictReader(open(name)):
        if int(r["episode"]) in window:
            cpu_us += int(r["updates"]) * float(r["update_cpu_us"])
print("%.3f" % (cpu_us / 1000 / cores / steps))
PY
)
echo "in-run compute bound (update CPU time of the members in stage 2): $in_run ms per step on $cores cores"
awk -v f="$full_ms" -v b="$in_run" 'BEGIN { printf "measured / in-run bound = %.2f\n", f / b }'
