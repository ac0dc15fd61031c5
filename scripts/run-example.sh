#!/usr/bin/env bash
# The main job on a bundled example, no tablet needed: installs what is missing, builds,
# and turns examples/almond.jsonl into out/model.obj and out/model.stl.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
./scripts/install-deps.sh
cmake --preset release -DSKETCH_BUILD_TESTS=OFF -DSKETCH_BUILD_BENCH=OFF >/dev/null
cmake --build --preset release --target sketch_cli
mkdir -p out
session=examples/almond.jsonl
for ext in obj stl; do
  ./build/release/libsketch/tools/sketch mesh "$session" -o "out/model.$ext" --ic 0.6
done
echo "run-example: modelled $session; wrote $(pwd)/out/model.obj and $(pwd)/out/model.stl"
