#!/usr/bin/env bash
# Renders every bundled example (examples/gallery.json) with the thesis's parameters, the
# sketch beside the model, into docs/gallery/, and writes docs/gallery.md.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
exec python3 scripts/make-gallery.py "$@"
