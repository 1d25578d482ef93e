#!/usr/bin/env bash
# A controller plugin built outside the tree: installs the build tree into a fresh
# prefix, builds docs/examples/plugin (the pva_ff law's math through the plugin ABI)
# against it with find_package(pneumarm COMPONENTS control), and runs it with the
# installed program on the first 20 s of the variable-mass Table 2 run:
# - `run`: its log is byte-identical to the built-in pva_ff's, and its tracking error is
#   under 0.7 of the same plugin with its feed-forward off (feedforward_scale: 0, the
#   PPVA), as the feed-forward's design predicts (the linear model's a1 dy_d / a0d share
#   removed; observed 1.66 against 3.03 mm);
# - `deploy --plant sim` and `deploy` against `emulate --lockstep`: it runs to the end
#   (exit 0) and its log is byte-identical to the built-in pva_ff's in the same loop;
# - a parameter outside the range the plugin declares is refused, exit 2, naming it.
set -euo pipefail
build_dir=$1
source_dir=$2
work=$(mktemp -d)
emulator=""
cleanup() {
  if [ -n "$emulator" ]; then kill "$emulator" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
cmake -S "$source_dir/docs/examples/plugin" -B "$work/plugin" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/plugin" -j2 >/dev/null
test -f "$work/plugin/libpva_ff_plugin.so"
pneumarm="$work/prefix/bin/pneumarm"

# the experiments: variable_pva_ff.yaml's settings, 20 s, the law as given; the plugin's
# library relative to the experiment's folder
mkdir "$work/exp"
experiment() {  # name, then the controller's lines after its type
  local name=$1
  shift
  {
    echo "name: $name"
    echo "mass_case: \"variable\""
    echo "duration_s: 20"
    echo "control_period_s: 0.0018"
    echo "physics_timestep_s: 0.0018"
    echo "physics_coupling: position"
    echo "seed: 1"
    echo "controller:"
    printf '  %s\n' "$@"
    echo "  nominal_mass_kg: 134"
    echo "  differentiator:"
    echo "    acceleration_filter: {cutoff_hz: 25, order: butterworth2}"
    echo "trajectories: {joint1: table2, joint3: table2, joint4: table2}"
  } > "$work/exp/$name.yaml"
}
experiment builtin "type: pva_ff" "pva_ff: {gains: scheduled}"
experiment plugin "type: plugin" "library: ../plugin/libpva_ff_plugin.so"
experiment plugin_no_ff "type: plugin" "library: ../plugin/libpva_ff_plugin.so" \
  "params: {feedforward_scale: 0}"
experiment plugin_bad "type: plugin" "library: ../plugin/libpva_ff_plugin.so" \
  "params: {gain_scale: 9}"

tracking_max_mm() {
  /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["tracking_max_mm"])' "$1"
}

# run
for name in builtin plugin plugin_no_ff; do
  "$pneumarm" run "$work/exp/$name.yaml" --out "$work/run_$name" >/dev/null
done
cmp "$work/run_builtin/log.csv" "$work/run_plugin/log.csv"
ff=$(tracking_max_mm "$work/run_plugin/metrics.json")
no_ff=$(tracking_max_mm "$work/run_plugin_no_ff/metrics.json")
echo "run: tracking max ${ff} mm with the feed-forward, ${no_ff} mm without"
/usr/bin/python3 -c 'import sys; sys.exit(0 if float(sys.argv[1]) < 0.7 * float(sys.argv[2]) else 1)' \
  "$ff" "$no_ff" || { echo "the feed-forward did not cut the tracking error" >&2; exit 1; }

# a parameter out of its declared range: exit 2 before any work, naming file and key
status=0
message=$("$pneumarm" run "$work/exp/plugin_bad.yaml" --out "$work/run_bad" 2>&1) || status=$?
test "$status" -eq 2 || { echo "exit $status for an out-of-range parameter" >&2; exit 1; }
grep -q "plugin_bad.yaml: controller.params.gain_scale: expected a number in \[0.25, 4\]" \
  <<< "$message" || { echo "unexpected message: $message" >&2; exit 1; }
test ! -e "$work/run_bad"

# deploy on the simulated plant
for name in builtin plugin; do
  "$pneumarm" deploy --plant sim --experiment "$work/exp/$name.yaml" --out "$work/sim_$name" \
    --unpaced --no-realtime >/dev/null
done
cmp "$work/sim_builtin/log.csv" "$work/sim_plugin/log.csv"

# deploy against the emulated unit, in lockstep (the same run whatever the scheduling)
for name in builtin plugin; do
  "$pneumarm" emulate "$work/exp/$name.yaml" --listen 127.0.0.1:0 --lockstep --no-realtime \
    --exit-after 120 > "$work/emulate_$name.txt" 2>&1 &
  emulator=$!
  port=""
  for _ in $(seq 100); do
    port=$(sed -n 's/.*listening on 127\.0\.0\.1:\([0-9]*\).*/\1/p' "$work/emulate_$name.txt")
    [ -n "$port" ] && break
    sleep 0.1
  done
  test -n "$port" || { echo "the emulator did not listen" >&2; cat "$work/emulate_$name.txt" >&2; exit 1; }
  "$pneumarm" deploy --plant "modbus-tcp://127.0.0.1:$port" --experiment "$work/exp/$name.yaml" \
    --out "$work/unit_$name" --duration 5 --unpaced --no-realtime >/dev/null
  kill "$emulator"
  wait "$emulator" || true
  emulator=""
done
cmp "$work/unit_builtin/log.csv" "$work/unit_plugin/log.csv"
echo "deploy: the plugin's logs equal the built-in pva_ff's on the simulated plant and the emulated unit"
