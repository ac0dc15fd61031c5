cmake_policy(VERSION 3.25)
# Generates 70-sketchd.rules from the device table (hid/data/devices.json): the rules
# are never maintained by hand.  cmake -DTABLE=devices.json -DOUT=70-sketchd.rules -P this
file(READ "${TABLE}" json)
string(JSON n LENGTH "${json}" devices)
math(EXPR last "${n} - 1")
set(out "# Generated from hid/data/devices.json by udev/generate-rules.cmake. Do not edit.
#
# Gives the user at the seat access to the tablets Sketchform supports: their hidraw
# nodes (sketchd reads them) and their USB device nodes (libusb reads the string
# descriptors that switch Huion/Gaomon tablets to vendor mode). The file is numbered 70
# so it sorts before systemd's 73-seat-late.rules, which turns the uaccess tag into an
# ACL; after it, the tag would silently do nothing.
#
# Kiosk machines where nobody is logged in: use the commented GROUP/MODE lines instead
# (create the group first: groupadd --system sketchd), and run sketchd as that group.
# Never MODE=\"0666\".

ACTION==\"remove\", GOTO=\"sketchd_end\"
")
set(seen "")
foreach(i RANGE ${last})
  string(JSON name GET "${json}" devices ${i} name)
  string(JSON vid GET "${json}" devices ${i} vendor_id)
  string(JSON pid GET "${json}" devices ${i} product_id)
  string(TOLOWER "${vid}" vid)
  string(TOLOWER "${pid}" pid)
  if("${vid}:${pid}" IN_LIST seen)
    continue()
  endif()
  list(APPEND seen "${vid}:${pid}")
  string(TOUPPER "${vid}" VID)
  string(TOUPPER "${pid}" PID)
  # hidraw: match the HID device's kernel name BUS:VID:PID.N (USB and Bluetooth alike).
  string(APPEND out "
# ${name}
SUBSYSTEM==\"hidraw\", KERNELS==\"*:${VID}:${PID}.*\", TAG+=\"uaccess\"
SUBSYSTEM==\"usb\", ENV{DEVTYPE}==\"usb_device\", ATTR{idVendor}==\"${vid}\", ATTR{idProduct}==\"${pid}\", TAG+=\"uaccess\"
# kiosk: SUBSYSTEM==\"hidraw\", KERNELS==\"*:${VID}:${PID}.*\", GROUP=\"sketchd\", MODE=\"0660\"
# kiosk: SUBSYSTEM==\"usb\", ENV{DEVTYPE}==\"usb_device\", ATTR{idVendor}==\"${vid}\", ATTR{idProduct}==\"${pid}\", GROUP=\"sketchd\", MODE=\"0660\"
")
endforeach()
string(APPEND out "
LABEL=\"sketchd_end\"
")
file(WRITE "${OUT}.tmp" "${out}")
execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different "${OUT}.tmp" "${OUT}")
file(REMOVE "${OUT}.tmp")
