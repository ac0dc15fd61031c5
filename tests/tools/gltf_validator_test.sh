#!/usr/bin/env bash
# Every glTF/GLB `sketch mesh` writes passes the Khronos glTF validator (npm gltf-validator,
# installed by scripts/test.sh into tests/npm/node_modules) with no errors and no warnings: plain GLB,
# glTF with its buffer inline, quantized GLB with the canvas as a texture, a simplified
# one, and a drawing of several parts.
#   gltf_validator_test.sh SKETCH_BINARY SOURCE_DIR OUT_DIR
set -euo pipefail
sketch="$1" src="$2" out="$3"
validator="$src/tests/npm/validate-gltf.mjs"
if [[ ! -d "$src/tests/npm/node_modules/gltf-validator" ]] || ! command -v node >/dev/null; then
  if [[ "${SKETCH_REQUIRE_NPM:-0}" == 1 ]]; then
    echo "gltf-validator is not installed (npm ci --prefix tests/npm) and SKETCH_REQUIRE_NPM=1" >&2
    exit 1
  fi
  echo "SKIP: gltf-validator not installed (npm ci --prefix tests/npm)"
  exit 0
fi
mkdir -p "$out"
ex="$src/examples"
"$sketch" mesh "$ex/almond.jsonl" -o "$out/almond.glb" --sls 3 >/dev/null
"$sketch" mesh "$ex/fish.jsonl" -o "$out/fish.gltf" --sls 3 >/dev/null
"$sketch" mesh "$ex/almond.jsonl" -o "$out/almond-q.glb" --sls 2 --quantize --texture >/dev/null
"$sketch" mesh "$ex/hand.jsonl" -o "$out/hand-small.glb" --sls 2 --max-triangles 20000 --texture >/dev/null
"$sketch" mesh "$ex/leaf.jsonl" -o "$out/leaf.glb" --sls 3 --ic 0 --thickness 24 >/dev/null
node "$validator" "$out/almond.glb" "$out/fish.gltf" "$out/almond-q.glb" "$out/hand-small.glb" "$out/leaf.glb"
