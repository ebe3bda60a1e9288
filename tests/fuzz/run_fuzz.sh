#!/usr/bin/env bash
# Runs every fuzz target for a bounded time (SECONDS each) on seed corpora: real frames for
# the decoders (fuzz_seed_corpus), crops of real text files, the repository's configs and the
# plugins' descriptors for the rest (seed_text_corpus.sh). Without DATA_DIR the targets that
# need it start unseeded, and say so. Fails on the first finding (libFuzzer exits non-zero and
# leaves crash-* in the build folder).
#   run_fuzz.sh BUILD_DIR DATA_DIR SECONDS TARGET...
set -euo pipefail
build=$1 data=$2 seconds=$3
shift 3
here=$(cd "$(dirname "$0")" && pwd)
corpus=$build/corpus
if [ -d "$data/rgbd" ]; then
  rc=0
  "$build/fuzz_seed_corpus" "$data" "$corpus" || rc=$?
  # 3: no frame found (a data folder without them); anything else is the seeder failing.
  [ "$rc" -eq 0 ] || [ "$rc" -eq 3 ] || exit "$rc"
else
  echo "fuzz_run: $data/rgbd absent: the decoders start without seeds from real frames"
fi
bash "$here/seed_text_corpus.sh" "$(cd "$here/../.." && pwd)" "$data" "$corpus"
echo "fuzz_run: $# targets, ${seconds}s each"
for t in "$@"; do
  mkdir -p "$corpus/$t"
  echo "fuzz_run: $t for ${seconds}s"
  "$build/$t" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    -artifact_prefix="$build/$t-" "$corpus/$t" 2>&1 | tail -n 12
  # pipefail makes a finding fail the script
done
echo "fuzz_run: no findings"
