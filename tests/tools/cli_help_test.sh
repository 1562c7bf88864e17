#!/usr/bin/env bash
# The command lines of the launch scripts and of two benchmarks:
#   * every launch_scripts/*.sh --help prints its usage (its header comment,
#     naming the script) on stdout only, no shell line such as `set -euo
#     pipefail`, and exits 0 without doing anything else;
#   * an option given without its value is refused with exit 2 and a message
#     naming the option (every launch script that parses options itself;
#     quickstart.sh and test.sh hand their options to run_local.sh / ctest);
#   * bench_decide and bench_member_updates: --help prints the usage and
#     exits 0; a bad argument is an error naming it, exit 2;
#   * hbf-top and python/hbf-plot: --help prints the usage and exits 0; a
#     bad argument is an error naming it, exit 2;
#   * hbf-keygen: --help prints the usage; it writes a 32-byte key of mode
#     0600, refuses to overwrite it (exit 2) unless --force, and a reader
#     (hbf-top --key-file, spy.sh --key-file) refuses a group-readable key
#     naming chmod 600;
#   * hbf-inspect-actor: --help prints the usage; no folder, a folder that
#     is not a run folder and a bad --episodes are errors naming what is
#     wrong, exit 2;
#   * replay.sh --key-file refuses (exit 2, before it publishes anything) a
#     log whose events do not verify with the key (an unsigned log), naming
#     why (hbf-arbiter-offline --key-file checks it).
#
#   tests/tools/cli_help_test.sh SOURCE_DIR BENCH_DECIDE BENCH_MEMBER_UPDATES HBF_TOP HBF_KEYGEN HBF_ARBITER_OFFLINE HBF_INSPECT_ACTOR
set -u
src=${1:?usage: cli_help_test.sh SOURCE_DIR BENCH_DECIDE BENCH_MEMBER_UPDATES HBF_TOP HBF_KEYGEN HBF_ARBITER_OFFLINE HBF_INSPECT_ACTOR}
bench_decide=${2:?}
bench_member_updates=${3:?}
hbf_top=${4:?}
hbf_keygen=${5:?}
hbf_arbiter_offline=${6:?}
hbf_inspect_actor=${7:?}
failures=0
out=$(mktemp) err=$(mktemp)
trap 'rm -f "$out" "$err"' EXIT

fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# run EXPECTED_RC COMMAND...: runs it (stdin closed, 20 s at most) into
# $out / $err and checks the exit code.
run() {
  local want=$1; shift
  timeout 20 "$@" </dev/null >"$out" 2>"$err"
  local rc=$?
  [ "$rc" -eq "$want" ] || { fail "$* exited $rc, expected $want; stderr: $(head -c 300 "$err")"; return 1; }
  return 0
}

scripts=("$src"/launch_scripts/*.sh)
[ ${#scripts[@]} -ge 7 ] || fail "expected at least 7 launch scripts, found ${#scripts[@]}"
for script in "${scripts[@]}"; do
  name=launch_scripts/$(basename "$script")
  for flag in --help -h; do
    run 0 bash "$script" "$flag" || continue
    grep -q "$name" "$out" || fail "$name $flag: the usage does not name the script"
    if grep -nE '^[[:space:]]*set -|^#!|pipefail' "$out"; then
      fail "$name $flag prints a line of the script"
    fi
    [ "$(wc -l <"$out")" -ge 2 ] || fail "$name $flag: usage shorter than 2 lines"
    [ ! -s "$err" ] || fail "$name $flag wrote to stderr: $(head -c 200 "$err")"
  done
done

# script option [arguments before it]: the option at the end, without value.
missing_value() {
  local script=$1 option=$2; shift 2
  run 2 bash "$src/launch_scripts/$script" "$@" "$option" || return
  grep -qF -- "$option needs a value" "$err" ||
    fail "$script ... $option: stderr does not say '$option needs a value': $(head -c 200 "$err")"
}
for o in --speed --lcm-url --channels --key-file --build-dir; do missing_value replay.sh "$o" some_run; done
for o in --lcm-url -l --build-dir --key-file; do missing_value spy.sh "$o"; done
missing_value setup.sh --build-dir
for o in --port --ttl --members --key-file --build-dir --run.steps; do missing_value run_local.sh "$o"; done
for o in --members --lcm-url --run-id --key-file --out --build-dir; do missing_value run_members.sh "$o"; done

# The benchmarks.
if run 0 "$bench_decide" --help; then
  grep -q "usage: bench_decide" "$out" || fail "bench_decide --help prints no usage"
  ! grep -q "inf" "$out" || fail "bench_decide --help ran the benchmark"
fi
for bad in 0 -5 abc 12x; do
  run 2 "$bench_decide" "$bad" && { grep -qF -- "'$bad'" "$err" || fail "bench_decide $bad: the error does not name '$bad'"; }
done
run 2 "$bench_decide" 10 20 && { grep -q "too many arguments" "$err" || fail "bench_decide 10 20: no 'too many arguments'"; }

if run 0 "$bench_member_updates" --help; then
  grep -q "usage: bench_member_updates" "$out" || fail "bench_member_updates --help prints no usage"
  grep -q -- "--config" "$out" || fail "bench_member_updates --help does not list --config"
fi
for o in --cores --seconds; do
  run 2 "$bench_member_updates" "$o" && { grep -qF -- "$o needs a value" "$err" || fail "bench_member_updates $o: no '$o needs a value'"; }
done
for args in "--cores 0" "--cores 1.5" "--seconds abc" "--seconds 0" "--no-such-option 1"; do
  # shellcheck disable=SC2086
  run 2 "$bench_member_updates" $args && { [ -s "$err" ] || fail "bench_member_updates $args: no error message"; }
done

# hbf-top and hbf-plot.
if run 0 "$hbf_top" --help; then
  grep -q -- "--lcm-url" "$out" || fail "hbf-top --help does not list --lcm-url"
fi
run 2 "$hbf_top" --interval 0 && { grep -qF -- "--interval" "$err" || fail "hbf-top --interval 0: the error does not name --interval"; }
run 2 "$hbf_top" --lcm-url && { grep -qF -- "lcm-url" "$err" || fail "hbf-top --lcm-url: the error does not name it"; }
run 2 "$hbf_top" --no-such-option && { [ -s "$err" ] || fail "hbf-top --no-such-option: no error message"; }
# hbf-keygen, and a reader of its key.
if run 0 "$hbf_keygen" --help; then
  grep -q "hbf-keygen FILE" "$out" || fail "hbf-keygen --help prints no usage"
fi
run 2 "$hbf_keygen" && { grep -q "hbf-keygen FILE" "$err" || fail "hbf-keygen without FILE: no usage on stderr"; }
keydir=$(mktemp -d)
if run 0 "$hbf_keygen" "$keydir/run.key"; then
  [ "$(stat -c '%a %s' "$keydir/run.key")" = "600 32" ] || fail "hbf-keygen: the key is not 32 bytes of mode 600: $(stat -c '%a %s' "$keydir/run.key")"
fi
cp "$keydir/run.key" "$keydir/old.key"
run 2 "$hbf_keygen" "$keydir/run.key" && { grep -q "refusing to overwrite" "$err" || fail "hbf-keygen over an existing key: no refusal"; }
cmp -s "$keydir/run.key" "$keydir/old.key" || fail "hbf-keygen changed a key it refused to overwrite"
run 0 "$hbf_keygen" --force "$keydir/run.key"
cmp -s "$keydir/run.key" "$keydir/old.key" && fail "hbf-keygen --force wrote the same key"
# replay.sh --key-file with an unsigned log (a real run's, the lcm_log fuzz
# seed): refused before anything is published.
offline_build=$(cd "$(dirname "$hbf_arbiter_offline")/.." && pwd)
run 2 bash "$src/launch_scripts/replay.sh" "$src/tests/fuzz/corpus/lcm_log/run_two_members" \
  --key-file "$keydir/run.key" --build-dir "$offline_build" --lcm-url memq:// &&
  { grep -qF "refusing to replay" "$err" && grep -qF "recorded in a run without a key" "$err" ||
    fail "replay.sh --key-file with an unsigned log: no refusal naming why: $(head -c 300 "$err")"; }
chmod 640 "$keydir/run.key"
run 2 "$hbf_top" --key-file "$keydir/run.key" && { grep -qF "chmod 600" "$err" || fail "hbf-top with a group-readable key: the error does not say chmod 600"; }
run 2 bash "$src/launch_scripts/spy.sh" --key-file "$keydir/run.key" && { grep -qF "chmod 600" "$err" || fail "spy.sh with a group-readable key: the error does not say chmod 600"; }
rm -rf "$keydir"
# hbf-inspect-actor
if run 0 "$hbf_inspect_actor" --help; then
  grep -q "hbf-inspect-actor RUN_FOLDER" "$out" || fail "hbf-inspect-actor --help prints no usage"
fi
run 2 "$hbf_inspect_actor" && { grep -q "usage: hbf-inspect-actor RUN_FOLDER" "$err" || fail "hbf-inspect-actor without a folder: no usage on stderr"; }
emptydir=$(mktemp -d)
run 2 "$hbf_inspect_actor" "$emptydir" && { grep -qF "$emptydir: not a run folder" "$err" || fail "hbf-inspect-actor on an empty folder: the error does not say so: $(head -c 300 "$err")"; }
run 2 "$hbf_inspect_actor" "$emptydir" --episodes 0 && { grep -qF "episodes must be >= 1" "$err" || fail "hbf-inspect-actor --episodes 0: the error does not name it"; }
run 2 "$hbf_inspect_actor" "$emptydir" --episodes && { grep -qF "episodes" "$err" || fail "hbf-inspect-actor --episodes without a value: the error does not name it"; }
rm -rf "$emptydir"
hbf_plot=$src/python/hbf-plot
if run 0 "$hbf_plot" --help; then
  grep -q "hbf-plot RUN_FOLDER" "$out" || fail "hbf-plot --help prints no usage"
fi
run 2 "$hbf_plot" && { grep -q "RUN_FOLDER\|run" "$err" || fail "hbf-plot without a folder: no usage on stderr"; }
run 2 "$hbf_plot" some_run --no-such-option && { grep -qF -- "--no-such-option" "$err" || fail "hbf-plot --no-such-option: the error does not name it"; }

if [ "$failures" -gt 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "command lines: every check passed (${#scripts[@]} launch scripts, 2 benchmarks, hbf-top, hbf-keygen, hbf-inspect-actor, hbf-plot)"
