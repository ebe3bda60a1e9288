#!/usr/bin/env bash
# Installs wisp from the build tree into a temporary prefix, builds the out-of-tree plugin in
# this folder against the installed package, and runs the installed `wisp` with it by YAML.
#   run_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"
cmake -S "$src/tests/out_of_tree" -B "$tmp/build" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$tmp/prefix" > "$tmp/configure.log" || { cat "$tmp/configure.log"; exit 1; }
cmake --build "$tmp/build" > "$tmp/build.log" || { cat "$tmp/build.log"; exit 1; }
test -f "$tmp/build/wisp_plugin_dead_reckoning.so"
test -f "$tmp/build/wisp_plugin_wall_distance.so"
test -f "$tmp/build/wisp_plugin_wheel_ticks_source.so"
test -f "$tmp/build/wisp_plugin_wheel_ticks_odometry.so"

cat > "$tmp/run.yaml" <<YAML
plugin_path: [$tmp/build]
run: {name: out_of_tree, seed: 3}
sources:
  - type: sim
    robot: {laps: 1}
sensors:
  - type: odometry
    inputs: [odom]
estimator:
  type: dead_reckoning
  start_x_m: 0
YAML
"$tmp/prefix/bin/wisp" run "$tmp/run.yaml" --quiet --output "$tmp/out"
test -s "$tmp/out/trajectory.tum"
grep -q '"poses"' "$tmp/out/metrics.json"
# (Output to files, then grep: `cmd | grep -q` under pipefail fails when grep stops reading.)
"$tmp/prefix/bin/wisp" plugins --plugin-path "$tmp/build" > "$tmp/plugins.txt"
grep -q dead_reckoning "$tmp/plugins.txt"
# The installed wisp finds its own plugins next to itself, not in the build tree.
"$tmp/prefix/bin/wisp" plugins --json > "$tmp/plugins.json" 2>/dev/null
grep -q "$tmp/prefix/lib/wisp/plugins/wisp_plugin_sim.so" "$tmp/plugins.json"

# A measurement type core does not know (wall_distance's PoseResidualModel), used by the graph
# and by the EKF with no change to core: with it, the drift of odometry alone shrinks.
ate() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['ate_rmse_m'])" "$1"; }
for estimator in graph ekf; do
  for with in no yes; do
    sensors="  - {type: odometry, inputs: [odom]}"
    [ "$with" = yes ] && sensors="$sensors
  - {type: wall_distance, inputs: [groundtruth], wall_y_m: -5, sigma_m: 0.05}"
    cat > "$tmp/wall_${estimator}_${with}.yaml" <<YAML
plugin_path: [$tmp/build]
run: {name: wall, seed: 3}
sources:
  - type: sim
    robot: {laps: 2}
    odometry: {rate_hz: 50, noise_trans: 0.05, noise_rot: 0.05, noise_rot_per_m: 0.02}
sensors:
$sensors
estimator: {type: $estimator}
YAML
    "$tmp/prefix/bin/wisp" run "$tmp/wall_${estimator}_${with}.yaml" --quiet --output "$tmp/wall_${estimator}_$with"
  done
  without=$(ate "$tmp/wall_${estimator}_no/metrics.json")
  with_wall=$(ate "$tmp/wall_${estimator}_yes/metrics.json")
  echo "$estimator: ATE $without m with odometry alone, $with_wall m with the wall distances"
  python3 -c "import sys; sys.exit(0 if float(sys.argv[2]) < 0.8 * float(sys.argv[1]) else 1)" \
    "$without" "$with_wall" || { echo "$estimator did not use the wall distances"; exit 1; }
done
grep -q '"factors.model.wall_distance"' "$tmp/wall_graph_yes/metrics.json"
grep -q '"updates.wall_distance.applied"' "$tmp/wall_ekf_yes/metrics.json"

# A sample type core does not know (wheel_ticks.hpp), agreed on by an out-of-tree source and
# sensor: the counts of a noise-free circle become arcs, whose chain is the circle again.
for estimator in dead_reckoning graph; do
  cat > "$tmp/ticks_$estimator.yaml" <<YAML
plugin_path: [$tmp/build]
run: {name: ticks, seed: 1}
sources:
  - {type: wheel_ticks_source, radius_m: 5, laps: 1}
sensors:
  - {type: wheel_ticks_odometry, inputs: [ticks]}
estimator: {type: $estimator}
evaluation: {align: none}
YAML
  "$tmp/prefix/bin/wisp" run "$tmp/ticks_$estimator.yaml" --quiet --output "$tmp/ticks_$estimator"
  ticks_ate=$(ate "$tmp/ticks_$estimator/metrics.json")
  echo "$estimator on wheel ticks: ATE $ticks_ate m over a 31 m circle"
  python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) < 1e-3 else 1)" "$ticks_ate" ||
    { echo "the wheel ticks did not reach $estimator as arcs"; exit 1; }
done
steps=$(python3 -c "import json,sys; print(int(json.load(open(sys.argv[1]))['sensors']['wheel_ticks_odometry']['steps']))" "$tmp/ticks_graph/metrics.json")
[ "$steps" = 628 ] || { echo "expected 628 odometry steps (20 Hz over 31.4 s), found $steps"; exit 1; }
echo "out-of-tree plugins built, found and run; their measurement type used by graph and EKF, their sample type passed from source to sensor"
