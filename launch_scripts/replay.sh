#!/usr/bin/env bash
# Replays a run's LCM log onto the network with lcm-logplayer, so that
# lcm-spy (launch_scripts/spy.sh) or any subscriber sees it as it happened.
#
#   launch_scripts/replay.sh RUN_FOLDER|LOG_FILE [--speed S] [--lcm-url URL]
#                            [--channels REGEX] [--key-file FILE]
#                            [--build-dir DIR]
#   --speed S        replay speed factor (default 1; 4 = four times faster)
#   --lcm-url URL    where to publish (default: $LCM_DEFAULT_URL, else
#                    udpm://239.255.76.67:7667?ttl=0); pick a port no live
#                    run uses
#   --channels REGEX replay only matching channels (e.g. 'HBF_(STEP|ACTION)')
#   --key-file FILE  the log is of an authenticated run: check first that
#                    its events verify with this run key (hbf-arbiter-offline
#                    --key-file); refuse the replay (exit 2) when none does.
#                    The messages keep their original signatures: a process
#                    with the key that has not heard them accepts each once;
#                    the run that sent them, or any process that heard them,
#                    refuses them as replays (docs/security.md)
#   --build-dir DIR  where hbf-arbiter-offline is (default $HBF_BUILD_DIR,
#                    else build/)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
die() { echo "replay.sh: $*" >&2; exit 2; }
usage() { awk 'NR == 1 { next } /^#/ { sub(/^# ?/, ""); print; next } { exit }' "$0"; }
target=""
speed=1
url="${LCM_DEFAULT_URL:-udpm://239.255.76.67:7667?ttl=0}"
channels=()
key_file=""
build_dir="${HBF_BUILD_DIR:-$root/build}"
while [ $# -gt 0 ]; do
  case "$1" in
    --speed) [ $# -ge 2 ] || die "--speed needs a value"; speed=$2; shift ;;
    --lcm-url) [ $# -ge 2 ] || die "--lcm-url needs a value"; url=$2; shift ;;
    --channels) [ $# -ge 2 ] || die "--channels needs a value"; channels=(-e "$2"); shift ;;
    --key-file) [ $# -ge 2 ] || die "--key-file needs a value"; key_file=$2; shift ;;
    --build-dir) [ $# -ge 2 ] || die "--build-dir needs a value"; build_dir=$2; shift ;;
    -h|--help) usage; exit 0 ;;
    -*) die "unknown option '$1' (try --help)" ;;
    *) [ -z "$target" ] || die "more than one run folder or log given ('$target', '$1')"; target=$1 ;;
  esac
  shift
done
[ -n "$target" ] || die "usage: replay.sh RUN_FOLDER|LOG_FILE [--speed S] [--lcm-url URL] [--channels REGEX] [--key-file FILE] (try --help)"
[[ "$speed" =~ ^[0-9]*\.?[0-9]+$ ]] || die "--speed must be a positive number"
log=$target
[ -d "$target" ] && log="$target/run.lcmlog"
[ -f "$log" ] || die "no log at '$log' (record one with run_local.sh --log)"
if [ -n "$key_file" ]; then
  offline="$build_dir/arbiter/hbf-arbiter-offline"
  [ -x "$offline" ] || { echo "replay.sh: $offline is missing: build hbf first (launch_scripts/setup.sh), or give --build-dir" >&2; exit 1; }
  # Verify every event as the receivers will (MAC, sequence): the counts
  # go to stderr, exit 0 all verified, 3 some refused, 2 none (or a bad
  # key file).
  set +e
  check=$("$offline" --input "$log" --count-channels --key-file "$key_file" 2>&1 >/dev/null)
  code=$?
  set -e
  case "$code" in
    0) echo "replay.sh: every event of $log verifies with $key_file" ;;
    3) echo "replay.sh: warning: some events of $log do not verify with $key_file; receivers with the key drop them:" >&2
       echo "$check" | grep 'authentication:' >&2 ;;
    *) echo "$check" >&2
       die "refusing to replay $log: receivers with the key $key_file would drop every message" ;;
  esac
  echo "replay.sh: the messages keep their original signatures: a process with the key that has not heard them accepts each once; the run that sent them, or a process that heard them already, refuses them as replays"
fi
command -v lcm-logplayer >/dev/null || { echo "replay.sh: lcm-logplayer missing (apt-get install liblcm-bin)" >&2; exit 1; }
echo "replay.sh: replaying $log at ${speed}x on $url"
exec lcm-logplayer -s "$speed" -l "$url" "${channels[@]}" "$log"
