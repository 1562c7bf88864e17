#!/usr/bin/env bash
# Starts a subset of a run's members on this machine, joining a run whose
# sim and arbiter run elsewhere on the LAN (docs/multi-machine.md).
#
#   launch_scripts/run_members.sh --members 8-15 --lcm-url URL [options]
# options:
#   --members A-B    member ids to start here (required)
#   --lcm-url URL    the run's LCM URL, with ttl=1 to cross machines
#                    (run_local.sh prints it), e.g.
#                    'udpm://239.255.76.67:7731?ttl=1'   (required)
#   --run-id ID      join only this run (default: the first announced)
#   --key-file FILE  the run's key (the same file as the sim's, copied here
#                    with mode 0600); required for ttl=1 unless --insecure
#   --insecure       join a ttl=1 run without a key (isolated networks only)
#   --out DIR        folder for these members' files (default:
#                    runs/members-<A>-<B>-<time>)
#   --resume         start each member from its checkpoint in DIR, if any
#                    (its newest: a final or requested one, or its part of a
#                    whole-run checkpoint set, docs/resume.md)
#   --join           join a run already in progress (docs/resume.md,
#                    "Joining a run"): each member from its checkpoint in
#                    DIR where it has one, else from scratch; the arbiter
#                    starts its score at the lowest of the members before it
#   --rejoin-timeout S  seconds a member that lost the sim waits for it to
#                    come back (default: the run's learner.rejoin_timeout_s)
#   --max-restarts N restart a learner that dies (an exit but 0, 2 or 3, or
#                    a signal) from its newest checkpoint, at most N times
#                    each, after 1, 2, 4, ... s (default 3; docs/resume.md,
#                    "Self-healing members")
#   --no-restart     never restart a learner (--max-restarts 0)
#   --build-dir DIR  where hbf was built (default: ./build)
# Exit codes: 0 every member exited cleanly; 1 some member failed;
# 2 bad arguments; 3 stopped (Ctrl-C / SIGTERM).
set -uo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="${HBF_BUILD_DIR:-$root/build}"
members=""; url=""; run_id=0; out=""; resume=(); rejoin=(); auth=()
max_restarts=3
die() { echo "run_members.sh: $*" >&2; exit 2; }
usage() { awk 'NR == 1 { next } /^#/ { sub(/^# ?/, ""); print; next } { exit }' "$0"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --members) [ $# -ge 2 ] || die "--members needs a value"; members=$2; shift ;;
    --lcm-url) [ $# -ge 2 ] || die "--lcm-url needs a value"; url=$2; shift ;;
    --run-id) [ $# -ge 2 ] || die "--run-id needs a value"; run_id=$2; shift ;;
    --key-file) [ $# -ge 2 ] || die "--key-file needs a value"; auth+=(--key-file "$2"); shift ;;
    --insecure) auth+=(--insecure) ;;
    --out) [ $# -ge 2 ] || die "--out needs a value"; out=$2; shift ;;
    --resume|--join) resume=(--resume) ;;
    --rejoin-timeout) [ $# -ge 2 ] || die "--rejoin-timeout needs a value"; rejoin=(--rejoin-timeout "$2"); shift ;;
    --max-restarts) [ $# -ge 2 ] || die "--max-restarts needs a value"; max_restarts=$2; shift ;;
    --no-restart) max_restarts=0 ;;
    --build-dir) [ $# -ge 2 ] || die "--build-dir needs a value"; build_dir=$2; shift ;;
    -h|--help) usage; exit 0 ;;
    *) die "unknown argument '$1' (try --help)" ;;
  esac
  shift
done
[ -n "$members" ] || die "--members A-B is required"
[ -n "$url" ] || die "--lcm-url is required (the run's URL, printed by run_local.sh)"
[[ "$members" =~ ^([0-9]+)-([0-9]+)$ ]] || [[ "$members" =~ ^([0-9]+)$ ]] || die "--members must be A-B or A"
first=${BASH_REMATCH[1]}; last=${BASH_REMATCH[2]:-$first}
[ "$first" -le "$last" ] && [ "$last" -lt 64 ] || die "--members $members: ids are 0..63, A <= B"
[[ "$run_id" =~ ^[0-9]+$ ]] || die "--run-id must be a number"
[[ "$max_restarts" =~ ^[0-9]+$ ]] && [ "$max_restarts" -le 100 ] || die "--max-restarts $max_restarts: a count 0..100"
case "$url" in
  udpm://*ttl=1*)
    [ "${#auth[@]}" -gt 0 ] || die "a ttl=1 run needs its run key: --key-file FILE (the sim's, made with 'hbf-keygen FILE'), or --insecure on an isolated network" ;;
  udpm://*ttl=0*) echo "run_members.sh: warning: ttl=0 keeps traffic on this host; use ttl=1 to reach another machine" >&2 ;;
esac
learner="$build_dir/learner/hbf-learner"
[ -x "$learner" ] || { echo "run_members.sh: $learner is missing: build first (launch_scripts/setup.sh)" >&2; exit 1; }
if ! ip route get 239.255.76.67 >/dev/null 2>&1; then
  echo "run_members.sh: no multicast route; add one on the LAN interface, e.g." >&2
  echo "  ip route add 224.0.0.0/4 dev eth0" >&2
  exit 1
fi
[ -n "$out" ] || out="runs/members-$first-$last-$(date +%Y%m%d-%H%M%S)"
mkdir -p "$out/logs" || exit 1

log_of() { printf '%s/logs/learner_%02d.log' "$out" "$1"; }
declare -A member_of=()    # pid -> member, of the learners running
declare -A restarts_of=()  # member -> restarts so far
declare -A restart_why=()  # member -> how it died, each time
# start_member M DELAY ARGS...: learner M after DELAY seconds, its output
# appended to its log.
start_member() {
  local m=$1 delay=$2; shift 2
  ( [ "$delay" -gt 0 ] && sleep "$delay"
    exec "$learner" --member "$m" --lcm-url "$url" "${auth[@]}" --run-id "$run_id" --out "$out" "$@"
  ) >>"$(log_of "$m")" 2>&1 &
  member_of[$!]=$m
}
for m in $(seq "$first" "$last"); do
  : >"$(log_of "$m")"
  start_member "$m" 0 "${resume[@]}" "${rejoin[@]}"
done
echo "run_members.sh: members $first-$last waiting for the run on $url (logs in $out/logs/)"
stopped=0
trap 'stopped=1; kill -TERM "${!member_of[@]}" 2>/dev/null' INT TERM
# Whether learner M ended because the run is gone (its sim lost for good,
# the run over): a restart would only wait for it.
run_gone() {
  tail -n 5 "$(log_of "$1")" 2>/dev/null |
    grep -aqE 'sim lost: |is ending: nothing to join|no run announced within|ended before it started'
}
failed=0
while [ "${#member_of[@]}" -gt 0 ]; do
  done_pid=""
  wait -n -p done_pid "${!member_of[@]}" 2>/dev/null; c=$?
  if [ -z "${done_pid:-}" ]; then
    [ "$c" -eq 127 ] && break  # nothing left to wait for
    continue                   # interrupted by a signal
  fi
  m=${member_of[$done_pid]}; unset "member_of[$done_pid]"
  [ "$c" -eq 0 ] && continue
  [ "$stopped" -eq 1 ] && continue  # stopped here: its code is the stop's
  how="exited with code $c"
  [ "$c" -gt 128 ] && how="was killed by signal $((c - 128))"
  k=${restarts_of[$m]:-0}
  # Bad input (2) would only fail again; 3 is a stop of its own.
  if [ "$c" -ne 2 ] && [ "$c" -ne 3 ] && [ "$k" -lt "$max_restarts" ] && ! run_gone "$m"; then
    k=$((k + 1)); restarts_of[$m]=$k
    restart_why[$m]="${restart_why[$m]:+${restart_why[$m]}; }$how"
    delay=$((1 << (k - 1)))
    echo "run_members.sh: learner $m $how; restarting it in $delay s from its newest checkpoint (restart $k of $max_restarts)" >&2
    echo "=== run_members.sh: restart $k of learner $m at $(date +%H:%M:%S), after a back-off of $delay s ===" >>"$(log_of "$m")"
    # --join-timeout: a run that ended meanwhile is not waited for forever.
    start_member "$m" "$delay" --resume --join-timeout 60 "${rejoin[@]}"
    continue
  fi
  echo "run_members.sh: learner $m $how (see $(log_of "$m"))" >&2
  failed=1
done
for m in "${!restarts_of[@]}"; do
  times=times; [ "${restarts_of[$m]}" -eq 1 ] && times=time
  echo "run_members.sh: learner $m was restarted ${restarts_of[$m]} $times (${restart_why[$m]})" >&2
done
[ "$stopped" -eq 1 ] && exit 3
exit "$failed"
