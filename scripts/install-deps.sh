#!/usr/bin/env bash
# Installs the Debian packages listed in deps/debian-packages.txt that are missing,
# and the live tests' guest kernel (scripts/guest-kernel.sh). Non-interactive and
# idempotent: a second run installs nothing and touches no network.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
list="$here/deps/debian-packages.txt"

mapfile -t wanted < <(sed -e 's/#.*//' -e 's/[[:space:]]//g' "$list" | grep -v '^$')
missing=()
for pkg in "${wanted[@]}"; do
  status="$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)"
  [[ "$status" == "install ok installed" ]] || missing+=("$pkg")
done

sudo=""
if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#wanted[@]} packages present"
else
  echo "install-deps: installing ${#missing[@]} missing packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# npm: Debian's package, unless the machine's Node.js brings its own (NodeSource's does,
# and conflicts with Debian's).
if ! command -v npm >/dev/null; then
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get install -y -qq --no-install-recommends npm
fi
# The tests' npm packages (the glTF validator, <model-viewer>), as the lock file pins them.
if [[ ! -f "$here/tests/npm/node_modules/.package-lock.json" ]] ||
   [[ "$here/tests/npm/package-lock.json" -nt "$here/tests/npm/node_modules/.package-lock.json" ]]; then
  npm ci --prefix "$here/tests/npm" --no-audit --no-fund --loglevel=error >/dev/null
fi
# The live tests' guest kernel: downloaded from Debian's archive once, never installed.
if ! $sudo "$here/scripts/guest-kernel.sh" >/dev/null; then
  $sudo apt-get update -qq
  $sudo "$here/scripts/guest-kernel.sh" >/dev/null
fi
