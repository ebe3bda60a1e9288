#!/usr/bin/env bash
# Builds the libFuzzer targets (decoders, config loader, text and dataset readers, plugin
# descriptor check) with clang + ASan/UBSan into build-fuzz/ and runs each for FUZZ_SECONDS
# (default 30) from a seed corpus: real frames for the decoders, crops of ../shared/data's text
# files for the readers (skipped, with a message, without it), the repository's configs for the
# config loader. Any finding fails. The budget is per target: 9 targets x 30 s = 4.5 min of
# fuzzing, plus seeding (seconds) and the build.
#   tests/fuzz/ci.sh            (from the project root; .ci/run calls it after ./test.sh)
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${FUZZ_SECONDS:-30}
if [ ! -f build-fuzz/CMakeCache.txt ]; then
  cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWISP_FUZZ=ON \
        -DWISP_BUILD_TESTS=OFF -DWISP_BUILD_BENCH=OFF \
        -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DFUZZ_SECONDS="$seconds" > /dev/null
else
  cmake build-fuzz -DFUZZ_SECONDS="$seconds" > /dev/null
fi
ninja -C build-fuzz fuzz_run
