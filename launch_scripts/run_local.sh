#!/usr/bin/env bash
# Starts a whole hbf run on this machine: hbf-arbiter, the N hbf-learner
# processes, optionally lcm-logger, and hbf-sim; each process's output goes
# to <run folder>/logs/.
#
#   launch_scripts/run_local.sh CONFIG.ini [CONFIG.ini ...] [options]
#                               [--section.key value ...]
#   launch_scripts/run_local.sh --resume RUN_FOLDER [options]
# options:
#   --resume RUN     continue the stopped, failed or killed run in folder RUN
#                    from its newest checkpoint set (docs/resume.md): the
#                    same configuration (only --port, --ttl, --key-file and
#                    the lcm keys may change), its files appended to
#   --log            record every channel into <run>/run.lcmlog (hbf-logger)
#   --port P         LCM port of the run (default: a free one in 7700-7799; the tests lock 7800-7999)
#   --ttl 0|1        0 = this host only (default); 1 = learners on the LAN
#                    (needs --key-file, or --insecure)
#   --key-file FILE  run key (hbf-keygen FILE): every process signs and
#                    checks every message (lcm.key_file; docs/security.md)
#   --insecure       a ttl=1 run without a key (lcm.insecure; isolated
#                    networks only, every process warns)
#   --plant ENV      the environment as a plant process of its own:
#                    starts hbf-plant --env ENV and runs with run.env =
#                    external (docs/plants.md)
#   --plant-cmd CMD  a plant of your own: runs the shell command CMD with
#                    the run's URL in LCM_DEFAULT_URL (which LCM in every
#                    language reads), run.env = external
#   --members A-B    start only these members here (others may join from
#                    another machine with run_members.sh)
#   --no-restart     a learner that dies stays dead (default: restarted
#                    from its newest checkpoint, see --max-restarts)
#   --max-restarts N restarts of each learner, after 1, 2, 4, ... s
#                    (default 3; docs/resume.md, "Self-healing members")
#   --strict         a failing learner or logger stops the whole run
#                    (default: the run goes on without it and the exit code
#                    says so)
#   --build-dir DIR  where hbf was built (default: ./build)
# Any --section.key value (e.g. --run.steps 5000) overrides the config.
#
# Exit codes: 0 the run completed and every process exited cleanly;
# 1 the run failed (the sim or the arbiter failed or was lost, or with
#   --strict a learner failed);
# 2 bad configuration or arguments; 3 stopped (Ctrl-C / SIGTERM);
# 4 the run completed, but a learner failed during it, members (also of
#   other hosts) were lost for part of it or a real-time run skipped more
#   ticks than run.max_skipped_ticks (hbf-sim exit code 4, the status says
#   what), the logger died (the log is incomplete), or a process exited
#   with an error after it (e.g. a learner whose final checkpoint could not
#   be written: the status says so too); said on stderr and at the end of
#   summary.txt.
set -uo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="${HBF_BUILD_DIR:-$root/build}"
log=0
port=""
ttl=0
members=""
strict=0
plant=""
plant_cmd=""
sim_args=()
resume=""
max_restarts=3

usage() { awk 'NR == 1 { next } /^#/ { sub(/^# ?/, ""); print; next } { exit }' "$0"; }
die() { echo "run_local.sh: $*" >&2; exit 2; }

while [ $# -gt 0 ]; do
  case "$1" in
    --log) log=1 ;;
    --resume) [ $# -ge 2 ] || die "--resume needs a run folder"; resume=$2; shift ;;
    --port) [ $# -ge 2 ] || die "--port needs a value"; port=$2; shift ;;
    --ttl) [ $# -ge 2 ] || die "--ttl needs a value"; ttl=$2; shift ;;
    --key-file) [ $# -ge 2 ] || die "--key-file needs a value"; sim_args+=(--lcm.key_file "$2"); shift ;;
    --insecure) sim_args+=(--lcm.insecure true) ;;
    --members) [ $# -ge 2 ] || die "--members needs a value"; members=$2; shift ;;
    --plant) [ $# -ge 2 ] || die "--plant needs a value"; plant=$2; shift ;;
    --plant-cmd) [ $# -ge 2 ] || die "--plant-cmd needs a value"; plant_cmd=$2; shift ;;
    --strict) strict=1 ;;
    --no-restart) max_restarts=0 ;;
    --max-restarts) [ $# -ge 2 ] || die "--max-restarts needs a value"; max_restarts=$2; shift ;;
    --build-dir) [ $# -ge 2 ] || die "--build-dir needs a value"; build_dir=$2; shift ;;
    -h|--help) usage; exit 0 ;;
    --*.*=*) sim_args+=("${1%%=*}" "${1#*=}") ;;
    --*.*) [ $# -ge 2 ] || die "$1 needs a value"; sim_args+=("$1" "$2"); shift ;;
    --*) die "unknown option '$1' (try --help)" ;;
    *) [ -f "$1" ] || die "config file '$1' not found"; sim_args+=(--config "$1") ;;
  esac
  shift
done
case "$ttl" in 0|1) ;; *) die "--ttl must be 0 or 1, not '$ttl'" ;; esac
[[ "$max_restarts" =~ ^[0-9]+$ ]] && [ "$max_restarts" -le 100 ] || die "--max-restarts must be 0..100, not '$max_restarts'"
if [ -n "$resume" ]; then
  [ -d "$resume" ] || die "--resume $resume: no such folder"
  for a in "${sim_args[@]}"; do
    [ "$a" = --config ] && die "--resume takes the run's own configuration ($resume/config.ini); give no config file"
  done
  resume=${resume%/}
  sim_args=(--resume "$resume" "${sim_args[@]}")
fi

for b in sim/hbf-sim arbiter/hbf-arbiter learner/hbf-learner common/hbf-logger; do
  [ -x "$build_dir/$b" ] || { echo "run_local.sh: $build_dir/$b is missing: build first (launch_scripts/setup.sh)" >&2; exit 1; }
done
sim_bin="$build_dir/sim/hbf-sim"
[ -n "$plant" ] && [ -n "$plant_cmd" ] && die "--plant and --plant-cmd exclude each other"
[ -n "$plant_cmd" ] && sim_args+=(--run.env external)
if [ -n "$plant" ]; then
  [ -x "$build_dir/plant/hbf-plant" ] || { echo "run_local.sh: $build_dir/plant/hbf-plant is missing: build first (launch_scripts/setup.sh)" >&2; exit 1; }
  case " pendulum cart_pole cart_double_pole half_cheetah " in
    *" $plant "*) ;;
    *) die "--plant $plant: not a built-in environment (pendulum, cart_pole, cart_double_pole, half_cheetah)" ;;
  esac
  sim_args+=(--run.env external --plant.name "$plant")
fi

# A port of our own, held for the run's lifetime (concurrent runs on one host
# must not hear each other: LCM 1.3.1 isolates runs by port, not by group).
lock_dir="${TMPDIR:-/tmp}/hbf-ports"
mkdir -p "$lock_dir"
take_port() {
  exec 9>"$lock_dir/$1.lock" || return 1
  flock -n 9
}
if [ -n "$port" ]; then
  [[ "$port" =~ ^[0-9]+$ ]] && [ "$port" -ge 1024 ] && [ "$port" -le 65535 ] || die "--port must be 1024..65535"
  take_port "$port" || die "port $port is in use by another hbf run on this host"
else
  for _ in $(seq 1 300); do
    candidate=$((7700 + RANDOM % 100))
    if take_port "$candidate"; then port=$candidate; break; fi
  done
  [ -n "$port" ] || { echo "run_local.sh: no free port in 7700-7799" >&2; exit 1; }
fi
url="udpm://239.255.76.67:$port?ttl=$ttl"

# Validate the whole configuration before anything starts.
run_id=$(( ($(od -An -N4 -tu4 /dev/urandom) << 28) + $(od -An -N4 -tu4 /dev/urandom) + 1 ))
has_key() { local k; for k in "${sim_args[@]}"; do [ "$k" = "$1" ] && return 0; done; return 1; }
[ -n "$resume" ] || has_key --run.run_id || sim_args+=(--run.run_id "$run_id")
has_key --lcm.url || sim_args+=(--lcm.url "$url")
effective=$("$sim_bin" --check "${sim_args[@]}") || exit 2
value() {  # value SECTION KEY: from the effective configuration
  awk -v s="[$1]" -v k="$2" '
    /^\[/ { in_s = ($0 == s); next }
    in_s && $1 == k { sub(/^[^=]*= */, ""); print; exit }' <<<"$effective"
}
run_id=$(value run run_id)
url=$(value lcm url)
n=$(value run members)
env_name=$(value run env)
peer_timeout=$(value run peer_timeout_s)
# The run key (or the opt-out) goes to every process of the run.
auth=()
key_file=$(value lcm key_file)
[ -n "$key_file" ] && auth+=(--key-file "$key_file")
[ "$(value lcm insecure)" = true ] && auth+=(--insecure)
timer_pid=""
if [ -n "$resume" ]; then
  out=$resume
elif ! has_key --run.out; then
  out="runs/$env_name-$(date +%Y%m%d-%H%M%S)-$run_id"
  sim_args+=(--run.out "$out")
else
  out=$(value run out)
fi
if [ -z "$resume" ] && [ -e "$out/status" ]; then
  echo "run_local.sh: $out already holds a run; choose another --run.out" >&2
  exit 2
fi
mkdir -p "$out/logs" || exit 1
if [ -n "$resume" ]; then
  # The logs of the earlier parts stay: logs/part_K/ for the K-th.
  part=1
  while [ -e "$out/logs/part_$part" ]; do part=$((part + 1)); done
  mkdir -p "$out/logs/part_$part" && find "$out/logs" -maxdepth 1 -type f -exec mv {} "$out/logs/part_$part/" \;
fi

first=0; last=$((n - 1))
if [ -n "$members" ]; then
  [[ "$members" =~ ^([0-9]+)-([0-9]+)$ ]] || [[ "$members" =~ ^([0-9]+)$ ]] || die "--members must be A-B or A"
  first=${BASH_REMATCH[1]}; last=${BASH_REMATCH[2]:-$first}
  [ "$first" -le "$last" ] && [ "$last" -lt "$n" ] || die "--members $members: the run has members 0-$((n - 1))"
fi

# LCM needs a multicast route (a machine without networking, a container).
if ! ip route get 239.255.76.67 >/dev/null 2>&1; then
  echo "run_local.sh: no route for multicast; for a host-only run add one on loopback:" >&2
  echo "  ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo" >&2
  exit 1
fi

pids=(); names=()
start() {  # start NAME LOG COMMAND...
  local name=$1 logfile=$2; shift 2
  "$@" >"$logfile" 2>&1 &
  pids+=($!); names+=("$name")
}
plant_group=""
# Stops the plant (--plant-cmd: its whole process group).
stop_plant() {
  local i
  for i in "${!pids[@]}"; do
    [ "${names[$i]}" = plant ] || continue
    if [ -n "$plant_group" ]; then kill -TERM -- "-$plant_group" 2>/dev/null; else kill -TERM "${pids[$i]}" 2>/dev/null; fi
  done
}
stop_all() {
  local p
  stop_plant
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for _ in $(seq 1 100); do
    local alive=0
    for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ "$alive" -eq 0 ] && return
    sleep 0.1
  done
  [ -n "$plant_group" ] && kill -KILL -- "-$plant_group" 2>/dev/null
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
}
stopped=0  # stop signals this script got (Ctrl-C, SIGTERM)
trap 'stopped=$((stopped + 1))' INT TERM

# Why process NAME ended with exit code CODE: for a signal, which; else the
# last line of its log that says "failed: " (each process prints one, e.g.
# "[learner 3] failed: final checkpoint could not be written: cannot write
# '...': No space left on device"), or where to look.
why() {
  local file line
  if [ "$2" -gt 128 ]; then echo "killed by signal $(($2 - 128))"; return; fi
  case "$1" in
    learner*) file=$(printf '%s/logs/learner_%02d.log' "$out" "${1#learner }") ;;
    *) file="$out/logs/$1.log" ;;
  esac
  line=$(grep -a 'failed: ' "$file" 2>/dev/null | tail -n 1)
  if [ -n "$line" ]; then echo "$line"; else echo "no reason in $file"; fi
}
declare -A exit_code_of=()  # NAME -> exit code, of those that failed
# Why learner ROLE, which exited with CODE, failed, when the one thing that
# failed was its final checkpoint (it took part in the run to its end):
# what could not be written; "" for any other failure.
final_checkpoint_failure() {
  local line
  line=$(why "$1" "$2")
  case "$line" in
    *"failed: final checkpoint could not be written: "*)
      echo "${line##*"failed: final checkpoint could not be written: "}" ;;
  esac
}
# Says MESSAGE on stderr and adds it to summary.txt, so that the summary
# of a completed run tells what went wrong after the sim wrote it.
note() {
  echo "run_local.sh: $*" >&2
  if [ -f "$out/summary.txt" ] && ! echo "[run_local.sh] $*" >>"$out/summary.txt" 2>/dev/null; then
    echo "run_local.sh: cannot add this to $out/summary.txt" >&2
  fi
}
# Writes the status line $1 for the sim, which could not: atomically, or on
# a full disk in place (the status file already holds the space).
write_status() {
  if { echo "$1" >"$out/status.tmp" && mv "$out/status.tmp" "$out/status"; } 2>/dev/null; then
    return 0
  fi
  rm -f "$out/status.tmp"
  if { printf '%s\n' "$1" 1<>"$out/status" && truncate -s $((${#1} + 1)) "$out/status"; } 2>/dev/null; then
    return 0
  fi
  echo "run_local.sh: cannot write $out/status either; it may still say '$(cat "$out/status" 2>/dev/null)'" >&2
  return 1
}

if [ -n "$resume" ]; then
  echo "run_local.sh: resuming run $run_id ($n members of $env_name) in $out, on $url"
else
  echo "run_local.sh: run $run_id, $n members of $env_name, on $url"
fi
echo "run_local.sh: run folder $out (process output in $out/logs/)"
lcmlog=run.lcmlog
[ -n "$resume" ] && lcmlog="run.part_$((part + 1)).lcmlog"  # part 1 is run.lcmlog
if [ "$log" -eq 1 ]; then
  # hbf-logger, not Debian's lcm-logger: see docs/running.md, "Logging".
  start logger "$out/logs/logger.log" "$build_dir/common/hbf-logger" --lcm-url "$url" "${auth[@]}" --output "$out/$lcmlog"
fi
if [ -n "$plant" ]; then
  plant_args=(--env "$plant" --lcm-url "$url" "${auth[@]}")
  [ "$(value run grl_compat)" = true ] && plant_args+=(--grl-compat)
  model=$(value run half_cheetah_model)
  [ -n "$model" ] && plant_args+=(--model "$model")
  [ "$(value run realtime_priority)" = false ] && plant_args+=(--no-realtime-priority)
  start plant "$out/logs/plant.log" "$build_dir/plant/hbf-plant" "${plant_args[@]}"
elif [ -n "$plant_cmd" ]; then
  # A session of its own: a stop reaches every process of the command
  # (a compound command's bash would otherwise take it alone).
  start plant "$out/logs/plant.log" setsid env LCM_DEFAULT_URL="$url" bash -c "$plant_cmd"
  plant_group=${pids[-1]}
fi
start arbiter "$out/logs/arbiter.log" "$build_dir/arbiter/hbf-arbiter" --lcm-url "$url" "${auth[@]}" --run-id "$run_id" --out "$out"
# --rejoin-timeout 0: these members share the host with hbf-sim, and this
# script sees the sim end; members of other hosts wait for a lost sim.
learner_log() { printf '%s/logs/learner_%02d.log' "$out" "$1"; }
for m in $(seq "$first" "$last"); do
  start "learner $m" "$(learner_log "$m")" \
    "$build_dir/learner/hbf-learner" --member "$m" --lcm-url "$url" "${auth[@]}" --run-id "$run_id" --out "$out" --rejoin-timeout 0
done
declare -A restarts_of=()   # member -> restarts so far
declare -A restart_why=()   # member -> why it died, each time
# Restarts learner M (which died: $2 says how) after a back-off of 1, 2,
# 4, ... s, from its newest checkpoint (--resume), its output appended to
# its log. Returns 1 when it has no restart left.
restart_learner() {
  local m=$1 how=$2 k delay
  k=${restarts_of[$m]:-0}
  [ "$k" -lt "$max_restarts" ] || return 1
  k=$((k + 1)); restarts_of[$m]=$k
  restart_why[$m]="${restart_why[$m]:+${restart_why[$m]}; }$how"
  delay=$((1 << (k - 1)))
  echo "run_local.sh: learner $m $how; restarting it in $delay s from its newest checkpoint (restart $k of $max_restarts)" >&2
  echo "=== run_local.sh: restart $k of learner $m at $(date +%H:%M:%S), after a back-off of $delay s ===" >>"$(learner_log "$m")"
  ( sleep "$delay"
    exec "$build_dir/learner/hbf-learner" --member "$m" --lcm-url "$url" "${auth[@]}" --run-id "$run_id" --out "$out" --rejoin-timeout 0 --resume
  ) >>"$(learner_log "$m")" 2>&1 &
  pids+=($!); names+=("learner $m")
}
# tee ignores SIGINT, so Ctrl-C cannot cut off the sim's last words.
"$sim_bin" "${sim_args[@]}" 2> >(trap '' INT TERM; exec tee "$out/logs/sim.log" >&2) &
sim_pid=$!

# Watch the group until the sim ends.
sim_code=""
group_failed=0
peer_stopped=0
logger_lost=""
failed_members=()
stopped_members=()
late_failures=()  # NAME:CODE of processes that failed at their end
# Stops the sim after SECONDS unless it ended by then (kill "$timer_pid").
# The timer holds none of this script's output open: whoever reads it sees
# its end when the script ends, not when the timer would have.
stop_sim_after() {
  [ -n "$timer_pid" ] && return
  ( trap 'kill "$sleeper" 2>/dev/null; exit 0' TERM
    sleep "$1" & sleeper=$!
    wait "$sleeper" && kill -TERM "$sim_pid" 2>/dev/null ) >/dev/null 2>&1 </dev/null &
  timer_pid=$!
}
role_of() { local i; for i in "${!pids[@]}"; do [ "${pids[$i]}" = "$1" ] && { echo "${names[$i]}"; return; }; done; }
forget() { local i; for i in "${!pids[@]}"; do [ "${pids[$i]}" = "$1" ] && { unset 'pids[i]' 'names[i]'; pids=("${pids[@]}"); names=("${names[@]}"); return; }; done; }
forwarded=0
while [ -z "$sim_code" ]; do
  if [ "$stopped" -gt 0 ]; then
    # Each new stop goes to hbf-sim (which got a terminal's Ctrl-C itself
    # too: it takes signals within a second as one). The first lets the
    # episode in progress end with a whole-run set, the others following
    # it; a second one stops at once (docs/resume.md, "Stopping a run").
    if [ "$stopped" -gt "$forwarded" ]; then
      kill -INT "$sim_pid" 2>/dev/null
      forwarded=$stopped
    fi
    wait "$sim_pid"; code=$?
    # A wait cut short by another signal: the sim still runs.
    [ "$code" -gt 128 ] && kill -0 "$sim_pid" 2>/dev/null && continue
    sim_code=$code
    break
  fi
  done_pid=""
  # (bash would print "Killed" for a member killed by SIGKILL; this script
  # says what happened itself.)
  wait -n -p done_pid "$sim_pid" "${pids[@]}" 2>/dev/null
  code=$?
  if [ -z "${done_pid:-}" ]; then
    # Interrupted by a signal, or (127) nothing left to wait for: then the
    # sim is gone too.
    [ "$code" -eq 127 ] && { wait "$sim_pid"; sim_code=$?; break; }
    continue
  fi
  if [ "$done_pid" = "$sim_pid" ]; then sim_code=$code; break; fi
  role=$(role_of "$done_pid"); forget "$done_pid"
  if [ "$code" -ne 0 ]; then
    exit_code_of[$role]=$code; echo "run_local.sh: $role: $(why "$role" "$code")" >&2
    case "$role" in
      learner*)
        if [ "$code" -eq 3 ]; then
          # Stopped by a signal: part of a Ctrl-C of the whole group (then
          # the sim ends stopped too, and this is no failure) or of this
          # member alone (then the run goes on without it and says so).
          echo "run_local.sh: $role was stopped (code 3); the run goes on without it unless the whole run is stopping" >&2
          stopped_members+=("${role#learner }")
          continue
        fi
        if [ -n "$(final_checkpoint_failure "$role" "$code")" ]; then
          # It ended on the run's end before hbf-sim did: a failure at its
          # end, not during the run.
          late_failures+=("$role:$code")
          continue
        fi
        # Bad input (code 2) would only fail again; a learner whose run is
        # gone (it ended before it started, or is ending) would only wait.
        if [ "$code" -ne 2 ] && [ "$stopped" -eq 0 ] && kill -0 "$sim_pid" 2>/dev/null &&
           ! tail -n 5 "$(learner_log "${role#learner }")" 2>/dev/null |
             grep -aqE 'sim lost: |is ending: nothing to join|no run announced within|ended before it started'; then
          how="exited with code $code"
          [ "$code" -gt 128 ] && how="was killed by signal $((code - 128))"
          restart_learner "${role#learner }" "$how" && { unset 'exit_code_of[$role]'; continue; }
        fi
        echo "run_local.sh: $role exited with code $code (see its log); the run goes on without it" >&2
        failed_members+=("${role#learner }")
        if [ "$strict" -eq 1 ]; then group_failed=1; kill -TERM "$sim_pid" 2>/dev/null; fi ;;
      arbiter)
        # hbf-sim notices a lost arbiter by itself within run.peer_timeout_s
        # and records why ("failed: arbiter lost ..."); stop it if it does not.
        echo "run_local.sh: arbiter exited with code $code; hbf-sim ends the run within run.peer_timeout_s = $peer_timeout s" >&2
        # Code 3 is a stop by a signal: whether the run failed or was
        # stopped is then the sim's word (a Ctrl-C reaches the arbiter
        # first as often as not).
        if [ "$code" -eq 3 ]; then peer_stopped=1; else group_failed=1; fi
        stop_sim_after "$(awk -v t="$peer_timeout" 'BEGIN { print int(t) + 10 }')" ;;
      plant)
        # As the arbiter: hbf-sim notices a lost plant within
        # plant.timeout_s and records why; stop it if it does not.
        echo "run_local.sh: plant exited with code $code; hbf-sim ends the run within plant.timeout_s" >&2
        if [ "$code" -eq 3 ]; then peer_stopped=1; else group_failed=1; fi
        stop_sim_after "$(awk -v t="$(value plant timeout_s)" 'BEGIN { print int(t) + 10 }')" ;;
      logger)
        # The run itself is not harmed: it goes on without a log (unless
        # --strict), and the end says the log is incomplete.
        how="exited with code $code"
        [ "$code" -gt 128 ] && how="was killed by signal $((code - 128))"
        logger_lost="hbf-logger $how at $(date +%H:%M:%S); $out/$lcmlog holds the events until then (hbf-arbiter-offline reads its whole events and says where it is cut)"
        if [ "$strict" -eq 1 ]; then
          echo "run_local.sh: $logger_lost; stopping the run (--strict)" >&2
          group_failed=1
          kill -TERM "$sim_pid" 2>/dev/null
        else
          echo "run_local.sh: $logger_lost; the run goes on without a log" >&2
        fi ;;
      *)
        echo "run_local.sh: $role exited with code $code; stopping the run" >&2
        group_failed=1
        kill -TERM "$sim_pid" 2>/dev/null ;;
    esac
  fi
done

[ -n "$timer_pid" ] && kill "$timer_pid" 2>/dev/null
# hbf-sim killed (or crashed) before it could say so: the status must not
# keep saying "running".
case "$sim_code" in
  0|2|3|4|130) ;;
  *)
    if [ "$(cat "$out/status" 2>/dev/null)" = running ]; then
      how="exited with code $sim_code"
      [ "$sim_code" -gt 128 ] && how="was killed by signal $((sim_code - 128))"
      write_status "failed: hbf-sim $how"
      echo "run_local.sh: hbf-sim $how; the run failed" >&2
    fi ;;
esac
# The others end on the sim's run-end message; give them time to write,
# then stop the logger (which never ends by itself).
others_code=0
[ "${#late_failures[@]}" -gt 0 ] && others_code=1
plant_stopped=0
for tick in $(seq 1 300); do
  alive=0
  for i in "${!pids[@]}"; do
    [ "${names[$i]}" = logger ] && continue
    if [ "${names[$i]}" = plant ] && [ "$tick" -eq 20 ] && kill -0 "${pids[$i]}" 2>/dev/null; then
      # A plant ends on the sim's stop command; one that never joined, or
      # serves runs on, gets no stop: two seconds after the sim, this is.
      stop_plant; plant_stopped=1
    fi
    kill -0 "${pids[$i]}" 2>/dev/null && alive=1
  done
  [ "$alive" -eq 0 ] && break
  sleep 0.1
done
stop_all
for i in "${!pids[@]}"; do
  wait "${pids[$i]}"; c=$?
  # A plant stopped here ends with a signal's code: that is no failure.
  [ "${names[$i]}" = plant ] && [ "$plant_stopped" -eq 1 ] && { [ "$c" -eq 3 ] || [ "$c" -eq 143 ]; } && continue
  # After a stop, exit code 3 (stopped by a signal) is the expected one.
  if [ "$c" -ne 0 ] && ! { [ "$c" -eq 3 ] && [ "$sim_code" -eq 3 ]; }; then
    echo "run_local.sh: ${names[$i]} exited with code $c after the run: $(why "${names[$i]}" "$c")" >&2
    late_failures+=("${names[$i]}:$c")
    others_code=1
  fi
done

# Members that were restarted, in the summary (they were missing while they
# were down: the sim's summary counts the steps).
for m in "${!restarts_of[@]}"; do
  k=${restarts_of[$m]}
  note "learner $m was restarted $k time$([ "$k" -eq 1 ] || echo s) (${restart_why[$m]})"
done

# The figures of the run (python/hbf-plot; docs/running.md, "Figures"),
# for every run whose sim wrote its summary. A plot that fails is said (on
# stderr and in summary.txt) but changes no exit code.
if [ -f "$out/summary.txt" ]; then
  if plot_output=$("$root/python/hbf-plot" "$out" 2>&1); then
    echo "run_local.sh: figures: $(grep -a '^\[hbf-plot\] figures:' "$out/summary.txt" | tail -n 1 | sed 's/^\[hbf-plot\] figures: //; s|[^ ]*|'"$out"'/&|g')"
  else
    note "no figures: hbf-plot failed: $(tail -n 1 <<<"$plot_output")"
  fi
fi

# A member, the arbiter or the plant stopped by a signal is a failure unless the whole
# run was stopped (the sim ended with code 3).
if [ "$sim_code" -ne 3 ] && [ "$sim_code" -ne 130 ]; then
  [ "$peer_stopped" -eq 1 ] && group_failed=1
  failed_members+=("${stopped_members[@]}")
fi
if [ -n "$logger_lost" ] && [ "$strict" -eq 1 ] && [ "$sim_code" -ne 0 ]; then
  write_status "failed: $logger_lost; the run was stopped (--strict)"
fi
if [ "$group_failed" -eq 1 ]; then
  [ -n "$logger_lost" ] && note "$logger_lost"
  echo "run_local.sh: the run failed; files so far are in $out" >&2
  exit 1
fi
# hbf-sim's exit 4: the run completed, but members were lost for part of it.
completed=0
{ [ "$sim_code" -eq 0 ] || [ "$sim_code" -eq 4 ]; } && completed=1
if [ "$completed" -eq 1 ]; then
  # "completed, but ...": what hbf-sim saw (members lost for a while, ticks
  # skipped), whether or not it counts against the run's exit code.
  case "$(cat "$out/status" 2>/dev/null)" in
    "completed, but "*) echo "run_local.sh: the run $(cat "$out/status" 2>/dev/null)" >&2 ;;
  esac
  # The sim's summary and status were written before the others ended: add
  # what failed to both (scripts read the status).
  incidents=()
  for failure in "${late_failures[@]}"; do
    name=${failure%:*} code=${failure##*:}
    checkpoint=""
    [[ "$name" == learner* ]] && checkpoint=$(final_checkpoint_failure "$name" "$code")
    if [ -n "$checkpoint" ]; then
      incidents+=("member ${name#learner }'s final checkpoint could not be written: $checkpoint")
    else
      incidents+=("$name failed at its end: $(why "$name" "$code")")
    fi
  done
  for incident in "${incidents[@]}"; do note "the run completed, but $incident"; done
  if [ "${#incidents[@]}" -gt 0 ]; then
    status=$(cat "$out/status" 2>/dev/null)
    joined=$(printf '%s; ' "${incidents[@]}")
    joined=${joined%; }
    case "$status" in
      "completed, but "*) write_status "$status; $joined" ;;
      *) write_status "completed, but $joined" ;;
    esac
  fi
  [ -n "$logger_lost" ] && note "the run completed, but its log is incomplete: $logger_lost"
  if [ "${#failed_members[@]}" -gt 0 ]; then
    note "the run completed without member(s) ${failed_members[*]}"
    for m in "${failed_members[@]}"; do note "learner $m failed: $(why "learner $m" "${exit_code_of[learner $m]}")"; done
  fi
  if [ "$sim_code" -eq 4 ] || [ -n "$logger_lost" ] || [ "${#failed_members[@]}" -gt 0 ] || [ "${#incidents[@]}" -gt 0 ]; then
    exit 4
  fi
fi
case "$sim_code" in
  0) [ "$others_code" -eq 0 ] && exit 0 || exit 4 ;;
  2) exit 2 ;;
  3|130)
    echo "run_local.sh: run stopped ($(cat "$out/status" 2>/dev/null)); files so far are in $out" >&2
    if compgen -G "$out/resume/set_*.manifest" >/dev/null; then
      echo "run_local.sh: continue it with: launch_scripts/run_local.sh --resume $out" >&2
    fi
    exit 3 ;;
  *) echo "run_local.sh: the run failed (hbf-sim exit code $sim_code, status: $(cat "$out/status" 2>/dev/null)); see $out/logs/" >&2; exit 1 ;;
esac
