#!/usr/bin/env bash
# Sets wire up on Debian 12: installs the Debian packages it needs (only the
# missing ones; apt-get update runs once, and only then), then configures and
# builds into build/. Safe to run again.
#
#   tools/setup.sh [--no-build] [--build-dir DIR] [--build-type TYPE] [-- extra cmake args]
set -euo pipefail

cd "$(dirname "$0")/.."
build_dir=build
build_type=Release
do_build=1
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --no-build) do_build=0 ;;
    --build-dir) build_dir=$2; shift ;;
    --build-type) build_type=$2; shift ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "setup.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done

packages=(
  build-essential cmake ninja-build ccache pkg-config git python3
  libbullet-dev libeigen3-dev libyaml-cpp-dev libassimp-dev
  libosmesa6-dev libpng-dev libstb-dev fonts-dejavu-core
  libtorch-dev libopenblas0-pthread libblas-dev python3-matplotlib
  libcli11-dev libspdlog-dev libfmt-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libnlopt-cxx-dev
  pybind11-dev python3-dev python3-numpy python3-pytest
  ffmpeg libavcodec-dev libavformat-dev libavutil-dev libswscale-dev
  clang libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
  sudo=()
  [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# LibTorch on Debian calls whatever libblas.so.3 is selected; make it OpenBLAS
# (the reference BLAS is 5-10x slower for training).
openblas=/usr/lib/x86_64-linux-gnu/openblas-pthread/libblas.so.3
if [ -e "$openblas" ] && [ "$(readlink -f /usr/lib/x86_64-linux-gnu/libblas.so.3)" != "$openblas" ]; then
  [ "$(id -u)" -eq 0 ] && update-alternatives --set libblas.so.3-x86_64-linux-gnu "$openblas" >/dev/null || true
fi

[ "$do_build" -eq 1 ] || exit 0
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="$build_type" "${extra[@]}" >/dev/null
cmake --build "$build_dir" -j "$jobs"
