#!/usr/bin/env bash
# lcm-spy with hbf's types, working on Java 17 (Debian's /usr/bin/lcm-spy
# passes -Xincgc, which Java 9+ rejects).
#
#   launch_scripts/spy.sh [--lcm-url URL] [--key-file FILE] [--build-dir DIR]
#
# The URL defaults to $LCM_DEFAULT_URL, else hbf's default
# udpm://239.255.76.67:7667?ttl=0. Use the URL (port) of the run to watch.
# --key-file FILE: the run is authenticated. lcm-spy decodes its messages
# (it ignores the 36-byte trailer after each) but cannot verify them: it
# shows every message on the URL, forged and replayed ones too. spy.sh
# checks that FILE is a run key (32 bytes, mode 600) and says so; for only
# the authenticated traffic use hbf-top --key-file FILE (docs/security.md).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="$root/build"
url="${LCM_DEFAULT_URL:-udpm://239.255.76.67:7667?ttl=0}"
key_file=""
usage() { awk 'NR == 1 { next } /^#/ { sub(/^# ?/, ""); print; next } { exit }' "$0"; }
die() { echo "spy.sh: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --lcm-url|-l) [ $# -ge 2 ] || die "$1 needs a value"; url=$2; shift ;;
    --lcm-url=*) url=${1#*=} ;;
    --build-dir) [ $# -ge 2 ] || die "--build-dir needs a value"; build_dir=$2; shift ;;
    --key-file) [ $# -ge 2 ] || die "--key-file needs a value"; key_file=$2; shift ;;
    -h|--help) usage; exit 0 ;;
    *) die "unknown argument '$1' (try --help)" ;;
  esac
  shift
done

if [ -n "$key_file" ]; then
  # The checks of every hbf reader of a key (ReadKeyFile, common/key_file.h).
  [ -f "$key_file" ] || die "run key '$key_file': no such regular file (make one with hbf-keygen FILE)"
  [ "$(stat -L -c %s "$key_file")" = 32 ] || die "run key '$key_file': not 32 bytes (make one with hbf-keygen FILE)"
  [ $((8#$(stat -L -c %a "$key_file") & 8#077)) -eq 0 ] || die "run key '$key_file': a run key must be readable by its owner only: chmod 600 '$key_file'"
  echo "spy.sh: warning: lcm-spy cannot verify the run key: it shows every message on $url, forged and replayed ones too (hbf-top --key-file $key_file shows only authenticated traffic)" >&2
fi

types_jar="$build_dir/lcmtypes/hbf_lcmtypes.jar"
lcm_jar=/usr/share/java/lcm.jar
chart_jar=/usr/share/java/jchart2d.jar
for f in "$lcm_jar:liblcm-java" "$chart_jar:libjchart2d-java"; do
  if [ ! -f "${f%%:*}" ]; then
    echo "spy.sh: ${f%%:*} is missing: apt-get install ${f#*:}" >&2
    exit 1
  fi
done
if [ ! -f "$types_jar" ]; then
  echo "spy.sh: $types_jar is missing: build hbf first (launch_scripts/setup.sh)" >&2
  exit 1
fi
if [ -z "${DISPLAY:-}" ]; then
  echo "spy.sh: lcm-spy is a window and needs a display (or run it under xvfb-run)" >&2
  exit 1
fi
echo "spy.sh: watching $url"
# Spy finds the types through CLASSPATH; the IPv4 stack avoids a Java
# multicast quirk on dual-stack hosts.
export CLASSPATH="$types_jar"
exec java -Djava.net.preferIPv4Stack=true -Xmx512m \
  -cp "$lcm_jar:$chart_jar:$types_jar" lcm.spy.Spy -l "$url"
