#!/usr/bin/env bash
# lcm-spy through launch_scripts/spy.sh, under Xvfb, on a real short run:
# it must load every hbf type from the types jar, open its window, and keep
# running without a Java exception while the run's traffic flows. A
# screenshot is left in the build folder (spy_test.png) for humans.
# Then an authenticated run (a run key: every message carries a 36-byte
# trailer after it) with the pendulum as a plant process (hbf-plant, so that
# the plant protocol's channels carry traffic too) under the same spy: it
# must raise no exception either, and SpyDecode (tests/tools/spy_decode/,
# lcm-spy's way of decoding: the fingerprint picks the generated Java class)
# must decode every message of every channel, each leaving exactly its
# trailer.
#   tests/tools/spy_test.sh SOURCE_DIR BUILD_DIR   (inside a private netns)
set -uo pipefail
src=$1; build=$2
work=$(mktemp -d)
cleanup() { kill "${spy_pid:-}" 2>/dev/null; wait 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
for tool in xvfb-run java javac xwininfo; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool is missing (launch_scripts/setup.sh installs it)"; exit 1; }
done
port=7791
url="udpm://239.255.76.67:$port?ttl=0"
expected=$(ls "$src"/lcmtypes/*.lcm | wc -l)
javac -d "$work" -cp /usr/share/java/lcm.jar "$src/tests/tools/spy_decode/SpyDecode.java" || { echo "FAIL: SpyDecode does not compile"; exit 1; }
"$build/common/hbf-keygen" "$work/run.key" >/dev/null || { echo "FAIL: hbf-keygen"; exit 1; }

cat > "$work/inside.sh" <<INSIDE
set -u
"$src/launch_scripts/spy.sh" --lcm-url "$url" --build-dir "$build" > "$work/spy.log" 2>&1 &
spy=\$!
for i in \$(seq 1 100); do grep -q "Found .* LCM types" "$work/spy.log" && break; sleep 0.2; done
HBF_BUILD_DIR="$build" "$src/launch_scripts/run_local.sh" "$src/configs/pendulum/pendulum.ini" \
  --port $port --run.members 2 --run.steps 400 --ddpg.layer1 16 --ddpg.layer2 16 \
  --run.out "$work/run" > "$work/run.log" 2>&1
echo "run exit \$?" >> "$work/run.log"
# The authenticated run, with a checkpoint request (the one channel no
# process of a run publishes by itself).
java -Djava.net.preferIPv4Stack=true -cp "/usr/share/java/lcm.jar:$build/lcmtypes/hbf_lcmtypes.jar:$work" \
  SpyDecode "$url" 25 "$build/lcmtypes/hbf_lcmtypes.jar" > "$work/decode.log" 2>&1 &
decode=\$!
for i in \$(seq 1 100); do grep -q listening "$work/decode.log" && break; sleep 0.2; done
( sleep 3; "$build/common/hbf-checkpoint" --key-file "$work/run.key" --lcm-url "$url" --run-id 791 ) > "$work/checkpoint.log" 2>&1 &
HBF_BUILD_DIR="$build" "$src/launch_scripts/run_local.sh" "$src/configs/pendulum/pendulum.ini" \
  --port $port --key-file "$work/run.key" --plant pendulum --run.run_id 791 --run.members 2 --run.steps 400 \
  --ddpg.layer1 16 --ddpg.layer2 16 --run.out "$work/keyed" > "$work/keyed.log" 2>&1
echo "keyed run exit \$?" >> "$work/keyed.log"
wait \$decode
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
if ! grep -q "keyed run exit 0" "$work/keyed.log"; then
  echo "FAIL: the authenticated run under spy did not complete:"; tail -20 "$work/keyed.log"; status=1
fi
channels=0
for channel in HBF_RUN HBF_READY HBF_STEP HBF_PROPOSAL_00 HBF_PROPOSAL_01 HBF_ACTION \
    HBF_EPISODE HBF_RUN_END HBF_LEARNER_STATUS_00 HBF_LEARNER_STATUS_01 \
    HBF_ARBITER_STATUS HBF_CHECKPOINT HBF_PLANT_SPEC HBF_PLANT_COMMAND HBF_PLANT_STATE; do
  if grep -qE "^channel $channel decoded [1-9][0-9]* failed 0 trailing 36\$" "$work/decode.log"; then
    channels=$((channels + 1))
  else
    echo "FAIL: $channel of the authenticated run was not decoded with its trailer left:"; cat "$work/decode.log"; status=1
  fi
done
grep -q "^failed on" "$work/decode.log" && { echo "FAIL: a message did not decode:"; cat "$work/decode.log"; status=1; }
[ "$status" -eq 0 ] && echo "spy loaded $expected types, window open, run completed; the authenticated run's $channels channels decode in Java (each message leaves its 36-byte trailer)"
exit $status
