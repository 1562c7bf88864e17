#!/usr/bin/env bash
# The Java pendulum plant (docs/plant-java-example.md): GRL's pendulum as a
# plant process for hbf-sim with run.env = external, written in Java. It
# serves one run and exits.
#
#   plant/java/pendulum_plant.sh [--build-dir DIR] [--lcm-url URL]
#                                [--name NAME] [--sim-timeout-s S]
# options:
#   --build-dir DIR    where hbf was built (default: $HBF_BUILD_DIR, else
#                      ./build); the plant is DIR/plant/java/hbf_java_plant.jar
#   --lcm-url URL      LCM URL of the run (default: $LCM_DEFAULT_URL, which
#                      run_local.sh --plant-cmd sets, else LCM's default)
#   --name NAME        plant name announced (default pendulum_java)
#   --sim-timeout-s S  a run whose sim is silent this long is lost (default 10)
#
# With a run:
#   launch_scripts/run_local.sh configs/pendulum/reduced.ini \
#       --plant-cmd plant/java/pendulum_plant.sh
# Open loop, against hbf-openloop's action file:
#   plant/java/pendulum_plant.sh --lcm-url URL &
#   build/sim/hbf-openloop --env external --plant pendulum_java \
#       --lcm-url URL --seed 1 --actions actions.csv
#
# Exit codes: 0 the run stopped it, 1 its sim was lost (or LCM could not
# start, or Java or the jar is missing), 2 bad arguments, 3 stopped by a
# signal.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build_dir="${HBF_BUILD_DIR:-$root/build}"
usage() { awk 'NR == 1 { next } /^#/ { sub(/^# ?/, ""); print; next } { exit }' "$0"; }
die() { echo "pendulum_plant.sh: $*" >&2; exit 2; }

plant_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) [ $# -ge 2 ] || die "--build-dir needs a value"; build_dir=$2; shift ;;
    --lcm-url|--name|--sim-timeout-s)
      [ $# -ge 2 ] || die "$1 needs a value"; plant_args+=("$1" "$2"); shift ;;
    -h|--help) usage; exit 0 ;;
    *) die "unknown argument '$1' (try --help)" ;;
  esac
  shift
done

lcm_jar=/usr/share/java/lcm.jar
types_jar="$build_dir/lcmtypes/hbf_lcmtypes.jar"
plant_jar="$build_dir/plant/java/hbf_java_plant.jar"
command -v java >/dev/null || { echo "pendulum_plant.sh: java is missing: apt-get install default-jdk (launch_scripts/setup.sh)" >&2; exit 1; }
[ -f "$lcm_jar" ] || { echo "pendulum_plant.sh: $lcm_jar is missing: apt-get install liblcm-java" >&2; exit 1; }
for jar in "$types_jar" "$plant_jar"; do
  [ -f "$jar" ] || { echo "pendulum_plant.sh: $jar is missing: build hbf first (launch_scripts/setup.sh; the build needs Java)" >&2; exit 1; }
done

# The IPv4 stack: Java's multicast on a dual-stack host otherwise picks
# IPv6 and hears nothing of the run. The serial collector with a small heap
# keeps the pauses short on a machine the run's learners share.
exec java -Djava.net.preferIPv4Stack=true -XX:+UseSerialGC -Xmx128m \
  -cp "$lcm_jar:$types_jar:$plant_jar" hbf.plants.PendulumPlant "${plant_args[@]}"
