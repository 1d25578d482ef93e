#!/usr/bin/env bash
# Installs the build tree into a fresh prefix, builds the hardware-side consumer against
# the hw component alone (find_package COMPONENTS hw, pneumarm::io_hw), checks that no
# MuJoCo header reached its compilation and no MuJoCo library its link, and runs it.
set -euo pipefail
build_dir=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
# the simulation's and the fits' CMake packages made unfindable: the hw component must
# not ask for them (its CMakeLists.txt checks the pkg-config ones)
cmake -S "$source_dir/tests/data/hw_consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS=-MD \
  -DCMAKE_DISABLE_FIND_PACKAGE_mujoco=ON -DCMAKE_DISABLE_FIND_PACKAGE_Ceres=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_urdfdom=ON -DCMAKE_DISABLE_FIND_PACKAGE_tinyxml2=ON >/dev/null
cmake --build "$work/build" -j2 >/dev/null
deps=$(find "$work/build" -name 'main.cpp.o.d' -o -name 'main.cpp.d' | head -1)
test -n "$deps" || { echo "no dependency file" >&2; exit 1; }
if grep -q 'mujoco' "$deps"; then
  echo "a MuJoCo header reached the hardware-side consumer:" >&2
  grep -o '[^ ]*mujoco[^ ]*' "$deps" | sort -u >&2
  exit 1
fi
if grep -rqi 'mujoco' "$work/build/CMakeFiles/hw_consumer.dir/link.txt"; then
  echo "MuJoCo is on the hardware-side consumer's link line" >&2
  exit 1
fi
if ldd "$work/build/hw_consumer" | grep -qi mujoco; then
  echo "the hardware-side consumer needs libmujoco" >&2
  exit 1
fi
"$work/build/hw_consumer" "$work/prefix/share/pneumarm/config/steiner.yaml"
