#!/usr/bin/env bash
# Builds the initramfs the live tests boot in QEMU: busybox, the freshly built sketchd,
# sketch, uhid-replay and usbip-tablet with the shared libraries they link (copied from this machine),
# the guest kernel's HID, uhid, USB and USB/IP modules, the traces, and tests/live/guest-init.sh
# as /init.
#
#   make-guest.sh OUT.cpio.gz KERNEL_DIR SKETCHD SKETCH UHID_REPLAY USBIP_TABLET UNPLUG_AFTER TRACE...
set -euo pipefail
out="$1" kernel="$2" sketchd="$3" sketch="$4" replay="$5" usbip="$6" unplug_after="$7"
shift 7
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
busybox="$(command -v busybox || true)"
[[ -n "$busybox" ]] && file -L "$busybox" | grep -q 'statically linked' || {
  echo "make-guest: needs a static busybox (Debian package busybox-static)" >&2
  exit 1
}
root="$(mktemp -d)"
trap 'rm -rf "$root"' EXIT
chmod 755 "$root"  # mktemp made it 0700: the guest's unprivileged user must get in
mkdir -p "$root"/{bin,usr/bin,proc,sys,dev,tmp,run,data,lib/modules}
cp "$busybox" "$root/bin/busybox"
for bin in "$sketchd" "$sketch" "$replay" "$usbip"; do
  # Without debug information: an ASan build's sketch is 130 MB with it, and the unpacked
  # initramfs must fit in the guest's memory.
  strip --strip-debug -o "$root/usr/bin/$(basename "$bin")" "$bin"
  # Every library the program loads, at the same path, and the dynamic loader.
  ldd "$bin" | awk '/=> \// {print $3} /^\t\/lib/ {print $1}' | while read -r lib; do
    [[ -e "$root$lib" ]] || { mkdir -p "$root$(dirname "$lib")"; cp -L "$lib" "$root$lib"; }
  done
done
# libwacom's tablet database, for names and sizes (sketchd reads it at run time).
[[ -d /usr/share/libwacom ]] && { mkdir -p "$root/usr/share"; cp -r /usr/share/libwacom "$root/usr/share/"; }
cp "$kernel"/modules/*.ko "$root/lib/modules/"
for t in "$@"; do cp "$t" "$root/data/"; done
echo "$unplug_after" >"$root/data/unplug_after"
cp "$here/guest-init.sh" "$root/init"
chmod +x "$root/init"
(cd "$root" && find . | "$root/bin/busybox" cpio -o -H newc 2>/dev/null | gzip -1) >"$out"
