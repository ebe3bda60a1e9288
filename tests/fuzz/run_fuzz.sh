#!/usr/bin/env bash
# Runs every fuzz target for a bounded time on a seed corpus made from real frames; fails on
# the first finding (libFuzzer exits non-zero and leaves crash-* in the build folder).
#   run_fuzz.sh BUILD_DIR DATA_DIR SECONDS TARGET...
set -euo pipefail
build=$1 data=$2 seconds=$3
shift 3
corpus=$build/corpus
"$build/fuzz_seed_corpus" "$data" "$corpus"
for t in "$@"; do
  mkdir -p "$corpus/$t"
  echo "fuzz_run: $t for ${seconds}s"
  "$build/$t" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    -artifact_prefix="$build/$t-" "$corpus/$t" 2>&1 | tail -n 12
  # pipefail makes a finding fail the script
done
echo "fuzz_run: no findings"
