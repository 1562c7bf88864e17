#!/bin/sh
# Fails when a C++ file of the repository differs from what clang-format
# (with the root .clang-format) would write.
#   tests/tools/check_format.sh SOURCE_DIR
cd "${1:-.}" || exit 2
if ! command -v clang-format >/dev/null 2>&1; then
  echo "clang-format is missing (apt-get install clang-format)" >&2
  exit 1
fi
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  files=$(git ls-files '*.cc' '*.h')
else
  files=$(find common sim learner arbiter tests -name '*.cc' -o -name '*.h')
fi
[ -n "$files" ] || { echo "no C++ files found" >&2; exit 1; }
# shellcheck disable=SC2086
clang-format --dry-run -Werror $files || {
  echo "run: clang-format -i <files above>" >&2
  exit 1
}
echo "$(echo "$files" | wc -l) files formatted"
