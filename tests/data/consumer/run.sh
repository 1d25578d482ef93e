#!/usr/bin/env bash
# Installs the build tree into a fresh prefix, builds the consumer project against it
# with find_package(pneumarm), and runs it on the installed model.
set -euo pipefail
build_dir=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
cmake -S "$source_dir/tests/data/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/build" -j2 >/dev/null
test -x "$work/prefix/bin/pneumarm"
test -f "$work/prefix/share/pneumarm/config/robot.yaml" -o -d "$work/prefix/share/pneumarm/config"
"$work/build/consumer" "$work/prefix/share/pneumarm/mjcf/scene.xml"
