#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds the release and the ASan+UBSan
# configurations with warnings as errors, and runs every test in both.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
./scripts/install-deps.sh
jobs="$(nproc)"
for preset in release asan; do
  echo "=== $preset: configure and build"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  echo "=== $preset: test"
  ctest --preset "$preset" -j "$jobs" --output-on-failure
done
echo "=== fuzz: libFuzzer targets under ASan+UBSan (clang), ${SKETCH_FUZZ_SECONDS:-30} s each"
cmake --preset fuzz -DSKETCH_FUZZ_SECONDS="${SKETCH_FUZZ_SECONDS:-30}" >/dev/null
cmake --build --preset fuzz -j "$jobs" --target fuzz_descriptor fuzz_pen fuzz_trace
ctest --preset fuzz -j "$jobs" --output-on-failure
