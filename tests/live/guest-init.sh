#!/bin/busybox sh
# /init of the live-test guest (tests/live/make-guest.sh builds the initramfs). Runs the
# scenario against real hidraw nodes made by /dev/uhid, then prints every log between
# "@@ FILE name" and "@@ END" on the serial console for the host test to read.
/bin/busybox --install -s /bin
export PATH=/usr/bin:/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
mount -t tmpfs tmpfs /run
mount -t tmpfs tmpfs /tmp
for m in hid uhid hid-generic usb-common usbcore usbip-core vhci-hcd usbhid; do
  insmod /lib/modules/$m.ko || echo "@@ FAIL insmod $m"
done

# Waits up to 30 s for a file to exist / to contain a pattern.
wait_file() { i=0; while [ ! -e "$1" ] && [ $i -lt 300 ]; do sleep 0.1; i=$((i + 1)); done; }
wait_grep() { i=0; while ! grep -q "$1" "$2" 2>/dev/null && [ $i -lt 300 ]; do sleep 0.1; i=$((i + 1)); done; }

S=/run/sketchd/samples.sock
PEN=/data/Wacom_PenPartner__hidrecord.hid.txt

# 1. A tablet plugged in before the daemon starts: --list sees it, the daemon opens it at
#    start-up (and records it), and its reports reach two clients (binary and JSON).
uhid-replay --speed 2 --wait-file /tmp/go1 /data/almond.hid.txt >/tmp/replay1.log 2>&1 &
R1=$!
wait_file /sys/class/hidraw/hidraw0
sketchd --list >/tmp/list.txt 2>&1
# ... and as a user the node's permissions (root 0600, no udev rules here) keep out.
mkdir -p /etc
echo "nobody:x:65534:65534:nobody:/:/bin/sh" >/etc/passwd
echo "nogroup:x:65534:" >/etc/group
su -s /bin/sh nobody -c "sketchd --list" >/tmp/list-nobody.txt 2>&1
sketchd --socket $S --record /tmp/rec >/tmp/sketchd.log 2>&1 &
D=$!
wait_file $S
sketch listen --socket $S >/tmp/listen.txt 2>&1 &
L1=$!
sketch listen --socket $S --json >/tmp/listen.jsonl 2>&1 &
L2=$!
wait_grep "device 1 added" /tmp/listen.txt
wait_grep '"type":"device"' /tmp/listen.jsonl
touch /tmp/go1
wait $R1

# 2. Hotplug: a second tablet appears while the daemon runs, then is unplugged in the
#    middle of a stroke, its last reports written back to back just before.
uhid-replay --speed 4 --unplug-after "$(cat /data/unplug_after)" --burst-end 60 $PEN >/tmp/replay2.log 2>&1
sleep 0.5

# 3. A tablet the device table initializes (Graphire4: feature report 02 02), here the
#    PenStation2's descriptor under the Graphire4's id.
uhid-replay --speed 4 --id 056a:0015 --unplug-after 50 $PEN >/tmp/replay3.log 2>&1
sleep 0.5

# 4. A whole USB tablet through the kernel's USB stack (USB/IP): the device table's init
#    reads its parameter string 200 with libusb, which switches it to vendor mode and
#    gives the ranges; its last 64 reports come back to back and it is unplugged at once,
#    so reports are still queued in the kernel when the device goes.
usbip-tablet --speed 2 --after-string 200 --burst-end 64 /data/huion-usb.hid.txt >/tmp/usbip.log 2>&1
sleep 0.5

# 5. One recording per vendor family read by its layout, not its descriptor (when the
#    shared corpus was there to copy them from): KYE's report 0x10 with the table's init
#    feature report; a UC-Logic v1 tablet as a whole USB device, whose parameter string
#    100 switches it to its proprietary report 7; an XP-Pen Deco 01 V2's report 7.
if [ -e /data/KYE_EasyPen_M406__dumps_pen_coords.hid.txt ]; then
  uhid-replay --speed 4 /data/KYE_EasyPen_M406__dumps_pen_coords.hid.txt >/tmp/replay-kye.log 2>&1
  sleep 0.5
  usbip-tablet --speed 4 --after-string 100 /data/Huion_580__dumps_proprietary_pen_pressure.hid.txt \
    >/tmp/usbip-580.log 2>&1
  sleep 0.5
  uhid-replay --speed 4 /data/XP-Pen_Deco_01_v2_revb__dumps_pen_coords.hid.txt >/tmp/replay-deco2.log 2>&1
  sleep 0.5
fi

kill -TERM $D
wait $D
echo "sketchd exit $?" >/tmp/exit.txt
wait $L1 $L2
echo
for f in list.txt list-nobody.txt sketchd.log listen.txt listen.jsonl replay1.log replay2.log replay3.log usbip.log \
         replay-kye.log usbip-580.log replay-deco2.log exit.txt; do
  [ -e /tmp/$f ] || continue
  echo "@@ FILE $f"
  cat /tmp/$f
  echo "@@ END"
done
for f in /tmp/rec/*; do
  echo "@@ FILE rec/${f##*/}"
  cat "$f"
  echo "@@ END"
done
echo "@@ DONE"
poweroff -f
