#!/bin/sh
# Runs a command inside a private network namespace with only loopback up
# and a multicast route on it, so LCM udpm traffic never leaves the machine
# and parallel tests never hear each other. Needs root (or CAP_SYS_ADMIN).
#   tests/tools/run_in_netns.sh <command> [args...]
if [ "$#" -eq 0 ]; then
  echo "usage: $0 <command> [args...]" >&2
  exit 2
fi
if [ -n "${HBF_IN_NETNS:-}" ]; then
  exec "$@"  # already inside a private namespace
fi
exec unshare -n sh -c '
  ip link set lo up || exit 97
  ip route add 224.0.0.0/4 dev lo || exit 97
  HBF_IN_NETNS=1 exec "$@"' netns "$@"
