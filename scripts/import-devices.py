#!/usr/bin/env python3
"""Generates hid/data/devices.json, the device table sketchd embeds, from

  hid/data/opentabletdriver/<Vendor>/<Model>.json   OpenTabletDriver's 320 tablet
      configurations (LGPL-3.0 data: ids, report lengths, device strings, init reports,
      digitizer sizes and maxima, button counts; its parser class names are mapped to our
      protocol families below), and
  hid/data/overlay.json   our own entries and corrections (quirks, kernel-derived
      layouts and ranges), which win over the import.

Usage: scripts/import-devices.py [--check]   (--check: exit 1 when the committed table
differs from what would be generated; tests/hid/device_table_test runs it)
"""
import base64
import glob
import json
import os
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
OTD = os.path.join(ROOT, "hid", "data", "opentabletdriver")
OVERLAY = os.path.join(ROOT, "hid", "data", "overlay.json")
OUT = os.path.join(ROOT, "hid", "data", "devices.json")
OTD_COMMIT = "ada667ba1527869834b143aa0bf4c32ba6dee836"

# OpenTabletDriver ReportParser class → our protocol (hid/src/parsers/registry.cpp). The
# UC-Logic family's classes read what the tablet sends after its init strings: string 200
# switches it to the v2 vendor report, string 100 (or 109/123) to the v1 report 7.
UCLOGIC = {"UCLogicReportParser", "UCLogicTiltReportParser", "UCLogicV2ReportParser", "UCLogicV1ReportParser",
           "GianoReportParser", "InspiroyReportParser", "HuionAuxReportParser", "HuionTiltReportParser"}
PARSERS = {
    "XP_PenReportParser": "xppen",
    "XP_PenGen2ReportParser": "xppen-gen2",
    "XP_PenOffsetPressureReportParser": "xppen-offset-pressure",
    "XP_PenOffsetAuxReportParser": "xppen-offset-aux",
    "XenceLabsReportParser": "xencelabs",
    "GeniusReportParser": "kye",
    "GeniusReportParserV2": "genius-v2",
    "VeikkReportParser": "veikk",
    "VeikkTiltReportParser": "veikk-tilt",
    "VeikkV1ReportParser": "veikk-v1",
    "VeikkA15ReportParser": "veikk-v1",
    "AcepenReportParser": "acepen",
    "XENXReportParser": "xenx",
    "FmaReportParser": "floogoo",
    "RobotPenReportParser": "robotpen",
    "LifetecReportParser": "lifetec",
    "WoodPadReportParser": "viewsonic",
    "SkipByteTabletReportParser": "tablet-skip1",
    "IntuosReportParser": "wacom-bpt",
    "WacomDriverIntuosReportParser": "wacom-bpt",
    "BambooReportParser": "wacom-graphire",
    "GraphireReportParser": "wacom-graphire",
    "IntuosV1ReportParser": "wacom-intuos",
    "WacomDriverIntuosV1ReportParser": "wacom-intuos",
    "Intuos3ReportParser": "wacom-intuos",
    "WacomDriverIntuos3ReportParser": "wacom-intuos",
    "Intuos3ExtraAuxReportParser": "wacom-intuos",
    "Intuos4ReportParser": "wacom-intuos",
    "WacomDriverIntuos4ReportParser": "wacom-intuos",
    "IntuosProReportParser": "wacom-intuos",
    "WacomDriverIntuosProReportParser": "wacom-intuos",
    "CintiqV1ReportParser": "wacom-intuos",
    "IntuosV2ReportParser": "wacom-intuos-v2",
    "WacomDriverIntuosV2ReportParser": "wacom-intuos-v2",
    "IntuosV3ReportParser": "wacom-intuos-v3",
    "PLReportParser": "wacom-pl",
    "PTUReportParser": "wacom-ptu",
    "BambooPadReportParser": "wacom-bamboo-pad",
}
# Interfaces that carry no pen: pad buttons, touch, wheels.
AUX_PARSERS = {"AuxReportParser", "BambooV2AuxReportParser", "Wacom64bAuxReportParser",
               "XP_PenDedicatedAuxReportParser"}


def protocol_of(ident, role):
    parser = ident.get("ReportParser", "OpenTabletDriver.Plugin.Tablet.TabletReportParser").split(".")[-1]
    if role == "aux" or parser in AUX_PARSERS:
        return "aux", parser
    strings = ident.get("InitializationStrings") or []
    if parser in UCLOGIC or parser == "TabletReportParser":
        if 200 in strings:
            return "huion-v2", parser
        if any(s in strings for s in (100, 109, 123)):
            return "huion-v1", parser
        if parser == "TabletReportParser":
            return "tablet", parser
        return "huion-v2", parser
    if parser not in PARSERS:
        sys.exit(f"import-devices: no protocol for OpenTabletDriver parser {parser}: add it to PARSERS")
    # VEIKK's first tablets (A30, A15 Pro) under OpenTabletDriver's SkipByte parser send
    # VEIKK's sub-reports (0x41 pen, 0x42 keys, 0x43 swipes) with 16-bit X/Y: read as the
    # VEIKK family, or their pad reports would read as pen samples.
    if parser == "SkipByteTabletReportParser" and ident.get("VendorID") == 0x2FEB:
        return "veikk-v1", parser
    return PARSERS[parser], parser


def hexbytes(b64):
    return " ".join(f"{b:02x}" for b in base64.b64decode(b64))


def import_otd():
    entries = []
    files = sorted(glob.glob(os.path.join(OTD, "*", "*.json")))
    for path in files:
        rel = os.path.relpath(path, OTD)
        d = json.load(open(path, encoding="utf-8"))
        spec = d.get("Specifications", {})
        dig = spec.get("Digitizer", {})
        pen = spec.get("Pen", {}) or {}
        aux = spec.get("AuxiliaryButtons") or {}
        wheels = spec.get("Wheels") or ([spec["Wheel"]] if spec.get("Wheel") else [])
        interface = (d.get("Attributes") or {}).get("Interface")
        for role, key in (("pen", "DigitizerIdentifiers"), ("aux", "AuxiliaryDeviceIdentifiers")):
            for ident in d.get(key) or []:
                protocol, parser = protocol_of(ident, role)
                e = {"name": d["Name"], "vendor_id": f"{ident['VendorID']:04x}",
                     "product_id": f"{ident['ProductID']:04x}", "protocol": protocol}
                if protocol == "aux":
                    e["role"] = "aux"
                e["source"] = f"opentabletdriver {rel} ({parser})"
                if ident.get("InputReportLength"):
                    e["input_report_length"] = ident["InputReportLength"]
                if ident.get("OutputReportLength"):
                    e["output_report_length"] = ident["OutputReportLength"]
                if interface is not None:
                    e["interface"] = int(interface)
                if ident.get("DeviceStrings"):
                    e["device_strings"] = {str(k): v for k, v in sorted(ident["DeviceStrings"].items(), key=lambda kv: int(kv[0]))}
                if role == "pen":
                    if dig.get("MaxX"):
                        e["x_max"] = int(dig["MaxX"])
                    if dig.get("MaxY"):
                        e["y_max"] = int(dig["MaxY"])
                    if pen.get("MaxPressure"):
                        e["pressure_max"] = int(pen["MaxPressure"])
                    if dig.get("Width") and dig.get("Height"):
                        e["width_mm"] = float(dig["Width"])
                        e["height_mm"] = float(dig["Height"])
                    # Counts are explicit: a configuration without auxiliary buttons or
                    # wheels describes a tablet that has none.
                    e["pen_buttons"] = int(pen.get("ButtonCount") or 0)
                    e["aux_buttons"] = int(aux.get("ButtonCount") or 0)
                    e["wheels"] = len(wheels)
                else:
                    if aux.get("ButtonCount"):
                        e["aux_buttons"] = int(aux["ButtonCount"])
                    if wheels:
                        e["wheels"] = len(wheels)
                if spec.get("Touch"):
                    e["touch"] = True
                strings = ident.get("InitializationStrings") or []
                if protocol in ("huion-v2",) and 200 in strings:
                    e["param_string"] = 200
                elif 100 in strings:
                    e["param_string"] = 100
                init = [{"kind": "read_string", "string_index": s} for s in strings]
                init += [{"kind": "feature_report", "bytes": hexbytes(b)} for b in ident.get("FeatureInitReport") or []]
                init += [{"kind": "output_report", "bytes": hexbytes(b)} for b in ident.get("OutputInitReport") or []]
                if init:
                    e["init"] = init
                entries.append(e)
    return entries, len(files)


def claim(e):
    """What a device must show for this entry to describe it."""
    return (e["vendor_id"], e["product_id"], e.get("role", "pen"), e.get("interface", -1),
            e.get("input_report_length", 0), e.get("output_report_length", 0),
            json.dumps(e.get("device_strings", {}), sort_keys=True))


def drop_duplicates(entries):
    """OpenTabletDriver has configurations that claim the same device with nothing to tell
    them apart (XP-Pen Deco 01 V3 and its "Variant 2"): the first is kept and says so."""
    kept, seen = [], {}
    for e in entries:
        k = claim(e)
        if k in seen:
            first = seen[k]
            first["source"] += f"; also claimed by {e['source'].split(' ')[1]} as {e['name']}"
            continue
        seen[k] = e
        kept.append(e)
    return kept


def matches(entry, patch):
    for k in ("vendor_id", "product_id", "role", "input_report_length", "protocol"):
        if k in patch and entry.get(k, "pen" if k == "role" else None) != patch[k]:
            return False
    return True


LIBWACOM = "/usr/share/libwacom"


def libwacom_counts():
    """usb vid:pid -> {aux_buttons, wheels, strips} from libwacom's .tablet files (Debian's
    libwacom-common), for the entries OpenTabletDriver does not describe."""
    out = {}
    for path in sorted(glob.glob(os.path.join(LIBWACOM, "*.tablet"))):
        section, keys = None, {}
        for line in open(path, encoding="utf-8", errors="replace"):
            line = line.split("#", 1)[0].strip()
            if line.startswith("[") and line.endswith("]"):
                section = line[1:-1]
            elif "=" in line and section in ("Device", "Features"):
                k, v = line.split("=", 1)
                keys[k.strip()] = v.strip()
        counts = {"aux_buttons": int(keys.get("Buttons", "0") or 0),
                  "wheels": int(keys.get("Ring", "false") == "true") + int(keys.get("Ring2", "false") == "true"),
                  "strips": int(keys.get("NumStrips", "0") or 0)}
        for m in keys.get("DeviceMatch", "").split(";"):
            parts = m.split(":")
            if len(parts) == 3 and parts[0] == "usb":  # not a shared id told apart by name
                out.setdefault((parts[1].lower(), parts[2].lower()), (counts, os.path.basename(path)))
    return out


def apply_overlay(imported, overlay):
    for p in overlay.get("patches", []):
        hits = [e for e in imported if matches(e, p["match"])]
        if not hits:
            sys.exit(f"import-devices: overlay patch matches no imported entry: {p['match']}")
        for e in hits:
            for k, v in p["set"].items():
                if k == "quirks":
                    e.setdefault("quirks", {}).update(v)
                else:
                    e[k] = v
            e["source"] += " + overlay"
    own = []
    for e in overlay.get("entries", []):
        e = dict(e)
        e.setdefault("source", "overlay")
        # What the tablet has (buttons, wheels), which our entries do not say: from the
        # imported entries of the same ids where they all agree (a shared id of several
        # models with different pads gets none).
        if e.get("role", "pen") == "pen":
            same = [i for i in imported if i["vendor_id"] == e["vendor_id"] and i["product_id"] == e["product_id"]
                    and i.get("role", "pen") == "pen"]
            for k in ("pen_buttons", "aux_buttons", "wheels"):
                values = {i.get(k) for i in same}
                if k not in e and len(values) == 1 and None not in values:
                    e[k] = values.pop()
            # Then libwacom's, for the pad (a Wacom pen has its two switches).
            # (Not for an entry standing for every model of a shared id: their pads differ, and
            # the model is told apart by its strings when the tablet is plugged in.)
            lw = LIBWACOM_COUNTS.get((e["vendor_id"], e["product_id"]))
            if lw and "shared id" not in e["name"]:
                counts, name = lw
                for k, v in counts.items():
                    if k not in e:
                        e[k] = v
                if "pen_buttons" not in e and e["vendor_id"] == "056a":
                    e["pen_buttons"] = 2
                e["source"] += f" + libwacom {name}"
        own.append(e)
    # Ours first: a device both describe is matched by the more specific entry (device
    # strings, report length) and otherwise by the first, which is ours.
    return own + imported


FIELD_ORDER = ["name", "vendor_id", "product_id", "protocol", "vendor_protocol", "role", "source", "interface",
               "input_report_length", "output_report_length", "device_strings", "x_max", "y_max", "pressure_max",
               "width_mm", "height_mm", "pen_buttons", "aux_buttons", "wheels", "strips", "touch", "param_string", "init",
               "quirks", "libwacom"]


def ordered(e):
    unknown = set(e) - set(FIELD_ORDER)
    if unknown:
        sys.exit(f"import-devices: {e['name']}: unknown fields {sorted(unknown)}")
    return {k: e[k] for k in FIELD_ORDER if k in e}


def generate():
    global LIBWACOM_COUNTS
    LIBWACOM_COUNTS = libwacom_counts()
    if not LIBWACOM_COUNTS:
        sys.exit(f"import-devices: no libwacom data in {LIBWACOM} (apt install libwacom-common)")
    overlay = json.load(open(OVERLAY, encoding="utf-8"))
    imported, nfiles = import_otd()
    table = apply_overlay(drop_duplicates(imported), overlay)
    vendors = sorted({e["vendor_id"] for e in table} | set(overlay.get("tablet_vendors", [])))
    header = {
        "version": 2,
        "comment": ("Generated by scripts/import-devices.py. Do not edit: change hid/data/overlay.json and run it. "
                    f"Sources: {nfiles} tablet configurations of OpenTabletDriver (OpenTabletDriver/OpenTabletDriver, "
                    f"OpenTabletDriver.Configurations/Configurations at {OTD_COMMIT}; LGPL-3.0, "
                    "hid/data/opentabletdriver/LICENSE), and Sketchform's overlay (hid/data/overlay.json: quirks, "
                    "layouts and ranges from the kernel drivers hid-uclogic, hid-kye, hid-waltop and wacom, which win "
                    "over the import). Each entry's \"source\" says where it came from."),
        "tablet_vendors": vendors,
    }
    lines = ["{"]
    for k, v in header.items():
        lines.append(f"  {json.dumps(k)}: {json.dumps(v, ensure_ascii=False)},")
    lines.append('  "devices": [')
    body = [json.dumps(ordered(e), ensure_ascii=False) for e in table]
    lines.append(",\n".join("    " + b for b in body))
    lines.append("  ]")
    lines.append("}")
    return "\n".join(lines) + "\n", len(table)


def main():
    text, n = generate()
    if "--check" in sys.argv[1:]:
        current = open(OUT, encoding="utf-8").read() if os.path.exists(OUT) else ""
        if current != text:
            print(f"{OUT} is not what scripts/import-devices.py generates: run it and commit the result")
            sys.exit(1)
        print(f"{os.path.relpath(OUT, ROOT)}: up to date ({n} entries)")
        return
    with open(OUT, "w", encoding="utf-8") as f:
        f.write(text)
    print(f"wrote {os.path.relpath(OUT, ROOT)}: {n} entries")


if __name__ == "__main__":
    main()
