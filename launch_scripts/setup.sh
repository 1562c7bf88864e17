#!/usr/bin/env bash
# Installs whatever Debian 12 packages hbf needs and are missing (nothing when
# all are there), then configures and builds hbf.
#
#   launch_scripts/setup.sh [--no-build] [--build-dir DIR]
#
# Needs root (or sudo) only when something must be installed.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="$root/build"
do_build=1
usage() { awk 'NR == 1 { next } /^#/ { sub(/^# ?/, ""); print; next } { exit }' "$0"; }
die() { echo "setup.sh: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --no-build) do_build=0 ;;
    --build-dir) [ $# -ge 2 ] || die "--build-dir needs a value"; build_dir=$2; shift ;;
    -h|--help) usage; exit 0 ;;
    *) die "unknown argument '$1' (try --help)" ;;
  esac
  shift
done

# Build, run and test dependencies, all from Debian 12.
packages=(
  g++ make cmake pkg-config git
  libeigen3-dev
  liblcm-dev liblcm-bin liblcm-java libjchart2d-java default-jdk
  libmujoco-dev
  libboost-program-options-dev
  libsodium-dev
  libgtest-dev googletest
  iproute2 util-linux nftables procps
  clang-format
  xvfb xauth x11-utils
  python3 python3-matplotlib python3-numpy
  tmux
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null; then sudo=(sudo); else
      echo "setup: these packages are missing and I am not root: ${missing[*]}" >&2
      exit 1
    fi
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all Debian packages present"
fi

if [ "$do_build" -eq 1 ]; then
  jobs=$(nproc 2>/dev/null || echo 2)
  cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build_dir" -j"$jobs"
  echo "setup: built hbf in $build_dir"
fi
