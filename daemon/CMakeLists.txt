# The HID core (issue 4) and sketchd (issue 5) live here.
