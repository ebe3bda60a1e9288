#!/usr/bin/env bash
# Runs the whole test suite (unit, plugin, end-to-end) with output shown for failures.
# Extra arguments go to ctest, e.g. ./test.sh -R Config
set -euo pipefail
cd "$(dirname "$0")"
if [ ! -f build/CMakeCache.txt ]; then
  echo "test.sh: no build/ yet; run ./setup.sh first" >&2
  exit 2
fi
cmake --build build --parallel "$(nproc)"
ctest --test-dir build --output-on-failure --parallel "$(nproc)" "$@"
