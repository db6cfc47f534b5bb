#!/usr/bin/env python3
"""Worst-case stack depth of a bare-metal Cortex-M ELF, from its call graph.

Usage:
  stack_usage.py FIRMWARE.elf [--build-dir DIR] [--map FILE] [--limit BYTES] [--json FILE]
                 [--entry NAME] [--isr NAME ...] [--isr-nesting N|all] [--exception-frame auto|BYTES]
                 [--indirect CALLER=CALLEE,...] [--frame NAME=BYTES] [--objdump PATH] [--help-limits]

Method
  Call graph: from the linked image, `objdump -d --no-show-raw-insn`. Nodes are the ELF's FUNC symbols (aliases
  at one address are one node). Edges: `bl`/`blx <addr>` are calls; a branch (`b`, `b<cond>`, `cbz`, `cbnz`)
  leaving the function is a tail call (the caller's frame is already popped: GCC emits a sibling call only after
  its epilogue); code running off the end of a symbol into the next one (asm entry points sharing a body) is a
  tail call too. `blx rN` is an indirect call; `bx rN` (rN not lr and not just popped), `mov pc, rN` and
  `ldr pc, [..]` are indirect tail calls.

  Indirect calls. Function addresses stored in the image are found in every allocated section except the vector
  table: from the relocations when the ELF was linked with -Wl,--emit-relocs, otherwise by scanning the aligned
  words of the data sections and of the literal pools inside .text (the $d mapping symbols) for Thumb function
  addresses (addr|1), plus movw/movt pairs. Those inside a C++ vtable (_ZTV/_ZTC symbols) are vtable slots
  (slot = byte offset from the first function of the table's run); the others are plain function pointers.
  Each indirect call site is classified from the instructions that load its register:
    exact    the register holds a constant (literal pool, movw/movt): a call to that function;
    virtual  loaded from [rM, #k] where rM was itself loaded from memory (a vptr; also obj->ops->fn):
             any function in slot k of any vtable, plus every plain function pointer;
    plain    loaded from an argument's pointee, from a table at a constant address, or by walking an array
             (.init_array): every plain function pointer;
    unknown  anything else (spilled, computed): every plain function pointer and every vtable function.
  With the compiler's .ci files, the source location of each indirect call (they are listed in address order)
  narrows a virtual/unknown call to the candidates whose method name is called on that source line (overriders
  share the name): `port_.receive(frame)` reaches only the receive() overriders. If no candidate is named there,
  the call keeps all its candidates. Interrupt handlers and the reset handler are never indirect targets.
  `--indirect CALLER=CALLEE,...` replaces the rule for one caller (empty list: its indirect calls reach nothing).

  Frame of each function, first source that has it:
    1. --frame NAME=BYTES (manual override),
    2. the compiler's -fcallgraph-info=su files (*.ci, exact: keyed by the mangled name),
    3. the compiler's -fstack-usage files (*.su, keyed by the qualified name without parameters, return type or
       template arguments: "mu::e2e::crc8_0x1d"; overloads in one object are not told apart, the largest wins),
    4. DWARF call-frame information (.debug_frame, newlib's C code carries it): the largest sp-based CFA offset,
    5. the disassembly: sp arithmetic over the function body (push/stmdb/vpush/str [sp,#-N]!/sub sp).
  The map file (default FIRMWARE.elf.map) tells which object each function came from, so .ci/.su entries are
  looked up in that object's own files (static functions of one name in different files do not mix; an object
  without them, e.g. assembler, goes on to 4./5.); archive members are found by file name; without a map, names
  are matched across all .ci/.su files under --build-dir (largest wins). Where the disassembly estimate is larger
  than the compiler's number a warning is printed (inline asm).

  Entry points: the reset vector (main chain) and every other handler in .isr_vector (word 0 is the initial SP),
  unless --entry / --isr name them. The worst case is main + ISR: an interrupt may arrive at the deepest point of
  the main chain, and the hardware stacks an exception frame first (32 bytes, 104 with the FP context when the
  image contains FP instructions, plus 4 bytes of alignment padding). One priority level is assumed: ISRs do not
  preempt each other, so only the deepest ISR counts; `--isr-nesting N` adds the N deepest distinct ISRs (each
  with its own exception frame), `all` all of them.

  Recursion (a cycle that is not made of tail calls only) is an error; so is an unbounded dynamic frame.
  Exit status: 0 ok; 1 --limit exceeded; 2 analysis error (recursion, unbounded dynamic stack, bad input).
"""

import argparse
import bisect
import json
import os
import re
import shutil
import struct
import subprocess
import sys
from collections import defaultdict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tool_process import die, run  # noqa: E402  (shared with the other analysis script)

INDIRECT_RULE = ("exact: constant address -> that function; virtual (target loaded through a pointer loaded from "
                 "memory, slot k) -> functions in slot k of any vtable + plain pointers; plain (argument, constant "
                 "table, array walk) -> every function whose address is stored outside vtables; unknown -> plain "
                 "pointers + every vtable function; handlers in the vector table excluded")

LIMITS_TEXT = """Limits of the method:
 - Recursion makes the depth unbounded: reported as an error (the depth printed then ignores the back edge).
 - Indirect calls: the set of targets is an over-approximation built from addresses stored in the image; it is
   sound for C++ virtual calls and C function pointers under the classification in the module docstring, which
   is a pattern match on GCC's code. Without relocations (-Wl,--emit-relocs) a data word that happens to equal a
   function address makes that function a (spurious) target. A function address computed at run time (address
   arithmetic) is not seen. Without .ci files (-fcallgraph-info=su) virtual calls are matched by vtable slot
   only: calls of different interfaces through the same slot look alike, which can report false recursion
   through "-(indirect)->" edges; use --indirect, or rebuild with -fcallgraph-info=su. The source-line narrowing
   trusts that the call's line names the method (not so for calls hidden in macros: no narrowing then).
 - Functions without compiler stack data and without CFI are measured from the disassembly: a linear scan, exact
   for GCC-style prologues and conservative after returns; `sub sp, rN` with an unknown rN is dynamic.
 - alloca/VLA frames (.su 'dynamic' without 'bounded') are an error unless --frame gives a bound.
 - ISR nesting is assumed to be one level (one priority level); NMI/HardFault preempting an ISR is not added
   unless --isr-nesting says so. The exception frame assumes the FP context is stacked whenever the image has
   FP instructions (lazy stacking reserves the space anyway).
 - Stack used outside the call graph (an RTOS switching stacks, code copied to RAM, stack-pointer changes in
   inline asm) is not seen; nor is stack used by code reached only through a pointer not stored in the image.
"""


# ----------------------------------------------------------------------------------------------------------
# ELF32 little-endian reader (stdlib only).

SHT_PROGBITS, SHT_SYMTAB, SHT_NOBITS = 1, 2, 8
SHF_WRITE, SHF_ALLOC, SHF_EXECINSTR = 0x1, 0x2, 0x4
STT_NOTYPE, STT_OBJECT, STT_FUNC = 0, 1, 2


class Section:
    __slots__ = ("index", "name", "type", "flags", "addr", "offset", "size", "link", "info")


class Symbol:
    __slots__ = ("name", "value", "size", "type", "bind", "shndx")


class Elf:
    def __init__(self, path):
        with open(path, "rb") as handle:
            self.data = handle.read()
        data = self.data
        if data[:4] != b"\x7fELF" or data[4] != 1 or data[5] != 1:
            raise ValueError(f"{path}: not a 32-bit little-endian ELF file")
        (_, _, self.machine, _, self.entry, _, shoff, _, _, _, _, shentsize, shnum,
         shstrndx) = struct.unpack_from("<16sHHIIIIIHHHHHH", data, 0)
        self.sections = []
        for index in range(shnum):
            sec = Section()
            (name, sec.type, sec.flags, sec.addr, sec.offset, sec.size, sec.link, sec.info, _,
             _) = struct.unpack_from("<IIIIIIIIII", data, shoff + index * shentsize)
            sec.index, sec.name = index, name
            self.sections.append(sec)
        if self.sections:
            names = self.sections[shstrndx]
            for sec in self.sections:
                sec.name = self._cstr(names.offset + sec.name)
        self.symbols = []
        for sec in self.sections:
            if sec.type != SHT_SYMTAB:
                continue
            strtab = self.sections[sec.link]
            for off in range(sec.offset, sec.offset + sec.size, 16):
                sym = Symbol()
                name, sym.value, sym.size, info, _, sym.shndx = struct.unpack_from("<IIIBBH", data, off)
                sym.name = self._cstr(strtab.offset + name)
                sym.type, sym.bind = info & 0xF, info >> 4
                self.symbols.append(sym)

    def _cstr(self, offset):
        end = self.data.index(b"\0", offset)
        return self.data[offset:end].decode("utf-8", "replace")

    def section(self, name):
        for sec in self.sections:
            if sec.name == name:
                return sec
        return None

    def read_word(self, addr):
        for sec in self.sections:
            if (sec.flags & SHF_ALLOC) and sec.type != SHT_NOBITS and sec.addr <= addr and addr + 4 <= sec.addr + sec.size:
                return struct.unpack_from("<I", self.data, sec.offset + addr - sec.addr)[0]
        return None


# ----------------------------------------------------------------------------------------------------------
# Functions of the image.


class Function:
    def __init__(self, start):
        self.start = start
        self.end = start
        self.names = []          # all symbol names at this address, canonical first
        self.demangled = None
        self.section = None
        self.object = None       # input file (from the map)
        self.insns = []          # (addr, mnemonic, operands, comment)
        self.edges = []          # (target function start | pseudo node name, kind)  kind: call | tail
        self.sites = []          # indirect calls/jumps: [index in insns, 'icall'|'itail', register, class, detail]
        self.frame = None
        self.frame_source = None
        self.frame_note = ""
        self.disasm_frame = 0
        self.disasm_dynamic = False
        self.uses_fp = False
        self.unresolved = []
        self.unbounded = False
        self.falls_through = False

    @property
    def name(self):
        return self.names[0]

    @property
    def label(self):
        return self.demangled or self.name


def collect_functions(elf):
    by_addr = {}
    bind_rank = {1: 0, 2: 1, 0: 2}   # GLOBAL, WEAK, LOCAL
    syms_at = defaultdict(list)
    for sym in elf.symbols:
        if sym.type != STT_FUNC or sym.shndx == 0 or sym.shndx >= 0xFF00 or not sym.name:
            continue
        sec = elf.sections[sym.shndx]
        if not sec.flags & SHF_EXECINSTR:
            continue
        syms_at[sym.value & ~1].append(sym)
    starts = sorted(syms_at)
    # Ends: st_size, else the next function/object symbol or the end of the section.
    boundaries = sorted({s.value & ~1 for s in elf.symbols
                         if s.type in (STT_FUNC, STT_OBJECT) and 0 < s.shndx < 0xFF00})
    for start in starts:
        syms = sorted(syms_at[start], key=lambda s: (bind_rank.get(s.bind, 3), s.name.startswith("__"), s.name))
        func = Function(start)
        func.names = []
        for s in syms:
            if s.name not in func.names:
                func.names.append(s.name)
        sec = elf.sections[syms[0].shndx]
        func.section = sec.name
        size = max(s.size for s in syms)
        i = bisect.bisect_right(boundaries, start)
        following = boundaries[i] if i < len(boundaries) else sec.addr + sec.size
        # A symbol whose size runs over the next function (asm entry points sharing one body: __aeabi_dsub
        # over __adddf3) ends where the next one starts; the shared code is reached by fall-through.
        func.end = min(start + size, following) if size else following
        func.end = min(func.end, sec.addr + sec.size)
        by_addr[start] = func
    return by_addr


def code_data_ranges(elf):
    """Data islands inside executable sections, from the ARM mapping symbols ($d ... next $t/$a)."""
    marks = defaultdict(list)
    for sym in elf.symbols:
        if sym.name[:2] in ("$d", "$t", "$a") and (sym.name[2:3] in ("", ".")) and 0 < sym.shndx < 0xFF00:
            marks[sym.shndx].append((sym.value, sym.name[1]))
    ranges = {}
    for shndx, items in marks.items():
        sec = elf.sections[shndx]
        items.sort()
        out = []
        for i, (addr, kind) in enumerate(items):
            if kind == "d":
                end = items[i + 1][0] if i + 1 < len(items) else sec.addr + sec.size
                out.append((addr, end))
        ranges[shndx] = out
    return ranges


SHT_REL = 9
R_ARM_ABS32, R_ARM_TARGET1, R_ARM_THM_MOVW_ABS_NC, R_ARM_THM_MOVT_ABS = 2, 38, 47, 48


def relocated_words(elf):
    """With -Wl,--emit-relocs: {address: symbol value} of the absolute relocations in allocated sections; None
    when the ELF carries no relocations."""
    found = None
    symtab = [s for s in elf.sections if s.type == SHT_SYMTAB]
    for sec in elf.sections:
        if sec.type != SHT_REL or not (0 < sec.link < len(elf.sections)):
            continue
        info = sec.info
        if not (0 < info < len(elf.sections)) or not elf.sections[info].flags & SHF_ALLOC:
            continue
        found = found if found is not None else {}
        for off in range(sec.offset, sec.offset + sec.size, 8):
            r_offset, r_info = struct.unpack_from("<II", elf.data, off)
            rtype, rsym = r_info & 0xFF, r_info >> 8
            if rtype in (R_ARM_ABS32, R_ARM_TARGET1):
                found[r_offset] = None   # the linked word itself holds the value
            elif rtype in (R_ARM_THM_MOVW_ABS_NC, R_ARM_THM_MOVT_ABS) and symtab:
                if rsym < len(elf.symbols):
                    found[r_offset] = elf.symbols[rsym].value
    return found


def vtable_ranges(elf):
    """[(start, end, name)] of the C++ virtual tables (_ZTV: vtable, _ZTC: construction vtable)."""
    return sorted((s.value, s.value + s.size, s.name) for s in elf.symbols
                  if s.type == STT_OBJECT and s.size and s.name.startswith(("_ZTV", "_ZTC")))


def address_taken(elf, funcs, vector_section):
    """Where function addresses are stored, split into vtable slots and everything else (module docstring).
    Returns (plain {start: where}, slots {slot byte offset: {start}}, vtable functions {start}, exact)."""
    thumb_addrs = {start | 1 for start in funcs}
    vtables = vtable_ranges(elf)
    relocs = relocated_words(elf)
    words = []   # (address, value, section name)
    if relocs is not None:
        for addr, value in relocs.items():
            if value is None:
                value = elf.read_word(addr)
            sec = next((x for x in elf.sections if x.flags & SHF_ALLOC and x.addr <= addr < x.addr + x.size), None)
            if value is not None and sec is not None and sec.name != vector_section:
                words.append((addr, value, sec.name))
    else:
        data_ranges = code_data_ranges(elf)
        for sec in elf.sections:
            if not (sec.flags & SHF_ALLOC) or sec.type == SHT_NOBITS or sec.size == 0:
                continue
            if vector_section is not None and sec.name == vector_section:
                continue
            if sec.flags & SHF_EXECINSTR and sec.index in data_ranges:
                spans = data_ranges[sec.index]
            else:
                spans = [(sec.addr, sec.addr + sec.size)]
            for lo, hi in spans:
                addr = (lo + 3) & ~3
                while addr + 4 <= hi:
                    words.append((addr, struct.unpack_from("<I", elf.data, sec.offset + addr - sec.addr)[0], sec.name))
                    addr += 4
    plain, in_vtables = {}, defaultdict(list)
    starts = [v[0] for v in vtables]
    for addr, value, secname in words:
        if value not in thumb_addrs:
            continue
        i = bisect.bisect_right(starts, addr) - 1
        if i >= 0 and addr < vtables[i][1]:
            in_vtables[i].append(addr)
        else:
            plain.setdefault(value & ~1, f"{secname}+0x{addr:x}")
    # Slots: in each vtable, a run of function words after the header words (offset-to-top, typeinfo) is one
    # address point; the n-th function of a run is slot 4*n.
    slots, vfuncs = defaultdict(set), set()
    for i, (lo, hi, _) in enumerate(vtables):
        run = []
        addr = lo
        while addr + 4 <= hi:
            value = elf.read_word(addr)
            if value is not None and value in thumb_addrs and (relocs is None or addr in relocs):
                run.append(value & ~1)
            else:
                run = []
            if run:
                slots[4 * (len(run) - 1)].add(run[-1])
                vfuncs.add(run[-1])
            addr += 4
    return plain, slots, vfuncs, relocs is not None


# ----------------------------------------------------------------------------------------------------------
# Disassembly.

CONDS = {"eq", "ne", "cs", "hs", "cc", "lo", "mi", "pl", "vs", "vc", "hi", "ls", "ge", "lt", "gt", "le", "al"}
INSN_RE = re.compile(r"^\s*([0-9a-f]+):\t(\S+)(?:\s+(.*))?$")
TARGET_RE = re.compile(r"^([0-9a-f]+)(?:\s+<([^>]*)>)?$")
IMM_RE = re.compile(r"#(-?(?:0x[0-9a-f]+|\d+))")
REGNUM = {f"r{i}": i for i in range(16)}
REGNUM.update({"sb": 9, "sl": 10, "fp": 11, "ip": 12, "sp": 13, "lr": 14, "pc": 15})


def split_cond(mnemonic, bases):
    """('bl', 'ne') for 'blne' among bases; None if the mnemonic is none of them (with a condition)."""
    m = mnemonic.split(".")[0]
    for base in bases:
        if m == base:
            return base, ""
        if m.startswith(base) and m[len(base):] in CONDS:
            return base, m[len(base):]
    return None


def reg_list_bytes(text):
    """Bytes moved by a register list '{r4, r5, lr}', '{d8-d15}', '{s16-s31}'; and the core registers in it."""
    inner = text[text.find("{") + 1:text.find("}")]
    total, regs = 0, set()
    for item in inner.split(","):
        item = item.strip()
        if not item:
            continue
        lo, _, hi = item.partition("-")
        width = {"d": 8, "s": 4, "q": 16}.get(lo[0], 4) if lo[0] in "dsq" and lo[1:].isdigit() else 4
        if hi:
            n = int(hi[1:]) - int(lo[1:]) + 1
        else:
            n = 1
        if width == 4 and lo in REGNUM:
            if hi:
                regs.update(range(REGNUM[lo], REGNUM[hi] + 1))
            else:
                regs.add(REGNUM[lo])
        total += n * width
    return total, regs


def first_imm(text):
    m = IMM_RE.search(text)
    return int(m.group(1), 0) if m else None


def disassemble(objdump, elf_path, funcs):
    starts = sorted(funcs)
    for line in run([objdump, "-d", "--no-show-raw-insn", elf_path], "stack_usage").splitlines():
        m = INSN_RE.match(line)
        if not m:
            continue
        addr = int(m.group(1), 16)
        mnemonic = m.group(2).lower()
        if mnemonic.startswith("."):
            continue
        rest = m.group(3) or ""
        operands, _, comment = rest.partition("@")
        i = bisect.bisect_right(starts, addr) - 1
        if i < 0:
            continue
        func = funcs[starts[i]]
        if addr >= func.end:
            continue
        func.insns.append((addr, mnemonic, operands.strip(), comment.strip()))


def analyse_function(func, funcs, elf, movw_taken):
    """Call edges and the disassembly estimate of the frame (module docstring, source 5)."""
    depth = peak = 0
    last = (True, False)   # (terminal, call) of the last instruction that is not a nop
    sp_copies = {}     # register -> depth when it was set from sp
    consts = {}        # register -> known constant value
    table_bases = set()  # registers set by `adr` (add rN, pc, #imm): the base of a switch's jump table
    prev_loaded = set()  # core registers written by the previous instruction from the stack
    for index, (addr, mnem, ops, comment) in enumerate(func.insns):
        if mnem.startswith("v"):
            func.uses_fp = True
        loaded = set()
        args = [a.strip() for a in ops.split(",")] if ops else []
        dst = args[0] if args else ""
        terminal = False
        conditional = False

        branch = split_cond(mnem, ("blx", "bl", "bx", "b", "cbz", "cbnz"))
        if branch:
            base, cond = branch
            conditional = bool(cond) or base in ("cbz", "cbnz")
            target_text = args[-1] if args else ""
            tm = TARGET_RE.match(target_text)
            if base in ("bl", "blx") and tm:
                target = int(tm.group(1), 16)
                callee = containing(funcs, target)
                if callee is func and target != func.start:
                    pass  # asm subroutine inside the function (libgcc's __aeabi_dmul): part of its own frame
                elif callee is None:
                    func.unresolved.append(f"{addr:#x}: {mnem} {target_text}")
                else:
                    func.edges.append((callee.start, "call"))
            elif base == "blx":
                func.sites.append([index, "icall", dst, None, None])
            elif base == "bx":
                reg = dst
                if reg == "lr" or REGNUM.get(reg) in prev_loaded:
                    pass  # return
                else:
                    func.sites.append([index, "itail", reg, None, None])
                terminal = not conditional
            elif tm:  # b / cbz / cbnz
                target = int(tm.group(1), 16)
                if not (func.start <= target < func.end):
                    callee = containing(funcs, target)
                    if callee is None:
                        func.unresolved.append(f"{addr:#x}: {mnem} {target_text}")
                    else:
                        func.edges.append((callee.start, "tail"))
                terminal = not conditional
        else:
            base_cond = split_cond(mnem, ("push", "pop", "stmdb", "stmfd", "ldmia", "ldmfd", "ldm", "vpush", "vpop",
                                          "vstmdb", "vldmia", "sub", "subw", "subs", "add", "addw", "adds", "str",
                                          "strd", "ldr", "ldrd", "mov", "movs", "movw", "movt", "mvn", "tbb", "tbh"))
            base, cond = base_cond if base_cond else (mnem.split(".")[0], "")
            conditional = bool(cond)
            if base in ("push", "vpush") or (base in ("stmdb", "stmfd", "vstmdb") and dst == "sp!"):
                n, _ = reg_list_bytes(ops)
                depth += n
            elif base in ("pop", "vpop") or (base in ("ldmia", "ldmfd", "ldm", "vldmia") and dst == "sp!"):
                n, regs = reg_list_bytes(ops)
                loaded = regs
                if 15 in regs:
                    if not conditional:
                        depth -= n
                        terminal = True
                elif not conditional:
                    depth -= n
            elif base in ("sub", "subw", "subs") and dst == "sp" and not conditional:
                src = args[-1]
                imm = first_imm(src) if src.startswith("#") else None
                if imm is not None:
                    depth += imm
                elif src in consts:
                    depth += consts[src]
                else:
                    func.disasm_dynamic = True
            elif base in ("add", "addw", "adds") and dst == "sp" and not conditional:
                src = args[-1]
                if src.startswith("#"):
                    depth -= first_imm(src) or 0
                elif src in consts:
                    depth -= consts[src]
            elif base in ("add", "addw") and len(args) >= 2 and args[1] == "sp" and dst in REGNUM:
                imm = first_imm(args[2]) if len(args) > 2 and args[2].startswith("#") else 0
                sp_copies[dst] = depth - (imm or 0)
            elif base in ("str", "strd") and re.search(r"\[sp, #-\d+\]!", ops) and not conditional:
                depth += -first_imm(ops[ops.index("[sp"):])
            elif base in ("ldr", "ldrd") and re.search(r"\[sp\], #\d+", ops):
                regs = {REGNUM[a] for a in args[:-2] if a in REGNUM}
                loaded = regs
                if not conditional:
                    depth -= first_imm(ops[ops.index("[sp]"):]) or 0
                if 15 in regs and not conditional:
                    terminal = True
            elif base == "ldr" and dst == "pc":
                # `adr rX, table; ldr pc, [rX, rY, lsl #2]` is a switch dispatching to case labels inside
                # this function (GCC's Thumb-2 jump table), not a call.
                table = re.match(r"\[(r\d+|ip|lr)\b", args[1]) if len(args) > 1 else None
                if not (table and table.group(1) in table_bases):
                    func.sites.append([index, "itail", "pc", None, None])
                terminal = not conditional
            elif base in ("mov", "movs") and dst == "sp" and len(args) > 1:
                if args[1] in sp_copies:
                    depth = sp_copies[args[1]]
            elif base in ("mov", "movs") and dst == "pc":
                if args[1] != "lr":
                    func.sites.append([index, "itail", args[1], None, None])
                terminal = not conditional
            elif base in ("mov", "movs") and len(args) > 1 and args[1] == "sp" and dst in REGNUM:
                sp_copies[dst] = depth

            if base in ("add", "addw", "adr") and dst in REGNUM and (base == "adr" or (len(args) > 1 and args[1] == "pc")):
                table_bases.add(dst)
            elif dst in table_bases:
                table_bases.discard(dst)

            # constants (for `sub sp, rN`) and movw/movt-built function addresses
            if dst in REGNUM and dst != "sp":
                if base in ("movw", "mov", "movs") and len(args) > 1 and args[1].startswith("#"):
                    consts[dst] = first_imm(args[1]) & 0xFFFFFFFF
                elif base == "mvn" and len(args) > 1 and args[1].startswith("#"):
                    consts[dst] = ~first_imm(args[1]) & 0xFFFFFFFF
                elif base == "movt" and len(args) > 1:
                    hi = first_imm(args[1])
                    lo = consts.get(dst)
                    consts.pop(dst, None)
                    if lo is not None and hi is not None:
                        value = (lo & 0xFFFF) | (hi << 16)
                        consts[dst] = value
                        if value & 1 and (value & ~1) in funcs:
                            movw_taken.setdefault(value & ~1, f"movw/movt at {addr:#x}")
                elif base == "ldr" and "[pc" in ops:
                    lm = re.search(r"\(([0-9a-f]+)", comment)
                    value = elf.read_word(int(lm.group(1), 16)) if lm else None
                    if value is None:
                        consts.pop(dst, None)
                    else:
                        consts[dst] = value
                elif not mnem.startswith(("str", "stm", "push", "cmp", "cmn", "tst", "teq", "it", "vst", "vpush",
                                          "pld", "dsb", "isb", "dmb", "nop", "bkpt", "svc", "cps", "msr", "tb")):
                    consts.pop(dst, None)
                    sp_copies.pop(dst, None)
            for r in loaded:
                for name, num in REGNUM.items():
                    if num == r:
                        consts.pop(name, None)
                        sp_copies.pop(name, None)
        peak = max(peak, depth)
        if terminal:
            # What follows a return or jump in address order is another path: assume it runs with the full frame.
            depth = peak
        prev_loaded = loaded
        if mnem.split(".")[0] != "nop":
            last = (terminal, bool(branch) and branch[0] in ("bl", "blx") and not conditional)
    func.disasm_frame = peak
    # Code running off its end into the next symbol (asm: __aeabi_dsub into __adddf3) is a tail call to it.
    if func.insns and not last[0] and not last[1]:
        nxt = containing(funcs, func.end)
        if nxt is not None and nxt is not func:
            func.edges.append((nxt.start, "tail"))
            func.falls_through = True


NO_DEST = ("str", "stm", "push", "cmp", "cmn", "tst", "teq", "it", "vst", "vpush", "vcmp", "pld", "pli", "dsb",
           "isb", "dmb", "nop", "bkpt", "svc", "cps", "msr", "tbb", "tbh", "wfi", "wfe", "sev", "udf", "vmsr")
CALL_CLOBBERED = {0, 1, 2, 3, 12, 14}
LDR_RE = re.compile(r"^(r\d+|sb|sl|fp|ip|lr), \[(r\d+|sb|sl|fp|ip|sp|lr|pc)(?:, (#-?\w+|r\d+|sb|sl|fp|ip|lr)(?:, lsl #\d)?)?\](!?)"
                    r"(?:, (#-?\w+))?$")


def is_call(mnem):
    return split_cond(mnem, ("blx", "bl")) is not None


def insn_writes(mnem, ops):
    """Core registers an instruction writes (as far as the indirect-call classification needs to know)."""
    base = mnem.split(".")[0]
    args = [a.strip() for a in ops.split(",")] if ops else []
    out = set()
    if is_call(base):
        return set(CALL_CLOBBERED)
    if split_cond(base, ("bx", "b", "cbz", "cbnz")) is not None:
        return out
    if "!" in ops or re.search(r"\], #", ops):   # writeback / post-index
        m = re.search(r"\[(\w+)", ops)
        wb = m.group(1) if m else (args[0].rstrip("!") if args else "")
        if wb in REGNUM:
            out.add(REGNUM[wb])
    if "{" in ops:
        if base.startswith(("pop", "ldm")):
            out |= reg_list_bytes(ops)[1]
        return out
    if not args or base.startswith(NO_DEST):
        return out
    if args[0] in REGNUM:
        out.add(REGNUM[args[0]])
    if base.startswith(("ldrd", "umull", "smull", "umlal", "smlal", "vmov")) and len(args) > 1 and args[1] in REGNUM:
        out.add(REGNUM[args[1]])
    return out


def find_def(func, index, reg):
    """Index of the last instruction before `index` (in address order) that writes `reg`; None: none, the
    register is live-in (an argument); 'call': it comes from a call (r0-r3, ip)."""
    num = REGNUM.get(reg)
    for i in range(index - 1, -1, -1):
        _, mnem, ops, _ = func.insns[i]
        writes = insn_writes(mnem, ops)
        if num in writes:
            return "call" if is_call(mnem) else i
    return None


def classify_site(func, site, elf, funcs):
    """Kind of an indirect call: ('exact', start) a constant address; ('virtual', slot) the target was loaded
    from a pointer that was itself loaded from memory (a vptr: C++ virtual call through that vtable slot; also
    `obj->ops->fn`); ('plain', None) a function pointer from an argument, a table at a constant address, or an
    array walk (.init_array); ('unknown', None) anything else."""
    index, _, reg = site[0], site[1], site[2]
    if reg == "pc":
        return "unknown", None
    for _ in range(6):   # follow register moves
        d = find_def(func, index, reg)
        if d is None:
            return "plain", None
        if d == "call":
            return "unknown", None
        _, mnem, ops, comment = func.insns[d]
        base = mnem.split(".")[0]
        args = [a.strip() for a in ops.split(",")]
        if base in ("mov", "movs") and len(args) == 2 and args[1] in REGNUM and args[1] not in ("sp", "pc"):
            index, reg = d, args[1]
            continue
        break
    else:
        return "unknown", None
    if base in ("movt", "movw", "mov", "movs"):
        value = constant_before(func, d + 1, reg, elf)
        if value is not None and (value & ~1) in funcs:
            return "exact", value & ~1
        return "unknown", None
    if base != "ldr":
        return "unknown", None
    m = LDR_RE.match(ops)
    if not m:
        return "unknown", None
    base_reg, offset, writeback, post = m.group(2), m.group(3), m.group(4), m.group(5)
    if base_reg == "pc":
        lm = re.search(r"\(([0-9a-f]+)", comment)
        value = elf.read_word(int(lm.group(1), 16)) if lm else None
        if value is not None and (value & ~1) in funcs:
            return "exact", value & ~1
        return "unknown", None
    if post or writeback:
        return "plain", None          # walking an array of function pointers
    if base_reg == "sp":
        return "unknown", None        # spilled: cannot tell
    register_offset = offset is not None and not offset.startswith("#")
    slot = 0 if offset is None else (None if register_offset else int(offset[1:], 0))
    d2 = find_def(func, d, base_reg)
    if d2 is None:
        return "plain", None          # pointer argument: a function-pointer member of what it points to
    if d2 == "call":
        return "unknown", None
    _, mnem2, ops2, _ = func.insns[d2]
    m2 = LDR_RE.match(ops2) if mnem2.split(".")[0] == "ldr" else None
    if m2 is None:
        return "unknown", None
    if m2.group(2) == "pc":
        return "plain", None          # a function-pointer table at a constant address
    return "virtual", slot


def constant_before(func, index, reg, elf):
    """Value of `reg` built by movw/movt (or mov #imm) right before instruction `index`."""
    value = None
    for i in range(max(0, index - 8), index):
        _, mnem, ops, _ = func.insns[i]
        base = mnem.split(".")[0]
        args = [a.strip() for a in ops.split(",")]
        if not args or args[0] != reg:
            continue
        imm = first_imm(args[1]) if len(args) > 1 and args[1].startswith("#") else None
        if base in ("movw", "mov", "movs") and imm is not None:
            value = imm & 0xFFFF if base == "movw" else imm & 0xFFFFFFFF
        elif base == "movt" and imm is not None and value is not None:
            value = (value & 0xFFFF) | (imm << 16)
        else:
            value = None
    return value


def containing(funcs, addr, _cache={}):
    key = id(funcs)
    starts = _cache.get(key)
    if starts is None or len(starts) != len(funcs):
        starts = sorted(funcs)
        _cache[key] = starts
    i = bisect.bisect_right(starts, addr) - 1
    if i < 0:
        return None
    func = funcs[starts[i]]
    return func if addr < func.end else None


# ----------------------------------------------------------------------------------------------------------
# Compiler stack data: .ci (-fcallgraph-info=su) and .su (-fstack-usage).

CALLED_NAME_RE = re.compile(r"([A-Za-z_~][A-Za-z0-9_]*)\s*(?:<[^;()]*>)?\s*\(")
CI_EDGE_RE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"(?: label: "([^"]*)")? \}')
CI_NODE_RE = re.compile(r'node: \{ title: "([^"]+)" label: "(.*?)\\n.*?\\n(\d+) bytes \(([^)]*)\)"')
SU_LINE_RE = re.compile(r"^(.*?):(\d+):(\d+):(.*)\t(\d+)\t(\S+)\s*$")


def strip_nested(text, open_ch, close_ch):
    out, depth = [], 0
    for ch in text:
        if ch == open_ch:
            depth += 1
        elif ch == close_ch and depth:
            depth -= 1
        elif depth == 0:
            out.append(ch)
    return "".join(out)


OPERATOR_RE = re.compile(r"operator\s*(\(\)|\[\]|new\[\]|delete\[\]|new|delete|->\*?|<<=|>>=|<=>|<<|>>|<=|>=|"
                         r"==|!=|&&|\|\||\+\+|--|[-+*/%^&|~!=<>,]=?|\"\"\s*\w+|[A-Za-z_][\w:\s*&<>]*?(?=\())")


def name_key(name):
    """'constexpr uint8_t mu::e2e::crc8_0x1d(const uint8_t*, ...)' -> 'mu::e2e::crc8_0x1d' (also for demangled
    names); None when the name cannot be reduced (lambdas and the like)."""
    s = re.sub(r"\s*\[with .*\]\s*$", "", name.strip())
    s = s.replace("(anonymous namespace)", "_anon_").replace("{anonymous}", "_anon_")
    if "lambda" in s or "{" in s:
        return None
    s = OPERATOR_RE.sub(lambda m: "operator_" + "".join(f"{ord(c):x}" for c in m.group(1) if not c.isspace()), s)
    s = strip_nested(s, "<", ">")
    paren = s.find("(")
    if paren > 0:
        s = s[:paren]
    s = s.strip()
    if not s:
        return None
    return s.split()[-1].lstrip("*&")


class CompilerData:
    def __init__(self, build_dirs):
        self.ci_by_file = {}    # base path -> {mangled: (bytes, qualifier)}
        self.ci_edges = {}      # base path -> {mangled caller: [(callee or __indirect_call, "file:line:col")]}
        self.su_by_file = {}    # base path -> {key: [(bytes, qualifier, name)]}
        self.ci_global = defaultdict(list)
        self.su_global = defaultdict(list)
        self.by_basename = defaultdict(list)
        self.build_dirs = build_dirs
        for root_dir in build_dirs:
            for root, dirs, files in os.walk(root_dir):
                dirs[:] = [d for d in dirs if not d.startswith("CompilerId")]
                for fname in files:
                    if fname.endswith(".ci"):
                        self._load_ci(os.path.join(root, fname))
                    elif fname.endswith(".su"):
                        self._load_su(os.path.join(root, fname))

    def _load_ci(self, path):
        base = os.path.realpath(path[:-3])
        table = {}
        edges = defaultdict(list)
        with open(path, encoding="utf-8", errors="replace") as handle:
            text = handle.read()
        for m in CI_NODE_RE.finditer(text):
            # local functions are titled "source-file:mangled-name"
            table[m.group(1).rsplit(":", 1)[-1]] = (int(m.group(3)), m.group(4).replace(" ", ""))
        for m in CI_EDGE_RE.finditer(text):
            edges[m.group(1).rsplit(":", 1)[-1]].append((m.group(2).rsplit(":", 1)[-1], m.group(3)))
        self.ci_by_file[base] = table
        self.ci_edges[base] = edges
        self.by_basename[os.path.basename(base)].append(base)
        for mangled, value in table.items():
            self.ci_global[mangled].append((value, base))

    def _load_su(self, path):
        base = os.path.realpath(path[:-3])
        table = defaultdict(list)
        with open(path, encoding="utf-8", errors="replace") as handle:
            for line in handle:
                m = SU_LINE_RE.match(line.rstrip("\n"))
                if not m:
                    continue
                key = name_key(m.group(4))
                if key:
                    table[key].append((int(m.group(5)), m.group(6), m.group(4)))
        self.su_by_file[base] = table
        if base not in self.by_basename[os.path.basename(base)]:
            self.by_basename[os.path.basename(base)].append(base)
        for key, values in table.items():
            for value in values:
                self.su_global[key].append((value, base))

    def object_bases(self, obj):
        """Candidate .su/.ci base paths for an input file named in the map."""
        if not obj:
            return []
        member = re.match(r"^(.*)\(([^()]+)\)$", obj)
        if member:
            stem = os.path.splitext(member.group(2))[0]
            found = list(self.by_basename.get(stem, []))
            # CMake puts the objects of <dir>/lib<name>.a under <dir>/CMakeFiles/<name>.dir/
            archive = member.group(1)
            lib = os.path.basename(archive)
            if lib.startswith("lib") and lib.endswith(".a"):
                adir = os.path.dirname(archive)
                for d in self.build_dirs:
                    top = os.path.realpath(os.path.join(d, adir, "CMakeFiles", lib[3:-2] + ".dir")) + os.sep
                    own = [b for b in found if b.startswith(top)]
                    if own:
                        return own
            return found
        stem = os.path.splitext(obj)[0]
        candidates = [stem] if os.path.isabs(stem) else [os.path.join(d, stem) for d in self.build_dirs]
        return [os.path.realpath(c) for c in candidates
                if os.path.realpath(c) in self.ci_by_file or os.path.realpath(c) in self.su_by_file]

    def restrict_to(self, objects):
        """Keep only the files of the objects linked into the image (the map's input files): stray .su/.ci files
        in the build tree (other images, test fixtures) then never match by name."""
        keep = {b for obj in objects for b in self.object_bases(obj)}
        self.ci_global = defaultdict(list, {k: [x for x in v if x[1] in keep] for k, v in self.ci_global.items()})
        self.su_global = defaultdict(list, {k: [x for x in v if x[1] in keep] for k, v in self.su_global.items()})
        self.linked = keep

    def counts(self):
        bases = getattr(self, "linked", None)
        ci = [b for b in self.ci_by_file if bases is None or b in bases]
        su = [b for b in self.su_by_file if bases is None or b in bases]
        return len(ci), len(su)

    def indirect_locations(self, func):
        """Source locations ("file:line:col") of the function's indirect calls, in address order, from its .ci file;
        None when unknown or when their number differs from the indirect call sites found in the disassembly."""
        bases = self.object_bases(func.object) if func.object else [b for n in func.names for (_, b) in
                                                                    self.ci_global.get(n, [])][:1]
        for base in bases:
            edges = self.ci_edges.get(base, {})
            for name in func.names:
                if name in edges:
                    locs = [loc for callee, loc in edges[name] if callee == "__indirect_call"]
                    return locs if len(locs) == len(func.sites) else None
        return None

    def lookup(self, func, keys):
        """(bytes, qualifier, source, note) or None. A function whose object the map names is looked up in that
        object's files only (an asm object has none: None); by name across all files only without a map."""
        if func.object:
            bases = self.object_bases(func.object)
            ci_hits = [(self.ci_by_file[b][n], b) for b in bases if b in self.ci_by_file
                       for n in func.names if n in self.ci_by_file[b]]
            if ci_hits:
                (size, qual), base = max(ci_hits)
                return size, qual, "ci", os.path.basename(base) + ".ci"
            su_hits = [(v, b) for b in bases if b in self.su_by_file for k in keys for v in self.su_by_file[b].get(k, [])]
            if su_hits:
                (size, qual, _), base = max(su_hits)
                note = os.path.basename(base) + ".su"
                if len(su_hits) > 1:
                    note += f" ({len(su_hits)} entries of that name, largest)"
                return size, qual, "su", note
            return None
        hits = [(v, b) for n in func.names for (v, b) in self.ci_global.get(n, [])]
        if hits:
            (size, qual), base = max(hits)
            note = os.path.basename(base) + ".ci, by name" + (f" ({len(hits)} files, largest)" if len(hits) > 1 else "")
            return size, qual, "ci", note
        hits = [(v, b) for k in keys for (v, b) in self.su_global.get(k, [])]
        if hits:
            (size, qual, _), base = max(hits)
            note = os.path.basename(base) + ".su, by name" + (f" ({len(hits)} entries, largest)" if len(hits) > 1 else "")
            return size, qual, "su", note
        return None


def map_objects(map_path, alloc_sections):
    """[(start, end, input file)] of the input sections of the allocated output sections in a GNU ld map."""
    spans = []
    pending = None
    in_alloc = False
    two_hex = re.compile(r"^\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S.*)$")
    with open(map_path, encoding="utf-8", errors="replace") as handle:
        for line in handle:
            line = line.rstrip("\n")
            out_sec = re.match(r"^(\.\S+)", line)
            if out_sec:
                in_alloc = out_sec.group(1) in alloc_sections
                pending = None
                continue
            if not in_alloc:
                continue
            m = re.match(r"^ (\.\S+)\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S.*)$", line)
            if m:
                start, size, obj = int(m.group(2), 16), int(m.group(3), 16), m.group(4)
                pending = None
            elif re.match(r"^ (\.\S+)$", line):
                pending = line.strip()
                continue
            elif pending and two_hex.match(line):
                m = two_hex.match(line)
                start, size, obj = int(m.group(1), 16), int(m.group(2), 16), m.group(3)
                pending = None
            else:
                pending = None
                continue
            if size and not obj.startswith("load address") and "linker stubs" not in obj:
                spans.append((start, start + size, obj.strip()))
    spans.sort()
    return spans


def cfi_rows(objdump, elf_path):
    """[(lo, hi, cfa offset or None)] from .debug_frame: the sp-based CFA offset in effect over [lo, hi); None where
    the CFA is not sp-based (frame pointer)."""
    out = run([objdump, "--dwarf=frames-interp", elf_path], "stack_usage")
    rows = []
    fde = None      # (start, end, [(loc, offset)])

    def flush():
        if fde:
            start, end, locs = fde
            if not locs:
                rows.append((start, end, 0))
            for i, (loc, off) in enumerate(locs):
                hi = locs[i + 1][0] if i + 1 < len(locs) else end
                if hi > loc:
                    rows.append((loc, hi, off))

    for line in out.splitlines():
        m = re.search(r"FDE cie=\S+ pc=([0-9a-f]+)\.\.([0-9a-f]+)", line)
        if m:
            flush()
            fde = (int(m.group(1), 16), int(m.group(2), 16), [])
            continue
        if fde is None:
            continue
        m = re.match(r"^([0-9a-f]+)\s+(r\d+|sp)\+(\d+)", line)
        if m:
            fde[2].append((int(m.group(1), 16), int(m.group(3)) if m.group(2) in ("r13", "sp") else None))
        elif not line.strip() or "CIE" in line:
            flush()
            fde = None
    flush()
    return rows


def cfi_frame(rows, func):
    """Largest CFA offset over the function's range; None when no CFI covers it or the CFA is not sp-based."""
    hits = [off for lo, hi, off in rows if lo < func.end and hi > func.start]
    if not hits or any(h is None for h in hits):
        return None
    covered = sum(min(hi, func.end) - max(lo, func.start) for lo, hi, _ in rows if lo < func.end and hi > func.start)
    if covered < func.end - func.start - 4:   # partial coverage: asm around C code; do not trust it
        return None
    return max(hits)


def demangle(cxxfilt, names):
    if not names:
        return {}
    try:
        out = subprocess.run([cxxfilt], input="\n".join(names) + "\n", capture_output=True, text=True, check=True).stdout
        lines = out.splitlines()
        if len(lines) == len(names):
            return dict(zip(names, lines))
    except (OSError, subprocess.CalledProcessError):
        pass
    return {n: n for n in names}


def sibling_tool(tool, name):
    directory, base = os.path.split(tool)
    if base.endswith("objdump"):
        candidate = os.path.join(directory, base[:-len("objdump")] + name)
        if (directory and os.path.exists(candidate)) or (not directory and shutil.which(candidate)):
            return candidate
    return shutil.which("arm-none-eabi-" + name) or shutil.which(name) or name


# ----------------------------------------------------------------------------------------------------------
# Analysis.


def find_build_dir(elf_path):
    d = os.path.dirname(os.path.abspath(elf_path))
    while True:
        if os.path.exists(os.path.join(d, "CMakeCache.txt")):
            return d
        parent = os.path.dirname(d)
        if parent == d:
            return os.path.dirname(os.path.abspath(elf_path))
        d = parent


class Analysis:
    def __init__(self, args):
        self.args = args
        self.errors = []
        self.warnings = []
        self.elf = Elf(args.elf)
        if self.elf.machine != 40:
            die(f"stack_usage: {args.elf}: not an ARM ELF (e_machine {self.elf.machine})")
        self.funcs = collect_functions(self.elf)
        if not self.funcs:
            die(f"stack_usage: {args.elf}: no function symbols (stripped?)")
        self.by_name = {}
        for func in self.funcs.values():
            for n in func.names:
                self.by_name.setdefault(n, func)

    def resolve_name(self, name):
        if name in self.by_name:
            return self.by_name[name]
        matches = [f for f in self.funcs.values()
                   if f.demangled == name or (f.demangled and f.demangled.split("(")[0] == name)]
        if len(matches) == 1:
            return matches[0]
        if len(matches) > 1:
            die(f"stack_usage: '{name}' is ambiguous: " + ", ".join(f.name for f in matches))
        die(f"stack_usage: no function named '{name}' in {self.args.elf}")

    def run(self):
        args = self.args
        objdump = args.objdump
        names = sorted({n for f in self.funcs.values() for n in f.names})
        dm = demangle(sibling_tool(objdump, "c++filt"), names)
        for func in self.funcs.values():
            func.demangled = dm.get(func.name, func.name)
            if func.demangled == func.name:
                func.demangled = None

        # objects (map), compiler data, CFI
        map_path = args.map or (args.elf + ".map")
        self.map_spans = None
        if os.path.exists(map_path):
            spans = map_objects(map_path, {sec.name for sec in self.elf.sections if sec.flags & SHF_ALLOC})
            self.map_spans = spans
            span_starts = [s[0] for s in spans]
            for func in self.funcs.values():
                i = bisect.bisect_right(span_starts, func.start) - 1
                if i >= 0 and func.start < spans[i][1]:
                    func.object = spans[i][2]
        elif args.map:
            die(f"stack_usage: no such map file: {args.map}")
        else:
            self.warnings.append("no map file: compiler stack data matched by name only")
        build_dirs = args.build_dir or [find_build_dir(args.elf)]
        compiler = CompilerData([os.path.abspath(d) for d in build_dirs])
        if self.map_spans is not None:
            compiler.restrict_to({obj for _, _, obj in self.map_spans})
        self.compiler_files = compiler.counts()
        if self.compiler_files == (0, 0):
            self.warnings.append("no .su/.ci files under " + ", ".join(build_dirs) + ": frames from CFI/disassembly")
        elif self.compiler_files[0] == 0:
            self.warnings.append("no -fcallgraph-info=su data (.ci files): frames from .su by name, and virtual "
                                 "calls are matched by vtable slot only (configure the build tree afresh, "
                                 "`cmake --preset NAME --fresh`, so that the toolchain's flags apply)")
        cfi = cfi_rows(objdump, args.elf) if self.elf.section(".debug_frame") else []

        disassemble(objdump, args.elf, self.funcs)
        movw_taken = {}
        for func in self.funcs.values():
            analyse_function(func, self.funcs, self.elf, movw_taken)
            for u in func.unresolved:
                self.warnings.append(f"{func.label}: branch to an address outside every function: {u}")

        overrides = {}
        for item in args.frame:
            name, _, value = item.rpartition("=")
            overrides[self.resolve_name(name).start] = int(value, 0)

        for func in self.funcs.values():
            keys = {k for k in [name_key(func.demangled or func.name)] + [name_key(n) for n in func.names] if k}
            if func.start in overrides:
                func.frame, func.frame_source = overrides[func.start], "manual"
                continue
            hit = compiler.lookup(func, keys)
            if hit:
                size, qual, source, note = hit
                func.frame, func.frame_source, func.frame_note = size, source, note
                if "dynamic" in qual and "bounded" not in qual:
                    func.frame_note += f" [{qual}: unbounded]"
                    func.unbounded = True
                elif qual != "static":
                    func.frame_note += f" [{qual}]"
                continue
            cfi_size = cfi_frame(cfi, func) if cfi else None
            if cfi_size is not None:
                func.frame, func.frame_source = cfi_size, "cfi"
                continue
            func.frame, func.frame_source = func.disasm_frame, "disasm"
            if func.disasm_dynamic:
                func.frame_note = "sub sp, rN with unknown rN: unbounded"
                func.unbounded = True

        self.entries()
        vector = args.vector_section
        plain, self.slots, self.vfuncs, self.exact_relocs = address_taken(self.elf, self.funcs, vector)
        for start, where in movw_taken.items():
            plain.setdefault(start, where)
        # Handlers are entered by the hardware, not through pointers (and small odd constants in data tables
        # would otherwise make the low-address start-up code look address-taken).
        for func in [self.main] + self.vector_isrs + self.isrs:
            plain.pop(func.start, None)
        self.taken = plain
        self.source_lines = {}
        for func in self.funcs.values():
            locs = compiler.indirect_locations(func) if func.sites and not args.no_source_names else None
            for i, site in enumerate(func.sites):
                site[3], site[4] = classify_site(func, site, self.elf, self.funcs)
                site += [None, None]
                if locs:
                    site[5] = locs[i]
                    site[6] = self.called_names(locs[i])

        # indirect-call overrides
        self.indirect_sets = {}
        for item in args.indirect:
            caller, _, callees = item.partition("=")
            func = self.resolve_name(caller.strip())
            self.indirect_sets[func.start] = [self.resolve_name(c.strip()).start for c in callees.split(",") if c.strip()]

        self.evaluate()

    # entry points ------------------------------------------------------------------------------------------
    def entries(self):
        args = self.args
        self.vector_isrs = []
        reset = None
        sec = self.elf.section(args.vector_section) if args.vector_section else None
        if sec is not None and sec.type != SHT_NOBITS:
            for i in range(1, sec.size // 4):
                word = struct.unpack_from("<I", self.elf.data, sec.offset + 4 * i)[0]
                if word == 0:
                    continue
                func = self.funcs.get(word & ~1)
                if func is None:
                    self.warnings.append(f"vector {i}: 0x{word:08x} is not the start of a function")
                    continue
                if i == 1:
                    reset = func
                elif func is not reset and func not in self.vector_isrs:
                    self.vector_isrs.append(func)
        elif not args.entry:
            self.warnings.append(f"no {args.vector_section} section: main entry is the ELF entry point, no ISRs")
        if args.entry:
            self.main = self.resolve_name(args.entry)
        elif reset is not None:
            self.main = reset
        else:
            self.main = containing(self.funcs, self.elf.entry & ~1)
            if self.main is None:
                die("stack_usage: cannot find the entry function (use --entry)")
        if args.isr:
            self.isrs = [self.resolve_name(n) for n in args.isr]
        else:
            self.isrs = [f for f in self.vector_isrs if f is not self.main]

    # costs -------------------------------------------------------------------------------------------------
    def called_names(self, location):
        """Names called on the source line of a call ("file:line:col"), e.g. {'receive'} for `port_.receive(f)`."""
        path, _, rest = location.rpartition(":")
        path, _, line = path.rpartition(":")
        if not line.isdigit():
            return None
        if path not in self.source_lines:
            try:
                with open(path, encoding="utf-8", errors="replace") as handle:
                    self.source_lines[path] = handle.read().splitlines()
            except OSError:
                self.source_lines[path] = None
        lines = self.source_lines[path]
        if not lines or int(line) > len(lines):
            return None
        return set(CALLED_NAME_RE.findall(lines[int(line) - 1])) or None

    def method_name(self, start):
        label = self.funcs[start].label
        label = re.sub(r"^(non-)?virtual thunk to ", "", label)
        key = name_key(label)
        return key.split("::")[-1] if key else None

    def site_targets(self, func, site):
        """Functions an indirect call site may reach (the rule in the module docstring)."""
        if func.start in self.indirect_sets:
            return self.indirect_sets[func.start]
        cls, detail = site[3], site[4]
        if cls == "exact":
            return [detail]
        targets = set(self.taken)
        if cls == "plain":
            return sorted(targets)
        candidates = self.slots.get(detail, set()) if cls == "virtual" and detail is not None else self.vfuncs
        names = site[6] if len(site) > 6 else None
        if names:
            # Overriders share the method's name: keep the candidates named on the call's source line (when none
            # is, the line did not name the method and all candidates stay).
            named = {f for f in candidates if self.method_name(f) in names}
            if named:
                candidates = named
        return sorted(targets | candidates)

    def successors(self, func):
        out = list(func.edges)
        for site in func.sites:
            out += [(t, site[1]) for t in self.site_targets(func, site)]
        return out

    def evaluate(self):
        sys.setrecursionlimit(max(10000, 4 * len(self.funcs) + 100))
        self.memo = {}
        self.best = {}
        self.cycles = []
        self.on_stack = []
        self.edge_kinds = []
        self.reachable = set()
        self.main_depth = self.cost(self.main.start)
        self.isr_depths = [(f, self.cost(f.start)) for f in self.isrs]

        arrows = {"call": " -> ", "tail": " -(tail)-> ", "icall": " -(indirect)-> ", "itail": " -(indirect tail)-> "}
        for cycle in self.cycles:
            text = "".join((arrows[kind] if kind else "") + self.funcs[s].label for s, kind in cycle)
            if all(kind in ("tail", "itail") for _, kind in cycle[1:]):
                self.warnings.append("loop of tail calls (does not grow the stack): " + text)
                continue
            hint = " (through an indirect call: narrow it with --indirect)" if any(
                k in ("icall", "itail") for _, k in cycle) else ""
            self.errors.append("recursion: " + text + hint)
        for start in sorted(self.reachable):
            func = self.funcs[start]
            if func.unbounded:
                self.errors.append(f"unbounded dynamic stack in {func.label} ({func.frame_note}); give a bound with "
                                   f"--frame {func.name}=BYTES")
            if func.frame_source in ("ci", "su") and func.disasm_frame > func.frame:
                self.warnings.append(f"{func.label}: disassembly shows {func.disasm_frame} B of stack, the compiler "
                                     f"{func.frame} B (inline asm?); the compiler's number is used")

        uses_fp = any(f.uses_fp for f in self.funcs.values())
        if self.args.exception_frame == "auto":
            self.exc_frame = (104 if uses_fp else 32) + 4
            self.exc_note = ("FP context stacked (26 words)" if uses_fp else "basic frame (8 words)") + " + 4 B alignment"
        else:
            self.exc_frame = int(self.args.exception_frame, 0)
            self.exc_note = "given with --exception-frame"

        ranked = sorted(self.isr_depths, key=lambda fd: (-fd[1], fd[0].start))
        nesting = self.args.isr_nesting
        n = len(ranked) if nesting == "all" else min(int(nesting), len(ranked))
        self.nested = ranked[:n]
        self.isr_total = sum(self.exc_frame + d for _, d in self.nested)
        self.total = self.main_depth + self.isr_total

    def cost(self, start):
        if start in self.memo:
            return self.memo[start]
        if start in self.on_stack:
            i = self.on_stack.index(start)
            cycle = list(zip(self.on_stack[i:] + [start], [None] + self.edge_kinds[i:]))
            key = frozenset(s for s, _ in cycle)
            if key not in {frozenset(s for s, _ in c) for c in self.cycles}:
                self.cycles.append(cycle)
            return 0
        func = self.funcs[start]
        self.reachable.add(start)
        self.on_stack.append(start)
        best, best_edge = func.frame, None
        for target, kind in self.successors(func):
            self.edge_kinds.append(kind)
            c = self.cost(target)
            self.edge_kinds.pop()
            d = func.frame + c if kind in ("call", "icall") else c
            if d > best:
                best, best_edge = d, (target, kind)
        self.on_stack.pop()
        self.memo[start] = best
        self.best[start] = best_edge
        return best

    def chain(self, start, base, first_via):
        rows = []
        via = first_via
        seen = set()
        while start is not None and start not in seen:
            seen.add(start)
            func = self.funcs[start]
            rows.append({"function": func.name, "demangled": func.label, "address": f"0x{func.start:08x}",
                         "frame": func.frame, "cumulative": base + func.frame, "via": via,
                         "source": func.frame_source + (f": {func.frame_note}" if func.frame_note else "")})
            edge = self.best.get(start)
            if edge is None:
                break
            target, kind = edge
            if kind in ("call", "icall"):
                base += func.frame
            via = {"call": "call", "tail": "tail call", "icall": "indirect call", "itail": "indirect tail call"}[kind]
            start = target
        return rows

    # report ------------------------------------------------------------------------------------------------
    def report(self):
        main_rows = self.chain(self.main.start, 0, "reset" if not self.args.entry else "entry")
        isr_rows = []
        base = self.main_depth
        for func, depth in self.nested:
            isr_rows.append({"function": "(exception entry)", "demangled": "(exception entry: " + self.exc_note + ")",
                             "frame": self.exc_frame, "cumulative": base + self.exc_frame, "via": "interrupt",
                             "source": "hardware"})
            base += self.exc_frame
            isr_rows += self.chain(func.start, base, "ISR")
            base += depth
        limit = self.args.limit
        result = {
            "elf": os.path.abspath(self.args.elf),
            "total": self.total,
            "limit": limit,
            "ok": (limit is None or self.total <= limit) and not self.errors,
            "main": {"entry": self.main.name, "depth": self.main_depth, "chain": main_rows},
            "exception_frame": self.exc_frame,
            "isr_nesting": self.args.isr_nesting,
            "isr_depth": self.isr_total,
            "isr_chain": isr_rows,
            "isrs": [{"function": f.name, "demangled": f.label, "depth": d, "with_exception_frame": d + self.exc_frame}
                     for f, d in sorted(self.isr_depths, key=lambda fd: -fd[1])],
            "indirect_rule": INDIRECT_RULE,
            "address_info": "relocations (--emit-relocs)" if self.exact_relocs else "scan of data words",
            "address_taken": sorted(self.funcs[s].label for s in self.taken),
            "vtable_slots": {str(k): sorted(self.funcs[s].label for s in v) for k, v in sorted(self.slots.items())},
            "indirect_sites": [{"function": f.label, "address": f"0x{f.insns[site[0]][0]:08x}",
                                "kind": "call" if site[1] == "icall" else "tail",
                                "class": site[3] if f.start not in self.indirect_sets else "--indirect",
                                "slot": site[4] if site[3] == "virtual" else None,
                                "source": site[5], "names": sorted(site[6]) if site[6] else None,
                                "targets": [self.funcs[t].label for t in self.site_targets(f, site)]}
                               for f in (self.funcs[s] for s in sorted(self.reachable)) for site in f.sites],
            "indirect_callers": sorted(self.funcs[s].label for s in self.reachable if self.funcs[s].sites),
            "compiler_files": {"ci": self.compiler_files[0], "su": self.compiler_files[1]},
            "functions": [{"function": f.name, "demangled": f.label, "address": f"0x{f.start:08x}", "frame": f.frame,
                           "source": f.frame_source, "note": f.frame_note, "disasm_frame": f.disasm_frame,
                           "worst": self.memo.get(f.start),
                           "calls": sorted({self.funcs[t].name for t, k in f.edges if k == "call"}),
                           "tail_calls": sorted({self.funcs[t].name for t, k in f.edges if k == "tail"}),
                           "indirect": bool(f.sites)}
                          for f in (self.funcs[s] for s in sorted(self.reachable))],
            "errors": self.errors,
            "warnings": self.warnings,
        }
        return result


def print_report(result, out):
    def table(rows):
        lines = ["| # | function | frame | cumulative | via | frame from |", "|--:|---|--:|--:|---|---|"]
        n = 0
        for r in rows:
            if r["via"] == "interrupt":
                lines.append(f"|   | {r['demangled']} | {r['frame']} | {r['cumulative']} | interrupt | hardware |")
                continue
            n += 1
            lines.append(f"| {n} | {r['demangled']} | {r['frame']} | {r['cumulative']} | {r['via']} | {r['source']} |")
        return "\n".join(lines)

    name = os.path.basename(result["elf"])
    print(f"## Worst-case stack: {name}\n", file=out)
    print(table(result["main"]["chain"] + result["isr_chain"]), file=out)
    print("", file=out)
    print(f"- main chain from {result['main']['entry']}: {result['main']['depth']} B", file=out)
    if result["isrs"]:
        worst = ", ".join(f"{i['demangled']} {i['depth']} B" for i in result["isrs"])
        print(f"- interrupt handlers (own chain): {worst}", file=out)
        print(f"- interrupts (nesting {result['isr_nesting']}, each + {result['exception_frame']} B exception "
              f"frame): {result['isr_depth']} B", file=out)
    sites = result["indirect_sites"]
    counts = {c: sum(1 for x in sites if x["class"] == c) for c in ("exact", "plain", "virtual", "unknown", "--indirect")}
    print(f"- indirect calls reachable: {len(sites)} ({', '.join(f'{v} {k}' for k, v in counts.items() if v) or 'none'}); "
          f"function pointers taken: {len(result['address_taken'])}, vtable slots: {len(result['vtable_slots'])} "
          f"({result['address_info']})", file=out)
    limit = result["limit"]
    verdict = "" if limit is None else (f" (limit {limit} B: OK)" if result["total"] <= limit
                                        else f" (limit {limit} B: EXCEEDED by {result['total'] - limit} B)")
    print(f"- **total worst-case stack: {result['total']} B**{verdict}", file=out)
    for w in result["warnings"]:
        print(f"warning: {w}", file=out)
    for e in result["errors"]:
        print(f"error: {e}", file=out)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter,
                                     epilog=__doc__.split("\n", 1)[1] + "\n" + LIMITS_TEXT)
    parser.add_argument("elf", nargs="?")
    parser.add_argument("--build-dir", action="append", default=[],
                        help="where the .su/.ci files are (repeatable; default: the ELF's CMake build dir)")
    parser.add_argument("--map", help="linker map (default: ELF.map when it exists)")
    parser.add_argument("--objdump", default="arm-none-eabi-objdump")
    parser.add_argument("--limit", type=lambda s: int(s, 0), help="fail (exit 1) above this many bytes")
    parser.add_argument("--json", help="write the result as JSON to this file")
    parser.add_argument("--entry", help="main entry function (default: the reset vector)")
    parser.add_argument("--isr", action="append", default=[], help="interrupt handler (repeatable; default: the "
                        "vector table's handlers)")
    parser.add_argument("--vector-section", default=".isr_vector")
    parser.add_argument("--isr-nesting", default="1", help="how many distinct ISRs can nest: N or 'all' (default 1)")
    parser.add_argument("--exception-frame", default="auto", help="bytes stacked by hardware per exception entry "
                        "(default auto: 108 if the code uses the FPU, else 36)")
    parser.add_argument("--indirect", action="append", default=[], metavar="CALLER=CALLEE,...",
                        help="targets of CALLER's indirect calls, replacing the address-taken set")
    parser.add_argument("--frame", action="append", default=[], metavar="NAME=BYTES", help="frame size override")
    parser.add_argument("--no-source-names", action="store_true", help="do not narrow virtual calls by the method "
                        "names on the call's source line (from the .ci files)")
    parser.add_argument("--help-limits", action="store_true", help="print the limits of the method")
    parser.add_argument("-q", "--quiet", action="store_true", help="no report on stdout")
    args = parser.parse_args(argv)
    if args.help_limits:
        print(LIMITS_TEXT)
        return 0
    if not args.elf:
        parser.error("the ELF file is required")
    if args.isr_nesting != "all" and not args.isr_nesting.isdigit():
        parser.error("--isr-nesting takes a number or 'all'")
    if not os.path.exists(args.elf):
        print(f"stack_usage: no such file: {args.elf}", file=sys.stderr)
        return 2
    try:
        analysis = Analysis(args)
        analysis.run()
    except (ValueError, OSError) as err:
        print(f"stack_usage: {err}", file=sys.stderr)
        return 2
    result = analysis.report()
    if args.json:
        with open(args.json, "w", encoding="utf-8") as handle:
            json.dump(result, handle, indent=2)
            handle.write("\n")
    if not args.quiet:
        print_report(result, sys.stdout)
    if result["errors"]:
        return 2
    if args.limit is not None and result["total"] > args.limit:
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
