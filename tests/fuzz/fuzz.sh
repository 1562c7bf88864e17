#!/usr/bin/env bash
# Builds hbf's fuzz targets with clang (libFuzzer, AddressSanitizer,
# UndefinedBehaviorSanitizer) and fuzzes each for SECONDS, one at a time,
# niced (docs/security.md, "Fuzzed inputs").
#
#   tests/fuzz/fuzz.sh SECONDS [--build-dir DIR] [--jobs N] [TARGET...]
#
# TARGET: auth_verify bus_receive checkpoint lcm_log proposal_csv settings
# (default: all). The build goes to DIR (default <repository>/build-fuzz).
# Each target starts from its committed corpus (tests/fuzz/corpus/<target>/),
# copied to DIR/fuzz-corpus/<target>/ where the inputs it finds accumulate
# across runs; findings (crash-*, leak-*, timeout-*, oom-*) go to
# DIR/fuzz-findings/<target>/. Add a minimised finding to the committed
# corpus once it is fixed: ctest fuzz_corpus_<target> replays it in every
# build. Exit code 1 when any target found something.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
usage() { awk 'NR == 1 { next } /^#/ { sub(/^# ?/, ""); print; next } { exit }' "$0"; }
die() { echo "fuzz.sh: $*" >&2; exit 2; }
all=(auth_verify bus_receive checkpoint lcm_log proposal_csv settings)
build_dir="$root/build-fuzz"
jobs=2
seconds=""
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) [ $# -ge 2 ] || die "--build-dir needs a value"; build_dir=$2; shift ;;
    --jobs) [ $# -ge 2 ] || die "--jobs needs a value"; jobs=$2; shift ;;
    -h|--help) usage; exit 0 ;;
    -*) die "unknown option '$1' (try --help)" ;;
    *)
      if [ -z "$seconds" ]; then
        [[ "$1" =~ ^[0-9]+$ ]] && [ "$1" -gt 0 ] || die "SECONDS must be a positive whole number, not '$1'"
        seconds=$1
      else
        [[ " ${all[*]} " == *" $1 "* ]] || die "unknown target '$1' (one of: ${all[*]})"
        targets+=("$1")
      fi ;;
  esac
  shift
done
[ -n "$seconds" ] || die "SECONDS is missing (try --help)"
[ ${#targets[@]} -gt 0 ] || targets=("${all[@]}")
command -v clang++ >/dev/null || die "clang++ is missing (Debian: apt-get install clang)"

cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++ -DHBF_FUZZ=ON -DHBF_NATIVE=OFF >/dev/null
make_targets=()
for t in "${targets[@]}"; do make_targets+=("fuzz_$t"); done
nice -n 10 make -C "$build_dir" -j"$jobs" "${make_targets[@]}" >/dev/null

found=0
for t in "${targets[@]}"; do
  corpus="$build_dir/fuzz-corpus/$t"
  findings="$build_dir/fuzz-findings/$t"
  mkdir -p "$corpus" "$findings"
  cp -n "$root/tests/fuzz/corpus/$t"/* "$corpus/" 2>/dev/null || true
  log="$build_dir/fuzz-findings/$t.log"
  before=$(find "$findings" -type f | wc -l)
  # A single allocation above 128 MB, 1 GB resident or 10 s on one input
  # is a finding too.
  nice -n 10 "$build_dir/tests/fuzz/fuzz_$t" -max_total_time="$seconds" \
    -malloc_limit_mb=128 -rss_limit_mb=1024 -timeout=10 -print_final_stats=1 \
    -artifact_prefix="$findings/" "$corpus" >"$log" 2>&1 || true
  after=$(find "$findings" -type f | wc -l)
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  echo "fuzz.sh: $t: ${seconds} s, ${runs:-?} runs, coverage ${cov:-?}," \
       "corpus $(ls "$corpus" | wc -l) inputs, $((after - before)) new findings (log: $log)"
  [ "$after" -eq "$before" ] || found=1
done
exit "$found"
