#!/usr/bin/env python3
"""Flash and RAM footprint of a bare-metal ELF, with limits for CI.

Usage:
  footprint.py FIRMWARE.elf [--map FILE] [--stack-json FILE] [--flash-limit BYTES] [--ram-limit BYTES]
               [--top N] [--json FILE] [--objdump PATH] [--nm PATH]

What is counted (from `objdump -h` of the ELF, cross-checked with the map):
  flash       every allocated section with contents that is loaded (CONTENTS, ALLOC, LOAD): the image a flasher
              writes, at the section's load address. With firmware/target/linker/cortex_m_sections.ld that is
              .isr_vector + .text (code, and .rodata and the init arrays, which that script puts into .text) +
              .ARM.exidx + the .data initialisation image (LMA in CODE). Reported as the sum of those sections
              (= arm-none-eabi-size) and as the extent they span from the region's origin, alignment gaps
              included (= ld --print-memory-usage); --flash-limit checks the extent.
  static RAM  allocated sections whose run address is in a writable region (the map's Memory Configuration;
              without a map: not READONLY): .data + .bss (+ .noinit and the like).
  reserved    NOLOAD RAM sections named *stack* or *heap* (._stack): reported separately, not static RAM.
  RAM         static RAM + the worst-case stack from stack_usage.py (--stack-json); checked with --ram-limit.
              When the image reserves a stack region, the worst-case stack must also fit in it.
The breakdown of output sections into code / rodata / init arrays / fill comes from the map's input sections.
Exit status: 0 ok; 1 a limit is exceeded; 2 bad input.
"""

import argparse
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tool_process import die, run  # noqa: E402  (shared with the other analysis script)

FLASH_NOTE = "loaded sections (CONTENTS, ALLOC, LOAD) at their load address"



def read_sections(objdump, elf):
    """[{name, size, vma, lma, flags}] from `objdump -h -w`."""
    sections = []
    for line in run([objdump, "-h", "-w", elf], "footprint").splitlines():
        m = re.match(r"^\s*\d+\s+(\S+)\s+([0-9a-f]+)\s+([0-9a-f]+)\s+([0-9a-f]+)\s+[0-9a-f]+\s+\S+\s+(.*)$", line)
        if m:
            sections.append({"name": m.group(1), "size": int(m.group(2), 16), "vma": int(m.group(3), 16),
                             "lma": int(m.group(4), 16),
                             "flags": {f.strip() for f in m.group(5).split(",") if f.strip()}})
    return sections


def read_map(path):
    """(regions, {output section: {kind: bytes}}) from a GNU ld map file."""
    regions = []
    breakdown = {}
    with open(path, encoding="utf-8", errors="replace") as handle:
        lines = handle.read().splitlines()
    in_mem = False
    for line in lines:
        if line.startswith("Memory Configuration"):
            in_mem = True
            continue
        if in_mem:
            if line.startswith("Linker script and memory map"):
                break
            m = re.match(r"^(\S+)\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s*(\S*)", line)
            if m and m.group(1) != "*default*" and m.group(1) != "Name":
                regions.append({"name": m.group(1), "origin": int(m.group(2), 16), "length": int(m.group(3), 16),
                                "attributes": m.group(4)})
    current = None
    pending = None
    for line in lines:
        m = re.match(r"^(\.\S+|[A-Za-z_]\S*)(?:\s+0x([0-9a-f]+)\s+0x([0-9a-f]+))?", line)
        if m and not line.startswith((" ", "LOAD ", "OUTPUT(", "START ", "END ")):
            current = m.group(1)
            breakdown.setdefault(current, {})
            pending = None
            continue
        if current is None:
            continue
        m = re.match(r"^ (\*fill\*|\.\S+|COMMON)\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)", line)
        if m:
            name, size = m.group(1), int(m.group(3), 16)
            pending = None
        elif re.match(r"^ (\.\S+|COMMON)$", line):
            pending = line.strip()
            continue
        elif pending and re.match(r"^\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+\S", line):
            m = re.match(r"^\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)", line)
            name, size = pending, int(m.group(2), 16)
            pending = None
        else:
            pending = None
            continue
        kind = input_kind(name)
        breakdown[current][kind] = breakdown[current].get(kind, 0) + size
    return regions, breakdown


def input_kind(name):
    if name == "*fill*":
        return "fill"
    if name.startswith((".isr_vector", ".vectors")):
        return "vector table"
    if name.startswith((".text", ".init", ".fini", ".glue_7", ".vfp11_veneer", ".v4_bx", ".iplt")) and \
            not name.startswith((".init_array", ".fini_array")):
        return "code"
    if name.startswith((".rodata", ".srodata")):
        return "rodata"
    if name.startswith((".init_array", ".preinit_array", ".fini_array", ".ctors", ".dtors")):
        return "init arrays"
    if name.startswith((".data", ".sdata")):
        return "data"
    if name.startswith((".bss", ".sbss")) or name == "COMMON":
        return "bss"
    return "other"


def region_of(regions, addr):
    for region in regions:
        if region["origin"] <= addr < region["origin"] + region["length"]:
            return region
    return None


def read_symbols(nm, elf):
    """[{name, size, kind, section}] of the sized symbols, largest first (`nm -S --size-sort -C -f sysv`)."""
    out = []
    for line in run([nm, "-S", "--size-sort", "-C", "-f", "sysv", elf], "footprint").splitlines():
        parts = line.split("|")
        if len(parts) < 7:
            continue
        name = "|".join(parts[:-6]).strip()
        value, cls, typ, size, _, section = (p.strip() for p in parts[-6:])
        if not size or not re.fullmatch(r"[0-9a-fA-F]+", size):
            continue
        out.append({"name": name, "address": int(value, 16), "size": int(size, 16), "class": cls, "type": typ,
                    "section": section})
    out.sort(key=lambda s: (-s["size"], s["name"]))
    return out


def analyse(args):
    sections = read_sections(args.objdump, args.elf)
    if not sections:
        die(f"footprint: {args.elf}: no sections")
    map_path = args.map or (args.elf + ".map")
    regions, breakdown = ([], {})
    if os.path.exists(map_path):
        regions, breakdown = read_map(map_path)
    elif args.map:
        die(f"footprint: no such map file: {args.map}")
    warnings = []
    if not regions:
        warnings.append("no memory regions (map missing): RAM = allocated sections that are not READONLY")

    rows = []
    flash = static_ram = data = bss = 0
    reserved = []
    for sec in sections:
        flags = sec["flags"]
        if "ALLOC" not in flags or sec["size"] == 0:
            continue
        loaded = "LOAD" in flags and "CONTENTS" in flags
        vma_region = region_of(regions, sec["vma"]) if regions else None
        lma_region = region_of(regions, sec["lma"]) if regions else None
        if regions:
            in_ram = vma_region is not None and "w" in vma_region["attributes"].lower()
        else:
            in_ram = "READONLY" not in flags
        row = {"section": sec["name"], "size": sec["size"], "vma": sec["vma"], "lma": sec["lma"], "flash": 0, "ram": 0,
               "reserved": 0, "region": vma_region["name"] if vma_region else None,
               "load_region": lma_region["name"] if lma_region else None, "content": breakdown.get(sec["name"], {})}
        if loaded:
            row["flash"] = sec["size"]
            flash += sec["size"]
        if in_ram:
            if not loaded and re.search(r"stack|heap", sec["name"], re.I):
                row["reserved"] = sec["size"]
                reserved.append({"section": sec["name"], "size": sec["size"],
                                 "kind": "stack" if re.search("stack", sec["name"], re.I) else "heap"})
            else:
                row["ram"] = sec["size"]
                static_ram += sec["size"]
                if loaded:
                    data += sec["size"]
                else:
                    bss += sec["size"]
        if loaded and in_ram and sec["lma"] == sec["vma"] and regions:
            # RAM section with no separate load image (no AT > FLASH): QEMU/debugger-loaded only.
            warnings.append(f"{sec['name']} is loaded at its RAM address: nothing keeps it in flash")
        rows.append(row)

    # Region use as ld --print-memory-usage counts it: from the origin to the end of the last byte placed there
    # (alignment gaps included).
    region_use = []
    for region in regions:
        end = region["origin"]
        for row in rows:
            vma_in = region["origin"] <= row["vma"] < region["origin"] + region["length"]
            lma_in = region["origin"] <= row["lma"] < region["origin"] + region["length"]
            if vma_in:
                end = max(end, row["vma"] + row["size"])
            if row["flash"] and lma_in:
                end = max(end, row["lma"] + row["size"])
        region_use.append(dict(region, used=end - region["origin"]))
    # Flash extent: the span the loaded sections occupy in their regions, alignment gaps included.
    loads = [(r["lma"], r["lma"] + r["size"]) for r in rows if r["flash"]]
    if regions:
        flash_extent = 0
        for region in regions:
            ends = [hi for lo, hi in loads if region["origin"] <= lo < region["origin"] + region["length"]]
            if ends and "w" not in region["attributes"].lower():
                flash_extent += max(ends) - region["origin"]
        flash_extent = max(flash_extent, flash)
    else:
        flash_extent = (max(hi for _, hi in loads) - min(lo for lo, _ in loads)) if loads else 0

    stack = None
    stack_errors = []
    if args.stack_json:
        with open(args.stack_json, encoding="utf-8") as handle:
            stack_result = json.load(handle)
        stack = int(stack_result["total"])
        stack_errors = list(stack_result.get("errors", []))

    ram_total = static_ram + (stack or 0)
    checks = []

    def check(ident, name, value, limit, extra=""):
        ok = value <= limit
        checks.append({"id": ident, "check": name, "value": value, "limit": limit, "ok": ok, "note": extra})

    if args.flash_limit is not None:
        check("flash", "flash (extent, alignment gaps included)", flash_extent, args.flash_limit)
    if args.ram_limit is not None:
        if stack is None:
            warnings.append("--ram-limit without --stack-json: RAM checked as static RAM only")
        check("ram", "RAM (static + worst-case stack)" if stack is not None else "RAM (static only)", ram_total,
              args.ram_limit)
    stack_reserved = sum(r["size"] for r in reserved if r["kind"] == "stack")
    if stack is not None and stack_reserved:
        check("stack_reservation", "worst-case stack within the stack reservation", stack, stack_reserved)
    if stack_errors:
        checks.append({"id": "stack_analysis", "check": "stack analysis", "value": None, "limit": None, "ok": False,
                       "note": "; ".join(stack_errors)})

    symbols = read_symbols(args.nm, args.elf)
    alloc_names = {r["section"] for r in rows}
    symbols = [s for s in symbols if s["section"] in alloc_names][:args.top]

    return {
        "elf": os.path.abspath(args.elf),
        "flash": flash,
        "flash_extent": flash_extent,
        "flash_rule": FLASH_NOTE,
        "static_ram": static_ram,
        "data": data,
        "bss": bss,
        "reserved": reserved,
        "stack": stack,
        "ram_total": ram_total,
        "sections": rows,
        "regions": region_use,
        "top_symbols": symbols,
        "checks": checks,
        "ok": all(c["ok"] for c in checks),
        "warnings": warnings,
    }


def pct(value, limit):
    return f"{100.0 * value / limit:.1f} %" if limit else ""


def print_report(r, out):
    limits = {c["id"]: c for c in r["checks"]}
    print(f"## Footprint: {os.path.basename(r['elf'])}\n", file=out)
    print("| memory | bytes | limit | use |", file=out)
    print("|---|--:|--:|--:|", file=out)
    flash_check = limits.get("flash")
    print(f"| flash (sum of the loaded sections) | {r['flash']} | | |", file=out)
    print(f"| flash extent (with alignment gaps) | {r['flash_extent']} | {flash_check['limit'] if flash_check else ''} | "
          f"{pct(r['flash_extent'], flash_check['limit']) if flash_check else ''} |", file=out)
    print(f"| static RAM (.data {r['data']} + .bss {r['bss']}) | {r['static_ram']} | | |", file=out)
    ram_check = limits.get("ram")
    if r["stack"] is not None:
        print(f"| worst-case stack (stack_usage.py) | {r['stack']} | | |", file=out)
    if r["stack"] is not None or ram_check:
        label = "RAM (static + stack)" if r["stack"] is not None else "RAM (static only)"
        print(f"| {label} | {r['ram_total']} | {ram_check['limit'] if ram_check else ''} | "
              f"{pct(r['ram_total'], ram_check['limit']) if ram_check else ''} |", file=out)
    for res in r["reserved"]:
        use = f"worst case {pct(r['stack'], res['size'])}" if res["kind"] == "stack" and r["stack"] is not None else ""
        print(f"| {res['kind']} reservation ({res['section']}) | {res['size']} | | {use} |", file=out)
    print("", file=out)

    print("| section | flash | RAM | address | load address | content |", file=out)
    print("|---|--:|--:|---|---|---|", file=out)
    for row in r["sections"]:
        content = "" if row["reserved"] else ", ".join(
            f"{k} {v}" for k, v in sorted(row["content"].items(), key=lambda kv: -kv[1]) if v)
        ram = row["ram"] if row["ram"] else (f"({row['reserved']} reserved)" if row["reserved"] else "")
        load = f"0x{row['lma']:08x}" if row["flash"] and row["lma"] != row["vma"] else ""
        print(f"| {row['section']} | {row['flash'] or ''} | {ram} | 0x{row['vma']:08x} | {load} | {content} |",
              file=out)
    print("", file=out)

    if r["regions"]:
        print("| region | origin | length | used | use |", file=out)
        print("|---|---|--:|--:|--:|", file=out)
        for reg in r["regions"]:
            print(f"| {reg['name']} ({reg['attributes']}) | 0x{reg['origin']:08x} | {reg['length']} | {reg['used']} | "
                  f"{pct(reg['used'], reg['length'])} |", file=out)
        print("", file=out)

    if r["top_symbols"]:
        print(f"| # | largest symbols | bytes | type | section |", file=out)
        print("|--:|---|--:|---|---|", file=out)
        for i, sym in enumerate(r["top_symbols"], 1):
            name = sym["name"].replace("|", "\\|")
            print(f"| {i} | {name} | {sym['size']} | {sym['type'].lower() or sym['class']} | {sym['section']} |",
                  file=out)
        print("", file=out)

    for c in r["checks"]:
        if c["value"] is None:
            print(f"- {c['check']}: FAILED ({c['note']})", file=out)
        else:
            verdict = "OK" if c["ok"] else f"EXCEEDED by {c['value'] - c['limit']} B"
            print(f"- {c['check']}: {c['value']} B (limit {c['limit']} B): {verdict}", file=out)
    for w in r["warnings"]:
        print(f"warning: {w}", file=out)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    parser.add_argument("elf")
    parser.add_argument("--map", help="linker map (default: ELF.map when it exists)")
    parser.add_argument("--stack-json", help="JSON written by stack_usage.py --json (worst-case stack)")
    parser.add_argument("--flash-limit", type=lambda s: int(s, 0))
    parser.add_argument("--ram-limit", type=lambda s: int(s, 0), help="limit for static RAM + worst-case stack")
    parser.add_argument("--top", type=int, default=10, help="how many of the largest symbols to list")
    parser.add_argument("--json", help="write the result as JSON to this file")
    parser.add_argument("--objdump", default="arm-none-eabi-objdump")
    parser.add_argument("--nm", default="arm-none-eabi-nm")
    parser.add_argument("-q", "--quiet", action="store_true")
    args = parser.parse_args(argv)
    if not os.path.exists(args.elf):
        print(f"footprint: no such file: {args.elf}", file=sys.stderr)
        return 2
    if args.stack_json and not os.path.exists(args.stack_json):
        print(f"footprint: no such file: {args.stack_json}", file=sys.stderr)
        return 2
    try:
        result = analyse(args)
    except (OSError, ValueError, KeyError) as err:
        print(f"footprint: {err}", file=sys.stderr)
        return 2
    if args.json:
        with open(args.json, "w", encoding="utf-8") as handle:
            json.dump(result, handle, indent=2)
            handle.write("\n")
    if not args.quiet:
        print_report(result, sys.stdout)
    return 0 if result["ok"] else 1


if __name__ == "__main__":
    sys.exit(main())
