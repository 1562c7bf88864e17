#!/usr/bin/env bash
# lcm-spy through launch_scripts/spy.sh, under Xvfb, on a real short run:
# it must load every hbf type from the types jar, open its window, and keep
# running without a Java exception while the run's traffic flows. A
# screenshot is left in the build folder (spy_test.png) for humans.
#   tests/tools/spy_test.sh SOURCE_DIR BUILD_DIR   (inside a private netns)
set -uo pipefail
src=$1; build=$2
work=$(mktemp -d)
cleanup() { kill "${spy_pid:-}" 2>/dev/null; wait 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
for tool in xvfb-run java xwininfo; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool is missing (launch_scripts/setup.sh installs it)"; exit 1; }
done
port=7791
url="udpm://239.255.76.67:$port?ttl=0"
expected=$(ls "$src"/lcmtypes/*.lcm | wc -l)

cat > "$work/inside.sh" <<INSIDE
set -u
"$src/launch_scripts/spy.sh" --lcm-url "$url" --build-dir "$build" > "$work/spy.log" 2>&1 &
spy=\$!
for i in \$(seq 1 100); do grep -q "Found .* LCM types" "$work/spy.log" && break; sleep 0.2; done
HBF_BUILD_DIR="$build" "$src/launch_scripts/run_local.sh" "$src/configs/pendulum/pendulum.ini" \
  --port $port --run.members 2 --run.steps 400 --ddpg.layer1 16 --ddpg.layer2 16 \
  --run.out "$work/run" > "$work/run.log" 2>&1
echo "run exit \$?" >> "$work/run.log"
xwininfo -root -tree > "$work/windows.txt" 2>&1
if command -v import >/dev/null; then import -window root "$build/spy_test.png" 2>/dev/null; fi
kill \$spy
INSIDE
timeout 180 xvfb-run -a -s "-screen 0 1280x800x24" bash "$work/inside.sh"

status=0
if ! grep -q "Found $expected LCM types" "$work/spy.log"; then
  echo "FAIL: spy did not load the $expected hbf types:"; cat "$work/spy.log"; status=1
fi
if ! grep -q "LCM Spy" "$work/windows.txt"; then
  echo "FAIL: no LCM Spy window:"; cat "$work/windows.txt"; status=1
fi
if grep -q "Exception" "$work/spy.log"; then
  echo "FAIL: spy raised an exception:"; cat "$work/spy.log"; status=1
fi
if ! grep -q "run exit 0" "$work/run.log"; then
  echo "FAIL: the run under spy did not complete:"; tail -20 "$work/run.log"; status=1
fi
[ "$status" -eq 0 ] && echo "spy loaded $expected types, window open, run completed"
exit $status
