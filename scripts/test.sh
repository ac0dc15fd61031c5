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
