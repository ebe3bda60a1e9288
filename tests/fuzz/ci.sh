#!/usr/bin/env bash
# Builds the libFuzzer targets (decoders, config loader, text and dataset readers) with clang + ASan/UBSan
# into build-fuzz/ and runs each for FUZZ_SECONDS (default 30) from a seed corpus (real frames
# for the decoders). Any finding fails.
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
