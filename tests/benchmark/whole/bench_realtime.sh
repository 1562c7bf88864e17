#!/usr/bin/env bash
# Real-time benchmark (figures, not a test; docs/real-time.md), inside a
# private network namespace: 16 training learners, real time, on this
# machine, for at least 3000 steps after the warm-up:
#   1. the pendulum good group at its 30 ms control period (time scale 1);
#   2. the half-cheetah good group at its 50 ms control period (time scale 1);
#   3. overload: the half-cheetah good group at time scale 3 (16.7 ms), where
#      training cannot keep up: the control loop must still meet its targets
#      while the achieved share of the updates falls, and the run says so;
#   4. case 1 with the pendulum as a plant process of its own (hbf-plant,
#      run.env = external, docs/plants.md) ticking at 30 ms on its clock.
# For each: p99 tick lateness, p99 observation-to-action latency, missed
# deadlines, and the achieved share of the configured updates (the worst
# member and the mean), against the targets (p99 lateness < 0.5 ms, p99
# latency < 3 ms, misses < 0.1 % of steps, share >= 95 %; in the overload
# case the share is expected to fall). Then where the CPU went, per process
# and scheduling policy (tests/benchmark/whole/thread_use.py). With
# --timeline each run is also recorded (hbf-logger, one more process on the
# machine) and taken apart step by step (step_timeline.py: when each member
# received the step and answered, and the slowest 1 % of the steps).
# Where the machine runs a DAMON memory monitor, the latency is also given
# apart for the ticks right after it ran and for all others (ticks.csv
# monitor_ran; docs/real-time.md, "The machine's memory monitor"), the former
# by how long before them hbf-sim woke the run (wakeup_lead_us), with what
# the wake-ups did (run.monitor_wakeup; `-- --run.monitor_wakeup false` to
# compare).
# Options after `--` go to every case's run_local.sh (an A/B of one key, e.g.
# `-- --ddpg.observation_steps 100000` for no training at all).
#
#   tests/benchmark/whole/bench_realtime.sh [--steps N] [--build-dir DIR]
#                                           [--only 1|2|3|4] [--timeline]
#                                           [-- RUN_LOCAL_OPTIONS...]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)
build="${HBF_BUILD_DIR:-$root/build}"
steps=3000
only=""
timeline=""
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --) shift; extra=("$@"); break ;;
    --steps) steps=$2; shift ;;
    --build-dir) build=$2; shift ;;
    --only) only=$2; shift ;;
    --timeline) timeline=1 ;;
    -h|--help) awk 'NR == 1 { next } /^#/ { sub(/^# ?/, ""); print; next } { exit }' "$0"; exit 0 ;;
    *) echo "bench_realtime.sh: unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done
if [ -z "${HBF_IN_NETNS:-}" ]; then
  exec "$root/tests/tools/run_in_netns.sh" "$0" --steps "$steps" --build-dir "$build" ${only:+--only "$only"} ${timeline:+--timeline} -- "${extra[@]}"
fi
export HBF_BUILD_DIR=$build
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
[ -n "${HBF_BENCH_KEEP:-}" ] && { trap - EXIT; echo "run folders kept in $out"; }

# The figures of one run, from its ticks.csv (the steps after the warm-up)
# and its summary (the members' achieved share of the updates).
figures() {
  local run=$1 warmup_step=$2
  python3 - "$run" "$warmup_step" <<'PY'
import csv, math, re, sys
run, warmup = sys.argv[1], int(sys.argv[2])
late, lat, missed, n = [], [], 0, 0
after_monitor, other = [], []  # latency split by the machine's memory monitor
# The ticks right after it ran, by how long before them hbf-sim woke the run
# (run.monitor_wakeup; ticks.csv wakeup_lead_us).
woken_early, woken_late = [], []
with open(run + "/ticks.csv") as f:
    for r in csv.DictReader(f):
        if int(r["step"]) < warmup:
            continue
        n += 1
        late.append(int(r["tick_late_us"]))
        if int(r["latency_us"]) < 0:
            missed += 1
        else:
            lat.append(int(r["latency_us"]))
        (after_monitor if r["monitor_ran"] == "1" else other).append(int(r["latency_us"]))
        if r["monitor_ran"] == "1":
            lead = int(r.get("wakeup_lead_us", "-1"))
            (woken_early if lead >= 4000 else woken_late).append(int(r["latency_us"]))
def q(x, p):
    if not x:
        return float("nan")
    x = sorted(x)
    return x[max(0, min(len(x), math.ceil(p * len(x))) - 1)]
summary = open(run + "/summary.txt").read()
shares = [float(s) for s in re.findall(r" (\d+)%", summary.split("per member:")[-1].splitlines()[0])]
print(f"ticks after the warm-up {n}")
print(f"p99 tick lateness {q(late, .99) / 1000:.3f} ms (max {max(late) / 1000:.3f} ms)  target < 0.5 ms: {'met' if q(late, .99) < 500 else 'MISSED'}")
print(f"p99 observation-to-action latency {q(lat, .99) / 1000:.3f} ms (p50 {q(lat, .5) / 1000:.3f} ms)  target < 3 ms: {'met' if q(lat, .99) < 3000 else 'MISSED'}")
print(f"missed deadlines {missed} ({100 * missed / max(1, n):.3f} %)  target < 0.1 %: {'met' if missed < 0.001 * n else 'MISSED'}")
if shares:
    print(f"achieved share of the configured updates: worst member {min(shares):.0f} %, mean {sum(shares) / len(shares):.1f} %  target >= 95 %: {'met' if min(shares) >= 95 else 'not met'}")
if after_monitor:
    # docs/real-time.md, "The machine's memory monitor".
    for name, x in (("right after the machine's memory monitor ran", after_monitor), ("the other ticks", other)):
        ok = [v for v in x if v >= 0]
        print(f"  {name}: {len(x)} ticks, latency p50 {q(ok, .5) / 1000:.3f} ms, p99 {q(ok, .99) / 1000:.3f} ms, max {max(ok, default=0) / 1000:.3f} ms, {len(x) - len(ok)} missed")
        if x is after_monitor and woken_early:
            for what, y in (("woken 4 ms or more before", woken_early), ("woken later or not (the sample reached into the tick)", woken_late)):
                ok = [v for v in y if v >= 0]
                print(f"    {what}: {len(y)} ticks, latency p50 {q(ok, .5) / 1000:.3f} ms, max {max(ok, default=0) / 1000:.3f} ms")
for line in summary.splitlines():
    if "could not keep up" in line:
        print("the run says: " + line.replace("[sim] ", ""))
PY
}

run_case() {
  local name=$1 config=$2 scale=$3
  shift 3  # further run_local.sh options
  local warmup
  warmup=$("$build/sim/hbf-sim" --check --config "$config" | awk -F' = ' '$1 == "observation_steps" { print $2; exit }')
  echo "== $name (time scale $scale, $steps steps after the $warmup-step warm-up)"
  # Where the CPU goes over the steps after the warm-up, less the last
  # 1000: ticks.csv grows an episode at a time (a half-cheetah episode is
  # 1000 steps), and the second sample must come before the run ends.
  local watcher=""
  if [ "$steps" -gt 1000 ]; then
    python3 "$root/tests/benchmark/whole/thread_use.py" window "$out/$name" \
      "$warmup" $((warmup + steps - 1000)) > "$out/$name.threads" 2>&1 &
    watcher=$!
  else
    echo "not measured: needs --steps above 1000" > "$out/$name.threads"
  fi
  "$root/launch_scripts/run_local.sh" "$config" --run.mode realtime \
    --run.time_scale "$scale" --run.steps $((warmup + steps)) \
    --run.test_interval 0 --run.out "$out/$name" --run.progress false \
    ${timeline:+--log} "$@" "${extra[@]}" > "$out/$name.log" 2>&1 || echo "(run exit code $?: see $out/$name/summary.txt)"
  [ -z "$watcher" ] || wait "$watcher" || true
  # The tick's line, and the machine's memory monitor's where one runs.
  grep -h "real time:" "$out/$name/logs/sim.log" | head -3 | grep -v "ticks, " | sed 's/^\[sim\] //'
  grep -h "real time:" "$out/$name/logs/learner_00.log" | head -1 | sed 's/^\[learner 0\] //'
  grep -h "direct receive:" "$out/$name/logs/sim.log" "$out/$name/logs/arbiter.log" \
    "$out/$name/logs/learner_00.log"
  figures "$out/$name" "$warmup"
  # What the wake-ups after the monitor's samples did (run.monitor_wakeup).
  grep -h "real time: hbf-sim w" "$out/$name/summary.txt" | sed 's/^\[sim\] real time: /  /' || true
  echo "thread use (CPU time, run-queue wait and context switches per step):"
  sed 's/^/  /' "$out/$name.threads"
  if [ -n "$timeline" ]; then
    echo "step timeline:"
    python3 "$root/tests/benchmark/whole/step_timeline.py" "$out/$name" \
      --warmup "$warmup" | sed 's/^/  /' || true
  fi
}

case "$only" in ""|1) run_case pendulum_good "$root/configs/pendulum/good.ini" 1 ;; esac
case "$only" in ""|2) run_case half_cheetah_good "$root/configs/half_cheetah/good.ini" 1 ;; esac
case "$only" in ""|3) run_case half_cheetah_overload "$root/configs/half_cheetah/good.ini" 3 ;; esac
case "$only" in ""|4) run_case pendulum_good_plant_process "$root/configs/pendulum/good.ini" 1 --plant pendulum ;; esac
