#!/usr/bin/env bash
# `sketch batch` then `sketch gallery`, and the page in headless Chromium: every model
# loads (the page counts <model-viewer>'s load events), no error on the console, and a
# screenshot (gallery.png in OUT_DIR, to look at). Also: a crash of one input costs that
# input only (SKETCH_BATCH_TEST_CRASH), and the batch says so and exits 1.
#   gallery_test.sh SKETCH_BINARY SOURCE_DIR OUT_DIR
set -euo pipefail
sketch="$1" src="$2" out="$3"
if ! command -v chromium >/dev/null || [[ ! -d "$src/tests/npm/node_modules/@google/model-viewer" ]]; then
  if [[ "${SKETCH_REQUIRE_NPM:-0}" == 1 ]]; then echo "chromium or npm packages missing" >&2; exit 1; fi
  echo "SKIP: chromium or tests/npm/node_modules missing"
  exit 0
fi
rm -rf "$out" && mkdir -p "$out"
ex="$src/examples"
# The batch: three sessions and a trace; the dress's process crashes on purpose.
set +e
SKETCH_BATCH_TEST_CRASH=dress "$sketch" batch "$ex/almond.jsonl" "$ex/hand.hid.txt" "$ex/fish.jsonl" "$ex/dress.jsonl" \
  -o "$out/models" --format glb,png --sls 4 >"$out/batch.txt" 2>&1
rc=$?
set -e
cat "$out/batch.txt"
[[ $rc == 1 ]] || { echo "batch should exit 1 when an input failed (got $rc)"; exit 1; }
grep -q "crashed" "$out/batch.txt" || { echo "the crash is not in the summary"; exit 1; }
grep -q "3 of 4 modelled" "$out/batch.txt" || { echo "the other inputs did not all get models"; exit 1; }
for m in almond hand fish; do [[ -s "$out/models/$m.glb" && -s "$out/models/$m.png" ]] || { echo "no $m.glb/png"; exit 1; }; done
ls "$out/models" | grep -q "\.tmp" && { echo "a temporary file was left"; exit 1; }
"$sketch" gallery "$out/models" | tee "$out/gallery.txt"
grep -q "sketch serve" "$out/gallery.txt" || { echo "sketch gallery does not say how to look at it"; exit 1; }
# Served over HTTP (model-viewer fetches the GLBs) by sketch serve, as a kiosk's browser
# would see it.
"$sketch" serve "$out/models" --listen 127.0.0.1:0 >"$out/serve.txt" 2>&1 &
server=$!
trap 'kill $server 2>/dev/null || true' EXIT
for _ in $(seq 100); do grep -q "http://" "$out/serve.txt" 2>/dev/null && break; sleep 0.1; done
port=$(sed -nE 's|.*http://127\.0\.0\.1:([0-9]+)/.*|\1|p' "$out/serve.txt")
[[ -n "$port" ]] || { echo "sketch serve did not start"; cat "$out/serve.txt"; exit 1; }
chrome=(chromium --headless=new --no-sandbox --enable-unsafe-swiftshader --use-angle=swiftshader
        --window-size=1280,1400 --virtual-time-budget=30000)
"${chrome[@]}" --enable-logging=stderr --v=0 --dump-dom "http://127.0.0.1:$port/index.html" >"$out/dom.html" 2>"$out/console.txt"
body=$(grep -o '<body[^>]*>' "$out/dom.html")
echo "page: $body"
models=$(sed -E 's/.*data-models="([0-9]+)".*/\1/' <<<"$body")
loaded=$(sed -E 's/.*data-loaded="([0-9]+)".*/\1/' <<<"$body")
errors=$(sed -E 's/.*data-errors="([0-9]+)".*/\1/' <<<"$body")
[[ "$models" == 3 && "$loaded" == 3 && "$errors" == 0 ]] || { echo "models $models, loaded $loaded, errors $errors"; exit 1; }
if grep -E 'CONSOLE.*(error|Error|Uncaught)' "$out/console.txt"; then echo "console errors"; exit 1; fi
"${chrome[@]}" --screenshot="$out/gallery.png" "http://127.0.0.1:$port/index.html" >/dev/null 2>&1
[[ -s "$out/gallery.png" ]] || { echo "no screenshot"; exit 1; }
echo "gallery: $loaded models loaded, screenshot $out/gallery.png"
