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
echo "out-of-tree plugin built, found and run"
