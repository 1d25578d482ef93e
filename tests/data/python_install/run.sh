#!/usr/bin/env bash
# Installs the build tree into a fresh prefix and imports the pneumarm Python package
# from the prefix's site-packages with the interpreter it was built for: the installed
# module, not the build tree's, runs a short experiment on the installed data.
set -euo pipefail
build_dir=$1
python=$2
site_dir=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
test -f "$work/prefix/$site_dir/pneumarm/__init__.py"
cd "$work"
PYTHONPATH="$work/prefix/$site_dir" PNEUMARM_DATA_DIR="$work/prefix/share/pneumarm" "$python" - "$work/prefix" <<'PY'
import sys
import pneumarm
prefix = sys.argv[1]
assert pneumarm.__file__.startswith(prefix), pneumarm.__file__
assert pneumarm._pneumarm.__file__.startswith(prefix), pneumarm._pneumarm.__file__
g = pneumarm.gains(134.0)
assert abs(g["kp"] - 17.9) < 0.1, g
e = pneumarm.load_experiment(prefix + "/share/pneumarm/config/experiments/mass_134_spva.yaml")
assert e.name == "mass_134_spva", e.name
print("pneumarm", pneumarm.__file__)
PY
