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

# The daemon, its clients and the tablets (every uhid-replay and usbip-tablet) on the first
# CPU, the flood of stage 6 alone on the second. A tablet is hardware: it never waits for
# a CPU. Its stand-in here does, and on a loaded host one emulated CPU can stall for a
# tenth of a second while the other runs on: a tablet's stand-in running while the reader
# cannot would fill the kernel's queue (63 reports) faster than any tablet. On one CPU
# they stall together, and the replay, paced as a tablet is, sends nothing in a burst.
taskset -p -c 0 $$ >/tmp/affinity.txt 2>&1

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
uhid-replay --speed 4 --unplug-after "$(cat /data/unplug_after)" --burst-end 60 --wait-added /tmp/listen.txt $PEN \
  >/tmp/replay2.log 2>&1
sleep 0.5

# 3. A tablet the device table initializes (Graphire4: feature report 02 02), here the
#    PenStation2's descriptor under the Graphire4's id.
uhid-replay --speed 4 --id 056a:0015 --unplug-after 50 --wait-added /tmp/listen.txt $PEN >/tmp/replay3.log 2>&1
sleep 0.5

# 4. A whole USB tablet through the kernel's USB stack (USB/IP): the device table's init
#    reads its parameter string 200 with libusb, which switches it to vendor mode and
#    gives the ranges; its last 48 reports come back to back and it is unplugged at once,
#    so reports are still queued in the kernel when the device goes (48: within the 63 a
#    reader's kernel queue holds, which a reader on a busy machine may not empty in time).
usbip-tablet --speed 2 --after-string 200 --burst-end 48 /data/huion-usb.hid.txt >/tmp/usbip.log 2>&1
sleep 0.5

# 5. One recording per vendor family read by its layout, not its descriptor (when the
#    shared corpus was there to copy them from): KYE's report 0x10 with the table's init
#    feature report; a UC-Logic v1 tablet as a whole USB device, whose parameter string
#    100 switches it to its proprietary report 7; an XP-Pen Deco 01 V2's report 7; an
#    XP-Pen Deco 03's pad.
if [ -e /data/KYE_EasyPen_M406__dumps_pen_coords.hid.txt ]; then
  uhid-replay --speed 4 --wait-added /tmp/listen.txt /data/KYE_EasyPen_M406__dumps_pen_coords.hid.txt \
    >/tmp/replay-kye.log 2>&1
  sleep 0.5
  usbip-tablet --speed 4 --after-string 100 /data/Huion_580__dumps_proprietary_pen_pressure.hid.txt \
    >/tmp/usbip-580.log 2>&1
  sleep 0.5
  uhid-replay --speed 4 --wait-added /tmp/listen.txt /data/XP-Pen_Deco_01_v2_revb__dumps_pen_coords.hid.txt \
    >/tmp/replay-deco2.log 2>&1
  sleep 0.5
  # The pad of an XP-Pen Deco 03 (its keyboard interface): its buttons, then its dial. At
  # four times the recorded speed a dial's key is down for about 0.5 ms and a button for
  # about half a second: each stays what it is on either side of the decoder's 30 ms.
  uhid-replay --speed 4 --wait-added /tmp/listen.txt /data/XP-Pen_Deco_03__dumps_frame_buttons.hid.txt \
    >/tmp/replay-deco3-buttons.log 2>&1
  sleep 0.5
  uhid-replay --speed 4 --wait-added /tmp/listen.txt /data/XP-Pen_Deco_03__dumps_frame_dials.hid.txt \
    >/tmp/replay-deco3-dials.log 2>&1
  sleep 0.5
fi

# What sketchd holds: resident memory (kB) and open file descriptors, at the named moment.
res() { echo "$1 $(awk '/VmRSS/ {print $2}' /proc/$D/status) $(ls /proc/$D/fd | wc -l)" >>/tmp/resources.txt; }
res before-hostile
ls /tmp/rec >/tmp/rec-before.txt  # the recordings the host checks (the hostile ones are not)

# 6. Hostile tablets beside a healthy one (the almond again): a flood of reports too short,
#    too long and of an undeclared ID at 10 000 a second; a descriptor of 4 KiB, the most
#    the kernel takes; a descriptor the kernel takes and ours refuses; a tablet that
#    vanishes while the device table's vendor init talks to it.
n0=$(grep -c " added: " /tmp/listen.txt)
uhid-replay --speed 4 --wait-added /tmp/listen.txt /data/almond.hid.txt >/tmp/replay-healthy.log 2>&1 &
H=$!
i=0; while [ "$(grep -c " added: " /tmp/listen.txt)" -le "$n0" ] && [ $i -lt 300 ]; do sleep 0.1; i=$((i + 1)); done
# (a tablet whose init is never answered: sketchd waits for the kernel's timeout off its
# loop, so the healthy one streams on meanwhile)
uhid-replay --id 056a:0015 --silent-init --unplug-after 50 --wait-added /tmp/listen.txt $PEN >/tmp/silent.log 2>&1 &
S1=$!
sleep 0.5
taskset -c 1 uhid-replay --id 056a:0061 --flood-ms 2000 --flood-rate 10000 --wait-added /tmp/listen.txt \
  /data/hostile-flood.hid.txt >/tmp/flood.log 2>&1
uhid-replay --id 056a:0061 --speed 8 --unplug-after 200 --wait-added /tmp/listen.txt /data/hostile-4k.hid.txt \
  >/tmp/big.log 2>&1
uhid-replay --id 056a:0061 --open-timeout-ms 1500 --wait-added /tmp/listen.txt /data/hostile-baddesc.hid.txt \
  >/tmp/baddesc.log 2>&1
wait $S1
uhid-replay --id 056a:0015 --vanish-on-init $PEN >/tmp/vanish.log 2>&1
wait $H
sleep 0.5
res after-hostile

# 7. A hundred plugs and unplugs, each in the middle of a stroke.
uhid-replay --id 056a:0061 --cycles 100 --speed 20 --unplug-after "$(cat /data/unplug_after)" \
  --wait-added /tmp/listen.txt $PEN >/tmp/cycles.log 2>&1
sleep 0.5
res after-cycles

kill -TERM $D
wait $D
echo "sketchd exit $?" >/tmp/exit.txt
wait $L1 $L2

# 8. Recording onto a disk that fills up (16 KiB), then onto one made read-only: one clear
#    line each, every sample still published, what was written a whole trace.
mkdir -p /small
mount -t tmpfs -o size=16k tmpfs /small
S2=/run/sketchd2/samples.sock
sketchd --socket $S2 --record /small >/tmp/sketchd2.log 2>&1 &
D=$!
wait_file $S2
uhid-replay --speed 4 --wait-file /tmp/go2 /data/almond.hid.txt >/tmp/replay-full.log 2>&1 &
R2=$!
sketch listen --socket $S2 --json >/tmp/listen2.jsonl 2>&1 &
L3=$!
wait_grep '"type":"device"' /tmp/listen2.jsonl
touch /tmp/go2
wait $R2
sleep 0.3
mount -o remount,ro /small
uhid-replay --speed 8 --unplug-after 200 $PEN >/tmp/replay-ro.log 2>&1
sleep 0.3
kill -TERM $D
wait $D
echo "sketchd exit $?" >/tmp/exit2.txt
wait $L3
ls /small >/tmp/small.txt

# 9. A reader that cannot keep up: sketchd stopped (SIGSTOP, as a machine too busy to run
#    it) while a tablet sends 200 reports back to back, then let go. The kernel's queue
#    kept 63 of them and dropped the rest without a word; sketchd says so — a DROPPED
#    record naming the tablet to every client, and a line in its log.
S3=/run/sketchd3/samples.sock
sketchd --socket $S3 >/tmp/sketchd3.log 2>&1 &
D=$!
wait_file $S3
sketch listen --socket $S3 --json >/tmp/listen3.jsonl 2>/tmp/listen3.err &
L4=$!
uhid-replay --unplug-after 200 --burst-end 200 --hold-ms 3000 --wait-file /tmp/go3 $PEN \
  >/tmp/replay-stopped.log 2>&1 &
R3=$!
wait_grep '"type":"device"' /tmp/listen3.jsonl
sleep 0.3
kill -STOP $D
touch /tmp/go3
sleep 1
kill -CONT $D
wait $R3
sleep 0.3

# 10. A tablet unplugged while its last reports wait unread, with its unplug's uevent read
#     before them: sketchd stopped while another tablet is plugged in (its uevent is the
#     first thing waiting), then the first sends 40 reports back to back and is unplugged.
#     sketchd reads what the node still holds before it closes it: nothing is lost.
uhid-replay --unplug-after 40 --burst-end 40 --wait-file /tmp/go4 /data/almond.hid.txt \
  >/tmp/replay-unread.log 2>&1 &
R4=$!
i=0; while [ "$(grep -c '"vendor_id":10429,"product_id":66' /tmp/listen3.jsonl)" -lt 1 ] && [ $i -lt 300 ]; do
  sleep 0.1; i=$((i + 1))
done
sleep 0.3
kill -STOP $D
uhid-replay --unplug-after 1 --wait-file /tmp/go5 $PEN >/tmp/replay-other.log 2>&1 &
R5=$!
i=0; while [ "$(ls /sys/class/hidraw | wc -l)" -lt 2 ] && [ $i -lt 300 ]; do sleep 0.1; i=$((i + 1)); done
sleep 0.3
touch /tmp/go4
wait $R4
kill -CONT $D
sleep 0.5
touch /tmp/go5
wait $R5
sleep 0.3
kill -TERM $D
wait $D
wait $L4
echo
for f in list.txt list-nobody.txt sketchd.log listen.txt listen.jsonl replay1.log replay2.log replay3.log usbip.log \
         replay-kye.log usbip-580.log replay-deco2.log replay-deco3-buttons.log replay-deco3-dials.log exit.txt resources.txt replay-healthy.log flood.log big.log \
         baddesc.log vanish.log silent.log cycles.log sketchd2.log listen2.jsonl replay-full.log replay-ro.log exit2.txt small.txt \
         sketchd3.log listen3.jsonl listen3.err replay-stopped.log replay-unread.log replay-other.log affinity.txt; do
  [ -e /tmp/$f ] || continue
  echo "@@ FILE $f"
  cat /tmp/$f
  echo "@@ END"
done
for f in $(sed 's|^|/tmp/rec/|' /tmp/rec-before.txt) /small/*; do
  [ -e "$f" ] || continue
  case "$f" in /small/*) name="small/${f##*/}" ;; *) name="rec/${f##*/}" ;; esac
  echo "@@ FILE $name"
  cat "$f"
  echo "@@ END"
done
echo "@@ DONE"
poweroff -f
