#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds the release and the ASan+UBSan
# configurations with warnings as errors, and runs every test in both.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
start=$SECONDS
# Each phase's wall time, so a slow CI run says where the time went.
phase() { echo "=== [$((SECONDS - start)) s] $*"; }
./scripts/install-deps.sh
jobs="$(nproc)"
# The live tests (QEMU + uhid) fail instead of skipping when something they need is missing.
export SKETCH_REQUIRE_LIVE=1
# So do the glTF validator and browser tests (npm packages from tests/npm, Chromium).
export SKETCH_REQUIRE_NPM=1
# The tests that read ../shared (real tablets' recordings) skip without it, saying so,
# unless SKETCH_REQUIRE_SHARED=1 (.ci/run sets it): then its absence fails here, at once.
shared="${SKETCH_SHARED_TRACES:-$(cd .. && pwd)/shared/traces}"
if [[ ! -d "$shared/recordings" ]]; then
  if [[ "${SKETCH_REQUIRE_SHARED:-0}" == 1 ]]; then
    echo "test.sh: SKETCH_REQUIRE_SHARED=1 but the shared traces are not at $shared" >&2
    exit 1
  fi
  echo "test.sh: no shared traces at $shared: the tests that replay real tablets' recordings will skip"
fi
for preset in release asan; do
  phase "$preset: configure and build"
  cmake --preset "$preset" -DSKETCH_BUILD_TESTS=ON >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  phase "$preset: test"
  ctest --preset "$preset" -j "$jobs" --output-on-failure
done
phase "package: .deb from the release build, installed with dpkg -i, run from /usr/bin"
(cd build/release && cpack -G DEB >/dev/null)
deb="$(ls build/release/sketchform_*_amd64.deb | head -n 1)"
dpkg -i "$deb" >/dev/null
tmp="$(mktemp -d)"
/usr/bin/sketch decode examples/almond.hid.txt -o "$tmp/almond.jsonl"
/usr/bin/sketch mesh "$tmp/almond.jsonl" -o "$tmp/almond.stl" --sls 2 --tec 2 --ic 0.6
/usr/bin/sketchd --help >/dev/null
rm -rf "$tmp"
echo "package: $deb installed and ran"

phase "fuzz: libFuzzer targets under ASan+UBSan (clang), ${SKETCH_FUZZ_SECONDS:-20} s each"
cmake --preset fuzz -DSKETCH_FUZZ_SECONDS="${SKETCH_FUZZ_SECONDS:-20}" >/dev/null
cmake --build --preset fuzz -j "$jobs" --target fuzz_descriptor fuzz_pen fuzz_pad fuzz_trace fuzz_drawing fuzz_wire fuzz_session fuzz_settings \
  fuzz_image fuzz_device_table
ctest --preset fuzz -j "$jobs" --output-on-failure
phase "done"
