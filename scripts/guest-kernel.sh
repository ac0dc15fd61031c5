#!/usr/bin/env bash
# Fetches Debian 12's own kernel for the live tests (tests/live): the host kernel of a CI
# VM may have no uhid, so the tests boot this one in QEMU and make virtual tablets with
# /dev/uhid there. Downloads the linux-image package that linux-image-amd64 depends on
# (apt-get download: nothing is installed on the host) and keeps only vmlinuz and the
# modules the guest loads. Idempotent: prints the directory and exits when present.
#
#   scripts/guest-kernel.sh [DIR]    (default: $SKETCH_GUEST_KERNEL or /var/cache/sketchform/guest-kernel)
set -euo pipefail
dir="${1:-${SKETCH_GUEST_KERNEL:-/var/cache/sketchform/guest-kernel}}"
if [[ -f "$dir/vmlinuz" && -f "$dir/modules/uhid.ko" && -f "$dir/modules/vhci-hcd.ko" ]]; then
  echo "$dir"
  exit 0
fi
pkg="$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/ {print $2; exit}')"
if [[ -z "$pkg" ]]; then
  echo "guest-kernel: cannot resolve linux-image-amd64 (apt-get update?)" >&2
  exit 1
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
(cd "$work" && apt-get download -q "$pkg" >/dev/null 2>&1) || {
  echo "guest-kernel: apt-get download $pkg failed" >&2
  exit 1
}
dpkg-deb -x "$work"/"$pkg"_*.deb "$work/root"
mkdir -p "$dir/modules"
cp "$work"/root/boot/vmlinuz-* "$dir/vmlinuz"
drivers="$(echo "$work"/root/lib/modules/*/kernel/drivers)"
# HID and uhid; USB core, the USB/IP virtual host controller and usbhid (a whole emulated
# USB tablet), in the order the guest loads them.
for m in hid/hid hid/uhid hid/hid-generic usb/common/usb-common usb/core/usbcore usb/usbip/usbip-core \
         usb/usbip/vhci-hcd hid/usbhid/usbhid; do
  name="${m##*/}"
  if [[ -f "$drivers/$m.ko" ]]; then cp "$drivers/$m.ko" "$dir/modules/"
  elif [[ -f "$drivers/$m.ko.xz" ]]; then xz -dc "$drivers/$m.ko.xz" >"$dir/modules/$name.ko"
  else echo "guest-kernel: $pkg has no $name module" >&2; exit 1
  fi
done
echo "$pkg" >"$dir/package"
echo "$dir"
