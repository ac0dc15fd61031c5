#!/usr/bin/env bash
# Installs the build into a temporary prefix, checks the layout, and builds a consumer
# against it twice: with CMake (find_package(libsketch)) and with pkg-config.
set -euo pipefail
build="$1" src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
prefix="$tmp/prefix"
cmake --install "$build" --prefix "$prefix" >/dev/null
libdir="$(sed -n 's/^CMAKE_INSTALL_LIBDIR:PATH=//p' "$build/CMakeCache.txt")"
for f in bin/sketchd bin/sketch "$libdir/libsketch.so" include/sketch/session.hpp include/sketch/client.h \
         include/sketch/client.hpp include/sketch/events.hpp include/sketch/errors.hpp include/sketch/model.hpp \
         "$libdir/cmake/libsketch/libsketchConfig.cmake" "$libdir/pkgconfig/libsketch.pc" \
         lib/udev/rules.d/70-sketchd.rules lib/systemd/user/sketchd.socket lib/systemd/user/sketchd.service \
         lib/systemd/system/sketchd-kiosk.socket lib/systemd/system/sketchd-kiosk.service; do
  [[ -e "$prefix/$f" ]] || { echo "missing from the install: $f"; exit 1; }
done
# Only the public API is installed: the wire encoding and the socket path stay private.
if find "$prefix/include" -name 'wire.hpp' -o -name 'socket_path.hpp' -o -name 'model_cli.hpp' | grep -q .; then
  echo "an internal header was installed:"; find "$prefix/include" -name '*.hpp' | sed "s#$prefix/##"; exit 1
fi
[[ -e "$prefix/bin/sketch-viewer" || ! -e "$build/viewer/sketch-viewer" ]] || { echo "missing: bin/sketch-viewer"; exit 1; }
grep -q "ExecStart=$prefix/bin/sketchd" "$prefix/lib/systemd/user/sketchd.service"
# Installed programs run from the prefix (they find libsketch.so through their RPATH).
for cmd in sketch sketchd; do "$prefix/bin/$cmd" --help >/dev/null; done
"$prefix/bin/sketch" mesh "$src/examples/disk.jsonl" -o "$tmp/disk.off" --sls 4 --tec 4 | grep -q "closed manifold"

# 1. CMake
cmake -S "$src/tests/install/consumer" -B "$tmp/cmake-build" -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$tmp/cmake-build" >/dev/null
LD_LIBRARY_PATH="$prefix/$libdir" "$tmp/cmake-build/consumer" "$src/examples/almond.jsonl" | tee "$tmp/a.txt"
# 2. pkg-config
export PKG_CONFIG_PATH="$prefix/$libdir/pkgconfig"
# shellcheck disable=SC2046
c++ -std=c++20 "$src/tests/install/consumer/main.cpp" -o "$tmp/consumer-pc" $(pkg-config --cflags --libs libsketch)
LD_LIBRARY_PATH="$prefix/$libdir" "$tmp/consumer-pc" "$src/examples/almond.jsonl" | tee "$tmp/b.txt"
cmp "$tmp/a.txt" "$tmp/b.txt"
grep -q "^15 strokes, 1581 samples" "$tmp/a.txt"
echo "install test: layout, CMake and pkg-config consumers OK"
