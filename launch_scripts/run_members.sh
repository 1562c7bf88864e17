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
#   --build-dir DIR  where hbf was built (default: ./build)
# Exit codes: 0 every member exited cleanly; 1 some member failed;
# 2 bad arguments; 3 stopped (Ctrl-C / SIGTERM).
set -uo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="${HBF_BUILD_DIR:-$root/build}"
members=""; url=""; run_id=0; out=""; resume=(); rejoin=(); auth=()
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

pids=()
for m in $(seq "$first" "$last"); do
  "$learner" --member "$m" --lcm-url "$url" "${auth[@]}" --run-id "$run_id" --out "$out" \
    "${resume[@]}" "${rejoin[@]}" >"$(printf '%s/logs/learner_%02d.log' "$out" "$m")" 2>&1 &
  pids+=($!)
done
echo "run_members.sh: members $first-$last waiting for the run on $url (logs in $out/logs/)"
stopped=0
trap 'stopped=1; kill -TERM "${pids[@]}" 2>/dev/null' INT TERM
failed=0
for i in "${!pids[@]}"; do
  while true; do
    wait "${pids[$i]}"; c=$?
    # wait returns early when a trapped signal arrives; wait again.
    kill -0 "${pids[$i]}" 2>/dev/null || break
  done
  m=$((first + i))
  if [ "$c" -ne 0 ] && ! { [ "$stopped" -eq 1 ] && [ "$c" -eq 3 ]; }; then
    echo "run_members.sh: learner $m exited with code $c (see its log)" >&2
    failed=1
  fi
done
[ "$stopped" -eq 1 ] && exit 3
exit "$failed"
